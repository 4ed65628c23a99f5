//! Checks of a split mesh, and its statistics (`mesh.json`).
//!
//! gmsh 4.8.4 can exit 0 with a broken mesh (see `../shared/notes/gmsh-4.8.4.md`), so after
//! the surgery [`check`] verifies:
//!
//! 1. no edge is used by more than two triangles;
//! 2. every edge used by exactly one triangle (a free edge) is a crack-face edge of a pair,
//!    or lies on the outer polygon or on a hole of the geometry;
//! 3. no triangle is inverted or degenerate: twice its signed area A2 must exceed
//!    1e-10 h^2, h its longest edge;
//! 4. every pair (m0, m1, p0, p1): m0/p0 and m1/p1 coincide; m0 -> m1 is a free edge of one
//!    triangle on the minus side (n . (c - x_m0) < 0, n = (-t_y, t_x), c its centroid) and
//!    p0 -> p1 a free edge of one triangle on the plus side;
//! 5. per crack, the minus and plus faces have the same number of edges;
//! 6. the crack nodes left unsplit (`crack_side == 2`) are exactly the tips;
//! 7. a copy coincides with its twin;
//! 8. the triangle areas add up to the body's area (outer polygon minus holes; circles
//!    within the chord deficit of the largest edge), so nothing overlaps or is left out.
//!
//! Failures are [`Error::MeshCheck`] naming the edge or triangle by its coordinates.

use std::collections::HashSet;

use serde::Serialize;

use super::msh::signed_area2;
use super::{Mesh, NodeId};
use crate::case::{dist, Geometry, Hole, Point};
use crate::error::{Error, Result};

/// Edge counts of one crack.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrackEdgeStats {
    pub crack: usize,
    /// Edges on the minus face.
    pub minus: usize,
    /// Edges on the plus face.
    pub plus: usize,
}

/// Statistics of one tip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TipStats {
    pub crack: usize,
    /// True for the crack's last point.
    pub at_end: bool,
    pub grows: bool,
    /// \[m\]
    pub position_m: [f64; 2],
    /// Mean length of the mesh edges incident to the tip node \[m\].
    pub edge_length_m: f64,
    /// Number of those edges.
    pub incident_edges: usize,
    /// edge_length_m / size_tip \[-\] (when the asked size is known).
    pub ratio_to_size_tip: Option<f64>,
}

/// What `mesh.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStats {
    pub nodes: usize,
    pub triangles: usize,
    /// Crack-face edge counts per crack.
    pub crack_edges: Vec<CrackEdgeStats>,
    /// Node copies made by the surgery (`twin[i] != i`).
    pub split_nodes: usize,
    /// Pairs carrying a cohesive element.
    pub cohesive_elements: usize,
    /// Pairs on a free (traction-free) part of the crack.
    pub free_crack_pairs: usize,
    pub n_tips: usize,
    pub tips: Vec<TipStats>,
    /// Smallest interior angle of any triangle \[deg\].
    pub min_angle_deg: f64,
    /// Total triangle area \[m^2\].
    pub area_m2: f64,
    /// Longest triangle edge \[m\].
    pub max_edge_m: f64,
    /// Shortest triangle edge \[m\].
    pub min_edge_m: f64,
}

fn fmt_pt(p: Point) -> String {
    format!("({:.6e}, {:.6e})", p[0], p[1])
}

fn key(a: NodeId, b: NodeId) -> (NodeId, NodeId) {
    (a.min(b), a.max(b))
}

/// Distance from q to segment a-b \[m\].
fn dist_segment(a: Point, b: Point, q: Point) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let u = if l2 > 0.0 {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist([a[0] + u * d[0], a[1] + u * d[1]], q)
}

/// Is the edge p-q on the outer polygon or on a hole of `g` (both ends on the same
/// polygon edge, or both on the same circle), within `tol` \[m\]?
fn on_geometric_boundary(g: &Geometry, p: Point, q: Point, tol: f64) -> bool {
    let on_poly = |pts: &[Point]| {
        (0..pts.len()).any(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            dist_segment(a, b, p) <= tol && dist_segment(a, b, q) <= tol
        })
    };
    if on_poly(&g.outer) {
        return true;
    }
    g.holes.iter().any(|h| match h {
        Hole::Circle { center, radius } => {
            (dist(*center, p) - radius).abs() <= tol && (dist(*center, q) - radius).abs() <= tol
        }
        Hole::Polygon { points } => on_poly(points),
    })
}

