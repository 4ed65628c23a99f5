//! The edges of the body's boundary loops, straight or circular arcs (`geometry.arcs`), and
//! the arithmetic every module does on them: the point at a parameter, the projection of a
//! point, the crossings with a segment, distances, the area a loop encloses, containment and
//! a sampled outline.
//!
//! Edge i of a loop runs from point i to point i + 1 (the last point to the first). Its
//! parameter t in \[0, 1\] is linear in length on a straight edge and linear in angle on an
//! arc:
//!
//! ```text
//!   straight  x(t) = a + t (b - a)
//!   arc       x(t) = c + r (cos th, sin th),   th = th_a + t Dth,   r = |a - c|
//!             Dth signed: > 0 counter-clockwise (turn "ccw"), < 0 clockwise ("cw"),
//!             0 < |Dth| < 2 pi (a full circle is a circle hole)
//!
//!                  b                       the same chord a-b, centre c:
//!             ,-'     `.                     ccw from a: the arc left of c->a turning
//!           /    c      \ a                  cw from a:  the other one
//! ```
//!
//! Straight edges use [`project_on_segment`] and the orientation products of
//! [`super::primitives`], so a polygon without arcs gives, to the bit, what the polygon
//! functions gave before arcs existed.

use std::f64::consts::{PI, TAU};

use super::primitives::{cross_vec, point_segment_distance, project_on_segment, segment_distance};
use crate::case::{dist, Arc, Geometry, Hole, Point, Turn};

/// A circular arc \[m\], angles \[rad\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcGeom {
    pub center: Point,
    pub radius: f64,
    /// Angle th_a of the start point.
    pub start: f64,
    /// Signed sweep Dth (> 0 counter-clockwise); 2 pi for a full circle.
    pub sweep: f64,
}

impl ArcGeom {
    /// The arc from `a` to `b` round `center`, turning `turn`. The radius is |a - c|; b is
    /// taken at its angle (validation checks that |b - c| is the same radius).
    pub fn new(a: Point, b: Point, center: Point, turn: Turn) -> ArcGeom {
        let start = (a[1] - center[1]).atan2(a[0] - center[0]);
        let end = (b[1] - center[1]).atan2(b[0] - center[0]);
        let ccw = (end - start).rem_euclid(TAU);
        let sweep = match turn {
            Turn::Ccw => ccw,
            Turn::Cw => ccw - TAU,
        };
        ArcGeom {
            center,
            radius: dist(a, center),
            start,
            sweep,
        }
    }

    /// The full circle (centre, radius), from angle 0 counter-clockwise.
    pub fn circle(center: Point, radius: f64) -> ArcGeom {
        ArcGeom {
            center,
            radius,
            start: 0.0,
            sweep: TAU,
        }
    }

    /// The point at angle `th` on the circle \[m\].
    pub fn point_at_angle(&self, th: f64) -> Point {
        [
            self.center[0] + self.radius * th.cos(),
            self.center[1] + self.radius * th.sin(),
        ]
    }

    /// The angle at parameter t \[rad\].
    pub fn angle(&self, t: f64) -> f64 {
        self.start + t * self.sweep
    }

    /// The point at parameter t \[m\].
    pub fn at(&self, t: f64) -> Point {
        self.point_at_angle(self.angle(t))
    }

    /// Arc length r |Dth| \[m\].
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// The parameter of angle `th` if the arc passes it (t in \[0, 1\]), else `None`.
    pub fn param_of_angle(&self, th: f64) -> Option<f64> {
        let u = ((th - self.start) * self.sweep.signum()).rem_euclid(TAU);
        let t = u / self.sweep.abs();
        if t <= 1.0 {
            Some(t)
        } else if (TAU - u) * self.radius <= 1e-12 * self.radius {
            Some(0.0)
        } else {
            None
        }
    }

    /// The point of the arc nearest to p: (t, point).
    pub fn project(&self, p: Point) -> (f64, Point) {
        let th = (p[1] - self.center[1]).atan2(p[0] - self.center[0]);
        if let Some(t) = self.param_of_angle(th) {
            return (t, self.point_at_angle(th));
        }
        let (a, b) = (self.at(0.0), self.at(1.0));
        if dist(p, a) <= dist(p, b) {
            (0.0, a)
        } else {
            (1.0, b)
        }
    }

    /// Distance from p to the arc \[m\].
    pub fn distance(&self, p: Point) -> f64 {
        dist(p, self.project(p).1)
    }

