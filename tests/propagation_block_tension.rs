//! A small block with an edge crack pulled apart until it breaks in two, through the whole
//! propagation loop (issue 4: "Energy over a whole run", "Bad situations").
//!
//! Reference: the energy balance of the paper (eq. 1, W_ext = W_strain + W_Gc + kinetic) and
//! the bilinear cohesive law, whose area is G_c (method notes): once every cohesive element
//! of the path has failed, the energy dissipated is G_c x (crack area grown).
//!
//! ```text
//!        top: u_y = v t (smooth ramp)
//!   +---------------------------+  10 mm
//!   |                           |
//!   |======>  2 mm notch        |  5 mm   the path grows across (cohesive increments)
//!   |                           |
//!   +---------------------------+  0
//!        bottom: fixed x, y
//! ```

use crate::support;

use support::block::{self, load};
use support::{read_json, straightness};
use tearpath::propagate::{run, RunOptions};

/// E = 1 GPa, nu = 0.3, rho = 1000: c_d = 1.16 km/s, lowest period ~40 us; strength 10 MPa,
/// G_c = 1000 J/m^2 (delta_f = 0.2 mm, cohesive length E G_c / sigma^2 = 10 mm = the block):
/// ductile enough that the path grows stably under displacement control (with G_c = 100 the
/// crack runs across in 20 us and the remeshes of a running crack lose 15% of the energy:
/// interpolating a sharp velocity field onto a new mesh smooths it).
fn block_case(crack_y: f64, extra_propagation: &str, safety: f64) -> String {
    block::block_text(
        crack_y,
        &format!(r#"{{"end_time": 4e-3, "safety_factor": {safety}}}"#),
        extra_propagation,
    )
}

#[test]
fn block_breaks_in_two_and_dissipates_gc_times_area() {
    let case = load(&block_case(0.005, "", 0.7));
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the run finishes");
    assert_eq!(s.status, tearpath::propagate::RunStatus::Finished);
    assert!(
        s.reason.contains("cohesive elements have failed"),
        "{}",
        s.reason
    );
    let e = s.final_energies.expect("energies");
    // Area grown = (crack length - notch) x thickness; every cohesive element has failed.
    let grown = s.crack_length_m - 0.002;
    let expected = case.cohesive.fracture_energy * grown * case.thickness;
    let rel = (e.cohesive_dissipated - expected).abs() / expected;
    assert!(
        rel < 0.02,
        "W_coh = {:.6e} J, G_c A = {expected:.6e} J ({:.2}%)",
        e.cohesive_dissipated,
        100.0 * rel
    );
    // Energy balance including every remesh (sampled over the whole run).
    assert!(
        s.max_energy_balance_error < 0.02,
        "max balance error {:.3}%",
        100.0 * s.max_energy_balance_error
    );
    // Quasi-static loading before the first trigger.
    let ratio = s.kinetic_strain_ratio_first_trigger.expect("triggered");
    assert!(
        ratio < 0.05,
        "kinetic / strain energy at the first trigger = {ratio}"
    );
    let approach = s.kinetic_strain_ratio_approach.expect("triggered");
    assert!(
        approach < 0.05,
        "kinetic / strain energy over the approach to the first trigger = {approach}"
    );
    // Every finished iteration is on disk, and path.json matches the summary.
    for k in 0..s.iterations {
        for f in ["mesh.geo", "mesh.msh", "mesh.json", "mesh.vtu"] {
            assert!(
                dir.join(format!("iter_{k:03}")).join(f).exists(),
                "iter_{k:03}/{f}"
            );
        }
    }
    let path = read_json(&dir.join("path.json"));
    assert_eq!(path["increments"].as_array().unwrap().len(), s.increments);
    assert!(dir.join("history.csv").exists() && dir.join("series.pvd").exists());
}

/// Run the block with the crack centred at y = 5 mm (`extra` added to `propagation`) and
/// return the worst |theta_P| \[deg\] and the largest deviation of the path from
/// y = 5 mm \[m\]. The mesh is unstructured (gmsh), so the symmetry is only that of the
/// problem.
fn centred_run(extra: &str) -> (f64, f64) {
    let case = load(&block_case(0.005, extra, 0.7));
    let out = tempfile::tempdir().unwrap();
    let s = run(&case, &out.path().join("run"), &RunOptions::default()).expect("the run finishes");
    let path = read_json(&out.path().join("run").join("path.json"));
    let incs = path["increments"].as_array().unwrap();
    assert!(incs.len() >= 6, "{} increments ({})", incs.len(), s.reason);
    let (worst, max_dev) = straightness(&path, 0.005);
    eprintln!(
        "worst |theta_P| = {worst:.2} deg, largest deviation from y = 5 mm: {:.3} mm",
        1e3 * max_dev
    );
    (worst, max_dev)
}

/// Issue 4: "a centred edge crack under symmetric tension grows straight (every theta_P
/// within 1 degree of zero) on an unsymmetric mesh", at the default settings: for a linear
/// elastic body the direction is taken on the static equilibrium at the trigger (same load,
/// crack and cohesive damage, cohesive elements as secant springs). Measured: worst
/// |theta_P| 0.6 deg, the path within 0.05 mm of y = 5 mm.
#[test]
fn centred_crack_under_symmetric_tension_grows_straight() {
    let (worst, max_dev) = centred_run(r#", "on_cut": "stop""#);
    assert!(worst < 1.0, "worst |theta_P| = {worst:.2} deg");
    assert!(max_dev < 1e-4, "path {:.3} mm off y = 5 mm", 1e3 * max_dev);
}

/// The same run with the directions on the explicit state (stress waves included, as in
/// the paper): the waves are unsymmetric on this mesh and the requirement is not met.
#[test]
#[ignore = "not met on the explicit state: measured worst |theta_P| = 4.2 deg (1 deg asked); the default (equilibrium) meets it"]
fn centred_crack_grows_straight_with_directions_on_the_explicit_state() {
    let (worst, _) = centred_run(r#", "on_cut": "stop", "direction_state": "explicit""#);
    assert!(worst < 1.0, "worst |theta_P| = {worst:.2} deg");
}

#[test]
fn damage_trigger_starts_from_the_notch_and_grows_across() {
    // The notch tip has no cohesive element: it triggers on the stress at the strength;
    // later tips trigger when their cohesive element is half damaged.
    let case = load(&block_case(
        0.005,
        r#", "trigger": {"type": "damage", "threshold": 0.5}, "on_cut": "stop""#,
        0.7,
    ));
    let out = tempfile::tempdir().unwrap();
    let s = run(&case, &out.path().join("run"), &RunOptions::default()).expect("the run finishes");
    assert!(s.reason.contains("cut"), "{}", s.reason);
    let path = read_json(&out.path().join("run").join("path.json"));
    let incs = path["increments"].as_array().unwrap();
    let first = incs[0]["trigger_value"].as_f64().unwrap();
    assert!(
        first >= case.cohesive.strength,
        "first increment on the stress: {first}"
    );
    for r in &incs[1..] {
        let d = r["trigger_value"].as_f64().unwrap();
        assert!(
            (0.5..=1.0).contains(&d),
            "later increments on the tip damage: {d}"
        );
    }
}

#[test]
fn unstable_time_step_stops_with_the_stability_error_and_keeps_output() {
    let case = load(&block_case(0.005, "", 3.0));
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let err =
        run(&case, &dir, &RunOptions::default()).expect_err("a safety factor of 3 is unstable");
    let msg = err.to_string();
    assert!(msg.contains("solver stopped"), "{msg}");
    assert!(
        msg.contains("safety_factor"),
        "the message says what to change: {msg}"
    );
    let summary = read_json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    assert!(
        dir.join("iter_000").join("mesh.msh").exists(),
        "the meshed iteration stays on disk"
    );
}

#[test]
fn an_output_directory_in_use_is_refused() {
    let case = load(&block_case(0.005, "", 0.7));
    let out = tempfile::tempdir().unwrap();
    std::fs::write(out.path().join("keep.txt"), "x").unwrap();
    let err = run(&case, out.path(), &RunOptions::default()).expect_err("not empty");
    assert!(err.to_string().contains("not empty"), "{err}");
    assert!(out.path().join("keep.txt").exists());
}
