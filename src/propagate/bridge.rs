//! The bridge step of the explicit method (`solver.bridge`): after a remesh, jump through
//! the quasi-static part of the load rise to just below the next trigger, as the static
//! start does for the first one, and let the explicit dynamics run from there.
//!
//! ```text
//!   load factor
//!    lambda*  ........................... x  trigger (explicit dynamics decide it)
//!    lambda_b ...................... o~~~~'   explicit from the bridged state
//!                                   /
//!    lambda_0 ------ o . . . . . . '          mapped state after the remesh
//!                    |<-- skipped: the static equilibrium path -->|
//!                   t_0                      t_b                    time
//! ```
//!
//! From the mapped state at t_0 (load factor lambda_0 = g(t_0) / g(t_ref)), the secant
//! equilibrium of [`crate::solve::secant`] (cohesive elements as springs of their secant
//! stiffness, damage grown with the load, never healing) is followed up to the load factor
//! lambda_b where the largest trigger ratio (trigger value / its limit, the explicit
//! trigger's own measure) is [`BRIDGE_FRACTION`]: the same fraction as the static start.
//! The solver then jumps to t_b = g^-1(lambda_b g(t_ref)) by the quasi-static increment
//! only: with u_s(lambda) the secant equilibria and v_s = g'(t) / g(t) u_s the velocity of
//! the frozen-damage response,
//!
//! ```text
//!   u_b = u_0 + u_s(lambda_b) - u_s(lambda_0),   v_b = v_0 + v_s(t_b) - v_s(t_0)
//! ```
//!
//! so the body's vibration about its equilibrium (u_0 - u_s(lambda_0), v_0 - v_s(t_0): the
//! stress waves of the last increment, which the explicit trigger reads) is carried through
//! the jump with its energy, frozen at its phase at t_0. In a linear elastic body with the
//! damage fixed that split into quasi-static response and free vibration is exact; only the
//! vibration's phase at t_b is not integrated. Replacing the state by the equilibrium
//! instead (dropping the vibration) was measured on the beam: the third trigger came 8.0%
//! later in load than the march's, whose stress waves carry it to the trigger earlier.
//!
//! Not applied (counted in the [`BridgeStats`] with the reason) where it is not the state
//! the explicit march would reach: the mapped state is dynamic (kinetic above
//! [`QUASI_STATIC_LIMIT`] of the strain energy: a running crack, whose stress waves may
//! trigger the tip below the static trigger load; without this guard the bridge delayed
//! the increments of `cases/pmma_running_crack` by up to 0.27 ms), or the trigger ratio is
//! already at the fraction at the current load (its own dynamics must decide), the load programme has
//! ended or never brings the tip there, damping is on, or the body is cut.
//!
//! # Energy bookkeeping
//! The skipped march is not integrated, so, as the static start does, the bridge declares
//! the work that brought the body to the bridged state. With H = strain + kinetic + stored
//! cohesive energy and D(h) the dissipation of the history h
//! ([`crate::solve::secant::dissipated`]):
//!
//! ```text
//!   W_coh' = W_coh + D(h_b) - D(h_0),     W_ext' = W_ext + (H_b + D(h_b)) - (H_0 + D(h_0))
//! ```
//!
//! so the balance residual W_ext + E_0 - (H + W_coh + W_damp) is the same after the bridge
//! as before it: the balance keeps measuring the explicit dynamics and the remeshes, and
//! the declared work is recorded ([`BridgeStats`]).

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::explicit::QUASI_STATIC_LIMIT;
use super::trigger::{trigger_check, watched_dofs, TriggerTips};
use super::Run;
use crate::case::{ramp_displacement, ramp_time_at, ramp_velocity, STATIC_START_FRACTION};
use crate::error::Result;
use crate::fem::cohesive::Bilinear;
use crate::mesh::Mesh;
use crate::solve::explicit::{EnergyCounters, Solver};
use crate::solve::linear::StaticProblem;
use crate::solve::quasi_static;
use crate::solve::secant::{self, CrackSystem, LoadRange, Reach, SecantParams};
use crate::tip::criterion::{self, TipPatch};

