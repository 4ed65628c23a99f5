//! Ring-sampled direction against the closed-form kink angles from the K's computed on the
//! same mesh (issue 5 target: "ring-sampled direction within 2 degrees of the closed-form
//! angle from the computed K's"), and against the ring angles of the exact field.
//!
//! References: maximum tangential stress (Erdogan and Sih 1963) and minimum strain energy
//! density (Sih 1974) angles, `lefm::mts_angle` / `min_sed_angle`, evaluated with the
//! K_I, K_II of the interaction integral (`sif::interaction_integral`) of the same static
//! solution; the exact stress of the inclined crack in an infinite plate (Westergaard,
//! `support::sif::westergaard_stress`), sampled on the same rings by the same criterion.
//! The ring criterion (`criterion::choose_direction`, paper eqs. 3-5) samples the
//! SPR-recovered stress of the FE solution.
//!
//! ```text
//!        ^ sigma
//!   +---------------+     central crack 2a, a = 10 mm, at beta to x, plate L = 40 a,
//!   |      / tip 1  |     h_tip = a / 200 = 0.05 mm (pipeline mesh, gmsh 4.8.4)
//!   |     / beta    |     beta = 45 deg: K_I = K_II, T-stress = -sigma cos(2 beta) = 0
//!   |tip 0/___      |     beta = 30 deg: T = -sigma / 2
//!   +---------------+
//!        v sigma
//! ```
//!
//! The closed forms hold for the K field alone (r -> 0). On a ring of finite radius r the
//! exact field also has the T-stress and the O(sqrt(r)) terms, and its sigma_norm maximum
//! moves away from the MTS angle: for the exact field at beta = 45 deg by +0.5 deg per 1% of
//! r / a (+1.8 deg at r = 0.04 a, +3.3 deg at 0.08 a), at beta = 30 deg by +1.3 deg already
//! at r = 0.001 a and +4 deg at 0.01 a (the T-stress term); the SED minimum moves much less
//! (under 0.5 deg up to 0.32 a at 45 deg; +0.8 deg at 0.001 a, +2.1 deg at 0.01 a at 30 deg).
//! So the 2-deg target against the K-only closed forms can be met only where the K field
//! dominates the rings.
//!
//! With the T-stress (`Sif::t_stress`, point-force interaction integral on the same
//! solution) the closed forms can be taken for the K + T field on the ring's own radius:
//! the generalized maximum tangential stress angle (GMTS, Smith, Ayatollahi and Pavier 2001,
//! `lefm::gmts_angle` at r_c = the ring radius) for the sigma_norm maxima and the
//! minimum of the K + T field's strain energy density (`lefm::kt_min_sed_angle`) for
//! the SED minima. The K + T field still leaves out the O(sqrt(r)) terms: for the exact
//! field at 45 deg (T = 0) they alone move the sigma_norm maximum by +0.93 deg at 4 h and
//! +3.78 deg at 20 h; at 30 deg the exact field's rings stay within 1.32 deg of the K + T
//! closed forms on every ring from 4 to 20 h (sigma_norm -0.05 to -1.23 deg, SED -0.31 to
//! -1.32 deg, off by the most at 20 h).
//!
//! Asserted (rings as multiples of h_tip, the paper's +-70.5 deg range, 0.5 deg step):
//! - `ring_directions_match_the_closed_form_angles_of_the_computed_k` (ring sets):
//!   - beta = 45 deg, rings 4, 6, 8 h (r = 0.02-0.04 a), both tips: sigma_norm-only
//!     theta_P within 2 deg of the MTS angle and SED-only theta_P within 2 deg of the
//!     min-SED angle, both from the computed K's;
//!   - every beta, rings 4-8 h and 10, 15, 20 h, both tips: the FE theta_P within 2 deg of
//!     the exact field's theta_P on the same rings (the sampling and discretisation error);
//! - `ring_directions_against_the_k_plus_t_closed_forms_ring_by_ring` (each ring alone,
//!   4, 5, 6, 7, 8, 10, 12, ..., 20 h, both tips):
//!   - beta = 30 deg: the sigma_norm maximum within 2 deg of the GMTS angle of the computed
//!     K_I, K_II, T at r = that ring, on every ring (measured: at most 1.13 deg; against
//!     the K-only MTS angle the same rings are 5.01-11.26 deg off), and the SED minimum within
//!     2 deg of the K + T-field SED minimum on every ring (measured: at most 1.96 deg, at
//!     20 h on tip 1, where the exact field itself is 1.27 deg off: a thin margin; against
//!     the K-only min-SED angle the same rings are 1.43-4.69 deg off);
//!   - beta = 45 deg: the SED minimum within 2 deg of the K + T closed form on every ring
//!     (measured: at most 0.90 deg); the sigma_norm maximum within 2 deg of GMTS (= MTS
//!     here, T ~ 0) on rings 4-8 h only (measured: at most 1.79 deg); from 10 h on it is
//!     2.22-3.66 deg off, as the exact field is (2.16-3.78 deg): the O(sqrt(r)) terms,
//!     which no K + T closed form contains;
//!   - every beta and ring: the FE ring angle within 2 deg of the exact field's on the same
//!     ring (measured: at most 0.95 deg sigma_norm, 1.38 deg SED).
//!
//! Printed only (not reliably within 2 deg, so not asserted): the ring angles extrapolated
//! to r -> 0 by a least-squares line in sqrt(r) over the rings 4-20 h, against the K-only
//! closed forms. sigma_norm against MTS: -1.37 and -2.28 deg (45 deg, tips 0 and 1),
//! +1.65 and +2.18 deg (30 deg); the exact field's rings give -1.46 to -1.47 and +1.76 to
//! +1.79 deg (the O(r) terms bias a line in sqrt(r)). SED against min SED: -0.71, -0.20 deg
//! (45 deg), +0.28, -0.16 deg (30 deg); the exact field gives +0.12 to +0.13 and +1.27 to
//! +1.30 deg, so the FE's small figures at 30 deg are partly a cancellation of errors.
//! Also printed: the case-default rings 1, 2, 3 h, which cut the first elements around the
//! tip (SED minima there were measured up to 27 deg off per ring, theta_P 7-10 deg;
//! sigma_norm up to 6 deg per ring), and the beta = 30 deg ring sets against the K-only
//! closed forms (6-10 deg off: the T-stress effect above).

