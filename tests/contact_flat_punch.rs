//! A rigid flat punch, wider than the block, pressed on an elastic block's top (plane
//! strain), then slid sideways with friction.
//!
//! ```text
//!        ====================================   rigid punch, face at y = H - d
//!          +--------------------------+
//!  rollers |                          | free      W x H, linear elastic
//!  (u_x=0) |                          |
//!          +--------------------------+
//!            bottom: u_y = 0 (pressing), u_x = u_y = 0 (sliding)
//! ```
//!
//! Pressing (frictionless, bottom on rollers, left on rollers): the block is in uniaxial
//! plane-strain compression, sigma_yy = -E' eps, E' = E / (1 - nu^2) (Timoshenko and
//! Goodier, Theory of Elasticity, sec. 3). The penalty adds the compliance 1 / k_n in
//! series: a punch travel d gives p = d / (H / E' + 1 / k_n) and the force F = p W t
//! (the penalty law of `tearpath::fem::contact`). Held still and damped to rest, the tool
//! force must match F within 1%, equal the bottom's reaction, the penetration must be
//! p / k_n (the stated penalty tolerance), and the tool's work must balance the strain,
//! penalty and damping energies within 1%.
//!
//! Sliding (Coulomb, mu = 0.3; bottom fixed): once every top node slides, the tangential
//! force is mu times the normal force (Coulomb's law, Wriggers, Computational Contact
//! Mechanics, 2006, sec. 5.2), within 2%; the energy balance with the friction dissipation
//! holds within 1%; and the dissipation of the sliding phase equals the friction force
//! times the slip (tool travel minus the top's mean travel) within 5%.
use crate::support;

use support::solver::*;
use tearpath::case::tools::{generate, Tool, ToolContact, ToolMotion};
use tearpath::case::Component::{X, Y};
use tearpath::case::{Case, ToolShapeFile};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

const W: f64 = 0.02;
const H: f64 = 0.01;
const T: f64 = 0.01;
const E: f64 = 1e6;
const NU: f64 = 0.3;
const RHO: f64 = 1000.0;
const NX: usize = 20;
const NY: usize = 10;

/// The punch: 3 W wide, face centred on the top edge, moved along `path` ([t, dx, dy]).
fn punch(mu: f64, path: Vec<[f64; 3]>) -> Tool {
    let shape = ToolShapeFile::FlatPunch {
        center: [0.5 * W, H],
        axis: [0.0, -1.0],
        width: 3.0 * W,
        length: H,
    };
    let (outline, tip) = generate(&shape, [0.0, -1.0]);
    let h = W / NX as f64;
    let e_plane = E / (1.0 - NU * NU);
    Tool {
        name: "punch".into(),
        shape: outline,
        axis: [0.0, -1.0],
        tip,
        motion: ToolMotion::Path { points: path },
        friction: mu,
        contact: ToolContact {
            penalty: 10.0 * e_plane / h,
            tangential_penalty: 10.0 * e_plane / h,
            start_tolerance: 0.0,
            mesh_size: h,
            mesh_radius: h,
            lookahead: h,
        },
        generator: shape,
    }
}

/// Damping of about 0.6 of critical on the block's first compression mode
/// (omega_1 = pi c_d / 2 H).
fn damping() -> f64 {
    let c_d = linear(E, NU, RHO).wave_speed();
    0.6 * 2.0 * std::f64::consts::PI * c_d / (2.0 * H)
}

fn block_case(loads: Vec<tearpath::case::Load>, tool: Tool) -> Case {
    let mut c = case(W, H, T, linear(E, NU, RHO), any_law(), loads, |s| {
        s.damping = damping();
    });
    c.tools = vec![tool];
    c
}

/// The time a compression wave takes across the block's height \[s\].
fn crossing() -> f64 {
    H / linear(E, NU, RHO).wave_speed()
}

