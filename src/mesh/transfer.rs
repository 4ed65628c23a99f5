//! Momentum- and energy-consistent velocity transfer between meshes
//! (`solver.velocity_transfer = "energy_consistent"`).
//!
//! Barycentric interpolation of a velocity field onto a new mesh (`mesh::map`) is exact for
//! a linear field but changes the kinetic energy of any other one: where the new mesh is
//! finer than the old one (the refined tip region of a running crack) the interpolant is
//! smoother than the old field, where it is coarser the lumped masses average it. The
//! correction keeps the interpolated field's shape and fixes its two integrals on the free
//! dofs.
//!
//! # The correction
//! With lumped masses m_i on the new mesh, F the free dofs (prescribed velocities are the
//! load programme's and stay), v_i the interpolated velocities and per component c = x, y:
//!
//! ```text
//!   M_c   = sum_{i in F, c} m_i                       free mass of component c    [kg]
//!   vbar_c = (1 / M_c) sum_{i in F, c} m_i v_i        its mass-weighted mean      [m/s]
//!   P*_c  = P_old,c - P_new,prescribed,c              the momentum the free dofs must carry
//!   K*    = K_old - K_new,prescribed                  the kinetic energy they must carry [J]
//!
//!   v'_i  = P*_c / M_c + s (v_i - vbar_c)             (i in F, component c)
//! ```
//!
//! The fluctuation v_i - vbar_c has zero momentum, so sum m_i v'_i = P*_c for any s, and
//! (the cross term vanishes for the same reason)
//!
//! ```text
//!   K(v') = sum_c (P*_c)^2 / (2 M_c) + s^2 K_f,    K_f = 1/2 sum_F m_i (v_i - vbar_c)^2
//!   s = sqrt((K* - sum_c (P*_c)^2 / (2 M_c)) / K_f)
//! ```
//!
//! which sets K(v') = K* exactly. When the target cannot be met with a real s >= 0 (the old
//! momentum alone carries more energy than K*, or the interpolated field has no
//! fluctuation) the velocities are left interpolated and [`Transfer::applied`] is false.

use crate::mesh::Mesh;

/// The momentum and kinetic energy of a velocity field on a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Linear momentum sum m_i v_i per component \[kg m/s\].
    pub momentum: [f64; 2],
    /// 1/2 sum m_i |v_i|^2 \[J\].
    pub kinetic: f64,
}

/// What [`correct_velocity`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer {
    /// The factor s on the fluctuation (1 when not applied) \[-\].
    pub scale: f64,
    /// Kinetic energy of the interpolated and of the corrected field (all dofs) \[J\].
    pub kinetic_interpolated: f64,
    pub kinetic_corrected: f64,
    /// False: the target was out of reach and the velocities were left interpolated.
    pub applied: bool,
}

/// Lumped nodal masses rho A t / 3 of `mesh`'s triangles \[kg\] (`rho` \[kg/m^3\], `t`
/// \[m\]), as the explicit solver lumps them.
pub fn lumped_mass(mesh: &Mesh, rho: f64, thickness: f64) -> Vec<f64> {
    let mut m = vec![0.0; mesh.nodes.len()];
    for tri in &mesh.triangles {
        let [a, b, c] = tri.map(|v| mesh.nodes[v as usize]);
        let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
        for &v in tri {
            m[v as usize] += rho * area * thickness / 3.0;
        }
    }
    m
}

/// Momentum and kinetic energy of the flat velocity `v` with nodal masses `mass`, over the
/// dofs where `keep(dof)` is true.
pub fn motion(v: &[f64], mass: &[f64], keep: impl Fn(usize) -> bool) -> Motion {
    let mut out = Motion::default();
    for (i, &vi) in v.iter().enumerate().filter(|(i, _)| keep(*i)) {
        let m = mass[i / 2];
        out.momentum[i % 2] += m * vi;
        out.kinetic += 0.5 * m * vi * vi;
    }
    out
}

