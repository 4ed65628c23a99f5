//! The advance step: one new segment of length da per triggered tip.

use super::history::{load_point, static_load_force};
use super::merge::{self, CrackHit};
use super::records::{CriterionAngles, IncrementRecord, TipEnd};
use super::{Advanced, Event, Run};
use crate::case::{dist, Case, CrackEnd, Geometry, Point};
use crate::error::Result;
use crate::geometry;
use crate::mesh::Mesh;
use crate::solve::explicit::Solver;
use crate::tip::criterion::Direction;

impl Run<'_> {
    /// Advance: reads the tips and directions, and the equilibrium state the directions
    /// were taken on (its load-point reaction goes into the records; `solver` is put back
    /// to its own state afterwards); writes the new geometry (one cohesive segment of length
    /// da per triggered tip, ended on the boundary when it would reach it) and the increment
    /// records of `path.json`. Returns, per crack, the length added
    /// at its first point (arc lengths along that crack shift by it).
    pub(super) fn advance_step(
        &mut self,
        k: usize,
        solver: &mut Solver,
        mesh: &Mesh,
        tips: &[(usize, f64)],
        dirs: &[Direction],
    ) -> Result<Advanced> {
        let case = self.case;
        let static_force = match self.carry.equilibrium_u.take() {
            Some(u) => Some(static_load_force(case, solver, u)?),
            None => None,
        };
        let (load_u, load_f) = load_point(case, solver);
        if let Some(f) = static_force {
            let peak = self.rec.summary.peak_static_load_n.get_or_insert(0.0);
            *peak = peak.max(f.abs());
        }
        let mut shifts = vec![0.0; self.geometry.cracks.len()];
        for (&(i, value), d) in tips.iter().zip(dirs) {
            let tip = mesh.tips[i];
            let heading = tip.direction[1].atan2(tip.direction[0]) + d.theta_p_deg.to_radians();
            let step = match advance_tip(case, &self.geometry, tip.crack, tip.at_end, heading) {
                Ok(step) => step,
                Err(message) => {
                    self.write_path()?;
                    return Ok(Advanced::WouldMerge(message));
                }
            };
            if let Some(hit) = step.on_crack {
                hit.insert_into(&mut self.geometry.cracks);
            }
            let crack = &mut self.geometry.cracks[tip.crack];
            if tip.at_end {
                crack.points.push(step.point);
                crack.cohesive.push(true);
                if step.cut {
                    crack.end = CrackEnd::Mouth;
                }
            } else {
                shifts[tip.crack] += dist(step.point, crack.points[0]);
                crack.points.insert(0, step.point);
                crack.cohesive.insert(0, true);
                if step.cut {
                    crack.start = CrackEnd::Mouth;
                }
            }
            if self.rec.summary.increments == 0 {
                self.rec.summary.samples_before_first_trigger = Some(self.rec.balance.len());
            }
            self.rec.summary.increments += 1;
            let rec = IncrementRecord {
                iteration: k,
                crack: tip.crack,
                end: if tip.at_end {
                    TipEnd::End
                } else {
                    TipEnd::Start
                },
                time: solver.time(),
                load_factor: self.carry.load_factor,
                load_displacement: load_u,
                load_force: load_f,
                static_load_force: static_force,
                tip: tip.position,
                theta_p_deg: d.theta_p_deg,
                heading_deg: heading.to_degrees(),
                theta_norm_deg: d.theta_norm_deg.clone(),
                theta_sed_deg: d.theta_sed_deg.clone(),
                trigger_value: value,
                fallback: d.fallback.clone(),
                cut: step.cut,
                rings: d.rings.clone(),
                k: d.k,
                k_note: d.k_note.clone(),
                criteria: CriterionAngles::of(d),
            };
            self.report(&Event::Increment {
                count: self.rec.summary.increments,
                record: &rec,
                new_tip: step.point,
            });
            self.rec.path.increments.push(rec);
        }
        // cut means separated: a tip that ended on a hole leaves the body in one piece
        self.carry.cut = geometry::pieces(&self.geometry) > 1;
        self.write_path()?;
        Ok(Advanced::Geometry(shifts))
    }
}

