//! Hertz line contact: a rigid cylinder pressed frictionlessly into an elastic block
//! (plane strain).
//!
//! Reference: K. L. Johnson, Contact Mechanics, Cambridge University Press, 1985, ch. 4,
//! sec. 4.2 (Hertz theory of elastic contact), two-dimensional contact of cylindrical
//! bodies (pp. 99-104): a cylinder of radius R pressed with a force P per unit length onto
//! an elastic half-space (plane-strain modulus E* = E / (1 - nu^2), the cylinder rigid)
//! touches it over a strip of half-width a with the semi-elliptic pressure
//!
//! ```text
//!   a^2 = 4 P R / (pi E*),   p(x) = p_0 sqrt(1 - x^2 / a^2),   p_0 = 2 P / (pi a)
//! ```
//!
//! Scene (the full block, symmetric about x = 0; the half-space is a block 2L x H with
//! L = H = 15 a; R = 10 a):
//!
//! ```text
//!                       ___
//!                     /     \      rigid cylinder, radius R, frictionless,
//!                    |   o   |     lowered by delta over 10 wave crossings, then held
//!          +----------\_____/----------+   y = H
//!          |          |||||||          |   cells of size h over |x| < 1.5 a and depth
//!  free    |       graded mesh         | free   < 1.5 a, growing by 1.2 per cell beyond
//!          |                           |
//!          +---------------------------+   y = 0: rollers (u_y = 0), centre node u_x = 0
//!        x = -L       x = 0          x = L
//! ```
//!
//! Brought to rest by mass-proportional damping, the tool force gives P = F / t; the nodal
//! contact pressure of the penalty law is p_i = k_n g_i (g_i the node's penetration into
//! the cylinder, `tearpath::fem::contact`), its nodal force p_i h t. Measured on the
//! reference configuration (where the linear theory states its boundary conditions):
//! - the half-width from the second moment of the pressure: for the semi-ellipse
//!   int x^2 p dx / int p dx = a^2 / 4, so a = 2 sqrt(sum f_i x_i^2 / sum f_i);
//! - the peak pressure, the largest p_i;
//! against Johnson's a(P) and 2 P / (pi a). Both within 5% on the finest mesh
//! (h = a / 20); on h = a / 5, a / 10, a / 20 the peak pressure's error falls and the
//! half-width settles (each change smaller than the one before; it settles 0.9% above
//! Johnson's, a difference between the model and the half-space theory, not the mesh:
//! docs/tools.md). The penetration stays below the penalty's stated tolerance at the
//! Hertz peak pressure, p_0 / k_n (the field's documented meaning: a pressure p
//! penetrates p / k_n), within the 5% the pressure is checked to, and below 1% of a.
use crate::support;

use support::solver::*;
use tearpath::case::tools::{Tool, ToolMotion};
use tearpath::case::Component::{X, Y};
use tearpath::case::{Case, ToolShapeFile};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::mesh::{BoundaryGroup, Mesh};
use tearpath::solve::explicit::Solver;

const E: f64 = 1e6;
const NU: f64 = 0.3;
const RHO: f64 = 1000.0;
const T: f64 = 0.01;
/// The half-width the indentation below is chosen for \[m\] (the mesh's scale).
const A0: f64 = 1e-3;
const R: f64 = 10.0 * A0;
const L: f64 = 15.0 * A0;
const H: f64 = 15.0 * A0;
/// Indentation of the cylinder's bottom below the block's top \[m\]: about what gives
/// a = A0 on this block (in 2D the indentation depends on the block's size).
const DELTA: f64 = 0.2 * A0;
/// Size of the uniformly fine zone under the cylinder (|x| and depth) \[m\].
const FINE: f64 = 1.5 * A0;

/// Plane-strain contact modulus of a rigid cylinder on the block, E* = E / (1 - nu^2).
fn e_star() -> f64 {
    E / (1.0 - NU * NU)
}

