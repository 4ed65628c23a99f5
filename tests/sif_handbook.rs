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
//! T-stress (`Sif::t_stress`, interaction integral with the point-force auxiliary field,
//! Kfouri 1986):
//! - inclined crack: T = s11 - s22 of the remote stress in the tip frame = -sigma cos(2 beta)
//!   (Westergaard; `support::sif::westergaard_stress`): -sigma / 2 at 30 deg, 0 at 45 deg;
//! - edge crack: no tabulated T for this strip could be confirmed from a citable source
//!   (the figure B = T sqrt(pi a) / K_I ~ -0.47 sometimes quoted is, by our measurements,
//!   the shallow-crack value: the same mesh family gave B = -0.473 to -0.475 at
//!   a/W = 0.05 and -0.467 to -0.470 at 0.1 in a one-off run not kept as a test, and gives
//!   -0.3719 to -0.3741 at a/W = 0.3 here), so the SENT's T is checked only against
//!   an independent extraction from the same solution, the stress difference ahead of the
//!   tip: on theta = 0 the singular parts of s11 and s22 are equal (mode I; mode II adds
//!   nothing to either there), so s11 - s22 = T + c sqrt(r) + O(r) (Larsson and Carlsson
//!   1973), fitted over r = 0.1-0.4 a to the SPR-recovered stress.
//!
//! Tolerances (issue 5): K_I (and K_II) within 2% of the handbook; |K_II| < 1% of K_I for
//! the symmetric edge crack; domain independence: the K's of the three domains
//! r_out = 0.2 a, 0.4 a, 0.8 a (r_in = r_out / 2) within 1% of each other; J of the domain
//! within 1% of (K_I^2 + K_II^2) / E'. T: within 2% of sigma of -sigma cos(2 beta) on every
//! domain and tip (measured: at most 0.76% of sigma, T / sigma -0.5021 to -0.5076 at
//! 30 deg, -0.0018 to -0.0047 at 45 deg), the three domains within 1% of sigma of each
//! other (measured: 0.36% on the SENT, 0.24-0.55% on the inclined crack), and the
//! stress-difference extraction within 4% of sigma of the integral's T (measured: +1.25% on
//! the SENT; -1.4 to -3.4% on the inclined crack, whose exact T shows that the cross-check,
//! not the integral, carries that error). The displacement-correlation cross-check
//! (`sif::displacement_correlation`, face pairs at 0.2-0.4 a, linear fit) within 6% of the
//! handbook: measured -1.3% on the SENT, -3 to -5% on the inclined crack, whose faces have
//! only about five node pairs in that window (h_crack = a / 20).

use crate::support;

use std::f64::consts::PI;

use support::sif::{
    edge_crack_strip, inclined_crack_plate, inclined_sizes, lame, solve_tension, Sizes,
};
use tearpath::fem::material::Lame;
use tearpath::fem::values::linear_element_value;
use tearpath::mesh::{Mesh, Tip};
use tearpath::tip::recovery::RecoveredField;
use tearpath::tip::sif::{displacement_correlation, interaction_integral, tip_sifs, Domain, Sif};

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
    displacement_correlation(
        mesh,
        u,
        Lame { lambda, mu },
        tip.position,
        tip.direction,
        window,
    )
    .expect("displacement correlation")
}

/// T by the stress difference ahead of the tip (module doc): s11 - s22 in the tip frame,
/// SPR-recovered, at 16 points on theta = 0 from r = 0.1 a to 0.4 a, least-squares line in
/// sqrt(r); the intercept \[Pa\].
fn stress_difference_t(mesh: &Mesh, u: &[f64], tip: &Tip, a: f64) -> f64 {
    let (lambda, mu) = lame();
    let elem: Vec<[f64; 4]> = (0..mesh.triangles.len())
        .map(|t| linear_element_value(mesh, Lame { lambda, mu }, u, t))
        .collect();
    let field = RecoveredField::new(mesh, &elem);
    let [c, s] = tip.direction;
    let (mut pts, n) = (Vec::new(), 16);
    for k in 0..n {
        let r = a * (0.1 + 0.3 * k as f64 / (n - 1) as f64);
        let p = [tip.position[0] + r * c, tip.position[1] + r * s];
        let v = field
            .eval(p, 0)
            .expect("a point ahead of the tip inside the body");
        // Local s11 - s22 = (sxx - syy) cos 2phi + 2 sxy sin 2phi.
        let d = (v[0] - v[1]) * (c * c - s * s) + 2.0 * v[2] * (2.0 * s * c);
        pts.push((r.sqrt(), d));
    }
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 * p.0, b + p.0 * p.1));
    (sxx * sy - sx * sxy) / (m * sxx - sx * sx)
}

