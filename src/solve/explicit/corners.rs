//! The second pass of the tool contact: which part of the body's free surface holds each
//! convex tool corner, and the force it gets.
//!
//! A sharp corner of the tool (interior angle below 180 deg) can enter the body between two
//! surface nodes without any node inside the tool. Once per step, before the contact forces
//! ([`claim_corners`], on one thread, at u_{n+1} and o(t_{n+1})), the corner v is located on
//! the whole free surface: the closest point of every surface edge to v, the nearest kept.
//!
//! - nearest point inside edge a -> b (body on its left), v on the body's side of it at
//!   depth d = (v - p_a) . n_in > 0 (n_in the inward normal): the edge holds v
//!   ([`Claim`] on the edge); the edge is pushed along n_in by k_n A_e d, A_e = half its
//!   reference length x thickness, shared (1 - xi, xi) by its nodes (frictionless);
//! - nearest point a surface node p, v inside the body there (within the body's sector at
//!   p, [`in_sector`]; at a crack's tip the full turn but the crack itself): the
//!   node holds v and is pushed along (v - p) / d, d = |v - p|, by k_n A d, A running from
//!   the area of the edge before p to that of the edge after it with the direction's angle
//!   (so the force is continuous where the nearest point moves from an edge onto the node
//!   and on to the next edge);
//! - otherwise (v outside the body) nobody.
//!
//! ```text
//!         body (on the left of each oriented surface edge)
//!   ───────► p ───────►          . v inside, nearest point inside the edge: the edge holds v
//!            ^
//!    right face of a crack  . v  below the crack's tip p (reflex corner): p holds v
//! ```
//!
//! Why the nearest point of the whole surface: the corner is pushed out of the body the
//! shortest way, as a node is in the first pass. The pass had tested each edge on its own
//! (v within the edge's length behind it) and pushed every edge that passed; near a corner
//! of the surface v lies behind both of its edges. With a needle's point sitting in the
//! mouth of a pre-cut, the edge along the top surface was pushed by the point's whole depth
//! below the top (20 um, later 160 um) while the way out was under 1 um across the crack
//! face, and the force switched on and off as the mouth node crossed the point: the needle
//! case blew up (docs/tools.md).

use super::contact::{ContactNode, ToolRt, MAX_TOOLS, NONE};
use crate::case::Point;

/// Which part of the surface holds a tool corner: the edge starting at `node`, or the node
/// itself (`at_node`); `node` = [`NONE`]: the corner is outside the body. `d0` \[m\]: the
/// depth not counted, set after a remesh for a corner that the mapping put deeper inside
/// the body than the old surface had it (`contact::seed_entries`); kept while the corner
/// stays inside, reset when it leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Claim {
    pub node: u32,
    pub at_node: bool,
    pub d0: f64,
}

impl Claim {
    pub const NONE: Claim = Claim {
        node: NONE,
        at_node: false,
        d0: 0.0,
    };
}

#[inline(always)]
fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline(always)]
fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline(always)]
fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Where `v` projects on the edge `pa -> pb` (xi, unclamped) and its depth behind it
/// (along the inward normal n_in, the edge's left normal) \[m\]; `None` for a zero edge.
#[inline(always)]
fn edge_depth(v: Point, pa: Point, pb: Point) -> Option<(f64, f64, Point)> {
    let e = sub(pb, pa);
    let l2 = dot(e, e);
    if !(l2 > 0.0) {
        return None;
    }
    let w = sub(v, pa);
    let l = l2.sqrt();
    let n_in = [-e[1] / l, e[0] / l];
    Some((dot(w, e) / l2, dot(w, n_in), n_in))
}

/// Per corner of every tool (at `offsets`), what holds it on the surface `surface`
/// ((prev, node, next), sorted by node) at displacements `u` (module doc), into `claims`.
pub(crate) fn claim_corners(
    surface: &[[u32; 3]],
    tools: &[ToolRt],
    (x, u): (&[f64], &[f64]),
    offsets: &[Point; MAX_TOOLS],
    claims: &mut [Claim],
) {
    let pos = |i: u32| {
        let i = i as usize;
        [x[2 * i] + u[2 * i], x[2 * i + 1] + u[2 * i + 1]]
    };
    for (k, tool) in tools.iter().enumerate().take(MAX_TOOLS) {
        let off = offsets[k];
        for (j, c) in tool.corners.iter().enumerate() {
            let v = [c[0] + off[0], c[1] + off[1]];
            let c = &mut claims[tool.claim0 + j];
            let d0 = c.d0;
            *c = locate(surface, &pos, v);
            if c.node != NONE {
                c.d0 = d0;
            }
        }
    }
}

