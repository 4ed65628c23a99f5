//! A strict reader of the HTML tearpath writes (its reports): every element closed in order
//! (HTML's void elements excepted), every attribute quoted, the text of `<script>` and
//! `<style>` skipped whole. It is stricter than an HTML parser (which repairs what it can),
//! so a page it accepts parses the same in any browser; the browser test
//! (`tests/report_browser.rs`) checks the rendering itself.
//!
//! ```text
//!   <tag a="v">  ─► open (pushed)        </tag> ─► must close the innermost open tag
//!   <br> <meta>  ─► void (not pushed)    <!...> ─► declaration or comment, skipped
//! ```

use std::collections::BTreeMap;

/// One element as read: its name and attributes, in document order.
#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub attrs: BTreeMap<String, String>,
}

impl Element {
    pub fn attr(&self, k: &str) -> Option<&str> {
        self.attrs.get(k).map(String::as_str)
    }

    /// Does the `class` attribute list `c`?
    pub fn has_class(&self, c: &str) -> bool {
        self.attr("class")
            .is_some_and(|v| v.split_whitespace().any(|x| x == c))
    }
}

const VOID: [&str; 9] = [
    "meta", "br", "hr", "img", "input", "link", "col", "area", "source",
];

/// The elements of `html`, or what is wrong with it (with the byte offset).
pub fn parse(html: &str) -> Result<Vec<Element>, String> {
    let mut out = Vec::new();
    let mut open: Vec<String> = Vec::new();
    let b = html.as_bytes();
    let mut i = 0;
    while let Some(off) = html[i..].find('<') {
        i += off;
        if html[i..].starts_with("<!--") {
            i += html[i..]
                .find("-->")
                .ok_or(format!("{i}: unclosed comment"))?
                + 3;
            continue;
        }
        if html[i..].starts_with("<!") {
            i += html[i..]
                .find('>')
                .ok_or(format!("{i}: unclosed declaration"))?
                + 1;
            continue;
        }
        let end = tag_end(b, i).ok_or(format!("{i}: unclosed tag"))?;
        let inner = &html[i + 1..end];
        i = end + 1;
        if let Some(name) = inner.strip_prefix('/') {
            let name = name.trim().to_ascii_lowercase();
            match open.pop() {
                Some(o) if o == name => {}
                o => return Err(format!("{i}: </{name}> closes {o:?}")),
            }
            continue;
        }
        let el = element(inner).map_err(|e| format!("{i}: {e}"))?;
        let self_closed = inner.trim_end().ends_with('/');
        if el.name == "script" || el.name == "style" {
            let close = format!("</{}>", el.name);
            i += html[i..]
                .find(&close)
                .ok_or(format!("{i}: <{}> not closed", el.name))?
                + close.len();
        } else if !VOID.contains(&el.name.as_str()) && !self_closed {
            open.push(el.name.clone());
        }
        out.push(el);
    }
    match open.last() {
        Some(o) => Err(format!("<{o}> never closed")),
        None => Ok(out),
    }
}

/// The `>` that ends the tag opening at `i`, outside quoted attribute values.
fn tag_end(b: &[u8], i: usize) -> Option<usize> {
    let mut quote = None;
    for (j, &c) in b.iter().enumerate().skip(i + 1) {
        match (quote, c) {
            (None, b'"') | (None, b'\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, b'>') => return Some(j),
            (None, b'<') => return None,
            _ => {}
        }
    }
    None
}

/// The name and attributes of an opening tag's text (`a href="x" class="y"`).
fn element(inner: &str) -> Result<Element, String> {
    let inner = inner.trim_end_matches('/').trim();
    let (name, mut rest) = inner.split_once(char::is_whitespace).unwrap_or((inner, ""));
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric()) {
        return Err(format!("bad tag name {name:?}"));
    }
    let mut attrs = BTreeMap::new();
    loop {
        rest = rest.trim_start();
        if rest.is_empty() {
            break;
        }
        let eq = rest
            .find('=')
            .ok_or(format!("attribute without a value in <{name}>: {rest:?}"))?;
        let key = rest[..eq].trim().to_ascii_lowercase();
        let after = &rest[eq + 1..];
        let q = after.chars().next().filter(|c| *c == '"' || *c == '\'');
        let q = q.ok_or(format!("unquoted attribute {key} in <{name}>"))?;
        let close = after[1..]
            .find(q)
            .ok_or(format!("unclosed attribute {key}"))?;
        if attrs
            .insert(key.clone(), after[1..1 + close].to_string())
            .is_some()
        {
            return Err(format!("attribute {key} twice in <{name}>"));
        }
        rest = &after[close + 2..];
    }
    Ok(Element {
        name: name.to_ascii_lowercase(),
        attrs,
    })
}

#[test]
fn the_reader_refuses_what_a_browser_would_repair() {
    assert!(parse("<p><b>x</b></p>").is_ok());
    assert!(parse("<p><b>x</p></b>").is_err(), "crossed");
    assert!(parse("<div>").is_err(), "unclosed");
    assert!(parse("<a href=x>y</a>").is_err(), "unquoted");
    assert!(parse("<meta charset=\"utf-8\"><br><script>if(a<b&&c){}</script>").is_ok());
    let e = parse("<svg class=\"a b\"><circle r=\"1\"/></svg>").unwrap();
    assert!(e[0].has_class("b") && e[1].name == "circle");
}
