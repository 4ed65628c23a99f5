//! Crack surgery: duplicate the nodes along the crack faces by walking the triangle fan
//! around each crack node (our own code; gmsh's `Plugin(Crack)` attaches triangles to the
//! wrong face at sharp kinks, see `../shared/notes/gmsh-4.8.4.md`).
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
//! crack edges through v; all votes must agree (an error otherwise).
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
//! After the surgery the nodes are renumbered by reverse Cuthill-McKee ([`rcm_order`],
//! applied by [`renumber`]) on the graph of triangle edges plus the cohesive pairs (so the
//! two faces of a pair are numbered close together), and the triangles are sorted by their
//! smallest node. The solver's gather/scatter then touches memory nearly in order.

use std::collections::{BTreeMap, HashSet, VecDeque};

use super::msh::RawMesh;
use super::{BoundaryGroup, CrackPair, Mesh, NodeId, Tip};
use crate::case::{CrackEnd, Geometry, Point};
use crate::error::{Error, Result};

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

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn centroid(nodes: &[Point], t: &[NodeId; 3]) -> Point {
    let [a, b, c] = t.map(|i| nodes[i as usize]);
    [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
}

/// +1 if point `c` lies left of the directed edge a -> b (the plus side), -1 if right.
fn side_of(a: Point, b: Point, c: Point) -> i8 {
    if cross(sub(b, a), sub(c, a)) > 0.0 {
        1
    } else {
        -1
    }
}

fn fmt_pt(p: Point) -> String {
    format!("({:.6e}, {:.6e})", p[0], p[1])
}

/// Projection of `q` on a polyline: (segment index, arc length from the first point to the
/// foot \[m\], distance \[m\]).
pub fn project_on_polyline(points: &[Point], q: Point) -> (usize, f64, f64) {
    let mut best = (0usize, 0.0f64, f64::INFINITY);
    let mut s0 = 0.0;
    for (j, w) in points.windows(2).enumerate() {
        let d = sub(w[1], w[0]);
        let len2 = d[0] * d[0] + d[1] * d[1];
        let len = len2.sqrt();
        let u = if len2 > 0.0 {
            ((q[0] - w[0][0]) * d[0] + (q[1] - w[0][1]) * d[1]) / len2
        } else {
            0.0
        }
        .clamp(0.0, 1.0);
        let foot = [w[0][0] + u * d[0], w[0][1] + u * d[1]];
        let dist = crate::case::dist(foot, q);
        if dist < best.2 {
            best = (j, s0 + u * len, dist);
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

/// Names the .geo writer reserves for the crack itself (not boundary pieces).
fn is_reserved(name: &str) -> bool {
    if name == "body" {
        return true;
    }
    let digits_then = |rest: &str, tails: &[&str]| -> bool {
        let d = rest.bytes().take_while(u8::is_ascii_digit).count();
        d > 0 && tails.contains(&&rest[d..])
    };
    if let Some(r) = name.strip_prefix("crack_") {
        return digits_then(r, &[""]);
    }
    for p in ["tip_", "mouth_"] {
        if let Some(r) = name.strip_prefix(p) {
            return digits_then(r, &["_start", "_end"]);
        }
    }
    false
}

/// Split the crack faces of `raw` along the cracks of `geometry` and pair them.
///
/// Reads the physical groups of the contract with the .geo writer: `crack_<i>` (the crack
/// segments of `geometry.cracks[i]`), `tip_<i>_start` / `tip_<i>_end` (tips and arrested
/// ends), `mouth_<i>_start` / `mouth_<i>_end` (mouths, checked to be split), and every other
/// physical curve or point becomes a [`BoundaryGroup`] of that name. The result is
/// renumbered ([`rcm_order`]) but not yet checked (see [`super::check::check`]).
pub fn split_cracks(raw: &RawMesh, geometry: &Geometry) -> Result<Mesh> {
    let n0 = raw.nodes.len();
    let tris0 = &raw.triangles;
    let xy = &raw.nodes;
    validate_raw(raw, geometry)?;
    let fans = Fans::new(n0, tris0);

    // --- crack edges, oriented along their polylines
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
    let crack_keys: HashSet<(NodeId, NodeId)> =
        edges.iter().map(|e| (e.a.min(e.b), e.a.max(e.b))).collect();
    // crack edges through each crack node
    let mut by_node: BTreeMap<NodeId, Vec<usize>> = BTreeMap::new();
    for (k, e) in edges.iter().enumerate() {
        by_node.entry(e.a).or_default().push(k);
        by_node.entry(e.b).or_default().push(k);
    }

    // --- the fan walk
    let mut tris = tris0.clone();
    let mut nodes = xy.clone();
    let mut twin: Vec<NodeId> = (0..n0 as NodeId).collect();
    let mut crack_side = vec![0i8; n0];
    let mut n_sectors = vec![0usize; n0];
    let mut nbr: Vec<(NodeId, usize)> = Vec::new();
    for (&v, inc) in &by_node {
        let fan = fans.of(v);
        let pv = xy[v as usize];
        if fan.is_empty() {
            return Err(Error::MeshCheck(format!(
                "crack node {} belongs to no triangle",
                fmt_pt(pv)
            )));
        }
        // union-find over the fan
        let mut parent: Vec<usize> = (0..fan.len()).collect();
        fn root(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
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
                    fmt_pt(pv),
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
        // sectors and their sides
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
        let k_sec = roots.len();
        n_sectors[v as usize] = k_sec;
        if k_sec == 1 {
            crack_side[v as usize] = 2;
            continue;
        }
        let mut side = vec![0i8; k_sec];
        for &e in inc {
            let ce = edges[e];
            let (pa, pb) = (xy[ce.a as usize], xy[ce.b as usize]);
            let other = if ce.a == v { ce.b } else { ce.a };
            for (k, &t) in fan.iter().enumerate() {
                if !tris0[t as usize].contains(&other) {
                    continue;
                }
                let s = side_of(pa, pb, centroid(xy, &tris0[t as usize]));
                let sec = sector_of[k];
                if side[sec] == 0 {
                    side[sec] = s;
                } else if side[sec] != s {
                    return Err(Error::MeshCheck(format!(
                        "crack node {}: one sector of its triangle fan lies on both faces of \
                         the crack (crack edges through it do not separate the fan; two \
                         cracks meeting?)",
                        fmt_pt(pv)
                    )));
                }
            }
        }
        if let Some(s) = side.iter().position(|&s| s == 0) {
            return Err(Error::MeshCheck(format!(
                "crack node {}: sector {s} of its {k_sec} fan sectors touches no crack edge \
                 (the mesh is pinched at this node)",
                fmt_pt(pv)
            )));
        }
        // the original stays with the first minus sector, copies for the others
        let keep = side.iter().position(|&s| s < 0).unwrap_or(0);
        let mut id_of = vec![v; k_sec];
        for s in 0..k_sec {
            if s != keep {
                id_of[s] = nodes.len() as NodeId;
                nodes.push(pv);
                twin.push(v);
                crack_side.push(side[s]);
            }
        }
        crack_side[v as usize] = side[keep];
        for (k, &t) in fan.iter().enumerate() {
            let s = sector_of[k];
            if s != keep {
                for c in tris[t as usize].iter_mut() {
                    if *c == v {
                        *c = id_of[s];
                    }
                }
            }
        }
    }
    if nodes.len() > u32::MAX as usize {
        return Err(Error::MeshCheck("too many nodes after splitting".into()));
    }

    // --- pairs
    let mut pairs = Vec::with_capacity(edges.len());
    for ce in &edges {
        let (pa, pb) = (xy[ce.a as usize], xy[ce.b as usize]);
        let ts = tris_with_edge(&fans, tris0, ce.a, ce.b);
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

    // --- tips and mouths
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
            if crate::case::dist(pv, point) > tol {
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

    // --- boundary groups
    let mut groups: BTreeMap<String, BoundaryGroup> = BTreeMap::new();
    for (&(dim, tag), name) in &raw.physical_names {
        if dim > 1 || is_reserved(name) {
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
                    (n0..nodes.len())
                        .filter(|&c| twin[c] == v)
                        .map(|c| c as NodeId),
                );
            }
            continue;
        }
        for &([a, b], _) in raw.lines.iter().filter(|(_, t)| *t == tag) {
            let ts = tris_with_edge(&fans, tris0, a, b);
            if ts.len() != 1 {
                return Err(Error::MeshCheck(format!(
                    "boundary piece `{name}`: edge {}-{} is used by {} triangles, expected 1 \
                     (a boundary piece must lie on the boundary)",
                    fmt_pt(xy[a as usize]),
                    fmt_pt(xy[b as usize]),
                    ts.len()
                )));
            }
            let (old, new) = (&tris0[ts[0] as usize], &tris[ts[0] as usize]);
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

    let mut mesh = Mesh {
        nodes,
        triangles: tris,
        pairs,
        groups,
        tips,
        twin,
        crack_side,
    };
    let order = rcm_order(mesh.nodes.len(), &mesh.triangles, &mesh.pairs);
    renumber(&mut mesh, &order)?;
    Ok(mesh)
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

/// Reverse Cuthill-McKee order of the node graph (triangle edges plus the four nodes of
/// every crack pair, so the faces of a pair stay close). Returns `new_of_old`: the new index
/// of each node. Each connected component starts from a pseudo-peripheral node (repeated
/// BFS from a minimum-degree node); neighbours are visited by increasing degree; the whole
/// order is reversed at the end.
pub fn rcm_order(n_nodes: usize, triangles: &[[NodeId; 3]], pairs: &[CrackPair]) -> Vec<NodeId> {
    let mut links: Vec<(NodeId, NodeId)> = Vec::with_capacity(6 * triangles.len());
    let mut link = |a: NodeId, b: NodeId| {
        if a != b {
            links.push((a, b));
            links.push((b, a));
        }
    };
    for t in triangles {
        link(t[0], t[1]);
        link(t[1], t[2]);
        link(t[2], t[0]);
    }
    for p in pairs {
        let [m0, m1, p0, p1] = p.nodes;
        link(m0, p0);
        link(m1, p1);
        link(m0, p1);
        link(m1, p0);
    }
    // ids beyond n_nodes are ignored rather than trusted
    links.retain(|&(a, b)| (a as usize) < n_nodes && (b as usize) < n_nodes);
    links.sort_unstable();
    links.dedup();
    let mut start = vec![0usize; n_nodes + 1];
    for &(a, _) in &links {
        start[a as usize + 1] += 1;
    }
    for i in 0..n_nodes {
        start[i + 1] += start[i];
    }
    let adj: Vec<NodeId> = links.iter().map(|&(_, b)| b).collect();
    let deg = |v: usize| start[v + 1] - start[v];

    let mut order: Vec<NodeId> = Vec::with_capacity(n_nodes);
    let mut visited = vec![false; n_nodes];
    let mut level = vec![usize::MAX; n_nodes];
    let mut queue = VecDeque::new();
    // BFS levels from `s`, returning the visited nodes (used for the peripheral search).
    let mut bfs = |s: usize, level: &mut Vec<usize>, comp: &mut Vec<usize>| {
        for &c in comp.iter() {
            level[c] = usize::MAX;
        }
        comp.clear();
        level[s] = 0;
        queue.clear();
        queue.push_back(s);
        while let Some(v) = queue.pop_front() {
            comp.push(v);
            for &w in &adj[start[v]..start[v + 1]] {
                if level[w as usize] == usize::MAX {
                    level[w as usize] = level[v] + 1;
                    queue.push_back(w as usize);
                }
            }
        }
    };
    let mut by_degree: Vec<usize> = (0..n_nodes).collect();
    by_degree.sort_by_key(|&v| deg(v));
    let mut comp = Vec::new();
    let mut nb: Vec<NodeId> = Vec::new();
    for &seed in &by_degree {
        if visited[seed] {
            continue;
        }
        // pseudo-peripheral start node
        let mut s = seed;
        let mut ecc = 0;
        for _ in 0..4 {
            bfs(s, &mut level, &mut comp);
            let far = comp.iter().map(|&c| level[c]).max().unwrap_or(0);
            let cand = comp
                .iter()
                .copied()
                .filter(|&c| level[c] == far)
                .min_by_key(|&c| deg(c))
                .unwrap_or(s);
            if far <= ecc {
                break;
            }
            ecc = far;
            s = cand;
        }
        for &c in &comp {
            level[c] = usize::MAX;
        }
        comp.clear();
        // Cuthill-McKee from s
        let head = order.len();
        visited[s] = true;
        order.push(s as NodeId);
        let mut k = head;
        while k < order.len() {
            let v = order[k] as usize;
            k += 1;
            nb.clear();
            nb.extend(
                adj[start[v]..start[v + 1]]
                    .iter()
                    .copied()
                    .filter(|&w| !visited[w as usize]),
            );
            nb.sort_by_key(|&w| deg(w as usize));
            for &w in &nb {
                visited[w as usize] = true;
                order.push(w);
            }
        }
    }
    let mut new_of_old = vec![0 as NodeId; n_nodes];
    for (k, &v) in order.iter().rev().enumerate() {
        new_of_old[v as usize] = k as NodeId;
    }
    new_of_old
}

/// Apply a node permutation (`new_of_old[old] = new`) to every array of the mesh, then sort
/// the triangles by their smallest node (ties by the other two). `new_of_old` must be a
/// permutation of 0..n and every node id of the mesh below n (an error otherwise, the mesh
/// left unchanged).
pub fn renumber(mesh: &mut Mesh, new_of_old: &[NodeId]) -> Result<()> {
    let n = mesh.nodes.len();
    let mut seen = vec![false; n];
    let perm_ok = new_of_old.len() == n
        && new_of_old
            .iter()
            .all(|&v| (v as usize) < n && !std::mem::replace(&mut seen[v as usize], true));
    let ids_ok = mesh.twin.len() == n
        && mesh.crack_side.len() == n
        && mesh
            .triangles
            .iter()
            .flatten()
            .chain(mesh.pairs.iter().flat_map(|p| p.nodes.iter()))
            .chain(
                mesh.groups
                    .iter()
                    .flat_map(|g| g.nodes.iter().chain(g.edges.iter().flatten())),
            )
            .chain(mesh.tips.iter().map(|t| &t.node))
            .chain(mesh.twin.iter())
            .all(|&v| (v as usize) < n);
    if !(perm_ok && ids_ok) {
        return Err(Error::MeshCheck(format!(
            "renumbering: expected a permutation of the {n} nodes and node ids below {n}"
        )));
    }
    let map = |v: NodeId| new_of_old[v as usize];
    let mut nodes = vec![[0.0; 2]; n];
    let mut twin = vec![0 as NodeId; n];
    let mut side = vec![0i8; n];
    for old in 0..n {
        let new = new_of_old[old] as usize;
        nodes[new] = mesh.nodes[old];
        twin[new] = map(mesh.twin[old]);
        side[new] = mesh.crack_side[old];
    }
    mesh.nodes = nodes;
    mesh.twin = twin;
    mesh.crack_side = side;
    for t in mesh.triangles.iter_mut() {
        *t = t.map(map);
    }
    mesh.triangles.sort_by_key(|t| {
        let mut s = *t;
        s.sort_unstable();
        s
    });
    for p in mesh.pairs.iter_mut() {
        p.nodes = p.nodes.map(map);
    }
    for g in mesh.groups.iter_mut() {
        for v in g.nodes.iter_mut() {
            *v = map(*v);
        }
        g.nodes.sort_unstable();
        for e in g.edges.iter_mut() {
            *e = e.map(map);
        }
    }
    for t in mesh.tips.iter_mut() {
        t.node = map(t.node);
    }
    Ok(())
}

/// Bandwidth of the triangle connectivity: max |i - j| over the edges (for tests and stats).
pub fn bandwidth(triangles: &[[NodeId; 3]]) -> u32 {
    triangles
        .iter()
        .map(|t| {
            let lo = t.iter().min().copied().unwrap_or(0);
            let hi = t.iter().max().copied().unwrap_or(0);
            hi - lo
        })
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    //! Hand-made meshes (no gmsh): a polar grid around the origin, N = 36 rays 10 degrees
    //! apart, rings at r = 1..4. Cracks run along rays and through the centre, so a kink at
    //! the centre can turn by any multiple of 10 degrees (up to 160 here: a 20 degree wedge).
    //!
    //! ```text
    //!            ray 9 (90 deg)
    //!              |
    //!   ray 18 ----0---- ray 0      node 0 = centre, ring i node j at (i cos 10j, i sin 10j)
    //!              |
    //! ```
    use super::*;
    use crate::case::Crack;
    use crate::mesh::check::check;
    use crate::mesh::msh::orient_ccw;

    const N: usize = 36;
    const RINGS: usize = 4;

    fn id(ring: usize, j: usize) -> NodeId {
        if ring == 0 {
            0
        } else {
            (1 + (ring - 1) * N + j % N) as NodeId
        }
    }

    struct Built {
        raw: RawMesh,
        geometry: Geometry,
        /// crack node paths
        paths: Vec<Vec<NodeId>>,
    }

    /// Polar mesh with the cracks given as node paths (ring, ray) and their end kinds.
    fn polar(cracks: &[(Vec<(usize, usize)>, CrackEnd, CrackEnd)]) -> Built {
        let mut raw = RawMesh::default();
        raw.nodes.push([0.0, 0.0]);
        for i in 1..=RINGS {
            for j in 0..N {
                let a = (10.0 * j as f64).to_radians();
                raw.nodes.push([i as f64 * a.cos(), i as f64 * a.sin()]);
            }
        }
        for j in 0..N {
            // all written clockwise: the reader's orientation step fixes them
            raw.triangles.push([id(0, 0), id(1, j + 1), id(1, j)]);
            for i in 1..RINGS {
                raw.triangles
                    .push([id(i, j), id(i, j + 1), id(i + 1, j + 1)]);
                raw.triangles
                    .push([id(i, j), id(i + 1, j + 1), id(i + 1, j)]);
            }
        }
        assert_eq!(
            orient_ccw(&raw.nodes, &mut raw.triangles),
            N * (2 * RINGS - 1)
        );
        raw.tri_physical = vec![1; raw.triangles.len()];
        raw.physical_names.insert((2, 1), "body".into());
        raw.physical_names.insert((1, 50), "outer".into());
        raw.physical_names.insert((0, 60), "pin".into());
        for j in 0..N {
            raw.lines.push(([id(RINGS, j), id(RINGS, j + 1)], 50));
        }
        raw.points.push((id(RINGS, 18), 60));
        let mut geo_cracks = Vec::new();
        let mut paths = Vec::new();
        for (k, (path, start, end)) in cracks.iter().enumerate() {
            let nodes: Vec<NodeId> = path.iter().map(|&(r, j)| id(r, j)).collect();
            let tag = 10 + k as i32;
            raw.physical_names.insert((1, tag), format!("crack_{k}"));
            for w in nodes.windows(2) {
                raw.lines.push(([w[1], w[0]], tag)); // gmsh's orientation is arbitrary
            }
            for (kind, node, which) in [
                (*start, nodes[0], "start"),
                (*end, nodes[nodes.len() - 1], "end"),
            ] {
                let name = match kind {
                    CrackEnd::Mouth => format!("mouth_{k}_{which}"),
                    _ => format!("tip_{k}_{which}"),
                };
                let tag = 100 + raw.physical_names.len() as i32;
                raw.physical_names.insert((0, tag), name);
                raw.points.push((node, tag));
            }
            // polyline = first point, kinks, last point
            let p: Vec<Point> = nodes.iter().map(|&v| raw.nodes[v as usize]).collect();
            let mut pts = vec![p[0]];
            for i in 1..p.len() - 1 {
                let (a, b) = (sub(p[i], p[i - 1]), sub(p[i + 1], p[i]));
                if cross(a, b).abs() > 1e-9 * (a[0].hypot(a[1]) * b[0].hypot(b[1])) {
                    pts.push(p[i]);
                }
            }
            pts.push(p[p.len() - 1]);
            let segs = pts.len() - 1;
            geo_cracks.push(Crack {
                points: pts,
                start: *start,
                end: *end,
                cohesive: (0..segs).map(|s| s % 2 == 1).collect(),
            });
            paths.push(nodes);
        }
        let outer = (0..N).map(|j| raw.nodes[id(RINGS, j) as usize]).collect();
        Built {
            raw,
            geometry: Geometry {
                outer,
                holes: vec![],
                cracks: geo_cracks,
            },
            paths,
        }
    }

    fn unit(d: Point) -> Point {
        let l = d[0].hypot(d[1]);
        [d[0] / l, d[1] / l]
    }

    /// The side (+1 plus = left of the crack direction, -1 minus) of point c seen from the
    /// crack node at x: at a vertex with incoming d_in and outgoing d_out, plus is the
    /// sector swept counter-clockwise from d_out to -d_in; at an end, the half plane.
    fn expected_side(crack: &Crack, x: Point, c: Point) -> i8 {
        let p = &crack.points;
        let (mut d_in, mut d_out) = (None, None);
        for j in 0..p.len() - 1 {
            let d = unit(sub(p[j + 1], p[j]));
            let on = dist_segment_t(p[j], p[j + 1], x) < 1e-9;
            if on && crate::case::dist(x, p[j]) > 1e-9 {
                d_in = Some(d);
            }
            if on && crate::case::dist(x, p[j + 1]) > 1e-9 {
                d_out = Some(d);
            }
        }
        let rel = sub(c, x);
        match (d_in, d_out) {
            (Some(i), Some(o)) => {
                let tau = std::f64::consts::TAU;
                let a0 = o[1].atan2(o[0]);
                let a1 = (-i[1]).atan2(-i[0]);
                let a = rel[1].atan2(rel[0]);
                if (a - a0).rem_euclid(tau) < (a1 - a0).rem_euclid(tau) {
                    1
                } else {
                    -1
                }
            }
            (Some(d), None) | (None, Some(d)) => {
                if cross(d, rel) > 0.0 {
                    1
                } else {
                    -1
                }
            }
            (None, None) => panic!("{x:?} is not on the crack"),
        }
    }

    fn dist_segment_t(a: Point, b: Point, q: Point) -> f64 {
        project_on_polyline(&[a, b], q).2
    }

    /// All the assertions of the issue on a split hand-made mesh.
    fn assert_split(b: &Built) -> Mesh {
        let mesh = split_cracks(&b.raw, &b.geometry).unwrap();
        let n_tips: usize = b
            .geometry
            .cracks
            .iter()
            .map(|c| {
                [c.start, c.end]
                    .iter()
                    .filter(|&&e| e != CrackEnd::Mouth)
                    .count()
            })
            .sum();
        let crack_nodes: usize = b.paths.iter().map(|p| p.len()).sum();
        // node count: every crack node but the tips got one copy
        assert_eq!(mesh.n_nodes(), b.raw.nodes.len() + crack_nodes - n_tips);
        assert_eq!(mesh.tips.len(), n_tips);
        assert_eq!(mesh.triangles.len(), b.raw.triangles.len());
        let at = |p: Point| -> Vec<NodeId> {
            (0..mesh.n_nodes() as NodeId)
                .filter(|&v| crate::case::dist(mesh.nodes[v as usize], p) < 1e-12)
                .collect()
        };
        for (k, path) in b.paths.iter().enumerate() {
            let crack = &b.geometry.cracks[k];
            for (i, &v) in path.iter().enumerate() {
                let p = b.raw.nodes[v as usize];
                let copies = at(p);
                let is_tip = (i == 0 && crack.start != CrackEnd::Mouth)
                    || (i == path.len() - 1 && crack.end != CrackEnd::Mouth);
                if is_tip {
                    assert_eq!(copies.len(), 1, "tip {p:?} must not be split");
                    assert_eq!(mesh.crack_side[copies[0] as usize], 2);
                    assert!(mesh.tips.iter().any(|t| t.node == copies[0]));
                    continue;
                }
                assert_eq!(copies.len(), 2, "crack node {p:?} must have one twin");
                let (a, c) = (copies[0] as usize, copies[1] as usize);
                assert!(mesh.twin[a] as usize == c || mesh.twin[c] as usize == a);
                let mut sides = [mesh.crack_side[a], mesh.crack_side[c]];
                sides.sort();
                assert_eq!(sides, [-1, 1]);
                // every triangle at this point uses the copy of its own side
                for t in mesh.triangles.iter() {
                    for &w in t {
                        if copies.contains(&w) {
                            let want = expected_side(crack, p, centroid(&mesh.nodes, t));
                            assert_eq!(
                                mesh.crack_side[w as usize], want,
                                "triangle {t:?} at crack node {p:?} uses the other face's copy"
                            );
                        }
                    }
                }
            }
        }
        // pairs: one per crack edge, coincident, along the tangent, normals consistent
        let n_edges: usize = b.paths.iter().map(|p| p.len() - 1).sum();
        assert_eq!(mesh.pairs.len(), n_edges);
        for p in &mesh.pairs {
            let [m0, m1, p0, p1] = p.nodes.map(|v| mesh.nodes[v as usize]);
            assert_eq!(m0, p0);
            assert_eq!(m1, p1);
            let crack = &b.geometry.cracks[p.crack];
            let seg = sub(crack.points[p.segment + 1], crack.points[p.segment]);
            let t = sub(m1, m0);
            assert!(cross(seg, t).abs() < 1e-9 && seg[0] * t[0] + seg[1] * t[1] > 0.0);
            assert_eq!(p.cohesive, crack.cohesive[p.segment]);
            let n = [-t[1], t[0]];
            for (face, sign) in [
                ([p.nodes[0], p.nodes[1]], -1.0),
                ([p.nodes[2], p.nodes[3]], 1.0),
            ] {
                let tr: Vec<_> = mesh
                    .triangles
                    .iter()
                    .filter(|t| t.contains(&face[0]) && t.contains(&face[1]))
                    .collect();
                assert_eq!(tr.len(), 1);
                let c = sub(centroid(&mesh.nodes, tr[0]), m0);
                assert!(sign * (n[0] * c[0] + n[1] * c[1]) > 0.0);
            }
            // the pair at a tip shares the tip node
            for tip in mesh.tips.iter().filter(|t| t.crack == p.crack) {
                if m0 == tip.position {
                    assert_eq!(p.nodes[0], p.nodes[2]);
                }
                if m1 == tip.position {
                    assert_eq!(p.nodes[1], p.nodes[3]);
                }
            }
        }
        // the outer boundary group: CCW edges (body on the left), nodes include mouth copies
        let outer = mesh.group("outer").unwrap();
        assert_eq!(outer.edges.len(), N);
        for e in &outer.edges {
            let (a, c) = (mesh.nodes[e[0] as usize], mesh.nodes[e[1] as usize]);
            assert!(
                cross(a, c) > 0.0,
                "outer edge {a:?}->{c:?} is not counter-clockwise"
            );
        }
        let stats = check(&mesh, &b.geometry, Some(1.0)).unwrap();
        assert_eq!(stats.split_nodes, crack_nodes - n_tips);
        assert!((stats.area_m2 - area_of_polygon(&b.geometry.outer)).abs() < 1e-9);
        mesh
    }

    fn area_of_polygon(p: &[Point]) -> f64 {
        (0..p.len())
            .map(|i| cross(p[i], p[(i + 1) % p.len()]))
            .sum::<f64>()
            / 2.0
    }

    fn ray(j: usize, rings: std::ops::RangeInclusive<usize>) -> Vec<(usize, usize)> {
        rings.map(|r| (r, j)).collect()
    }

    fn through_centre(j_in: usize, j_out: usize, r_in: usize, r_out: usize) -> Vec<(usize, usize)> {
        let mut p: Vec<_> = (1..=r_in).rev().map(|r| (r, j_in)).collect();
        p.push((0, 0));
        p.extend((1..=r_out).map(|r| (r, j_out)));
        p
    }

    #[test]
    fn straight_interior_crack_has_two_shared_tips() {
        let b = polar(&[(
            through_centre(18, 0, 2, 2),
            CrackEnd::Tip,
            CrackEnd::Arrested,
        )]);
        let m = assert_split(&b);
        assert!(crate::case::dist(m.tips[0].direction, [-1.0, 0.0]) < 1e-12);
        assert!(m.tips[0].grows && !m.tips[1].grows);
        assert!((m.tips[1].direction[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn kinked_interior_crack_up_to_160_degrees() {
        // incoming along +x to the centre, outgoing at angle phi: a turn of phi degrees
        for phi in [30, 90, 120, 150, 160] {
            let j = phi / 10;
            let b = polar(&[(through_centre(18, j, 3, 2), CrackEnd::Tip, CrackEnd::Tip)]);
            let m = assert_split(&b);
            // the kink sits between segment 0 and 1
            assert!(m.pairs.iter().any(|p| p.segment == 1));
            // and the same turn the other way (clockwise)
            let b = polar(&[(
                through_centre(18, 36 - j, 2, 3),
                CrackEnd::Tip,
                CrackEnd::Tip,
            )]);
            assert_split(&b);
        }
    }

    #[test]
    fn edge_crack_mouth_on_the_boundary_is_split() {
        let b = polar(&[(vec![(4, 0), (3, 0), (2, 0)], CrackEnd::Mouth, CrackEnd::Tip)]);
        let m = assert_split(&b);
        let outer = m.group("outer").unwrap();
        // both copies of the mouth are on the outer piece, one edge each
        let mouth = [4.0, 0.0];
        let mouth_nodes: Vec<_> = outer
            .nodes
            .iter()
            .filter(|&&v| m.nodes[v as usize] == mouth)
            .collect();
        assert_eq!(mouth_nodes.len(), 2);
        for &&v in &mouth_nodes {
            assert_eq!(outer.edges.iter().filter(|e| e.contains(&v)).count(), 1);
        }
    }

    #[test]
    fn kinked_edge_crack_160_degrees_and_point_piece() {
        // mouth at 90 deg, down to the centre (direction 270 deg), out at 70 deg: +160 turn
        let mut p: Vec<_> = (1..=4).rev().map(|r| (r, 9)).collect();
        p.push((0, 0));
        p.extend([(1, 7), (2, 7)]);
        let b = polar(&[(p, CrackEnd::Mouth, CrackEnd::Tip)]);
        let m = assert_split(&b);
        assert_eq!(m.group("pin").unwrap().nodes.len(), 1);
    }

    #[test]
    fn several_cracks_at_once() {
        let b = polar(&[
            (ray(9, 1..=3), CrackEnd::Tip, CrackEnd::Tip),
            (
                vec![(4, 27), (3, 27), (2, 27)],
                CrackEnd::Mouth,
                CrackEnd::Tip,
            ),
            (ray(14, 1..=3), CrackEnd::Arrested, CrackEnd::Tip),
        ]);
        let m = assert_split(&b);
        assert_eq!(m.tips.len(), 5);
        // a one-edge interior crack cannot open: a clear error, not a silent closed crack
        let b = polar(&[(ray(14, 2..=3), CrackEnd::Tip, CrackEnd::Tip)]);
        let e = split_cracks(&b.raw, &b.geometry).unwrap_err().to_string();
        assert!(e.contains("at least 2 mesh edges"), "{e}");
    }

    #[test]
    fn split_mouth_as_point_piece_holds_both_copies() {
        let mut b = polar(&[(vec![(4, 18), (3, 18)], CrackEnd::Mouth, CrackEnd::Tip)]);
        b.raw.points.push((id(4, 18), 60)); // "pin" is at ray 18 already; twice is harmless
        let m = split_cracks(&b.raw, &b.geometry).unwrap();
        assert_eq!(m.group("pin").unwrap().nodes.len(), 2);
    }

    #[test]
    fn missing_groups_and_unsplit_mouth_are_reported() {
        let b = polar(&[(ray(9, 1..=3), CrackEnd::Tip, CrackEnd::Tip)]);
        let mut raw = b.raw.clone();
        raw.physical_names.retain(|_, n| n != "tip_0_end");
        let e = split_cracks(&raw, &b.geometry).unwrap_err().to_string();
        assert!(e.contains("tip_0_end"), "{e}");
        let mut raw = b.raw.clone();
        raw.physical_names.retain(|_, n| n != "crack_0");
        let e = split_cracks(&raw, &b.geometry).unwrap_err().to_string();
        assert!(e.contains("crack_0"), "{e}");
        // a "mouth" inside the body is never split: reported, not silently accepted
        let mut g = b.geometry.clone();
        g.cracks[0].start = CrackEnd::Mouth;
        let mut raw = b.raw.clone();
        for n in raw.physical_names.values_mut() {
            if n == "tip_0_start" {
                *n = "mouth_0_start".into();
            }
        }
        let e = split_cracks(&raw, &g).unwrap_err().to_string();
        assert!(
            e.contains("mouth of crack 0") && e.contains("not split"),
            "{e}"
        );
    }

    #[test]
    fn check_rejects_holes_inverted_triangles_and_unclosed_faces() {
        let b = polar(&[(vec![(4, 0), (3, 0), (2, 0)], CrackEnd::Mouth, CrackEnd::Tip)]);
        let good = split_cracks(&b.raw, &b.geometry).unwrap();
        check(&good, &b.geometry, None).unwrap();
        // a missing triangle leaves free edges inside the body
        let mut m = good.clone();
        let k = m
            .triangles
            .iter()
            .position(|t| t.iter().all(|&v| m.crack_side[v as usize] == 0))
            .unwrap();
        m.triangles.remove(k);
        let e = check(&m, &b.geometry, None).unwrap_err().to_string();
        assert!(e.contains("used by one triangle only"), "{e}");
        // an inverted triangle is named with its coordinates
        let mut m = good.clone();
        m.triangles[3].swap(1, 2);
        let e = check(&m, &b.geometry, None).unwrap_err().to_string();
        assert!(
            e.contains("triangle 3 is inverted") && e.contains("at ("),
            "{e}"
        );
        // faces glued back together: the crack-face edges are no longer free
        let mut m = good.clone();
        let twin = m.twin.clone();
        for t in m.triangles.iter_mut() {
            *t = t.map(|v| twin[v as usize]);
        }
        let e = check(&m, &b.geometry, None).unwrap_err().to_string();
        assert!(e.contains("crack 0 pair"), "{e}");
        // swapped faces: the normal points the wrong way
        let mut m = good.clone();
        for p in m.pairs.iter_mut() {
            p.nodes = [p.nodes[2], p.nodes[3], p.nodes[0], p.nodes[1]];
        }
        let e = check(&m, &b.geometry, None).unwrap_err().to_string();
        assert!(e.contains("wrong side"), "{e}");
        // a hole the mesh does not have: the area does not add up
        let mut g = b.geometry.clone();
        g.holes.push(crate::case::Hole::Polygon {
            points: vec![[-0.5, 2.0], [0.5, 2.0], [0.0, 2.5]],
        });
        let e = check(&good, &g, None).unwrap_err().to_string();
        assert!(e.contains("not meshed"), "{e}");
        // a node index out of range is an error, not a panic
        let mut m = good;
        m.pairs[0].nodes[0] = 1_000_000;
        assert!(check(&m, &b.geometry, None).is_err());
    }

    #[test]
    fn corrupted_meshes_give_errors_not_panics() {
        // deterministic LCG: rewire random triangle corners and lines, then split and check
        let b = polar(&[(through_centre(18, 16, 3, 2), CrackEnd::Tip, CrackEnd::Tip)]);
        let mut seed = 12345u64;
        let mut next = |m: usize| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) as usize) % m
        };
        let n = b.raw.nodes.len() as NodeId;
        let (mut ok, mut err) = (0, 0);
        for _ in 0..300 {
            let mut raw = b.raw.clone();
            for _ in 0..1 + next(3) {
                match next(4) {
                    0 => {
                        let t = next(raw.triangles.len());
                        raw.triangles[t][next(3)] = next(n as usize + 2) as NodeId;
                    }
                    1 => {
                        let t = next(raw.triangles.len());
                        raw.triangles.remove(t);
                    }
                    2 => {
                        let l = next(raw.lines.len());
                        raw.lines[l].0[next(2)] = next(n as usize) as NodeId;
                    }
                    _ => {
                        let p = next(raw.points.len());
                        raw.points[p].0 = next(n as usize) as NodeId;
                    }
                }
            }
            match split_cracks(&raw, &b.geometry).and_then(|m| check(&m, &b.geometry, None)) {
                Ok(_) => ok += 1,
                Err(Error::MeshCheck(_)) => err += 1,
                Err(e) => panic!("unexpected error kind: {e}"),
            }
        }
        assert!(err > 200, "{ok} passed, {err} rejected");
    }

    #[test]
    fn rcm_shrinks_the_bandwidth_of_a_shuffled_grid_and_keeps_the_mesh() {
        // 30 x 30 structured grid numbered in a scrambled order
        let n = 31usize;
        let scramble = |i: usize| ((i * 7919) % (n * n)) as NodeId;
        let mut mesh = Mesh::default();
        mesh.nodes = vec![[0.0; 2]; n * n];
        for i in 0..n * n {
            mesh.nodes[scramble(i) as usize] = [(i % n) as f64, (i / n) as f64];
        }
        for y in 0..n - 1 {
            for x in 0..n - 1 {
                let v = |dx: usize, dy: usize| scramble((y + dy) * n + x + dx);
                mesh.triangles.push([v(0, 0), v(1, 0), v(1, 1)]);
                mesh.triangles.push([v(0, 0), v(1, 1), v(0, 1)]);
            }
        }
        mesh.twin = (0..(n * n) as NodeId).collect();
        mesh.crack_side = vec![0; n * n];
        let before = bandwidth(&mesh.triangles);
        let coords = |m: &Mesh| {
            let mut c: Vec<[i64; 6]> = m
                .triangles
                .iter()
                .map(|t| {
                    let p = t.map(|v| m.nodes[v as usize]);
                    [p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1]].map(|z| z as i64)
                })
                .collect();
            c.sort();
            c
        };
        let c0 = coords(&mesh);
        let order = rcm_order(mesh.n_nodes(), &mesh.triangles, &[]);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..(n * n) as NodeId).collect::<Vec<_>>());
        renumber(&mut mesh, &order).unwrap();
        assert!(renumber(&mut mesh.clone(), &order[1..]).is_err());
        let after = bandwidth(&mesh.triangles);
        // a grid of width n has an RCM bandwidth about n + 1; scrambled it is ~n^2
        assert!(after <= 2 * n as u32, "bandwidth {before} -> {after}");
        assert!(before > 10 * after);
        assert_eq!(coords(&mesh), c0);
        // triangles sorted by their smallest node
        let mins: Vec<_> = mesh
            .triangles
            .iter()
            .map(|t| *t.iter().min().unwrap())
            .collect();
        assert!(mins.windows(2).all(|w| w[0] <= w[1]));
    }
}
