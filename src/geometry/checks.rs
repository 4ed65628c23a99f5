//! The checks of the body and the crack polylines that run before every meshing
//! ([`validate`]).
//!
//! gmsh 4.8.4 meshes many invalid scenes without a word (rc = 0, no message): a
//! self-crossing crack, a tip lying on its own crack, a crack crossing a hole or the outer
//! boundary, segments of 1e-9 m (see `docs/gmsh.md`, "Silent failures").
//! A tip close to another line destroys the mesh quality (minimum angle 19.7 deg at
//! 0.01 mm, 2 deg at 1e-3 mm for h_tip = 0.05 mm). [`validate`] rejects all of these with an
//! [`Error::Geometry`] that names the crack, the segment and the line it meets.
//!
//! Tolerances ([`Tolerances`]), with L the diagonal of the outer polygon's bounding box
//! and h_tip the tip mesh size:
//!
//! ```text
//!   on_boundary  = 1e-7 L        a mouth / a point piece is "on" a line within this
//!   min_segment  = 1e-3 h_tip    shorter segments are "tiny"; closer lines "touch"
//!   tip_clearance = h_tip        a tip must be at least this far from any other line
//! ```
//!
//! Where a segment legitimately ends on a line (a mouth on the boundary, two consecutive
//! segments of one crack sharing a vertex), the distance test skips the part of the segment
//! within `r = min(h_tip, length / 2)` of the shared point:
//!
//! ```text
//!        boundary  ==========M===========          M: mouth, shared point
//!                             \  <- r ->|
//!                              \.........  only this part of the segment is tested
//! ```
//!
//! so a segment meeting the line at a grazing angle below about
//! asin(min_segment / r) = 0.06 deg is still reported.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::boundary::{locate_mouth, outer_loop_marks};
use super::curve::{ArcGeom, Edge, Loop};
use super::primitives::{
    bbox_diagonal, circle_segment_distance, fmt_pt, fmt_seg, point_in_polygon,
    point_segment_distance, segment_distance,
};
use super::topology::junction;
use crate::case::{dist, Arc, BoundaryPiece, Case, Crack, CrackEnd, Geometry, Hole, Point};
use crate::error::{Error, Result};

/// The tolerances of [`validate`] (see the module doc) \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// A point is on a line within this distance: 1e-7 x body size.
    pub on_boundary: f64,
    /// Segments shorter than this are tiny; lines closer than this touch: 1e-3 x size_tip.
    pub min_segment: f64,
    /// Minimum distance from a tip to any line not ending at it: size_tip.
    pub tip_clearance: f64,
}

impl Tolerances {
    /// Tolerances for a body of size `body_size` (bounding-box diagonal) meshed with
    /// `size_tip` at the tips \[m\].
    pub fn new(body_size: f64, size_tip: f64) -> Tolerances {
        Tolerances {
            on_boundary: 1e-7 * body_size,
            min_segment: 1e-3 * size_tip,
            tip_clearance: size_tip,
        }
    }

    /// Tolerances for the outer polygon `outer`.
    pub fn for_body(outer: &[Point], size_tip: f64) -> Tolerances {
        Tolerances::new(bbox_diagonal(outer), size_tip)
    }
}

/// The one rule for the names kept for the mesh's own physical groups: `body` and every name
/// starting with `crack_`, `tip_` or `mouth_`. The `.geo` writer names its groups `body`,
/// `crack_<i>`, `tip_<i>_start` / `_end` and `mouth_<i>_start` / `_end`, and the split mesh
/// adds `crack_<i>_minus` / `_plus`; the whole prefixes are kept so that no later group of
/// ours can meet a user's name. [`validate`] refuses a boundary piece with such a name, and
/// the splitter ([`crate::mesh::split`]) takes every physical group of another name for a
/// boundary piece.
pub fn reserved_name(name: &str) -> bool {
    name == "body"
        || name.starts_with("crack_")
        || name.starts_with("tip_")
        || name.starts_with("mouth_")
}

/// A line of the scene that a crack must keep clear of.
#[derive(Debug, Clone, Copy)]
enum Curve {
    Seg(Point, Point),
    Circle(Point, f64),
    /// An edge of the outer loop that is a circular arc (`geometry.arcs`).
    Arc(ArcGeom),
}

impl Curve {
    fn dist_point(&self, p: Point) -> f64 {
        match *self {
            Curve::Seg(a, b) => point_segment_distance(p, a, b),
            Curve::Circle(c, r) => (dist(p, c) - r).abs(),
            Curve::Arc(ref arc) => arc.distance(p),
        }
    }
    fn dist_seg(&self, a: Point, b: Point) -> f64 {
        match *self {
            Curve::Seg(c, d) => segment_distance(a, b, c, d),
            Curve::Circle(c, r) => circle_segment_distance(c, r, a, b),
            Curve::Arc(ref arc) => arc.segment_distance(a, b),
        }
    }
}

