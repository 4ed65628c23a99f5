//! Static Newton equilibrium of a neo-Hookean block under prescribed displacement against
//! the closed-form homogeneous plane-strain states (Bonet and Wood, Nonlinear Continuum
//! Mechanics, sec. 6.4.3: P = mu (F - F^-T) + lambda ln J F^-T, sigma = P F^T / J).
//!
//! ```text
//!   uniaxial:              top, bottom traction-free
//!   u_x = 0 |====================| u_x = 0.5 L  (right, prescribed)
//!   (left)  |                    |
//!           +--------------------+  corner (0, 0): u_y = 0
//!
//!   F = diag(l1, l2, 1), l1 = 1.5:
//!     P_22 = mu (l2 - 1/l2) + lambda ln(l1 l2) / l2 = 0     (l2 by bisection)
//!     P_11 = mu (l1 - 1/l1) + lambda ln(l1 l2) / l1          (= right reaction / (H t))
//!
//!   general:  u = (F - I) X on the whole boundary, F = [[1.3, 0.2], [-0.1, 0.85]]:
//!     sigma = (mu (F F^T - I) + lambda ln J I) / J in every element
//! ```
//!
//! A linear triangle represents a homogeneous deformation exactly, so on any mesh the
//! finite element solution is the closed form up to the Newton tolerance (1e-8 of the
//! reaction norm): the tolerance asked here is 1e-6 relative. The meshes are distorted
//! (interior nodes moved by 30% of a cell) so that the interior nodes do carry the
//! solution, and Newton starts from rest (the prescribed stretch is applied by the first
//! step). The loads go through `StaticProblem::from_case`, the Dirichlet build of the
//! equilibrium direction state, and the element stress and energy that the direction
//! criterion reads (`fem::values::neo_hookean_element_value`) are the explicit solver's.
use crate::support;

use support::solver::*;
use tearpath::case::MaterialModel;
use tearpath::fem::material::{neo_hookean_sed, Lame};
use tearpath::fem::values::neo_hookean_element_value;
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::mesh::Mesh;
use tearpath::solve::explicit::Solver;
use tearpath::solve::linear::StaticProblem;
use tearpath::solve::newton::{solve_neo_hookean, NewtonSettings};

