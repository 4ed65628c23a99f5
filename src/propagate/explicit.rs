//! The explicit strategy (the paper's): the explicit solver advanced to the trigger, with
//! an optional static start on iteration 0.

use std::time::Instant;

use super::history::{max_balance_error, HistoryRow};
use super::initiation::{plane_modulus, select_by_ratio, Site, SurfaceWatch};
use super::records::StaticStartRecord;
use super::trigger::{all_failed, trigger_check, TriggerTips, CHECK_EVERY};
use super::{Event, Run, SolveEnd};
use crate::case::{Case, Geometry, STATIC_START_FRACTION};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::solve::explicit::{RunEnd, Solver};
use crate::solve::quasi_static::{self, CohesiveStart, StaticField};
use crate::tip::criterion::{self, TipPatch};

/// Kinetic / strain energy ratio before the first trigger above which a run is reported as
/// not quasi-static (issue 4: "below 5% before the first trigger").
pub const QUASI_STATIC_LIMIT: f64 = 0.05;

/// Kinetic over strain energy on the approach to the first trigger \[-\]: with samples
/// (t \[s\], K \[J\], U \[J\]) up to the trigger at t_1, the ratio of the trapezoidal
/// integrals of K and U over t_1 / 2 <= t <= t_1. One instant's ratio swings with the phase
/// of the body's vibration (measured on the gelatin loaded 4x faster: 3.0% at the trigger on
/// one mesh, 7.2% on equally fine ones, while the integrals give 5.3-6.1% on all of them);
/// the integrals over several of its periods do not. None with fewer than two samples in
/// the window or no strain energy.
pub fn approach_ratio(samples: &[(f64, f64, f64)]) -> Option<f64> {
    let t1 = samples.last()?.0;
    let start = samples.partition_point(|s| s.0 < 0.5 * t1);
    let w = &samples[start..];
    let (mut k, mut u) = (0.0, 0.0);
    for p in w.windows(2) {
        let dt = p[1].0 - p[0].0;
        k += 0.5 * (p[0].1 + p[1].1) * dt;
        u += 0.5 * (p[0].2 + p[1].2) * dt;
    }
    (w.len() >= 2 && u > 0.0).then(|| k / u)
}