/// Distance from an arc to any curve \[m\] (0 where they meet).
fn arc_gap(arc: &ArcGeom, c: &Curve) -> f64 {
    match *c {
        Curve::Seg(p, q) => arc.segment_distance(p, q),
        Curve::Circle(o, r) => arc.arc_distance(&ArcGeom::circle(o, r)),
        Curve::Arc(ref other) => arc.arc_distance(other),
    }
}

/// Boundary lines with their names for messages; the outer edges that are `arcs` as arcs.
fn boundary_curves(outer: &[Point], arcs: &[Arc], holes: &[Hole]) -> Vec<(Curve, String)> {
    let mut v = Vec::new();
    let n = outer.len();
    let edges = Loop::new(outer, arcs, None).edges;
    for i in 0..n {
        let (a, b) = (outer[i], outer[(i + 1) % n]);
        v.push(match edges[i] {
            Edge::Arc(arc) => (
                Curve::Arc(arc),
                format!("outer edge {i} (an arc) {}", fmt_seg(a, b)),
            ),
            Edge::Line(..) => (
                Curve::Seg(a, b),
                format!("outer edge {i} {}", fmt_seg(a, b)),
            ),
        });
    }
    for (h, hole) in holes.iter().enumerate() {
        v.extend(hole_curves(h, hole));
    }
    v
}

/// The part of segment ab that starts `r = min(r_max, |ab| / 2)` after a.
fn trim_start(a: Point, b: Point, r_max: f64) -> (Point, Point) {
    let l = dist(a, b);
    if l == 0.0 {
        return (a, b);
    }
    let r = r_max.min(0.5 * l);
    (
        [a[0] + (b[0] - a[0]) * r / l, a[1] + (b[1] - a[1]) * r / l],
        b,
    )
}

/// The distance \[m\] from the segment cd to the part of the segment from `from` to
/// `toward` that starts `min(r, length / 2)` after `from` ([`trim_start`]): how two lines
/// that share the point `from` are tested without their contact there.
fn trimmed_gap(from: Point, toward: Point, r: f64, c: Point, d: Point) -> f64 {
    let (p, q) = trim_start(from, toward, r);
    segment_distance(p, q, c, d)
}

/// How two lines that are too close meet, for messages: consecutive ones fold back, others
/// cross or touch.
fn contact_verb(adjacent: bool) -> &'static str {
    if adjacent {
        "folds back onto"
    } else {
        "crosses or touches"
    }
}

/// Collects violations; reports the first few.
struct Report {
    msgs: Vec<String>,
}

impl Report {
    const SHOWN: usize = 8;
    fn push(&mut self, m: String) {
        self.msgs.push(m);
    }
    fn finish(self) -> Result<()> {
        if self.msgs.is_empty() {
            return Ok(());
        }
        let mut s = String::new();
        for (k, m) in self.msgs.iter().take(Self::SHOWN).enumerate() {
            if k > 0 {
                s.push_str("; ");
            }
            s.push_str(m);
        }
        if self.msgs.len() > Self::SHOWN {
            let _ = write!(s, "; (and {} more)", self.msgs.len() - Self::SHOWN);
        }
        Err(Error::Geometry(s))
    }
}

/// Check the geometry a case will be meshed with; see [`validate_parts`].
pub fn validate(case: &Case, geometry: &Geometry) -> Result<()> {
    validate_parts_with_arcs(
        &geometry.outer,
        &geometry.arcs,
        &geometry.holes,
        &geometry.cracks,
        &case.boundaries,
        case.mesh.size_tip,
    )
}