fn print_sif(label: &str, s: &Sif) {
    println!(
        "{label}: r_out {:.3e} m: K_I {:.5e}, K_II {:.5e} Pa sqrt(m), T {:.5e} Pa, J {:.5e} \
         J/m^2, (K_I^2 + K_II^2)/E' / J - 1 = {:+.3} %, {} elements",
        s.r_out,
        s.k1,
        s.k2,
        s.t_stress,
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
    let meshed = edge_crack_strip(w, h, a, sizes, dir.path());
    let mesh = &meshed.mesh;
    let sigma = 1.0e6;
    let u = solve_tension("SENT", mesh, sigma, w);
    let (lambda, mu) = lame();
    let r = a / w;
    let f = 1.12 - 0.231 * r + 10.55 * r.powi(2) - 21.72 * r.powi(3) + 30.39 * r.powi(4);
    let k_ref = f * sigma * (PI * a).sqrt();
    assert_eq!(mesh.tips.len(), 1);
    let (mut k1s, mut ts) = (Vec::new(), Vec::new());
    for radius in [0.2 * a, 0.4 * a, 0.8 * a] {
        let s = interaction_integral(mesh, &u, Lame { lambda, mu }, &mesh.tips[0], radius)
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
        println!(
            "SENT: T {:.5e} Pa = {:.4} sigma, B = T sqrt(pi a) / K_I = {:.4}",
            s.t_stress,
            s.t_stress / sigma,
            s.biaxiality(a)
        );
        k1s.push(s.k1);
        ts.push(s.t_stress);
    }
    let tip = &mesh.tips[0];
    let t_spread = (ts.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - ts.iter().copied().fold(f64::INFINITY, f64::min))
        / sigma;
    let t_sd = stress_difference_t(mesh, &u, tip, a);
    println!(
        "SENT: domain spread of T {:.3} % of sigma; stress difference T {:.5e} Pa = {:.4} sigma, \
         {:+.3} % of sigma off the integral's (r_out = 0.4 a)",
        100.0 * t_spread,
        t_sd,
        t_sd / sigma,
        100.0 * (t_sd - ts[1]) / sigma
    );
    assert!(
        t_spread < 0.01,
        "T depends on the domain: {:.2} % of sigma",
        100.0 * t_spread
    );
    assert!(
        (t_sd - ts[1]).abs() < 0.04 * sigma,
        "stress difference T {t_sd:.4e} vs integral {:.4e} Pa",
        ts[1]
    );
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
    let sizes = inclined_sizes(a, a / 50.0);
    let (lambda, mu) = lame();
    let mut failures = Vec::new();
    for beta in [30.0f64, 45.0] {
        let dir = tempfile::tempdir().unwrap();
        let meshed = inclined_crack_plate(l, a, beta, sizes, dir.path());
        let mesh = &meshed.mesh;
        let u = solve_tension(&format!("inclined beta = {beta}"), mesh, sigma, l);
        let (sb, cb) = beta.to_radians().sin_cos();
        let k0 = sigma * (PI * a).sqrt();
        let (k1_ref, k2_ref) = (k0 * cb * cb, k0 * sb * cb);
        assert_eq!(mesh.tips.len(), 2);
        let all = tip_sifs(mesh, &u, Lame { lambda, mu }, 0.4 * a).expect("K at every tip");
        for (t, tip) in mesh.tips.iter().enumerate() {
            let (mut k1s, mut k2s, mut ts) = (Vec::new(), Vec::new(), Vec::new());
            let t_ref = -sigma * (2.0 * beta.to_radians()).cos();
            for radius in [0.2 * a, 0.4 * a, 0.8 * a] {
                let s = interaction_integral(mesh, &u, Lame { lambda, mu }, tip, radius)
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
                let e_t = (s.t_stress - t_ref) / sigma;
                println!(
                    "beta {beta} tip {t}: T {:.5e} Pa, T / sigma {:.4} (exact {:.4}): {:+.3} % of sigma",
                    s.t_stress,
                    s.t_stress / sigma,
                    t_ref / sigma,
                    100.0 * e_t
                );
                if e_t.abs() >= 0.02 {
                    failures.push(format!(
                        "beta {beta} tip {t} r_out {radius}: T {:.4e} vs {t_ref:.4e} Pa",
                        s.t_stress
                    ));
                }
                k1s.push(s.k1);
                k2s.push(s.k2);
                ts.push(s.t_stress);
            }
            let t_spread = (ts.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - ts.iter().copied().fold(f64::INFINITY, f64::min))
                / sigma;
            let t_sd = stress_difference_t(mesh, &u, tip, a);
            println!(
                "beta {beta} tip {t}: domain spread of T {:.3} % of sigma; stress difference T \
                 {:.4} sigma, {:+.3} % of sigma off the integral's (r_out = 0.4 a)",
                100.0 * t_spread,
                t_sd / sigma,
                100.0 * (t_sd - ts[1]) / sigma
            );
            if t_spread >= 0.01 || (t_sd - ts[1]).abs() >= 0.04 * sigma {
                failures.push(format!(
                    "beta {beta} tip {t}: T spread {:.2} % of sigma, stress difference {:.4e} vs {:.4e} Pa",
                    100.0 * t_spread,
                    t_sd,
                    ts[1]
                ));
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
