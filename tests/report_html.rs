//! The report a run and a sweep leave (issue 18): `DIR/report.html`, one self-contained page.
//!
//! ```text
//!   tearpath run  gelatin | beam        ─► report.html (finished)      ┐
//!   gelatin, time step 1.5x the limit   ─► report.html (failed)        │ each: strict HTML,
//!   gelatin, stopped after 2 increments ─► report.html (interrupted)   │ every link's target
//!   tearpath sweep gelatin, 2 runs      ─► report.html (the sweep's)   ┘ on disk, no network,
//!                                                                        every chart with data,
//!   then headless Chromium loads each page: rendered, every chart drawn, no script error
//! ```
//!
//! References: the run's own files. A chart's points must be the data's (the load chart has
//! one point per `history.csv` row up to the thinning limit, and one per increment at the
//! triggers); a link must name a file the run wrote; the page must stay under its stated
//! size for the beam ([`tearpath::output::report::PAGE_LIMIT`], 5 MB).
//!
//! The browser part needs `chromium` (`.ci/run` installs it from Debian); where it is
//! absent outside CI the part is skipped with the reason printed. Under CI (`CI` set) its
//! absence fails the test, so CI really loads the pages.

use crate::support;

#[path = "support/html.rs"]
mod html;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use tearpath::case::Case;
use tearpath::output::report::{PAGE_LIMIT, REPORT};
use tearpath::propagate::{self, Event, Flow, Observer, RunOptions, RunStatus};

fn case_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("cases/{name}/case.json"))
}

/// `tearpath run CASE --out DIR` with stderr piped (not a terminal): exit code, stderr.
fn run_cli(case: &Path, out: &Path) -> (i32, String) {
    support::cli::exit_and_stderr(
        support::cli::command()
            .arg("run")
            .arg(case)
            .arg("--out")
            .arg(out),
    )
}

/// The page, checked: strict HTML, nothing loaded from elsewhere, every relative link and
/// anchor resolves, every chart has points. Returns the page's elements and its text.
fn check_page(dir: &Path) -> (Vec<html::Element>, String) {
    let file = dir.join(REPORT);
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let els = html::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let ids: Vec<&str> = els.iter().filter_map(|e| e.attr("id")).collect();
    let mut seen = std::collections::BTreeSet::new();
    for id in &ids {
        assert!(seen.insert(*id), "id {id} twice");
    }
    for e in &els {
        for k in ["src", "href"] {
            let Some(v) = e.attr(k) else { continue };
            assert!(
                !v.contains("://") && !v.starts_with("//"),
                "<{}> loads {v} from elsewhere",
                e.name
            );
            assert!(
                e.name != "script" && e.name != "link",
                "no external scripts or styles"
            );
            if let Some(anchor) = v.strip_prefix('#') {
                assert!(
                    ids.contains(&anchor),
                    "link to #{anchor}, which is not on the page"
                );
            } else if !v.starts_with("data:") {
                assert!(
                    dir.join(v).exists(),
                    "link to {v}, which is not in {}",
                    dir.display()
                );
            }
        }
    }
    for e in els
        .iter()
        .filter(|e| e.name == "figure" && e.has_class("chart"))
    {
        let n: usize = e.attr("data-points").unwrap().parse().unwrap();
        assert!(n > 0, "chart {:?} without data", e.attr("id"));
    }
    (els, text)
}

fn chart<'a>(els: &'a [html::Element], id: &str) -> Option<&'a html::Element> {
    els.iter().find(|e| e.attr("id") == Some(id))
}

fn points(els: &[html::Element], id: &str) -> usize {
    chart(els, id)
        .unwrap_or_else(|| panic!("chart {id} is on the page"))
        .attr("data-points")
        .unwrap()
        .parse()
        .unwrap()
}

fn read_json(p: &Path) -> Value {
    support::read_json(p)
}