/// Correct the interpolated velocities `v` (flat, new mesh, nodal masses `mass`) on the
/// dofs where `free[dof]` so that the whole field carries the momentum and kinetic energy
/// `target` (the old mesh's); the prescribed dofs are not changed (module doc).
pub fn correct_velocity(v: &mut [f64], mass: &[f64], free: &[bool], target: Motion) -> Transfer {
    let all = motion(v, mass, |_| true);
    let fixed = motion(v, mass, |i| !free[i]);
    let free_now = motion(v, mass, |i| free[i]);
    let mut m_free = [0.0; 2];
    for (i, _) in free.iter().enumerate().filter(|(_, f)| **f) {
        m_free[i % 2] += mass[i / 2];
    }
    let mean = [0, 1].map(|c| {
        if m_free[c] > 0.0 {
            free_now.momentum[c] / m_free[c]
        } else {
            0.0
        }
    });
    let p_target = [0, 1].map(|c| target.momentum[c] - fixed.momentum[c]);
    let k_target = target.kinetic - fixed.kinetic;
    let mut k_mean = 0.0;
    for c in 0..2 {
        if m_free[c] > 0.0 {
            k_mean += p_target[c] * p_target[c] / (2.0 * m_free[c]);
        }
    }
    let k_fluct: f64 = free
        .iter()
        .enumerate()
        .filter(|(_, f)| **f)
        .map(|(i, _)| 0.5 * mass[i / 2] * (v[i] - mean[i % 2]).powi(2))
        .sum();
    let s2 = (k_target - k_mean) / k_fluct;
    let unchanged = Transfer {
        scale: 1.0,
        kinetic_interpolated: all.kinetic,
        kinetic_corrected: all.kinetic,
        applied: false,
    };
    if !(s2.is_finite() && s2 >= 0.0 && k_fluct > 0.0) {
        return unchanged;
    }
    let s = s2.sqrt();
    for (i, vi) in v.iter_mut().enumerate() {
        if free[i] {
            let c = i % 2;
            let base = if m_free[c] > 0.0 {
                p_target[c] / m_free[c]
            } else {
                0.0
            };
            *vi = base + s * (*vi - mean[c]);
        }
    }
    Transfer {
        scale: s,
        kinetic_interpolated: all.kinetic,
        kinetic_corrected: motion(v, mass, |_| true).kinetic,
        applied: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Six nodes of unequal mass, one prescribed dof: the corrected field carries exactly
    /// the target momentum and kinetic energy, the prescribed dof is untouched, and the
    /// fluctuation keeps its shape (a pure scale about the mean).
    #[test]
    fn corrected_field_carries_the_target_momentum_and_energy() {
        let mass = [1.0, 2.0, 0.5, 3.0, 1.5, 2.5];
        let mut v: Vec<f64> = (0..12).map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.3).collect();
        let mut free = vec![true; 12];
        free[3] = false;
        let before = v.clone();
        let target = Motion {
            momentum: [0.4, -0.7],
            kinetic: 3.0,
        };
        let t = correct_velocity(&mut v, &mass, &free, target);
        assert!(t.applied);
        let got = motion(&v, &mass, |_| true);
        for c in 0..2 {
            assert!(
                (got.momentum[c] - target.momentum[c]).abs() < 1e-12,
                "{got:?}"
            );
        }
        assert!((got.kinetic - target.kinetic).abs() < 1e-12, "{got:?}");
        assert_eq!(v[3], before[3]);
        // shape kept: the differences between free x-dofs scale by s
        let d_before = before[0] - before[2];
        let d_after = v[0] - v[2];
        assert!((d_after - t.scale * d_before).abs() < 1e-12);
    }

    /// A target below the energy the momentum alone carries cannot be met: unchanged.
    #[test]
    fn unreachable_target_leaves_the_interpolated_field() {
        let mass = [1.0, 1.0];
        let mut v = vec![1.0, 0.0, 3.0, 0.0];
        let target = Motion {
            momentum: [4.0, 0.0],
            kinetic: 1.0, // (4)^2 / (2 * 2) = 4 > 1
        };
        let t = correct_velocity(&mut v, &mass, &[true; 4], target);
        assert!(!t.applied);
        assert_eq!(v, vec![1.0, 0.0, 3.0, 0.0]);
    }
}
