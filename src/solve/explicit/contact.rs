//! Tool contact in the explicit step: the body's free-surface nodes against the case's
//! rigid tools, with the law of [`crate::fem::contact`] (penalty normal force, regularised
//! Coulomb friction, the vertex-to-edge second pass).
//!
//! Set-up ([`ContactSet::build`]): the free surface is every triangle edge that belongs to
//! one triangle only (the outline, the holes and both crack faces); every node on it gets
//! one [`ContactNode`] per tool, with its tributary area A = (L_prev + L_next) t / 2 and its
//! two surface neighbours:
//!
//! ```text
//!        body (on the left of each oriented surface edge, triangles counter-clockwise)
//!   prev ────────► node ────────► next        A_prev = L_prev t / 2,  A_next = L_next t / 2
//! ```
//!
//! The entries are sorted by node, so each node chunk of the team owns a range of them
//! (like the traction dofs). In phase C each chunk evaluates its entries at u_{n+1} and
//! the tool's offset o(t_{n+1}) and adds f / m to the acceleration and dt/2 f / m to the
//! velocity (the same correction as an edge traction). A node's force depends only on its
//! own position and its neighbours' (read-only in phase C), so the result does not depend
//! on the thread count.
//!
//! Energies \[J\]: the work of the contact forces on the body, 1/2 (f_n + f_{n+1}) .
//! (u_{n+1} - u_n) per entry; the tool's work, 1/2 (F_n + F_{n+1}) . (o_{n+1} - o_n) with
//! F = sum of f (the force the tool exerts on the body, which is the force that drives a
//! massless rigid tool); the friction dissipation; the stored penalty energy. For a
//! frictionless conservative penalty, W_tool = W_body + E_penalty up to the trapezoid rule's
//! error; the solver's balance uses W_tool as the energy supplied.
//!
//! Stable step: the penalty adds a spring k = max(k_n, k_t) A + k_n (A_prev + A_next) to a
//! node of mass m (the corner pass, `corners.rs`, can push it through either edge), so
//! dt_contact = min 2 sqrt(m / k) ([`ContactSet::dt`]).

use super::corners::{claim_corners, claim_depth, corner_force, Claim};
use crate::case::{Case, Point, ToolMotion};
use crate::fem::contact::{node_contact, ContactLaw, NodeContact, ToolGeometry};
use crate::mesh::Mesh;

/// Most tools a case may have (the per-chunk sums are fixed-size).
pub const MAX_TOOLS: usize = 4;

/// No neighbour.
pub(crate) const NONE: u32 = u32::MAX;

/// One tool as the step reads it.
#[derive(Debug, Clone)]
pub(crate) struct ToolRt {
    pub geo: ToolGeometry,
    pub law: ContactLaw,
    pub motion: ToolMotion,
    /// Convex vertices in the tool frame \[m\].
    pub corners: Vec<Point>,
    /// Where this tool's corners start in the claims ([`super::corners`]).
    pub claim0: usize,
}

impl ToolRt {
    /// Offset of the tool from its start position at `t` \[m\].
    #[inline]
    pub fn offset(&self, t: f64) -> Point {
        self.motion.offset(t)
    }
}

/// One free-surface node against one tool (module doc).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactNode {
    pub node: u32,
    pub tool: u32,
    /// Tributary area A \[m^2\].
    pub area: f64,
    /// Surface neighbours (or [`NONE`]) and half their edges' areas \[m^2\].
    pub prev: u32,
    pub next: u32,
    pub a_prev: f64,
    pub a_next: f64,
    pub state: NodeContact,
    /// Force on the node and its displacement at the last step \[N\], \[m\].
    pub f_prev: Point,
    pub u_prev: Point,
}

/// What one chunk's entries gave in a step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ContactSums {
    /// Work of the contact forces on the body this step \[J\].
    pub w_body: f64,
    /// Friction dissipation this step \[J\].
    pub dissipated: f64,
    /// Stored penalty energy now \[J\].
    pub stored: f64,
    /// Per tool: the force it exerts on the body now \[N\].
    pub force: [Point; MAX_TOOLS],
}

impl ContactSums {
    pub fn add(&mut self, o: &ContactSums) {
        self.w_body += o.w_body;
        self.dissipated += o.dissipated;
        self.stored += o.stored;
        for k in 0..MAX_TOOLS {
            self.force[k][0] += o.force[k][0];
            self.force[k][1] += o.force[k][1];
        }
    }
}

