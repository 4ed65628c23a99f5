//! The K-based kink angles (`tip::kink`, `propagation.criterion` = `mts`, `gmts`, `k_sed`,
//! `g_max`) of an inclined central crack on a real FE mesh against the closed forms of the
//! exact K's, at mixities psi = atan(K_II / K_I) = 0, 15, 30, 45, 60, 75 deg, both tips.
//!
//! References: the central crack of length 2a at beta to the load in an infinite plate under
//! remote tension sigma (Westergaard 1939; Tada, Paris and Irwin, The Stress Analysis of
//! Cracks Handbook, 3rd ed., p. 5.1): K_I = sigma sqrt(pi a) cos^2 b, K_II = sigma sqrt(pi a)
//! sin b cos b, T = -sigma cos 2b with b the angle of the crack normal to the load
//! (`support::sif`: b = beta, so psi = beta). The closed forms: MTS (Erdogan and Sih
//! 1963, `lefm::mts_angle`), the singular field's minimum SED at nu = 0.3, plane strain
//! (Sih 1974, `lefm::min_sed_angle`), GMTS with the exact T at r_c (Smith, Ayatollahi and
//! Pavier 2001, `lefm::gmts_angle`), G_max of the kinked crack (Hussain, Pu and Underwood
//! 1974, `kink::g_max_angle`).
//!
//! ```text
//!        ^ sigma = 1 MPa
//!   +---------------+     a = 10 mm, plate L = 40 a (a finite-width effect on K of
//!   |      / tip 1  |     about 0.2 %), h_tip = a / 100 = 0.1 mm (gmsh 4.8.4),
//!   |     / beta    |     interaction integral over the disk r_out = 0.4 a
//!   |tip 0/___      |     beta = psi = 0, 15, 30, 45, 60, 75 deg
//!   +---------------+
//!        v sigma
//! ```
//!
//! Asserted: every K-based angle from the computed K_I, K_II (and T for GMTS) within 2 deg
//! of the same criterion's closed form from the exact K's, both tips, every mixity. Not
//! covered: psi = 90 deg (pure mode II), which this scene cannot load (K_I = K_II = 0 at
//! beta = 90 deg); the kink module's unit tests check G_max there (-75.2 deg) and
//! `tests/direction_williams_field.rs` the ring criteria.

mod support;

use support::sif::{inclined_crack_plate, inclined_sizes, lame, solve_tension, NU};
use tearpath::fem::material::Lame;
use tearpath::tip::kink::{g_max_angle, TipK};
use tearpath::tip::lefm::{gmts_angle_within, min_sed_angle, mts_angle};
use tearpath::tip::sif::interaction_integral;

const A: f64 = 0.01;
const H_TIP: f64 = A / 100.0;

#[test]
fn k_based_kink_angles_of_the_inclined_crack_match_the_closed_forms() {
    let (lambda, mu) = lame();
    let l = 40.0 * A;
    let range = 89.0f64.to_radians();
    // r_c: a critical distance small against a (PMMA-like r_c / a of a few percent).
    let r_c = 0.05 * A;
    let mut failures = Vec::new();
    let mut worst: f64 = 0.0;
    for psi in [0.0f64, 15.0, 30.0, 45.0, 60.0, 75.0] {
        let (sb, cb) = psi.to_radians().sin_cos();
        let k0 = 1.0e6 * (std::f64::consts::PI * A).sqrt();
        let (k1, k2, t) = (k0 * cb * cb, k0 * sb * cb, 1.0e6 * (sb * sb - cb * cb));
        let closed = [
            ("mts", mts_angle(k1, k2).to_degrees()),
            (
                "gmts",
                gmts_angle_within(k1, k2, t, r_c, range).map_or(f64::NAN, f64::to_degrees),
            ),
            ("k_sed", min_sed_angle(k1, k2, NU).to_degrees()),
            ("g_max", g_max_angle(k1, k2).to_degrees()),
        ];
        let dir = tempfile::tempdir().unwrap();
        let meshed = inclined_crack_plate(l, A, psi, inclined_sizes(A, H_TIP), dir.path());
        let mesh = &meshed.mesh;
        let u = solve_tension(&format!("psi {psi}"), mesh, 1.0e6, l);
        for (i, tip) in mesh.tips.iter().enumerate() {
            let sif = interaction_integral(mesh, &u, Lame { lambda, mu }, tip, 0.4 * A).expect("K");
            let k = TipK::of(&sif, r_c, range);
            let fe = [
                k.angles.mts_deg,
                k.angles.gmts_deg.unwrap_or(f64::NAN),
                k.angles.k_sed_deg,
                k.angles.g_max_deg,
            ];
            println!(
                "psi {psi} tip {i}: K_I {:.4e} (exact {k1:.4e}), K_II {:.4e} ({k2:.4e}), T {:.4e} ({t:.4e})",
                k.k1, k.k2, k.t_stress
            );
            for ((name, c), f) in closed.iter().zip(fe) {
                let e = f - c;
                println!("  {name:6}: FE {f:8.3} deg, closed form {c:8.3} deg, error {e:+.3} deg");
                worst = worst.max(e.abs());
                if !(e.abs() < 2.0) {
                    failures.push(format!("psi {psi} tip {i} {name}: {f:.3} vs {c:.3} deg"));
                }
            }
        }
    }
    println!("worst K-based angle error: {worst:.3} deg");
    assert!(failures.is_empty(), "{failures:#?}");
}