/// Coordinates 0 = s_0 < s_1 < ... = len: steps of `h` up to `fine`, then each step
/// `growth` times the last, the last step stretched or merged to end at `len` \[m\].
fn graded(h: f64, fine: f64, len: f64, growth: f64) -> Vec<f64> {
    let mut s = vec![0.0];
    let mut step = h;
    while *s.last().unwrap() < len - 1e-12 {
        let last = *s.last().unwrap();
        if last >= fine - 1e-12 {
            step *= growth;
        }
        s.push((last + step).min(len));
    }
    // a sliver at the end is merged into the step before it
    let n = s.len();
    if n > 2 && s[n - 1] - s[n - 2] < 0.5 * (s[n - 2] - s[n - 3]) {
        s.remove(n - 2);
    }
    s
}

/// The block, cells of size `h` under the cylinder (|x| < FINE, depth < FINE) grading by
/// 1.2 to the far size: the structured rectangle's nodes moved onto graded lines (node
/// (i, j) of the `nx x ny` grid to (xs_i, ys_j)), so the triangles stay counter-clockwise.
/// A group `centre` holds the bottom's middle node.
fn block_mesh(h: f64) -> Mesh {
    let half = graded(h, FINE, L, 1.2);
    let xs: Vec<f64> = half
        .iter()
        .rev()
        .map(|x| -x)
        .chain(half.iter().skip(1).copied())
        .collect();
    let ys: Vec<f64> = graded(h, FINE, H, 1.2)
        .iter()
        .rev()
        .map(|d| H - d)
        .collect();
    let (nx, ny) = (xs.len() - 1, ys.len() - 1);
    let mut m = rectangle(&RectSpec::new(nx as f64, ny as f64, nx, ny));
    for p in m.nodes.iter_mut() {
        *p = [xs[p[0].round() as usize], ys[p[1].round() as usize]];
    }
    let centre = m
        .nodes
        .iter()
        .position(|p| p[0] == 0.0 && p[1] == 0.0)
        .unwrap() as u32;
    m.groups.push(BoundaryGroup {
        name: "centre".into(),
        nodes: vec![centre],
        edges: vec![],
    });
    m
}

/// The cylinder touching the block's top at x = 0, lowered by DELTA over `tr` and held;
/// the default penalty of a case with size_tip = h, 10 E* / h.
fn cylinder(h: f64, tr: f64) -> Tool {
    let shape = ToolShapeFile::Cylinder {
        center: [0.0, H + R],
        radius: R,
        axis: Some([0.0, -1.0]),
    };
    let motion = ToolMotion::Path {
        points: vec![[0.0, 0.0, 0.0], [tr, 0.0, -DELTA], [2.0 * tr, 0.0, -DELTA]],
    };
    tool_down("cylinder", shape, motion, 0.0, 10.0 * e_star() / h, h)
}

/// What one mesh gives at rest.
#[derive(Debug)]
struct Hertz {
    h: f64,
    /// Force per unit thickness \[N/m\].
    p: f64,
    /// Half-width from the pressure's second moment, and Johnson's from P \[m\].
    a: f64,
    a_hertz: f64,
    /// Largest nodal pressure, and Johnson's 2 P / (pi a) \[Pa\].
    p0: f64,
    p0_hertz: f64,
    /// Largest penetration, and the penalty's tolerance p_0 / k_n \[m\].
    g_max: f64,
    g_tol: f64,
    balance_error: f64,
}