/// The report of a finished paper case: its sections, its charts against the run's data,
/// the iteration strip, the size limit; `tearpath report DIR` rebuilds the same page.
fn finished_case_report(name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, stderr) = run_cli(&case_file(name), &out);
    assert_eq!(code, 0, "{stderr}");
    // stderr is a pipe here: the per-increment lines, and no progress bar
    assert!(stderr.contains("increment   1"), "{stderr}");
    assert!(
        !stderr.contains('\r') && !stderr.contains('\u{1b}'),
        "no bar or terminal escapes when stderr is not a terminal: {stderr:?}"
    );
    let (els, text) = check_page(&out);
    assert!(
        text.len() < PAGE_LIMIT,
        "{name}: {} bytes, over {PAGE_LIMIT}",
        text.len()
    );
    let path = read_json(&out.join("path.json"));
    let n_inc = path["increments"].as_array().unwrap().len();
    let rows = std::fs::read_to_string(out.join("history.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let max = tearpath::output::report::charts::MAX_POINTS;
    // the load chart: the history (every row, or thinned to at most `max` keeping each
    // slice's extremes), plus the triggers (and their equilibrium states)
    let lower = if rows <= max { rows } else { max / 2 };
    let p = points(&els, "chart-load_displacement");
    assert!(
        p >= lower + n_inc && p <= rows.min(max) + 2 * n_inc,
        "{p} points, {rows} rows"
    );
    assert_eq!(points(&els, "chart-directions"), 2 * n_inc);
    for id in [
        "chart-energies",
        "chart-balance",
        "chart-crack_length",
        "chart-wall",
        "chart-trigger",
    ] {
        assert!(points(&els, id) > 0, "{id}");
    }
    for s in [
        "summary",
        "warnings",
        "path",
        "iterations",
        "loads",
        "energies",
        "directions",
        "wall",
        "settings",
        "files",
    ] {
        assert!(
            els.iter()
                .any(|e| e.name == "section" && e.attr("id") == Some(s)),
            "section {s}"
        );
    }
    // the final drawing: the path polyline and the mesh; a frame per iteration drawn
    assert!(els
        .iter()
        .any(|e| e.name == "polyline" && e.has_class("path")));
    let frames = els.iter().filter(|e| e.has_class("frame")).count();
    let iters = read_json(&out.join("summary.json"))["iterations"]
        .as_u64()
        .unwrap() as usize;
    assert!(
        frames >= 2.min(iters) && frames <= iters,
        "{frames} frames of {iters}"
    );
    assert!(text.contains("href=\"series.pvd\"") && text.contains("href=\"iter_000/mesh.vtu\""));
    // rebuilt from the files alone: the same page
    std::fs::remove_file(out.join(REPORT)).unwrap();
    let (code, stderr) =
        support::cli::exit_and_stderr(support::cli::command().arg("report").arg(&out));
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read_to_string(out.join(REPORT)).unwrap(), text);
    browser_check(&out, name);
    println!(
        "{name}: report {} bytes, {frames} frames, {} charts",
        text.len(),
        els.iter().filter(|e| e.has_class("chart")).count()
    );
}

#[test]
fn report_of_the_gelatin_tear() {
    finished_case_report("gelatin_tension");
}

#[test]
fn report_of_the_mixed_mode_beam_stays_under_its_size_limit() {
    finished_case_report("beam_mixed_mode");
}

/// A run past the time-step limit fails (tests/sweep_studies_*: 1.5x stops on the energy
/// blow-up); its report says so and shows what it has.
#[test]
fn report_of_a_failed_run_says_it_failed() {
    let dir = tempfile::tempdir().unwrap();
    let mut raw = read_json(&case_file("gelatin_tension"));
    raw["solver"]["safety_factor"] = 1.5.into();
    let case = dir.path().join("case.json");
    std::fs::write(&case, raw.to_string()).unwrap();
    let out = dir.path().join("run");
    let (code, stderr) = run_cli(&case, &out);
    assert_ne!(code, 0, "{stderr}");
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    let (els, text) = check_page(&out);
    assert!(els
        .iter()
        .any(|e| e.has_class("status") && e.has_class("failed")));
    assert!(
        chart(&els, "stopped").is_some(),
        "the page says the run stopped"
    );
    let reason = tearpath::output::report::page::esc(summary["reason"].as_str().unwrap());
    assert!(text.contains(&reason), "the reason is shown: {reason}");
    browser_check(&out, "failed run");
}

struct StopAfter(usize);

impl Observer for StopAfter {
    fn event(&mut self, event: &Event<'_>) -> Flow {
        match event {
            Event::Increment { count, .. } if *count >= self.0 => Flow::Stop,
            _ => Flow::Continue,
        }
    }
}