/// Result of advancing one tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipStep {
    /// New end point of the crack \[m\].
    pub point: Point,
    /// The segment ends on a free boundary, a hole or another crack (the end becomes a
    /// mouth; whether the body is separated is [`geometry::pieces`]'s).
    pub cut: bool,
    /// The segment ends on another crack (merging): where, to be put into that crack's
    /// polyline ([`CrackHit::insert_into`]).
    pub on_crack: Option<CrackHit>,
}

/// A new segment from the tip of `crack` (its last point if `at_end`, else its first) in the
/// absolute direction `heading` \[rad\], of length da. If it would reach or pass the outer
/// boundary, a hole or another crack, or end closer than [`CUT_MARGIN`] x size_tip to one,
/// it ends on the nearest of them instead, and the end becomes a mouth (on another crack:
/// [`super::merge`], a T junction). Meeting this crack's own earlier segments, or another
/// crack near its end, is an error (the run stops there).
pub fn advance_tip(
    case: &Case,
    g: &Geometry,
    crack: usize,
    at_end: bool,
    heading: f64,
) -> std::result::Result<TipStep, String> {
    let c = &g.cracks[crack];
    let tip = if at_end {
        c.points[c.points.len() - 1]
    } else {
        c.points[0]
    };
    let da = case.propagation.increment_length;
    let margin = CUT_MARGIN * case.mesh.size_tip;
    let snap = 0.5 * case.mesh.size_tip;
    let dir = [heading.cos(), heading.sin()];
    let reach = [
        tip[0] + (da + margin) * dir[0],
        tip[1] + (da + margin) * dir[1],
    ];
    let on_boundary = |point| TipStep {
        point,
        cut: true,
        on_crack: None,
    };
    let on_crack = |hit: CrackHit| TipStep {
        point: hit.point,
        cut: true,
        on_crack: Some(hit),
    };
    let boundary = geometry::first_boundary_hit(&g.outer, &g.arcs, &g.holes, tip, reach);
    let other =
        merge::first_crack_hit(&g.cracks, crack, tip, reach, snap, margin).map_err(|m| {
            format!(
                "the increment of crack {crack} from {}: {m}",
                geometry::fmt_pt(tip)
            )
        })?;
    match (boundary, other) {
        (Some(b), Some((t, hit))) => {
            return Ok(if t < b.t {
                on_crack(hit)
            } else {
                on_boundary(b.point)
            })
        }
        (Some(b), None) => return Ok(on_boundary(b.point)),
        (None, Some((_, hit))) => return Ok(on_crack(hit)),
        (None, None) => {}
    }
    let point = [tip[0] + da * dir[0], tip[1] + da * dir[1]];
    own_crack_clear(g, crack, at_end, tip, point, margin)?;
    // Too close sideways to the boundary or another crack (running along it): end on its
    // nearest point.
    let (spot, d) = geometry::locate_mouth(&g.outer, &g.arcs, &g.holes, point);
    let near = merge::nearest_crack(&g.cracks, crack, tip, point, snap, margin)
        .map_err(|m| format!("crack {crack}: {m}"))?;
    match near {
        Some((dc, hit)) if dc <= d => Ok(on_crack(hit)),
        _ if d < margin => Ok(on_boundary(geometry::spot_point(
            &g.outer, &g.arcs, &g.holes, spot,
        ))),
        _ => Ok(TipStep {
            point,
            cut: false,
            on_crack: None,
        }),
    }
}

/// The new segment tip -> `point` of `crack` keeps `margin` \[m\] clear of the crack's own
/// earlier segments (an error otherwise: a crack does not merge into itself). Reads the
/// crack's points.
fn own_crack_clear(
    g: &Geometry,
    crack: usize,
    at_end: bool,
    tip: Point,
    point: Point,
    margin: f64,
) -> std::result::Result<(), String> {
    let own = &g.cracks[crack];
    let nseg = own.points.len() - 1;
    for s in 0..nseg {
        if (at_end && s + 1 == nseg) || (!at_end && s == 0) {
            continue;
        }
        let (a, b) = (own.points[s], own.points[s + 1]);
        // The segment before the tip's own shares a vertex with it, so the new segment
        // is always just da from it: what must keep clear is the new end point.
        let neighbour = (at_end && s + 2 == nseg) || (!at_end && s == 1);
        let d = if neighbour {
            geometry::point_segment_distance(point, a, b)
        } else {
            geometry::segment_distance(tip, point, a, b)
        };
        if d < margin {
            return Err(format!(
                "the increment of crack {crack} from {} to {} would meet its own segment {s}; \
                 a crack does not merge into itself",
                geometry::fmt_pt(tip),
                geometry::fmt_pt(point)
            ));
        }
    }
    Ok(())
}