/// Press the cylinder into the block of cell size `h` and measure (module doc).
fn indent(h: f64) -> Hertz {
    let c_d = linear(E, NU, RHO).wave_speed();
    let tr = 10.0 * H / c_d;
    let tool = cylinder(h, tr);
    let k_n = tool.contact.penalty;
    let mut c: Case = case(2.0 * L, H, T, linear(E, NU, RHO), any_law(), vec![], |s| {
        // about 0.6 of critical on the block's first compression mode (omega = pi c / 2H)
        s.damping = 0.6 * 2.0 * std::f64::consts::PI * c_d / (2.0 * H);
    });
    c.loads = vec![fixed("bottom", &[Y]), fixed("centre", &[X])];
    c.tools = vec![tool];
    let m = block_mesh(h);
    let mut s = Solver::new(&m, &c).unwrap();
    s.run_until(2.0 * tr, 1000, &mut |_| false).unwrap();

    let p = -s.tool_forces()[0][1] / T;
    let a_hertz = (4.0 * p * R / (std::f64::consts::PI * e_star())).sqrt();
    let p0_hertz = 2.0 * p / (std::f64::consts::PI * a_hertz);
    // the top nodes in contact: reference x, penetration g = R - |x + u - o_c|
    let centre = [0.0, H + R - DELTA];
    let u = s.displacement();
    let contact: Vec<(f64, f64)> = m
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, x)| x[1] == H)
        .map(|(i, x)| {
            let q = [x[0] + u[2 * i] - centre[0], x[1] + u[2 * i + 1] - centre[1]];
            (x[0], R - (q[0] * q[0] + q[1] * q[1]).sqrt())
        })
        .filter(|&(_, g)| g > 0.0)
        .collect();
    assert!(
        contact.iter().all(|c| c.0.abs() < FINE),
        "contact beyond the fine zone"
    );
    let g_max = contact.iter().map(|c| c.1).fold(0.0, f64::max);
    // nodal forces k_n g h t: t and k_n cancel in the moment ratio
    let (m0, m2) = contact
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, g)| (a + g, b + g * x * x));
    Hertz {
        h,
        p,
        a: 2.0 * (m2 / m0).sqrt(),
        a_hertz,
        p0: k_n * g_max,
        p0_hertz,
        g_max,
        g_tol: p0_hertz / k_n,
        balance_error: s.energies().balance_error,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn hertz_cylinder_half_width_and_peak_pressure_converge_to_johnsons_closed_form() {
    let runs: Vec<Hertz> = [5.0, 10.0, 20.0].iter().map(|n| indent(A0 / n)).collect();
    let report: Vec<String> = runs
        .iter()
        .map(|r| {
            format!(
                "h = a/{:.0}: P = {:.4} N/m, a = {:.5} mm (Johnson {:.5} mm, {:.2}%), \
                 p_0 = {:.1} Pa (Johnson {:.1} Pa, {:.2}%), g_max = {:.3e} m \
                 (p_0 / k_n = {:.3e} m), balance {:.1e}",
                A0 / r.h,
                r.p,
                r.a * 1e3,
                r.a_hertz * 1e3,
                100.0 * rel(r.a, r.a_hertz),
                r.p0,
                r.p0_hertz,
                100.0 * rel(r.p0, r.p0_hertz),
                r.g_max,
                r.g_tol,
                r.balance_error
            )
        })
        .collect();
    let report = report.join("\n");
    eprintln!("{report}");
    let fine = &runs[2];
    assert!(rel(fine.a, fine.a_hertz) < 0.05, "{report}");
    assert!(rel(fine.p0, fine.p0_hertz) < 0.05, "{report}");
    // the peak pressure converges; the half-width settles
    assert!(
        rel(runs[2].p0, runs[2].p0_hertz) < rel(runs[1].p0, runs[1].p0_hertz)
            && rel(runs[1].p0, runs[1].p0_hertz) < rel(runs[0].p0, runs[0].p0_hertz),
        "{report}"
    );
    assert!(
        (runs[2].a - runs[1].a).abs() < (runs[1].a - runs[0].a).abs(),
        "{report}"
    );
    for r in &runs {
        assert!(r.g_max < 1.05 * r.g_tol, "penetration: {report}");
        assert!(r.g_max < 0.01 * r.a_hertz, "penetration: {report}");
        assert!(r.balance_error < 0.01, "{report}");
    }
}
