//! The tool cases `cases/wedge_symmetric_gelatin` and `cases/needle_bevel_gelatin` run as
//! a user runs them, up to and through their first tear increment.
//!
//! ```text
//!        | tool (rigid), driven down at 10 mm/s
//!        v
//!   +----+----+   gelatin 8 x 15 mm, 1 mm pre-cut at the top centre
//!   |    |    |   bottom fixed
//! ```
//!
//! Physics checked, on the history before the first trigger (one mesh, no remesh): the
//! energy balance W_tool = strain + kinetic + penalty (+ friction) within 2% (the solver's
//! balance, `docs/tools.md`), and an insertion force that resists (positive) and grows
//! with depth; for the needle (friction 0.2) also over the whole run, the remesh included,
//! within 2%, the issue's target (0.38% measured since a node entering the tool from behind
//! counts its depth from its entry, `fem/contact.rs`; 4.2% before), with a friction
//! dissipation that the balance carries. `summary.json`'s per-tool figures are checked
//! against the run's own files: the peak insertion force is the largest
//! `TOOL_axial_force_n` of `history.csv` (at its depth), and the tear's deflection (the
//! angle from the tool's axis to the chord from the pre-cut tip to the final tip,
//! `docs/outputs.md`) is, for the wedge's one straight increment from a pre-cut along the
//! axis, the increment's theta_P of `path.json`. What the runs do not reach (the wedge's
//! tear staying on the axis, the balance across the wedge's remesh) is stated in
//! `docs/tools.md` with the figures measured.
use crate::support;

use std::collections::HashMap;

use support::cases::case_path;
use support::cli::{command, exit_and_stderr};

/// What a run left: its history's columns up to the first crack growth (`before`), the
/// whole history, `summary.json` and `path.json`.
struct Run {
    before: HashMap<String, Vec<f64>>,
    all: HashMap<String, Vec<f64>>,
    summary: serde_json::Value,
    path: serde_json::Value,
}

fn read_json(p: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("readable")).expect("JSON")
}

/// Runs case `name` (module doc).
fn run_case(name: &str, tool: &str) -> Run {
    let out = std::env::temp_dir().join(format!(
        "tearpath_cases_tools_{name}_{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let (code, err) = exit_and_stderr(
        command()
            .arg("run")
            .arg(case_path(name))
            .arg("--out")
            .arg(&out),
    );
    // The wedge's remesh after the first trigger breaks the energy balance (11.9%,
    // docs/tools.md, Limits: the mapped strain energy rises 8.6%), and the run's verdict
    // then fails it (exit 5, every file written); what this test checks for the wedge is
    // the insertion before that trigger.
    assert!(
        code == 0 || (code == 5 && err.contains("energy balance error reached")),
        "{name}: exit {code}: {err}"
    );
    let h = support::history(&out.join("history.csv"));
    let summary = read_json(&out.join("summary.json"));
    let path = read_json(&out.join("path.json"));
    let _ = std::fs::remove_dir_all(&out);
    let a0 = h["crack_length_m"][0];
    let n = h["crack_length_m"].iter().take_while(|&&a| a == a0).count();
    assert!(n > 10, "{name}: {n} samples before the first increment");
    let depth = &h[&format!("{tool}_depth_m")];
    assert!(depth[n - 1] > 0.0);
    let all = h.clone();
    let mut before = h;
    for v in before.values_mut() {
        v.truncate(n);
    }
    Run {
        before,
        all,
        summary,
        path,
    }
}

/// The largest balance error over the samples once the tool's work reached 5% of its
/// peak (before, both sides of the balance are round-off).
fn worst_balance(h: &HashMap<String, Vec<f64>>) -> f64 {
    let w = &h["tool_work_j"];
    let peak = w.iter().copied().fold(0.0, f64::max);
    w.iter()
        .zip(&h["energy_balance_error"])
        .filter(|(w, _)| **w >= 0.05 * peak)
        .map(|(_, e)| *e)
        .fold(0.0, f64::max)
}

fn check_balance_and_force(name: &str, tool: &str, h: &HashMap<String, Vec<f64>>) {
    let worst = worst_balance(h);
    assert!(
        worst < 0.02,
        "{name}: balance error {worst} before the first increment"
    );
    let f = &h[&format!("{tool}_axial_force_n")];
    let n = f.len();
    assert!(
        f[n - 1] > 0.0,
        "{name}: the body resists the tool: {}",
        f[n - 1]
    );
    assert!(
        f[n - 1] > 2.0 * f[n / 2],
        "{name}: the insertion force grows with depth: {} N at half the time, {} N at the trigger",
        f[n / 2],
        f[n - 1]
    );
}

#[test]
fn wedge_symmetric_gelatin_inserts_with_a_balanced_energy() {
    let run = run_case("wedge_symmetric_gelatin", "wedge");
    let h = &run.before;
    check_balance_and_force("wedge", "wedge", h);
    assert_eq!(h["friction_dissipated_j"].last().copied(), Some(0.0));
    check_peak_force(&run, "wedge");
    check_one_increment_deflection(&run);
}

/// `summary.json`'s `tools[0]` peak insertion force against `history.csv` (module doc).
fn check_peak_force(run: &Run, tool: &str) {
    let t = &run.summary["tools"][0];
    assert_eq!(t["name"], tool, "{t}");
    let f = &run.all[&format!("{tool}_axial_force_n")];
    let d = &run.all[&format!("{tool}_depth_m")];
    let (k, peak) = f
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::MIN), |b, (i, v)| if v > b.1 { (i, v) } else { b });
    let num = |key: &str| t[key].as_f64().unwrap_or_else(|| panic!("{key}: {t}"));
    assert!(peak > 0.0);
    assert!(
        (num("peak_axial_force_n") - peak).abs() <= 1e-12 * peak,
        "peak {} N, history {peak} N",
        num("peak_axial_force_n")
    );
    assert_eq!(num("depth_at_peak_axial_m"), d[k]);
    assert_eq!(num("final_depth_m"), *d.last().unwrap());
}

/// For one straight increment from a pre-cut along the tool's axis, the tear's deflection
/// of `summary.json` is the increment's theta_P of `path.json` (module doc).
fn check_one_increment_deflection(run: &Run) {
    let t = &run.summary["tools"][0];
    let incs = run.path["increments"].as_array().expect("increments");
    assert_eq!(incs.len(), 1, "the case grows one increment");
    let theta = incs[0]["theta_p_deg"].as_f64().unwrap();
    let dev = t["tear_deflection_deg"]
        .as_f64()
        .expect("tear_deflection_deg");
    assert!(
        (dev - theta).abs() < 1e-6,
        "deflection {dev} deg, theta_P of the increment {theta} deg"
    );
}

#[test]
fn needle_bevel_gelatin_inserts_and_tears_with_a_balanced_energy() {
    let run = run_case("needle_bevel_gelatin", "needle");
    let (h, n) = (&run.all, run.before["time_s"].len());
    assert!(
        n < h["time_s"].len(),
        "the tear grew: {n} samples, all before it"
    );
    check_balance_and_force("needle", "needle", &run.before);
    check_peak_force(&run, "needle");
    let whole = worst_balance(h);
    assert!(
        whole < 0.02,
        "needle: balance error {whole} over the whole run"
    );
    // friction on the faces dissipates, and the balance above carries it
    let fr = h["friction_dissipated_j"].last().copied().unwrap();
    let w = h["tool_work_j"].last().copied().unwrap();
    assert!(
        fr > 0.01 * w,
        "needle: friction dissipated {fr} J of the tool's {w} J"
    );
}