/// Check a scene before meshing. Every violation found is reported (the first
/// [`Report::SHOWN`]) in one [`Error::Geometry`] naming the crack, the segment and the line
/// it meets:
///
/// - the outer polygon is simple, no edge is tiny; holes are simple, inside the outer
///   polygon, clear of it and of each other;
/// - boundary names are not reserved (`body`, `crack_*`, `tip_*`, `mouth_*`); point pieces
///   lie on the outer boundary, edge_part ends on their edge;
/// - per crack: no tiny segment (< [`Tolerances::min_segment`]), every point strictly inside
///   the body except mouths, which lie on the outer boundary or a hole (within
///   [`Tolerances::on_boundary`]), or on an interior point of another crack (a T junction:
///   a crack that ended on another); no segment crosses or touches the boundary, a hole,
///   another crack or a non-adjacent segment of its own crack; consecutive segments do not
///   fold back onto each other;
/// - every tip (`tip` or `arrested` end) is at least `size_tip` from every line that does
///   not end at it;
/// - points inserted into the outer loop (mouths, point pieces, edge_part ends) are either
///   merged (closer than `on_boundary`) or at least `min_segment` apart.
///
/// A crack with two mouths (after growth: across the body, or from the boundary into a
/// hole) is accepted.
pub fn validate_parts(
    outer: &[Point],
    holes: &[Hole],
    cracks: &[Crack],
    boundaries: &BTreeMap<String, BoundaryPiece>,
    size_tip: f64,
) -> Result<()> {
    validate_parts_with_arcs(outer, &[], holes, cracks, boundaries, size_tip)
}

/// [`validate_parts`] for an outer loop some of whose edges are circular `arcs`: the
/// cracks keep clear of the arcs themselves and lie inside the loop they bound; and
/// ([`check_arcs`]) both ends of every arc lie on its circle; mouths, point pieces and
/// edge_part ends on an arc are measured against the arc itself.
pub fn validate_parts_with_arcs(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    cracks: &[Crack],
    boundaries: &BTreeMap<String, BoundaryPiece>,
    size_tip: f64,
) -> Result<()> {
    if !(size_tip.is_finite() && size_tip > 0.0) {
        return Err(Error::Geometry(format!(
            "size_tip must be a finite positive length, found {size_tip}"
        )));
    }
    if outer.len() < 3 {
        return Err(Error::Geometry(format!(
            "the outer polygon needs at least 3 points, found {}",
            outer.len()
        )));
    }
    let all_finite = outer
        .iter()
        .chain(cracks.iter().flat_map(|c| c.points.iter()));
    for p in all_finite {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::Geometry(format!(
                "non-finite coordinate {}",
                fmt_pt(*p)
            )));
        }
    }
    let tol = Tolerances::for_body(outer, size_tip);
    let mut rep = Report { msgs: Vec::new() };
    check_polygon(outer, "outer polygon", &tol, &mut rep);
    check_arcs(outer, arcs, &tol, &mut rep);
    check_holes(outer, arcs, holes, &tol, &mut rep);
    check_boundaries(outer, arcs, holes, boundaries, &tol, &mut rep);
    // structural problems of the cracks make the geometric tests meaningless
    let mut structural = false;
    for (c, crack) in cracks.iter().enumerate() {
        if crack.points.len() < 2 {
            rep.push(format!(
                "crack {c} has {} points, expected at least 2",
                crack.points.len()
            ));
            structural = true;
        } else if crack.cohesive.len() != crack.segments() {
            rep.push(format!(
                "crack {c} has {} segments but {} cohesive flags",
                crack.segments(),
                crack.cohesive.len()
            ));
            structural = true;
        }
    }
    if !structural {
        check_cracks(outer, arcs, holes, cracks, &tol, &mut rep);
        check_loop_spacing(outer, arcs, holes, cracks, boundaries, &tol, &mut rep);
    }
    rep.finish()
}