/// The depth of the corner at `v` held as `claim` (before `d0` is taken off) \[m\]: behind
/// its edge, or from its node; 0 for a corner outside the body.
pub(crate) fn claim_depth(
    surface: &[[u32; 3]],
    pos: &impl Fn(u32) -> Point,
    claim: Claim,
    v: Point,
) -> f64 {
    if claim.node == NONE {
        return 0.0;
    }
    if claim.at_node {
        return dot(sub(v, pos(claim.node)), sub(v, pos(claim.node))).sqrt();
    }
    let Ok(r) = surface.binary_search_by_key(&claim.node, |s| s[1]) else {
        return 0.0;
    };
    let nx = surface[r][2];
    if nx == NONE {
        return 0.0;
    }
    edge_depth(v, pos(claim.node), pos(nx)).map_or(0.0, |(_, d, _)| d.max(0.0))
}

/// The [`Claim`] of the corner at `v` (module doc).
fn locate(surface: &[[u32; 3]], pos: &impl Fn(u32) -> Point, v: Point) -> Claim {
    let mut best = (f64::INFINITY, NONE, NONE, 0.0);
    for &[_, i, nx] in surface {
        if nx == NONE {
            continue;
        }
        let (pa, pb) = (pos(i), pos(nx));
        let Some((xi, _, _)) = edge_depth(v, pa, pb) else {
            continue;
        };
        let s = xi.clamp(0.0, 1.0);
        let q = [pa[0] + s * (pb[0] - pa[0]), pa[1] + s * (pb[1] - pa[1])];
        let d2 = dot(sub(v, q), sub(v, q));
        if d2 < best.0 {
            best = (d2, i, nx, xi);
        }
    }
    let (_, i, nx, xi) = best;
    if i == NONE {
        return Claim::NONE;
    }
    if xi > 0.0 && xi < 1.0 {
        let inside = edge_depth(v, pos(i), pos(nx)).is_some_and(|(_, d, _)| d > 0.0);
        return if inside {
            Claim {
                node: i,
                at_node: false,
                d0: 0.0,
            }
        } else {
            Claim::NONE
        };
    }
    let p = if xi <= 0.0 { i } else { nx };
    let Ok(r) = surface.binary_search_by_key(&p, |s| s[1]) else {
        return Claim::NONE;
    };
    let [pr, _, ne] = surface[r];
    if pr == NONE || ne == NONE {
        return Claim::NONE;
    }
    let (pp, q, n) = (pos(p), pos(pr), pos(ne));
    let inside = in_sector(sub(pp, q), sub(n, pp), sub(v, pp));
    if inside {
        Claim {
            node: p,
            at_node: true,
            d0: 0.0,
        }
    } else {
        Claim::NONE
    }
}

/// Whether the direction `w` from a surface node points into the body there: the body's
/// sector at the node runs counter-clockwise from the next edge's direction `eb` to the
/// previous edge's reversed (-`ea`); a sector of zero angle is a crack's tip, whose two
/// faces coincide, and is the full turn.
fn in_sector(ea: Point, eb: Point, w: Point) -> bool {
    use std::f64::consts::TAU;
    let ang = |v: Point| {
        let a = cross(eb, v).atan2(dot(eb, v));
        if a < 0.0 {
            a + TAU
        } else {
            a
        }
    };
    let mut end = ang([-ea[0], -ea[1]]);
    if end <= 0.0 {
        end = TAU;
    }
    let a = ang(w);
    a > 0.0 && a < end
}

/// The force of the corner at `v`, held as `claim`, on the node of entry `e` (at `p`;
/// `at` gives a node's current position) and the stored energy this node accounts for
/// (the edge's start node holds an edge's) \[N\], \[J\] (module doc).
#[inline]
pub(crate) fn corner_force(
    claim: Claim,
    v: Point,
    e: &ContactNode,
    p: Point,
    at: impl Fn(u32) -> Point,
    kn: f64,
) -> (Point, f64) {
    let none = ([0.0; 2], 0.0);
    if claim.node == NONE {
        return none;
    }
    if claim.at_node {
        if claim.node != e.node {
            return none;
        }
        return fan_force(v, e, p, &at, kn, claim.d0);
    }
    let (pa, pb, a_e, start) = if claim.node == e.node && e.next != NONE {
        (p, at(e.next), e.a_next, true)
    } else if e.prev == claim.node {
        (at(e.prev), p, e.a_prev, false)
    } else {
        return none;
    };
    let Some((xi, d, n_in)) = edge_depth(v, pa, pb) else {
        return none;
    };
    let d = d - claim.d0;
    if !(d > 0.0) {
        return none;
    }
    let fe = kn * a_e * d;
    let w = if start { 1.0 - xi } else { xi }.clamp(0.0, 1.0);
    let stored = if start { 0.5 * fe * d } else { 0.0 };
    ([w * fe * n_in[0], w * fe * n_in[1]], stored)
}