/// The bridge stops where the largest trigger ratio is this fraction \[-\] (the static
/// start's [`STATIC_START_FRACTION`]: close enough to skip most of the rise, far enough
/// below that the explicit dynamics, not the static state, decide the trigger).
pub const BRIDGE_FRACTION: f64 = STATIC_START_FRACTION;

/// The bridges of an explicit run with `solver.bridge` (`summary.json` `bridge`).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
pub struct BridgeStats {
    /// Remeshes after which the bridge jumped.
    pub applied: usize,
    /// Remeshes after which it did not, per reason.
    pub skipped_running: usize,
    pub skipped_other: usize,
    /// Time skipped over, all bridges \[s\].
    pub time_skipped_s: f64,
    /// Kinetic energy of the mapped states at the bridges, all bridges \[J\] (carried
    /// through the jump with the vibration, not dropped).
    pub kinetic_carried_j: f64,
    /// Work declared for the skipped parts of the load rise, all bridges \[J\].
    pub work_declared_j: f64,
    /// Load factor evaluations of the secant searches.
    pub load_factors: usize,
    /// Wall time of the bridges (part of `wall_s.solving`) \[s\].
    pub wall_s: f64,
}

/// Where a bridge ends: the secant equilibrium at lambda_b with its displacement \[m\] and
/// the history it started from, or why there is none; with the load factors evaluated.
enum Landing {
    At {
        eq: secant::Secant,
        u: Vec<f64>,
        /// The secant equilibrium's displacement at lambda_0 \[m\].
        u_0: Vec<f64>,
        floor: Vec<[f64; 2]>,
        evaluations: usize,
    },
    /// The trigger ratio is at the fraction already at the mapped state's load (the crack
    /// runs), or no growing tip.
    Running(usize),
    /// The load programme never brings the tip to the fraction, or the bridge cannot apply.
    NotReached(usize),
}