/// Simple polygon: no tiny edge, non-adjacent edges apart, adjacent edges not folded. Reads
/// `poly` (named `what` in messages) and `tol`; writes the violations into `rep`.
fn check_polygon(poly: &[Point], what: &str, tol: &Tolerances, rep: &mut Report) {
    let n = poly.len();
    let seg = |i: usize| (poly[i], poly[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = seg(i);
        if dist(a, b) < tol.min_segment {
            rep.push(format!(
                "{what} edge {i} {} is tiny: length {:e} m < {:e} m (1e-3 x size_tip)",
                fmt_seg(a, b),
                dist(a, b),
                tol.min_segment
            ));
            return;
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = seg(i);
            let (c, d) = seg(j);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let gap = if !adjacent {
                segment_distance(a, b, c, d)
            } else if j == i + 1 {
                // shared vertex b == c: test edge i without its end near b against edge j
                let r = tol.tip_clearance;
                trimmed_gap(b, a, r, c, d).min(trimmed_gap(c, d, r, a, b))
            } else {
                // edges 0 and n-1 share poly[0]
                let r = tol.tip_clearance;
                trimmed_gap(a, b, r, c, d).min(trimmed_gap(d, c, r, a, b))
            };
            if gap < tol.min_segment {
                let verb = contact_verb(adjacent);
                rep.push(format!(
                    "{what} is not simple: edge {i} {} {verb} edge {j} {}",
                    fmt_seg(a, b),
                    fmt_seg(c, d)
                ));
            }
        }
    }
}

/// Every hole is a simple polygon (>= 3 points) or a circle of positive radius, inside the
/// outer polygon, clear of it, and apart from the holes before it. Reads the polygons and
/// `tol`; writes the violations into `rep`.
fn check_holes(outer: &[Point], arcs: &[Arc], holes: &[Hole], tol: &Tolerances, rep: &mut Report) {
    let outer_curves = boundary_curves(outer, arcs, &[]);
    for (h, hole) in holes.iter().enumerate() {
        match hole {
            Hole::Polygon { points } => {
                if points.len() < 3 {
                    rep.push(format!(
                        "hole {h} has {} points, expected at least 3",
                        points.len()
                    ));
                    continue;
                }
                check_polygon(points, &format!("hole {h}"), tol, rep);
                for (k, p) in points.iter().enumerate() {
                    if !point_in_polygon(*p, outer) {
                        rep.push(format!(
                            "hole {h} point {k} {} is outside the outer polygon",
                            fmt_pt(*p)
                        ));
                    }
                }
            }
            Hole::Circle { center, radius } => {
                if !(radius.is_finite() && *radius > 0.0) {
                    rep.push(format!(
                        "hole {h} has radius {radius}, expected a positive length"
                    ));
                    continue;
                }
                if !point_in_polygon(*center, outer) {
                    rep.push(format!(
                        "hole {h} centre {} is outside the outer polygon",
                        fmt_pt(*center)
                    ));
                }
            }
        }
        // clear of the outer boundary
        for (curve, name) in hole_curves(h, hole) {
            for (oc, oname) in &outer_curves {
                let gap = match (curve, oc) {
                    (Curve::Seg(a, b), c) => c.dist_seg(a, b),
                    (Curve::Circle(c, r), Curve::Seg(a, b)) => {
                        circle_segment_distance(c, r, *a, *b)
                    }
                    (Curve::Circle(..), Curve::Circle(..)) => f64::INFINITY,
                    (Curve::Circle(c, r), Curve::Arc(arc)) => {
                        ArcGeom::circle(c, r).arc_distance(arc)
                    }
                    (Curve::Arc(arc), c) => arc_gap(&arc, c),
                };
                if gap < tol.min_segment {
                    rep.push(format!("{name} crosses or touches {oname}"));
                }
            }
        }
        // disjoint from earlier holes
        for (g, other) in holes.iter().enumerate().take(h) {
            if holes_overlap(hole, other, tol) {
                rep.push(format!("hole {h} overlaps or touches hole {g}"));
            }
        }
    }
}

/// The lines of hole `h` with their names for messages.
fn hole_curves(h: usize, hole: &Hole) -> Vec<(Curve, String)> {
    match hole {
        Hole::Circle { center, radius } => vec![(
            Curve::Circle(*center, *radius),
            format!(
                "hole {h} (circle centre {} radius {})",
                fmt_pt(*center),
                radius
            ),
        )],
        Hole::Polygon { points } => {
            let m = points.len();
            (0..m)
                .map(|i| {
                    let (a, b) = (points[i], points[(i + 1) % m]);
                    (
                        Curve::Seg(a, b),
                        format!("hole {h} edge {i} {}", fmt_seg(a, b)),
                    )
                })
                .collect()
        }
    }
}

/// A point of the hole's boundary (to test containment in another hole).
fn hole_sample(h: &Hole) -> Point {
    match h {
        Hole::Circle { center, radius } => [center[0] + radius, center[1]],
        Hole::Polygon { points } => points.first().copied().unwrap_or([0.0, 0.0]),
    }
}

fn inside_hole(p: Point, h: &Hole) -> bool {
    match h {
        Hole::Circle { center, radius } => dist(p, *center) < *radius,
        Hole::Polygon { points } => point_in_polygon(p, points),
    }
}

fn holes_overlap(a: &Hole, b: &Hole, tol: &Tolerances) -> bool {
    if let (
        Hole::Circle {
            center: c1,
            radius: r1,
        },
        Hole::Circle {
            center: c2,
            radius: r2,
        },
    ) = (a, b)
    {
        let d = dist(*c1, *c2);
        return d < r1 + r2 + tol.min_segment;
    }
    if inside_hole(hole_sample(a), b) || inside_hole(hole_sample(b), a) {
        return true;
    }
    let (ca, cb) = (hole_curves(0, a), hole_curves(0, b));
    for (x, _) in &ca {
        for (y, _) in &cb {
            let gap = match (*x, *y) {
                (Curve::Seg(p, q), c) | (c, Curve::Seg(p, q)) => c.dist_seg(p, q),
                (Curve::Circle(..), Curve::Circle(..)) => f64::INFINITY,
                (Curve::Arc(arc), c) | (c, Curve::Arc(arc)) => arc_gap(&arc, &c),
            };
            if gap < tol.min_segment {
                return true;
            }
        }
    }
    false
}

/// Boundary pieces: no reserved name ([`reserved_name`]), the edge or hole exists, point
/// pieces lie on the outer boundary and edge_part ends on their edge (within
/// `on_boundary`), an edge part has length. Reads the polygons, the pieces and `tol`; writes
/// the violations into `rep`.
fn check_boundaries(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    boundaries: &BTreeMap<String, BoundaryPiece>,
    tol: &Tolerances,
    rep: &mut Report,
) {
    let n = outer.len();
    let outer_loop = Loop::new(outer, arcs, None);
    for (name, piece) in boundaries {
        if reserved_name(name) {
            rep.push(format!(
                "boundary piece `{name}`: the name is reserved for the mesh's own groups \
                 (`body`, `crack_*`, `tip_*`, `mouth_*`); rename it"
            ));
        }
        match piece {
            BoundaryPiece::Edge(e) if *e >= n => rep.push(format!(
                "boundary piece `{name}`: outer edge {e} does not exist ({n} edges)"
            )),
            BoundaryPiece::Hole(h) if *h >= holes.len() => rep.push(format!(
                "boundary piece `{name}`: hole {h} does not exist ({} holes)",
                holes.len()
            )),
            BoundaryPiece::EdgePart { edge, from, to } => {
                if *edge >= n {
                    rep.push(format!(
                        "boundary piece `{name}`: outer edge {edge} does not exist ({n} edges)"
                    ));
                    continue;
                }
                let (a, b) = (outer[*edge], outer[(edge + 1) % n]);
                for (label, p) in [("from", from), ("to", to)] {
                    let d = outer_loop.edges[*edge].distance(*p);
                    if d.is_nan() || d > tol.on_boundary {
                        rep.push(format!(
                            "boundary piece `{name}`: `{label}` point {} is not on outer edge {edge} {} \
                             (distance {d:e} m, tolerance {:e} m)",
                            fmt_pt(*p),
                            fmt_seg(a, b),
                            tol.on_boundary
                        ));
                    }
                }
                if dist(*from, *to) < tol.min_segment {
                    rep.push(format!(
                        "boundary piece `{name}`: `from` {} and `to` {} coincide (edge part of length {:e} m)",
                        fmt_pt(*from),
                        fmt_pt(*to),
                        dist(*from, *to)
                    ));
                }
            }
            BoundaryPiece::Point(p) => {
                let (e, _, d) = outer_loop.locate(*p);
                if d.is_nan() || d > tol.on_boundary {
                    rep.push(format!(
                        "boundary piece `{name}`: point {} is not on the outer boundary \
                         (nearest is outer edge {e} {} at {d:e} m, tolerance {:e} m)",
                        fmt_pt(*p),
                        fmt_seg(outer[e], outer[(e + 1) % n]),
                        tol.on_boundary
                    ));
                }
            }
            _ => {}
        }
    }
}

/// The kind of a crack end, for messages.
fn end_name(e: CrackEnd) -> &'static str {
    match e {
        CrackEnd::Mouth => "mouth",
        CrackEnd::Tip => "tip",
        CrackEnd::Arrested => "arrested tip",
    }
}