use crate::support;

use std::path::Path;

use support::sif::{
    inclined_crack_plate, inclined_sizes, lame, solve_tension, westergaard_stress, NU,
};
use tearpath::case::{Criterion, Propagation};
use tearpath::fem::material::Lame;
use tearpath::fem::values::linear_element_value;
use tearpath::mesh::iteration::Meshed;
use tearpath::tip::criterion::{choose_direction, DirectionSettings};
use tearpath::tip::lefm::mts_angle;
use tearpath::tip::recovery::RecoveredField;
use tearpath::tip::sif::interaction_integral;

fn settings(criterion: Criterion, radii: Vec<f64>) -> Propagation {
    Propagation {
        increment_length: radii[0],
        criterion,
        ..support::direction::ring_settings(radii, 70.5)
    }
}

/// Half-length of the crack \[m\] and tip size h \[m\] (module doc).
const A: f64 = 0.01;
const H_TIP: f64 = A / 200.0;

/// The inclined crack at `beta_deg` meshed in `dir`, its static solution under 1 MPa and
/// its element values `[s_xx, s_yy, s_xy, W]`.
fn solved_plate(beta_deg: f64, dir: &Path) -> (Meshed, Vec<f64>, Vec<[f64; 4]>) {
    let l = 40.0 * A;
    let (lambda, mu) = lame();
    let sizes = inclined_sizes(A, H_TIP);
    let meshed = inclined_crack_plate(l, A, beta_deg, sizes, dir);
    let mesh = &meshed.mesh;
    let u = solve_tension(&format!("beta {beta_deg}"), mesh, 1.0e6, l);
    let elem = (0..mesh.triangles.len())
        .map(|t| linear_element_value(mesh, Lame { lambda, mu }, &u, t))
        .collect();
    (meshed, u, elem)
}

