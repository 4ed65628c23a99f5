//! Checks of a split mesh, and its statistics (`mesh.json`).
//!
//! gmsh 4.8.4 can exit 0 with a broken mesh (see `docs/gmsh.md`), so after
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
use crate::case::{dist, signed_area, Geometry, Hole, Point};
use crate::error::{Error, Result};
use crate::geometry::{bbox_diagonal, cross, fmt_pt, point_segment_distance, triangle_centroid};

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

fn key(a: NodeId, b: NodeId) -> (NodeId, NodeId) {
    (a.min(b), a.max(b))
}

/// Is the edge p-q on the outer polygon or on a hole of `g` (both ends on the same
/// polygon edge, or both on the same circle), within `tol` \[m\]?
fn on_geometric_boundary(g: &Geometry, p: Point, q: Point, tol: f64) -> bool {
    let on_poly = |pts: &[Point]| {
        (0..pts.len()).any(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            point_segment_distance(p, a, b) <= tol && point_segment_distance(q, a, b) <= tol
        })
    };
    if g.arcs.is_empty() && on_poly(&g.outer) {
        return true;
    }
    let outer = crate::geometry::Loop::outer(g);
    if !g.arcs.is_empty()
        && outer
            .edges
            .iter()
            .any(|e| e.distance(p) <= tol && e.distance(q) <= tol)
    {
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
/// the edge length asked at the tips (for the achieved/asked ratio). The checks of the
/// module doc run in this order, each a step: node ids in range, triangles (3), edges (1,
/// 2), area (8), pairs (4, 5), unsplit nodes and twins (6, 7); then the tip statistics.
pub fn check(mesh: &Mesh, geometry: &Geometry, size_tip: Option<f64>) -> Result<MeshStats> {
    check_node_ids(mesh)?;
    let tri = check_triangles(mesh)?;
    let edges = EdgeUsers::new(mesh);
    check_edges(mesh, geometry, &edges)?;
    check_area(geometry, 0.5 * tri.area2, tri.max_edge)?;
    let crack_edges = check_pairs(mesh, geometry, &edges)?;
    check_split_nodes(mesh)?;
    let n = mesh.nodes.len();
    Ok(MeshStats {
        nodes: n,
        triangles: mesh.triangles.len(),
        crack_edges,
        split_nodes: (0..n).filter(|&v| mesh.twin[v] as usize != v).count(),
        cohesive_elements: mesh.pairs.iter().filter(|p| p.cohesive).count(),
        free_crack_pairs: mesh.pairs.iter().filter(|p| !p.cohesive).count(),
        n_tips: mesh.tips.len(),
        tips: tip_stats(mesh, size_tip),
        min_angle_deg: tri.min_angle,
        area_m2: 0.5 * tri.area2,
        max_edge_m: tri.max_edge,
        min_edge_m: tri.min_edge,
    })
}

/// Every node id of triangles, pairs and tips is below the node count, `twin` and
/// `crack_side` have one entry per node, and there are triangles. Reads `mesh`.
fn check_node_ids(mesh: &Mesh) -> Result<()> {
    let n = mesh.nodes.len();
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
    Ok(())
}

/// What [`check_triangles`] measures over all triangles.
struct TriangleStats {
    /// Smallest interior angle \[deg\].
    min_angle: f64,
    /// Sum of twice the signed areas \[m^2\].
    area2: f64,
    /// Longest and shortest edge \[m\].
    max_edge: f64,
    min_edge: f64,
}

/// Check 3 (no inverted or degenerate triangle) and measure the angles, edges and area.
/// Reads the nodes and triangles of `mesh`.
fn check_triangles(mesh: &Mesh) -> Result<TriangleStats> {
    let x = |v: NodeId| mesh.nodes[v as usize];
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
    Ok(TriangleStats {
        min_angle,
        area2,
        max_edge,
        min_edge,
    })
}

/// Every triangle edge as (sorted node pair, triangle), sorted: the triangles using an edge
/// are one run.
struct EdgeUsers(Vec<((NodeId, NodeId), u32)>);

impl EdgeUsers {
    /// The edges of the triangles of `mesh`.
    fn new(mesh: &Mesh) -> EdgeUsers {
        let mut e: Vec<((NodeId, NodeId), u32)> = Vec::with_capacity(3 * mesh.triangles.len());
        for (k, t) in mesh.triangles.iter().enumerate() {
            for i in 0..3 {
                e.push((key(t[i], t[(i + 1) % 3]), k as u32));
            }
        }
        e.sort_unstable();
        EdgeUsers(e)
    }

    /// The triangles using the edge a-b.
    fn of(&self, a: NodeId, b: NodeId) -> &[((NodeId, NodeId), u32)] {
        let e = &self.0;
        let k = key(a, b);
        let lo = e.partition_point(|x| x.0 < k);
        let hi = e.partition_point(|x| x.0 <= k);
        &e[lo..hi]
    }
}

/// Checks 1 and 2: no edge has more than two triangles, and an edge of one triangle is a
/// crack face of a pair or lies on the geometry's boundary (within 1e-6 of the outer
/// polygon's bounding-box diagonal). Reads the nodes and pairs of `mesh`, the edges and the
/// boundary of `geometry`.
fn check_edges(mesh: &Mesh, geometry: &Geometry, edges: &EdgeUsers) -> Result<()> {
    let x = |v: NodeId| mesh.nodes[v as usize];
    let e = &edges.0;
    // crack-face edges
    let mut face_edges: HashSet<(NodeId, NodeId)> = HashSet::new();
    for p in &mesh.pairs {
        face_edges.insert(key(p.nodes[0], p.nodes[1]));
        face_edges.insert(key(p.nodes[2], p.nodes[3]));
    }
    let tol = 1e-6 * bbox_diagonal(&geometry.outer);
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
    Ok(())
}

/// Check 8: the triangles (total `area` \[m^2\], longest edge `max_edge` \[m\]) tile the
/// body, outer polygon minus holes. Circles are polygons in the mesh: a chord of length h
/// cuts off about r^2 theta^3 / 12, theta = h / r, i.e. a relative deficit of theta^2 / 6
/// of the circle's area, allowed with 5% to spare. Reads the polygons of `geometry`.
fn check_area(geometry: &Geometry, area: f64, max_edge: f64) -> Result<()> {
    let poly_area = |p: &[Point]| signed_area(p).abs();
    let mut expected = poly_area(&geometry.outer);
    let mut slack = 1e-9 * expected;
    if !geometry.arcs.is_empty() {
        // the arcs' segments, and their chords' deficit r^2 |sweep| theta^2 / 12 as for a circle
        expected = crate::geometry::Loop::outer(geometry).signed_area().abs();
        slack = 1e-9 * expected;
        for e in &crate::geometry::Loop::outer(geometry).edges {
            if let crate::geometry::Edge::Arc(a) = e {
                let theta = (max_edge / a.radius).min(6f64.sqrt());
                slack += a.radius * a.radius * a.sweep.abs() * theta * theta / 12.0 * 1.05;
            }
        }
    }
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
    if (area - expected).abs() > slack {
        return Err(Error::MeshCheck(format!(
            "the triangles cover {area:.9e} m^2 but the body (outer polygon minus holes) has \
             {expected:.9e} m^2: triangles overlap or part of the body is not meshed"
        )));
    }
    Ok(())
}

/// Checks 4 and 5: every pair's faces coincide, each is the free edge of one triangle on
/// its own side, and per crack the minus and plus faces have as many edges (at least one).
/// Reads the nodes, triangles and pairs of `mesh`, the edges and the crack count of
/// `geometry`; returns the edge counts per crack.
fn check_pairs(mesh: &Mesh, geometry: &Geometry, edges: &EdgeUsers) -> Result<Vec<CrackEdgeStats>> {
    let x = |v: NodeId| mesh.nodes[v as usize];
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
        for (face, (u, v), want) in [("minus", (m0, m1), -1.0), ("plus", (p0, p1), 1.0)] {
            let us = edges.of(u, v);
            if us.len() != 1 {
                return Err(what(&format!(
                    "its {face} edge is used by {} triangles, expected 1 (the faces were not \
                     split)",
                    us.len()
                )));
            }
            let c = mesh.triangles[us[0].1 as usize].map(x);
            let cen = triangle_centroid(c[0], c[1], c[2]);
            // n . (cen - a) with n = (-t_y, t_x), t = b - a
            let s = cross(a, b, cen);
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
    Ok(crack_edges)
}

/// Checks 6 and 7: the crack nodes left unsplit are exactly the tips (one node each), and
/// every copy coincides with its twin. Reads the nodes, `crack_side`, `twin` and tips of
/// `mesh`.
fn check_split_nodes(mesh: &Mesh) -> Result<()> {
    let n = mesh.nodes.len();
    let x = |v: NodeId| mesh.nodes[v as usize];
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
    Ok(())
}

/// The achieved edge length at each tip: the mean length of the mesh edges at the tip node,
/// and its ratio to `size_tip` when given. Reads the nodes, triangles and tips of `mesh`.
fn tip_stats(mesh: &Mesh, size_tip: Option<f64>) -> Vec<TipStats> {
    let x = |v: NodeId| mesh.nodes[v as usize];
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
    tips
}
