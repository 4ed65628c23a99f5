//! The static start of the explicit mode (issue 5, item 1): iteration 0 begins at the
//! quasi-static state just below the first trigger instead of ramping up step by step.
//!
//! References:
//! - the explicit ramp-up itself: at the start time t* the state ramped up step by step and
//!   the static start state agree in strain energy, external work and load-point reaction
//!   to the dynamic part of the ramped state (its kinetic / strain ratio, below 1% here),
//!   and the energy balance of the explicit run resumed from the static start stays closed;
//! - the quasi-static mode: at the first trigger of the beam the body is elastic with no
//!   cohesive element (the notch tip), loaded slowly (kinetic / strain 0.3%), so the
//!   explicit trigger state is the static one: same load and same direction.
//!
//! ```text
//!   t = 0 ──(explicit steps)──► t*      state A
//!   static solve ──► u(t*), v(t*) ──►   state B = A up to the dynamics
//! ```

use crate::support;

use support::block::block_case;
use support::cases::case_dir;
use support::read_json;
use support::solver::reaction;

use tearpath::case::{Case, Method, STATIC_START_FRACTION};
use tearpath::propagate::{run, RunOptions};
use tearpath::solve::explicit::Solver;
use tearpath::solve::quasi_static::{set_static_state, trigger_stress, CohesiveStart, StaticField};

#[test]
fn static_start_state_equals_the_explicit_ramp_up_state() {
    let case = block_case(r#"{"end_time": 4e-3}"#);
    let out = tempfile::tempdir().unwrap();
    let meshed = tearpath::mesh::iteration::mesh_iteration(&case, &case.geometry, out.path())
        .expect("meshes");
    let mesh = &meshed.mesh;
    let end_time = case.solver.end_time.unwrap();
    let field = StaticField::solve(mesh, &case, end_time).expect("static solve");
    let reached = field
        .reach(STATIC_START_FRACTION * trigger_stress(&case))
        .expect("the notch tip is in tension");
    let t_star = reached.time;
    assert!(t_star > 4e-4 && t_star < end_time, "t* = {t_star}");

    // A: ramped up step by step.
    let mut a = Solver::new(mesh, &case).unwrap();
    a.run_until(t_star, 1000, &mut |_| false).unwrap();
    // B: the static start at A's time (A's last step may pass t* by less than dt).
    let mut b = Solver::new(mesh, &case).unwrap();
    let (u, v) = field.state_at(a.time());
    set_static_state(&mut b, &case, u, Some(v), a.time(), CohesiveStart::Keep).unwrap();

    assert!(a.steps() > 1000 && b.steps() == 0, "A stepped, B did not");
    let (ea, eb) = (a.energies(), b.energies());
    let dyn_part = ea.kinetic / ea.strain;
    eprintln!(
        "t* = {t_star:.4e} s: strain A {:.6e} B {:.6e} J, W_ext A {:.6e} B {:.6e} J, kinetic A {:.3e} B {:.3e} J (K/U of A {dyn_part:.2e})",
        ea.strain, eb.strain, ea.external_work, eb.external_work, ea.kinetic, eb.kinetic
    );
    eprintln!(
        "relative differences: strain {:.2e}, W_ext {:.2e}, kinetic {:.2e}; A took {} steps",
        (ea.strain - eb.strain) / ea.strain,
        (ea.external_work - eb.external_work) / ea.external_work,
        (ea.kinetic - eb.kinetic) / ea.kinetic,
        a.steps()
    );
    assert!(
        dyn_part < 0.01,
        "the ramp-up is quasi-static: K/U = {dyn_part}"
    );
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs());
    assert!(rel(ea.strain, eb.strain) < 0.01, "strain energy");
    assert!(
        rel(ea.external_work, eb.external_work) < 0.01,
        "external work"
    );
    let react = |s: &Solver| reaction(s, "top")[1];
    assert!(
        rel(react(&a), react(&b)) < 0.01,
        "reaction {} vs {}",
        react(&a),
        react(&b)
    );
    assert!(
        eb.balance_error < 1e-12,
        "B starts balanced: {}",
        eb.balance_error
    );

    // B resumed: the balance stays closed over the rest of the way to the trigger.
    b.run_until(1.1 * t_star, 1000, &mut |_| false).unwrap();
    let e = b.energies();
    assert!(
        e.balance_error < 0.005,
        "balance error {:.3}%",
        100.0 * e.balance_error
    );
}

#[test]
fn beam_first_trigger_from_the_static_start_is_the_quasi_static_one() {
    let dir = case_dir("beam_mixed_mode");
    let mut case = Case::from_file(&dir.join("case.json")).expect("valid case");
    case.propagation.max_increments = 1;
    case.solver.static_start = true;
    // the same mesh for both methods (the quasi-static mode skips gmsh's smoothing pass by
    // default): the comparison is of the two trigger computations, not of two meshes
    case.mesh.smoothing = Some(1);
    let out = tempfile::tempdir().unwrap();
    let s = run(&case, &out.path().join("ex"), &RunOptions::default()).expect("explicit run");
    assert!(s.static_start.is_some(), "{:?}", s.notes);
    case.solver.method = Method::QuasiStatic;
    run(&case, &out.path().join("qs"), &RunOptions::default()).expect("quasi-static run");
    let first = |m: &str| read_json(&out.path().join(m).join("path.json"))["increments"][0].clone();
    let (ex, qs) = (first("ex"), first("qs"));
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap();
    let (fe, fq) = (f(&ex, "load_force"), f(&qs, "load_force"));
    let (te, tq) = (f(&ex, "theta_p_deg"), f(&qs, "theta_p_deg"));
    eprintln!("beam first trigger: explicit F {fe:.5e} N theta_P {te:.3} deg; quasi-static F {fq:.5e} N theta_P {tq:.3} deg");
    // The explicit trigger is checked every 10 steps: the load passes the trigger by up to
    // 10 dt of loading, far below 1%.
    assert!((fe - fq).abs() < 0.01 * fq.abs(), "load {fe} vs {fq}");
    assert!((te - tq).abs() < 0.5, "theta_P {te} vs {tq} deg");
}