/// The exact stress of the inclined crack at `beta_deg` in the frame of tip 1 (tip at
/// (a, 0), crack along -x), as a field sampler.
fn exact_field(beta_deg: f64) -> impl Fn([f64; 2], i8) -> Option<[f64; 4]> {
    let (sb, cb) = beta_deg.to_radians().sin_cos();
    let remote = [sb * sb, cb * cb, sb * cb];
    let (_, mu) = lame();
    move |p: [f64; 2], _side: i8| Some(westergaard_stress(p, A, remote, mu, NU))
}

#[test]
fn ring_directions_match_the_closed_form_angles_of_the_computed_k() {
    let a = A;
    let h = H_TIP;
    let (lambda, mu) = lame();
    let mut failures = Vec::new();
    for beta in [45.0f64, 30.0] {
        let (sb, cb) = beta.to_radians().sin_cos();
        // Remote stress in either tip's frame (x1 along the crack out of that tip).
        let remote = [sb * sb, cb * cb, sb * cb];
        let exact = exact_field(beta);
        // The exact field's rings reproduce its own K's closed form at a tiny radius.
        let tiny = choose_direction(
            &exact,
            [a, 0.0],
            [1.0, 0.0],
            &DirectionSettings::new(&settings(Criterion::SigmaNorm, vec![1e-7 * a])),
        );
        let mts_exact = mts_angle(remote[1], remote[2]).to_degrees();
        assert!(
            (tiny.theta_p_deg - mts_exact).abs() < 0.1,
            "exact field at r = 1e-7 a: {} vs MTS {mts_exact}",
            tiny.theta_p_deg
        );
        let dir = tempfile::tempdir().unwrap();
        let (meshed, u, elem) = solved_plate(beta, dir.path());
        let mesh = &meshed.mesh;
        let field = RecoveredField::new(mesh, &elem);
        for (t, tip) in mesh.tips.iter().enumerate() {
            let sif = interaction_integral(mesh, &u, Lame { lambda, mu }, tip, 0.4 * a).expect("K");
            let (t_mts, t_sed) = (sif.mts_angle_deg(), sif.min_sed_angle_deg());
            println!(
                "beta {beta} tip {t}: K_I {:.4e}, K_II {:.4e}: MTS {t_mts:.2} deg, min SED {t_sed:.2} deg",
                sif.k1, sif.k2
            );
            for (label, mult, vs_closed, vs_exact) in [
                ("1-3 h", [1.0, 2.0, 3.0], false, false),
                ("4-8 h", [4.0, 6.0, 8.0], beta == 45.0, true),
                ("10-20 h", [10.0, 15.0, 20.0], false, true),
            ] {
                let radii: Vec<f64> = mult.iter().map(|m| m * h).collect();
                for (criterion, closed) in [(Criterion::SigmaNorm, t_mts), (Criterion::Sed, t_sed)]
                {
                    let set = settings(criterion, radii.clone());
                    let d = choose_direction(
                        &field,
                        tip.position,
                        tip.direction,
                        &DirectionSettings::new(&set),
                    );
                    let de = choose_direction(
                        &exact,
                        [a, 0.0],
                        [1.0, 0.0],
                        &DirectionSettings::new(&set),
                    );
                    let per_ring: Vec<Option<f64>> = match criterion {
                        Criterion::Sed => d.theta_sed_deg.clone(),
                        _ => d.theta_norm_deg.clone(),
                    };
                    let (e_closed, e_exact) =
                        (d.theta_p_deg - closed, d.theta_p_deg - de.theta_p_deg);
                    println!(
                        "  rings {label} {criterion:?}: theta_P {:.2} deg; - closed form {e_closed:+.2}, \
                         - exact-field rings {e_exact:+.2} (exact - closed {:+.2}); per ring - closed {:?}",
                        d.theta_p_deg,
                        de.theta_p_deg - closed,
                        per_ring
                            .iter()
                            .map(|x| x.map(|v| ((v - closed) * 100.0).round() / 100.0))
                            .collect::<Vec<_>>()
                    );
                    if (vs_closed || vs_exact) && d.fallback.is_some() {
                        failures.push(format!(
                            "beta {beta} tip {t} rings {label} {criterion:?}: {:?}",
                            d.fallback
                        ));
                    }
                    if vs_closed && e_closed.abs() >= 2.0 {
                        failures.push(format!(
                            "beta {beta} tip {t} rings {label} {criterion:?}: theta_P {:.2} vs closed form {closed:.2} deg",
                            d.theta_p_deg
                        ));
                    }
                    if vs_exact && e_exact.abs() >= 2.0 {
                        failures.push(format!(
                            "beta {beta} tip {t} rings {label} {criterion:?}: theta_P {:.2} vs exact-field rings {:.2} deg",
                            d.theta_p_deg, de.theta_p_deg
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Rings of the per-ring comparison, in tip sizes h (module doc).
const RING_MULTS: [f64; 11] = [4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0];

/// Least-squares line y = c0 + c1 x through the points; returns c0.
fn intercept(x: &[f64], y: &[f64]) -> f64 {
    let m = x.len() as f64;
    let (sx, sy) = (x.iter().sum::<f64>(), y.iter().sum::<f64>());
    let sxx: f64 = x.iter().map(|v| v * v).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    (sxx * sy - sx * sxy) / (m * sxx - sx * sx)
}

#[test]
fn ring_directions_against_the_k_plus_t_closed_forms_ring_by_ring() {
    let (lambda, mu) = lame();
    let radii: Vec<f64> = RING_MULTS.iter().map(|m| m * H_TIP).collect();
    let sqrt_r: Vec<f64> = radii.iter().map(|r| r.sqrt()).collect();
    // Every ring alone: a Mean run gives both the sigma_norm maximum and the SED minimum of
    // each ring (theta_norm_deg[k], theta_sed_deg[k]).
    let set = settings(Criterion::Mean, radii.clone());
    let mut failures = Vec::new();
    let (mut worst_vs_exact_norm, mut worst_vs_exact_sed): (f64, f64) = (0.0, 0.0);
    for beta in [45.0f64, 30.0] {
        let dir = tempfile::tempdir().unwrap();
        let (meshed, u, elem) = solved_plate(beta, dir.path());
        let mesh = &meshed.mesh;
        let field = RecoveredField::new(mesh, &elem);
        let de = choose_direction(
            &exact_field(beta),
            [A, 0.0],
            [1.0, 0.0],
            &DirectionSettings::new(&set),
        );
        let (mut worst_norm, mut worst_sed): (f64, f64) = (0.0, 0.0);
        for (t, tip) in mesh.tips.iter().enumerate() {
            // K_I, K_II and T on the same solution (r_out = 0.4 a, tests/sif_handbook.rs).
            let sif =
                interaction_integral(mesh, &u, Lame { lambda, mu }, tip, 0.4 * A).expect("K, T");
            let (mts, min_sed) = (sif.mts_angle_deg(), sif.min_sed_angle_deg());
            println!(
                "beta {beta} tip {t}: K_I {:.4e}, K_II {:.4e} Pa m^0.5, T {:.4e} Pa; \
                 MTS {mts:.2} deg, min SED {min_sed:.2} deg",
                sif.k1, sif.k2, sif.t_stress
            );
            let d = choose_direction(
                &field,
                tip.position,
                tip.direction,
                &DirectionSettings::new(&set),
            );
            let (mut norm, mut sed) = (Vec::new(), Vec::new());
            for (k, &r) in radii.iter().enumerate() {
                let ring = RING_MULTS[k];
                let (Some(n), Some(m)) = (d.theta_norm_deg[k], d.theta_sed_deg[k]) else {
                    failures.push(format!("beta {beta} tip {t} ring {ring} h: no extremum"));
                    continue;
                };
                let g = sif.gmts_angle_deg(r).expect("GMTS angle");
                let kt = sif.kt_min_sed_angle_deg(r).expect("a K + T SED minimum");
                let (ne, me) = (de.theta_norm_deg[k].unwrap(), de.theta_sed_deg[k].unwrap());
                println!(
                    "  ring {ring:4.1} h: sigma_norm {n:7.2} - GMTS {g:7.2} = {:+6.2} (exact field \
                     {:+6.2}; FE - MTS {:+6.2}) | SED {m:7.2} - K+T min {kt:7.2} = {:+6.2} (exact \
                     field {:+6.2}; FE - min SED {:+6.2})",
                    n - g,
                    ne - g,
                    n - mts,
                    m - kt,
                    me - kt,
                    m - min_sed
                );
                worst_vs_exact_norm = worst_vs_exact_norm.max((n - ne).abs());
                worst_vs_exact_sed = worst_vs_exact_sed.max((m - me).abs());
                if (n - ne).abs() >= 2.0 || (m - me).abs() >= 2.0 {
                    failures.push(format!(
                        "beta {beta} tip {t} ring {ring} h: FE {n:.2} / {m:.2} vs exact field \
                         {ne:.2} / {me:.2} deg (sigma_norm / SED)"
                    ));
                }
                // GMTS: every ring at 30 deg; at 45 deg (T ~ 0) the O(sqrt(r)) terms take the
                // outer rings past 2 deg (module doc), so rings up to 8 h only.
                if beta == 30.0 || ring <= 8.0 {
                    worst_norm = worst_norm.max((n - g).abs());
                    if (n - g).abs() >= 2.0 {
                        failures.push(format!(
                            "beta {beta} tip {t} ring {ring} h: sigma_norm {n:.2} vs GMTS {g:.2} deg"
                        ));
                    }
                }
                worst_sed = worst_sed.max((m - kt).abs());
                if (m - kt).abs() >= 2.0 {
                    failures.push(format!(
                        "beta {beta} tip {t} ring {ring} h: SED {m:.2} vs K + T minimum {kt:.2} deg"
                    ));
                }
                norm.push(n);
                sed.push(m);
            }
            // Second, independent check (printed only, module doc): the ring angles
            // extrapolated to r -> 0 against the K-only closed forms.
            if norm.len() == radii.len() {
                let exact_norm: Vec<f64> = de.theta_norm_deg.iter().flatten().copied().collect();
                let exact_sed: Vec<f64> = de.theta_sed_deg.iter().flatten().copied().collect();
                println!(
                    "  r -> 0 (line in sqrt(r), rings 4-20 h): sigma_norm {:.2} deg, - MTS {:+.2} \
                     (exact field {:+.2}); SED {:.2} deg, - min SED {:+.2} (exact field {:+.2})",
                    intercept(&sqrt_r, &norm),
                    intercept(&sqrt_r, &norm) - mts,
                    intercept(&sqrt_r, &exact_norm) - mts,
                    intercept(&sqrt_r, &sed),
                    intercept(&sqrt_r, &sed) - min_sed,
                    intercept(&sqrt_r, &exact_sed) - min_sed
                );
            }
        }
        println!(
            "beta {beta}: worst sigma_norm - GMTS {worst_norm:.2} deg (rings {}), worst SED - K+T \
             minimum {worst_sed:.2} deg (rings 4-20 h)",
            if beta == 30.0 { "4-20 h" } else { "4-8 h" }
        );
    }
    println!(
        "worst FE - exact field: sigma_norm {worst_vs_exact_norm:.2} deg, SED \
         {worst_vs_exact_sed:.2} deg"
    );
    assert!(failures.is_empty(), "{failures:#?}");
}