/// A run stopped after 2 increments (as by Ctrl-C): its report says it was interrupted and
/// how to go on, and charts the two increments.
#[test]
fn report_of_an_interrupted_run_says_how_to_resume() {
    let dir = tempfile::tempdir().unwrap();
    let case = Case::from_file(&case_file("gelatin_tension")).unwrap();
    let s =
        propagate::run_with(&case, dir.path(), &RunOptions::default(), &mut StopAfter(2)).unwrap();
    assert_eq!(s.status, RunStatus::Interrupted);
    let (els, text) = check_page(dir.path());
    assert!(els
        .iter()
        .any(|e| e.has_class("status") && e.has_class("interrupted")));
    assert!(text.contains("--resume"), "the page says how to go on");
    assert_eq!(points(&els, "chart-directions"), 2 * s.increments);
    browser_check(dir.path(), "interrupted run");
}

/// The first and last `<DataArray>` text under `<Points>` of a VTU: its points (x, y) \[m\].
fn vtu_points(file: &Path) -> Vec<[f64; 2]> {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let points = &text[text.find("<Points>").expect("a <Points> block")..];
    let body = &points[points.find('>').unwrap() + 1..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
    let v: Vec<f64> = body
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    v.chunks_exact(3).map(|c| [c[0], c[1]]).collect()
}

/// A run with a tool (`cases/wedge_symmetric_gelatin`, a rigid wedge driven into gelatin):
/// the tool is drawn wherever the run draws the body, at the time of what is drawn.
///
/// ```text
///   series.pvd  part 0 iter_k/fields.vtu ─┐ same time t_k
///               part 1 iter_k/tools.vtu  ─┘ the wedge's outline at t_k
///   history.csv wedge_depth_m(t)          the solver's record of the tool's travel
///   report.html one polygon.tool in the final figure and in each frame; the force chart
/// ```
///
/// Reference: the history's depth column, which the solver writes from the tool's offset
/// as it steps: the outline in `tools.vtu` at t_k must have travelled that depth along the
/// tool's axis (interpolated between the two history rows around t_k, within 0.1% of the
/// travel between them), and keep its shape (every vertex moved by the same offset, 1e-12 m).
#[test]
fn report_of_a_tool_run_draws_the_tool() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, stderr) = run_cli(&case_file("wedge_symmetric_gelatin"), &out);
    // exit 5: the run's energy verdict (docs/tools.md, the remesh inside the tool); the
    // files are complete either way, which is what this test reads
    assert!(code == 0 || code == 5, "exit {code}: {stderr}");
    let case = Case::from_file(&case_file("wedge_symmetric_gelatin")).unwrap();
    let tool = &case.tools[0];
    let start = tool.outline_at(0.0);
    // series.pvd: a tools.vtu at the time of each fields.vtu
    let pvd = std::fs::read_to_string(out.join("series.pvd")).unwrap();
    let sets: Vec<(f64, String, String)> = pvd
        .lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| {
            let get = |k: &str| {
                l.split(&format!("{k}=\""))
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .to_string()
            };
            (get("timestep").parse().unwrap(), get("part"), get("file"))
        })
        .collect();
    let fields: Vec<_> = sets.iter().filter(|s| s.1 == "0").collect();
    let tools: Vec<_> = sets.iter().filter(|s| s.1 == "1").collect();
    assert!(!fields.is_empty());
    assert_eq!(fields.len(), tools.len(), "{pvd}");
    let h = support::history(&out.join("history.csv"));
    let (time, depth) = (&h["time_s"], &h[&format!("{}_depth_m", tool.name)]);
    for (f, t) in fields.iter().zip(&tools) {
        assert_eq!(f.0, t.0, "{pvd}");
        assert_eq!(Path::new(&f.2).parent(), Path::new(&t.2).parent());
        let pts = vtu_points(&out.join(&t.2));
        assert_eq!(pts.len(), start.len());
        let d = [pts[0][0] - start[0][0], pts[0][1] - start[0][1]];
        for (p, q) in pts.iter().zip(&start) {
            assert!(
                (p[0] - q[0] - d[0]).abs() < 1e-12 && (p[1] - q[1] - d[1]).abs() < 1e-12,
                "{}: the outline keeps its shape",
                t.2
            );
        }
        let travel = d[0] * tool.axis[0] + d[1] * tool.axis[1];
        // the rows around t_k (the last two when the run stopped at its last trigger,
        // before its next row: the tool then moves at its constant velocity)
        let j = time
            .iter()
            .position(|&x| x >= t.0)
            .unwrap_or(time.len() - 1)
            .max(1);
        let i = j - 1;
        let s = if time[j] > time[i] {
            (t.0 - time[i]) / (time[j] - time[i])
        } else {
            0.0
        };
        let recorded = depth[i] + s * (depth[j] - depth[i]);
        assert!(
            (travel - recorded).abs() <= 1e-3 * (depth[j] - depth[i]).abs() + 1e-12,
            "{}: outline travelled {travel} m, history says {recorded} m at t = {} s",
            t.2,
            t.0
        );
    }
    // every iteration's mesh.svg draws the tool
    let iters = read_json(&out.join("summary.json"))["iterations"]
        .as_u64()
        .unwrap() as usize;
    for k in 0..iters {
        let svg = std::fs::read_to_string(out.join(format!("iter_{k:03}/mesh.svg"))).unwrap();
        assert_eq!(
            svg.matches("class=\"tool\"").count(),
            1,
            "iter_{k:03}/mesh.svg"
        );
    }
    // the report: the tool in the final figure and in each frame, its force chart
    let (els, text) = check_page(&out);
    let drawn = els
        .iter()
        .filter(|e| e.name == "polygon" && e.has_class("tool"))
        .inspect(|e| assert_eq!(e.attr("data-tool"), Some(tool.name.as_str())))
        .count();
    let frames = els.iter().filter(|e| e.has_class("frame")).count();
    assert!(frames >= 1);
    assert_eq!(drawn, frames + 1, "the final figure and every frame");
    assert!(points(&els, "chart-tool_force") > 10);
    assert!(
        text.contains(&format!("tool {}", tool.name)),
        "the legend names the tool"
    );
    browser_check(&out, "tool run");
}

