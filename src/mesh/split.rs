//! Crack surgery: duplicate the nodes along the crack faces by walking the triangle fan
//! around each crack node (our own code; gmsh's `Plugin(Crack)` attaches triangles to the
//! wrong face at sharp kinks, see `docs/gmsh.md`).
//!
//! ## The fan walk
//! For a crack node v, the fan is the set of triangles containing v. Two triangles of the
//! fan are neighbours when they share an edge (v, w). Crack edges through v cut the fan: two
//! triangles sharing a crack edge are *not* neighbours. The connected components of the fan
//! under this relation are the sectors:
//!
//! ```text
//!      interior crack node          tip                 mouth on the boundary
//!        \  plus  /                \      /               boundary
//!    =====v=======  crack       ====v     (one sector,   ----v----
//!        /  minus \                /      \  not split)      /||\     two sectors:
//!     two sectors                                          minus || plus   split
//! ```
//!
//! At a T junction (a crack that ended on another, its mouth a vertex of the other's
//! polyline) three crack edges cut the fan into three sectors, and the node gets two copies:
//!
//! ```text
//!          left | right         crack B ends on crack A at v: sectors left, right
//!       ========v========  A    (both on A's plus face, on either face of B) and below
//!            below              (A's minus face); 3 sectors -> the original + 2 copies
//! ```
//!
//! The walk is topological (which triangles share which edge), so kink angle does not
//! matter: a 160 degree turn gives a 20 degree wedge sector like any other. A node with one
//! sector (a tip) is not split and gets `crack_side = 2`. A node with k >= 2 sectors is
//! duplicated k - 1 times; the original index stays with a minus sector, the copies
//! (`twin[copy] = original`) go to the other sectors, and each sector's triangles are
//! renumbered to their copy.
//!
//! ## Which face is which
//! Each crack edge is oriented along its polyline (first point to last); t is its unit
//! tangent and n = (-t_y, t_x) (t turned +90 degrees). A triangle containing a crack edge
//! lies on the plus side when its centroid c satisfies n . (c - x_a) > 0. This is exact for
//! any kink: the centroid of a triangle lies strictly on the side of its own edge where its
//! third vertex is. A sector's side is the vote of the triangles that contain one of the
//! crack edges through v; the votes of one crack must agree (an error otherwise). At a T
//! junction a sector has votes from both cracks; its `crack_side` is its face on the crack
//! that runs through the node (the other crack's faces are told apart by the pairs, which
//! take each edge's two triangles' own copies).
//!
//! ## Boundary pieces at a split node
//! An edge piece is a list of boundary edges; each lies in exactly one triangle, and the
//! piece takes the node copies *of that triangle*, oriented as in the (counter-clockwise)
//! triangle so the body is on the left. So when the crack mouth is the end point of a
//! boundary piece, the piece gets the copy on its own side of the mouth, and a piece
//! running across the mouth gets both copies. A point piece (a single node) that was split
//! gets every copy, so a support placed at the mouth holds both faces.
//!
//! ## Node order
//! After the surgery the nodes are renumbered by reverse Cuthill-McKee
//! ([`super::renumber::rcm_order`], applied by [`super::renumber::renumber`]) on the graph
//! of triangle edges plus the cohesive pairs (so the two faces of a pair are numbered close
//! together), and the triangles are sorted by their smallest node. The solver's gather/scatter then touches memory nearly in order.
//!
//! ## The steps of [`split_cracks`]
//! ```text
//!   validate_raw      indices in range, cracks with two distinct points
//!   crack_edges       the mesh edges of each crack_<i>, oriented along its polyline
//!   fan_walk          per crack node: sectors (fan_sectors), their sides (sector_sides),
//!                     one copy per sector but the first minus one (Surgery::split_node)
//!   pair_faces        per crack edge: its minus and plus face -> CrackPair
//!   find_tips         tip_<i>_* and mouth_<i>_* groups: tips unsplit, mouths split
//!   boundary_groups   every other curve or point group, on the split node copies
//!   rcm_order + renumber
//! ```

use std::collections::{BTreeMap, HashSet};

use super::msh::RawMesh;
use super::{BoundaryGroup, CrackPair, Mesh, NodeId, Tip};
use crate::case::{dist, CrackEnd, Geometry, Point};
use crate::error::{Error, Result};
use crate::geometry::{cross, fmt_pt, project_on_segment, reserved_name, sub, triangle_centroid};

