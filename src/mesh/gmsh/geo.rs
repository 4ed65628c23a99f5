//! The `.geo` writer.
//!
//! [`write_geo`] turns a scene (a [`Case`] and the current [`Geometry`]) into a
//! self-contained gmsh script for the built-in kernel: `gmsh mesh.geo -parse_and_exit`
//! (or plain `gmsh mesh.geo` in the GUI) meshes it and saves `msh_name` beside it as MSH 2.2
//! ASCII. What it does, and why (measured facts in `docs/gmsh.md`):
//!
//! - the outer loop is the polygon with extra vertices where a crack mouth, a point piece or
//!   an edge_part end lies on an edge (a mouth that only lies on a line is left unconnected
//!   by gmsh); holes are polygon loops or circles made of arcs (< 180 deg each, split at
//!   mouths); one `Plane Surface` with the holes;
//! - every crack segment is one straight `Line`, embedded with `Line{..} In Surface{1}`; a
//!   mouth is the loop vertex itself, and a mouth on another crack (a T junction, after
//!   merging) is that crack's Point there, so the lines of both share it;
//! - sizes come only from fields: a Distance field on the tips and a Threshold
//!   (size_tip -> size_far between DistMin = [`tip_plateau`] and tip_radius:
//!   a plateau of h_tip around the tip that holds the direction criterion's sampling rings. Measured edges at the tip (all edges of the tip's
//!   triangles): beam h_tip 0.7 mm: 0.55-0.77 mm, gelatin 0.05 mm: 0.048-0.049 mm, the
//!   20-segment kinked crack 0.4 mm: 0.35-0.40 mm; with DistMin = 2 h_tip the spread was
//!   wider (0.57-0.83, 0.040-0.050, 0.34-0.49)),
//!   a Distance field on the crack curves and a Threshold
//!   (size_crack -> size_far between min(h_crack, crack_radius / 2) and crack_radius), their
//!   `Min` as background field. The crack Distance field samples each curve at
//!   NumPointsPerCurve = ceil(2 L_max / h_tip) + 2 points (L_max the longest crack segment):
//!   with gmsh's default 20, long segments got edges 50% larger than asked;
//! - one thread, fixed random seed, no automatic coherence: byte-identical meshes.
//!
//! # Physical groups (the contract with [`crate::mesh::msh`] and the splitter)
//! Tags are given explicitly, numbered 1, 2, ... in this order:
//!
//! | name | kind | what |
//! |---|---|---|
//! | `body` | Surface | the whole body |
//! | `crack_<i>` | Curve | the segments of crack i, in polyline order |
//! | `tip_<i>_start`, `tip_<i>_end` | Point | an end of crack i that is `tip` or `arrested` |
//! | `mouth_<i>_start`, `mouth_<i>_end` | Point | an end of crack i that is a mouth |
//! | `<name>` | Curve or Point | each boundary piece, in name order (edge, edge_part, hole: Curve; point: Point) |
//!
//! For crack i the order is `crack_i`, then its start end, then its end end.
//!
//! # How the script is made
//! [`write_geo`] builds a `GeoModel` in named steps, then emits it in one pass:
//!
//! ```text
//!   checked_texts     case name, boundary names, Save target -> GeoText (refused: an error)
//!   validate          crate::geometry::validate
//!   mouth_spots       where each crack mouth lies (an outer edge or a hole)
//!   outer_loop        the outer polygon split at the mouths, point pieces, edge_part ends
//!   hole_loops        each hole: a polygon split at its mouths, or a circle in arcs
//!   crack_lines       the crack points (a mouth is its loop vertex), one Line per segment
//!   physical_groups   body, crack_<i>, its ends, the boundary pieces (tags 1, 2, ...)
//!   size_fields       Distance + Threshold on the tips and on the crack, their Min
//!   GeoModel::emit    the text, section by section
//! ```
//!
//! Only `emit` writes text. Every text in it that is not a number or a fixed word of ours
//! is a [`GeoText`]: the case name, the boundary names and the Save target are checked
//! first, and every point and curve comment (which quote boundary names) is checked as it
//! is written (see [`super::text`]).

use std::collections::BTreeMap;
use std::path::Path;

