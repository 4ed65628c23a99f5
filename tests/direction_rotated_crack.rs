//! Sign and frame conventions of the direction criterion: both signs of K_II and a crack
//! that does not run along +x.
//!
//! Reference: the exact near-tip Williams field (K_I, K_II; `sif::williams_aux`, Anderson,
//! Fracture Mechanics, 3rd ed., Tables 2.1-2.2, plane strain) written in a crack frame
//! rotated by alpha from the global axes and sampled directly (no mesh), so the only
//! error is the criterion's own (angle step 0.5 deg, least-squares refinement over
//! +-10 deg: at most 0.07 deg on this field, `criterion` module doc). The sigma_norm
//! maximum must be the maximum-tangential-stress angle (Erdogan and Sih 1963) and the
//! admissible SED minimum Sih's angle, both measured from the crack direction,
//! counter-clockwise positive, with K_II > 0 kinking to negative angles and K_II < 0 to
//! positive ones (method notes, "Convention"). Tolerance 0.2 deg.
//!
//! This is the situation of the beam (case A) from the diagonal part of its path onwards:
//! the crack heads up and to the right (alpha = 50-75 deg) and K_II < 0 (it is told to
//! turn counter-clockwise, towards the vertical). alpha = 180 deg and -100 deg check the
//! other quadrants.

use tearpath::case::Propagation;
use tearpath::fem::material::Lame;
use tearpath::tip::criterion::{choose_direction, DirectionSettings};
use tearpath::tip::lefm::{min_sed_angle, mts_angle};
use tearpath::tip::sif::{williams_aux, Mode};

use crate::support;

const E: f64 = 14.2e9;
const NU: f64 = 0.35;

fn settings() -> Propagation {
    Propagation {
        increment_length: 1e-3,
        trigger_radius: 1e-3,
        // Wider than the paper's +-70.5 deg: the pure-mode-II SED angle is 84.3 deg.
        ..support::direction::ring_settings(vec![1e-3, 2e-3], 100.0)
    }
}

/// The Williams field [s_xx, s_yy, s_xy, W] in global axes at `p` for a tip at `tip` whose
/// crack runs along the direction at `alpha` \[rad\]; `None` on the crack faces' side
/// beyond +-179 deg (never sampled with a +-100 deg range).
fn williams_global(k1: f64, k2: f64, tip: [f64; 2], alpha: f64, p: [f64; 2]) -> Option<[f64; 4]> {
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let mu = E / (2.0 * (1.0 + NU));
    let (sa, ca) = alpha.sin_cos();
    let d = [p[0] - tip[0], p[1] - tip[1]];
    // Local coordinates: x1 along the crack, x2 = x1 rotated +90 deg.
    let x1 = ca * d[0] + sa * d[1];
    let x2 = -sa * d[0] + ca * d[1];
    let (r, theta) = (x1.hypot(x2), x2.atan2(x1));
    if theta.abs() > 179f64.to_radians() {
        return None;
    }
    let a1 = williams_aux(Mode::I, r, theta, Lame { lambda, mu });
    let a2 = williams_aux(Mode::II, r, theta, Lame { lambda, mu });
    let s: Vec<f64> = (0..3)
        .map(|i| k1 * a1.stress[i] + k2 * a2.stress[i])
        .collect();
    let g = |i: usize, j: usize| k1 * a1.grad[i][j] + k2 * a2.grad[i][j];
    let (e11, e22, e12) = (g(0, 0), g(1, 1), 0.5 * (g(0, 1) + g(1, 0)));
    let w = 0.5 * (s[0] * e11 + s[1] * e22 + 2.0 * s[2] * e12);
    // sigma_global = R sigma_local R^T, R = [[ca, -sa], [sa, ca]].
    let sxx = ca * ca * s[0] - 2.0 * sa * ca * s[2] + sa * sa * s[1];
    let syy = sa * sa * s[0] + 2.0 * sa * ca * s[2] + ca * ca * s[1];
    let sxy = sa * ca * (s[0] - s[1]) + (ca * ca - sa * sa) * s[2];
    Some([sxx, syy, sxy, w])
}

#[test]
fn both_signs_of_k_ii_on_a_rotated_crack_give_the_closed_form_angles() {
    let tip = [0.18, 0.08];
    let k = 1.0e6; // Pa sqrt(m)
    let mut worst: f64 = 0.0;
    for alpha_deg in [0.0, 58.0, 75.0, 180.0, -100.0] {
        let alpha = f64::to_radians(alpha_deg);
        let dir = [alpha.cos(), alpha.sin()];
        for beta_deg in [-75.0, -45.0, -15.0, 0.0, 15.0, 45.0, 75.0] {
            let beta = f64::to_radians(beta_deg);
            let (k1, k2) = (k * beta.cos(), k * beta.sin());
            let field = |p: [f64; 2], _h: i8| williams_global(k1, k2, tip, alpha, p);
            let d = choose_direction(&field, tip, dir, &DirectionSettings::new(&settings()));
            let t_mts = mts_angle(k1, k2).to_degrees();
            let t_sed = min_sed_angle(k1, k2, NU).to_degrees();
            // K_II < 0 turns counter-clockwise (positive), K_II > 0 clockwise.
            assert!(
                k2 == 0.0 || t_mts.signum() == -k2.signum(),
                "closed form sign: K_II {k2:e}, MTS {t_mts}"
            );
            for t in &d.theta_norm_deg {
                let t = t.unwrap_or(f64::INFINITY);
                worst = worst.max((t - t_mts).abs());
                assert!(
                    (t - t_mts).abs() < 0.2,
                    "alpha {alpha_deg} deg, atan(K_II/K_I) {beta_deg} deg: sigma_norm \
                     maximum {t} deg, MTS {t_mts} deg ({d:?})"
                );
            }
            for t in &d.theta_sed_deg {
                let t = t.unwrap_or(f64::INFINITY);
                worst = worst.max((t - t_sed).abs());
                assert!(
                    (t - t_sed).abs() < 0.2,
                    "alpha {alpha_deg} deg, atan(K_II/K_I) {beta_deg} deg: SED minimum \
                     {t} deg, Sih {t_sed} deg ({d:?})"
                );
            }
        }
    }
    println!("worst angle error {worst:.3} deg");
}
