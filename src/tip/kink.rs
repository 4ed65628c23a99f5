//! The K-based direction criteria: the kink angle from the stress intensity factors (and
//! the T-stress) of the interaction integral ([`crate::tip::sif`]), beside the ring
//! criteria of [`crate::tip::criterion`], which sample the stress itself.
//!
//! | criterion (`propagation.criterion`) | angle | source |
//! |---|---|---|
//! | `mts` | K_I sin t + K_II (3 cos t - 1) = 0 | Erdogan and Sih 1963 ([`crate::tip::lefm::mts_angle`]) |
//! | `gmts` | largest hoop stress of the K + T field at r = r_c | Smith, Ayatollahi and Pavier 2001 ([`crate::tip::lefm::gmts_angle_within`]) |
//! | `k_sed` | smallest S(t) of the singular field, side opposite K_II | Sih 1974 ([`crate::tip::lefm::min_sed_angle`]) |
//! | `g_max` | largest energy release rate of the kinked crack | Hussain, Pu and Underwood 1974 ([`g_kinked`]) |
//!
//! Angles are from the crack direction, counter-clockwise positive; K_II > 0 kinks to
//! negative angles (the convention of [`crate::tip::sif`]).
//!
//! # Energy release rate of a kinked crack (Hussain, Pu and Underwood 1974)
//! For a crack with K_I, K_II that kinks by t (an infinitesimal kink), the stress intensity
//! factors at the kink's tip are (Hussain, Pu and Underwood 1974, ASTM STP 560, pp. 2-28,
//! eqs. 48-49, with gamma = t / pi, written in this crate's sign convention):
//!
//! ```text
//!   f(t)   = 4 / (3 + cos^2 t) * ((1 - gamma) / (1 + gamma))^(gamma / 2)
//!   K_I*   = f(t) (K_I cos t - 3/2 K_II sin t)
//!   K_II*  = f(t) (K_II cos t + 1/2 K_I sin t)
//!   G(t)   = (K_I*^2 + K_II*^2) / E'
//!          = 4 / E' (3 + cos^2 t)^-2 ((1 - gamma)/(1 + gamma))^gamma
//!            [ (1 + 3 cos^2 t) K_I^2 - 8 sin t cos t K_I K_II + (9 - 5 cos^2 t) K_II^2 ]
//! ```
//!
//! G(0) = (K_I^2 + K_II^2) / E' (the straight crack's), and G is even in t for pure mode
//! II. The G_max criterion takes the t in (-pi/2, pi/2) where G is largest (a scan every
//! 0.25 deg, the best interval refined by golden-section search).

use crate::tip::lefm::{gmts_angle_within, min_sed_angle, mts_angle};

/// Energy release rate of the crack kinked by `t` \[rad\] (module doc, Hussain, Pu and
/// Underwood 1974) times E' \[Pa m\]: G(t) E' for K_I, K_II \[Pa sqrt(m)\].
pub fn g_kinked(k1: f64, k2: f64, t: f64) -> f64 {
    let (s, c) = t.sin_cos();
    let gamma = t / std::f64::consts::PI;
    let shape = 4.0 / (3.0 + c * c).powi(2) * ((1.0 - gamma) / (1.0 + gamma)).powf(gamma);
    shape * ((1.0 + 3.0 * c * c) * k1 * k1 - 8.0 * s * c * k1 * k2 + (9.0 - 5.0 * c * c) * k2 * k2)
}

/// The G_max kink angle \[rad\] (module doc): the t where [`g_kinked`] is largest, on the
/// side opposite the sign of K_II, t in \[-89.75, 0\] deg for K_II > 0 and in
/// \[0, 89.75\] deg for K_II < 0 (for K_I >= 0 the cross term -8 sin t cos t K_I K_II makes
/// that side the larger; for pure mode II G is even in t and the side is the convention of
/// [`crate::tip::lefm::mts_angle`]). 0 when K_II = 0.
pub fn g_max_angle(k1: f64, k2: f64) -> f64 {
    if k2 == 0.0 {
        return 0.0;
    }
    let side = -k2.signum();
    let lim = 89.75f64.to_radians();
    let step = 0.25f64.to_radians();
    let n = (lim / step).round() as usize;
    let at = |i: usize| side * lim * i as f64 / n as f64;
    let g = |t: f64| g_kinked(k1, k2, t);
    let best = (0..=n)
        .max_by(|&a, &b| g(at(a)).total_cmp(&g(at(b))))
        .unwrap_or(0);
    // Golden-section search on the two intervals around the best sample.
    let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(n)));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (x1, x2) = (b - r * (b - a), a + r * (b - a));
        if g(x1) < g(x2) {
            a = x1;
        } else {
            b = x2;
        }
    }
    0.5 * (a + b)
}

