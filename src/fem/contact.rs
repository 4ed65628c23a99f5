//! Contact between the body and a rigid tool: penalty normal contact and regularised
//! Coulomb friction, node to segment, in the current configuration (the law; the explicit
//! solver applies it every step in `solve/explicit/contact.rs`, the static solves through
//! [`crate::solve::contact`]).
//!
//! # Geometry
//! The tool's outline is fixed in its own frame ([`ToolGeometry`], the start position)
//! and displaced by the motion's offset o(t); a body point at x is at x_l = x - o in that
//! frame. [`ToolGeometry::project`] finds the closest point c of the outline to x_l and
//! whether x_l is inside; the outward normal n at c points from the tool to x_l for an
//! outside point and from x_l to c for an inside one (c - x_l over its length):
//!
//! ```text
//!           tool                 n (outward)
//!      ------------ c ------     ^
//!                   |  g         |     a body node x_l inside the tool, penetration
//!                   x_l                g = |c - x_l|, pushed along +n
//! ```
//!
//! # Normal contact (penalty)
//! A body node of tributary area A \[m^2\] (half its free-surface edges' reference length x
//! thickness) inside the tool by g \[m\] gets the force f_n = k_n A g \[N\] along n
//! (k_n \[Pa/m\] the penalty per unit area: a pressure p penetrates p / k_n). Stored energy
//! 1/2 k_n A g^2.
//!
//! # Friction (regularised Coulomb, elastic stick and slip)
//! Penalty regularisation of Coulomb's law (Wriggers, Computational Contact Mechanics, 2nd
//! ed. 2006, sec. 5.2.2, the return mapping of box 5.1 in one dimension): a node that
//! touches the tool is given an anchor a, its contact point in the tool frame when it
//! touched. With the tangent t = (-n_y, n_x) and the slip s = (c - a) . t \[m\] (how far it
//! has slid along the tool since):
//!
//! ```text
//!   trial   f_t = -k_t A s                           k_t the tangential penalty [Pa/m]
//!   stick   |f_t| <= mu f_n:   f_t as is
//!   slip    |f_t| >  mu f_n:   f_t = -mu f_n sign(s), the anchor follows:
//!                              a <- c - s_e t,  s_e = mu f_n / (k_t A) sign(s)
//!           dissipated: mu f_n (|s| - |s_e|)  (the force times the slip of the step)
//! ```
//!
//! The stick spring stores 1/2 k_t A s_e^2. A node that leaves the tool loses its anchor.
//!
//! # Vertex to edge (the second pass)
//! A sharp corner of the tool (interior angle below 180 deg) can enter the body between two
//! surface nodes without any node inside the tool. Its depth behind a free-surface edge
//! (p_a, p_b) (body on its left, n_in the edge's inward normal, v projecting onto the edge
//! at xi in [0, 1]) is d = (v - p_a) . n_in. Which
//! edge (or node) may push a corner is decided on the whole surface, once per step, by
//! the explicit solver (`solve/explicit/corners.rs`: the nearest one, when the corner is
//! inside the body there); one edge's half-plane is no inside test near a corner of the
//! surface. Together the two passes are the two-pass node-to-segment contact.

use crate::case::{Point, Tool, ToolShape};

/// A tool outline prepared for the hot loop (tool frame, the start position) \[m\].
#[derive(Debug, Clone, PartialEq)]
pub struct ToolGeometry {
    /// Polygon vertices (counter-clockwise); empty for a circle.
    verts: Vec<Point>,
    /// Per edge i (verts\[i\] -> verts\[i+1\]): direction d_i and 1 / |d_i|^2.
    edges: Vec<(Point, f64)>,
    /// Indices of the convex vertices (interior angle below 180 deg).
    convex: Vec<usize>,
    /// Circle: centre and radius.
    circle: Option<(Point, f64)>,
    /// Bounding box (lo, hi) \[m\].
    pub bbox: (Point, Point),
    /// Squared distance from the outline within which a point counts as inside
    /// ([`ToolGeometry::project_facing`]): (1e-9 x the box's diagonal)^2 \[m^2\].
    on_tol2: f64,
}