use super::GeoText;
use crate::case::{dist, BoundaryPiece, Case, Crack, CrackEnd, Geometry, Hole, Point};
use crate::error::{Error, Result};
use crate::geometry::{
    self, locate_mouth, outer_loop_marks, ArcGeom, Edge, HoleSpot, Loop, LoopMarkKind, MouthSpot,
    Tolerances,
};

mod model;
mod tool_zone;

use model::{
    CrackField, CurveDef, GeoModel, GroupKind, GroupName, Options, PhysicalGroup, PieceNote,
    Shapes, SizeFields, Threshold, TipField,
};

/// Which end of a crack: (name in physical groups, is it the start).
const ENDS: [(&str, bool); 2] = [("start", true), ("end", false)];

/// Radius of the region of uniform size h_tip around a tip \[m\]: at least 4 h_tip, and
/// 1.2 x the outermost sampling ring, so that the rings of the direction criterion lie in
/// elements of the tip size (the ring angles lose accuracy as r / h_local falls: measured
/// in tests/direction_williams_field.rs); at most half of tip_radius.
pub fn tip_plateau(case: &Case) -> f64 {
    let ms = &case.mesh;
    let outer_ring = case
        .propagation
        .ring_radii
        .iter()
        .copied()
        .fold(case.propagation.trigger_radius, f64::max);
    (4.0 * ms.size_tip)
        .max(1.2 * outer_ring)
        .min(0.5 * ms.tip_radius)
}

/// Write the `.geo` text for `geometry` with the mesh settings and boundary pieces of
/// `case`; the script ends with `Mesh 2; Save "<msh_name>";` (a relative name resolves
/// against the `.geo`'s folder). Runs [`geometry::validate`] first. See the module doc for
/// the physical-group contract and the steps.
pub fn write_geo(case: &Case, geometry: &Geometry, msh_name: &str) -> Result<String> {
    let texts = checked_texts(case, msh_name)?;
    geometry::validate(case, geometry)?;
    let g = geometry;
    let tol = Tolerances::for_body(&g.outer, case.mesh.size_tip).on_boundary;
    let mut shapes = Shapes::default();
    let mouth_at = mouth_spots(g, tol);
    let outer = outer_loop(&mut shapes, case, g, tol);
    let holes = hole_loops(&mut shapes, g, &mouth_at, tol);
    // a mouth lies on the outer polygon or on one hole, never on both
    let mouth_tag: BTreeMap<(usize, usize), usize> = outer
        .mouth_tags
        .iter()
        .chain(&holes.mouth_tags)
        .copied()
        .collect();
    let cracks = crack_lines(&mut shapes, g, &mouth_tag, tol)?;
    let groups = physical_groups(case, g, &texts.names, &outer, &holes, &cracks, tol);
    let mut sizes = size_fields(case, g, &cracks);
    sizes.surface = surface_field(case, g, &holes.curves);
    let model = GeoModel {
        case_name: texts.case_name,
        msh_name: texts.msh_name,
        options: Options {
            algorithm: case.mesh.algorithm,
            smoothing: case.mesh.smoothing_for(case.solver.method),
            size_far: case.mesh.size_far,
        },
        shapes,
        outer_loop: outer.edges.iter().flatten().map(|e| e.tag).collect(),
        hole_loops: holes.curves,
        embedded: cracks.lines.iter().flatten().copied().collect(),
        groups,
        sizes,
    };
    model.emit()
}

/// [`write_geo`] into the file `geo_path` (its folder must exist).
pub fn write_geo_file(
    case: &Case,
    geometry: &Geometry,
    geo_path: &Path,
    msh_name: &str,
) -> Result<()> {
    let text = write_geo(case, geometry, msh_name)?;
    std::fs::write(geo_path, text).map_err(|e| Error::io(geo_path, "cannot write .geo file", e))
}

// =========================================================================================
// The steps
// =========================================================================================

/// The outside texts of a script, checked.
struct Texts<'c> {
    msh_name: GeoText,
    case_name: GeoText,
    /// Every boundary name: they go into the physical groups and comments.
    names: BTreeMap<&'c str, GeoText>,
}