    /// The crossings of segment a -> b with the arc: (parameter along a -> b in \[0, 1\],
    /// parameter along the arc), from |a + s (b - a) - c|^2 = r^2.
    pub fn segment_crossings(&self, a: Point, b: Point, out: &mut Vec<(f64, f64)>) {
        let e = [b[0] - a[0], b[1] - a[1]];
        let ac = [a[0] - self.center[0], a[1] - self.center[1]];
        let qa = e[0] * e[0] + e[1] * e[1];
        let qb = 2.0 * (ac[0] * e[0] + ac[1] * e[1]);
        let qc = ac[0] * ac[0] + ac[1] * ac[1] - self.radius * self.radius;
        let disc = qb * qb - 4.0 * qa * qc;
        if !(qa > 0.0 && disc >= 0.0) {
            return;
        }
        let sq = disc.sqrt();
        for s in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
            if !(0.0..=1.0).contains(&s) {
                continue;
            }
            let p = [a[0] + s * e[0], a[1] + s * e[1]];
            let th = (p[1] - self.center[1]).atan2(p[0] - self.center[0]);
            if let Some(t) = self.param_of_angle(th) {
                out.push((s, t));
            }
        }
    }

    /// Distance between the segment ab and the arc \[m\]; 0 if they meet. The nearest points
    /// are ends of one of them, or the foot of the centre on the segment's line where that
    /// lies outside the circle and within the arc.
    pub fn segment_distance(&self, a: Point, b: Point) -> f64 {
        let mut hits = Vec::new();
        self.segment_crossings(a, b, &mut hits);
        if !hits.is_empty() {
            return 0.0;
        }
        let mut d = self
            .distance(a)
            .min(self.distance(b))
            .min(point_segment_distance(self.at(0.0), a, b))
            .min(point_segment_distance(self.at(1.0), a, b));
        let (_, foot) = project_on_segment(self.center, a, b);
        let rf = dist(foot, self.center);
        let th = (foot[1] - self.center[1]).atan2(foot[0] - self.center[0]);
        if rf > self.radius && self.param_of_angle(th).is_some() {
            d = d.min(rf - self.radius);
        }
        d
    }

    /// Distance between two arcs \[m\]; 0 if they meet. The nearest points are ends of one
    /// of them, or lie on the line of the centres.
    pub fn arc_distance(&self, o: &ArcGeom) -> f64 {
        let dc = dist(self.center, o.center);
        let (r1, r2) = (self.radius, o.radius);
        // crossings of the two circles, on both arcs
        if dc > 0.0 && dc <= r1 + r2 && dc >= (r1 - r2).abs() {
            let a = (dc * dc + r1 * r1 - r2 * r2) / (2.0 * dc);
            let h = (r1 * r1 - a * a).max(0.0).sqrt();
            let u = [
                (o.center[0] - self.center[0]) / dc,
                (o.center[1] - self.center[1]) / dc,
            ];
            for sgn in [-1.0, 1.0] {
                let p = [
                    self.center[0] + a * u[0] - sgn * h * u[1],
                    self.center[1] + a * u[1] + sgn * h * u[0],
                ];
                let th1 = (p[1] - self.center[1]).atan2(p[0] - self.center[0]);
                let th2 = (p[1] - o.center[1]).atan2(p[0] - o.center[0]);
                if self.param_of_angle(th1).is_some() && o.param_of_angle(th2).is_some() {
                    return 0.0;
                }
            }
        }
        let mut d = o
            .distance(self.at(0.0))
            .min(o.distance(self.at(1.0)))
            .min(self.distance(o.at(0.0)))
            .min(self.distance(o.at(1.0)));
        if dc > 0.0 {
            let th = (o.center[1] - self.center[1]).atan2(o.center[0] - self.center[0]);
            for t1 in [th, th + PI] {
                for t2 in [th, th + PI] {
                    if self.param_of_angle(t1).is_some() && o.param_of_angle(t2).is_some() {
                        d = d.min(dist(self.point_at_angle(t1), o.point_at_angle(t2)));
                    }
                }
            }
        }
        d
    }

    /// The signed area between the arc and its chord, r^2 (Dth - sin Dth) / 2 \[m^2\]: what
    /// the arc adds to the area of the chord polygon (Green's theorem along the arc minus
    /// along the chord).
    pub fn segment_area(&self) -> f64 {
        0.5 * self.radius * self.radius * (self.sweep - self.sweep.sin())
    }

    /// The arc without its first `from_start` and last `from_end` metres.
    pub fn trimmed(&self, from_start: f64, from_end: f64) -> ArcGeom {
        let l = self.length();
        let (s, e) = (from_start.min(0.5 * l), from_end.min(0.5 * l));
        let k = self.sweep.signum() / self.radius;
        ArcGeom {
            start: self.start + s * k,
            sweep: self.sweep - (s + e) * k,
            ..*self
        }
    }
}