#[test]
fn flat_punch_compression_matches_the_uniaxial_closed_form_with_the_penalty_in_series() {
    let d = 0.01 * H;
    let tr = 40.0 * crossing();
    let tool = punch(
        0.0,
        vec![[0.0, 0.0, 0.0], [tr, 0.0, -d], [3.0 * tr, 0.0, -d]],
    );
    let k_n = tool.contact.penalty;
    let c = block_case(vec![fixed("bottom", &[Y]), fixed("left", &[X])], tool);
    let m = rectangle(&RectSpec::new(W, H, NX, NY));
    let mut s = Solver::new(&m, &c).unwrap();
    assert!(s.stable_step().dt_contact.is_some());
    s.run_until(3.0 * tr, 1000, &mut |_| false).unwrap();

    let e_plane = E / (1.0 - NU * NU);
    let p = d / (H / e_plane + 1.0 / k_n);
    let f_exact = p * W * T;
    let f = s.tool_forces()[0];
    assert!(
        ((-f[1]) - f_exact).abs() < 0.01 * f_exact,
        "tool force {} N, closed form {f_exact} N",
        -f[1]
    );
    assert!(f[0].abs() < 1e-3 * f_exact, "lateral force {}", f[0]);
    let r = reaction(&s, "bottom");
    assert!(
        (r[1] - f_exact).abs() < 0.01 * f_exact,
        "bottom reaction {} N",
        r[1]
    );
    // penetration of the top nodes into the punch (above its face): p / k_n
    let u = s.displacement();
    let face = H - d;
    let pen = m
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, x)| (x[1] - H).abs() < 1e-12 && x[0] > 0.0 && x[0] < W)
        .map(|(i, x)| (x[1] + u[2 * i + 1]) - face)
        .fold(0.0, f64::max);
    let g = p / k_n;
    assert!(
        (pen - g).abs() < 0.03 * g,
        "penetration {pen} m, p / k_n = {g} m"
    );
    assert!(pen < 0.02 * d);
    let e = s.energies();
    assert!(e.balance_error < 0.01, "{e:?}");
    assert!(e.tool_work > 0.0 && e.contact_stored > 0.0 && e.friction_dissipated == 0.0);
}

#[test]
fn a_sliding_punch_drags_with_mu_times_the_normal_force_and_dissipates_force_times_slip() {
    let mu = 0.3;
    let d = 0.01 * H;
    let slide = 0.05 * H;
    let tr = 40.0 * crossing();
    let path = vec![
        [0.0, 0.0, 0.0],
        [tr, 0.0, -d],
        [2.0 * tr, 0.0, -d],
        [6.0 * tr, slide, -d],
    ];
    let c = block_case(vec![fixed("bottom", &[X, Y])], punch(mu, path));
    let m = rectangle(&RectSpec::new(W, H, NX, NY));
    let mut s = Solver::new(&m, &c).unwrap();
    s.run_until(2.0 * tr, 1000, &mut |_| false).unwrap();
    let d0 = s.energies().friction_dissipated;
    let top: Vec<usize> = (0..m.nodes.len())
        .filter(|&i| (m.nodes[i][1] - H).abs() < 1e-12)
        .collect();
    let mean_ux =
        |s: &Solver| top.iter().map(|&i| s.displacement()[2 * i]).sum::<f64>() / top.len() as f64;
    let ux0 = mean_ux(&s);
    s.run_until(6.0 * tr, 1000, &mut |_| false).unwrap();
    let f = s.tool_forces()[0];
    let ratio = f[0] / -f[1];
    assert!(
        (ratio - mu).abs() < 0.02 * mu,
        "F_t / F_n = {ratio}, mu = {mu}"
    );
    let e = s.energies();
    assert!(e.balance_error < 0.01, "{e:?}");
    // the last part of the slide, at a steady force: dissipation = F_t x slip
    let slip = slide - (mean_ux(&s) - ux0);
    let diss = e.friction_dissipated - d0;
    assert!(diss > 0.0);
    let expect = f[0] * slip;
    assert!(
        (diss - expect).abs() < 0.05 * expect,
        "dissipated {diss} J, F_t x slip {expect} J"
    );
}
