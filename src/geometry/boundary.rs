//! Where points lie on the boundary of the body: the nearest spot of the outer polygon or
//! of a hole (crack mouths, point pieces, edge_part ends), the point of such a spot, the
//! points the outer loop gets besides its vertices ([`outer_loop_marks`]), and the first
//! crossing of a crack increment with the boundary.
//!
//! The outer loop may have circular arcs (`geometry.arcs`, [`super::curve`]): every
//! function that takes `arcs` locates, crosses and places points on the arc itself, with
//! the arc's parameter (linear in angle). Without arcs the results are, to the bit, the
//! polygon's (the straight edges use the same formulas).

use std::collections::BTreeMap;
use std::fmt;

use super::curve::Loop;
use super::primitives::{cross_vec, project_on_segment};
use crate::case::{dist, Arc, BoundaryPiece, Crack, CrackEnd, Hole, Point};

/// Where a point lies on the outer polygon: the nearest edge (lowest index on ties), the
/// parameter t along it (0 at `outer[edge]`, 1 at `outer[edge + 1]`) and the distance \[m\].
pub fn locate_on_outer(outer: &[Point], p: Point) -> (usize, f64, f64) {
    let n = outer.len();
    let mut best = (0, 0.0, f64::INFINITY);
    for i in 0..n {
        let (t, q) = project_on_segment(p, outer[i], outer[(i + 1) % n]);
        let d = dist(p, q);
        if d < best.2 {
            best = (i, t, d);
        }
    }
    best
}

/// Where a point lies on a hole's boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoleSpot {
    /// On edge `edge` of a polygon hole at parameter t.
    Edge { edge: usize, t: f64 },
    /// On a circle at polar angle `angle` \[rad\], in (-pi, pi\].
    Angle(f64),
}

/// Nearest spot of hole `h` to p and its distance \[m\].
pub fn locate_on_hole(h: &Hole, p: Point) -> (HoleSpot, f64) {
    match h {
        Hole::Circle { center, radius } => (
            HoleSpot::Angle((p[1] - center[1]).atan2(p[0] - center[0])),
            (dist(p, *center) - radius).abs(),
        ),
        Hole::Polygon { points } => {
            let (edge, t, d) = locate_on_outer(points, p);
            (HoleSpot::Edge { edge, t }, d)
        }
    }
}

/// Where a point lies on the outer loop with its `arcs` (none: the polygon): as
/// [`locate_on_outer`], t being the arc's parameter on an arc edge.
pub fn locate_on_outer_loop(outer: &[Point], arcs: &[Arc], p: Point) -> (usize, f64, f64) {
    if outer_arcs(arcs) {
        Loop::new(outer, arcs, None).locate(p)
    } else {
        locate_on_outer(outer, p)
    }
}

/// Are any of `arcs` on the outer loop (arcs with a `hole` are the holes')?
fn outer_arcs(arcs: &[Arc]) -> bool {
    arcs.iter().any(|a| a.hole.is_none())
}

/// The point \[m\] of a boundary spot found by [`locate_mouth`] (on the arc itself where
/// the outer edge is one of `arcs`).
pub fn spot_point(outer: &[Point], arcs: &[Arc], holes: &[Hole], spot: MouthSpot) -> Point {
    let on = |poly: &[Point], edge: usize, t: f64| {
        let (a, b) = (poly[edge], poly[(edge + 1) % poly.len()]);
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    };
    match spot {
        MouthSpot::Outer { edge, t } if outer_arcs(arcs) => {
            match Loop::new(outer, arcs, None).edges.get(edge) {
                Some(e) => e.at(t),
                None => on(outer, edge, t),
            }
        }
        MouthSpot::Outer { edge, t } => on(outer, edge, t),
        MouthSpot::Hole { hole, spot } => match (&holes[hole], spot) {
            (Hole::Polygon { points }, HoleSpot::Edge { edge, t }) => on(points, edge, t),
            (Hole::Circle { center, radius }, HoleSpot::Angle(a)) => {
                [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
            }
            // locate_on_hole never pairs a circle with an edge or a polygon with an angle
            (Hole::Circle { center, radius }, _) => [center[0] + radius, center[1]],
            (Hole::Polygon { points }, _) => points[0],
        },
    }
}

/// Where a crack mouth lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MouthSpot {
    /// On outer edge `edge` at parameter t.
    Outer { edge: usize, t: f64 },
    /// On hole `hole`.
    Hole { hole: usize, spot: HoleSpot },
}

