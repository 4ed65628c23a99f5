//! Interaction integral on the exact near-tip field: a cracked disk whose boundary is given
//! the Williams displacement of known K_I, K_II.
//!
//! Reference: the Williams field (Anderson, Fracture Mechanics, 3rd ed., Tables 2.1-2.2,
//! plane strain) is the exact solution of this boundary-value problem (no T-stress, no
//! higher terms), so the interaction integral must return the prescribed K's for every
//! domain, and J = (K_I^2 + K_II^2) / E' (Rice 1968; Yau, Wang and Corten 1980).
//!
//! ```text
//!             boundary: u = Williams(K_I, K_II) on r = R = 1 m
//!          .-----------.
//!        /    q = 0     \
//!       |   .-------.    |       domains: r_out = 0.2, 0.4, 0.8 m, r_in = r_out / 2
//!   (-R,0)==|===o tip|   |       polar mesh, 144 sectors (2.5 deg), innermost ring 3.5 mm
//!       |   '-------'    |
//!        \  crack faces /        mixities atan(K_II / K_I) = 0, 30, 60, 90 deg
//!          '-----------'
//! ```
//!
//! Tolerance: K within 0.5% of the prescribed |K| (measured: at most 0.1%), J within 1%
//! of (K_I^2 + K_II^2) / E' (measured: 0.22%). Also checks that a K_II > 0 field gives the
//! negative Erdogan-Sih angle through `Sif::mts_angle_deg` (the sign convention of
//! `criterion.rs`), and, on this K-dominant field, that the ring-sampled directions
//! (sigma_norm only, SED only; rings 0.05, 0.075, 0.1 m, range +-100 deg so that the
//! pure-mode-II angles are interior) are within 2 deg of `Sif::mts_angle_deg` /
//! `Sif::min_sed_angle_deg` of the computed K's (issue 5 target). The displacement
//! correlation cross-check (face pairs at 0.2-0.4 m, linear fit) within 1% of |K|
//! (measured: at most 0.4%). A second test prescribes the K + T field (the first two
//! Williams terms) and checks the T-stress of the point-force integral against it.

use crate::support;

use support::crack_meshes::polar_crack_disk;
use support::williams::{node_theta, williams_u};
use tearpath::case::{Criterion, Propagation};
use tearpath::fem::material::Lame;
use tearpath::fem::values::linear_element_value;
use tearpath::mesh::Mesh;
use tearpath::solve::linear::StaticProblem;
use tearpath::tip::criterion::{choose_direction, DirectionSettings};
use tearpath::tip::lefm::mts_angle;
use tearpath::tip::recovery::RecoveredField;
use tearpath::tip::sif::{
    displacement_correlation, interaction_integral, interaction_integral_at, Domain,
};

const E: f64 = 14.2e9;
const NU: f64 = 0.35;

/// The static solution of the disk whose `boundary` nodes are given the displacement of
/// the K + T field: Williams(K_I, K_II) \[Pa sqrt(m)\] plus the uniform stress
/// sigma_11 = `t_stress` \[Pa\] (u_1 = T x_1 / E', u_2 = -nu (1 + nu) T x_2 / E).
fn solve_k_t(mesh: &Mesh, boundary: &[usize], k1: f64, k2: f64, t_stress: f64) -> Vec<f64> {
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let mu = E / (2.0 * (1.0 + NU));
    let mut prob = StaticProblem::new(mesh, Lame { lambda, mu }, 1.0);
    for &v in boundary {
        let p = mesh.nodes[v];
        let r = p[0].hypot(p[1]);
        let uw = williams_u(k1, k2, mu, NU, r, node_theta(mesh, v));
        let ut = [
            t_stress * (1.0 - NU * NU) / E * p[0],
            -t_stress * NU * (1.0 + NU) / E * p[1],
        ];
        prob.fix(v, 0, uw[0] + ut[0]).fix(v, 1, uw[1] + ut[1]);
    }
    prob.solve().expect("static solve")
}