/// Every K-based criterion's angle at one tip \[deg\] (module doc), as `path.json` records
/// them at every increment whatever the criterion in use.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KAngles {
    /// Maximum tangential stress (Erdogan and Sih 1963) \[deg\].
    pub mts_deg: f64,
    /// Generalized MTS with T at the critical distance r_c (Smith, Ayatollahi and Pavier
    /// 2001), within the case's theta range \[deg\].
    pub gmts_deg: Option<f64>,
    /// Minimum strain energy density of the singular field (Sih 1974) \[deg\].
    pub k_sed_deg: f64,
    /// Maximum energy release rate of the kinked crack (Hussain, Pu and Underwood 1974)
    /// \[deg\].
    pub g_max_deg: f64,
}

impl KAngles {
    /// The four angles of K_I, K_II \[Pa sqrt(m)\], T \[Pa\], Poisson's ratio `nu` (plane
    /// strain), the critical distance `r_c` \[m\] and the half-range `range` \[rad\] GMTS
    /// searches within.
    pub fn of(k1: f64, k2: f64, t_stress: f64, nu: f64, r_c: f64, range: f64) -> KAngles {
        KAngles {
            mts_deg: mts_angle(k1, k2).to_degrees(),
            gmts_deg: gmts_angle_within(k1, k2, t_stress, r_c, range).map(f64::to_degrees),
            k_sed_deg: min_sed_angle(k1, k2, nu).to_degrees(),
            g_max_deg: g_max_angle(k1, k2).to_degrees(),
        }
    }
}

/// The K's, T and the K-based angles at one tip of a direction step (`path.json`, `k`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TipK {
    /// K_I \[Pa sqrt(m)\].
    pub k1: f64,
    /// K_II \[Pa sqrt(m)\] (sign: [`crate::tip::sif`]).
    pub k2: f64,
    /// T-stress \[Pa\].
    pub t_stress: f64,
    /// Outer radius of the interaction integral's domain \[m\] (inner: half of it).
    pub domain_radius_m: f64,
    /// Cohesive crack pairs inside the domain: their tractions are not in the integral
    /// ([`crate::tip::sif::Sif::cohesive_pairs_in_domain`]) \[-\].
    pub cohesive_pairs_in_domain: usize,
    /// The critical distance GMTS read the field at \[m\].
    pub critical_distance_m: f64,
    /// Every K-based criterion's angle \[deg\].
    pub angles: KAngles,
}

/// Smallest outer radius of the domain, in tip sizes \[-\]: the inner radius (half of it)
/// keeps two tip elements between the tip and the quadrature ([`crate::tip::sif`],
/// "The q-function and the domain").
pub const DOMAIN_MIN_TIP_SIZES: f64 = 4.0;

/// The outer radius of the interaction integral's domain at a tip \[m\]: the outermost
/// direction ring `ring_out` (the K's then describe the field the rings read), at least
/// [`DOMAIN_MIN_TIP_SIZES`] x 2 tip sizes `h`, and at most 0.8 x `clearance`, the distance to
/// the nearest free boundary or hole (the domain must reach no boundary but the crack
/// faces). `None` when that leaves less than [`DOMAIN_MIN_TIP_SIZES`] tip sizes.
pub fn domain_radius(ring_out: f64, h: f64, clearance: f64) -> Option<f64> {
    let r = ring_out
        .max(2.0 * DOMAIN_MIN_TIP_SIZES * h)
        .min(0.8 * clearance);
    (r >= DOMAIN_MIN_TIP_SIZES * h).then_some(r)
}

impl TipK {
    /// From the interaction integral's result `sif`, the critical distance `r_c` \[m\] and
    /// the half-range of the kink angles `range` \[rad\] (GMTS searches within it).
    pub fn of(sif: &crate::tip::sif::Sif, r_c: f64, range: f64) -> TipK {
        TipK {
            k1: sif.k1,
            k2: sif.k2,
            t_stress: sif.t_stress,
            domain_radius_m: sif.r_out,
            cohesive_pairs_in_domain: sif.cohesive_pairs_in_domain,
            critical_distance_m: r_c,
            angles: KAngles::of(sif.k1, sif.k2, sif.t_stress, sif.nu, r_c, range),
        }
    }