/// One segment of a crack: (crack, segment, first point, second point).
type CrackSegment = (usize, usize, Point, Point);

/// Check the cracks against the body and each other, in four steps whose violations reach
/// `rep` in this order: points and tiny segments, segments against the boundary, segments
/// against each other, tip clearance. Reads the scene and `tol`; every crack has at least
/// two points and one cohesive flag per segment (checked before).
fn check_cracks(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    cracks: &[Crack],
    tol: &Tolerances,
    rep: &mut Report,
) {
    let bcurves = boundary_curves(outer, arcs, holes);
    let segs = crack_segments(cracks);
    check_crack_points(
        &Loop::new(outer, arcs, None),
        outer,
        arcs,
        holes,
        cracks,
        tol,
        rep,
    );
    check_segments_against_boundary(cracks, &bcurves, tol, rep);
    check_segments_against_each_other(&segs, &junctions(cracks, tol), tol, rep);
    check_tip_clearance(cracks, &bcurves, &segs, tol, rep);
}

/// Every segment of every crack, crack by crack in polyline order.
fn crack_segments(cracks: &[Crack]) -> Vec<CrackSegment> {
    cracks
        .iter()
        .enumerate()
        .flat_map(|(c, cr)| {
            cr.points
                .windows(2)
                .enumerate()
                .map(move |(s, w)| (c, s, w[0], w[1]))
        })
        .collect()
}