/// The tools and the contact entries of a mesh.
#[derive(Debug, Clone, Default)]
pub(crate) struct ContactSet {
    pub tools: Vec<ToolRt>,
    /// Sorted by node.
    pub nodes: Vec<ContactNode>,
    /// The free surface: (prev, node, next) per surface node, sorted by node.
    pub surface: Vec<[u32; 3]>,
    /// Per convex tool corner, the part of the surface that holds it
    /// ([`super::corners::claim_corners`], refreshed every step).
    pub claims: Vec<Claim>,
}

impl ContactSet {
    /// Reads the case's tools, the mesh's triangles and nodes and the thickness; writes the
    /// entries of every free-surface node (module doc). Empty without tools.
    pub fn build(mesh: &Mesh, case: &Case) -> ContactSet {
        if case.tools.is_empty() {
            return ContactSet::default();
        }
        let mut n_corners = 0;
        let tools: Vec<ToolRt> = case
            .tools
            .iter()
            .map(|t| {
                let geo = ToolGeometry::new(t);
                let corners: Vec<Point> = geo.convex_vertices().collect();
                let claim0 = n_corners;
                n_corners += corners.len();
                ToolRt {
                    corners,
                    claim0,
                    geo,
                    law: ContactLaw::new(t),
                    motion: t.motion.clone(),
                }
            })
            .collect();
        let (prev, next) = surface_neighbours(mesh);
        let t = case.thickness;
        let half = |a: usize, b: u32| {
            if b == NONE {
                return 0.0;
            }
            let (p, q) = (mesh.nodes[a], mesh.nodes[b as usize]);
            0.5 * ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt() * t
        };
        let mut nodes = Vec::new();
        let mut surface = Vec::new();
        for i in 0..mesh.nodes.len() {
            if prev[i] == NONE && next[i] == NONE {
                continue;
            }
            surface.push([prev[i], i as u32, next[i]]);
            let (a_prev, a_next) = (half(i, prev[i]), half(i, next[i]));
            for k in 0..tools.len() {
                nodes.push(ContactNode {
                    node: i as u32,
                    tool: k as u32,
                    area: a_prev + a_next,
                    prev: prev[i],
                    next: next[i],
                    a_prev,
                    a_next,
                    state: NodeContact::default(),
                    f_prev: [0.0; 2],
                    u_prev: [0.0; 2],
                });
            }
        }
        ContactSet {
            tools,
            nodes,
            surface,
            claims: vec![Claim::NONE; n_corners],
        }
    }

    /// The contact stable step min 2 sqrt(m / k) over the entries (module doc) and the
    /// node that sets it; `None` without entries.
    pub fn dt(&self, mass: &[f64]) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for e in &self.nodes {
            let law = &self.tools[e.tool as usize].law;
            let k = law.k_normal.max(law.k_tangent) * e.area + law.k_normal * (e.a_prev + e.a_next);
            let m = mass[e.node as usize];
            if k > 0.0 && m > 0.0 {
                let dt = 2.0 * (m / k).sqrt();
                if best.is_none_or(|(b, _)| dt < b) {
                    best = Some((dt, e.node as usize));
                }
            }
        }
        best
    }
}

/// Per node, its predecessor and successor along the free surface ([`NONE`] if it has
/// none): edge a -> b of a counter-clockwise triangle is on the surface when no triangle has
/// b -> a. A node where the surface pinches (more than one edge each way) keeps the first
/// found of each.
fn surface_neighbours(mesh: &Mesh) -> (Vec<u32>, Vec<u32>) {
    let n = mesh.nodes.len();
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    edges.sort_unstable();
    let mut prev = vec![NONE; n];
    let mut next = vec![NONE; n];
    for &(a, b) in &edges {
        if edges.binary_search(&(b, a)).is_err() {
            if next[a as usize] == NONE {
                next[a as usize] = b;
            }
            if prev[b as usize] == NONE {
                prev[b as usize] = a;
            }
        }
    }
    (prev, next)
}

/// Outward normal (not unit) of the free surface at the node of `e` (at `p`), from its
/// neighbours' current positions: the right normal of x_next - x_prev (the body lies on
/// the left, module doc); zero for a node without neighbours.
#[inline(always)]
fn surface_normal(e: &ContactNode, x: &[f64], u: &[f64], p: Point) -> Point {
    let at = |j: u32| if j == NONE { p } else { pos(x, u, j as usize) };
    let (a, b) = (at(e.prev), at(e.next));
    [b[1] - a[1], -(b[0] - a[0])]
}