/// Check the Save target (not empty), the case name and every boundary name as
/// [`GeoText`]. Reads `case.name`, the keys of `case.boundaries` and `msh_name`.
fn checked_texts<'c>(case: &'c Case, msh_name: &str) -> Result<Texts<'c>> {
    if msh_name.is_empty() {
        return Err(Error::Usage(
            "the mesh file name for the .geo Save command is empty".into(),
        ));
    }
    let msh_name = GeoText::new(msh_name, "the mesh file name of the .geo Save command")?;
    let case_name = GeoText::new(&case.name, "the case name (`name`)")?;
    let names = case
        .boundaries
        .keys()
        .map(|n| {
            Ok((
                n.as_str(),
                GeoText::new(n, "a boundary name (`boundaries`)")?,
            ))
        })
        .collect::<Result<_>>()?;
    Ok(Texts {
        msh_name,
        case_name,
        names,
    })
}

/// Where each crack mouth lies: per crack, the boundary spot of its start and of its end if
/// that end is a mouth on the boundary (`None` for a mouth on another crack: a T junction,
/// [`geometry::junction`] within `tol` \[m\]). Reads the cracks and the boundary of `g`.
fn mouth_spots(g: &Geometry, tol: f64) -> Vec<[Option<MouthSpot>; 2]> {
    (0..g.cracks.len())
        .map(|c| {
            let cr = &g.cracks[c];
            let spot = |k: usize, e: CrackEnd, p: Point| {
                let on_crack = geometry::junction(&g.cracks, c, k, tol).is_some();
                (e == CrackEnd::Mouth && !on_crack)
                    .then(|| locate_mouth(&g.outer, &g.arcs, &g.holes, p).0)
            };
            [
                spot(0, cr.start, cr.points[0]),
                spot(1, cr.end, cr.points[cr.points.len() - 1]),
            ]
        })
        .collect()
}

/// The point of end `k` (0 start, 1 end) of a crack.
fn end_point(cr: &Crack, k: usize) -> Point {
    if k == 0 {
        cr.points[0]
    } else {
        cr.points[cr.points.len() - 1]
    }
}

/// A curve of a split polygon edge: its tag and the parameter range \[t0, t1\] it covers on
/// the original edge.
#[derive(Debug, Clone, Copy)]
struct EdgeCurve {
    tag: usize,
    t0: f64,
    t1: f64,
}

/// A point to insert into a polygon edge: the edge, the parameter t along it, the point
/// itself (on the edge within the validation tolerance; used as given so that a load point
/// or a mouth keeps its exact coordinates) and a label for the comments.
struct Mark {
    edge: usize,
    t: f64,
    at: Point,
    label: String,
}

/// The mark of the mouth at end `k` of crack `c`, at parameter `t` of `edge`.
fn mouth_mark(g: &Geometry, c: usize, k: usize, edge: usize, t: f64) -> Mark {
    Mark {
        edge,
        t,
        at: end_point(&g.cracks[c], k),
        label: LoopMarkKind::Mouth { crack: c, end: k }.to_string(),
    }
}

/// The outer loop as made by [`outer_loop`].
struct OuterLoop<'c> {
    /// The points put into the polygon's edges: the mouths on it (crack by crack, start
    /// before end), then the point pieces and edge_part ends (by name; `from` before `to`).
    marks: Vec<Mark>,
    /// The marks of each point piece (one) and edge part (two), by name.
    mark_of_piece: BTreeMap<&'c str, Vec<usize>>,
    /// The point tag of each mark.
    mark_tag: Vec<usize>,
    /// Per polygon edge, its curves in order.
    edges: Vec<Vec<EdgeCurve>>,
    /// ((crack, end), point tag) of every mouth on the outer polygon.
    mouth_tags: Vec<((usize, usize), usize)>,
}

