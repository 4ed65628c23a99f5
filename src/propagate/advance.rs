//! The advance step: one new segment of length da per triggered tip.

use super::history::{load_point, static_load_force};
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
    /// The segment ends on a free boundary or a hole (the end becomes a mouth; whether the
    /// body is separated is [`geometry::pieces`]'s).
    pub cut: bool,
}

/// A new segment from the tip of `crack` (its last point if `at_end`, else its first) in the
/// absolute direction `heading` \[rad\], of length da. If it would reach or pass the outer
/// boundary or a hole, or end closer than [`CUT_MARGIN`] x size_tip to one, it ends on that
/// boundary instead, and the end becomes a mouth. Meeting another crack (or this crack's own
/// earlier segments) is an error: merging cracks is not supported.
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
    let dir = [heading.cos(), heading.sin()];
    let reach = [
        tip[0] + (da + margin) * dir[0],
        tip[1] + (da + margin) * dir[1],
    ];
    if let Some(hit) = geometry::first_boundary_hit(&g.outer, &g.arcs, &g.holes, tip, reach) {
        return Ok(TipStep {
            point: hit.point,
            cut: true,
        });
    }
    let point = [tip[0] + da * dir[0], tip[1] + da * dir[1]];
    for (j, other) in g.cracks.iter().enumerate() {
        let nseg = other.points.len() - 1;
        for s in 0..nseg {
            if j == crack && ((at_end && s + 1 == nseg) || (!at_end && s == 0)) {
                continue;
            }
            let (a, b) = (other.points[s], other.points[s + 1]);
            // The segment before the tip's own shares a vertex with it, so the new segment
            // is always just da from it: what must keep clear is the new end point.
            let neighbour = j == crack && ((at_end && s + 2 == nseg) || (!at_end && s == 1));
            let d = if neighbour {
                geometry::point_segment_distance(point, a, b)
            } else {
                geometry::segment_distance(tip, point, a, b)
            };
            if d < margin {
                return Err(format!(
                    "the increment of crack {crack} from {} to {} would meet crack {j} segment {s}; merging cracks is not supported",
                    geometry::fmt_pt(tip),
                    geometry::fmt_pt(point)
                ));
            }
        }
    }
    // Too close to the boundary sideways (running along it): end on its nearest point.
    let (spot, d) = geometry::locate_mouth(&g.outer, &g.arcs, &g.holes, point);
    if d < margin {
        return Ok(TipStep {
            point: geometry::spot_point(&g.outer, &g.arcs, &g.holes, spot),
            cut: true,
        });
    }
    Ok(TipStep { point, cut: false })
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
}
