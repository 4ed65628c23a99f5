//! A run that goes to its end can still be wrong, and then it says so (issue 12, item 6):
//! each reproduction of the issue on the gelatin case, run by the binary.
//!
//! ```text
//!   gelatin, E = 1e300 Pa       -> energy balance error 95%   -> "failed", exit 5
//!   gelatin, no moving load     -> "nothing loads", "no increment"            (exit 0)
//!   gelatin, end_time = 1e300 s -> "sampled 1 time(s)" before the first trigger (exit 0)
//!   gelatin, rings of 50 mm     -> "outside the body" before the run           (exit 0)
//!   gelatin as it is            -> no warning, exit 0
//! ```
//!
//! Reference: the energy balance W_ext = U + K + D_coh + D_damp (error 0.6% on the gelatin
//! as it is); the limits of `tearpath::propagate::verdict` (warn 2%, fail 10%).

use std::path::Path;

use crate::support;

use support::cli::{command, exit_and_stderr};

/// Run the gelatin case edited by `edit` into `dir/out`: exit code, stderr, summary.
fn run(dir: &Path, edit: impl Fn(&mut serde_json::Value)) -> (i32, String, serde_json::Value) {
    let mut v = support::cases::json("gelatin_tension");
    edit(&mut v);
    let case = dir.join("case.json");
    std::fs::write(&case, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = dir.join("out");
    let (code, stderr) = exit_and_stderr(command().arg("run").arg(&case).arg("--out").arg(&out));
    let summary = support::read_json(&out.join("summary.json"));
    (code, stderr, summary)
}

fn warnings(s: &serde_json::Value) -> Vec<String> {
    s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

fn has(s: &serde_json::Value, needle: &str) -> bool {
    warnings(s).iter().any(|w| w.contains(needle))
}

#[test]
fn an_absurd_modulus_breaks_the_energy_balance_and_fails_the_run() {
    let t = tempfile::tempdir().unwrap();
    let (code, stderr, s) = run(t.path(), |v| v["material"]["young_modulus"] = 1e300.into());
    assert_eq!(code, 5, "{stderr}");
    assert_eq!(s["status"], "failed");
    assert!(
        s["reason"].as_str().unwrap().contains("energy balance"),
        "{s}"
    );
    assert!(
        has(&s, "energy balance error reached"),
        "{:?}",
        warnings(&s)
    );
    assert!(stderr.contains("energy balance error reached"), "{stderr}");
    // every file is there all the same
    support::read_json(&t.path().join("out/path.json"));
}

#[test]
fn a_body_nothing_loads_is_named_and_so_is_the_missing_increment() {
    let t = tempfile::tempdir().unwrap();
    let (code, stderr, s) = run(t.path(), |v| {
        let loads = v["loads"].as_array_mut().unwrap();
        loads.retain(|l| l["type"] == "fixed");
    });
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(s["increments"], 0);
    assert!(has(&s, "nothing loads the body"), "{:?}", warnings(&s));
    assert!(has(&s, "no increment"), "{:?}", warnings(&s));
}

#[test]
fn a_load_programme_sampled_once_is_named() {
    let t = tempfile::tempdir().unwrap();
    let (code, stderr, s) = run(t.path(), |v| v["solver"]["end_time"] = 1e300.into());
    assert_eq!(code, 0, "{stderr}");
    assert!(s["samples_before_first_trigger"].as_u64().unwrap() < 10);
    assert!(has(&s, "sampled"), "{:?}", warnings(&s));
}

#[test]
fn rings_larger_than_the_body_allows_are_named_before_the_run() {
    let t = tempfile::tempdir().unwrap();
    let (_, stderr, s) = run(t.path(), |v| {
        v["propagation"]["ring_radii"] = serde_json::json!([0.01, 0.02, 0.05]);
        v["propagation"]["max_increments"] = 1.into();
    });
    assert!(has(&s, "outside the body"), "{:?} {stderr}", warnings(&s));
}

#[test]
fn the_gelatin_as_it_is_gets_no_remark() {
    let t = tempfile::tempdir().unwrap();
    let (code, stderr, s) = run(t.path(), |_| {});
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(s["status"], "finished");
    assert!(warnings(&s).is_empty(), "{:?}", warnings(&s));
    assert!(s["max_energy_balance_error"].as_f64().unwrap() < 0.02);
}
