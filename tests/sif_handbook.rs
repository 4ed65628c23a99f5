//! Stress intensity factors from the interaction integral against handbook solutions, on
//! gmsh meshes made by the crate's pipeline (linear triangles refined at the tips).
//!
//! References:
//! - Edge crack in a strip in uniform tension (single-edge-notched tension, ends free to
//!   rotate): Tada, Paris and Irwin, The Stress Analysis of Cracks Handbook, 3rd ed., p. 52
//!   (Brown and Srawley's fit, 0.5% for a/W <= 0.6, for strips with H/W >= 2):
//!   K_I = F(a/W) sigma sqrt(pi a),
//!   F = 1.12 - 0.231 (a/W) + 10.55 (a/W)^2 - 21.72 (a/W)^3 + 30.39 (a/W)^4.
//! - Central crack of length 2a at angle beta to the x axis in an infinite plate under
//!   uniaxial tension sigma along y (Tada et al., p. 5.13; Anderson, Fracture Mechanics,
//!   3rd ed., eq. 2.56): K_I = sigma sqrt(pi a) cos^2 beta, K_II = sigma sqrt(pi a) sin beta
//!   cos beta, the same at both tips in each tip's own frame.
//!
//! ```text
//!   SENT: W = 0.1 m, H = 4 W, a = 0.3 W           inclined: L = 40 a, a = 0.01 m
//!        ^ sigma                                       ^ sigma
//!   +-----------+                                 +---------------+
//!   |           |                                 |      /        |
//!   |=====o     |  a/W = 0.3                      |     / beta    |  beta = 30, 45 deg
//!   |           |                                 |    /___       |
//!   +-----------+                                 +---------------+
//!        v sigma                                       v sigma
//! ```
//!
//! Finite size of the "infinite" plate: with L = 40 a the width correction of a central
//! crack alone (Feddersen, sqrt(sec(pi a / L))) is +0.15%; the finite height adds about as
//! much. Measured with the mesh below (beta = 45 deg): K changes by +1.0% from L = 40 a to
//! 20 a and by -0.2% from 40 a to 80 a, i.e. (a / L)^2 scaling and about +0.3% at 40 a: the
//! infinite-plate value is good to 0.3%, well inside the 2% tolerance.
//!
//! Meshes (pipeline, gmsh 4.8.4): SENT h_tip = a / 200, h_crack = a / 20, h_far = W / 10,
//! grading over W (5,800 triangles); inclined h_tip = a / 50, h_crack = a / 20,
//! h_far = 2 a, grading over 10 a (4,300 triangles). The grading matters more than h_tip:
//! with h_far = a reached at 2 a from the tip (size growing ~0.5 per unit distance) K came
//! out 2-3% low whatever h_tip; the gentle grading above gives 0.4-0.5%. On the SENT the
//! error against Tada converges with the mesh (h_tip a/50, a/100, a/200: -1.1, -0.7,
//! -0.5%; h_tip, h_crack and h_far refined together, 13,900 and 39,300 triangles: -0.43,
//! -0.20%), so the handbook value is confirmed
//! to about 0.2%.
//!
//! Tolerances (issue 5): K_I (and K_II) within 2% of the handbook; |K_II| < 1% of K_I for
//! the symmetric edge crack; domain independence: the K's of the three domains
//! r_out = 0.2 a, 0.4 a, 0.8 a (r_in = r_out / 2) within 1% of each other; J of the domain
//! within 1% of (K_I^2 + K_II^2) / E'. The displacement-correlation cross-check
//! (`sif::displacement_correlation`, face pairs at 0.2-0.4 a, linear fit) within 6% of the
//! handbook: measured -1.3% on the SENT, -3 to -5% on the inclined crack, whose faces have
//! only about five node pairs in that window (h_crack = a / 20).

#[path = "sif_support/mod.rs"]
mod support;

use std::f64::consts::PI;