/// Kept here for the callers outside `mesh/` (`studies::bench`); the node order lives in
/// [`super::renumber`].
pub use super::renumber::{bandwidth, rcm_order, renumber};

/// Triangles around each node (compressed rows).
pub(crate) struct Fans {
    start: Vec<usize>,
    tri: Vec<u32>,
}

impl Fans {
    pub(crate) fn new(n_nodes: usize, triangles: &[[NodeId; 3]]) -> Self {
        let mut start = vec![0usize; n_nodes + 1];
        for t in triangles {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for i in 0..n_nodes {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut tri = vec![0u32; start[n_nodes]];
        for (k, t) in triangles.iter().enumerate() {
            for &v in t {
                tri[fill[v as usize]] = k as u32;
                fill[v as usize] += 1;
            }
        }
        Fans { start, tri }
    }

    /// Triangles containing node `v`.
    pub(crate) fn of(&self, v: NodeId) -> &[u32] {
        &self.tri[self.start[v as usize]..self.start[v as usize + 1]]
    }
}

/// Triangles containing both `a` and `b`.
fn tris_with_edge(fans: &Fans, tris: &[[NodeId; 3]], a: NodeId, b: NodeId) -> Vec<u32> {
    fans.of(a)
        .iter()
        .copied()
        .filter(|&t| tris[t as usize].contains(&b))
        .collect()
}

/// The centroid of triangle `t` of `nodes` \[m\].
fn centroid(nodes: &[Point], t: &[NodeId; 3]) -> Point {
    let [a, b, c] = t.map(|i| nodes[i as usize]);
    triangle_centroid(a, b, c)
}

/// +1 if point `c` lies left of the directed edge a -> b (the plus side), -1 if right.
fn side_of(a: Point, b: Point, c: Point) -> i8 {
    if cross(a, b, c) > 0.0 {
        1
    } else {
        -1
    }
}

/// Projection of `q` on a polyline: (segment index, arc length from the first point to the
/// foot \[m\], distance \[m\]).
pub fn project_on_polyline(points: &[Point], q: Point) -> (usize, f64, f64) {
    let mut best = (0usize, 0.0f64, f64::INFINITY);
    let mut s0 = 0.0;
    for (j, w) in points.windows(2).enumerate() {
        let len = dist(w[1], w[0]);
        let (u, foot) = project_on_segment(q, w[0], w[1]);
        let d = dist(foot, q);
        if d < best.2 {
            best = (j, s0 + u * len, d);
        }
        s0 += len;
    }
    best
}

/// A crack edge oriented along its polyline.
#[derive(Debug, Clone, Copy)]
struct CrackEdge {
    a: NodeId,
    b: NodeId,
    crack: usize,
    segment: usize,
    s_mid: f64,
}

/// Split the crack faces of `raw` along the cracks of `geometry` and pair them.
///
/// Reads the physical groups of the contract with the .geo writer: `crack_<i>` (the crack
/// segments of `geometry.cracks[i]`), `tip_<i>_start` / `tip_<i>_end` (tips and arrested
/// ends), `mouth_<i>_start` / `mouth_<i>_end` (mouths, checked to be split), and every other
/// physical curve or point (a name that [`reserved_name`] does not keep) becomes a
/// [`BoundaryGroup`] of that name. The result is renumbered ([`rcm_order`]) but not yet
/// checked (see [`super::check::check`]). The steps are listed in the module doc.
pub fn split_cracks(raw: &RawMesh, geometry: &Geometry) -> Result<Mesh> {
    validate_raw(raw, geometry)?;
    let fans = Fans::new(raw.nodes.len(), &raw.triangles);
    let edges = crack_edges(raw, geometry)?;
    let surgery = fan_walk(raw, &fans, &edges)?;
    let pairs = pair_faces(raw, &fans, &surgery.triangles, &edges, geometry)?;
    let tips = find_tips(raw, geometry, &surgery.n_sectors)?;
    let groups = boundary_groups(raw, &fans, &surgery)?;
    let mut mesh = Mesh {
        nodes: surgery.nodes,
        triangles: surgery.triangles,
        pairs,
        groups,
        tips,
        twin: surgery.twin,
        crack_side: surgery.crack_side,
    };
    let order = rcm_order(mesh.nodes.len(), &mesh.triangles, &mesh.pairs);
    renumber(&mut mesh, &order)?;
    Ok(mesh)
}

/// The crack edges: the line elements of each `crack_<i>` group (each once), oriented along
/// crack i's polyline, with their segment and the arc length of their midpoint; sorted by
/// crack, then arc length. Reads the lines and nodes of `raw` and the crack polylines. An
/// error if a crack has no lines or an edge lies off its polyline.
fn crack_edges(raw: &RawMesh, geometry: &Geometry) -> Result<Vec<CrackEdge>> {
    let xy = &raw.nodes;
    let mut edges: Vec<CrackEdge> = Vec::new();
    for (i, crack) in geometry.cracks.iter().enumerate() {
        let name = format!("crack_{i}");
        let mut lines = raw.lines_named(&name);
        if lines.is_empty() {
            return Err(Error::MeshCheck(format!(
                "the mesh has no line elements in physical curve `{name}`: crack {i} was not \
                 meshed (is it embedded in the surface and in a physical group?)"
            )));
        }
        for l in lines.iter_mut() {
            l.sort_unstable();
        }
        lines.sort_unstable();
        lines.dedup();
        let tol = 1e-6 * crack.length().max(f64::MIN_POSITIVE);
        for [a, b] in lines {
            let (pa, pb) = (xy[a as usize], xy[b as usize]);
            let mid = [(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0];
            let (segment, s_mid, d) = project_on_polyline(&crack.points, mid);
            if d > tol {
                return Err(Error::MeshCheck(format!(
                    "edge {}-{} of `{name}` is {d:.3e} m off crack {i}'s polyline",
                    fmt_pt(pa),
                    fmt_pt(pb)
                )));
            }
            let t = sub(crack.points[segment + 1], crack.points[segment]);
            let d_ab = sub(pb, pa);
            let (a, b) = if d_ab[0] * t[0] + d_ab[1] * t[1] >= 0.0 {
                (a, b)
            } else {
                (b, a)
            };
            edges.push(CrackEdge {
                a,
                b,
                crack: i,
                segment,
                s_mid,
            });
        }
    }
    edges.sort_by(|p, q| {
        (p.crack, p.s_mid)
            .partial_cmp(&(q.crack, q.s_mid))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(edges)
}

/// The mesh during the surgery: the nodes with their copies appended, the triangles
/// renumbered to the copies, and what the fan walk found at each node.
struct Surgery {
    nodes: Vec<Point>,
    triangles: Vec<[NodeId; 3]>,
    /// See [`Mesh::twin`].
    twin: Vec<NodeId>,
    /// See [`Mesh::crack_side`].
    crack_side: Vec<i8>,
    /// The number of fan sectors of each node of `raw` (0 off the crack).
    n_sectors: Vec<usize>,
}

/// The fan walk (module doc) at every crack node: its sectors, their sides, one copy per
/// sector but the first minus one. Reads the nodes and triangles of `raw`, its fans and the
/// crack edges; returns the split nodes and triangles. An error where the fan is not cut
/// cleanly by the crack (an edge of three triangles, a sector on both faces or on none).
fn fan_walk(raw: &RawMesh, fans: &Fans, edges: &[CrackEdge]) -> Result<Surgery> {
    let n0 = raw.nodes.len();
    let crack_keys: HashSet<(NodeId, NodeId)> =
        edges.iter().map(|e| (e.a.min(e.b), e.a.max(e.b))).collect();
    // crack edges through each crack node
    let mut by_node: BTreeMap<NodeId, Vec<usize>> = BTreeMap::new();
    for (k, e) in edges.iter().enumerate() {
        by_node.entry(e.a).or_default().push(k);
        by_node.entry(e.b).or_default().push(k);
    }
    let mut s = Surgery {
        nodes: raw.nodes.clone(),
        triangles: raw.triangles.clone(),
        twin: (0..n0 as NodeId).collect(),
        crack_side: vec![0i8; n0],
        n_sectors: vec![0usize; n0],
    };
    let mut nbr: Vec<(NodeId, usize)> = Vec::new();
    for (&v, inc) in &by_node {
        let fan = fans.of(v);
        if fan.is_empty() {
            return Err(Error::MeshCheck(format!(
                "crack node {} belongs to no triangle",
                fmt_pt(raw.nodes[v as usize])
            )));
        }
        let (sector_of, k_sec) = fan_sectors(raw, v, fan, &crack_keys, &mut nbr)?;
        s.n_sectors[v as usize] = k_sec;
        if k_sec == 1 {
            s.crack_side[v as usize] = 2;
            continue;
        }
        let side = sector_sides(raw, v, fan, inc, edges, &sector_of, k_sec)?;
        s.split_node(v, fan, &sector_of, &side);
    }
    if s.nodes.len() > u32::MAX as usize {
        return Err(Error::MeshCheck("too many nodes after splitting".into()));
    }
    Ok(s)
}

/// The root of `i` in the union-find forest `p` (with path halving).
pub(crate) fn root(p: &mut [usize], mut i: usize) -> usize {
    while p[i] != i {
        p[i] = p[p[i]];
        i = p[i];
    }
    i
}

/// The sectors of the fan of crack node `v`: two fan triangles sharing an edge (v, w) that
/// is not a crack edge are in one sector. Reads the triangles of `raw` and `crack_keys`
/// (sorted node pairs); `nbr` is scratch. Returns the sector of each fan triangle (numbered
/// in order of first appearance) and the number of sectors; an error if an edge (v, w) has
/// more than two triangles.
fn fan_sectors(
    raw: &RawMesh,
    v: NodeId,
    fan: &[u32],
    crack_keys: &HashSet<(NodeId, NodeId)>,
    nbr: &mut Vec<(NodeId, usize)>,
) -> Result<(Vec<usize>, usize)> {
    let (xy, tris0) = (&raw.nodes, &raw.triangles);
    // union-find over the fan
    let mut parent: Vec<usize> = (0..fan.len()).collect();
    nbr.clear();
    for (k, &t) in fan.iter().enumerate() {
        for &w in &tris0[t as usize] {
            if w != v {
                nbr.push((w, k));
            }
        }
    }
    nbr.sort_unstable();
    let mut i = 0;
    while i < nbr.len() {
        let mut j = i + 1;
        while j < nbr.len() && nbr[j].0 == nbr[i].0 {
            j += 1;
        }
        let w = nbr[i].0;
        if j - i > 2 {
            return Err(Error::MeshCheck(format!(
                "edge {}-{} is used by {} triangles (at most 2 expected)",
                fmt_pt(xy[v as usize]),
                fmt_pt(xy[w as usize]),
                j - i
            )));
        }
        if j - i == 2 && !crack_keys.contains(&(v.min(w), v.max(w))) {
            let (ra, rb) = (root(&mut parent, nbr[i].1), root(&mut parent, nbr[i + 1].1));
            parent[ra] = rb;
        }
        i = j;
    }
    let mut roots: Vec<usize> = Vec::new();
    let sector_of: Vec<usize> = (0..fan.len())
        .map(|k| {
            let r = root(&mut parent, k);
            match roots.iter().position(|&x| x == r) {
                Some(s) => s,
                None => {
                    roots.push(r);
                    roots.len() - 1
                }
            }
        })
        .collect();
    Ok((sector_of, roots.len()))
}

/// The face (-1 minus, +1 plus) of each of the `k_sec` sectors of crack node `v`: the vote
/// of the fan triangles that hold a crack edge through v (`inc`), by [`side_of`] their
/// centroid, taken per crack. At a T junction (module doc) a sector is bounded by edges of
/// two cracks and gets a vote from each: its face is the one on the crack with the most
/// edges through v (the crack that runs through the junction; ties: the lower index), and
/// the other crack's vote is used only where that crack has none. Reads the nodes and
/// triangles of `raw`, the fan, the crack edges and `sector_of`. An error if the votes of
/// one crack in one sector disagree or a sector has none.
fn sector_sides(
    raw: &RawMesh,
    v: NodeId,
    fan: &[u32],
    inc: &[usize],
    edges: &[CrackEdge],
    sector_of: &[usize],
    k_sec: usize,
) -> Result<Vec<i8>> {
    let (xy, tris0) = (&raw.nodes, &raw.triangles);
    let pv = xy[v as usize];
    // the cracks through v, the one with the most edges first
    let mut cracks: Vec<(usize, usize)> = Vec::new(); // (crack, edges through v)
    for &e in inc {
        match cracks.iter_mut().find(|(c, _)| *c == edges[e].crack) {
            Some(c) => c.1 += 1,
            None => cracks.push((edges[e].crack, 1)),
        }
    }
    cracks.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    // side_by[sector][rank of the crack in `cracks`]
    let mut side_by = vec![vec![0i8; cracks.len()]; k_sec];
    for &e in inc {
        let ce = edges[e];
        let rank = cracks.iter().position(|(c, _)| *c == ce.crack).unwrap_or(0);
        let (pa, pb) = (xy[ce.a as usize], xy[ce.b as usize]);
        let other = if ce.a == v { ce.b } else { ce.a };
        for (k, &t) in fan.iter().enumerate() {
            if !tris0[t as usize].contains(&other) {
                continue;
            }
            let s = side_of(pa, pb, centroid(xy, &tris0[t as usize]));
            let vote = &mut side_by[sector_of[k]][rank];
            if *vote == 0 {
                *vote = s;
            } else if *vote != s {
                return Err(Error::MeshCheck(format!(
                    "crack node {}: one sector of its triangle fan lies on both faces of \
                     crack {} (its crack edges through the node do not separate the fan)",
                    fmt_pt(pv),
                    ce.crack
                )));
            }
        }
    }
    let side: Vec<i8> = side_by
        .iter()
        .map(|votes| votes.iter().copied().find(|&s| s != 0).unwrap_or(0))
        .collect();
    if let Some(s) = side.iter().position(|&s| s == 0) {
        return Err(Error::MeshCheck(format!(
            "crack node {}: sector {s} of its {k_sec} fan sectors touches no crack edge \
             (the mesh is pinched at this node)",
            fmt_pt(pv)
        )));
    }
    Ok(side)
}

impl Surgery {
    /// Split node `v`: the original stays with the first minus sector, every other sector
    /// gets a copy (`twin[copy] = v`, `crack_side` its side) and its triangles are renumbered
    /// to it. Reads the fan, `sector_of` and `side`; writes the nodes, twins, sides and
    /// triangles.
    fn split_node(&mut self, v: NodeId, fan: &[u32], sector_of: &[usize], side: &[i8]) {
        let pv = self.nodes[v as usize];
        let k_sec = side.len();
        let keep = side.iter().position(|&s| s < 0).unwrap_or(0);
        let mut id_of = vec![v; k_sec];
        for s in 0..k_sec {
            if s != keep {
                id_of[s] = self.nodes.len() as NodeId;
                self.nodes.push(pv);
                self.twin.push(v);
                self.crack_side.push(side[s]);
            }
        }
        self.crack_side[v as usize] = side[keep];
        for (k, &t) in fan.iter().enumerate() {
            let s = sector_of[k];
            if s != keep {
                for c in self.triangles[t as usize].iter_mut() {
                    if *c == v {
                        *c = id_of[s];
                    }
                }
            }
        }
    }
}

/// One [`CrackPair`] per crack edge: the nodes of its minus and plus faces, as renumbered in
/// `tris` (the split triangles, same order as `raw`'s), and whether its segment is
/// cohesive. Reads the nodes and triangles of `raw`, its fans, the crack edges and the
/// cohesive flags of `geometry`. An error if an edge does not have one triangle per face or
/// neither of its nodes was split.
fn pair_faces(
    raw: &RawMesh,
    fans: &Fans,
    tris: &[[NodeId; 3]],
    edges: &[CrackEdge],
    geometry: &Geometry,
) -> Result<Vec<CrackPair>> {
    let (xy, tris0) = (&raw.nodes, &raw.triangles);
    let mut pairs = Vec::with_capacity(edges.len());
    for ce in edges {
        let (pa, pb) = (xy[ce.a as usize], xy[ce.b as usize]);
        let ts = tris_with_edge(fans, tris0, ce.a, ce.b);
        if ts.len() != 2 {
            return Err(Error::MeshCheck(format!(
                "crack {} edge {}-{} is used by {} triangle(s), expected 2 (one per face)",
                ce.crack,
                fmt_pt(pa),
                fmt_pt(pb),
                ts.len()
            )));
        }
        let mut face = [[NodeId::MAX; 2]; 2]; // [minus, plus] x [a, b]
        for &t in &ts {
            let s = side_of(pa, pb, centroid(xy, &tris0[t as usize]));
            let f = if s < 0 { 0 } else { 1 };
            for c in 0..3 {
                let old = tris0[t as usize][c];
                let new = tris[t as usize][c];
                if old == ce.a {
                    face[f][0] = new;
                } else if old == ce.b {
                    face[f][1] = new;
                }
            }
        }
        if face.iter().flatten().any(|&x| x == NodeId::MAX) {
            return Err(Error::MeshCheck(format!(
                "crack {} edge {}-{}: both of its triangles lie on the same side",
                ce.crack,
                fmt_pt(pa),
                fmt_pt(pb)
            )));
        }
        if face[0] == face[1] {
            return Err(Error::MeshCheck(format!(
                "crack {} edge {}-{}: neither of its nodes was split (both are tips), so the \
                 faces cannot open; an interior crack needs at least 2 mesh edges (refine \
                 mesh.size_crack)",
                ce.crack,
                fmt_pt(pa),
                fmt_pt(pb)
            )));
        }
        let crack = &geometry.cracks[ce.crack];
        let cohesive = *crack.cohesive.get(ce.segment).ok_or_else(|| {
            Error::MeshCheck(format!(
                "crack {} has {} segments but its `cohesive` list has {} entries",
                ce.crack,
                crack.segments(),
                crack.cohesive.len()
            ))
        })?;
        pairs.push(CrackPair {
            nodes: [face[0][0], face[0][1], face[1][0], face[1][1]],
            crack: ce.crack,
            segment: ce.segment,
            s_mid: ce.s_mid,
            cohesive,
        });
    }
    Ok(pairs)
}

/// The tips of every crack (both ends that are `tip` or `arrested`), from the groups
/// `tip_<i>_start` / `_end`; a mouth's group `mouth_<i>_*`, where present, is checked to be
/// split. Reads the point groups and nodes of `raw`, the cracks and the number of fan
/// sectors of each node. An error if a group is missing or holds several nodes, lies off the
/// crack's end, or a tip was split or a mouth was not.
fn find_tips(raw: &RawMesh, geometry: &Geometry, n_sectors: &[usize]) -> Result<Vec<Tip>> {
    let xy = &raw.nodes;
    let mut tips = Vec::new();
    for (i, crack) in geometry.cracks.iter().enumerate() {
        let np = crack.points.len();
        for (end, at_end) in [(crack.start, false), (crack.end, true)] {
            let which = if at_end { "end" } else { "start" };
            let point = if at_end {
                crack.points[np - 1]
            } else {
                crack.points[0]
            };
            let name = match end {
                CrackEnd::Mouth => format!("mouth_{i}_{which}"),
                _ => format!("tip_{i}_{which}"),
            };
            let found = raw.points_named(&name);
            let v = match (end, found.as_slice()) {
                (CrackEnd::Mouth, []) => continue,
                (_, [v]) => *v,
                (_, []) => {
                    return Err(Error::MeshCheck(format!(
                    "the mesh has no physical point `{name}` for the {which} of crack {i} at {}",
                    fmt_pt(point)
                )))
                }
                (_, many) => {
                    return Err(Error::MeshCheck(format!(
                        "physical point `{name}` holds {} nodes, expected 1",
                        many.len()
                    )))
                }
            };
            let pv = xy[v as usize];
            let tol = 1e-6 * crack.length().max(f64::MIN_POSITIVE);
            if dist(pv, point) > tol {
                return Err(Error::MeshCheck(format!(
                    "physical point `{name}` is at {}, but crack {i}'s {which} is at {}",
                    fmt_pt(pv),
                    fmt_pt(point)
                )));
            }
            let k = n_sectors[v as usize];
            if end == CrackEnd::Mouth {
                if k < 2 {
                    return Err(Error::MeshCheck(format!(
                        "the mouth of crack {i} at {} was not split: its triangle fan is \
                         closed (is the mouth a vertex of the boundary curve loop?)",
                        fmt_pt(pv)
                    )));
                }
                continue;
            }
            if k != 1 {
                return Err(Error::MeshCheck(format!(
                    "the {which} tip of crack {i} at {} has {k} fan sectors, expected 1 \
                     (a tip must lie inside the body with one crack edge)",
                    fmt_pt(pv)
                )));
            }
            let (q, r) = if at_end {
                (crack.points[np - 2], crack.points[np - 1])
            } else {
                (crack.points[1], crack.points[0])
            };
            let d = sub(r, q);
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            tips.push(Tip {
                node: v,
                crack: i,
                at_end,
                grows: end == CrackEnd::Tip,
                position: pv,
                direction: [d[0] / len, d[1] / len],
            });
        }
    }
    Ok(tips)
}

/// The boundary groups: every physical curve or point of `raw` whose name is not reserved
/// ([`reserved_name`]), on the split nodes (module doc: an edge takes the copies of its one
/// triangle, oriented with the body on the left; a split point node takes every copy).
/// Reads the groups and triangles of `raw`, its fans and the surgery; returns the groups by
/// name. An error if a piece's edge is not on the boundary.
fn boundary_groups(raw: &RawMesh, fans: &Fans, s: &Surgery) -> Result<Vec<BoundaryGroup>> {
    let (xy, tris0, n0) = (&raw.nodes, &raw.triangles, raw.nodes.len());
    let mut groups: BTreeMap<String, BoundaryGroup> = BTreeMap::new();
    for (&(dim, tag), name) in &raw.physical_names {
        if dim > 1 || reserved_name(name) {
            continue;
        }
        let g = groups.entry(name.clone()).or_insert_with(|| BoundaryGroup {
            name: name.clone(),
            nodes: Vec::new(),
            edges: Vec::new(),
        });
        if dim == 0 {
            for &(v, _) in raw.points.iter().filter(|(_, t)| *t == tag) {
                g.nodes.push(v);
                g.nodes.extend(
                    (n0..s.nodes.len())
                        .filter(|&c| s.twin[c] == v)
                        .map(|c| c as NodeId),
                );
            }
            continue;
        }
        for &([a, b], _) in raw.lines.iter().filter(|(_, t)| *t == tag) {
            let ts = tris_with_edge(fans, tris0, a, b);
            if ts.len() != 1 {
                return Err(Error::MeshCheck(format!(
                    "boundary piece `{name}`: edge {}-{} is used by {} triangles, expected 1 \
                     (a boundary piece must lie on the boundary)",
                    fmt_pt(xy[a as usize]),
                    fmt_pt(xy[b as usize]),
                    ts.len()
                )));
            }
            let (old, new) = (&tris0[ts[0] as usize], &s.triangles[ts[0] as usize]);
            let ca = old.iter().position(|&x| x == a).unwrap_or(0);
            let cb = old.iter().position(|&x| x == b).unwrap_or(0);
            let e = if cb == (ca + 1) % 3 {
                [new[ca], new[cb]]
            } else {
                [new[cb], new[ca]]
            };
            g.nodes.extend(e);
            g.edges.push(e);
        }
    }
    let mut groups: Vec<BoundaryGroup> = groups.into_values().collect();
    for g in groups.iter_mut() {
        g.nodes.sort_unstable();
        g.nodes.dedup();
    }
    Ok(groups)
}

/// Reject a `RawMesh` or `Geometry` built in code with out-of-range indices, repeated
/// triangle nodes or short polylines (the reader never produces them).
fn validate_raw(raw: &RawMesh, geometry: &Geometry) -> Result<()> {
    let n = raw.nodes.len() as u64;
    let bad = |v: NodeId| v as u64 >= n;
    if raw.nodes.len() >= u32::MAX as usize / 2 {
        return Err(Error::MeshCheck(format!(
            "{} nodes is too many",
            raw.nodes.len()
        )));
    }
    for (k, t) in raw.triangles.iter().enumerate() {
        if t.iter().any(|&v| bad(v)) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(Error::MeshCheck(format!(
                "triangle {k} has nodes {t:?}: out of range (of {n}) or repeated"
            )));
        }
    }
    for (e, tag) in &raw.lines {
        if e.iter().any(|&v| bad(v)) || e[0] == e[1] {
            return Err(Error::MeshCheck(format!(
                "line {e:?} (physical tag {tag}) has nodes out of range (of {n}) or repeated"
            )));
        }
    }
    if let Some((v, tag)) = raw.points.iter().find(|(v, _)| bad(*v)) {
        return Err(Error::MeshCheck(format!(
            "point element {v} (physical tag {tag}) is out of range (of {n})"
        )));
    }
    for (i, c) in geometry.cracks.iter().enumerate() {
        if c.points.len() < 2 || c.length() <= 0.0 {
            return Err(Error::MeshCheck(format!(
                "crack {i} needs at least two distinct points"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