/// A sweep of two runs (the gelatin, explicit and quasi-static): its page inlines the
/// sweep's charts, names the knee and links each run's own report.
#[test]
fn report_of_a_sweep_links_every_run() {
    let dir = tempfile::tempdir().unwrap();
    let grid = dir.path().join("grid.json");
    std::fs::write(&grid, r#"{"method": ["quasi_static"]}"#).unwrap();
    let out = dir.path().join("sweep");
    let (code, stderr) = support::cli::exit_and_stderr(
        support::cli::command()
            .args(["sweep"])
            .arg(case_file("gelatin_tension"))
            .arg("--out")
            .arg(&out)
            .arg("--grid")
            .arg(&grid)
            .args(["--jobs", "1"]),
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        !stderr.contains('\r') && !stderr.contains('\u{1b}'),
        "{stderr:?}"
    );
    let (els, text) = check_page(&out);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let ids: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 2, "{csv}");
    for id in &ids {
        let link = format!("runs/{id}/{REPORT}");
        assert!(
            els.iter().any(|e| e.attr("href") == Some(link.as_str())),
            "{link}"
        );
        check_page(&out.join("runs").join(id));
    }
    for c in ["chart-speed_accuracy", "chart-paths"] {
        assert!(points(&els, c) > 0, "{c}");
    }
    assert!(text.contains("Knee"));
    // rebuilt from the sweep's files alone: the same page
    std::fs::remove_file(out.join(REPORT)).unwrap();
    let (code, stderr) =
        support::cli::exit_and_stderr(support::cli::command().arg("report").arg(&out));
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read_to_string(out.join(REPORT)).unwrap(), text);
    browser_check(&out, "sweep");
}

