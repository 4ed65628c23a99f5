//! A bar in 1-D strain under an end traction settles (with damping) at the static
//! solution, and the energy balance closes with the traction work and the damping work.
//!
//! ```text
//!   u_x = 0 |====================| -> traction sigma (ramped, then held)
//!   (left)  rollers top and bottom (u_y = 0): 1-D strain, modulus lambda + 2 mu
//! ```
//! Static: u_x(L) = sigma L / (lambda + 2 mu); reaction at the left end = -sigma H t.
//! Energy: W_ext = E_strain + E_kin + W_damp within 1 %; at rest E_strain =
//! sigma u_x(L) H t / 2, and the work of the ramped load lies between that (slow ramp) and
//! twice that (sudden load), the excess dissipated by damping.
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::case::Load;
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

#[test]
fn end_traction_settles_at_the_static_solution_with_a_closed_energy_balance() {
    let (l, h, t) = (1.0, 0.1, 0.01);
    let m = rectangle(&RectSpec::new(l, h, 20, 2));
    let mat = linear(1e9, 0.3, 1000.0);
    let c_d = mat.wave_speed();
    let sigma = 1e6;
    let period = 4.0 * l / c_d;
    let c = case(
        l,
        h,
        t,
        mat,
        any_law(),
        vec![
            fixed("left", &[X]),
            fixed("top", &[Y]),
            fixed("bottom", &[Y]),
            Load::Traction {
                boundary: "right".into(),
                traction: [sigma, 0.0],
                ramp_time: period,
            },
        ],
        // about critical damping of the first mode, omega_1 = 2 pi / period
        |s| s.damping = 2.0 * std::f64::consts::PI / period,
    );
    let mut s = Solver::new(&m, &c).unwrap();
    let mut worst: f64 = 0.0;
    while s.time() < 15.0 * period {
        s.step().unwrap();
        if s.steps() % 20 == 0 {
            worst = worst.max(s.energies().balance_error);
        }
    }
    let modulus = mat.lambda() + 2.0 * mat.mu();
    let want = sigma * l / modulus;
    let right = m.group("right").unwrap();
    for &n in &right.nodes {
        let ux = s.displacement()[2 * n as usize];
        assert!((ux / want - 1.0).abs() < 0.01, "u_x = {ux}, static {want}");
    }
    let r = reaction(&s, "left");
    assert!(
        (r[0] / (-sigma * h * t) - 1.0).abs() < 0.01,
        "reaction {}",
        r[0]
    );
    let e = s.energies();
    assert!(worst < 0.01, "energy balance error up to {worst}");
    assert!((e.strain / (0.5 * sigma * want * h * t) - 1.0).abs() < 0.01);
    // between the quasi-static 1/2 sigma u A (slow ramp) and sigma u A (sudden load)
    let w = e.external_work / (sigma * want * h * t);
    assert!(w > 0.5 && w < 1.0, "W_ext / (sigma u A) = {w}");
    assert!(e.damping_work > 0.0 && e.kinetic < 1e-3 * e.strain);
}