/// The segment (crack, segment) of a crack other than `c` that `p` lies on within `tol`
/// \[m\], if any.
fn on_crack_segment(cracks: &[Crack], c: usize, p: Point, tol: f64) -> Option<(usize, usize)> {
    cracks.iter().enumerate().find_map(|(c2, cr)| {
        (c2 != c).then_some(())?;
        cr.points
            .windows(2)
            .position(|w| point_segment_distance(p, w[0], w[1]) <= tol)
            .map(|s| (c2, s))
    })
}

/// The T junctions of the scene: (crack, its mouth segment, the junction point, the other
/// crack, the index of its vertex there) for every mouth that is an interior vertex of
/// another crack ([`junction`]). Reads the cracks and `tol`.
fn junctions(cracks: &[Crack], tol: &Tolerances) -> Vec<(usize, usize, Point, usize, usize)> {
    let mut out = Vec::new();
    for (c, cr) in cracks.iter().enumerate() {
        let m = cr.points.len();
        for (end, e, s, p) in [
            (0, cr.start, 0, cr.points[0]),
            (1, cr.end, m - 2, cr.points[m - 1]),
        ] {
            if e != CrackEnd::Mouth {
                continue;
            }
            if let Some((j, v)) = junction(cracks, c, end, tol.on_boundary) {
                out.push((c, s, p, j, v));
            }
        }
    }
    out
}

/// Step 1 of [`check_cracks`]: no tiny segment; mouths on the boundary (outer or a hole)
/// within `on_boundary`, every other point strictly inside the body. Reads the scene and
/// `tol`; writes the violations into `rep`.
fn check_crack_points(
    outer_loop: &Loop,
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    cracks: &[Crack],
    tol: &Tolerances,
    rep: &mut Report,
) {
    let inside_body = |p: Point| outer_loop.contains(p) && !holes.iter().any(|h| inside_hole(p, h));
    for (c, crack) in cracks.iter().enumerate() {
        let m = crack.points.len();
        for s in 0..m - 1 {
            let (a, b) = (crack.points[s], crack.points[s + 1]);
            if dist(a, b) < tol.min_segment {
                rep.push(format!(
                    "crack {c} segment {s} {} is tiny: length {:e} m < {:e} m (1e-3 x size_tip)",
                    fmt_seg(a, b),
                    dist(a, b),
                    tol.min_segment
                ));
            }
        }
        for (j, p) in crack.points.iter().enumerate() {
            let end = if j == 0 {
                Some(("start", crack.start))
            } else if j == m - 1 {
                Some(("end", crack.end))
            } else {
                None
            };
            match end {
                Some((which, CrackEnd::Mouth)) => {
                    let (_, d) = locate_mouth(outer, arcs, holes, *p);
                    let end = usize::from(j != 0);
                    if d.is_nan() || d > tol.on_boundary {
                        if junction(cracks, c, end, tol.on_boundary).is_some() {
                            continue; // a T junction: the mouth is a vertex of another crack
                        }
                        if let Some((c2, s2)) = on_crack_segment(cracks, c, *p, tol.on_boundary) {
                            rep.push(format!(
                                "crack {c} {which} is a mouth at {} on crack {c2} segment {s2}, \
                                 but not at one of its interior points; a mouth on another \
                                 crack must be one of that crack's points (a T junction), \
                                 within {:e} m",
                                fmt_pt(*p),
                                tol.on_boundary
                            ));
                            continue;
                        }
                        rep.push(format!(
                            "crack {c} {which} is a mouth but point {j} {} is {d:e} m from the nearest \
                             boundary (outer or hole); a mouth must lie on it (or on an interior \
                             point of another crack) within {:e} m",
                            fmt_pt(*p),
                            tol.on_boundary
                        ));
                    }
                }
                _ => {
                    if !inside_body(*p) {
                        let what = end
                            .map(|(w, e)| format!("{w} ({})", end_name(e)))
                            .unwrap_or_default();
                        let place = match holes.iter().position(|h| inside_hole(*p, h)) {
                            Some(h) => format!("inside hole {h}"),
                            None => "outside the outer polygon".to_string(),
                        };
                        rep.push(format!(
                            "crack {c} point {j} {} {what}is outside the body ({place})",
                            fmt_pt(*p),
                            what = if what.is_empty() {
                                String::new()
                            } else {
                                what + " "
                            }
                        ));
                    }
                }
            }
        }
    }
}