/// The closest point of a tool outline to a point x_l (tool frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// x_l is strictly inside the tool.
    pub inside: bool,
    /// Closest point c of the outline (tool frame) \[m\].
    pub point: Point,
    /// Unit outward normal at c (module doc).
    pub normal: Point,
    /// |c - x_l| \[m\]: the penetration of an inside point.
    pub distance: f64,
    /// Distance to the nearest edge of all (facing or not) \[m\]; less than half of
    /// `distance` for an inside node: it came in through an edge its surface does not
    /// face ([`ToolGeometry::project_node`]).
    pub nearest: f64,
}

impl ToolGeometry {
    /// The outline of `tool` in its own frame.
    pub fn new(tool: &Tool) -> ToolGeometry {
        let mut g = ToolGeometry::outline(tool);
        let (lo, hi) = g.bbox;
        g.on_tol2 = 1e-18 * ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2));
        g
    }

    /// The outline of `tool` without the tolerance.
    fn outline(tool: &Tool) -> ToolGeometry {
        match &tool.shape {
            ToolShape::Circle { center, radius } => ToolGeometry {
                verts: Vec::new(),
                edges: Vec::new(),
                convex: Vec::new(),
                circle: Some((*center, *radius)),
                bbox: (
                    [center[0] - radius, center[1] - radius],
                    [center[0] + radius, center[1] + radius],
                ),
                on_tol2: 0.0,
            },
            ToolShape::Polygon { points } => {
                let n = points.len();
                let edges = (0..n)
                    .map(|i| {
                        let (a, b) = (points[i], points[(i + 1) % n]);
                        let d = [b[0] - a[0], b[1] - a[1]];
                        (d, 1.0 / (d[0] * d[0] + d[1] * d[1]))
                    })
                    .collect::<Vec<_>>();
                let convex = (0..n)
                    .filter(|&i| {
                        let (dp, dn) = (edges[(i + n - 1) % n].0, edges[i].0);
                        dp[0] * dn[1] - dp[1] * dn[0] > 0.0
                    })
                    .collect();
                let mut lo = [f64::INFINITY; 2];
                let mut hi = [f64::NEG_INFINITY; 2];
                for p in points {
                    for k in 0..2 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                ToolGeometry {
                    verts: points.clone(),
                    edges,
                    convex,
                    circle: None,
                    bbox: (lo, hi),
                    on_tol2: 0.0,
                }
            }
        }
    }

    /// Whether `x` (tool frame) lies in the bounding box, its sides included \[m\] (a point
    /// on the outline counts as inside, [`ToolGeometry::project_facing`]).
    #[inline(always)]
    pub fn in_bbox(&self, x: Point) -> bool {
        let (lo, hi) = self.bbox;
        x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1]
    }

    /// The convex vertices (tool frame) \[m\].
    pub fn convex_vertices(&self) -> impl Iterator<Item = Point> + '_ {
        self.convex.iter().map(|&i| self.verts[i])
    }

    /// Closest point of the outline to `x` (tool frame) and whether `x` is inside (module
    /// doc). Allocation-free: one pass over the edges (crossing number and distance).
    #[inline]
    pub fn project(&self, x: Point) -> Projection {
        self.project_facing(x, [0.0, 0.0])
    }

    /// [`ToolGeometry::project`] for a body node whose free surface has the outward
    /// normal `n_s` (zero: unknown): the closest point is sought on the edges that face the
    /// body there (outward normal n_e with n_e . n_s < 0), so a node is pushed back to its
    /// own side of the tool. Without it a node on a crack face inside a thin wedge would be
    /// pushed through the nearest flank, which for a node on the wedge's axis is either
    /// one, and both faces of the crack to the same side:
    ///
    /// ```text
    ///        \   |   /      wedge flanks; the crack faces coincide on the axis
    ///         \  |  /       node of the left face (n_s -> +x): pushed out of the left flank
    ///          \ | /        node of the right face (n_s -> -x): out of the right flank
    ///           \|/
    /// ```
    ///
    /// Edges that face no way (n_s zero) or none facing: the closest edge of all.
    #[inline]
    pub fn project_facing(&self, x: Point, n_s: Point) -> Projection {
        if let Some((c, r)) = self.circle {
            let v = [x[0] - c[0], x[1] - c[1]];
            let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
            let n = if l > 0.0 {
                [v[0] / l, v[1] / l]
            } else {
                [0.0, 1.0]
            };
            return Projection {
                inside: l < r,
                point: [c[0] + r * n[0], c[1] + r * n[1]],
                normal: n,
                distance: (r - l).abs(),
                nearest: (r - l).abs(),
            };
        }
        let n = self.verts.len();
        let mut inside = false;
        let (mut best, mut best_pt) = (f64::INFINITY, x);
        let (mut best_f, mut best_f_pt) = (f64::INFINITY, x);
        for i in 0..n {
            let a = self.verts[i];
            let (d, inv) = self.edges[i];
            let b = [a[0] + d[0], a[1] + d[1]];
            if (a[1] > x[1]) != (b[1] > x[1]) {
                let xc = a[0] + (x[1] - a[1]) * d[0] / d[1];
                if x[0] < xc {
                    inside = !inside;
                }
            }
            let s = (((x[0] - a[0]) * d[0] + (x[1] - a[1]) * d[1]) * inv).clamp(0.0, 1.0);
            let p = [a[0] + s * d[0], a[1] + s * d[1]];
            let dd = (x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2);
            if dd < best {
                best = dd;
                best_pt = p;
            }
            // outward normal of a counter-clockwise edge: (d_y, -d_x) / |d|
            if d[1] * n_s[0] - d[0] * n_s[1] < 0.0 && dd < best_f {
                best_f = dd;
                best_f_pt = p;
            }
        }
        // A point on the outline counts as inside: a node of a pre-cut's face sitting on the
        // straight face of a needle whose point runs down the cut is on the outline while the
        // bevel (the face its surface faces) passes under it; classed outside it got no force
        // until it moved in by a hair, and then the bevel's whole depth at once (docs/tools.md).
        inside |= best <= self.on_tol2;
        let nearest = best.sqrt();
        if best_f.is_finite() {
            best = best_f;
            best_pt = best_f_pt;
        }
        let dist = best.sqrt();
        let v = if inside {
            [best_pt[0] - x[0], best_pt[1] - x[1]]
        } else {
            [x[0] - best_pt[0], x[1] - best_pt[1]]
        };
        let normal = if dist > 0.0 {
            [v[0] / dist, v[1] / dist]
        } else {
            self.edge_normal(x)
        };
        Projection {
            inside,
            point: best_pt,
            normal,
            distance: dist,
            nearest,
        }
    }

    /// The projection that pushes a body node out of the tool: the facing rule
    /// ([`ToolGeometry::project_facing`]) with the depth counted from where the node came
    /// in. A node that enters (`state.engaged` false) through an edge its surface faces,
    /// or about as near one as any edge (nearest edge of all g_a >= g_f / 2, g_f the
    /// facing edges' depth), has g = g_f; one that comes in from behind (g_a < g_f / 2,
    /// through an edge its surface does not face) keeps the offset g_0 = g_f - g_a of its
    /// entry while it stays in: g = max(g_f - g_0, 0), so its depth starts at g_a, which
    /// is zero on the outline, and grows as it goes further in along the facing edge's
    /// normal; the potential 1/2 k_n A g^2 is continuous and the force its gradient (g_0
    /// fixed). The facing rule alone measured g_f at once at an edge the surface does not
    /// face, so there the stored energy jumped from zero. At a pre-cut's mouth under a
    /// bevel needle whose straight face runs down the cut, the mouth node of the body under
    /// the bevel lies on the straight face (its surface, the crack face, faces the same way
    /// as that face):
    ///
    /// ```text
    ///     H                     bevel face (faces the node's surface), straight face at x = 0
    ///        \   tool
    ///           \    |  o      the mouth node o, a hair inside the straight face and h
    ///              \ |         above the point P
    ///                 P
    ///    body top  ---+--- body top, the crack faces below x = 0
    /// ```
    /// facing rule: g = h sin(alpha), alpha the bevel angle (the depth below the bevel
    /// face); nearest edge: g = the hair (the straight face it came through).
    ///
    /// With the 75 deg bevel the needle case's mouth node got g = 25 nm at once when it
    /// moved 7 pm across the straight face, 3.2e-13 J from nothing, which the penalty
    /// turned into kinetic energy (`docs/tools.md`, Limits). Pushing such a node out of
    /// the nearest edge instead (tried) keeps the energy but lets the crack face of the
    /// body under the bevel slip round the point to the straight face's side, and the
    /// needle case then inverted an element before any tear. "Less than half" keeps
    /// g = g_f where both are about as far (a crack face on a wedge's axis, which the
    /// facing rule pushes to its own side): the depth at entry is then at most 2 g_a.
    #[inline]
    pub fn project_node(&self, x: Point, n_s: Point, state: &mut NodeContact) -> Projection {
        let mut p = self.project_facing(x, n_s);
        if !p.inside {
            return p;
        }
        if !state.engaged {
            state.gap0 = if p.nearest < 0.5 * p.distance {
                p.distance - p.nearest
            } else {
                0.0
            };
        }
        p.distance = (p.distance - state.gap0).max(0.0);
        p
    }

    /// Outward normal of the edge nearest to `x` (for a point exactly on the outline).
    #[cold]
    fn edge_normal(&self, x: Point) -> Point {
        let mut best = (f64::INFINITY, [0.0, 1.0]);
        for (i, &a) in self.verts.iter().enumerate() {
            let (d, inv) = self.edges[i];
            let s = (((x[0] - a[0]) * d[0] + (x[1] - a[1]) * d[1]) * inv).clamp(0.0, 1.0);
            let dd = (x[0] - a[0] - s * d[0]).powi(2) + (x[1] - a[1] - s * d[1]).powi(2);
            if dd < best.0 {
                let l = inv.sqrt();
                best = (dd, [d[1] * l, -d[0] * l]);
            }
        }
        best.1
    }
}

