//! `DIR/report.html` of a sweep: the charts the sweep drew (speed against accuracy,
//! convergence, paths, the study), the knee, and the table of the runs, each linked to its
//! own report. Like a run's, it is built only from the files in DIR (`sweep.csv`, the SVG
//! charts, `runs/<id>/`), so `tearpath report DIR` rebuilds it.
//!
//! ```text
//!   DIR/sweep.csv ─► rows (id, method, settings, status, wall, errors, warnings)
//!                     └► knee: cheapest finished run without warnings within 1% of L
//!   DIR/*.svg     ─► inlined (their ids made unique on the page)
//!   DIR/runs/<id>/report.html ─► linked from the table
//! ```

use std::fmt::Write as _;
use std::path::Path;

use super::page::{chart_figure, esc, num, table, Page};

/// The charts a sweep writes, with their titles.
const CHARTS: [(&str, &str); 5] = [
    ("speed_accuracy.svg", "Wall time against path error"),
    ("convergence.svg", "Convergence in tip size"),
    (
        "study.svg",
        "The varied setting against what the study looks at",
    ),
    ("paths.svg", "Every run's path"),
    ("paths_zoom.svg", "Every run's path, zoomed"),
];

/// `sweep.csv` as rows of named cells.
pub struct SweepRows {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl SweepRows {
    /// Parse the CSV text (cells in double quotes may hold commas; `""` is a quote).
    pub fn parse(text: &str) -> SweepRows {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines.next().map(csv_cells).unwrap_or_default();
        SweepRows {
            header,
            rows: lines.map(csv_cells).collect(),
        }
    }

    /// The cell of column `name` in row `r` ("" if absent).
    pub fn cell<'a>(&'a self, r: &'a [String], name: &str) -> &'a str {
        self.header
            .iter()
            .position(|h| h == name)
            .and_then(|i| r.get(i))
            .map_or("", String::as_str)
    }

    fn number(&self, r: &[String], name: &str) -> Option<f64> {
        self.cell(r, name)
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
    }