/// The sweeps stored in the repository (`cases/<case>/sweep/<preset>/`, the figures of
/// docs/studies.md; `scripts/sweep_all.sh` writes them) each have their page, valid
/// (links, charts with data), current (`tearpath report` on a copy of the folder builds the
/// same bytes), and naming the knee that the sweep command printed in `table.txt` when it
/// ran (an independent record: the page recomputes the knee from `sweep.csv`).
#[test]
fn stored_sweeps_have_current_pages() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut n = 0;
    for case in std::fs::read_dir(&root).unwrap() {
        let sweeps = case.unwrap().path().join("sweep");
        let Ok(list) = std::fs::read_dir(&sweeps) else {
            continue;
        };
        for d in list {
            let d = d.unwrap().path();
            let stored = std::fs::read_to_string(d.join(REPORT))
                .unwrap_or_else(|e| panic!("{}: {e} (run scripts/sweep_all.sh)", d.display()));
            let (els, _) = check_page(&d);
            // a copy under the same folder name (the page names its folder)
            let tmp = tempfile::tempdir().unwrap();
            let copy = tmp.path().join(d.file_name().unwrap());
            std::fs::create_dir(&copy).unwrap();
            for f in std::fs::read_dir(&d).unwrap() {
                let f = f.unwrap().path();
                if f.file_name().unwrap() != REPORT {
                    std::fs::copy(&f, copy.join(f.file_name().unwrap())).unwrap();
                }
            }
            let (code, stderr) =
                support::cli::exit_and_stderr(support::cli::command().arg("report").arg(&copy));
            assert_eq!(code, 0, "{}: {stderr}", d.display());
            let rebuilt = std::fs::read_to_string(copy.join(REPORT)).unwrap();
            assert!(
                rebuilt == stored,
                "{}: the stored page is not what `tearpath report` builds from the folder",
                d.display()
            );
            let table = std::fs::read_to_string(d.join("table.txt")).unwrap();
            if let Some(knee) = table
                .lines()
                .find_map(|l| l.strip_prefix("knee ("))
                .and_then(|l| l.split("): ").nth(1))
                .and_then(|l| l.split(' ').next())
            {
                let at = stored.find("id=\"knee\"").expect("a knee section");
                let section = &stored[at..stored[at..]
                    .find("</section>")
                    .map_or(stored.len(), |e| at + e)];
                assert!(
                    section.contains(knee),
                    "{}: table.txt's knee {knee} is not the page's",
                    d.display()
                );
            }
            assert!(els.iter().any(|e| e.has_class("chart")), "{}", d.display());
            n += 1;
        }
    }
    assert!(n >= 10, "{n} stored sweeps");
}

/// Chromium, or why not.
fn chromium() -> Result<PathBuf, String> {
    for name in ["chromium", "chromium-headless-shell", "chromium-browser"] {
        for d in std::env::var("PATH").unwrap_or_default().split(':') {
            let p = Path::new(d).join(name);
            if p.is_file() {
                return Ok(p);
            }
        }
    }
    Err("no chromium on PATH (.ci/run installs Debian's)".into())
}

/// Load `dir/report.html` in headless Chromium and read the DOM after its script ran: the
/// page rendered, every chart has a size on screen and marks, no script error, nothing
/// logged as a console error.
fn browser_check(dir: &Path, what: &str) {
    let browser = match chromium() {
        Ok(b) => b,
        Err(why) if std::env::var_os("CI").is_none() => {
            println!("browser check of the {what} report skipped: {why}");
            return;
        }
        Err(why) => panic!("CI must load the report in a browser: {why}"),
    };
    let profile = tempfile::tempdir().unwrap();
    let page = std::fs::canonicalize(dir.join(REPORT)).unwrap();
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=3000",
            "--window-size=1200,900",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{what}: chromium failed: {log}");
    let body = dom
        .find("<body")
        .map(|i| &dom[i..dom[i..].find('>').map_or(dom.len(), |j| i + j)])
        .unwrap_or_else(|| panic!("{what}: no <body> in the DOM: {dom:.400}"));
    assert!(
        body.contains("data-rendered=\"yes\""),
        "{what}: the page's script did not run: {body}"
    );
    assert!(
        !body.contains("data-errors"),
        "{what}: script errors: {body}"
    );
    let charts = body
        .split("data-charts=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or_else(|| panic!("{what}: no chart count: {body}"));
    let (drawn, total) = charts.split_once('/').unwrap();
    assert!(
        total != "0" && drawn == total,
        "{what}: {charts} charts drawn"
    );
    for line in log.lines().filter(|l| l.contains("CONSOLE")) {
        assert!(
            !line.contains("Uncaught") && !line.contains(":ERROR:"),
            "{what}: console: {line}"
        );
    }
    println!("{what}: chromium drew {charts} charts");
}