/// An increment that would end closer than this many tip sizes to a free boundary ends on
/// it (the geometry checks refuse a tip within one tip size of a line) \[-\].
pub const CUT_MARGIN: f64 = 1.5;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::warnings::tests::square_case;

    #[test]
    fn increments_of_one_tip_size_may_follow_each_other_with_a_kink() {
        // da = h < CUT_MARGIN h: the second increment starts da from the notch segment
        // whatever its direction; only its end point must keep clear of it.
        let case = square_case(0.01);
        let mut g = case.geometry.clone();
        let first = advance_tip(&case, &g, 0, true, 75f64.to_radians()).expect("first");
        g.cracks[0].points.push(first.point);
        g.cracks[0].cohesive.push(true);
        let second = advance_tip(&case, &g, 0, true, 60f64.to_radians()).expect("second");
        assert!(!second.cut);
        // Turning back onto the notch is still refused.
        let back = advance_tip(&case, &g, 0, true, (-100f64).to_radians());
        assert!(back.is_err(), "{back:?}");
    }

    #[test]
    fn an_increment_onto_another_crack_ends_on_it_and_the_nearer_of_boundary_and_crack_wins() {
        use crate::case::{Crack, CrackEnd};
        // square_case: crack 0 from (0.5, 0) up to (0.5, 0.2), size_tip 0.01 (margin 0.015)
        let case = square_case(0.05);
        let mut g = case.geometry.clone();
        // crack 1 across, 0.03 above the tip: inside da + margin = 0.065
        g.cracks.push(Crack {
            points: vec![[0.3, 0.23], [0.7, 0.23]],
            start: CrackEnd::Arrested,
            end: CrackEnd::Arrested,
            cohesive: vec![true],
        });
        let up = 90f64.to_radians();
        let step = advance_tip(&case, &g, 0, true, up).expect("ends on crack 1");
        assert!(step.cut);
        let hit = step.on_crack.expect("on a crack");
        assert_eq!(hit.crack, 1);
        assert!(dist(step.point, [0.5, 0.23]) < 1e-15, "{:?}", step.point);
        hit.insert_into(&mut g.cracks);
        assert_eq!(
            g.cracks[1].points,
            vec![[0.3, 0.23], [0.5, 0.23], [0.7, 0.23]]
        );
        assert_eq!(g.cracks[1].cohesive, vec![true, true]);
        // crack 1 farther than the reach: a plain increment
        g.cracks[1].points = vec![[0.3, 0.3], [0.7, 0.3]];
        g.cracks[1].cohesive = vec![true];
        let step = advance_tip(&case, &g, 0, true, up).expect("free");
        assert!(!step.cut && step.on_crack.is_none());
        // passing 0.005 from crack 1's first point: refused (no junction at a crack's end)
        g.cracks[1].points = vec![[0.505, 0.23], [0.7, 0.23]];
        let e = advance_tip(&case, &g, 0, true, up).unwrap_err();
        assert!(e.contains("crack's end"), "{e}");
        // near the top edge: the crack 0.01 ahead wins over the edge 0.05 ahead
        g.cracks[0].points[1] = [0.5, 0.95];
        g.cracks[1].points = vec![[0.3, 0.96], [0.7, 0.96]];
        let step = advance_tip(&case, &g, 0, true, up).expect("ends on crack 1");
        assert_eq!(step.on_crack.map(|h| h.crack), Some(1));
        assert!(dist(step.point, [0.5, 0.96]) < 1e-15);
        // and without it, on the edge
        g.cracks.pop();
        let step = advance_tip(&case, &g, 0, true, up).expect("ends on the edge");
        assert!(step.cut && step.on_crack.is_none() && dist(step.point, [0.5, 1.0]) < 1e-15);
    }
}
