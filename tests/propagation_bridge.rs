//! Static bridging of the explicit method (`solver.bridge`, issue 17 item 4) against the
//! full explicit march on the same case.
//!
//! Reference: the explicit run without the bridge, which marches through the whole load
//! rise between two triggers at the stable step. The bridge replaces that march after each
//! remesh by the secant equilibrium where the trigger ratio is 0.9 and marches the rest, so
//! the trigger must come at the load the march reaches it, and the direction chosen there
//! must be the march's.
//!
//! ```text
//!   beam_mixed_mode, static start, 4 increments
//!   increment 1: both runs identical (the bridge starts after the first remesh)
//!   increment 2-4: march ─► trigger (t, F_static, theta_P)
//!                   bridge ─► same trigger within the tolerances below
//! ```
//!
//! Tolerances: the first bridged trigger's load on its equilibrium state
//! (`static_load_force`, the load without the body's vibration) within 2% of the march's
//! (measured -0.73%), every later one within 5% (measured -2.87% on the fourth: the
//! vibration carried through the jump is frozen at its phase, so the two runs drift
//! apart); theta_P within 1 deg on all (measured 0.023 deg at most; the beam's own rings
//! differ from one another by 2-5 deg, README); the trigger time within 2%.

use crate::support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::Case;
use tearpath::propagate::{run, RunOptions, RunStatus};

/// The beam with the static start and 4 increments, bridged or not; its path.json and
/// summary.json.
fn beam(bridge: bool) -> (serde_json::Value, serde_json::Value) {
    let mut case = Case::from_file(&case_dir("beam_mixed_mode").join("case.json")).unwrap();
    case.solver.static_start = true;
    case.solver.bridge = bridge;
    case.propagation.max_increments = 4;
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the run");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    (
        read_json(&dir.join("path.json")),
        read_json(&dir.join("summary.json")),
    )
}

#[test]
fn bridged_beam_triggers_at_the_marched_load_and_direction() {
    let (march, march_s) = beam(false);
    let (bridged, bridged_s) = beam(true);
    let b = &bridged_s["bridge"];
    eprintln!("bridge: {b}");
    assert!(
        b["applied"].as_u64().unwrap() >= 1,
        "the bridge never jumped: {b}"
    );
    assert!(march_s.get("bridge").is_none());
    let steps = |s: &serde_json::Value| s["solver_steps"].as_u64().unwrap();
    eprintln!(
        "solver steps: march {}, bridged {}",
        steps(&march_s),
        steps(&bridged_s)
    );
    let inc_m = march["increments"].as_array().unwrap();
    let inc_b = bridged["increments"].as_array().unwrap();
    assert_eq!(inc_m.len(), inc_b.len());
    for (i, (m, b)) in inc_m.iter().zip(inc_b).enumerate() {
        let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap();
        let (fm, fb) = (f(m, "static_load_force"), f(b, "static_load_force"));
        let (tm, tb) = (f(m, "time"), f(b, "time"));
        let (am, ab) = (f(m, "theta_p_deg"), f(b, "theta_p_deg"));
        eprintln!(
            "increment {i}: load {fm:.5e} / {fb:.5e} N ({:+.3}%), time {tm:.5e} / {tb:.5e} s, \
             theta_P {am:.3} / {ab:.3} deg",
            100.0 * (fb - fm) / fm
        );
        let tol = if i <= 2 { 0.02 } else { 0.05 };
        assert!((fb - fm).abs() <= tol * fm.abs(), "increment {i}: load");
        assert!((tb - tm).abs() <= 0.02 * tm, "increment {i}: time");
        assert!((ab - am).abs() <= 1.0, "increment {i}: direction");
    }
}

/// The bridge is the linear elastic static state: a neo-Hookean case asking for it is
/// refused with the field named, and a case that does not say gets it off.
#[test]
fn bridge_is_refused_for_a_neo_hookean_body_and_off_by_default() {
    let path = case_dir("gelatin_tension").join("case.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let default = Case::from_json(&text, &path).expect("the case");
    assert!(!default.solver.bridge);
    let asked = text.replace("\"solver\": {", "\"solver\": {\"bridge\": true, ");
    let msg = Case::from_json(&asked, &path)
        .expect_err("refused")
        .to_string();
    assert!(msg.contains("solver.bridge"), "{msg}");
}