    /// The row of the knee: the cheapest finished run without warnings whose mean and
    /// Hausdorff errors are both within 1% of L (`studies::sweep::knee`'s rule, read back).
    pub fn knee(&self) -> Option<usize> {
        crate::studies::sweep::report::cheapest_within(
            self.rows.iter().map(|r| {
                let err = match (
                    self.number(r, "mean_error_frac"),
                    self.number(r, "hausdorff_error_frac"),
                ) {
                    (Some(a), Some(b)) => a.max(b),
                    _ => f64::NAN,
                };
                (
                    self.cell(r, "status") == "finished" && self.cell(r, "warnings").is_empty(),
                    self.number(r, "wall_s").unwrap_or(f64::INFINITY),
                    err,
                )
            }),
            0.01,
        )
    }
}

/// The cells of one CSV line.
fn csv_cells(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    cells.push(cur);
    cells
}

/// `svg` (a chart file's text) made fit to inline as the `k`-th on a page: no XML
/// declaration, and every `id="x"` (with its `url(#x)` uses) prefixed so that two charts'
/// clip paths do not collide.
pub fn inline_svg(svg: &str, k: usize) -> String {
    let s = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    s.replace("id=\"", &format!("id=\"s{k}-"))
        .replace("url(#", &format!("url(#s{k}-"))
}

/// The sweep report of `dir` as HTML text.
pub fn sweep_report(dir: &Path) -> String {
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap_or_default();
    let rows = SweepRows::parse(&csv);
    let knee = rows.knee();
    let mut p = Page::default();
    p.section("knee", "Knee", &knee_section(&rows, knee, dir));
    p.section("charts", "Charts", &charts(dir));
    p.section("runs", "Runs", &runs_table(&rows, knee, dir));
    p.section("files", "Files", &files(dir));
    let name = case_name(&rows, dir).unwrap_or_else(|| "(unknown case)".into());
    let header = format!(
        "<h1>Sweep of {}</h1><p class=\"note\">Sweep folder <code>{}</code>; {} runs; report by tearpath {}. Rebuild with <code>tearpath report DIR</code>.</p>",
        esc(&name),
        esc(&dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()),
        rows.rows.len(),
        env!("CARGO_PKG_VERSION")
    );
    p.finish(&format!("tearpath sweep: {name}"), &header)
}

/// The case's name, from the first run's `summary.json`.
fn case_name(rows: &SweepRows, dir: &Path) -> Option<String> {
    let id = rows.rows.first().map(|r| rows.cell(r, "id"))?;
    let text = std::fs::read_to_string(dir.join("runs").join(id).join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v.get("case")?.as_str()?.to_string())
}

/// A link to run `id`'s report, or to its folder when it has none; its name alone when
/// the folder is not there (a sweep's CSV and charts copied without the runs).
fn run_link(id: &str, dir: &Path) -> String {
    let run = dir.join("runs").join(id);
    let target = if run.join(super::REPORT).is_file() {
        format!("runs/{id}/{}", super::REPORT)
    } else if run.is_dir() {
        format!("runs/{id}/")
    } else {
        return esc(id);
    };
    format!("<a href=\"{}\">{}</a>", esc(&target), esc(id))
}

fn knee_section(rows: &SweepRows, knee: Option<usize>, dir: &Path) -> String {
    let reference = rows
        .rows
        .first()
        .map(|r| rows.cell(r, "reference"))
        .unwrap_or("");
    let mut s =
        format!(
        "<p>Reference (the finest run, or the case's own when no resolution is varied): {}.</p>",
        if reference.is_empty() { "-".into() } else { run_link(reference, dir) }
    );
    match knee {
        Some(k) => {
            let r = &rows.rows[k];
            let _ = write!(
                s,
                "<p>Knee (the cheapest finished run without warnings whose mean and Hausdorff path errors are both within 1% of the specimen size L): <b>{}</b>, {} s, Hausdorff {} mm ({}% of L).</p>",
                run_link(rows.cell(r, "id"), dir),
                num(rows.number(r, "wall_s")),
                num(rows.number(r, "hausdorff_error_m").map(|v| 1e3 * v)),
                num(rows.number(r, "hausdorff_error_frac").map(|v| 100.0 * v))
            );
        }
        None => s.push_str("<p class=\"warn\">No finished run without warnings is within 1% of L of the reference: no knee.</p>"),
    }
    s
}

fn charts(dir: &Path) -> String {
    let mut s = String::new();
    for (k, (file, title)) in CHARTS.iter().enumerate() {
        let Ok(svg) = std::fs::read_to_string(dir.join(file)) else {
            continue;
        };
        let marks = svg.matches("<circle").count() + svg.matches("<polyline").count();
        let _ = write!(s, "<h3>{}</h3>", esc(title));
        s.push_str(&chart_figure(
            file.trim_end_matches(".svg"),
            &inline_svg(&svg, k),
            marks,
        ));
    }
    if s.is_empty() {
        s.push_str("<p class=\"none\">No chart in the sweep folder.</p>");
    }
    s
}

fn runs_table(rows: &SweepRows, knee: Option<usize>, dir: &Path) -> String {
    if rows.rows.is_empty() {
        return "<p class=\"none\">No readable sweep.csv.</p>".into();
    }
    let mm = |r: &[String], c: &str| num(rows.number(r, c).map(|v| 1e3 * v));
    let body: Vec<Vec<String>> = rows
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut id = run_link(rows.cell(r, "id"), dir);
            if Some(i) == knee {
                id.push_str(" (knee)");
            }
            vec![
                id,
                esc(rows.cell(r, "method")),
                mm(r, "size_tip_m"),
                mm(r, "increment_length_m"),
                esc(rows.cell(r, "rings")),
                esc(rows.cell(r, "load_time_factor")),
                format!(
                    "{} ({})",
                    esc(rows.cell(r, "status")),
                    esc(rows.cell(r, "reason"))
                ),
                num(rows.number(r, "wall_s")),
                esc(rows.cell(r, "triangles_max")),
                esc(rows.cell(r, "increments")),
                mm(r, "mean_error_m"),
                mm(r, "hausdorff_error_m"),
                num(rows.number(r, "peak_load_n")),
                esc(rows.cell(r, "warnings")),
            ]
        })
        .collect();
    format!(
        "<p class=\"note\">Every column of every run is in <a href=\"sweep.csv\">sweep.csv</a>.</p>{}",
        table(
            &["run", "method", "tip size [mm]", "da [mm]", "rings", "loading time x", "status", "wall [s]", "triangles", "increments", "mean error [mm]", "Hausdorff [mm]", "peak load [N]", "warnings"],
            &body
        )
    )
}

fn files(dir: &Path) -> String {
    let mut s = String::from("<ul>");
    let names = ["sweep.csv"].into_iter().chain(CHARTS.iter().map(|c| c.0));
    for f in names.filter(|f| dir.join(f).is_file()) {
        let _ = write!(s, "<li><a href=\"{f}\">{f}</a></li>");
    }
    if dir.join("runs").is_dir() {
        s.push_str("<li><a href=\"runs/\">runs/</a>: every run's full output</li>");
    }
    s.push_str("</ul>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_cells_keep_quoted_commas() {
        assert_eq!(
            csv_cells("a,\"b, c\",,\"d \"\"e\"\"\""),
            vec!["a", "b, c", "", "d \"e\""]
        );
    }

    #[test]
    fn knee_is_the_cheapest_clean_run_within_one_percent() {
        let rows = SweepRows::parse(
            "id,status,wall_s,mean_error_frac,hausdorff_error_frac,warnings\n\
             a,finished,20,0.001,0.009,\n\
             b,finished,5,0.001,0.02,\n\
             c,finished,4,0.001,0.002,\"too fast, K/U 9%\"\n\
             d,failed,3,0,0,\n\
             e,finished,9,0.002,0.008,\n",
        );
        assert_eq!(rows.knee(), Some(4));
    }

    #[test]
    fn inlined_charts_get_their_own_ids() {
        let s = inline_svg(
            "<?xml version=\"1.0\"?>\n<svg><clipPath id=\"c\"/><g clip-path=\"url(#c)\"/></svg>",
            3,
        );
        assert!(s.starts_with("<svg"));
        assert!(s.contains("id=\"s3-c\"") && s.contains("url(#s3-c)"));
    }
}
