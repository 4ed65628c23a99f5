//! The HTML around the sections: one self-contained page (inline CSS, inline SVG, one
//! inline script for the iteration slider and a render check), nothing loaded from
//! anywhere. Without scripts the page is complete: every frame of the strip is shown.
//!
//! The script also writes what it found on `<body>`: `data-rendered="yes"`, and
//! `data-charts="drawn/total"` (charts whose SVG has a size on screen and holds marks);
//! any script error lands in `data-errors`. The browser test reads them.

use std::fmt::Write as _;

/// `s` escaped for HTML text and double-quoted attributes.
pub fn esc(s: &str) -> String {
    crate::output::xml_escape(s)
}

const STYLE: &str = r#"
body{font-family:sans-serif;max-width:1100px;margin:0 auto;padding:0 16px 40px;color:#222;line-height:1.4}
h1{margin-bottom:0.2em}h2{border-bottom:1px solid #ccc;padding-bottom:2px;margin-top:1.8em}
nav a{margin-right:0.9em}
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ddd;padding:2px 8px;text-align:left;vertical-align:top;font-size:0.92em}
th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}
.status{display:inline-block;padding:2px 10px;border-radius:4px;color:#fff;font-weight:bold}
.status.finished{background:#2a7}.status.failed{background:#c33}.status.interrupted{background:#d80}.status.running,.status.unknown{background:#888}
.warn{background:#fff4d6;border-left:4px solid #d80;padding:4px 10px;margin:4px 0}
.problem{background:#fde;border-left:4px solid #c33;padding:4px 10px;margin:4px 0}
.note,.none{color:#555;font-size:0.92em}
figure{margin:0.8em 0}figure svg{max-width:100%;height:auto;border:1px solid #eee}
.frame{display:none}.frame.shown{display:block}
.legend span{display:inline-block;margin-right:1.2em}.legend i{display:inline-block;width:18px;height:4px;vertical-align:middle;margin-right:4px}
.bars rect{fill:#06c}
details{margin:0.5em 0}code{background:#f4f4f4;padding:0 3px}
"#;

const SCRIPT: &str = r#"
(function(){
  var errors=[];
  window.addEventListener('error',function(e){errors.push(String(e.message));document.body.setAttribute('data-errors',errors.join('; '));});
  var slider=document.getElementById('frame-slider');
  var frames=document.querySelectorAll('.frame');
  var label=document.getElementById('frame-label');
  function show(i){
    for(var j=0;j<frames.length;j++){frames[j].classList.toggle('shown',j===i);}
    if(label&&frames[i]){label.textContent=frames[i].getAttribute('data-iteration');}
  }
  if(slider){slider.addEventListener('input',function(){show(parseInt(slider.value,10));});show(0);}
  var charts=document.querySelectorAll('figure.chart svg');
  var drawn=0;
  for(var k=0;k<charts.length;k++){
    var b=charts[k].getBoundingClientRect();
    if(b.width>0&&b.height>0&&charts[k].querySelectorAll('polyline,circle,rect.bar').length>0){drawn++;}
  }
  document.body.setAttribute('data-charts',drawn+'/'+charts.length);
  document.body.setAttribute('data-rendered','yes');
})();
"#;

/// A page under construction: the sections in order, and the navigation to them.
#[derive(Default)]
pub struct Page {
    nav: Vec<(String, String)>,
    body: String,
}

impl Page {
    /// Add a section with the anchor `id`, the heading `title` and its HTML.
    pub fn section(&mut self, id: &str, title: &str, html: &str) {
        self.nav.push((id.into(), title.into()));
        let _ = write!(
            self.body,
            "<section id=\"{id}\"><h2>{}</h2>{html}</section>\n",
            esc(title)
        );
    }

    /// The whole document, titled `title`, with `header` (HTML) above the navigation.
    pub fn finish(&self, title: &str, header: &str) -> String {
        let nav: String = self
            .nav
            .iter()
            .map(|(id, t)| format!("<a href=\"#{id}\">{}</a>", esc(t)))
            .collect();
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{STYLE}</style><noscript><style>.frame{{display:block}}</style></noscript></head>\n<body>{header}<nav>{nav}</nav>\n{}<script>{SCRIPT}</script></body></html>\n",
            esc(title),
            self.body
        )
    }
}

/// A chart on the page: a figure of class `chart` with the number of points it draws.
pub fn chart_figure(id: &str, svg: &str, points: usize) -> String {
    format!("<figure class=\"chart\" id=\"chart-{id}\" data-points=\"{points}\">{svg}</figure>")
}

/// A two-column table of (label, value) rows; values are HTML.
pub fn kv_table(rows: &[(String, String)]) -> String {
    let mut s = String::from("<table>");
    for (k, v) in rows {
        let _ = write!(s, "<tr><th>{}</th><td>{v}</td></tr>", esc(k));
    }
    s.push_str("</table>");
    s
}

/// A table with a header row; cells are HTML.
pub fn table(head: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table><tr>");
    for h in head {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr>");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            let _ = write!(s, "<td>{c}</td>");
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

/// A number for a table: 4 significant digits, or a dash when missing or not finite.
pub fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => {
            let a = x.abs();
            if a != 0.0 && !(1e-3..1e6).contains(&a) {
                format!("{x:.4e}")
            } else {
                let s = format!("{x:.4}");
                if s.contains('.') {
                    s.trim_end_matches('0').trim_end_matches('.').to_string()
                } else {
                    s
                }
            }
        }
        _ => "-".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_text_are_safe_to_print() {
        assert_eq!(num(Some(1.5)), "1.5");
        assert_eq!(num(Some(2.0e-6)), "2.0000e-6");
        assert_eq!(num(Some(f64::NAN)), "-");
        assert_eq!(num(None), "-");
        assert_eq!(esc("<a \"b\" & c>"), "&lt;a &quot;b&quot; &amp; c&gt;");
    }
}
