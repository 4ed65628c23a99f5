//! The tool case `cases/wedge_symmetric_gelatin` run as a user runs it, up to and through
//! its first tear increment.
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
//! with depth. What the run does not reach (the tear staying on the axis, the balance
//! across the remesh) and why there is no needle case yet are stated in `docs/tools.md`
//! with the figures measured.
mod support;

use std::collections::HashMap;

use support::cases::case_path;
use support::cli::{command, exit_and_stderr};

/// `history.csv` of a finished run as columns by header name.
fn history(dir: &std::path::Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("history.csv")).expect("history.csv");
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: HashMap<String, Vec<f64>> = names.iter().map(|n| (n.clone(), vec![])).collect();
    for l in lines {
        for (n, v) in names.iter().zip(l.split(',')) {
            cols.get_mut(n).unwrap().push(v.parse().unwrap());
        }
    }
    cols
}

/// Runs case `name`; returns its history's columns up to the first crack growth.
fn run_to_first_increment(name: &str, tool: &str) -> HashMap<String, Vec<f64>> {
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
    // The remesh after the first trigger breaks the energy balance (89%, docs/tools.md:
    // new crack faces inside the tool), and the run's verdict then fails it (exit 5, every
    // file written); what this test checks is the insertion before that trigger.
    assert!(
        code == 0 || (code == 5 && err.contains("energy balance error reached")),
        "{name}: exit {code}: {err}"
    );
    let mut h = history(&out);
    let _ = std::fs::remove_dir_all(&out);
    let a0 = h["crack_length_m"][0];
    let n = h["crack_length_m"].iter().take_while(|&&a| a == a0).count();
    for v in h.values_mut() {
        v.truncate(n);
    }
    assert!(n > 10, "{name}: {n} samples before the first increment");
    let depth = &h[&format!("{tool}_depth_m")];
    assert!(depth[n - 1] > 0.0);
    h
}

fn check_balance_and_force(name: &str, tool: &str, h: &HashMap<String, Vec<f64>>) {
    let w = &h["tool_work_j"];
    let err = &h["energy_balance_error"];
    let peak = w.iter().copied().fold(0.0, f64::max);
    let worst = w
        .iter()
        .zip(err)
        .filter(|(w, _)| **w >= 0.05 * peak)
        .map(|(_, e)| *e)
        .fold(0.0, f64::max);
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
    let h = run_to_first_increment("wedge_symmetric_gelatin", "wedge");
    check_balance_and_force("wedge", "wedge", &h);
    assert_eq!(h["friction_dissipated_j"].last().copied(), Some(0.0));
}