/// The outer polygon split at the vertices of [`outer_loop_marks`] (the mouths on it, the
/// point pieces, the edge_part ends). Reads the outer polygon, the cracks and the boundary
/// pieces; writes the polygon's points and lines into `shapes`.
fn outer_loop<'c>(shapes: &mut Shapes, case: &'c Case, g: &Geometry, tol: f64) -> OuterLoop<'c> {
    let mut mark_of_mouth: Vec<((usize, usize), usize)> = Vec::new();
    let mut mark_of_piece: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    let loop_marks = outer_loop_marks(
        &g.outer,
        &g.arcs,
        &g.holes,
        &g.cracks,
        &case.boundaries,
        tol,
    );
    let mut marks: Vec<Mark> = Vec::with_capacity(loop_marks.len());
    for (i, m) in loop_marks.iter().enumerate() {
        match m.kind {
            LoopMarkKind::Mouth { crack, end } => mark_of_mouth.push(((crack, end), i)),
            LoopMarkKind::PointPiece(name) | LoopMarkKind::EdgePartEnd { name, .. } => {
                mark_of_piece.entry(name).or_default().push(i)
            }
        }
        marks.push(Mark {
            edge: m.edge,
            t: m.t,
            at: m.at,
            label: m.kind.to_string(),
        });
    }
    let arcs: Vec<Option<ArcGeom>> = Loop::outer(g)
        .edges
        .iter()
        .map(|e| match e {
            Edge::Arc(a) => Some(*a),
            Edge::Line(..) => None,
        })
        .collect();
    let (mark_tag, edges) = split_polygon(shapes, &g.outer, &arcs, "outer", &marks, tol);
    let mouth_tags = mark_of_mouth
        .iter()
        .map(|&(ck, m)| (ck, mark_tag[m]))
        .collect();
    OuterLoop {
        marks,
        mark_of_piece,
        mark_tag,
        edges,
        mouth_tags,
    }
}

/// The holes as made by [`hole_loops`].
struct HoleLoops {
    /// The curves of each hole, in loop order.
    curves: Vec<Vec<usize>>,
    /// ((crack, end), point tag) of every mouth on a hole.
    mouth_tags: Vec<((usize, usize), usize)>,
}

/// Each hole: a polygon split at the mouths on it, or a circle in arcs split at them.
/// Reads the holes, the cracks and `mouth_at`; writes the holes' points and curves into
/// `shapes`.
fn hole_loops(
    shapes: &mut Shapes,
    g: &Geometry,
    mouth_at: &[[Option<MouthSpot>; 2]],
    tol: f64,
) -> HoleLoops {
    let mut curves: Vec<Vec<usize>> = Vec::new();
    let mut mouth_tags = Vec::new();
    for (h, hole) in g.holes.iter().enumerate() {
        let mouths: Vec<((usize, usize), HoleSpot)> = mouth_at
            .iter()
            .enumerate()
            .flat_map(|(c, ends)| {
                ends.iter().enumerate().filter_map(move |(k, s)| match s {
                    Some(MouthSpot::Hole { hole, spot }) if *hole == h => Some(((c, k), *spot)),
                    _ => None,
                })
            })
            .collect();
        let tags = match hole {
            Hole::Polygon { points } => {
                let hm: Vec<Mark> = mouths
                    .iter()
                    .map(|((c, k), s)| {
                        let (edge, t) = match s {
                            HoleSpot::Edge { edge, t } => (*edge, *t),
                            HoleSpot::Angle(_) => (0, 0.0),
                        };
                        mouth_mark(g, *c, *k, edge, t)
                    })
                    .collect();
                let (tags, edges) =
                    split_polygon(shapes, points, &[], &format!("hole {h}"), &hm, tol);
                curves.push(edges.iter().flatten().map(|e| e.tag).collect());
                tags
            }
            Hole::Circle { center, radius } => {
                let hm: Vec<(f64, String)> = mouths
                    .iter()
                    .map(|((c, k), s)| {
                        let a = match s {
                            HoleSpot::Angle(a) => *a,
                            HoleSpot::Edge { .. } => 0.0,
                        };
                        let kind = LoopMarkKind::Mouth { crack: *c, end: *k };
                        (a, format!("{kind} on hole {h}"))
                    })
                    .collect();
                let (tags, arcs) = split_circle(shapes, h, *center, *radius, &hm, tol);
                curves.push(arcs);
                tags
            }
        };
        mouth_tags.extend(mouths.iter().zip(tags).map(|((ck, _), tag)| (*ck, tag)));
    }
    HoleLoops { curves, mouth_tags }
}