/// Step 2 of [`check_cracks`]: no segment crosses or touches a boundary line (`bcurves`:
/// outer edges and holes), except that a mouth segment is tested without its part within
/// `tip_clearance` of the mouth (see the module doc). Reads the cracks, `bcurves` and `tol`;
/// writes the violations into `rep`.
fn check_segments_against_boundary(
    cracks: &[Crack],
    bcurves: &[(Curve, String)],
    tol: &Tolerances,
    rep: &mut Report,
) {
    for (c, crack) in cracks.iter().enumerate() {
        let m = crack.points.len();
        for s in 0..m - 1 {
            let (a, b) = (crack.points[s], crack.points[s + 1]);
            let mouth_a = s == 0 && crack.start == CrackEnd::Mouth;
            let mouth_b = s == m - 2 && crack.end == CrackEnd::Mouth;
            for (curve, name) in bcurves {
                let (mut p, mut q) = (a, b);
                if mouth_a && curve.dist_point(a) <= tol.on_boundary {
                    (p, q) = trim_start(p, q, tol.tip_clearance);
                }
                if mouth_b && curve.dist_point(b) <= tol.on_boundary {
                    let (q2, p2) = trim_start(q, p, tol.tip_clearance);
                    (p, q) = (p2, q2);
                }
                let gap = curve.dist_seg(p, q);
                if gap < tol.min_segment {
                    rep.push(format!(
                        "crack {c} segment {s} {} crosses or touches {name}",
                        fmt_seg(a, b)
                    ));
                }
            }
        }
    }
}

/// Step 3 of [`check_cracks`]: no two segments (of one crack or of two) cross or touch;
/// consecutive segments of one crack, which share a vertex, are tested without their parts
/// within `tip_clearance` of it, so that a fold back is found; so are a mouth segment and
/// the two segments of the crack it ends on at a T junction (`joints`, see [`junctions`]).
/// Reads `segs`, `joints` and `tol`; writes the violations into `rep`.
fn check_segments_against_each_other(
    segs: &[CrackSegment],
    joints: &[(usize, usize, Point, usize, usize)],
    tol: &Tolerances,
    rep: &mut Report,
) {
    // the point where a mouth segment meets a segment of the crack it ends on
    let joint = |(c1, s1): (usize, usize), (c2, s2): (usize, usize)| {
        joints.iter().find_map(|&(c, s, x, j, v)| {
            let at_v = |cc: usize, ss: usize| cc == j && (ss + 1 == v || ss == v);
            ((c1 == c && s1 == s && at_v(c2, s2)) || (c2 == c && s2 == s && at_v(c1, s1)))
                .then_some(x)
        })
    };
    let r = tol.tip_clearance;
    for (k, &(c1, s1, a, b)) in segs.iter().enumerate() {
        for &(c2, s2, p, q) in &segs[k + 1..] {
            let adjacent = c1 == c2 && s2 == s1 + 1;
            let far_end =
                |x: Point, u: Point, w: Point| if dist(u, x) < dist(w, x) { w } else { u };
            let gap = if adjacent {
                // shared vertex b == p
                trimmed_gap(b, a, r, p, q).min(trimmed_gap(p, q, r, a, b))
            } else if let Some(x) = joint((c1, s1), (c2, s2)) {
                // a T junction at x: both segments end there
                trimmed_gap(x, far_end(x, a, b), r, p, q).min(trimmed_gap(
                    x,
                    far_end(x, p, q),
                    r,
                    a,
                    b,
                ))
            } else {
                segment_distance(a, b, p, q)
            };
            if gap < tol.min_segment {
                let verb = contact_verb(adjacent);
                rep.push(format!(
                    "crack {c2} segment {s2} {} {verb} crack {c1} segment {s1} {}",
                    fmt_seg(p, q),
                    fmt_seg(a, b)
                ));
            }
        }
    }
}