use support::{lame, Sizes};
use tearpath::mesh::{Mesh, Tip};
use tearpath::sif::{displacement_correlation, interaction_integral, tip_sifs, Domain, Sif};

/// Spread (max / min - 1) of a list of positive values.
fn spread(v: &[f64]) -> f64 {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    hi / lo - 1.0
}

/// Displacement correlation [K_I, K_II] from the face pairs at 0.2 a to 0.4 a.
fn correlation(mesh: &Mesh, u: &[f64], tip: &Tip, a: f64) -> [f64; 2] {
    let (lambda, mu) = lame();
    let window = Domain::disk(0.4 * a);
    displacement_correlation(mesh, u, lambda, mu, tip.position, tip.direction, window)
        .expect("displacement correlation")
}

fn print_sif(label: &str, s: &Sif) {
    println!(
        "{label}: r_out {:.3e} m: K_I {:.5e}, K_II {:.5e} Pa sqrt(m), J {:.5e} J/m^2, \
         (K_I^2 + K_II^2)/E' / J - 1 = {:+.3} %, {} elements",
        s.r_out,
        s.k1,
        s.k2,
        s.j,
        100.0 * (s.j_from_k / s.j - 1.0),
        s.elements
    );
}

#[test]
fn edge_crack_in_a_strip_in_tension_matches_tada() {
    let (w, h) = (0.1, 0.4);
    let a = 0.3 * w;
    let sizes = Sizes {
        tip: a / 200.0,
        crack: a / 20.0,
        far: w / 10.0,
        tip_radius: w,
        crack_radius: w,
    };
    let dir = tempfile::tempdir().unwrap();
    let meshed = support::edge_crack_strip(w, h, a, sizes, dir.path());
    let mesh = &meshed.mesh;
    let sigma = 1.0e6;
    let u = support::solve_tension("SENT", mesh, sigma, w);
    let (lambda, mu) = lame();
    let r = a / w;
    let f = 1.12 - 0.231 * r + 10.55 * r.powi(2) - 21.72 * r.powi(3) + 30.39 * r.powi(4);
    let k_ref = f * sigma * (PI * a).sqrt();
    assert_eq!(mesh.tips.len(), 1);
    let mut k1s = Vec::new();
    for radius in [0.2 * a, 0.4 * a, 0.8 * a] {
        let s = interaction_integral(mesh, &u, lambda, mu, &mesh.tips[0], radius)
            .expect("interaction integral");
        print_sif("SENT", &s);
        let err = s.k1 / k_ref - 1.0;
        println!(
            "SENT: F(a/W = {r}) = {f:.4}, K_I / handbook - 1 = {:+.3} %, K_II / K_I = {:+.4} %",
            100.0 * err,
            100.0 * s.k2 / s.k1
        );
        assert!(
            err.abs() < 0.02,
            "K_I off the handbook by {:.2} %",
            100.0 * err
        );
        assert!(
            s.k2.abs() < 0.01 * s.k1,
            "K_II = {:.3e} is not ~0 (K_I = {:.3e})",
            s.k2,
            s.k1
        );
        assert!((s.j_from_k / s.j - 1.0).abs() < 0.01);
        assert!(s.face_deviation_deg < 1e-6 && s.cohesive_pairs_in_domain == 0);
        k1s.push(s.k1);
    }
    let tip = &mesh.tips[0];
    let dc = correlation(mesh, &u, tip, a);
    let dc_err = dc[0] / k_ref - 1.0;
    println!(
        "SENT: displacement correlation K_I {:.5e} ({:+.3} % off the handbook), K_II {:.3e}",
        dc[0],
        100.0 * dc_err,
        dc[1]
    );
    assert!(
        dc_err.abs() < 0.03,
        "displacement correlation {:+.2} %",
        100.0 * dc_err
    );
    let d = spread(&k1s);
    println!("SENT: domain spread of K_I {:.3} %", 100.0 * d);
    assert!(
        d < 0.01,
        "K_I depends on the domain: spread {:.2} %",
        100.0 * d
    );
}

