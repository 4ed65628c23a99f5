//! Friction on the shaft: a blade (a round end on a parallel shaft of thickness w) pushed
//! slowly into a pre-cut slot of width s < w between two elastic half-blocks (plane
//! strain).
//!
//! ```text
//!                 | |  blade: a round end on a parallel shaft w thick, pushed down at v
//!        +--------\/--------+  y = H
//!       /|        ||        |\
//!       /|  left  || right  |\  outer sides held in x: the halves are squeezed between
//!       /|  half  || half   |\  them and the shaft, so the faces press on it along the
//!       /|        ||        |\  whole inserted length
//!        +--------++--------+  y = 0: each half's bottom held (u = 0)
//! ```
//!
//! A pre-cut slot of one cell's width s < w at x = W/2, the full height: the halves touch
//! only through the blade. Once the tip has passed, the shaft holds the slot's faces apart
//! by (w - s) / 2 each over the inserted length, so the faces press on it with a normal
//! force N_shaft that grows with the depth d; the tip region, which carries the rest,
//! moves down unchanged. Coulomb's law on the sliding shaft (Wriggers, Computational
//! Contact Mechanics, 2nd ed. 2006, sec. 5.2: |f_t| = mu f_n when sliding) gives the
//! insertion force
//!
//! ```text
//!   F(d) = F_tip + mu N_shaft(d)   so   dF/dd = mu dN/dd
//! ```
//!
//! with N the total horizontal force of the faces on the blade, measured independently as
//! the halves' reactions (bottoms and outer sides: N = R_left,x - R_right,x). With mu = 0
//! the insertion force does not grow with depth; with mu = 0.3 it keeps growing, at
//! mu dN/dd within 10% (slopes fitted over the depths 0.25 H to 0.45 H, the tip well past
//! the mouth and well above the held bottom). Measured (`-- --nocapture`): dF/dd = 77.71
//! N/m against mu dN/dd = 77.23 N/m (0.63%); without friction 0.46 N/m; balance errors
//! 0.06% and 0.16%. With the bottoms held only, the halves spring back above the tip
//! (a cantilever's deflection grows above its load), the faces leave the shaft, and the
//! relation does not apply: 3.29 against 6.97 N/m measured that way.
use crate::support;

use support::solver::*;
use tearpath::case::tools::{Tool, ToolMotion};
use tearpath::case::Component::{X, Y};
use tearpath::case::{Case, ToolShapeFile};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::mesh::{BoundaryGroup, Mesh};
use tearpath::solve::explicit::Solver;

const W: f64 = 0.02;
const H: f64 = 0.02;
const T: f64 = 0.01;
const E: f64 = 1e6;
const NU: f64 = 0.3;
const RHO: f64 = 1000.0;
const NX: usize = 41;
const NY: usize = 40;
/// Shaft thickness \[m\] (1.4 cells; the slot is one cell, W / NX, wide).
const SHAFT: f64 = 1.4 * W / NX as f64;
/// Insertion speed \[m/s\], about c_d / 400, and the ramp to it \[s\].
const SPEED: f64 = 0.1;
const RAMP: f64 = 0.01;

/// The two half-blocks: the structured rectangle without its middle column of cells (the
/// slot), and groups `bottom_left` / `bottom_right` of each half's bottom nodes.
fn halves() -> Mesh {
    let mut m = rectangle(&RectSpec::new(W, H, NX, NY));
    let nodes = m.nodes.clone();
    m.triangles.retain(|t| {
        let x = t.iter().map(|&i| nodes[i as usize][0]).sum::<f64>() / 3.0;
        (x - 0.5 * W).abs() > 0.5 * W / NX as f64
    });
    let bottom = m.group("bottom").unwrap().nodes.clone();
    let (left, right): (Vec<u32>, Vec<u32>) = bottom
        .iter()
        .partition(|&&i| nodes[i as usize][0] < 0.5 * W);
    for (name, nodes) in [("bottom_left", left), ("bottom_right", right)] {
        m.groups.push(BoundaryGroup {
            name: name.into(),
            nodes,
            edges: vec![],
        });
    }
    m
}

fn blade(mu: f64) -> Tool {
    // a shaft with a round end: a half circle of radius w / 2 (32 chords) below the
    // parallel flanks, touching the block's top at the slot's middle
    let r = 0.5 * SHAFT;
    let c = [0.5 * W, H + r];
    let mut points: Vec<[f64; 2]> = (0..=32)
        .map(|k| {
            let phi = std::f64::consts::PI * (1.0 + k as f64 / 32.0);
            [c[0] + r * phi.cos(), c[1] + r * phi.sin()]
        })
        .collect();
    points.push([c[0] + r, c[1] + H]);
    points.push([c[0] - r, c[1] + H]);
    let shape = ToolShapeFile::Polygon {
        points,
        axis: Some([0.0, -1.0]),
    };
    let h = W / NX as f64;
    let k = 10.0 * E / (1.0 - NU * NU) / h;
    let motion = ToolMotion::Velocity {
        velocity: [0.0, -SPEED],
        ramp_time: RAMP,
    };
    tool_down("blade", shape, motion, mu, k, h)
}