/// Split the closed polygon `poly` at the marks and add its points and lines; an edge with
/// an arc in `arcs` (one entry per edge, or none) is written as circle arcs instead
/// ([`arc_edge`], split at the marks on it as a straight edge is). Returns the point tag of each mark
/// (marks closer than `tol` to a vertex or to each other share a point) and, per edge, its
/// curves in order.
fn split_polygon(
    b: &mut Shapes,
    poly: &[Point],
    arcs: &[Option<ArcGeom>],
    what: &str,
    marks: &[Mark],
    tol: f64,
) -> (Vec<usize>, Vec<Vec<EdgeCurve>>) {
    let n = poly.len();
    let first = b.points.len() + 1;
    for (i, p) in poly.iter().enumerate() {
        b.point(*p, format!("{what} vertex {i}"));
    }
    let vtag = |i: usize| first + (i % n);
    let mut mark_tag = vec![0; marks.len()];
    let mut edges = Vec::with_capacity(n);
    for i in 0..n {
        let arc = arcs.get(i).copied().flatten();
        let len = match &arc {
            Some(arc) => arc.length(),
            None => dist(poly[i], poly[(i + 1) % n]),
        };
        let mut on: Vec<usize> = (0..marks.len()).filter(|&k| marks[k].edge == i).collect();
        on.sort_by(|&x, &y| marks[x].t.total_cmp(&marks[y].t));
        // the edge's vertices: its ends and the marks clearly inside it (t, tag)
        let mut stops = vec![(0.0, vtag(i))];
        for k in on {
            let (t, (prev_t, prev_tag)) = (marks[k].t, stops[stops.len() - 1]);
            if (t - prev_t) * len <= tol {
                mark_tag[k] = prev_tag;
            } else if (1.0 - t) * len <= tol {
                mark_tag[k] = vtag(i + 1);
            } else {
                // on an arc the vertex is the arc's point (the mark is within the
                // validation tolerance of it), so that gmsh's circle pieces have one radius
                let at = arc.map_or(marks[k].at, |arc| arc.at(t));
                let tag = b.point(at, format!("{} on {what} edge {i}", marks[k].label));
                mark_tag[k] = tag;
                stops.push((t, tag));
            }
        }
        stops.push((1.0, vtag(i + 1)));
        let curves = match &arc {
            Some(arc) => arc_edge(b, arc, &stops, &format!("{what} edge {i}")),
            None => stops
                .windows(2)
                .map(|w| {
                    let ((t0, from), (t1, to)) = (w[0], w[1]);
                    let last = if t1 == 1.0 {
                        "1".to_string()
                    } else {
                        format!("{t1:.6}")
                    };
                    let tag = b.curve(
                        CurveDef::Line(from, to),
                        format!("{what} edge {i}, t {t0:.6} .. {last}"),
                    );
                    EdgeCurve { tag, t0, t1 }
                })
                .collect(),
        };
        edges.push(curves);
    }
    (mark_tag, edges)
}

/// The curves of an arc edge through its `stops` (parameter, point tag; the edge's ends
/// first and last, the marks on it between): its centre point, and between two stops
/// `Circle` pieces of at most 90 degrees (gmsh wants each below 180) through points on the
/// arc. Reads the arc; writes the points and curves into `b`.
fn arc_edge(b: &mut Shapes, arc: &ArcGeom, stops: &[(f64, usize)], what: &str) -> Vec<EdgeCurve> {
    let c_tag = b.point(arc.center, format!("centre of {what} (arc)"));
    let mut curves = Vec::new();
    for w in stops.windows(2) {
        let ((s0, from), (s1, to)) = (w[0], w[1]);
        let pieces = (arc.sweep.abs() * (s1 - s0) / std::f64::consts::FRAC_PI_2)
            .ceil()
            .max(1.0) as usize;
        let mut prev = from;
        for k in 1..=pieces {
            let t0 = s0 + (s1 - s0) * (k - 1) as f64 / pieces as f64;
            let t1 = s0 + (s1 - s0) * k as f64 / pieces as f64;
            let next = if k == pieces {
                to
            } else {
                b.point(arc.at(t1), format!("{what} arc point at t {t1:.6}"))
            };
            let tag = b.curve(
                CurveDef::Arc(prev, c_tag, next),
                format!("{what} (arc), t {t0:.6} .. {t1:.6}"),
            );
            prev = next;
            curves.push(EdgeCurve { tag, t0, t1 });
        }
    }
    curves
}