/// Check the split mesh against `geometry` and compute its statistics. `size_tip` \[m\] is
/// the edge length asked at the tips (for the achieved/asked ratio).
pub fn check(mesh: &Mesh, geometry: &Geometry, size_tip: Option<f64>) -> Result<MeshStats> {
    let n = mesh.nodes.len();
    let x = |v: NodeId| mesh.nodes[v as usize];
    if mesh.twin.len() != n || mesh.crack_side.len() != n {
        return Err(Error::MeshCheck(format!(
            "{n} nodes but {} twin and {} crack_side entries",
            mesh.twin.len(),
            mesh.crack_side.len()
        )));
    }
    let in_range = |v: NodeId| (v as usize) < n;
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| !t.iter().all(|&v| in_range(v)))
    {
        return Err(Error::MeshCheck(format!(
            "triangle {t} refers to a node beyond the {n} nodes"
        )));
    }
    if let Some(p) = mesh
        .pairs
        .iter()
        .position(|p| !p.nodes.iter().all(|&v| in_range(v)))
    {
        return Err(Error::MeshCheck(format!(
            "crack pair {p} refers to a node beyond the {n} nodes"
        )));
    }
    if let Some(t) = mesh.tips.iter().find(|t| !in_range(t.node)) {
        return Err(Error::MeshCheck(format!(
            "the tip of crack {} refers to node {} beyond the {n} nodes",
            t.crack, t.node
        )));
    }
    if mesh.triangles.is_empty() {
        return Err(Error::MeshCheck("the mesh has no triangles".into()));
    }
    // --- triangles: orientation, degeneracy, angles, lengths
    let (mut min_angle, mut area2, mut max_edge, mut min_edge) =
        (f64::INFINITY, 0.0, 0.0f64, f64::INFINITY);
    for (k, t) in mesh.triangles.iter().enumerate() {
        let p = t.map(x);
        let a2 = signed_area2(p[0], p[1], p[2]);
        let l = [dist(p[1], p[2]), dist(p[2], p[0]), dist(p[0], p[1])];
        let h = l[0].max(l[1]).max(l[2]);
        if a2.is_nan() || a2 <= 1e-10 * h * h {
            let what = if a2 < 0.0 { "inverted" } else { "degenerate" };
            return Err(Error::MeshCheck(format!(
                "triangle {k} is {what} (twice its signed area {a2:.3e} m^2, longest edge \
                 {h:.3e} m): nodes {} {} {} at {} {} {}",
                t[0],
                t[1],
                t[2],
                fmt_pt(p[0]),
                fmt_pt(p[1]),
                fmt_pt(p[2])
            )));
        }
        area2 += a2;
        max_edge = max_edge.max(h);
        min_edge = min_edge.min(l[0].min(l[1]).min(l[2]));
        // angle at each vertex from the law of cosines
        for i in 0..3 {
            let (a, b, c) = (l[i], l[(i + 1) % 3], l[(i + 2) % 3]);
            let cos = ((b * b + c * c - a * a) / (2.0 * b * c)).clamp(-1.0, 1.0);
            min_angle = min_angle.min(cos.acos().to_degrees());
        }
    }

    // --- edge usage: (key, triangle) sorted
    let mut e: Vec<((NodeId, NodeId), u32)> = Vec::with_capacity(3 * mesh.triangles.len());
    for (k, t) in mesh.triangles.iter().enumerate() {
        for i in 0..3 {
            e.push((key(t[i], t[(i + 1) % 3]), k as u32));
        }
    }
    e.sort_unstable();
    let users = |a: NodeId, b: NodeId| -> &[((NodeId, NodeId), u32)] {
        let k = key(a, b);
        let lo = e.partition_point(|x| x.0 < k);
        let hi = e.partition_point(|x| x.0 <= k);
        &e[lo..hi]
    };
    // crack-face edges
    let mut face_edges: HashSet<(NodeId, NodeId)> = HashSet::new();
    for p in &mesh.pairs {
        face_edges.insert(key(p.nodes[0], p.nodes[1]));
        face_edges.insert(key(p.nodes[2], p.nodes[3]));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &geometry.outer {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let tol = 1e-6 * dist(lo, hi);
    let mut i = 0;
    while i < e.len() {
        let mut j = i + 1;
        while j < e.len() && e[j].0 == e[i].0 {
            j += 1;
        }
        let (a, b) = e[i].0;
        if j - i > 2 {
            return Err(Error::MeshCheck(format!(
                "edge {}-{} is used by {} triangles (at most 2 allowed)",
                fmt_pt(x(a)),
                fmt_pt(x(b)),
                j - i
            )));
        }
        if j - i == 1
            && !face_edges.contains(&(a, b))
            && !on_geometric_boundary(geometry, x(a), x(b), tol)
        {
            return Err(Error::MeshCheck(format!(
                "edge {}-{} is used by one triangle only (triangle {}) but is neither on the \
                 boundary nor a crack face: the mesh has a hole or a slit there",
                fmt_pt(x(a)),
                fmt_pt(x(b)),
                e[i].1
            )));
        }
        i = j;
    }

    // --- the triangles tile the body: area = outer - holes (circles are polygons in the
    // mesh; a chord of length h cuts off about r^2 theta^3 / 12, theta = h / r, i.e. a
    // relative deficit of theta^2 / 6 of the circle's area)
    let poly_area = |p: &[Point]| {
        (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            .abs()
            / 2.0
    };
    let mut expected = poly_area(&geometry.outer);
    let mut slack = 1e-9 * expected;
    for h in &geometry.holes {
        match h {
            Hole::Circle { radius, .. } => {
                let full = std::f64::consts::PI * radius * radius;
                expected -= full;
                slack += full * (max_edge / radius).powi(2).min(6.0) / 6.0 * 1.05;
            }
            Hole::Polygon { points } => expected -= poly_area(points),
        }
    }
    let area = 0.5 * area2;
    if (area - expected).abs() > slack {
        return Err(Error::MeshCheck(format!(
            "the triangles cover {area:.9e} m^2 but the body (outer polygon minus holes) has \
             {expected:.9e} m^2: triangles overlap or part of the body is not meshed"
        )));
    }

    // --- pairs
    let n_cracks = geometry.cracks.len();
    let mut minus: Vec<HashSet<(NodeId, NodeId)>> = vec![HashSet::new(); n_cracks];
    let mut plus: Vec<HashSet<(NodeId, NodeId)>> = vec![HashSet::new(); n_cracks];
    for (k, p) in mesh.pairs.iter().enumerate() {
        let [m0, m1, p0, p1] = p.nodes;
        if p.crack >= n_cracks {
            return Err(Error::MeshCheck(format!(
                "crack pair {k} names crack {}, the geometry has {n_cracks}",
                p.crack
            )));
        }
        let what = |msg: &str| {
            Error::MeshCheck(format!(
                "crack {} pair {k} ({}-{}): {msg}",
                p.crack,
                fmt_pt(x(m0)),
                fmt_pt(x(m1))
            ))
        };
        let gap = dist(x(m0), x(p0)).max(dist(x(m1), x(p1)));
        if gap > 1e-12 * dist(x(m0), x(m1)) {
            return Err(what(&format!(
                "the faces do not coincide in the reference configuration (gap {gap:.3e} m)"
            )));
        }
        if m0 == m1 || p0 == p1 {
            return Err(what("an edge of the pair has one node twice"));
        }
        let (a, b) = (x(m0), x(m1));
        let t = [b[0] - a[0], b[1] - a[1]];
        for (face, (u, v), want) in [("minus", (m0, m1), -1.0), ("plus", (p0, p1), 1.0)] {
            let us = users(u, v);
            if us.len() != 1 {
                return Err(what(&format!(
                    "its {face} edge is used by {} triangles, expected 1 (the faces were not \
                     split)",
                    us.len()
                )));
            }
            let tri = mesh.triangles[us[0].1 as usize];
            let c = tri.map(x);
            let cen = [
                (c[0][0] + c[1][0] + c[2][0]) / 3.0,
                (c[0][1] + c[1][1] + c[2][1]) / 3.0,
            ];
            // n . (cen - a) with n = (-t_y, t_x)
            let s = t[0] * (cen[1] - a[1]) - t[1] * (cen[0] - a[0]);
            if s * want <= 0.0 {
                return Err(what(&format!(
                    "its {face}-face triangle {} lies on the wrong side: the normal n = \
                     (-t_y, t_x) must point from the minus face to the plus face",
                    us[0].1
                )));
            }
        }
        minus[p.crack].insert(key(m0, m1));
        plus[p.crack].insert(key(p0, p1));
    }
    let mut crack_edges = Vec::with_capacity(n_cracks);
    for c in 0..n_cracks {
        let (m, p) = (minus[c].len(), plus[c].len());
        if m != p {
            return Err(Error::MeshCheck(format!(
                "crack {c}: {m} edges on the minus face but {p} on the plus face"
            )));
        }
        if m == 0 {
            return Err(Error::MeshCheck(format!(
                "crack {c} has no crack-face edges"
            )));
        }
        crack_edges.push(CrackEdgeStats {
            crack: c,
            minus: m,
            plus: p,
        });
    }

    // --- unsplit crack nodes are the tips; twins coincide
    let tip_nodes: HashSet<NodeId> = mesh.tips.iter().map(|t| t.node).collect();
    if tip_nodes.len() != mesh.tips.len() {
        return Err(Error::MeshCheck("two tips share one node".into()));
    }
    for (v, &s) in mesh.crack_side.iter().enumerate() {
        let v = v as NodeId;
        if s == 2 && !tip_nodes.contains(&v) {
            return Err(Error::MeshCheck(format!(
                "crack node {} was not split but is not a tip (a mouth that is not a vertex \
                 of the boundary loop, or a crack ending inside the body without a tip group?)",
                fmt_pt(x(v))
            )));
        }
        let tw = mesh.twin[v as usize];
        if tw as usize >= n || dist(x(tw), x(v)) > 0.0 {
            return Err(Error::MeshCheck(format!(
                "node {v} at {} and its twin {tw} do not coincide",
                fmt_pt(x(v))
            )));
        }
    }
    for t in &mesh.tips {
        if mesh.crack_side.get(t.node as usize) != Some(&2) {
            return Err(Error::MeshCheck(format!(
                "the tip of crack {} at {} is not an unsplit crack node",
                t.crack,
                fmt_pt(t.position)
            )));
        }
    }

    // --- tips: achieved edge length
    let mut tips = Vec::with_capacity(mesh.tips.len());
    for t in &mesh.tips {
        let mut nb: Vec<NodeId> = mesh
            .triangles
            .iter()
            .filter(|tr| tr.contains(&t.node))
            .flat_map(|tr| tr.iter().copied().filter(|&v| v != t.node))
            .collect();
        nb.sort_unstable();
        nb.dedup();
        let mean = nb.iter().map(|&v| dist(x(v), x(t.node))).sum::<f64>() / nb.len().max(1) as f64;
        tips.push(TipStats {
            crack: t.crack,
            at_end: t.at_end,
            grows: t.grows,
            position_m: t.position,
            edge_length_m: mean,
            incident_edges: nb.len(),
            ratio_to_size_tip: size_tip.map(|h| mean / h),
        });
    }

    Ok(MeshStats {
        nodes: n,
        triangles: mesh.triangles.len(),
        crack_edges,
        split_nodes: (0..n).filter(|&v| mesh.twin[v] as usize != v).count(),
        cohesive_elements: mesh.pairs.iter().filter(|p| p.cohesive).count(),
        free_crack_pairs: mesh.pairs.iter().filter(|p| !p.cohesive).count(),
        n_tips: mesh.tips.len(),
        tips,
        min_angle_deg: min_angle,
        area_m2: area,
        max_edge_m: max_edge,
        min_edge_m: min_edge,
    })
}