impl Run<'_> {
    /// Static start (explicit mode, iteration 0, `solver.static_start`): instead of ramping
    /// up step by step, put the solver at the quasi-static state of the load programme
    /// ([`StaticField::state_at`]: u and v = du/dt of the static solution) at the time t*
    /// where the first tip's trigger value (or watched surface node's sigma_1, with
    /// `initiation`) reaches [`STATIC_START_FRACTION`] of its limit ([`static_start_time`]); the counters declare W_ext = strain + kinetic energy there. Not applied (a
    /// note in `summary.json` says why) where that state is not what the explicit ramp-up
    /// reaches: cohesive elements in the initial mesh, damping, or no trigger before the
    /// end of the programme.
    pub(super) fn static_start_step(
        &mut self,
        mesh: &Mesh,
        solver: &mut Solver,
        end_time: f64,
    ) -> Result<()> {
        if !self.case.solver.static_start {
            return Ok(());
        }
        let t0 = Instant::now();
        let mut skip = |why: &str| {
            self.rec
                .summary
                .notes
                .push(format!("static start not applied: {why}"));
        };
        if solver.n_cohesive_active() > 0 {
            skip("the initial mesh has cohesive elements (their ramp-up is not elastic)");
            return Ok(());
        }
        if !self.case.tools.is_empty() {
            skip("the case has tools (the static field has no tool contact)");
            return Ok(());
        }
        if self.case.solver.damping > 0.0 {
            skip("damping is on (the ramp-up's damping work is not known statically)");
            return Ok(());
        }
        let field = StaticField::solve(mesh, self.case, end_time)?;
        let Some(time) =
            static_start_time(self.case, &self.geometry, mesh, &field).filter(|&t| t < end_time)
        else {
            skip("the load programme does not bring a tip or a watched surface near the trigger");
            return Ok(());
        };
        let (u, v) = field.state_at(time);
        quasi_static::set_static_state(solver, self.case, u, Some(v), time, CohesiveStart::Keep)?;
        let e = solver.energies();
        self.rec.summary.static_start = Some(StaticStartRecord {
            time_s: time,
            trigger_fraction: STATIC_START_FRACTION,
            strain_j: e.strain,
            kinetic_j: e.kinetic,
        });
        self.report(&Event::StaticStart {
            time,
            fraction: STATIC_START_FRACTION,
        });
        self.rec.summary.wall_s.solving += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Solve: advances the solver until a tip triggers, the cut body has failed, or the end
    /// of the load programme. The trigger is checked every [`CHECK_EVERY`] steps on the tip
    /// patches only (the stress recovered over the triangles around the tip).
    pub(super) fn solve_step(
        &mut self,
        mesh: &Mesh,
        solver: &mut Solver,
        end_time: f64,
    ) -> Result<SolveEnd> {
        let t0 = Instant::now();
        let case = self.case;
        let TriggerTips {
            growing,
            rings: trigger_rings,
            mut patches,
            pairs: tip_pairs,
        } = TriggerTips::new(mesh, case);
        // (tip, trigger value, value / limit) of every growing tip at the last check
        let mut ratios: Vec<(usize, f64, f64)> = Vec::with_capacity(growing.len());
        let mut site_top = f64::NEG_INFINITY;
        let watch = case
            .initiation
            .map(|i| SurfaceWatch::new(mesh, case, &self.geometry, i.min_spacing));
        let (e_plane, strength) = (plane_modulus(&case.material), case.cohesive.strength);
        let history = &mut self.io.history;
        let interval = case.solver.output_interval.unwrap_or(end_time / 1000.0);
        let cut = self.carry.cut;
        let balance = &mut self.rec.balance;
        let mut peak = self.rec.summary.peak_load_n;
        let crack_length: f64 = self.geometry.cracks.iter().map(|c| c.length()).sum();
        let mut io_err: Option<Error> = None;
        let before_first = self
            .rec
            .summary
            .kinetic_strain_ratio_first_trigger
            .is_none();
        let approach = &mut self.rec.approach;
        let tool_peaks = &mut self.rec.summary.tools;
        let mut stop_signal = None;
        let end = solver.run_until(end_time, CHECK_EVERY, &mut |s: &Solver| {
            stop_signal = crate::interrupt::requested();
            if stop_signal.is_some() {
                return true;
            }
            if before_first {
                let e = s.energies();
                approach.push((s.time(), e.kinetic, e.strain));
            }
            if s.time() >= history.next_time {
                let row = HistoryRow::sample(case, s, crack_length);
                peak = peak.max(row.load_force.abs());
                super::tool_summary::observe(tool_peaks, &row.tools);
                balance.push((
                    row.energies.external_work + row.energies.tool_work,
                    row.energies.balance_error,
                ));
                if let Err(e) = history.write(&row, interval) {
                    io_err = Some(e);
                    return true;
                }
            }
            if cut {
                return all_failed(s);
            }
            ratios.clear();
            for (j, &tip) in growing.iter().enumerate() {
                let t = &mesh.tips[tip];
                let stress = |patch: &mut TipPatch| {
                    patch.update(|e| {
                        let st = s.element_stress(e);
                        [st[0], st[1], st[2], s.element_sed(e)]
                    });
                    criterion::trigger_value(&*patch, t.position, t.direction, &trigger_rings)
                };
                let damage = tip_pairs[j]
                    .and_then(|p| s.cohesive_probe(p))
                    .map(|c| c.damage[0].max(c.damage[1]));
                let (value, limit) = trigger_check(case, damage, || stress(&mut patches[j]));
                ratios.push((tip, value, value / limit));
            }
            site_top = watch.as_ref().map_or(f64::NEG_INFINITY, |w| {
                w.top_ratio(mesh, s.displacement(), e_plane, strength)
            });
            top_ratio(&ratios, site_top) >= 1.0
        })?;
        let at_trigger =
            matches!(end, RunEnd::Stopped) && !cut && stop_signal.is_none() && io_err.is_none();
        let triggered = if at_trigger {
            self.tied(mesh, solver, watch, &ratios, site_top)
        } else {
            Vec::new()
        };
        if let Some(e) = io_err {
            return Err(e);
        }
        self.rec.summary.max_energy_balance_error = max_balance_error(&self.rec.balance);
        self.rec.summary.peak_load_n = peak;
        if self
            .rec
            .summary
            .kinetic_strain_ratio_first_trigger
            .is_none()
            && at_trigger
        {
            let e = solver.energies();
            let ratio = if e.strain > 0.0 {
                e.kinetic / e.strain
            } else {
                f64::INFINITY
            };
            self.rec.summary.kinetic_strain_ratio_first_trigger = Some(ratio);
            let mean = approach_ratio(&self.rec.approach).unwrap_or(ratio);
            self.rec.approach = Vec::new();
            self.rec.summary.kinetic_strain_ratio_approach = Some(mean);
            if mean > QUASI_STATIC_LIMIT {
                let w = format!(
                    "kinetic / strain energy is {:.1}% over the approach to the first trigger (t = {:.4e} s; {:.1}% at the trigger itself), above {:.0}%: the loading is too fast to be quasi-static and dynamic effects may change the path; lengthen the loading (lower the displacement velocity, longer ramp_time)",
                    100.0 * mean,
                    solver.time(),
                    100.0 * ratio,
                    100.0 * QUASI_STATIC_LIMIT
                );
                self.warn(w);
            }
        }
        self.rec.summary.solver_steps = solver.steps();
        self.rec.summary.wall_s.solving += t0.elapsed().as_secs_f64();
        Ok(match end {
            _ if stop_signal.is_some() => SolveEnd::Interrupted,
            RunEnd::EndTime => SolveEnd::EndOfLoad,
            RunEnd::Stopped if cut => SolveEnd::AllFailed,
            RunEnd::Stopped => SolveEnd::Triggered(triggered),
        })
    }

    /// At a trigger check that stopped the march (some ratio >= 1): reads the tips' ratios
    /// (tip, trigger value, value / limit) and the surface's largest sigma_1 / sigma_max
    /// `site_top`; returns the tips that advance, those past their limit or within
    /// `propagation.trigger_tie` of the largest ratio r_top (tips and sites):
    ///
    /// ```text
    ///   tip i advances  <=>  r_i >= 1  or  r_i >= r_top (1 - tie)                     [-]
    /// ```
    ///
    /// and writes the surface sites within the tie into `carry.initiations` (their headings
    /// from the explicit stress recovered on the surface band, [`select`]'s spacing and cap).
    fn tied(
        &mut self,
        mesh: &Mesh,
        solver: &Solver,
        watch: Option<SurfaceWatch<'_>>,
        ratios: &[(usize, f64, f64)],
        site_top: f64,
    ) -> Vec<(usize, f64)> {
        let case = self.case;
        let tie = case.propagation.trigger_tie;
        let top = top_ratio(ratios, site_top);
        self.carry.initiations.clear();
        if let (Some(init), Some(mut w)) = (case.initiation, watch) {
            if site_top >= top * (1.0 - tie) {
                let sites = w.sites(
                    mesh,
                    solver.displacement(),
                    &case.material,
                    |e| {
                        let st = solver.element_stress(e);
                        [st[0], st[1], st[2], solver.element_sed(e)]
                    },
                    case.propagation.theta_range_rad,
                );
                let strength = case.cohesive.strength;
                let ratios: Vec<(Site, f64)> =
                    sites.iter().map(|&s| (s, s.sigma_1 / strength)).collect();
                self.carry.initiations = select_by_ratio(&ratios, top, tie, &init);
            }
        }
        tied_tips(ratios, top, tie)
    }
}

