//! Shared set-up of the solver tests: materials, laws, loads and cases on structured
//! rectangles (`tearpath::mesh::structured`).
#![allow(dead_code)]

use tearpath::case::{Case, CohesiveLaw, Component, Load, Material, MaterialModel};
use tearpath::mesh::structured::{default_settings, rectangle_case};
use tearpath::solver::{Solver, SolverState};

pub fn material(model: MaterialModel, e: f64, nu: f64, rho: f64) -> Material {
    Material {
        model,
        young_modulus: e,
        poisson_ratio: nu,
        density: rho,
    }
}

pub fn linear(e: f64, nu: f64, rho: f64) -> Material {
    material(MaterialModel::LinearElastic, e, nu, rho)
}

pub fn law(strength: f64, g_c: f64, elastic_fraction: f64, beta: f64, contact: f64) -> CohesiveLaw {
    CohesiveLaw {
        strength,
        fracture_energy: g_c,
        elastic_fraction,
        shear_weight: beta,
        contact_factor: contact,
    }
}

/// A law that never matters (no cohesive pairs in the mesh).
pub fn any_law() -> CohesiveLaw {
    law(1e6, 100.0, 0.01, 1.0, 10.0)
}

pub fn fixed(boundary: &str, comps: &[Component]) -> Load {
    Load::Fixed {
        boundary: boundary.into(),
        components: comps.to_vec(),
    }
}

pub fn pull(boundary: &str, component: Component, velocity: f64, ramp_time: f64) -> Load {
    Load::Displacement {
        boundary: boundary.into(),
        component,
        velocity,
        ramp_time,
    }
}

/// A case on a `w x h` rectangle of thickness `t`, default solver settings changed by `f`.
pub fn case(
    w: f64,
    h: f64,
    t: f64,
    m: Material,
    l: CohesiveLaw,
    loads: Vec<Load>,
    f: impl FnOnce(&mut tearpath::case::SolverSettings),
) -> Case {
    let mut s = default_settings();
    f(&mut s);
    rectangle_case(w, h, t, m, l, loads, s)
}

/// Set u and v from functions of the reference position and declare it the initial
/// condition of the energy balance.
pub fn set_initial(
    solver: &mut Solver,
    nodes: &[[f64; 2]],
    u: impl Fn([f64; 2]) -> [f64; 2],
    v: impl Fn([f64; 2]) -> [f64; 2],
) {
    let mut st: SolverState = solver.state().unwrap();
    for (i, &p) in nodes.iter().enumerate() {
        let (a, b) = (u(p), v(p));
        st.u[2 * i] = a[0];
        st.u[2 * i + 1] = a[1];
        st.v[2 * i] = b[0];
        st.v[2 * i + 1] = b[1];
    }
    solver.set_state(&st).unwrap();
    solver.reset_energy_reference();
}