fn distorted(l: f64, h: f64, nx: usize, ny: usize) -> Mesh {
    let mut spec = RectSpec::new(l, h, nx, ny);
    spec.perturb = 0.3;
    rectangle(&spec)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn uniaxial_stretch_to_fifty_percent_matches_the_closed_form() {
    let (l, h, t) = (1.0, 0.4, 0.01);
    let mut m = distorted(l, h, 12, 5);
    // Gelatin's Poisson ratio: nearly incompressible, lambda = 9 mu.
    let mat = material(MaterialModel::NeoHookean, 5200.0, 0.45, 1000.0);
    let (lambda, mu) = (mat.lambda(), mat.mu());
    // Past the ramp, u_x(right) = V (t - ramp / 2) = 0.5 L at t = 1.
    let (ramp, t_load) = (0.2, 1.0);
    let v = 0.5 * l / (t_load - 0.5 * ramp);
    let c = uniaxial_case(&mut m, (l, h, t), mat, v, ramp);
    let prob = StaticProblem::from_case(&m, &c, t_load).unwrap();
    let u0 = vec![0.0; 2 * m.nodes.len()];
    let eq = solve_neo_hookean(&prob, &u0, &NewtonSettings::default()).unwrap();
    let r = &eq.report;
    assert!(r.iterations <= 10, "{r:?}");

    let l1 = 1.5;
    let (l2, p11) = neo_hookean_uniaxial(lambda, mu, l1);
    let j = l1 * l2;
    let right = &m.group("right").unwrap().nodes;
    for &i in right {
        assert!(
            (eq.u[2 * i as usize] - 0.5 * l).abs() < 1e-15,
            "right edge at its value"
        );
    }
    // Lateral stretch from every top node, nominal stress from the right reaction.
    for &i in &m.group("top").unwrap().nodes {
        let y = m.nodes[i as usize][1] + eq.u[2 * i as usize + 1];
        assert!(rel(y / h, l2) < 1e-6, "top node {i}: {} vs {l2}", y / h);
    }
    let rx: f64 = right.iter().map(|&i| eq.reactions[2 * i as usize]).sum();
    assert!(
        rel(rx / (h * t), p11) < 1e-6,
        "nominal stress {} vs {p11}",
        rx / (h * t)
    );
    // Every element: Cauchy s_xx = P_11 l1 / J, s_yy = s_xy = 0, W of F.
    let w = neo_hookean_sed(Lame { lambda, mu }, [[l1, 0.0], [0.0, l2]]).unwrap();
    for e in 0..m.triangles.len() {
        let s = neo_hookean_element_value(&m, Lame { lambda, mu }, &eq.u, e);
        assert!(rel(s[0], p11 * l1 / j) < 1e-6, "element {e}: s_xx {}", s[0]);
        assert!(
            s[1].abs() < 1e-6 * s[0] && s[2].abs() < 1e-6 * s[0],
            "element {e}: {s:?}"
        );
        assert!(rel(s[3], w) < 1e-6, "element {e}: W {} vs {w}", s[3]);
    }
    // The explicit solver, put in this state, reports the same stress and energy.
    let mut solver = Solver::new(&m, &c).unwrap();
    let mut st = solver.state().unwrap();
    st.u = eq.u.clone();
    st.time = t_load;
    solver.set_state(&st).unwrap();
    for e in 0..m.triangles.len() {
        let s = neo_hookean_element_value(&m, Lame { lambda, mu }, &eq.u, e);
        let se = solver.element_stress(e);
        for k in 0..3 {
            assert!((s[k] - se[k]).abs() <= 1e-12 * s[0].abs(), "element {e}");
        }
        assert!(rel(solver.element_sed(e), s[3]) < 1e-12, "element {e}");
    }
}

#[test]
fn a_general_homogeneous_deformation_gives_the_closed_form_cauchy_stress() {
    let (l, h) = (1.0, 0.6);
    let m = distorted(l, h, 9, 6);
    let mat = material(MaterialModel::NeoHookean, 5200.0, 0.45, 1000.0);
    let (lambda, mu) = (mat.lambda(), mat.mu());
    let f = [[1.3, 0.2], [-0.1, 0.85]];
    let mut prob = StaticProblem::new(&m, Lame { lambda, mu }, 0.01);
    for (v, p) in m.nodes.iter().enumerate() {
        let on_boundary = p[0].abs() < 1e-12
            || p[1].abs() < 1e-12
            || (p[0] - l).abs() < 1e-12
            || (p[1] - h).abs() < 1e-12;
        if on_boundary {
            prob.fix(v, 0, (f[0][0] - 1.0) * p[0] + f[0][1] * p[1]);
            prob.fix(v, 1, f[1][0] * p[0] + (f[1][1] - 1.0) * p[1]);
        }
    }
    let u0 = vec![0.0; 2 * m.nodes.len()];
    let eq = solve_neo_hookean(&prob, &u0, &NewtonSettings::default()).unwrap();
    let j = f[0][0] * f[1][1] - f[0][1] * f[1][0];
    let b = |a: usize, c: usize| f[a][0] * f[c][0] + f[a][1] * f[c][1];
    let want = [
        (mu * (b(0, 0) - 1.0) + lambda * j.ln()) / j,
        (mu * (b(1, 1) - 1.0) + lambda * j.ln()) / j,
        mu * b(0, 1) / j,
    ];
    let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for e in 0..m.triangles.len() {
        let s = neo_hookean_element_value(&m, Lame { lambda, mu }, &eq.u, e);
        for k in 0..3 {
            assert!(
                (s[k] - want[k]).abs() < 1e-6 * scale,
                "element {e} component {k}: {} vs {}",
                s[k],
                want[k]
            );
        }
    }
    // Interior nodes at the homogeneous position, though they started at rest.
    for (v, p) in m.nodes.iter().enumerate() {
        let ux = (f[0][0] - 1.0) * p[0] + f[0][1] * p[1];
        let uy = f[1][0] * p[0] + (f[1][1] - 1.0) * p[1];
        assert!((eq.u[2 * v] - ux).abs() < 1e-6 * l, "node {v}");
        assert!((eq.u[2 * v + 1] - uy).abs() < 1e-6 * l, "node {v}");
    }
}