/// One edge of a loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Edge {
    Line(Point, Point),
    Arc(ArcGeom),
}

impl Edge {
    /// The point at parameter t \[m\].
    pub fn at(&self, t: f64) -> Point {
        match self {
            Edge::Line(a, b) => [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])],
            Edge::Arc(arc) => arc.at(t),
        }
    }

    /// Length \[m\].
    pub fn length(&self) -> f64 {
        match self {
            Edge::Line(a, b) => dist(*a, *b),
            Edge::Arc(arc) => arc.length(),
        }
    }

    /// The nearest point of the edge to p: (t, point).
    pub fn project(&self, p: Point) -> (f64, Point) {
        match self {
            Edge::Line(a, b) => project_on_segment(p, *a, *b),
            Edge::Arc(arc) => arc.project(p),
        }
    }

    /// Distance from p \[m\].
    pub fn distance(&self, p: Point) -> f64 {
        match self {
            Edge::Line(a, b) => point_segment_distance(p, *a, *b),
            Edge::Arc(arc) => arc.distance(p),
        }
    }

    /// Distance to the segment ab \[m\].
    pub fn segment_distance(&self, a: Point, b: Point) -> f64 {
        match self {
            Edge::Line(c, d) => segment_distance(a, b, *c, *d),
            Edge::Arc(arc) => arc.segment_distance(a, b),
        }
    }

    /// Distance to another edge \[m\].
    pub fn edge_distance(&self, o: &Edge) -> f64 {
        match (self, o) {
            (Edge::Line(a, b), e) | (e, Edge::Line(a, b)) => e.segment_distance(*a, *b),
            (Edge::Arc(p), Edge::Arc(q)) => p.arc_distance(q),
        }
    }

    /// The crossings of segment a -> b with the edge: (parameter along a -> b, parameter
    /// along the edge). A straight edge solves a + s (b - a) = c + u (d - c) with the 2D
    /// cross product; a parallel one gives none (a touch along it is validation's).
    pub fn segment_crossings(&self, a: Point, b: Point, out: &mut Vec<(f64, f64)>) {
        match self {
            Edge::Line(c, d) => {
                let e = [b[0] - a[0], b[1] - a[1]];
                let f = [d[0] - c[0], d[1] - c[1]];
                let denom = cross_vec(e, f);
                if denom == 0.0 {
                    return;
                }
                let ca = [c[0] - a[0], c[1] - a[1]];
                let (s, u) = (cross_vec(ca, f) / denom, cross_vec(ca, e) / denom);
                if (0.0..=1.0).contains(&u) {
                    out.push((s, u));
                }
            }
            Edge::Arc(arc) => {
                // the straight edge's convention: crossings beyond the segment are kept for
                // the caller to filter; an arc reports those on the segment only
                arc.segment_crossings(a, b, out)
            }
        }
    }

    /// The unit tangent at parameter t, along increasing t.
    pub fn tangent(&self, t: f64) -> Point {
        match self {
            Edge::Line(a, b) => {
                let l = dist(*a, *b).max(f64::MIN_POSITIVE);
                [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
            }
            Edge::Arc(arc) => {
                let th = arc.angle(t);
                let s = arc.sweep.signum();
                [-s * th.sin(), s * th.cos()]
            }
        }
    }
}

/// A closed loop of edges: the outer polygon or a polygon hole with its arcs.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    pub edges: Vec<Edge>,
}

impl Loop {
    /// The loop through `points` with the arcs whose `hole` is `which` (None: the outer
    /// polygon) on their edges; every other edge straight.
    pub fn new(points: &[Point], arcs: &[Arc], which: Option<usize>) -> Loop {
        let n = points.len();
        let edges = (0..n)
            .map(|i| {
                let (a, b) = (points[i], points[(i + 1) % n]);
                match arcs.iter().find(|x| x.hole == which && x.edge == i) {
                    Some(x) => Edge::Arc(ArcGeom::new(a, b, x.center, x.turn)),
                    None => Edge::Line(a, b),
                }
            })
            .collect();
        Loop { edges }
    }

    /// A polygon (every edge straight).
    pub fn polygon(points: &[Point]) -> Loop {
        Loop::new(points, &[], None)
    }

