//! Crack topology: what each crack mouth lies on, and into how many pieces the cracks cut
//! the body (issue 15, item 1: "cut means separated"). The body is separated only when
//! the cracks with the boundary split it into pieces, never because a tip reached a
//! boundary: an edge crack that runs into a hole leaves the beam in one piece.
//!
//! # The count
//! Take the graph whose vertices are the boundary loops (the outer loop, every hole) and
//! the cracks, with one edge per crack mouth, joining the crack to what the mouth lies on
//! (a loop, or another crack where a grown tip ended on it). With V vertices, E edges and
//! K connected components of the graph, the body is in
//!
//! ```text
//!   pieces = 1 + E - V + K          (1 + the graph's cycle rank)
//! ```
//!
//! pieces, as long as cracks touch loops and each other only at their mouths (the geometry
//! checks hold that). Why: the union X of loops and cracks has first Betti number
//! b1 = (H + 1) + (E - V + K) (every loop one cycle, every crack a tree, joined at points;
//! Mayer-Vietoris), the plane minus X has 1 + b1 components (Alexander duality), and those
//! are the pieces plus the outside plus the H hole interiors.
//!
//! ```text
//!   edge crack across a plate        V 2 (outer, crack)        E 2  K 1  ->  2 pieces
//!   beam, crack from bottom to hole  V 3 (outer, hole, crack)  E 2  K 1  ->  1 piece
//!   ... and a second from hole to top V 4                      E 4  K 1  ->  2 pieces
//!   interior crack                   V 2                       E 0  K 2  ->  1 piece
//! ```

use serde::{Deserialize, Serialize};

use super::boundary::{locate_mouth, MouthSpot};
use super::primitives::point_segment_distance;
use crate::case::{Crack, CrackEnd, Geometry, Point};

/// What a crack mouth lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "index")]
pub enum Touch {
    /// The outer boundary.
    Outer,
    /// Hole `h`.
    Hole(usize),
    /// Crack `c` (a tip that ended on it).
    Crack(usize),
}

impl std::fmt::Display for Touch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Touch::Outer => write!(f, "the outer boundary"),
            Touch::Hole(h) => write!(f, "hole {h}"),
            Touch::Crack(c) => write!(f, "crack {c}"),
        }
    }
}

/// The point of end `end` (0 start, 1 end) of crack `c`.
fn end_point(g: &Geometry, c: usize, end: usize) -> Point {
    let p = &g.cracks[c].points;
    if end == 0 {
        p[0]
    } else {
        p[p.len() - 1]
    }
}

/// What end `end` (0 start, 1 end) of crack `c` lies on, and how far from it \[m\]: the
/// nearest of the outer boundary, the holes and the other cracks. Reads the outline and the
/// cracks of `g`; meant for mouths (for a tip it is only the nearest thing).
pub fn end_touch(g: &Geometry, c: usize, end: usize) -> (Touch, f64) {
    let p = end_point(g, c, end);
    let (spot, d) = locate_mouth(&g.outer, &g.arcs, &g.holes, p);
    let mut best = match spot {
        MouthSpot::Outer { .. } => (Touch::Outer, d),
        MouthSpot::Hole { hole, .. } => (Touch::Hole(hole), d),
    };
    for (j, other) in g.cracks.iter().enumerate() {
        if j == c {
            continue;
        }
        for s in other.points.windows(2) {
            let d = point_segment_distance(p, s[0], s[1]);
            if d < best.1 {
                best = (Touch::Crack(j), d);
            }
        }
    }
    best
}

/// The interior vertex of another crack that the mouth at end `end` (0 start, 1 end) of
/// crack `c` coincides with, within `tol` \[m\]: (that crack, the vertex's index in its
/// points). A crack that ended on another (merging, issue 15 item 4) has its mouth there,
/// and the other crack has a vertex at that point, so that the two meet at a T junction
/// that the `.geo` writer makes one gmsh Point. `None` for an end that is not on another
/// crack's interior vertex (the end of the other crack does not count). Reads the points
/// of `cracks`.
pub fn junction(cracks: &[Crack], c: usize, end: usize, tol: f64) -> Option<(usize, usize)> {
    let p = &cracks.get(c)?.points;
    let q = if end == 0 { *p.first()? } else { *p.last()? };
    cracks.iter().enumerate().find_map(|(j, other)| {
        let m = other.points.len();
        if j == c || m < 3 {
            return None;
        }
        (1..m - 1)
            .find(|&v| crate::case::dist(other.points[v], q) <= tol)
            .map(|v| (j, v))
    })
}

/// Every mouth of `g`: (crack, end, what it lies on), crack by crack, start before end.
pub fn mouths(g: &Geometry) -> Vec<(usize, usize, Touch)> {
    let mut out = Vec::new();
    for (c, cr) in g.cracks.iter().enumerate() {
        for (end, kind) in [cr.start, cr.end].into_iter().enumerate() {
            if kind == CrackEnd::Mouth {
                out.push((c, end, end_touch(g, c, end).0));
            }
        }
    }
    out
}

