//! Merging (issue 15, item 4): a tip whose next increment would meet another crack ends on
//! it. The increment is clipped at the first crossing of its reach (da + 1.5 h_tip, as for
//! the boundaries, [`super::advance::CUT_MARGIN`]) with another crack's polyline, or, when
//! it only comes within 1.5 h_tip of that crack sideways, snapped to the nearest point of
//! it; the tip becomes a mouth on that crack and the other crack gets a vertex there, so
//! that the two meet at a T junction (one gmsh Point, three fan sectors in the splitter).
//!
//! ```text
//!               | the tip's reach: da + 1.5 h_tip
//!      =========X=========  crack j: X = c + u (d - c), inserted as a vertex of j
//!               |           (a vertex of j closer than h_tip / 2 is used instead)
//!               o tip
//! ```
//!
//! The crossing, with e = reach - tip and f = d - c:
//!
//! ```text
//!   tip + t e = c + u f      t = (c - tip) x f / (e x f),  u = (c - tip) x e / (e x f)
//! ```
//!
//! a crossing for t in (0, 1] and u in [0, 1]; the point is written as c + u f so that it
//! lies on crack j's segment to rounding. Refused (the run stops, "merging at a crack's
//! end is not supported"): a meeting point within 1.5 h_tip of the other crack's first or
//! last point (that would join two tips or put the junction at a mouth), and an increment
//! that passes within 1.5 h_tip of another crack without meeting it (near its end). A tip
//! never merges into its own crack (a closed loop): that is refused as before.

use crate::case::{dist, Crack, Point};
use crate::geometry::{cross_vec, fmt_pt, project_on_segment, sub};

/// Where an increment meets another crack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackHit {
    /// The crack met.
    pub crack: usize,
    /// The meeting point \[m\], on that crack's polyline.
    pub point: Point,
    /// Where the point goes in that crack's points: `Vertex(v)` it is point v already,
    /// `Insert(s)` it is inserted into segment s (between points s and s + 1).
    pub at: JunctionAt,
}

/// See [`CrackHit::at`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JunctionAt {
    Vertex(usize),
    Insert(usize),
}

impl CrackHit {
    /// Put the junction into `cracks`: insert the point into the other crack's polyline
    /// (the new segment keeps the cohesive flag of the segment it splits; arc lengths along
    /// that crack do not change). Writes `cracks[self.crack]`.
    pub fn insert_into(&self, cracks: &mut [Crack]) {
        if let (JunctionAt::Insert(s), Some(cr)) = (self.at, cracks.get_mut(self.crack)) {
            let flag = cr.cohesive.get(s).copied().unwrap_or(true);
            cr.points.insert(s + 1, self.point);
            cr.cohesive.insert(s + 1, flag);
        }
    }
}

/// The point of `cracks[j]` at parameter `u` of segment `s`, as a [`CrackHit`]: an existing
/// interior vertex within `snap` \[m\] is used instead; an error if the point lies within
/// `margin` \[m\] of the crack's first or last point (measured along the polyline).
fn hit_at(
    cracks: &[Crack],
    j: usize,
    s: usize,
    u: f64,
    snap: f64,
    margin: f64,
) -> Result<CrackHit, String> {
    let p = &cracks[j].points;
    let (c, d) = (p[s], p[s + 1]);
    let point = [c[0] + u * (d[0] - c[0]), c[1] + u * (d[1] - c[1])];
    let along: f64 = p.windows(2).take(s).map(|w| dist(w[0], w[1])).sum::<f64>() + dist(c, point);
    let total: f64 = p.windows(2).map(|w| dist(w[0], w[1])).sum();
    if along < margin || total - along < margin {
        return Err(format!(
            "it would meet crack {j} at {}, within 1.5 tip sizes of that crack's end; merging \
             at a crack's end is not supported",
            fmt_pt(point)
        ));
    }
    let near = |v: usize| (v > 0 && v + 1 < p.len() && dist(p[v], point) < snap).then_some(v);
    Ok(match near(s).or_else(|| near(s + 1)) {
        Some(v) => CrackHit {
            crack: j,
            point: p[v],
            at: JunctionAt::Vertex(v),
        },
        None => CrackHit {
            crack: j,
            point,
            at: JunctionAt::Insert(s),
        },
    })
}

/// The first crossing of the segment `tip` -> `reach` with a crack other than `own`: its
/// parameter t in (0, 1] along the segment and the hit. `snap` and `margin` \[m\] as in
/// [`hit_at`] (an error from it is passed on). Reads the cracks.
pub fn first_crack_hit(
    cracks: &[Crack],
    own: usize,
    tip: Point,
    reach: Point,
    snap: f64,
    margin: f64,
) -> Result<Option<(f64, CrackHit)>, String> {
    let e = sub(reach, tip);
    let mut best: Option<(f64, usize, usize, f64)> = None; // (t, crack, segment, u)
    for (j, cr) in cracks.iter().enumerate() {
        if j == own {
            continue;
        }
        for (s, w) in cr.points.windows(2).enumerate() {
            let f = sub(w[1], w[0]);
            let denom = cross_vec(e, f);
            if denom == 0.0 {
                continue; // parallel: a sideways approach, see `nearest_crack`
            }
            let ca = sub(w[0], tip);
            let (t, u) = (cross_vec(ca, f) / denom, cross_vec(ca, e) / denom);
            let better = best.is_none_or(|b| t < b.0);
            if t > 1e-12 && t <= 1.0 && (0.0..=1.0).contains(&u) && better {
                best = Some((t, j, s, u));
            }
        }
    }
    match best {
        Some((t, j, s, u)) => Ok(Some((t, hit_at(cracks, j, s, u, snap, margin)?))),
        None => Ok(None),
    }
}