/// Current position of node `i` \[m\].
#[inline(always)]
fn pos(x: &[f64], u: &[f64], i: usize) -> Point {
    [x[2 * i] + u[2 * i], x[2 * i + 1] + u[2 * i + 1]]
}

/// The force on the node of entry `e` \[N\] at displacements `u` (all nodes) and tool
/// offset `off`, its friction state updated, and its share of the sums (stored energy and
/// dissipation; the tool force is the caller's). First pass: the node inside the tool
/// ([`node_contact`]); second pass: a convex tool vertex held by this node's surface
/// (`claims`, [`corner_force`]).
#[inline]
pub(crate) fn entry_force(
    e: &mut ContactNode,
    tool: &ToolRt,
    x: &[f64],
    u: &[f64],
    off: Point,
    claims: &[Claim],
    sums: &mut ContactSums,
) -> Point {
    let i = e.node as usize;
    let p = pos(x, u, i);
    let xl = [p[0] - off[0], p[1] - off[1]];
    let mut f = [0.0; 2];
    if tool.geo.in_bbox(xl) {
        let pr = tool
            .geo
            .project_node(xl, surface_normal(e, x, u, p), &mut e.state);
        let c = node_contact(&tool.law, e.area, &pr, &mut e.state);
        f = c.force;
        sums.stored += c.stored;
        sums.dissipated += c.dissipated;
    } else {
        e.state.engaged = false;
    }
    for (j, c) in tool.corners.iter().enumerate() {
        let v = [c[0] + off[0], c[1] + off[1]];
        let at = |k: u32| pos(x, u, k as usize);
        let (fc, stored) = corner_force(claims[tool.claim0 + j], v, e, p, at, tool.law.k_normal);
        f[0] += fc[0];
        f[1] += fc[1];
        sums.stored += stored;
    }
    f
}

/// Phase C's contact pass over the entries of one node chunk (dofs `c0..`): each entry's
/// force at u_{n+1} and o(t1) (`offsets`, per tool) added to a and v of the chunk (`v`,
/// `a` start at dof `c0`), the kinetic energy change added to `ke2`; returns the chunk's
/// sums.
#[allow(clippy::too_many_arguments)]
pub(crate) fn chunk_pass(
    entries: &mut [ContactNode],
    tools: &[ToolRt],
    (offsets, claims): (&[Point; MAX_TOOLS], &[Claim]),
    (x, u): (&[f64], &[f64]),
    (v, a, c0): (&mut [f64], &mut [f64], usize),
    (mass, inv_mass, hdt): (&[f64], &[f64], f64),
    ke2: &mut f64,
) -> ContactSums {
    let mut s = ContactSums::default();
    for e in entries.iter_mut() {
        let k = e.tool as usize;
        let f = entry_force(e, &tools[k], x, u, offsets[k], claims, &mut s);
        let i = e.node as usize;
        let un = [u[2 * i], u[2 * i + 1]];
        s.w_body += 0.5
            * ((e.f_prev[0] + f[0]) * (un[0] - e.u_prev[0])
                + (e.f_prev[1] + f[1]) * (un[1] - e.u_prev[1]));
        e.f_prev = f;
        e.u_prev = un;
        s.force[k][0] += f[0];
        s.force[k][1] += f[1];
        if f[0] == 0.0 && f[1] == 0.0 {
            continue;
        }
        let (m, im) = (mass[i], inv_mass[i]);
        for c in 0..2 {
            let d = 2 * i + c - c0;
            let v_old = v[d];
            a[d] += f[c] * im;
            v[d] += hdt * f[c] * im;
            *ke2 += m * (v[d] * v[d] - v_old * v_old);
        }
    }
    s
}

/// After a step from `t0` to `t1`: the tools' work 1/2 (F_n + F_{n+1}) . (o(t1) - o(t0))
/// with F_n = `force` (the last step's, per tool; set to this step's), the work on the body
/// and the friction dissipation added to `counters` (module doc).
pub(crate) fn account(
    tools: &[ToolRt],
    (t0, t1): (f64, f64),
    cs: &ContactSums,
    force: &mut [Point],
    counters: &mut super::EnergyCounters,
) {
    for (k, t) in tools.iter().enumerate().take(MAX_TOOLS) {
        let (o0, o1) = (t.offset(t0), t.offset(t1));
        let f1 = cs.force[k];
        counters.tool_work += 0.5
            * ((force[k][0] + f1[0]) * (o1[0] - o0[0]) + (force[k][1] + f1[1]) * (o1[1] - o0[1]));
        force[k] = f1;
    }
    counters.contact_work += cs.w_body;
    counters.friction_dissipated += cs.dissipated;
}