    /// The outer loop of `g`.
    pub fn outer(g: &Geometry) -> Loop {
        Loop::new(&g.outer, &g.arcs, None)
    }

    /// Nearest edge to p (lowest index on ties), the parameter there and the distance.
    pub fn locate(&self, p: Point) -> (usize, f64, f64) {
        let mut best = (0, 0.0, f64::INFINITY);
        for (i, e) in self.edges.iter().enumerate() {
            let (t, q) = e.project(p);
            let d = dist(p, q);
            if d < best.2 {
                best = (i, t, d);
            }
        }
        best
    }

    /// Signed area enclosed \[m^2\] (> 0 counter-clockwise): the chord polygon's plus what
    /// each arc adds ([`ArcGeom::segment_area`]).
    pub fn signed_area(&self) -> f64 {
        let mut a = 0.0;
        for e in &self.edges {
            let (p, q) = (e.at(0.0), e.at(1.0));
            a += 0.5 * (p[0] * q[1] - q[0] * p[1]);
            if let Edge::Arc(arc) = e {
                a += arc.segment_area();
            }
        }
        a
    }

    /// Does the loop enclose p? Even-odd: inside the chord polygon, toggled by every arc's
    /// segment (the region between the arc and its chord) that holds p. Points on the loop
    /// may go either way.
    pub fn contains(&self, p: Point) -> bool {
        let chords: Vec<Point> = self.edges.iter().map(|e| e.at(0.0)).collect();
        let mut inside = super::primitives::point_in_polygon(p, &chords);
        for e in &self.edges {
            if let Edge::Arc(arc) = e {
                if in_segment(arc, p) {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The loop as a polygon for drawing: arcs sampled every `max_angle` \[rad\] or finer.
    pub fn sample(&self, max_angle: f64) -> Vec<Point> {
        let mut out = Vec::new();
        for e in &self.edges {
            match e {
                Edge::Line(a, _) => out.push(*a),
                Edge::Arc(arc) => {
                    let n = (arc.sweep.abs() / max_angle).ceil().max(1.0) as usize;
                    out.extend((0..n).map(|k| arc.at(k as f64 / n as f64)));
                }
            }
        }
        out
    }
}

/// Is p in the region between the arc and its chord? Inside the circle and on the arc's
/// side of the chord (the side of the arc's midpoint).
fn in_segment(arc: &ArcGeom, p: Point) -> bool {
    if dist(p, arc.center) >= arc.radius {
        return false;
    }
    let (a, b, m) = (arc.at(0.0), arc.at(1.0), arc.at(0.5));
    let side = |q: Point| cross_vec([b[0] - a[0], b[1] - a[1]], [q[0] - a[0], q[1] - a[1]]);
    side(p) * side(m) > 0.0
}

/// The outer loop of `g` as a polygon for drawing (figures, frames): its vertices, with
/// each arc sampled every 3 deg; without arcs, exactly `g.outer`.
pub fn drawn_outline(g: &Geometry) -> Vec<Point> {
    if g.arcs.iter().any(|a| a.hole.is_none()) {
        Loop::outer(g).sample(3f64.to_radians())
    } else {
        g.outer.clone()
    }
}

/// The loop of hole `h` of `g`: a polygon with its arcs, or `None` for a circle.
pub fn hole_loop(g: &Geometry, h: usize) -> Option<Loop> {
    match g.holes.get(h)? {
        Hole::Polygon { points } => Some(Loop::new(points, &g.arcs, Some(h))),
        Hole::Circle { .. } => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs_turn_both_ways_and_project_onto_themselves() {
        // quarter circle from (1, 0) to (0, 1) round the origin, and the other way round
        let a = ArcGeom::new([1.0, 0.0], [0.0, 1.0], [0.0, 0.0], Turn::Ccw);
        assert!((a.sweep - PI / 2.0).abs() < 1e-15 && (a.length() - PI / 2.0).abs() < 1e-15);
        let b = ArcGeom::new([1.0, 0.0], [0.0, 1.0], [0.0, 0.0], Turn::Cw);
        assert!((b.sweep + 1.5 * PI).abs() < 1e-15);
        let mid = a.at(0.5);
        assert!((mid[0] - 0.5f64.sqrt()).abs() < 1e-15 && (mid[1] - 0.5f64.sqrt()).abs() < 1e-15);
        // (1, 1) projects onto the ccw arc's middle; the cw arc passes through (-1, 0), so
        // (-2, 0) is 1 from it and sqrt(5) from the ccw arc's end (0, 1)
        let (t, q) = a.project([1.0, 1.0]);
        assert!((t - 0.5).abs() < 1e-12 && (q[0] - mid[0]).abs() < 1e-12);
        assert!((b.distance([-2.0, 0.0]) - 1.0).abs() < 1e-15);
        assert!((a.distance([-2.0, 0.0]) - 5f64.sqrt()).abs() < 1e-12);
        // a segment through the circle crosses the ccw arc once (at 45 deg), the cw arc once
        let mut h = Vec::new();
        a.segment_crossings([0.0, 0.0], [2.0, 2.0], &mut h);
        assert_eq!(h.len(), 1);
        assert!((h[0].0 - 0.5f64.sqrt() / 2.0).abs() < 1e-12 && (h[0].1 - 0.5).abs() < 1e-12);
        h.clear();
        b.segment_crossings([-2.0, -2.0], [2.0, 2.0], &mut h);
        assert_eq!(h.len(), 1, "{h:?}");
        // distances: a chord-parallel segment outside, the foot of the centre counts
        let d = a.segment_distance([3.0, -1.0], [-1.0, 3.0]);
        assert!((d - (2f64.sqrt() - 1.0)).abs() < 1e-12, "{d}");
        // the chord's own line crosses at the arc's ends
        assert_eq!(a.segment_distance([2.0, -1.0], [-1.0, 2.0]), 0.0);
        let c = ArcGeom::new([3.0, 0.0], [2.0, 1.0], [2.0, 0.0], Turn::Ccw);
        assert!((a.arc_distance(&c) - (5f64.sqrt() - 1.0)).abs() < 1e-12);
        let far = ArcGeom::new([4.0, 0.0], [3.0, 1.0], [3.0, 0.0], Turn::Cw);
        // the cw arc from (4,0) to (3,1) round (3,0) passes (2, 0): 1 from the unit circle
        assert!(
            (a.arc_distance(&far) - 1.0).abs() < 1e-12,
            "{}",
            a.arc_distance(&far)
        );
    }

    #[test]
    fn loop_area_and_containment_follow_the_arcs() {
        // the half disc of radius 1: chord from (-1, 0) to (1, 0), then arcs via (0, 1)
        let arcs = [
            Arc {
                hole: None,
                edge: 1,
                center: [0.0, 0.0],
                turn: Turn::Ccw,
            },
            Arc {
                hole: None,
                edge: 2,
                center: [0.0, 0.0],
                turn: Turn::Ccw,
            },
        ];
        let l = Loop::new(&[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &arcs, None);
        assert!((l.signed_area() - PI / 2.0).abs() < 1e-14);
        assert!(l.contains([0.6, 0.6]) && l.contains([0.0, 0.5]));
        assert!(!l.contains([0.8, 0.8]) && !l.contains([0.0, -0.1]));
        // a rounded notch: the square with its top edge bowed in (cw round a centre above)
        let notch = [Arc {
            hole: None,
            edge: 2,
            center: [0.5, 1.5],
            turn: Turn::Cw,
        }];
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let l = Loop::new(&sq, &notch, None);
        let r2: f64 = 0.5 * 0.5 + 0.5 * 0.5;
        let sweep = 2.0 * (0.5f64 / r2.sqrt()).asin();
        let seg = 0.5 * r2 * (sweep - sweep.sin());
        assert!((l.signed_area() - (1.0 - seg)).abs() < 1e-14);
        assert!(!l.contains([0.5, 0.9]) && l.contains([0.5, 0.7]));
        // straight loops locate as before
        let p = Loop::polygon(&sq);
        assert_eq!(p.locate([0.5, -0.2]), (0, 0.5, 0.2));
    }

    #[test]
    fn the_drawn_outline_follows_the_arcs_and_is_the_polygon_without_them() {
        let mut g = Geometry {
            outer: vec![[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            holes: Vec::new(),
            cracks: Vec::new(),
            arcs: Vec::new(),
        };
        assert_eq!(drawn_outline(&g), g.outer);
        for edge in [1, 2] {
            g.arcs.push(Arc {
                hole: None,
                edge,
                center: [0.0, 0.0],
                turn: Turn::Ccw,
            });
        }
        let d = drawn_outline(&g);
        // the flat edge's two ends, then 30 points every 3 deg on each quarter arc
        assert_eq!(d.len(), 1 + 2 * 30, "{}", d.len());
        for p in &d[1..] {
            assert!(
                (p[0].hypot(p[1]) - 1.0).abs() < 1e-15,
                "{p:?} off the circle"
            );
        }
    }
}