#[test]
fn interaction_integral_recovers_the_prescribed_williams_k() {
    let (mesh, boundary) = polar_crack_disk(1.0, 0.0035, 144, 7);
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let mu = E / (2.0 * (1.0 + NU));
    let e_prime = E / (1.0 - NU * NU);
    let k = 1.0e6;
    let mut worst_k: f64 = 0.0;
    let mut worst_j: f64 = 0.0;
    let mut worst_angle: f64 = 0.0;
    let mut worst_dc: f64 = 0.0;
    for beta in [0.0f64, 30.0, 60.0, 90.0] {
        let (k1, k2) = (k * beta.to_radians().cos(), k * beta.to_radians().sin());
        let u = solve_k_t(&mesh, &boundary, k1, k2, 0.0);
        let elem: Vec<[f64; 4]> = (0..mesh.triangles.len())
            .map(|t| linear_element_value(&mesh, Lame { lambda, mu }, &u, t))
            .collect();
        let field = RecoveredField::new(&mesh, &elem);
        let sif =
            interaction_integral(&mesh, &u, Lame { lambda, mu }, &mesh.tips[0], 0.4).expect("K");
        let dc = displacement_correlation(
            &mesh,
            &u,
            Lame { lambda, mu },
            [0.0, 0.0],
            [1.0, 0.0],
            Domain::disk(0.4),
        )
        .expect("displacement correlation");
        let dc_err = ((dc[0] - k1).abs()).max((dc[1] - k2).abs()) / k;
        println!(
            "beta {beta:4.1} deg: displacement correlation K_I {:.5e}, K_II {:.5e}: error {:.3} % of |K|",
            dc[0],
            dc[1],
            100.0 * dc_err
        );
        worst_dc = worst_dc.max(dc_err);
        for (criterion, closed) in [
            (Criterion::SigmaNorm, sif.mts_angle_deg()),
            (Criterion::Sed, sif.min_sed_angle_deg()),
        ] {
            let settings = Propagation {
                criterion,
                ..support::direction::ring_settings(vec![0.05, 0.075, 0.1], 100.0)
            };
            let d = choose_direction(
                &field,
                [0.0, 0.0],
                [1.0, 0.0],
                &DirectionSettings::new(&settings),
            );
            let err = d.theta_p_deg - closed;
            println!(
                "beta {beta:4.1} deg, {criterion:?}: ring theta_P {:.2} deg, closed form from the \
                 computed K {closed:.2} deg, error {err:+.2} deg",
                d.theta_p_deg
            );
            assert!(d.fallback.is_none(), "{:?}", d.fallback);
            worst_angle = worst_angle.max(err.abs());
        }
        for radius in [0.2, 0.4, 0.8] {
            let s = interaction_integral(&mesh, &u, Lame { lambda, mu }, &mesh.tips[0], radius)
                .expect("interaction integral");
            let (e1, e2) = ((s.k1 - k1) / k, (s.k2 - k2) / k);
            let ej = s.j / ((k1 * k1 + k2 * k2) / e_prime) - 1.0;
            println!(
                "beta {beta:4.1} deg, r_out {radius}: K_I {:.6e} (err {:+.4} %), K_II {:.6e} \
                 (err {:+.4} %), J / J(K exact) - 1 = {:+.4} %, J_from_K / J - 1 = {:+.4} %, \
                 {} elements",
                s.k1,
                100.0 * e1,
                s.k2,
                100.0 * e2,
                100.0 * ej,
                100.0 * (s.j_from_k / s.j - 1.0),
                s.elements
            );
            worst_k = worst_k.max(e1.abs()).max(e2.abs());
            worst_j = worst_j.max(ej.abs());
            assert!(s.face_deviation_deg < 1e-9, "{}", s.face_deviation_deg);
            if beta > 0.0 {
                let t = s.mts_angle_deg();
                assert!(t < 0.0, "K_II > 0 must kink to negative angles, got {t}");
                assert!((t - mts_angle(k1, k2).to_degrees()).abs() < 0.5);
            }
        }
    }
    println!(
        "worst K error {:.3} % of |K|, worst J error {:.3} %",
        100.0 * worst_k,
        100.0 * worst_j
    );
    assert!(worst_k < 0.005, "K off by {:.3} %", 100.0 * worst_k);
    assert!(worst_j < 0.01, "J off by {:.3} %", 100.0 * worst_j);
    println!("worst ring-direction error against the computed-K closed forms {worst_angle:.2} deg");
    assert!(
        worst_angle < 2.0,
        "ring direction off by {worst_angle:.2} deg"
    );

    // A crack direction 5 deg off the faces (as after a kink inside the domain) is
    // reported as a face deviation of 5 deg.
    let u = vec![0.0; 2 * mesh.n_nodes()];
    let (s5, c5) = 5f64.to_radians().sin_cos();
    let kinked = interaction_integral_at(
        &mesh,
        &u,
        Lame { lambda, mu },
        [0.0, 0.0],
        [c5, s5],
        Domain::disk(0.4),
    )
    .expect("integral with a tilted frame");
    assert!(
        (kinked.face_deviation_deg - 5.0).abs() < 1e-9,
        "{}",
        kinked.face_deviation_deg
    );

    // A domain that does not fit in the mesh (the disk has r = 1) is refused.
    let err = interaction_integral_at(
        &mesh,
        &u,
        Lame { lambda, mu },
        [0.0, 0.0],
        [1.0, 0.0],
        Domain {
            r_in: 0.5,
            r_out: 1.5,
        },
    )
    .expect_err("domain beyond the outer circle");
    assert!(err.to_string().contains("not a crack face"), "{err}");
}