/// One sample of an insertion: depth \[m\], insertion force F . a \[N\], the faces'
/// normal force on the blade N \[N\].
type Sample = (f64, f64, f64);

/// Insert the blade to 0.45 H; a sample every 200 steps.
fn insert(mu: f64) -> (Vec<Sample>, f64) {
    let m = halves();
    let c_d = linear(E, NU, RHO).wave_speed();
    let mut c: Case = case(W, H, T, linear(E, NU, RHO), any_law(), vec![], |s| {
        // about 0.6 of critical on a half's first bending mode (omega ~ pi c / 4 H)
        s.damping = 0.6 * std::f64::consts::PI * c_d / (2.0 * H);
    });
    c.loads = vec![
        fixed("bottom_left", &[X, Y]),
        fixed("bottom_right", &[X, Y]),
        fixed("left", &[X]),
        fixed("right", &[X]),
    ];
    c.tools = vec![blade(mu)];
    let mut s = Solver::new(&m, &c).unwrap();
    let end = 0.5 * RAMP + 0.45 * H / SPEED;
    let mut samples = Vec::new();
    s.run_until(end, 200, &mut |s: &Solver| {
        let depth = -s.tool_offsets()[0][1];
        let axial = -s.tool_forces()[0][1];
        let n = reaction(s, "bottom_left")[0] - reaction(s, "bottom_right")[0]
            + reaction(s, "left")[0]
            - reaction(s, "right")[0];
        samples.push((depth, axial, n));
        false
    })
    .unwrap();
    (samples, s.energies().balance_error)
}

/// Least-squares slope of (x, y) over the samples with depth in [lo, hi].
fn slope(samples: &[Sample], lo: f64, hi: f64, y: fn(&Sample) -> f64) -> f64 {
    let pts: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| s.0 >= lo && s.0 <= hi)
        .map(|s| (s.0, y(s)))
        .collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// The sample nearest depth `d`.
fn at(samples: &[Sample], d: f64) -> Sample {
    *samples
        .iter()
        .min_by(|a, b| (a.0 - d).abs().total_cmp(&(b.0 - d).abs()))
        .unwrap()
}

#[test]
fn friction_on_the_shaft_makes_the_insertion_force_grow_with_depth_at_mu_times_the_normal_force() {
    let mu = 0.3;
    let (lo, hi) = (0.25 * H, 0.45 * H);
    let (free, err0) = insert(0.0);
    let (rough, err1) = insert(mu);
    let df0 = slope(&free, lo, hi, |s| s.1);
    let dn0 = slope(&free, lo, hi, |s| s.2);
    let df = slope(&rough, lo, hi, |s| s.1);
    let dn = slope(&rough, lo, hi, |s| s.2);
    let (f0_lo, f0_hi) = (at(&free, lo).1, at(&free, hi).1);
    let (f_lo, f_hi) = (at(&rough, lo).1, at(&rough, hi).1);
    eprintln!(
        "mu = 0: F {f0_lo:.4} -> {f0_hi:.4} N, dF/dd = {df0:.3} N/m, dN/dd = {dn0:.3} N/m, balance {err0:.2e}\n\
         mu = {mu}: F {f_lo:.4} -> {f_hi:.4} N, dF/dd = {df:.3} N/m, dN/dd = {dn:.3} N/m, \
         mu dN/dd = {:.3} N/m ({:.2}%), balance {err1:.2e}",
        mu * dn,
        100.0 * (df - mu * dn).abs() / (mu * dn)
    );
    // the shaft is loaded more the deeper it goes, with or without friction
    assert!(dn0 > 0.0 && dn > 0.0, "dN/dd = {dn0}, {dn}");
    // with friction the insertion force keeps growing, at mu dN/dd
    assert!(f_hi > 1.1 * f_lo, "mu = {mu}: F {f_lo} -> {f_hi} N");
    assert!(
        (df - mu * dn).abs() < 0.1 * mu * dn,
        "dF/dd = {df} N/m, mu dN/dd = {} N/m",
        mu * dn
    );
    // without it, it does not: its growth is below a tenth of what friction adds
    assert!(
        df0.abs() < 0.1 * mu * dn0,
        "mu = 0: dF/dd = {df0} N/m against mu dN/dd = {} N/m",
        mu * dn0
    );
    assert!(err0 < 0.02 && err1 < 0.02, "balance {err0}, {err1}");
}
