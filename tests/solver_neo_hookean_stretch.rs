//! Neo-Hookean strip stretched to 50 % in plane strain, laterally traction-free: the
//! nominal stress from the run matches the closed form within 1 %.
//!
//! ```text
//!   u_x = 0 |====================| <- u_x(t) = V ramp(t) up to 0.5 L   (top, bottom free)
//!   (left)  |                    |    corner (0, 0): u_y = 0
//! ```
//! Homogeneous deformation F = diag(l1, l2, 1) (plane strain, F_33 = 1), with
//! P = mu (F - F^-T) + lambda ln J F^-T (Bonet and Wood, sec. 6.4.3):
//!   P_22 = mu (l2 - 1/l2) + lambda ln(l1 l2) / l2 = 0   (lateral traction free; solved for
//!                                                         l2 by bisection in the test)
//!   P_11 = mu (l1 - 1/l1) + lambda ln(l1 l2) / l1        (nominal stress = R_x / (H t)).
//! The loading lasts 150 transit times of the dilatational wave, so it is quasi-static.
use crate::support;

use support::solver::*;
use tearpath::case::MaterialModel;
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

#[test]
fn uniaxial_stretch_to_fifty_percent_matches_the_closed_form() {
    let (l, h, t) = (1.0, 0.2, 0.01);
    let mut m = rectangle(&RectSpec::new(l, h, 10, 2));
    let mat = material(MaterialModel::NeoHookean, 1e4, 0.3, 1.0);
    let t_load = 150.0 * l / mat.wave_speed();
    let ramp = 0.5 * t_load;
    // u(t_load) = V (t_load - ramp / 2) = 0.5 L
    let v = 0.5 * l / (t_load - 0.5 * ramp);
    let c = uniaxial_case(&mut m, (l, h, t), mat, v, ramp);
    let mut s = Solver::new(&m, &c).unwrap();
    let right = m.group("right").unwrap().nodes.clone();
    let top = m.group("top").unwrap().nodes.clone();
    let mut last = (0.0, 0.0, 0.0);
    while s.time() < t_load {
        s.step().unwrap();
        let ux = s.displacement()[2 * right[0] as usize];
        let rx = reaction(&s, "right")[0];
        let uy_top: f64 = top
            .iter()
            .map(|&i| s.displacement()[2 * i as usize + 1])
            .sum::<f64>()
            / top.len() as f64;
        last = (ux, rx, uy_top);
    }
    let (ux, rx, uy) = last;
    let l1 = 1.0 + ux / l;
    assert!((l1 - 1.5).abs() < 0.01, "stretch {l1}");
    let (l2, p11) = neo_hookean_uniaxial(mat.lambda(), mat.mu(), l1);
    let p_run = rx / (h * t);
    assert!(
        (p_run / p11 - 1.0).abs() < 0.01,
        "nominal stress {p_run} Pa, closed form {p11} Pa"
    );
    let l2_run = 1.0 + uy / h;
    assert!(
        (l2_run / l2 - 1.0).abs() < 0.01,
        "lateral stretch {l2_run}, closed form {l2}"
    );
    // and the element stress is the Cauchy stress of that state: s_xx = P_11 l1 / J
    let sxx = s.element_stress(7)[0];
    let want = p11 * l1 / (l1 * l2);
    assert!(
        (sxx / want - 1.0).abs() < 0.01,
        "Cauchy s_xx {sxx} vs {want}"
    );
}