/// Add a circle hole split at the mouth angles; returns the point tag of each mouth and the
/// arc tags.
fn split_circle(
    b: &mut Shapes,
    h: usize,
    center: Point,
    radius: f64,
    mouths: &[(f64, String)],
    tol: f64,
) -> (Vec<usize>, Vec<usize>) {
    use std::f64::consts::{FRAC_PI_2, PI};
    let c_tag = b.point(center, format!("centre of hole {h} (circle)"));
    // (angle, label, is_mouth_index)
    let mut angles: Vec<(f64, String, Option<usize>)> = mouths
        .iter()
        .enumerate()
        .map(|(k, (a, l))| (*a, l.clone(), Some(k)))
        .collect();
    // four default vertices keep every arc below 180 deg; drop those near a mouth
    // (within 0.3 rad, so the arcs stay below 90 + 2 x 17 deg)
    for a in [0.0, FRAC_PI_2, PI, -FRAC_PI_2] {
        let near = mouths.iter().any(|(m, _)| {
            let d = (m - a).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d) < 0.3
        });
        if !near {
            angles.push((a, format!("hole {h} point"), None));
        }
    }
    angles.sort_by(|x, y| {
        x.0.rem_euclid(2.0 * PI)
            .total_cmp(&y.0.rem_euclid(2.0 * PI))
    });
    let mut mouth_tag = vec![0; mouths.len()];
    let mut tags: Vec<usize> = Vec::new();
    let mut prev: Option<f64> = None;
    for (a, label, m) in &angles {
        let merged = prev.is_some_and(|p| (a.rem_euclid(2.0 * PI) - p) * radius <= tol);
        if !merged {
            let p = [center[0] + radius * a.cos(), center[1] + radius * a.sin()];
            tags.push(b.point(p, label.clone()));
            prev = Some(a.rem_euclid(2.0 * PI));
        }
        if let Some(k) = m {
            mouth_tag[*k] = *tags.last().unwrap_or(&0);
        }
    }
    // a mouth just below 2 pi that coincides with the first point
    if tags.len() > 1 {
        let first = angles[0].0.rem_euclid(2.0 * PI);
        if let Some(p) = prev {
            if (first + 2.0 * PI - p) * radius <= tol {
                let last = tags.pop().unwrap_or(0);
                for t in mouth_tag.iter_mut().filter(|t| **t == last) {
                    *t = tags[0];
                }
            }
        }
    }
    let n = tags.len();
    let arcs = (0..n)
        .map(|k| {
            b.curve(
                CurveDef::Arc(tags[k], c_tag, tags[(k + 1) % n]),
                format!("hole {h} arc {k}"),
            )
        })
        .collect();
    (mouth_tag, arcs)
}

/// The cracks as made by [`crack_lines`].
struct CrackLines {
    /// Per crack, the Line of each segment in polyline order.
    lines: Vec<Vec<usize>>,
    /// Per crack, the point tags of its first and last points.
    end_tags: Vec<[usize; 2]>,
}