/// The boundary spot nearest to p (outer boundary first, then holes in order) and its
/// distance \[m\].
pub fn locate_mouth(outer: &[Point], arcs: &[Arc], holes: &[Hole], p: Point) -> (MouthSpot, f64) {
    let (edge, t, d) = locate_on_outer_loop(outer, arcs, p);
    let mut best = (MouthSpot::Outer { edge, t }, d);
    for (hole, h) in holes.iter().enumerate() {
        let (spot, d) = locate_on_hole(h, p);
        if d < best.1 {
            best = (MouthSpot::Hole { hole, spot }, d);
        }
    }
    best
}

/// What a vertex put into a boundary loop (besides the polygon's own) stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopMarkKind<'c> {
    /// End `end` (0 start, 1 end) of crack `crack`, a mouth.
    Mouth { crack: usize, end: usize },
    /// The point piece of this name.
    PointPiece(&'c str),
    /// The `from` end (`from` true) or the `to` end of the edge part of this name.
    EdgePartEnd { name: &'c str, from: bool },
}

/// For messages and `.geo` comments, e.g. "mouth of crack 0 (start)", "point piece
/// \`load\`", "\`from\` of edge part \`pad\`".
impl fmt::Display for LoopMarkKind<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoopMarkKind::Mouth { crack, end } => {
                let which = if *end == 0 { "start" } else { "end" };
                write!(f, "mouth of crack {crack} ({which})")
            }
            LoopMarkKind::PointPiece(name) => write!(f, "point piece `{name}`"),
            LoopMarkKind::EdgePartEnd { name, from } => {
                let which = if *from { "from" } else { "to" };
                write!(f, "`{which}` of edge part `{name}`")
            }
        }
    }
}

/// A vertex that the outer loop gets besides the polygon's own: on edge `edge` at parameter
/// `t` (0 at `outer[edge]`, 1 at the next vertex), the point `at` as given (on the edge
/// within the validation tolerance; a load point or a mouth keeps its exact coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopMark<'c> {
    pub edge: usize,
    pub t: f64,
    pub at: Point,
    pub kind: LoopMarkKind<'c>,
}

/// The vertices the outer loop gets besides the polygon's own, in this order: the crack
/// mouths on the outer polygon (crack by crack, start before end; a mouth whose nearest
/// boundary is a hole, or farther than `on_boundary` \[m\] from it, is not one), then the
/// point pieces and the ends of the edge parts by name (`from` before `to`; an edge part on
/// an edge that does not exist is left out). The `.geo` writer puts a vertex at each (those
/// within `on_boundary` of each other or of a polygon vertex share it); [`super::validate`]
/// checks that they are merged or clearly apart. Every crack has at least one point. On an
/// edge that is one of `arcs`, t is the arc's parameter (linear in angle).
pub fn outer_loop_marks<'c>(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    cracks: &[Crack],
    boundaries: &'c BTreeMap<String, BoundaryPiece>,
    on_boundary: f64,
) -> Vec<LoopMark<'c>> {
    let n = outer.len();
    let mut marks = Vec::new();
    for (c, crack) in cracks.iter().enumerate() {
        for (end, e, p) in [
            (0, crack.start, crack.points[0]),
            (1, crack.end, crack.points[crack.points.len() - 1]),
        ] {
            if e != CrackEnd::Mouth {
                continue;
            }
            if let (MouthSpot::Outer { edge, t }, d) = locate_mouth(outer, arcs, holes, p) {
                if d <= on_boundary {
                    let kind = LoopMarkKind::Mouth { crack: c, end };
                    marks.push(LoopMark {
                        edge,
                        t,
                        at: p,
                        kind,
                    });
                }
            }
        }
    }
    for (name, piece) in boundaries {
        match piece {
            BoundaryPiece::Point(p) => {
                let (edge, t, _) = locate_on_outer_loop(outer, arcs, *p);
                let kind = LoopMarkKind::PointPiece(name);
                marks.push(LoopMark {
                    edge,
                    t,
                    at: *p,
                    kind,
                });
            }
            BoundaryPiece::EdgePart { edge, from, to } if *edge < n => {
                for (is_from, p) in [(true, from), (false, to)] {
                    let (t, _) = match arcs.iter().find(|a| a.hole.is_none() && a.edge == *edge) {
                        Some(_) => Loop::new(outer, arcs, None).edges[*edge].project(*p),
                        None => project_on_segment(*p, outer[*edge], outer[(edge + 1) % n]),
                    };
                    let kind = LoopMarkKind::EdgePartEnd {
                        name,
                        from: is_from,
                    };
                    marks.push(LoopMark {
                        edge: *edge,
                        t,
                        at: *p,
                        kind,
                    });
                }
            }
            _ => {}
        }
    }
    marks
}

/// Where a straight crack increment a -> b first meets the boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryHit {
    /// Parameter along a -> b, in (0, 1] \[-\].
    pub t: f64,
    /// The point a + t (b - a) \[m\].
    pub point: Point,
    /// The boundary spot (usable as a mouth: [`validate`] accepts it within
    /// [`Tolerances::on_boundary`]).
    pub spot: MouthSpot,
}

