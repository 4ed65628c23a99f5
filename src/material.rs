//! Constitutive laws, plane strain: small-strain linear elastic and compressible
//! neo-Hookean (finite strain).
//!
//! These are the reference (scalar, readable) forms. The explicit solver may use fused,
//! specialised kernels; they must agree with these functions (tested there).

use crate::case::Material;

/// Lame parameters (lambda, mu) \[Pa\] of a material.
pub fn lame(m: &Material) -> (f64, f64) {
    (m.lambda(), m.mu())
}

/// Plane-strain linear elastic stress `[s_xx, s_yy, s_xy]` \[Pa\] from the Voigt strain
/// `[e_xx, e_yy, gamma_xy]`: sigma = lambda tr(eps) I + 2 mu eps.
pub fn linear_stress(lambda: f64, mu: f64, eps: [f64; 3]) -> [f64; 3] {
    let tr = eps[0] + eps[1];
    [
        lambda * tr + 2.0 * mu * eps[0],
        lambda * tr + 2.0 * mu * eps[1],
        mu * eps[2],
    ]
}

/// Out-of-plane stress of plane strain, s_zz = lambda (e_xx + e_yy) \[Pa\].
pub fn linear_stress_zz(lambda: f64, eps: [f64; 3]) -> f64 {
    lambda * (eps[0] + eps[1])
}

/// Small-strain energy density W = 1/2 sigma : eps \[J/m^3\] (plane strain; e_zz = 0).
pub fn linear_sed(lambda: f64, mu: f64, eps: [f64; 3]) -> f64 {
    let s = linear_stress(lambda, mu, eps);
    0.5 * (s[0] * eps[0] + s[1] * eps[1] + s[2] * eps[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniaxial_strain_stress_is_p_wave_modulus() {
        let (l, m) = (2.0, 3.0);
        let s = linear_stress(l, m, [1e-3, 0.0, 0.0]);
        assert!((s[0] - (l + 2.0 * m) * 1e-3).abs() < 1e-15);
        assert!((s[1] - l * 1e-3).abs() < 1e-15);
        assert!((linear_sed(l, m, [1e-3, 0.0, 0.0]) - 0.5 * (l + 2.0 * m) * 1e-6).abs() < 1e-18);
    }
}