/// The contact law of one tool: penalties per unit area \[Pa/m\] and friction \[-\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    pub k_normal: f64,
    pub k_tangent: f64,
    pub mu: f64,
}

impl ContactLaw {
    pub fn new(tool: &Tool) -> ContactLaw {
        ContactLaw {
            k_normal: tool.contact.penalty,
            k_tangent: tool.contact.tangential_penalty,
            mu: tool.friction,
        }
    }
}

/// The friction state of one body node against one tool.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NodeContact {
    /// In contact (the anchor is valid).
    pub engaged: bool,
    /// Anchor in the tool frame (module doc) \[m\].
    pub anchor: Point,
    /// The depth g_0 not counted, fixed when the node came in from behind
    /// ([`ToolGeometry::project_node`]) \[m\].
    pub gap0: f64,
}

/// What one node's contact gives.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactForce {
    /// Force on the body node \[N\] (the tool gets the opposite).
    pub force: Point,
    /// Normal force f_n >= 0 \[N\].
    pub normal: f64,
    /// Tangential (friction) force on the node along t \[N\].
    pub tangential: f64,
    /// Stored penalty energy \[J\].
    pub stored: f64,
    /// Energy dissipated by slip in this evaluation \[J\].
    pub dissipated: f64,
}

/// The contact force of a body node of tributary area `area` \[m^2\] inside the tool
/// (`p.inside`), and its friction state updated (module doc). Returns the zero force (and
/// disengages) for a node outside.
#[inline]
pub fn node_contact(
    law: &ContactLaw,
    area: f64,
    p: &Projection,
    state: &mut NodeContact,
) -> ContactForce {
    if !p.inside {
        state.engaged = false;
        return ContactForce::default();
    }
    let n = p.normal;
    let f_n = law.k_normal * area * p.distance;
    let mut out = ContactForce {
        force: [f_n * n[0], f_n * n[1]],
        normal: f_n,
        stored: 0.5 * f_n * p.distance,
        ..ContactForce::default()
    };
    if law.mu <= 0.0 {
        state.engaged = true;
        state.anchor = p.point;
        return out;
    }
    if !state.engaged {
        state.engaged = true;
        state.anchor = p.point;
    }
    let t = [-n[1], n[0]];
    let s = (p.point[0] - state.anchor[0]) * t[0] + (p.point[1] - state.anchor[1]) * t[1];
    let kt = law.k_tangent * area;
    let limit = law.mu * f_n;
    let mut f_t = -kt * s;
    let mut s_e = s;
    if f_t.abs() > limit {
        s_e = limit / kt * s.signum();
        f_t = -limit * s.signum();
        out.dissipated = limit * (s.abs() - s_e.abs());
        state.anchor = [p.point[0] - s_e * t[0], p.point[1] - s_e * t[1]];
    }
    out.tangential = f_t;
    out.stored += 0.5 * kt * s_e * s_e;
    out.force[0] += f_t * t[0];
    out.force[1] += f_t * t[1];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::tools::{ToolContact, ToolMotion};
    use crate::case::ToolShapeFile;

    fn square_tool() -> ToolGeometry {
        ToolGeometry::new(&square_tool_case())
    }

    fn square_tool_case() -> Tool {
        Tool {
            name: "t".into(),
            shape: ToolShape::Polygon {
                points: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]],
            },
            axis: [0.0, -1.0],
            tip: [1.0, 0.0],
            motion: ToolMotion::Velocity {
                velocity: [0.0, -1.0],
                ramp_time: 1.0,
            },
            friction: 0.0,
            contact: ToolContact {
                penalty: 1.0,
                tangential_penalty: 1.0,
                start_tolerance: 0.0,
                mesh_size: 1.0,
                mesh_radius: 1.0,
                lookahead: 1.0,
            },
            generator: ToolShapeFile::Polygon {
                points: vec![],
                axis: None,
            },
        }
    }

    #[test]
    fn the_projection_finds_the_nearest_face_and_its_outward_normal() {
        let g = square_tool();
        // a node whose surface faces +y is pushed out of the bottom face, though nearer
        // the left one; facing +x (nothing faces it but the left face), out of the left
        let f = g.project_facing([0.1, 0.3], [0.0, 1.0]);
        assert!(f.inside && f.point == [0.1, 0.0], "{f:?}");
        let l = g.project_facing([0.1, 0.3], [1.0, 0.0]);
        let near = |a: Point, b: Point| (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-14;
        assert!(
            near(l.point, [0.0, 0.3]) && near(l.normal, [-1.0, 0.0]),
            "{l:?}"
        );
        let p = g.project([0.5, 0.2]);
        assert!(p.inside);
        assert!((p.distance - 0.2).abs() < 1e-15);
        assert_eq!(p.point, [0.5, 0.0]);
        assert!((p.normal[1] + 1.0).abs() < 1e-15, "{:?}", p.normal);
        let q = g.project([2.5, 1.5]);
        assert!(!q.inside);
        assert_eq!(q.point, [2.0, 1.0]);
        assert_eq!(g.convex_vertices().count(), 4);
    }

    /// A bevel needle (d = 1, bevel 75 deg, facing -x) with its point P at the origin and
    /// its straight face on x = 0, like the needle case's on its pre-cut (sketch at
    /// [`ToolGeometry::project_node`]).
    fn needle_75() -> ToolGeometry {
        let heel = 1.0 / 75f64.to_radians().tan();
        let mut t = square_tool_case();
        t.shape = ToolShape::Polygon {
            points: vec![[0.0, 0.0], [0.0, 10.0], [-1.0, 10.0], [-1.0, heel]],
        };
        ToolGeometry::new(&t)
    }

    #[test]
    fn a_mouth_node_crossing_the_straight_face_of_a_needle_gets_no_jump_in_penetration() {
        let g = needle_75();
        let law = ContactLaw {
            k_normal: 1e3,
            k_tangent: 1e3,
            mu: 0.0,
        };
        let (eps, h) = (1e-5, 0.01);
        let cos15 = 15f64.to_radians().cos();
        // the mouth node of the body under the bevel (surface facing +x and +y), a hair
        // inside the straight face, h above the point: the facing rule alone measures the
        // bevel's depth h cos(15 deg) - eps sin(15 deg), a thousand times the hair
        let under = [-eps, h];
        let n_under = [1.0, 1.0];
        let old = g.project_facing(under, n_under);
        assert!(old.inside && (old.nearest - eps).abs() < 1e-12, "{old:?}");
        assert!((old.distance - h * cos15).abs() < 2.0 * eps, "{old:?}");
        // entering there, its depth is the hair: the stored energy is continuous with the
        // zero outside (1/2 k g^2 of the hair), pushed along the bevel's normal
        let mut st = NodeContact::default();
        let p = g.project_node(under, n_under, &mut st);
        let f = node_contact(&law, 1.0, &p, &mut st);
        assert!((p.distance - eps).abs() < 1e-12, "{p:?}");
        assert!(p.normal[1] < -0.9, "{p:?}");
        assert!(
            (f.stored - 0.5 * 1e3 * eps * eps).abs() < 1e-15,
            "{}",
            f.stored
        );
        // the needle 1 further down: the depth grows by 1 cos(15 deg), the bevel's advance
        // along its normal
        let q = g.project_node([-eps, h + 1e-3], n_under, &mut st);
        assert!((q.distance - eps - 1e-3 * cos15).abs() < 1e-12, "{q:?}");
        // the coincident node of the other body faces the straight face: the same hair
        let mut st2 = NodeContact::default();
        let r = g.project_node(under, [-1.0, 1.0], &mut st2);
        assert!(
            (r.distance - eps).abs() < 1e-12 && r.normal[0] > 0.99,
            "{r:?}"
        );
        // a top-surface node the bevel comes down on has the bevel's whole depth
        let mut st3 = NodeContact::default();
        let top = g.project_node([-0.5, 0.5 * 0.2679 + 1e-5], [0.0, 1.0], &mut st3);
        assert!(st3.gap0 == 0.0 && top.normal[1] < -0.9, "{top:?}");
    }

    #[test]
    fn friction_sticks_below_mu_fn_and_slides_at_it_dissipating_force_times_slip() {
        let law = ContactLaw {
            k_normal: 100.0,
            k_tangent: 100.0,
            mu: 0.5,
        };
        let mut st = NodeContact::default();
        // penetration 0.01 along -y face: f_n = 100 * 1 * 0.01 = 1 N, limit 0.5 N
        let at = |x: f64| Projection {
            inside: true,
            point: [x, 0.0],
            normal: [0.0, -1.0],
            distance: 0.01,
            nearest: 0.01,
        };
        let f0 = node_contact(&law, 1.0, &at(0.3), &mut st);
        assert!(st.engaged && f0.tangential == 0.0);
        // t = (-n_y, n_x) = (1, 0): slide 0.002 along +x: trial -0.2 N, stick
        let f1 = node_contact(&law, 1.0, &at(0.302), &mut st);
        assert!((f1.tangential + 0.2).abs() < 1e-12 && f1.dissipated == 0.0);
        // slide to 0.31: trial -1 N > 0.5 N, slip; elastic slip 0.005, plastic 0.005
        let f2 = node_contact(&law, 1.0, &at(0.31), &mut st);
        assert!((f2.tangential + 0.5).abs() < 1e-12);
        assert!(
            (f2.dissipated - 0.5 * 0.005).abs() < 1e-12,
            "{}",
            f2.dissipated
        );
        assert!((st.anchor[0] - 0.305).abs() < 1e-12);
        // back by 0.002: unloads elastically, no dissipation
        let f3 = node_contact(&law, 1.0, &at(0.308), &mut st);
        assert!((f3.tangential + 0.3).abs() < 1e-12 && f3.dissipated == 0.0);
    }
}