/// Per node of the mesh, the depth g its first-pass contact counts at displacements `u`
/// and tool offsets `offs` \[m\] (the largest over the tools; 0 off the free surface or
/// outside every tool), each entry's state as it is (`gap0` of an engaged entry, the entry
/// rule of [`ToolGeometry::project_node`] for one not engaged; the states are not changed).
pub(crate) fn node_depths(
    set: &ContactSet,
    x: &[f64],
    u: &[f64],
    offs: &[Point; MAX_TOOLS],
) -> Vec<f64> {
    let mut g = vec![0.0; x.len() / 2];
    for e in &set.nodes {
        let (i, k) = (e.node as usize, e.tool as usize);
        let p = pos(x, u, i);
        let xl = [p[0] - offs[k][0], p[1] - offs[k][1]];
        let geo = &set.tools[k].geo;
        if !geo.in_bbox(xl) {
            continue;
        }
        let mut st = e.state;
        let pr = geo.project_node(xl, surface_normal(e, x, u, p), &mut st);
        if pr.inside {
            g[i] = f64::max(g[i], pr.distance);
        }
    }
    g
}

/// How deep the tools are in the body (the old mesh's side of a remesh,
/// [`seed_entries`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ToolDepths {
    /// Per node: the depth its first-pass contact counts ([`node_depths`], each entry as
    /// if not engaged); 0 off the free surface or outside every tool \[m\].
    pub nodes: Vec<f64>,
    /// Per convex tool corner (the tools' in order): its depth behind the surface that
    /// holds it, before any `d0` (`corners::claim_depth`); 0 outside the body \[m\].
    pub corners: Vec<f64>,
}

/// [`ToolDepths`] of `mesh` at displacements `u` \[m\] and time `t` \[s\]; empty
/// without tools.
pub fn tool_depths(mesh: &Mesh, case: &Case, u: &[f64], t: f64) -> ToolDepths {
    let mut set = ContactSet::build(mesh, case);
    let x: Vec<f64> = mesh.nodes.iter().flat_map(|p| [p[0], p[1]]).collect();
    if set.nodes.is_empty() || u.len() != x.len() {
        return ToolDepths::default();
    }
    let offs = offsets(&set.tools, t);
    claim_corners(&set.surface, &set.tools, (&x, u), &offs, &mut set.claims);
    ToolDepths {
        nodes: node_depths(&set, &x, u, &offs),
        corners: corner_depths(&set, &x, u, &offs),
    }
}

/// Per convex tool corner, its depth in the body under its present claim \[m\].
fn corner_depths(set: &ContactSet, x: &[f64], u: &[f64], offs: &[Point; MAX_TOOLS]) -> Vec<f64> {
    let at = |k: u32| pos(x, u, k as usize);
    let mut d = vec![0.0; set.claims.len()];
    for (k, tool) in set.tools.iter().enumerate().take(MAX_TOOLS) {
        for (j, c) in tool.corners.iter().enumerate() {
            let v = [c[0] + offs[k][0], c[1] + offs[k][1]];
            let i = tool.claim0 + j;
            d[i] = claim_depth(&set.surface, &at, set.claims[i], v);
        }
    }
    d
}