/// Step 4 of [`check_cracks`]: every tip (`tip` or `arrested` end) is at least
/// `tip_clearance` from every boundary line and every crack segment other than its own
/// last one; the nearest offender is named. Reads the cracks, `bcurves`, `segs` and `tol`;
/// writes the violations into `rep`.
fn check_tip_clearance(
    cracks: &[Crack],
    bcurves: &[(Curve, String)],
    segs: &[CrackSegment],
    tol: &Tolerances,
    rep: &mut Report,
) {
    for (c, crack) in cracks.iter().enumerate() {
        let m = crack.points.len();
        for (which, e, j, own) in [
            ("start", crack.start, 0, 0),
            ("end", crack.end, m - 1, m - 2),
        ] {
            if e == CrackEnd::Mouth {
                continue;
            }
            let t = crack.points[j];
            let mut near: Option<(f64, String)> = None;
            // Round-off allowance: a straight increment of exactly one tip size ends at
            // size_tip from the previous segment, up to the last bits of the sum.
            let clearance = tol.tip_clearance * (1.0 - 1e-9);
            let mut consider = |d: f64, name: String| {
                if d < clearance && near.as_ref().is_none_or(|(d0, _)| d < *d0) {
                    near = Some((d, name));
                }
            };
            for (curve, name) in bcurves {
                consider(curve.dist_point(t), name.clone());
            }
            for &(c2, s2, p, q) in segs {
                if c2 == c && s2 == own {
                    continue;
                }
                consider(
                    point_segment_distance(t, p, q),
                    format!("crack {c2} segment {s2} {}", fmt_seg(p, q)),
                );
            }
            if let Some((d, name)) = near {
                rep.push(format!(
                    "crack {c} {which} ({}) at {} on segment {own} is {d:e} m from {name}; a tip must be \
                     at least size_tip = {:e} m from any other line (mesh quality collapses closer)",
                    end_name(e),
                    fmt_pt(t),
                    tol.tip_clearance
                ));
            }
        }
    }
}

/// Points inserted into the outer loop (vertices, mouths on it, point pieces, edge_part
/// ends) must be merged (closer than `on_boundary`) or at least `min_segment` apart. Reads
/// the scene and `tol`; writes the violations into `rep`.
fn check_loop_spacing(
    outer: &[Point],
    arcs: &[Arc],
    holes: &[Hole],
    cracks: &[Crack],
    boundaries: &BTreeMap<String, BoundaryPiece>,
    tol: &Tolerances,
    rep: &mut Report,
) {
    let n = outer.len();
    // (edge, t, label)
    let mut marks: Vec<(usize, f64, String)> = Vec::new();
    for i in 0..n {
        marks.push((i, 0.0, format!("outer vertex {i} {}", fmt_pt(outer[i]))));
        marks.push((
            i,
            1.0,
            format!(
                "outer vertex {} {}",
                (i + 1) % n,
                fmt_pt(outer[(i + 1) % n])
            ),
        ));
    }
    for m in outer_loop_marks(outer, arcs, holes, cracks, boundaries, tol.on_boundary) {
        marks.push((m.edge, m.t, format!("{} {}", m.kind, fmt_pt(m.at))));
    }
    let outer_loop = Loop::new(outer, arcs, None);
    marks.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    for w in marks.windows(2) {
        let ((e1, t1, l1), (e2, t2, l2)) = (&w[0], &w[1]);
        if e1 != e2 {
            continue;
        }
        // t is linear in length on a straight edge and in angle on an arc
        let gap = (t2 - t1) * outer_loop.edges[*e1].length();
        if gap > tol.on_boundary && gap < tol.min_segment {
            rep.push(format!(
                "on outer edge {e1}, {l1} and {l2} are {gap:e} m apart: closer than {:e} m makes a tiny \
                 boundary segment; make them coincide or move them apart",
                tol.min_segment
            ));
        }
    }
}

/// The arcs of the outer loop (`geometry.arcs`): both ends of each on its circle within
/// `on_boundary` and a radius above `min_segment`. Crack mouths, point pieces and edge_part
/// ends may lie on an arc (the `.geo` splits the arc there; their distance to the arc
/// itself is checked with the other pieces). Arcs on holes are refused by the case
/// validation. Reads the outer polygon and the arcs; writes the violations into `rep`.
fn check_arcs(outer: &[Point], arcs: &[Arc], tol: &Tolerances, rep: &mut Report) {
    let n = outer.len();
    for (k, a) in arcs.iter().enumerate() {
        if a.hole.is_some() || a.edge >= n {
            rep.push(format!("arc {k} is not on an edge of the outer polygon"));
            continue;
        }
        let (p, q) = (outer[a.edge], outer[(a.edge + 1) % n]);
        let (rp, rq) = (dist(p, a.center), dist(q, a.center));
        if (rp - rq).abs() > tol.on_boundary || rp <= tol.min_segment {
            rep.push(format!(
                "arc {k} on outer edge {}: its ends {} and {} are {rp:e} m and {rq:e} m from the \
                 centre {}; expected one radius (within {:e} m) above {:e} m",
                a.edge,
                fmt_pt(p),
                fmt_pt(q),
                fmt_pt(a.center),
                tol.on_boundary,
                tol.min_segment
            ));
        }
    }
}

#[cfg(test)]
mod tests;