/// The first crossing of the segment a -> b with the outer boundary or a hole, ignoring a
/// contact at `a` itself (t <= 1e-12), or `None` if the segment stays inside. For the
/// propagation loop: an increment that reaches the boundary ends there as a mouth.
///
/// Segment-segment: a + t (b - a) = c + u (d - c), solved with the 2D cross product
/// (t = (c - a) x (d - c) / ((b - a) x (d - c)), u likewise); circle:
/// |a + t (b - a) - centre|^2 = r^2, the smallest root in (0, 1].
pub fn first_boundary_hit(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    a: Point,
    b: Point,
) -> Option<BoundaryHit> {
    const T_MIN: f64 = 1e-12;
    let e = [b[0] - a[0], b[1] - a[1]];
    // (t, spot) of every crossing
    let mut hits: Vec<(f64, MouthSpot)> = Vec::new();
    let polygon = |poly: &[Point],
                   hits: &mut Vec<(f64, MouthSpot)>,
                   make: &dyn Fn(usize, f64) -> MouthSpot| {
        let n = poly.len();
        for i in 0..n {
            let (c, d) = (poly[i], poly[(i + 1) % n]);
            let f = [d[0] - c[0], d[1] - c[1]];
            let denom = cross_vec(e, f);
            if denom == 0.0 {
                continue; // parallel: a touch along the edge is reported by validate
            }
            let ca = [c[0] - a[0], c[1] - a[1]];
            let (t, u) = (cross_vec(ca, f) / denom, cross_vec(ca, e) / denom);
            if (0.0..=1.0).contains(&u) {
                hits.push((t, make(i, u)));
            }
        }
    };
    if outer_arcs(arcs) {
        let mut on_edge = Vec::new();
        for (edge, e) in Loop::new(outer, arcs, None).edges.iter().enumerate() {
            on_edge.clear();
            e.segment_crossings(a, b, &mut on_edge);
            hits.extend(
                on_edge
                    .iter()
                    .map(|&(t, u)| (t, MouthSpot::Outer { edge, t: u })),
            );
        }
    } else {
        polygon(outer, &mut hits, &|edge, t| MouthSpot::Outer { edge, t });
    }
    for (h, hole) in holes.iter().enumerate() {
        match hole {
            Hole::Polygon { points } => polygon(points, &mut hits, &|edge, t| MouthSpot::Hole {
                hole: h,
                spot: HoleSpot::Edge { edge, t },
            }),
            Hole::Circle { center, radius } => {
                let ac = [a[0] - center[0], a[1] - center[1]];
                let (qa, qb, qc) = (
                    e[0] * e[0] + e[1] * e[1],
                    2.0 * (ac[0] * e[0] + ac[1] * e[1]),
                    ac[0] * ac[0] + ac[1] * ac[1] - radius * radius,
                );
                let disc = qb * qb - 4.0 * qa * qc;
                if qa > 0.0 && disc >= 0.0 {
                    let sq = disc.sqrt();
                    for t in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
                        let p = [a[0] + t * e[0], a[1] + t * e[1]];
                        let angle = (p[1] - center[1]).atan2(p[0] - center[0]);
                        hits.push((
                            t,
                            MouthSpot::Hole {
                                hole: h,
                                spot: HoleSpot::Angle(angle),
                            },
                        ));
                    }
                }
            }
        }
    }
    let best = hits
        .into_iter()
        .filter(|(t, _)| *t > T_MIN && *t <= 1.0)
        .min_by(|x, y| x.0.total_cmp(&y.0));
    best.map(|(t, spot)| BoundaryHit {
        t,
        point: [a[0] + t * e[0], a[1] + t * e[1]],
        spot,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::testing::{check, crack, SQUARE};

    #[test]
    fn first_boundary_hit_finds_the_nearest_crossing() {
        let holes = [
            Hole::Circle {
                center: [0.5, 0.5],
                radius: 0.1,
            },
            Hole::Polygon {
                points: vec![[0.7, 0.1], [0.9, 0.1], [0.9, 0.3], [0.7, 0.3]],
            },
        ];
        // from inside to beyond the right edge: hits edge 1 at x = 1, t = 0.8 / 1.0
        let h = first_boundary_hit(&SQUARE, &[], &holes, [0.2, 0.9], [1.2, 0.9]).unwrap();
        assert!(
            (h.t - 0.8).abs() < 1e-12 && (h.point[0] - 1.0).abs() < 1e-12,
            "{h:?}"
        );
        assert!(matches!(h.spot, MouthSpot::Outer { edge: 1, t } if (t - 0.9).abs() < 1e-12));
        // towards the circle: the near root, at x = 0.4 (angle 180 deg)
        let h = first_boundary_hit(&SQUARE, &[], &holes, [0.1, 0.5], [0.9, 0.5]).unwrap();
        assert!((h.point[0] - 0.4).abs() < 1e-12, "{h:?}");
        match h.spot {
            MouthSpot::Hole {
                hole: 0,
                spot: HoleSpot::Angle(a),
            } => {
                assert!((a.abs() - std::f64::consts::PI).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        // into the square hole through its left edge (edge 3, from (0.7, 0.3) to (0.7, 0.1))
        let h = first_boundary_hit(&SQUARE, &[], &holes, [0.6, 0.2], [0.8, 0.2]).unwrap();
        assert!(matches!(
            h.spot,
            MouthSpot::Hole {
                hole: 1,
                spot: HoleSpot::Edge { edge: 3, .. }
            }
        ));
        // a hit is a valid mouth: the crack ending there passes validation
        let c = crack(
            &[
                [0.0, 0.9],
                [0.2, 0.9],
                h_point(&SQUARE, [0.2, 0.9], [1.2, 0.9]),
            ],
            CrackEnd::Mouth,
            CrackEnd::Mouth,
        );
        check(&[c], &[]).unwrap();
        // staying inside, and starting on the boundary going inwards: no hit
        assert_eq!(
            first_boundary_hit(&SQUARE, &[], &holes, [0.1, 0.9], [0.3, 0.9]),
            None
        );
        assert_eq!(
            first_boundary_hit(&SQUARE, &[], &[], [0.0, 0.5], [0.3, 0.5]),
            None
        );
    }

    fn h_point(outer: &[Point], a: Point, b: Point) -> Point {
        first_boundary_hit(outer, &[], &[], a, b).unwrap().point
    }

    #[test]
    fn spot_point_is_the_nearest_boundary_point() {
        let outer = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let holes = [Hole::Circle {
            center: [0.5, 0.5],
            radius: 0.1,
        }];
        let (spot, d) = locate_mouth(&outer, &[], &holes, [0.98, 0.3]);
        let q = spot_point(&outer, &[], &holes, spot);
        assert!(
            (d - 0.02).abs() < 1e-12 && (q[0] - 1.0).abs() < 1e-12 && (q[1] - 0.3).abs() < 1e-12,
            "{q:?}"
        );
        let (spot, d) = locate_mouth(&outer, &[], &holes, [0.5, 0.65]);
        let q = spot_point(&outer, &[], &holes, spot);
        assert!(
            (d - 0.05).abs() < 1e-12 && (q[0] - 0.5).abs() < 1e-12 && (q[1] - 0.6).abs() < 1e-12,
            "{q:?}"
        );
    }

    #[test]
    fn outer_loop_marks_come_in_order_and_only_on_the_outer_polygon() {
        let holes = [Hole::Circle {
            center: [0.5, 0.5],
            radius: 0.1,
        }];
        // crack 0: mouth on edge 3 at mid-height; crack 1: mouth on the hole (not a mark),
        // and a "mouth" end 0.2 off every boundary (not a mark either)
        let cracks = [
            crack(&[[0.0, 0.5], [0.2, 0.5]], CrackEnd::Mouth, CrackEnd::Tip),
            crack(&[[0.6, 0.5], [0.8, 0.5]], CrackEnd::Mouth, CrackEnd::Mouth),
        ];
        let mut b = BTreeMap::new();
        b.insert("load".to_string(), BoundaryPiece::Point([0.5, 1.0]));
        // the same edge part on edge 0 and on an edge that does not exist
        for (name, edge) in [("pad", 0), ("gone", 9)] {
            let (from, to) = ([0.6, 0.0], [0.2, 0.0]);
            b.insert(name.to_string(), BoundaryPiece::EdgePart { edge, from, to });
        }
        let m = outer_loop_marks(&SQUARE, &[], &holes, &cracks, &b, 1e-7);
        let kinds: Vec<String> = m.iter().map(|m| m.kind.to_string()).collect();
        assert_eq!(
            kinds,
            [
                "mouth of crack 0 (start)",
                "point piece `load`",
                "`from` of edge part `pad`",
                "`to` of edge part `pad`"
            ]
        );
        assert_eq!((m[0].edge, m[0].t, m[0].at), (3, 0.5, [0.0, 0.5]));
        assert_eq!((m[1].edge, m[1].t), (2, 0.5));
        assert!((m[2].edge, m[3].edge) == (0, 0) && (m[2].t - 0.6).abs() < 1e-15);
        assert!((m[3].t - 0.2).abs() < 1e-15 && m[3].at == [0.2, 0.0]);
    }
}