/// A corner held by the node of `e` itself (module doc): k_n A (d - d_0) along (v - p) / d
/// (`d0` the claim's depth not counted), A from
/// the edge before (`a_prev`) to the edge after (`a_next`) by the angle of (v - p) between
/// their inward normals.
fn fan_force(
    v: Point,
    e: &ContactNode,
    p: Point,
    at: &impl Fn(u32) -> Point,
    kn: f64,
    d0: f64,
) -> (Point, f64) {
    let w = sub(v, p);
    let r = dot(w, w).sqrt();
    let d = r - d0;
    if !(d > 0.0) || e.prev == NONE || e.next == NONE {
        return ([0.0; 2], 0.0);
    }
    let dir = [w[0] / r, w[1] / r];
    let unit_left = |a: Point| {
        let l = dot(a, a).sqrt().max(f64::MIN_POSITIVE);
        [-a[1] / l, a[0] / l]
    };
    let na = unit_left(sub(p, at(e.prev)));
    let nb = unit_left(sub(at(e.next), p));
    let ang = |a: Point, b: Point| dot(a, b).clamp(-1.0, 1.0).acos();
    let (ta, tb) = (ang(na, dir), ang(dir, nb));
    let phi = if ta + tb > 0.0 { ta / (ta + tb) } else { 0.5 };
    let area = (1.0 - phi) * e.a_prev + phi * e.a_next;
    let f = kn * area * d;
    ([f * dir[0], f * dir[1]], 0.5 * f * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square body 0..1 x 0..1 with a slit (crack) from (0.5, 1) down to its tip (0.5,
    /// 0.5): surface nodes counter-clockwise, the slit's two faces coincident.
    ///
    /// ```text
    ///   5 ------- 4/6 ------- 3      4 the slit's mouth on the left face, 6 on the right
    ///   |          |          |
    ///   |          5'(7)      |      7 the tip
    ///   0 -------------------- 1/2
    /// ```
    fn slit() -> (Vec<Point>, Vec<[u32; 3]>) {
        let pts = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.5, 1.0], // 3: mouth, right face
            [0.5, 0.5], // 4: tip
            [0.5, 1.0], // 5: mouth, left face
            [0.0, 1.0],
        ];
        // counter-clockwise: 0 -> 1 -> 2 -> 3 -> 4 -> 5 -> 6 -> 0
        let n = pts.len() as u32;
        let surface = (0..n).map(|i| [(i + n - 1) % n, i, (i + 1) % n]).collect();
        (pts, surface)
    }

    fn claim(v: Point) -> Claim {
        let (pts, surface) = slit();
        locate(&surface, &|i: u32| pts[i as usize], v)
    }

    #[test]
    fn a_corner_is_held_by_the_nearest_surface_and_by_nobody_outside() {
        // inside near the top right: the top edge 2 -> 3 is nearer than the right edge
        assert_eq!(
            claim([0.9, 0.99]),
            Claim {
                node: 2,
                at_node: false,
                d0: 0.0
            }
        );
        // just right of the slit's right face, deep below the top: the face 3 -> 4 holds it
        // (the top edge's half-plane holds it too, 0.2 deep: the old rule pushed that)
        assert_eq!(
            claim([0.5001, 0.8]),
            Claim {
                node: 3,
                at_node: false,
                d0: 0.0
            }
        );
        // below the tip: the tip node (a reflex corner of the surface)
        assert_eq!(
            claim([0.5, 0.45]),
            Claim {
                node: 4,
                at_node: true,
                d0: 0.0
            }
        );
        // above the top, and in the slit itself: outside the body
        assert_eq!(claim([0.7, 1.1]), Claim::NONE);
        assert_eq!(claim([1.05, 1.05]), Claim::NONE);
    }
}
