//! The robust ring rule (`propagation.ring_rule = "robust"`, `tip::rings`) against the
//! paper's rule (`largest`) on the exact field of an inclined crack with injected noise and
//! one corrupted ring: the failure the issue measured (one ring's SED minimum at -28 deg
//! where the other rings and Sih's closed form say -48 to -53 deg).
//!
//! Reference: the exact stress of a central crack at 45 deg to a uniaxial pull in an infinite
//! plate (Westergaard 1939, `support::sif::westergaard_stress`; K_I = K_II, T = 0), sampled
//! by the ring criterion (`criterion::choose_direction`) without noise: the per-ring angles
//! the noisy runs must reproduce.
//!
//! ```text
//!   rings r = 4, 6, 8, 12, 16 x 0.05 mm around tip (a, 0), a = 10 mm, crack along -x
//!   noise: every sample's stress and W times (1 + eps xi), xi in [-1, 1] from a hash of
//!          the sample point, eps = 0.2 %
//!   corruption, ring 2 (8 x 0.05 mm) only: sigma_norm + 1.5 K / sqrt(2 pi r) g(theta - 40),
//!          W (1 - 0.6 g(theta + 20)), g a Gaussian of 6 deg: a spurious sigma_norm maximum
//!          near +40 deg and a spurious SED minimum near -20 deg
//! ```
//!
//! Asserted: with `robust`, the corrupted ring's picks are rejected (both kinds) and every
//! kept pick is within 2 deg of the noise-free pick of its ring; theta_P within 1 deg of the
//! noise-free theta_P. With `largest`, the corrupted ring's picks are the spurious ones
//! (more than 10 deg off), so the scene does corrupt what the paper's rule reads.

use crate::support;

use support::sif::{lame, westergaard_stress, NU};
use tearpath::case::{Propagation, RingRule};
use tearpath::tip::criterion::{choose_direction, Direction, DirectionSettings};

const A: f64 = 0.01;
const H: f64 = A / 200.0;
const RINGS: [f64; 5] = [4.0, 6.0, 8.0, 12.0, 16.0];
const BAD: usize = 2;

fn settings(rule: RingRule) -> DirectionSettings {
    DirectionSettings::new(&Propagation {
        increment_length: H,
        trigger_radius: H,
        ring_rule: rule,
        ..support::direction::ring_settings(RINGS.iter().map(|m| m * H).collect(), 70.5)
    })
}

/// A number in [-1, 1] from the bits of `p` (a deterministic stand-in for white noise).
fn hash_noise(p: [f64; 2]) -> f64 {
    let mut x = p[0].to_bits() ^ p[1].to_bits().rotate_left(29) ^ 0x9E37_79B9_7F4A_7C15;
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
    x ^= x >> 33;
    x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    x ^= x >> 33;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

fn run(noisy: bool, rule: RingRule) -> Direction {
    let (s45, c45) = 45f64.to_radians().sin_cos();
    let remote = [s45 * s45, c45 * c45, s45 * c45];
    let (_, mu) = lame();
    let r_bad = RINGS[BAD] * H;
    // sigma_max on the corrupted ring: K / sqrt(2 pi r) scale of the exact field.
    let scale = (std::f64::consts::PI * A).sqrt() / (2.0 * std::f64::consts::PI * r_bad).sqrt();
    let field = move |p: [f64; 2], _side: i8| {
        let mut v = westergaard_stress(p, A, remote, mu, NU);
        if noisy {
            let f = 1.0 + 0.002 * hash_noise(p);
            v.iter_mut().for_each(|x| *x *= f);
            let (dx, dy) = (p[0] - A, p[1]);
            if ((dx * dx + dy * dy).sqrt() - r_bad).abs() < 1e-3 * H {
                let theta = dy.atan2(dx).to_degrees();
                let g = |c: f64| (-((theta - c) / 6.0).powi(2)).exp();
                // An isotropic stress raises sigma_norm by the same amount at every angle.
                let bump = 1.5 * scale * g(40.0);
                v[0] += bump;
                v[1] += bump;
                v[3] *= 1.0 - 0.6 * g(-20.0);
            }
        }
        Some(v)
    };
    choose_direction(&field, [A, 0.0], [1.0, 0.0], &settings(rule))
}

#[test]
fn robust_rule_rejects_a_corrupted_ring_and_keeps_the_others_within_two_degrees() {
    let clean = run(false, RingRule::Largest);
    let paper = run(true, RingRule::Largest);
    let robust = run(true, RingRule::Robust);
    println!("noise-free sigma_norm per ring {:?}", clean.theta_norm_deg);
    println!("noise-free SED per ring        {:?}", clean.theta_sed_deg);
    println!("largest, noisy: sigma_norm {:?}", paper.theta_norm_deg);
    println!("largest, noisy: SED        {:?}", paper.theta_sed_deg);
    for r in &robust.rings {
        println!(
            "robust ring {:.2e} m: {:?} | {:?}",
            r.radius_m, r.sigma_norm, r.sed
        );
    }
    println!(
        "theta_P: noise-free {:.3}, largest {:.3}, robust {:.3} deg",
        clean.theta_p_deg, paper.theta_p_deg, robust.theta_p_deg
    );
    // The corruption reaches the paper's rule.
    let off = |a: Option<f64>, b: Option<f64>| (a.unwrap() - b.unwrap()).abs();
    assert!(off(paper.theta_norm_deg[BAD], clean.theta_norm_deg[BAD]) > 10.0);
    assert!(off(paper.theta_sed_deg[BAD], clean.theta_sed_deg[BAD]) > 10.0);
    // The robust rule rejects it, and keeps the rest close to the noise-free picks.
    let mut worst: f64 = 0.0;
    for (k, r) in robust.rings.iter().enumerate() {
        for (pick, reference) in [
            (&r.sigma_norm, clean.theta_norm_deg[k]),
            (&r.sed, clean.theta_sed_deg[k]),
        ] {
            if k == BAD {
                assert!(!pick.kept, "ring {k}: the corrupted pick is kept: {pick:?}");
                continue;
            }
            assert!(pick.kept, "ring {k}: a clean pick rejected: {pick:?}");
            let e = (pick.theta_deg.unwrap() - reference.unwrap()).abs();
            worst = worst.max(e);
            assert!(e < 2.0, "ring {k}: kept pick {pick:?} is {e:.2} deg off");
        }
    }
    println!("worst kept pick off its noise-free ring: {worst:.3} deg");
    let e_p = (robust.theta_p_deg - clean.theta_p_deg).abs();
    assert!(
        e_p < 1.0,
        "robust theta_P {e_p:.3} deg off the noise-free one"
    );
}