/// After a remesh: every entry inside its tool is engaged (its friction anchor where it
/// is, so no stick spring is stretched) with the entry offset g_0 = max(g - g_map, g_e)
/// (g_e the offset of `project_node`'s entry rule, so no node counts deeper than that), g
/// its depth now and `g_map` \[m\] (per node) the depth the old mesh's surface had there,
/// mapped: a node that was inside the body before the remesh (a new crack face) and is
/// now inside the tool counts its depth from where it is, so the penalty energy
/// 1/2 k_n A (g - g_0)^2 does not appear from nothing; a node of the old surface keeps
/// its old depth. The same for each convex corner inside the body: d_0 = max(d - d_old, 0)
/// (`d_old` per corner, [`ToolDepths::corners`]; a corner the old mesh did not hold
/// counts from where it is). Returns the depth taken off, summed over the entries and the
/// corners \[m\].
pub(crate) fn seed_entries(
    set: &mut ContactSet,
    x: &[f64],
    u: &[f64],
    offs: &[Point; MAX_TOOLS],
    (g_map, d_old): (&[f64], &[f64]),
) -> f64 {
    let mut taken = 0.0;
    set.claims.iter_mut().for_each(|c| *c = Claim::NONE);
    claim_corners(&set.surface, &set.tools, (x, u), offs, &mut set.claims);
    let d_new = corner_depths(set, x, u, offs);
    for (i, c) in set.claims.iter_mut().enumerate() {
        if c.node != NONE {
            c.d0 = (d_new[i] - d_old.get(i).copied().unwrap_or(0.0)).max(0.0);
            taken += c.d0;
        }
    }
    for e in set.nodes.iter_mut() {
        let (i, k) = (e.node as usize, e.tool as usize);
        let p = pos(x, u, i);
        let xl = [p[0] - offs[k][0], p[1] - offs[k][1]];
        let geo = &set.tools[k].geo;
        e.state = NodeContact::default();
        if !geo.in_bbox(xl) {
            continue;
        }
        let pr = geo.project_facing(xl, surface_normal(e, x, u, p));
        if !pr.inside {
            continue;
        }
        // never deeper than the entry rule of `project_node` would count it either
        let entry = if pr.nearest < 0.5 * pr.distance {
            pr.distance - pr.nearest
        } else {
            0.0
        };
        let g0 = (pr.distance - g_map.get(i).copied().unwrap_or(0.0)).max(entry);
        e.state = NodeContact {
            engaged: true,
            anchor: pr.point,
            gap0: g0,
        };
        taken += g0;
    }
    taken
}

