//! Patch tests of the T3 element in the explicit solver (Irons and Razzaque 1972;
//! Zienkiewicz and Taylor, The Finite Element Method, vol. 1, sec. 9.3).
//!
//! ```text
//!   +--+--+--+--+--+--+   irregular mesh: interior nodes moved at random by up to
//!   | / \ | / \ | / \ |   30 % of a cell; boundary free (no loads)
//!   +--+--+--+--+--+--+
//!   u = c + A X  (linear)  ->  every element: sigma = D sym(A) exactly,
//!                              every interior node: f_int = 0
//!   u = (R - I) X + c      ->  neo-Hookean: zero stress and force for any rotation
//! ```
use crate::support;

use support::solver::*;
use tearpath::case::MaterialModel;
use tearpath::fem::material::{linear_stress, neo_hookean_cauchy, Lame};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

fn irregular() -> tearpath::mesh::Mesh {
    let mut s = RectSpec::new(2.0, 1.0, 6, 4);
    s.perturb = 0.3;
    rectangle(&s)
}

fn interior(m: &tearpath::mesh::Mesh) -> Vec<usize> {
    let on_boundary: Vec<u32> = m.groups.iter().flat_map(|g| g.nodes.clone()).collect();
    (0..m.nodes.len())
        .filter(|i| !on_boundary.contains(&(*i as u32)))
        .collect()
}

fn solver(m: &tearpath::mesh::Mesh, model: MaterialModel) -> Solver {
    let c = case(
        2.0,
        1.0,
        0.1,
        material(model, 1e9, 0.3, 1000.0),
        any_law(),
        vec![],
        |_| {},
    );
    Solver::new(m, &c).unwrap()
}

#[test]
fn linear_field_gives_exact_constant_stress_and_no_interior_force() {
    let m = irregular();
    let mut s = solver(&m, MaterialModel::LinearElastic);
    let a = [[1e-3, 2e-4], [-5e-4, 3e-4]];
    set_initial(
        &mut s,
        &m.nodes,
        |p| {
            [
                1e-3 + a[0][0] * p[0] + a[0][1] * p[1],
                -2e-3 + a[1][0] * p[0] + a[1][1] * p[1],
            ]
        },
        |_| [0.0; 2],
    );
    let mat = material(MaterialModel::LinearElastic, 1e9, 0.3, 1000.0);
    let want = linear_stress(Lame::of(&mat), [a[0][0], a[1][1], a[0][1] + a[1][0]]);
    let scale = want.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    for e in 0..m.triangles.len() {
        let got = s.element_stress(e);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-9 * scale,
                "element {e} component {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
    }
    // nodal force scale: sigma x cell size x thickness
    let f = s.internal_force();
    let fscale = scale * 0.25 * 0.1;
    for i in interior(&m) {
        assert!(
            f[2 * i].abs() < 1e-9 * fscale && f[2 * i + 1].abs() < 1e-9 * fscale,
            "interior node {i}: f = ({}, {})",
            f[2 * i],
            f[2 * i + 1]
        );
    }
    // the boundary forces are the tractions sigma . n integrated: total force is zero
    let (fx, fy): (f64, f64) =
        (0..m.nodes.len()).fold((0.0, 0.0), |(x, y), i| (x + f[2 * i], y + f[2 * i + 1]));
    assert!(fx.abs() < 1e-9 * fscale && fy.abs() < 1e-9 * fscale);
    // strain energy = 1/2 sigma : eps x volume
    let e = s.energies();
    let w = 0.5 * (want[0] * a[0][0] + want[1] * a[1][1] + want[2] * (a[0][1] + a[1][0]));
    assert!((e.strain - w * 2.0 * 0.1).abs() < 1e-9 * e.strain);
}

#[test]
fn rigid_motion_gives_zero_force_small_strain() {
    let m = irregular();
    let mut s = solver(&m, MaterialModel::LinearElastic);
    let th = 1e-3; // infinitesimal rotation: u = c + th (-Y, X) is stress-free in small strain
    set_initial(
        &mut s,
        &m.nodes,
        |p| [0.3 - th * p[1], -0.1 + th * p[0]],
        |_| [0.0; 2],
    );
    let f = s.internal_force();
    let fscale = 1e9 * th * 0.25 * 0.1;
    assert!(
        f.iter().all(|x| x.abs() < 1e-9 * fscale),
        "max |f| {}",
        f.iter().fold(0.0f64, |a, b| a.max(b.abs()))
    );
    for e in 0..m.triangles.len() {
        assert!(s
            .element_stress(e)
            .iter()
            .all(|x| x.abs() < 1e-9 * 1e9 * th));
    }
}

#[test]
fn neo_hookean_large_rotation_is_stress_free_and_homogeneous_stretch_is_exact() {
    let m = irregular();
    let mut s = solver(&m, MaterialModel::NeoHookean);
    let (c, sn) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    set_initial(
        &mut s,
        &m.nodes,
        |p| {
            [
                c * p[0] - sn * p[1] - p[0] + 0.5,
                sn * p[0] + c * p[1] - p[1] - 0.2,
            ]
        },
        |_| [0.0; 2],
    );
    let mu = material(MaterialModel::NeoHookean, 1e9, 0.3, 1000.0).mu();
    for e in 0..m.triangles.len() {
        let st = s.element_stress(e);
        assert!(
            st.iter().all(|x| x.abs() < 1e-9 * mu),
            "element {e}: {st:?}"
        );
        assert!(s.element_sed(e).abs() < 1e-9 * mu);
    }
    let f = s.internal_force();
    assert!(f.iter().all(|x| x.abs() < 1e-9 * mu * 0.25 * 0.1));
    // a homogeneous finite deformation F: the same Cauchy stress everywhere, interior
    // nodes in equilibrium
    let ff = [[1.3, 0.2], [0.1, 0.9]];
    set_initial(
        &mut s,
        &m.nodes,
        |p| {
            [
                (ff[0][0] - 1.0) * p[0] + ff[0][1] * p[1],
                ff[1][0] * p[0] + (ff[1][1] - 1.0) * p[1],
            ]
        },
        |_| [0.0; 2],
    );
    let mat = material(MaterialModel::NeoHookean, 1e9, 0.3, 1000.0);
    let want = neo_hookean_cauchy(Lame::of(&mat), ff).unwrap();
    for e in 0..m.triangles.len() {
        let got = s.element_stress(e);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-9 * mu,
                "element {e}: {got:?} vs {want:?}"
            );
        }
    }
    let f = s.internal_force();
    for i in interior(&m) {
        assert!(f[2 * i].abs() < 1e-8 * mu * 0.025 && f[2 * i + 1].abs() < 1e-8 * mu * 0.025);
    }
}