/// The time \[s\] of the static start on `field` (the linear static solution at the
/// reference time): where the first tip's trigger value, or with `initiation` the
/// first watched surface node's sigma_1 (edge strain, [`SurfaceWatch::top_ratio`]),
/// reaches [`STATIC_START_FRACTION`] of its limit. The static solution scales with the
/// load factor lambda, so a surface ratio r_ref at the reference gives
/// lambda = fraction / r_ref. None if neither ever gets there.
fn static_start_time(
    case: &Case,
    geometry: &Geometry,
    mesh: &Mesh,
    field: &StaticField,
) -> Option<f64> {
    let limit = STATIC_START_FRACTION * quasi_static::trigger_stress(case);
    let tips = field.reach(limit).map_or(f64::INFINITY, |r| r.load_factor);
    let surface = case.initiation.map_or(f64::INFINITY, |i| {
        let w = SurfaceWatch::new(mesh, case, geometry, i.min_spacing);
        let r = w.top_ratio(
            mesh,
            &field.u_ref,
            plane_modulus(&case.material),
            case.cohesive.strength,
        );
        if r > 0.0 {
            STATIC_START_FRACTION / r
        } else {
            f64::INFINITY
        }
    });
    let lambda = tips.min(surface);
    lambda
        .is_finite()
        .then(|| crate::case::ramp_time_at(lambda * field.g_ref, field.ramp_time))
}