/// The tool offsets at `t`, per tool (zero past the last tool).
pub(crate) fn offsets(tools: &[ToolRt], t: f64) -> [Point; MAX_TOOLS] {
    let mut o = [[0.0; 2]; MAX_TOOLS];
    for (k, tl) in tools.iter().enumerate().take(MAX_TOOLS) {
        o[k] = tl.offset(t);
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_triangles() -> Mesh {
        // 3 --- 2
        // | \   |
        // |   \ |
        // 0 --- 1
        Mesh {
            nodes: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            triangles: vec![[0, 1, 3], [1, 2, 3]],
            pairs: vec![],
            groups: vec![],
            tips: vec![],
            twin: vec![0, 1, 2, 3],
            crack_side: vec![0; 4],
        }
    }

    /// The unit square with a node in the middle of its top (3), and a rigid triangle
    /// whose point (0.5, 0.9) is 0.1 below that node, as a remesh can leave a tool: its
    /// contact set (thickness 1, penalty 1e3 Pa/m, frictionless).
    fn pierced() -> (ContactSet, Vec<f64>) {
        use crate::case::tools::{Tool, ToolContact, ToolShape};
        use crate::case::ToolShapeFile;
        let mesh = Mesh {
            nodes: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 1.0], [0.0, 1.0]],
            triangles: vec![[0, 1, 3], [1, 2, 3], [0, 3, 4]],
            pairs: vec![],
            groups: vec![],
            tips: vec![],
            twin: vec![0, 1, 2, 3, 4],
            crack_side: vec![0; 5],
        };
        let tool = Tool {
            name: "t".into(),
            shape: ToolShape::Polygon {
                points: vec![[0.5, 0.9], [0.7, 1.5], [0.3, 1.5]],
            },
            axis: [0.0, -1.0],
            tip: [0.5, 0.9],
            motion: ToolMotion::Velocity {
                velocity: [0.0, -1.0],
                ramp_time: 1.0,
            },
            friction: 0.0,
            contact: ToolContact {
                penalty: 1e3,
                tangential_penalty: 1e3,
                start_tolerance: 0.0,
                mesh_size: 1.0,
                mesh_radius: 1.0,
                lookahead: 1.0,
            },
            generator: ToolShapeFile::Polygon {
                points: vec![],
                axis: None,
            },
        };
        let geo = ToolGeometry::new(&tool);
        let corners: Vec<Point> = geo.convex_vertices().collect();
        let n_corners = corners.len();
        let tools = vec![ToolRt {
            geo,
            law: ContactLaw::new(&tool),
            motion: tool.motion.clone(),
            corners,
            claim0: 0,
        }];
        let (prev, next) = surface_neighbours(&mesh);
        let half = |a: usize, b: u32| {
            let (p, q) = (mesh.nodes[a], mesh.nodes[b as usize]);
            0.5 * ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
        };
        let mut nodes = Vec::new();
        let mut surface = Vec::new();
        for i in 0..mesh.nodes.len() {
            surface.push([prev[i], i as u32, next[i]]);
            let (a_prev, a_next) = (half(i, prev[i]), half(i, next[i]));
            nodes.push(ContactNode {
                node: i as u32,
                tool: 0,
                area: a_prev + a_next,
                prev: prev[i],
                next: next[i],
                a_prev,
                a_next,
                state: NodeContact::default(),
                f_prev: [0.0; 2],
                u_prev: [0.0; 2],
            });
        }
        let set = ContactSet {
            tools,
            nodes,
            surface,
            claims: vec![Claim::NONE; n_corners],
        };
        let x = mesh.nodes.iter().flat_map(|p| [p[0], p[1]]).collect();
        (set, x)
    }

    /// The stored penalty energy and the largest force of every entry, claims located
    /// first (as a step does) \[J\], \[N\].
    fn stored(set: &mut ContactSet, x: &[f64], u: &[f64]) -> (f64, f64) {
        let offs = [[0.0; 2]; MAX_TOOLS];
        claim_corners(&set.surface, &set.tools, (x, u), &offs, &mut set.claims);
        let mut sums = ContactSums::default();
        let mut f_max: f64 = 0.0;
        for e in set.nodes.iter_mut() {
            let f = entry_force(e, &set.tools[0], x, u, offs[0], &set.claims, &mut sums);
            f_max = f_max.max(f[0].hypot(f[1]));
        }
        (sums.stored, f_max)
    }

    #[test]
    fn a_remesh_that_leaves_the_tool_inside_a_new_surface_stores_no_energy_from_nothing() {
        let (mut fresh, x) = pierced();
        let u = vec![0.0; x.len()];
        let offs = [[0.0; 2]; MAX_TOOLS];
        // without the seeding (contact state reset, as before the fix): the point 0.1 deep
        // behind node 3, and node 3 inside the tool, store energy at once
        let (e_reset, f_reset) = stored(&mut fresh, &x, &u);
        assert!(e_reset > 1e-3 && f_reset > 1.0, "{e_reset} J, {f_reset} N");
        // node 3 and the point were inside the body before the remesh (old depths 0)
        let (mut set, _) = pierced();
        let zeros = vec![0.0; set.claims.len()];
        let taken = seed_entries(&mut set, &x, &u, &offs, (&[0.0; 5], &zeros));
        assert!(taken > 0.1, "{taken} m");
        let (e, f) = stored(&mut set, &x, &u);
        assert!(e.abs() < 1e-15 && f.abs() < 1e-12, "{e} J, {f} N");
        // the old surface had the point 0.04 deep: that much is kept, 1/2 k_n A d^2 with
        // A = 0.25 m^2 (half of each of node 3's edges), the node's own depth not counted
        let (mut kept, _) = pierced();
        let mut d_old = vec![0.0; kept.claims.len()];
        let point = kept.tools[0].corners.iter().position(|c| *c == [0.5, 0.9]);
        d_old[point.expect("the point is a convex corner")] = 0.04;
        seed_entries(&mut kept, &x, &u, &offs, (&[0.0; 5], &d_old));
        let (e, _) = stored(&mut kept, &x, &u);
        let want = 0.5 * 1e3 * 0.25 * 0.04f64.powi(2);
        assert!((e - want).abs() < 1e-9 * want, "{e} J against {want} J");
        // the point goes on 0.01 deeper: the stored energy grows from there
        let (e1, _) = stored(
            &mut set,
            &x,
            &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0],
        );
        let want1 = 0.5 * 1e3 * 0.25 * 0.01f64.powi(2);
        assert!(e1 > 0.5 * want1, "{e1} J against at least {}", 0.5 * want1);
    }

    #[test]
    fn the_surface_runs_counter_clockwise_around_the_body() {
        let (prev, next) = surface_neighbours(&two_triangles());
        assert_eq!(next, vec![1, 2, 3, 0]);
        assert_eq!(prev, vec![3, 0, 1, 2]);
    }
}
