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
//! of the same criterion's closed form from the exact K's, both tips, every mixity. On the
//! same solutions, the robust ring rule (rings 4, 6, 8, 12, 16 h, +-89 deg): the kept
//! sigma_norm maxima's mean and the kept SED minima's mean each within 2 deg of the exact
//! (Westergaard) field's on the same rings, and no ring rejected below psi = 75 deg
//! (measured: at most 0.65 deg sigma_norm, 1.05 deg SED; at psi = 75 deg the robust rule
//! rejects the FE's stray SED minima of the inner rings and stays within 1.08 deg, where the
//! paper's `largest` rule is 31.1 and 64.1 deg off). Not
//! covered here: psi = 90 deg (pure mode II), which this scene cannot load (K_I = K_II = 0
//! at beta = 90 deg), and the edge crack: `tests/direction_shear_and_edge_crack.rs`.

use crate::support;

use support::block::block_text;
use support::read_json;
use support::sif::{
    inclined_crack_plate, inclined_sizes, lame, solve_tension, westergaard_stress, NU,
};
use tearpath::case::{Propagation, RingRule};
use tearpath::fem::material::Lame;
use tearpath::fem::values::linear_element_value;
use tearpath::tip::criterion::{choose_direction, DirectionSettings};
use tearpath::tip::kink::{g_max_angle, TipK};
use tearpath::tip::lefm::{gmts_angle_within, min_sed_angle, mts_angle};
use tearpath::tip::recovery::RecoveredField;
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
        let elem: Vec<[f64; 4]> = (0..mesh.triangles.len())
            .map(|e| linear_element_value(mesh, Lame { lambda, mu }, &u, e))
            .collect();
        let field = RecoveredField::new(mesh, &elem);
        // the exact field in a tip's frame (both tips see the same: point symmetry)
        let remote = [sb * sb, cb * cb, sb * cb];
        let exact = move |p: [f64; 2], _side: i8| Some(westergaard_stress(p, A, remote, mu, NU));
        for (i, tip) in mesh.tips.iter().enumerate() {
            robust_rule_on_the_fe_rings(psi, i, &field, tip, &exact, &mut failures);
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

/// Rings of the robust-rule measurement, in tip sizes (0.04 a to 0.16 a).
const ROBUST_RINGS: [f64; 5] = [4.0, 6.0, 8.0, 12.0, 16.0];

/// The robust ring rule (`propagation.ring_rule = "robust"`, `tip::rings`) on the rings of
/// a real FE solution (issue 16 item 1: measured on FE meshes, not only on noisy exact
/// fields): on a clean mesh it must reject no ring, and its theta_P must be the exact
/// field's on the same rings within 2 deg (the exact field's rings, not the K-only closed
/// form: the rings also see T and the higher terms, `tests/sif_ring_direction.rs`). The
/// paper's rule (`largest`) is printed beside it.
fn robust_rule_on_the_fe_rings(
    psi: f64,
    i: usize,
    field: &RecoveredField,
    tip: &tearpath::mesh::Tip,
    exact: &impl Fn([f64; 2], i8) -> Option<[f64; 4]>,
    failures: &mut Vec<String>,
) {
    let radii: Vec<f64> = ROBUST_RINGS.iter().map(|m| m * H_TIP).collect();
    let with = |rule: RingRule| Propagation {
        increment_length: radii[0],
        ring_rule: rule,
        ..support::direction::ring_settings(radii.clone(), 89.0)
    };
    let (robust, largest) = (with(RingRule::Robust), with(RingRule::Largest));
    let d = choose_direction(
        field,
        tip.position,
        tip.direction,
        &DirectionSettings::new(&robust),
    );
    let l = choose_direction(
        field,
        tip.position,
        tip.direction,
        &DirectionSettings::new(&largest),
    );
    let e = choose_direction(
        exact,
        [A, 0.0],
        [1.0, 0.0],
        &DirectionSettings::new(&largest),
    );
    let rejected: Vec<String> = d
        .rings
        .iter()
        .flat_map(|r| {
            [("sigma_norm", &r.sigma_norm), ("sed", &r.sed)]
                .into_iter()
                .filter(|(_, p)| !p.kept)
                .map(move |(k, p)| format!("{k} at {:.2} mm: {:?}", 1e3 * r.radius_m, p.reason))
        })
        .collect();
    // per kind: at high mixity the two kinds lie on opposite sides of the crack (psi 75:
    // sigma_norm near -77 deg, the SED minima near +82 deg), so their mean says little
    let kinds = [
        (
            "sigma_norm",
            d.rings_sigma_norm_deg,
            l.rings_sigma_norm_deg,
            e.rings_sigma_norm_deg,
        ),
        ("sed", d.rings_sed_deg, l.rings_sed_deg, e.rings_sed_deg),
    ];
    for (kind, robust, largest, exact) in kinds {
        let (Some(r), Some(x)) = (robust, exact) else {
            failures.push(format!(
                "psi {psi} tip {i} {kind}: no angle ({robust:?}, {exact:?})"
            ));
            continue;
        };
        println!(
            "  psi {psi:2} tip {i} {kind:10}: robust {r:8.3} deg (- exact rings {:+.3}), largest {} (- exact {}), exact rings {x:8.3}",
            r - x,
            largest.map_or("-".into(), |v| format!("{v:8.3}")),
            largest.map_or("-".into(), |v| format!("{:+.3}", v - x)),
        );
        if !((r - x).abs() < 2.0) {
            failures.push(format!(
                "psi {psi} tip {i} {kind}: robust {r:.3} vs the exact field's rings {x:.3} deg"
            ));
        }
    }
    if !rejected.is_empty() {
        println!("    rejected: {rejected:?}");
    }
    // a clean mesh below psi 75 gives the rule nothing to reject (measured: nothing)
    if psi < 70.0 && !rejected.is_empty() {
        failures.push(format!(
            "psi {psi} tip {i}: robust rule rejected {rejected:?}"
        ));
    }
}

#[test]
fn mts_criterion_grows_the_symmetric_block_straight_and_records_every_angle() {
    let text = block_text(
        0.005,
        r#"{"end_time": 4e-3, "method": "quasi_static"}"#,
        r#", "criterion": "mts""#,
    );
    let case = support::block::load(&text);
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    tearpath::propagate::run(&case, &dir, &Default::default()).expect("the run finishes");
    let path = read_json(&dir.join("path.json"));
    let incs = path["increments"].as_array().unwrap();
    assert!(incs.len() >= 6, "{} increments", incs.len());
    let mut worst: f64 = 0.0;
    let mut with_k = 0;
    for r in incs.iter().filter(|r| !r["cut"].as_bool().unwrap()) {
        let theta = r["theta_p_deg"].as_f64().unwrap();
        let c = &r["criteria"];
        for name in ["mean", "sigma_norm", "sed"] {
            assert!(c[name].is_number(), "criteria.{name} missing: {c}");
        }
        if r["k"].is_null() {
            // Near the far edge no domain fits: the rings' mean is taken, and said so.
            assert!(r["k_note"].is_string() && r["fallback"].is_string(), "{r}");
            continue;
        }
        with_k += 1;
        let (k1, k2) = (
            r["k"]["k1"].as_f64().unwrap(),
            r["k"]["k2"].as_f64().unwrap(),
        );
        let mts = c["mts"].as_f64().unwrap();
        eprintln!(
            "tip x = {:.2} mm: K_I {k1:.4e}, K_II {k2:.4e}, theta_P {theta:+.3} deg",
            1e3 * r["tip"][0].as_f64().unwrap()
        );
        assert_eq!(theta, mts, "theta_P is the MTS angle");
        for name in ["gmts", "k_sed", "g_max"] {
            assert!(c[name].is_number(), "criteria.{name} missing: {c}");
        }
        assert!(k2.abs() < 0.02 * k1, "K_II {k2} against K_I {k1}");
        worst = worst.max(theta.abs());
    }
    eprintln!("mts block: worst |theta_P| = {worst:.3} deg over {with_k} increments with K");
    assert!(with_k >= 4, "{with_k} increments with K");
    // 2 deg, the tolerance of issue 16 against the closed form (here 0). Measured 1.62 deg at
    // the first increment (K_II / K_I = -1.4 % on the initial mesh), 0.73 deg at most
    // after it: the 1-deg straightness of issue 4, which the ring criterion meets on this
    // block (tests/quasi_static.rs), is not met by MTS from the K's at the notch.
    assert!(worst < 2.0, "worst |theta_P| = {worst:.2} deg");
}