/// Of the tips' ratios (tip, value, value / limit), the (tip, value) of those past their
/// limit or within `tie` of the largest ratio `top` ([`Run::tied`]).
fn tied_tips(ratios: &[(usize, f64, f64)], top: f64, tie: f64) -> Vec<(usize, f64)> {
    ratios
        .iter()
        .filter(|r| r.2 >= 1.0 || r.2 >= top * (1.0 - tie))
        .map(|r| (r.0, r.1))
        .collect()
}

/// The largest of the tips' ratios (tip, value, value / limit) and the surface's
/// `site_top` \[-\]; -inf if there are none.
fn top_ratio(ratios: &[(usize, f64, f64)], site_top: f64) -> f64 {
    ratios.iter().map(|r| r.2).fold(site_top, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tips_past_the_limit_or_within_the_tie_of_the_largest_ratio_advance() {
        let ratios = [
            (0, 1.0, 1.02),
            (1, 1.0, 0.99),
            (2, 1.0, 0.95),
            (3, 1.0, 1.001),
        ];
        let tips =
            |top, tie| -> Vec<usize> { tied_tips(&ratios, top, tie).iter().map(|t| t.0).collect() };
        // tie 0 (the explicit default): only the tips past their limit
        assert_eq!(tips(1.02, 0.0), vec![0, 3]);
        // 3% below 1.02 is 0.9894: tip 1 joins, tip 2 does not
        assert_eq!(tips(1.02, 0.03), vec![0, 1, 3]);
        // a surface site's ratio 1.2 on top: tips within the tie of it, and those past 1
        assert_eq!(tips(1.2, 0.2), vec![0, 1, 3]);
        assert_eq!(top_ratio(&ratios, 1.2), 1.2);
        assert_eq!(top_ratio(&ratios, f64::NEG_INFINITY), 1.02);
    }

    #[test]
    fn approach_ratio_averages_over_the_phase_of_a_vibration() {
        // U = t^2 ramps up while K = c U (1 + sin(w t)) swings: one instant reads anything
        // from 0 to 2c, the integrals over many periods give c.
        let c = 0.04;
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let samples: Vec<(f64, f64, f64)> = (0..=20_000)
            .map(|i| {
                let t = 1e-4 * i as f64;
                (t, c * t * t * (1.0 + (w * t).sin()), t * t)
            })
            .collect();
        let r = approach_ratio(&samples).expect("a ratio");
        assert!((r - c).abs() < 0.01 * c, "{r}");
        // The window is the second half: a start-up transient before t_1 / 2 is ignored.
        let mut spiky = samples.clone();
        for s in spiky.iter_mut().take(5_000) {
            s.1 = 100.0 * s.2 + 1.0;
        }
        assert!((approach_ratio(&spiky).unwrap() - r).abs() < 1e-12);
        assert_eq!(approach_ratio(&samples[..1]), None);
        assert_eq!(approach_ratio(&[]), None);
    }
}