impl Run<'_> {
    /// Bridge (explicit mode, `solver.bridge`, after the map step): reads the mapped state
    /// in `solver` and the mesh; puts the solver at the secant equilibrium below the next
    /// trigger (module doc), or leaves it as it is and counts why.
    pub(super) fn bridge_step(
        &mut self,
        mesh: &Mesh,
        solver: &mut Solver,
        end_time: f64,
    ) -> Result<()> {
        let t0 = Instant::now();
        let case = self.case;
        let ramp_time = quasi_static::proportional_ramp(case)?;
        let g_ref = ramp_displacement(end_time, ramp_time);
        let t_0 = solver.time();
        let lambda_0 = ramp_displacement(t_0, ramp_time) / g_ref;
        let possible =
            !self.carry.cut && case.solver.damping == 0.0 && lambda_0 > 0.0 && lambda_0 < 1.0;
        let e = solver.energies();
        let landing = if possible && e.kinetic > QUASI_STATIC_LIMIT * e.strain {
            Landing::Running(0)
        } else if possible {
            let floor = solver.state()?.cohesive_delta_max;
            self.bridge_landing(mesh, &floor, lambda_0, end_time)?
        } else {
            Landing::NotReached(0)
        };
        let stats = self.rec.summary.bridge.get_or_insert_with(Default::default);
        let (eq, u, u_0, floor) = match landing {
            Landing::At {
                eq,
                u,
                u_0,
                floor,
                evaluations,
            } => {
                stats.load_factors += evaluations;
                (eq, u, u_0, floor)
            }
            Landing::Running(evaluations) => {
                stats.load_factors += evaluations;
                stats.skipped_running += 1;
                stats.wall_s += t0.elapsed().as_secs_f64();
                return Ok(());
            }
            Landing::NotReached(evaluations) => {
                stats.load_factors += evaluations;
                stats.skipped_other += 1;
                stats.wall_s += t0.elapsed().as_secs_f64();
                return Ok(());
            }
        };
        let t_b = ramp_time_at(eq.lambda * g_ref, ramp_time);
        let law = Bilinear::new(&case.cohesive);
        let e_0 = solver.energies();
        let d_0 = secant::dissipated(mesh, &law, case.thickness, &floor);
        let d_b = secant::dissipated(mesh, &law, case.thickness, &eq.history);
        let mut state = solver.state()?;
        let rate = |t: f64| ramp_velocity(t, ramp_time) / ramp_displacement(t, ramp_time);
        let (rate_0, rate_b) = (rate(t_0), rate(t_b));
        for (i, (ui, vi)) in state.u.iter_mut().zip(state.v.iter_mut()).enumerate() {
            *ui += u[i] - u_0[i];
            *vi += rate_b * u[i] - rate_0 * u_0[i];
        }
        state.time = t_b;
        state.cohesive_delta_max = eq.history;
        solver.set_state(&state)?;
        let e_b = solver.energies();
        let declared = (held(&e_b) + d_b) - (held(&e_0) + d_0);
        let c = solver.counters();
        solver.set_counters(EnergyCounters {
            external_work: c.external_work + declared,
            cohesive_dissipated: c.cohesive_dissipated + (d_b - d_0),
            ..c
        });
        let dt = t0.elapsed().as_secs_f64();
        let stats = self.rec.summary.bridge.get_or_insert_with(Default::default);
        stats.applied += 1;
        stats.time_skipped_s += t_b - t_0;
        stats.kinetic_carried_j += e_0.kinetic;
        stats.work_declared_j += declared;
        stats.wall_s += dt;
        self.rec.summary.wall_s.solving += dt;
        Ok(())
    }

    /// The secant equilibrium where the largest trigger ratio of the growing tips is
    /// [`BRIDGE_FRACTION`], searched from `lambda_0` up to the end of the programme with
    /// the history `floor` (delta_max per mesh pair \[m\]); with its full displacement.
    /// Reads the mesh and the (linear) case; the ratio is the explicit trigger's
    /// ([`trigger_check`]) on the equilibrium's displacement.
    fn bridge_landing(
        &self,
        mesh: &Mesh,
        floor: &[[f64; 2]],
        lambda_0: f64,
        end_time: f64,
    ) -> Result<Landing> {
        let case = self.case;
        let law = Bilinear::new(&case.cohesive);
        let TriggerTips {
            growing,
            rings,
            mut patches,
            pairs,
        } = TriggerTips::new(mesh, case);
        let watch = watched_dofs(mesh, &patches);
        let prob = StaticProblem::from_case(mesh, &self.solve_case, end_time)?;
        let sys = CrackSystem::new(&prob, law, floor, watch, SecantParams::default())?;
        let lame = crate::fem::material::Lame::of(&case.material);
        let mut u_buf = vec![0.0; 2 * mesh.n_nodes()];
        let ratio = |eq: &secant::Secant| -> Result<f64> {
            sys.watched_displacement(eq, &mut u_buf);
            let mut top = f64::NEG_INFINITY;
            for (j, &tip) in growing.iter().enumerate() {
                let t = &mesh.tips[tip];
                let patch: &mut TipPatch = &mut patches[j];
                let damage = pairs[j].map(|p| law.damage(eq.history[p][0].max(eq.history[p][1])));
                let (value, limit) = trigger_check(case, damage, || {
                    patch.update_linear(&u_buf, lame);
                    criterion::trigger_value(&*patch, t.position, t.direction, &rings)
                });
                top = top.max(value / limit / BRIDGE_FRACTION);
            }
            Ok(top)
        };
        let range = LoadRange {
            from: lambda_0,
            max: 1.0,
        };
        Ok(match secant::reach_trigger(&sys, range, floor, ratio)? {
            Reach::Triggered {
                eq, evaluations, ..
            } if eq.lambda > lambda_0 => Landing::At {
                u: sys.displacement(&eq)?,
                u_0: sys.displacement(&sys.equilibrium(lambda_0, floor, None)?)?,
                eq,
                floor: floor.to_vec(),
                evaluations,
            },
            Reach::Triggered { evaluations, .. } => Landing::Running(evaluations),
            Reach::NotReached { evaluations, .. } => Landing::NotReached(evaluations),
        })
    }
}

/// Strain + kinetic + stored cohesive energy \[J\].
fn held(e: &crate::solve::explicit::Energies) -> f64 {
    e.strain + e.kinetic + e.cohesive_elastic
}