/// The number of pieces the cracks cut the body into (module doc: 1 + E - V + K). Reads
/// the outline and the cracks of `g`.
pub fn pieces(g: &Geometry) -> usize {
    // vertices: 0 the outer loop, 1..=H the holes, then the cracks
    let n_loops = 1 + g.holes.len();
    let v = n_loops + g.cracks.len();
    let mut parent: Vec<usize> = (0..v).collect();
    let mut e = 0;
    for (c, _, on) in mouths(g) {
        let other = match on {
            Touch::Outer => 0,
            Touch::Hole(h) => 1 + h,
            Touch::Crack(j) => n_loops + j,
        };
        e += 1;
        let (a, b) = (find(&mut parent, n_loops + c), find(&mut parent, other));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let k = (0..v).filter(|&i| find(&mut parent, i) == i).count();
    1 + e + k - v
}

/// The root of `i` in the union-find forest `p` (with path halving).
fn find(p: &mut [usize], mut i: usize) -> usize {
    while p[i] != i {
        p[i] = p[p[i]];
        i = p[i];
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Hole;

    fn crack(points: &[Point], start: CrackEnd, end: CrackEnd) -> Crack {
        Crack {
            points: points.to_vec(),
            start,
            end,
            cohesive: vec![false; points.len() - 1],
        }
    }

    /// A 4 x 2 beam with a hole of radius 0.25 at (2, 1).
    ///
    /// ```text
    ///   (0,2) +----------+ (4,2)
    ///         |    (O)   |      O: the hole, centre (2, 1)
    ///   (0,0) +----------+ (4,0)
    /// ```
    fn beam(cracks: Vec<Crack>) -> Geometry {
        Geometry {
            outer: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]],
            holes: vec![Hole::Circle {
                center: [2.0, 1.0],
                radius: 0.25,
            }],
            cracks,
            arcs: vec![],
        }
    }

    use CrackEnd::{Mouth, Tip};

    #[test]
    fn a_crack_from_the_boundary_into_a_hole_separates_only_with_a_second_one() {
        let into_hole = crack(&[[2.0, 0.0], [2.0, 0.75]], Mouth, Mouth);
        let g = beam(vec![into_hole.clone()]);
        assert_eq!(
            mouths(&g),
            vec![(0, 0, Touch::Outer), (0, 1, Touch::Hole(0))]
        );
        assert_eq!(pieces(&g), 1);
        // the hole reached, a second crack still growing from it: one piece
        let growing = crack(&[[2.0, 1.25], [2.1, 1.6]], Mouth, Tip);
        assert_eq!(pieces(&beam(vec![into_hole.clone(), growing])), 1);
        // ... and once it reaches the top edge: two
        let through = crack(&[[2.0, 1.25], [2.1, 2.0]], Mouth, Mouth);
        assert_eq!(pieces(&beam(vec![into_hole, through])), 2);
    }

    #[test]
    fn edge_and_interior_cracks_and_cracks_ending_on_cracks() {
        let g = |cracks| Geometry {
            outer: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]],
            holes: vec![],
            cracks,
            arcs: vec![],
        };
        // an edge crack part way, then all the way across
        assert_eq!(
            pieces(&g(vec![crack(&[[2.0, 0.0], [2.0, 1.0]], Mouth, Tip)])),
            1
        );
        let across = crack(&[[2.0, 0.0], [2.2, 1.0], [2.0, 2.0]], Mouth, Mouth);
        assert_eq!(pieces(&g(vec![across.clone()])), 2);
        // an interior crack alone, and an edge crack that ends on it: still one piece
        let interior = crack(&[[1.0, 1.0], [3.0, 1.0]], Tip, Tip);
        assert_eq!(pieces(&g(vec![interior.clone()])), 1);
        let onto = crack(&[[2.0, 0.0], [2.0, 1.0]], Mouth, Mouth);
        let two = g(vec![interior.clone(), onto.clone()]);
        assert_eq!(mouths(&two)[1], (1, 1, Touch::Crack(0)));
        assert_eq!(pieces(&two), 1);
        // a second edge crack from the top onto the interior one closes the cut
        let from_top = crack(&[[2.5, 2.0], [2.5, 1.0]], Mouth, Mouth);
        assert_eq!(pieces(&g(vec![interior, onto.clone(), from_top])), 2);
        // an edge crack from the left onto an edge crack from the bottom cuts a corner off
        let bottom = crack(&[[2.0, 0.0], [2.0, 1.0]], Mouth, Tip);
        let from_left = crack(&[[0.0, 0.5], [2.0, 0.5]], Mouth, Mouth);
        assert_eq!(pieces(&g(vec![bottom, from_left])), 2);
        // the junction of a mouth on another crack is found only at an interior vertex
        let bent = crack(&[[1.0, 1.0], [2.0, 1.0], [3.0, 1.0]], Tip, Tip);
        let cracks = vec![bent, onto.clone()];
        assert_eq!(junction(&cracks, 1, 1, 1e-9), Some((0, 1)));
        assert_eq!(junction(&cracks, 1, 0, 1e-9), None);
        let straight = crack(&[[1.0, 1.0], [3.0, 1.0]], Tip, Tip);
        assert_eq!(junction(&[straight, onto], 1, 1, 1e-9), None);
        // two cracks straight across: three pieces
        let across2 = crack(&[[3.0, 0.0], [3.0, 2.0]], Mouth, Mouth);
        assert_eq!(pieces(&g(vec![across, across2])), 3);
    }
}