#[test]
fn inclined_central_crack_matches_the_infinite_plate_at_both_tips() {
    let a = 0.01;
    let l = 40.0 * a;
    let sigma = 1.0e6;
    let sizes = support::inclined_sizes(a, a / 50.0);
    let (lambda, mu) = lame();
    let mut failures = Vec::new();
    for beta in [30.0f64, 45.0] {
        let dir = tempfile::tempdir().unwrap();
        let meshed = support::inclined_crack_plate(l, a, beta, sizes, dir.path());
        let mesh = &meshed.mesh;
        let u = support::solve_tension(&format!("inclined beta = {beta}"), mesh, sigma, l);
        let (sb, cb) = beta.to_radians().sin_cos();
        let k0 = sigma * (PI * a).sqrt();
        let (k1_ref, k2_ref) = (k0 * cb * cb, k0 * sb * cb);
        assert_eq!(mesh.tips.len(), 2);
        let all = tip_sifs(mesh, &u, lambda, mu, 0.4 * a).expect("K at every tip");
        for (t, tip) in mesh.tips.iter().enumerate() {
            let (mut k1s, mut k2s) = (Vec::new(), Vec::new());
            for radius in [0.2 * a, 0.4 * a, 0.8 * a] {
                let s = interaction_integral(mesh, &u, lambda, mu, tip, radius)
                    .expect("interaction integral");
                let (e1, e2) = (s.k1 / k1_ref - 1.0, s.k2 / k2_ref - 1.0);
                print_sif(&format!("beta {beta} tip {t}"), &s);
                println!(
                    "beta {beta} tip {t}: K_I / handbook - 1 = {:+.3} %, K_II / handbook - 1 = {:+.3} %",
                    100.0 * e1,
                    100.0 * e2
                );
                if e1.abs() >= 0.02 || e2.abs() >= 0.02 {
                    failures.push(format!(
                        "beta {beta} tip {t} r_out {radius}: K_I {:+.2} %, K_II {:+.2} %",
                        100.0 * e1,
                        100.0 * e2
                    ));
                }
                if (s.j_from_k / s.j - 1.0).abs() >= 0.01 {
                    failures.push(format!(
                        "beta {beta} tip {t} r_out {radius}: J {:.4e} vs (K_I^2 + K_II^2)/E' {:.4e}",
                        s.j, s.j_from_k
                    ));
                }
                assert!(s.face_deviation_deg < 1e-6 && s.cohesive_pairs_in_domain == 0);
                if radius == 0.4 * a {
                    assert_eq!(s, all[t], "tip_sifs gives the per-tip result");
                }
                k1s.push(s.k1);
                k2s.push(s.k2);
            }
            let dc = correlation(mesh, &u, tip, a);
            let (c1, c2) = (dc[0] / k1_ref - 1.0, dc[1] / k2_ref - 1.0);
            println!(
                "beta {beta} tip {t}: displacement correlation K_I {:+.3} %, K_II {:+.3} % off the handbook",
                100.0 * c1,
                100.0 * c2
            );
            if c1.abs() >= 0.06 || c2.abs() >= 0.06 {
                failures.push(format!(
                    "beta {beta} tip {t}: displacement correlation K_I {:+.2} %, K_II {:+.2} %",
                    100.0 * c1,
                    100.0 * c2
                ));
            }
            let (d1, d2) = (spread(&k1s), spread(&k2s));
            println!(
                "beta {beta} tip {t}: domain spread K_I {:.3} %, K_II {:.3} %",
                100.0 * d1,
                100.0 * d2
            );
            if d1 >= 0.01 || d2 >= 0.01 {
                failures.push(format!(
                    "beta {beta} tip {t}: domain spread K_I {:.2} %, K_II {:.2} %",
                    100.0 * d1,
                    100.0 * d2
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