    /// The angle of the K-based `criterion` \[deg\]; `None` for a ring criterion, or GMTS
    /// without an angle.
    pub fn angle_of(&self, criterion: crate::case::Criterion) -> Option<f64> {
        use crate::case::Criterion;
        match criterion {
            Criterion::Mts => Some(self.angles.mts_deg),
            Criterion::Gmts => self.angles.gmts_deg,
            Criterion::KSed => Some(self.angles.k_sed_deg),
            Criterion::GMax => Some(self.angles.g_max_deg),
            Criterion::Mean | Criterion::SigmaNorm | Criterion::Sed => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinked_g_is_the_straight_crack_g_at_zero_and_even_in_mode_two() {
        for (k1, k2) in [(1.0, 0.0), (0.3, 0.7), (0.0, 1.0), (1.0, -0.4)] {
            let g0 = g_kinked(k1, k2, 0.0);
            assert!((g0 - (k1 * k1 + k2 * k2)).abs() < 1e-12, "{g0}");
        }
        for t in [0.1, 0.5, 1.2] {
            assert!((g_kinked(0.0, 1.0, t) - g_kinked(0.0, 1.0, -t)).abs() < 1e-12);
        }
        // The factors K_I*, K_II* squared and summed are G E' (module doc).
        let (k1, k2, t) = (0.8f64, 0.35f64, -0.6f64);
        let gamma = t / std::f64::consts::PI;
        let f = 4.0 / (3.0 + t.cos().powi(2)) * ((1.0 - gamma) / (1.0 + gamma)).powf(0.5 * gamma);
        let ki = f * (k1 * t.cos() - 1.5 * k2 * t.sin());
        let kii = f * (k2 * t.cos() + 0.5 * k1 * t.sin());
        assert!((ki * ki + kii * kii - g_kinked(k1, k2, t)).abs() < 1e-12);
    }

    #[test]
    fn g_max_is_a_stationary_maximum_on_the_mts_side_and_near_it() {
        assert_eq!(g_max_angle(1.0, 0.0), 0.0);
        for k in 1..=36 {
            let psi = (k as f64 * 2.5).to_radians();
            let (k1, k2) = (psi.cos(), psi.sin());
            let t = g_max_angle(k1, k2);
            let h = 1e-5;
            let slope = (g_kinked(k1, k2, t + h) - g_kinked(k1, k2, t - h)) / (2.0 * h);
            assert!(slope.abs() < 1e-6, "psi {k}: slope {slope}");
            assert!(g_kinked(k1, k2, t) >= g_kinked(k1, k2, t + 0.01));
            assert!(g_kinked(k1, k2, t) >= g_kinked(k1, k2, t - 0.01));
            // Same side as MTS; the two criteria differ by a few degrees at most (both
            // are the local-symmetry family; pure mode II: MTS -70.5, G_max -75.2 deg).
            let m = mts_angle(k1, k2);
            assert!(
                t < 0.0 && (t - m).abs().to_degrees() < 6.0,
                "psi {}: {} vs MTS {}",
                k as f64 * 2.5,
                t.to_degrees(),
                m.to_degrees()
            );
            // Antisymmetric in K_II (G(K_I, -K_II, t) = G(K_I, K_II, -t)), to the precision
            // of a search on a flat maximum.
            assert!(
                (g_max_angle(k1, -k2) + t).abs() < 1e-6,
                "antisymmetric in K_II"
            );
        }
    }

    #[test]
    fn k_angles_take_t_only_in_gmts() {
        let a = KAngles::of(1.0, 0.5, 0.0, 0.3, 1e-3, 70.5f64.to_radians());
        assert!((a.gmts_deg.unwrap() - a.mts_deg).abs() < 1e-9);
        let b = KAngles::of(1.0, 0.5, -20.0, 0.3, 1e-3, 70.5f64.to_radians());
        assert!(
            b.gmts_deg.unwrap() > b.mts_deg,
            "negative T turns GMTS towards the crack line"
        );
        assert_eq!(
            (a.mts_deg, a.k_sed_deg, a.g_max_deg),
            (b.mts_deg, b.k_sed_deg, b.g_max_deg)
        );
    }
}