/// The crack points (a mouth is the loop vertex made for it, found in `mouth_tag`; a mouth
/// on another crack is that crack's point there, [`geometry::junction`] within `tol` \[m\],
/// so that the two cracks share one gmsh Point: a T junction) and one Line per segment.
/// Reads the cracks; writes their points and lines into `shapes`. An error if a mouth has
/// no vertex.
fn crack_lines(
    shapes: &mut Shapes,
    g: &Geometry,
    mouth_tag: &BTreeMap<(usize, usize), usize>,
    tol: f64,
) -> Result<CrackLines> {
    // every point but the mouths on other cracks first, then those (the other crack's tag)
    let mut tags: Vec<Vec<Option<usize>>> = Vec::with_capacity(g.cracks.len());
    let mut junctions: Vec<(usize, usize, usize, usize)> = Vec::new(); // (c, j, crack, vertex)
    for (c, cr) in g.cracks.iter().enumerate() {
        let m = cr.points.len();
        let mut row = Vec::with_capacity(m);
        for (j, p) in cr.points.iter().enumerate() {
            let end = if j == 0 {
                Some((0, cr.start))
            } else if j == m - 1 {
                Some((1, cr.end))
            } else {
                None
            };
            let tag = match end {
                Some((k, CrackEnd::Mouth)) => match mouth_tag.get(&(c, k)) {
                    Some(t) => Some(*t),
                    None => match geometry::junction(&g.cracks, c, k, tol) {
                        Some((other, v)) => {
                            junctions.push((c, j, other, v));
                            None
                        }
                        None => {
                            return Err(Error::Geometry(format!(
                                "crack {c} {} is a mouth at {} but no boundary vertex was made \
                                 for it",
                                ENDS[k].0,
                                geometry::fmt_pt(*p)
                            )))
                        }
                    },
                },
                Some((k, e)) => {
                    let kind = if e == CrackEnd::Tip {
                        "tip"
                    } else {
                        "arrested tip"
                    };
                    Some(shapes.point(*p, format!("crack {c} point {j}: {} ({kind})", ENDS[k].0)))
                }
                None => Some(shapes.point(*p, format!("crack {c} point {j}"))),
            };
            row.push(tag);
        }
        tags.push(row);
    }
    for (c, j, other, v) in junctions {
        tags[c][j] = tags[other][v];
    }
    let mut lines_of: Vec<Vec<usize>> = Vec::new();
    let mut end_tags: Vec<[usize; 2]> = Vec::new();
    for (c, cr) in g.cracks.iter().enumerate() {
        let m = cr.points.len();
        let t: Vec<usize> = tags[c].iter().map(|t| t.unwrap_or(0)).collect();
        if t.contains(&0) {
            return Err(Error::Geometry(format!(
                "crack {c} ends on a crack that itself ends there: not a T junction"
            )));
        }
        let lines: Vec<usize> = (0..m - 1)
            .map(|s| {
                let kind = if cr.cohesive[s] { "cohesive" } else { "free" };
                shapes.curve(
                    CurveDef::Line(t[s], t[s + 1]),
                    format!("crack {c} segment {s} ({kind})"),
                )
            })
            .collect();
        lines_of.push(lines);
        end_tags.push([t[0], t[m - 1]]);
    }
    Ok(CrackLines {
        lines: lines_of,
        end_tags,
    })
}

/// The physical groups in the order of the contract (module doc): `body`, then per crack
/// `crack_<i>` and its two ends, then the boundary pieces by name. Reads the cracks, the
/// boundary pieces with their checked `names`, and the tags made by the earlier steps.
fn physical_groups<'c>(
    case: &Case,
    g: &Geometry,
    names: &'c BTreeMap<&str, GeoText>,
    outer: &OuterLoop,
    holes: &HoleLoops,
    cracks: &CrackLines,
    tol: f64,
) -> Vec<PhysicalGroup<'c>> {
    let n = g.outer.len();
    let group = |kind, name, tags, note| PhysicalGroup {
        kind,
        name,
        tags,
        note,
    };
    let mut groups = vec![group(GroupKind::Surface, GroupName::Body, vec![1], None)];
    for (c, cr) in g.cracks.iter().enumerate() {
        groups.push(group(
            GroupKind::Curve,
            GroupName::Crack(c),
            cracks.lines[c].clone(),
            None,
        ));
        for (k, e) in [cr.start, cr.end].into_iter().enumerate() {
            let mouth = e == CrackEnd::Mouth;
            let name = GroupName::End {
                mouth,
                crack: c,
                end: k,
            };
            groups.push(group(
                GroupKind::Point,
                name,
                vec![cracks.end_tags[c][k]],
                None,
            ));
        }
    }
    for (raw_name, piece) in &case.boundaries {
        let name = GroupName::Piece(&names[raw_name.as_str()]);
        groups.push(match piece {
            BoundaryPiece::Edge(e) => {
                let tags = outer.edges[*e].iter().map(|c| c.tag).collect();
                group(GroupKind::Curve, name, tags, Some(PieceNote::OuterEdge(*e)))
            }
            BoundaryPiece::EdgePart { edge, .. } => {
                let ms_ = &outer.mark_of_piece[raw_name.as_str()];
                let (t_a, t_b) = (outer.marks[ms_[0]].t, outer.marks[ms_[1]].t);
                let (lo, hi) = (t_a.min(t_b), t_a.max(t_b));
                let eps = tol / dist(g.outer[*edge], g.outer[(edge + 1) % n]);
                let tags = outer.edges[*edge]
                    .iter()
                    .filter(|c| c.t0 >= lo - eps && c.t1 <= hi + eps)
                    .map(|c| c.tag)
                    .collect();
                let note = Some(PieceNote::PartOfOuterEdge(*edge));
                group(GroupKind::Curve, name, tags, note)
            }
            BoundaryPiece::Hole(h) => {
                let tags = holes.curves[*h].clone();
                group(GroupKind::Curve, name, tags, Some(PieceNote::Hole(*h)))
            }
            BoundaryPiece::Point(_) => {
                let m = outer.mark_of_piece[raw_name.as_str()][0];
                group(GroupKind::Point, name, vec![outer.mark_tag[m]], None)
            }
        });
    }
    groups
}