/// The nearest crack other than `own` that the segment `tip` -> `point` comes within
/// `margin` \[m\] of without crossing it: the distance from `point` to it \[m\] and the hit at
/// the point of it nearest to `point` (the increment is snapped there). An error if the
/// segment passes within `margin` of a crack while its end `point` does not (it would pass
/// by that crack's end), or from [`hit_at`]. Reads the cracks.
pub fn nearest_crack(
    cracks: &[Crack],
    own: usize,
    tip: Point,
    point: Point,
    snap: f64,
    margin: f64,
) -> Result<Option<(f64, CrackHit)>, String> {
    let mut best: Option<(f64, usize, usize, f64)> = None; // (distance, crack, segment, u)
    for (j, cr) in cracks.iter().enumerate() {
        if j == own {
            continue;
        }
        let mut passes = false;
        for (s, w) in cr.points.windows(2).enumerate() {
            let (u, foot) = project_on_segment(point, w[0], w[1]);
            let d = dist(foot, point);
            if d < margin && best.is_none_or(|b| d < b.0) {
                best = Some((d, j, s, u));
            }
            passes |= crate::geometry::segment_distance(tip, point, w[0], w[1]) < margin;
        }
        if passes && best.is_none_or(|b| b.1 != j) {
            return Err(format!(
                "the increment from {} to {} passes within 1.5 tip sizes of crack {j} \
                 without meeting it (by its end); merging at a crack's end is not supported",
                fmt_pt(tip),
                fmt_pt(point)
            ));
        }
    }
    match best {
        Some((d, j, s, u)) => Ok(Some((d, hit_at(cracks, j, s, u, snap, margin)?))),
        None => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::CrackEnd;

    fn crack(points: &[Point], start: CrackEnd, end: CrackEnd) -> Crack {
        Crack {
            points: points.to_vec(),
            start,
            end,
            cohesive: vec![false; points.len() - 1],
        }
    }

    /// crack 0 along y = 1 from x = 0 to 4 (a vertex at x = 2.05), crack 1 a tip at (1, 0)
    /// growing up: it meets crack 0 at (1, 1), inserted into segment 0.
    #[test]
    fn a_crossing_is_clipped_onto_the_other_crack_and_near_vertices_are_reused() {
        use CrackEnd::{Arrested, Mouth, Tip};
        let c0 = crack(&[[0.0, 1.0], [2.05, 1.0], [4.0, 1.0]], Mouth, Arrested);
        let c1 = crack(&[[1.0, -1.0], [1.0, 0.0]], Mouth, Tip);
        let mut cracks = vec![c0, c1];
        let (t, hit) = first_crack_hit(&cracks, 1, [1.0, 0.0], [1.0, 1.5], 0.1, 0.15)
            .unwrap()
            .unwrap();
        assert!((t - 1.0 / 1.5).abs() < 1e-15);
        assert_eq!(hit.at, JunctionAt::Insert(0));
        assert_eq!(hit.point, [1.0, 1.0]);
        hit.insert_into(&mut cracks);
        assert_eq!(cracks[0].points[1], [1.0, 1.0]);
        assert_eq!(cracks[0].cohesive.len(), 3);
        // 0.05 from the vertex at x = 2.05: that vertex is the junction
        let (_, hit) = first_crack_hit(&cracks, 1, [2.0, 0.0], [2.0, 1.5], 0.1, 0.15)
            .unwrap()
            .unwrap();
        assert_eq!(hit.at, JunctionAt::Vertex(2));
        assert_eq!(hit.point, [2.05, 1.0]);
        // near crack 0's end (x = 4): refused
        let e = first_crack_hit(&cracks, 1, [3.9, 0.0], [3.9, 1.5], 0.1, 0.15).unwrap_err();
        assert!(e.contains("crack's end"), "{e}");
        // its own crack is never a hit
        assert!(
            first_crack_hit(&cracks, 0, [1.0, 0.0], [1.0, 1.5], 0.1, 0.15)
                .unwrap()
                .is_none()
        );
    }

    #[test]
    fn a_sideways_approach_snaps_to_the_nearest_point() {
        use CrackEnd::{Arrested, Tip};
        let cracks = vec![
            crack(&[[0.0, 1.0], [4.0, 1.0]], Arrested, Arrested),
            crack(&[[1.0, 0.0], [1.5, 0.5]], Tip, Tip),
        ];
        // ending 0.1 below crack 0, within the margin 0.15: snapped straight up to it
        let (d, hit) = nearest_crack(&cracks, 1, [1.5, 0.5], [1.9, 0.9], 0.1, 0.15)
            .unwrap()
            .unwrap();
        assert!((d - 0.1).abs() < 1e-12);
        assert!(dist(hit.point, [1.9, 1.0]) < 1e-12);
        // farther than the margin: nothing
        assert!(nearest_crack(&cracks, 1, [1.5, 0.5], [1.7, 0.7], 0.1, 0.15)
            .unwrap()
            .is_none());
        // passing by crack 0's end at (0, 1) within the margin: refused
        let e = nearest_crack(&cracks, 1, [-0.1, 1.4], [-0.1, 0.6], 0.1, 0.15).unwrap_err();
        assert!(e.contains("passes within"), "{e}");
    }
}