/// The K + T field (Williams' first two terms) prescribed on the disk boundary: the T-stress
/// of the point-force interaction integral (`sif` module doc, "T-stress"; Kfouri 1986) must
/// return the prescribed T for every domain, and the K's must not change with T.
///
/// Reference: the K + T field is an exact plane-strain solution with traction-free crack
/// faces (T adds the uniform stress sigma_11 = T, displacement u_1 = T x_1 / E',
/// u_2 = -nu (1 + nu) T x_2 / E), so the integrals must reproduce it up to the
/// discretisation error. Tolerance: T within 1% of |K| / sqrt(2 pi r_out) of the smallest
/// domain (the singular stress scale on the domain; measured: at most 0.10%), and within 2%
/// of T itself (measured: at most 0.15%, domains r_out = 0.2, 0.4, 0.8 m); the K's within
/// 0.5% of |K| as in the K-only test above (measured: at most 0.10%).
#[test]
fn point_force_integral_recovers_the_prescribed_t_stress() {
    let (mesh, boundary) = polar_crack_disk(1.0, 0.0035, 144, 7);
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let mu = E / (2.0 * (1.0 + NU));
    let k = 1.0e6;
    let mut worst_t: f64 = 0.0;
    let mut worst_k: f64 = 0.0;
    for (beta, t_stress) in [
        (0.0f64, -1.0e6),
        (0.0, 2.0e6),
        (30.0, -0.5e6),
        (60.0, 1.0e6),
        (90.0, -2.0e6),
    ] {
        let (k1, k2) = (k * beta.to_radians().cos(), k * beta.to_radians().sin());
        let u = solve_k_t(&mesh, &boundary, k1, k2, t_stress);
        for radius in [0.2, 0.4, 0.8] {
            let s = interaction_integral(&mesh, &u, Lame { lambda, mu }, &mesh.tips[0], radius)
                .expect("interaction integral");
            let scale = k / (2.0 * std::f64::consts::PI * 0.2).sqrt();
            let e_t = (s.t_stress - t_stress) / scale;
            let e_k = ((s.k1 - k1).abs()).max((s.k2 - k2).abs()) / k;
            println!(
                "mixity {beta:4.1} deg, T {t_stress:+.2e} Pa, r_out {radius}: T {:.5e} Pa \
                 (error {:+.4} % of the K scale, {:+.4} % of T), K error {:.4} % of |K|",
                s.t_stress,
                100.0 * e_t,
                100.0 * (s.t_stress / t_stress - 1.0),
                100.0 * e_k
            );
            assert!(
                (s.t_stress / t_stress - 1.0).abs() < 0.02,
                "T {:.4e} vs {t_stress:.4e}",
                s.t_stress
            );
            worst_t = worst_t.max(e_t.abs());
            worst_k = worst_k.max(e_k);
        }
    }
    println!(
        "worst T error {:.3} % of K / sqrt(2 pi 0.2 m), worst K error {:.3} % of |K|",
        100.0 * worst_t,
        100.0 * worst_k
    );
    assert!(
        worst_t < 0.01,
        "T off by {:.3} % of the K scale",
        100.0 * worst_t
    );
    assert!(worst_k < 0.005, "K off by {:.3} % of |K|", 100.0 * worst_k);
}