/// The size fields: on the distance to the tips (when the scene has one), to the crack
/// curves and to each tool's path (`tool_zone`). Reads the mesh settings of `case`, the cracks and the tags of `cracks`.
fn size_fields(case: &Case, g: &Geometry, cracks: &CrackLines) -> SizeFields {
    let ms = &case.mesh;
    let mut tip_tags = Vec::new();
    for (c, cr) in g.cracks.iter().enumerate() {
        for (k, e) in [cr.start, cr.end].into_iter().enumerate() {
            if e != CrackEnd::Mouth {
                tip_tags.push(cracks.end_tags[c][k]);
            }
        }
    }
    let tip = (!tip_tags.is_empty()).then(|| TipField {
        points: tip_tags,
        threshold: Threshold {
            sizes: [ms.size_tip, ms.size_far],
            dists: [tip_plateau(case), ms.tip_radius],
        },
    });
    let l_max = g
        .cracks
        .iter()
        .flat_map(|cr| cr.points.windows(2).map(|p| dist(p[0], p[1])))
        .fold(0.0, f64::max);
    let h_fine = ms.size_tip.min(ms.size_crack);
    let n_per_curve = ((2.0 * l_max / h_fine).ceil() as usize + 2).clamp(20, 1_000_000);
    let crack = CrackField {
        curves: cracks.lines.iter().flatten().copied().collect(),
        n_per_curve,
        l_max,
        threshold: Threshold {
            sizes: [ms.size_crack, ms.size_far],
            dists: [ms.size_crack.min(0.5 * ms.crack_radius), ms.crack_radius],
        },
    };
    SizeFields {
        tip,
        crack,
        tools: tool_zone::tool_fields(case),
        surface: None,
    }
}

/// The size field on the holes' curves `hole_curves` (tags) when initiation refines them
/// (`initiation.surface_size`): where a new crack may start, the surface stress peak must
/// span several elements. Each curve (a circle is written in arcs of at most 90 deg; a
/// polygon hole in its edges) sampled at 2 L / h + 2 points, as the crack field.
fn surface_field(case: &Case, g: &Geometry, hole_curves: &[Vec<usize>]) -> Option<CrackField> {
    let init = case.initiation.as_ref()?;
    let h = init.surface_size?;
    let curves: Vec<usize> = hole_curves.iter().flatten().copied().collect();
    if curves.is_empty() {
        return None;
    }
    let l_max = g
        .holes
        .iter()
        .map(|hole| match hole {
            Hole::Circle { radius, .. } => 0.5 * std::f64::consts::PI * radius,
            Hole::Polygon { points } => (0..points.len())
                .map(|i| dist(points[i], points[(i + 1) % points.len()]))
                .fold(0.0, f64::max),
        })
        .fold(0.0, f64::max);
    Some(CrackField {
        curves,
        n_per_curve: ((2.0 * l_max / h).ceil() as usize + 2).clamp(20, 1_000_000),
        l_max,
        threshold: Threshold {
            sizes: [h, case.mesh.size_far],
            dists: [h.min(0.5 * init.surface_radius), init.surface_radius],
        },
    })
}

#[cfg(test)]
mod tests;
