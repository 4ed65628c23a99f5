//! Energy of a free vibration, and the stability limit of the explicit step.
//!
//! ```text
//!   x = 0 fixed |=============================| free     rollers on top and bottom
//!   u_x(X, 0) = a sin(pi X / 2L)   (first mode of the fixed-free bar), v = 0
//! ```
//! Central differences conserve E_strain + E_kin of a linear free vibration up to
//! O((omega dt)^2) (Belytschko, Liu and Moran, sec. 6.2): within 0.5 % over 10 periods
//! T = 4 L / c_d at the default safety factor 0.7. Above the stability limit
//! (dt > 2 / omega_max) the highest mode grows by a factor > 1 per step: the run must be
//! stopped with the stability error, and no state handed out.
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;
use tearpath::Error;

fn bar(safety: f64) -> (tearpath::mesh::Mesh, Solver, f64) {
    let (l, h) = (1.0, 0.1);
    let m = rectangle(&RectSpec::new(l, h, 40, 4));
    let mat = linear(1e9, 0.3, 1000.0);
    let c = case(
        l,
        h,
        0.01,
        mat,
        any_law(),
        vec![
            fixed("left", &[X]),
            fixed("top", &[Y]),
            fixed("bottom", &[Y]),
        ],
        |s| s.safety_factor = safety,
    );
    let mut s = Solver::new(&m, &c).unwrap();
    set_initial(
        &mut s,
        &m.nodes,
        |p| [1e-4 * (std::f64::consts::FRAC_PI_2 * p[0] / l).sin(), 0.0],
        |_| [0.0; 2],
    );
    (m, s, 4.0 * l / mat.wave_speed())
}

#[test]
fn free_vibration_conserves_energy_over_ten_periods() {
    let (_m, mut s, period) = bar(0.7);
    let e0 = s.energies();
    assert!(e0.strain > 0.0 && e0.kinetic == 0.0);
    let mut worst: f64 = 0.0;
    let mut min_strain = f64::INFINITY;
    while s.time() < 10.0 * period {
        for _ in 0..10 {
            s.step().unwrap();
        }
        let e = s.energies();
        worst = worst.max(((e.strain + e.kinetic) / e0.strain - 1.0).abs());
        min_strain = min_strain.min(e.strain / e0.strain);
    }
    assert!(worst < 0.005, "largest relative energy error {worst}");
    // it did vibrate: the strain energy went (nearly) to zero at quarter periods
    assert!(min_strain < 0.05, "min strain energy fraction {min_strain}");
}

#[test]
fn step_above_the_stability_limit_is_stopped_with_the_stability_error() {
    let (_m, mut s, period) = bar(2.5);
    let mut err = None;
    while s.time() < 10.0 * period {
        if let Err(e) = s.step() {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("the unstable run was not stopped");
    match &e {
        Error::Solver { message, hint, .. } => {
            assert!(
                message.contains("unstable") || message.contains("NaN"),
                "{message}"
            );
            assert!(hint.contains("safety_factor"), "{hint}");
        }
        other => panic!("expected Error::Solver, got {other}"),
    }
    assert!(
        s.state().is_err(),
        "a failed solver must not hand out its state"
    );
    assert!(s.step().is_err());
    // it was caught early, before the state became garbage
    assert!(s.time() < 2.0 * period, "caught only at t = {}", s.time());
}

#[test]
fn dense_cohesive_interfaces_are_stable_at_the_default_safety_factor() {
    // interfaces every second cell column: the interface nodes carry two cohesive
    // elements each (above and below) plus the contact penalty; the step estimate must
    // gather that stiffness per node
    let (l, h) = (0.3, 0.1);
    let mut spec = RectSpec::new(l, h, 30, 10);
    spec.interfaces = (1..15).map(|k| 2 * k).collect();
    let m = rectangle(&spec);
    let c = case(
        l,
        h,
        0.01,
        linear(1e10, 0.3, 1000.0),
        law(1e6, 100.0, 0.01, 1.0, 10.0),
        vec![fixed("left", &[X, Y])],
        |_| {},
    );
    let mut s = Solver::new(&m, &c).unwrap();
    assert!(s.stable_step().dt_cohesive.is_some());
    // a smooth initial velocity, small enough to stay elastic
    set_initial(&mut s, &m.nodes, |_| [0.0; 2], |p| [0.0, 0.01 * (p[0] / l)]);
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        s.step().unwrap();
        worst = worst.max(s.energies().balance_error);
    }
    assert!(s.cohesive_damage().iter().all(|&d| d == 0.0));
    assert!(worst < 0.05, "energy balance error up to {worst}");
}
