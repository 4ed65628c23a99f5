//! The static linear-elastic field of a mesh under the case's load programme, scaled to the
//! trigger: the solve step of the quasi-static mode and the static start of the explicit one.
//!
//! # Proportional loading
//! The quasi-static mode needs the loads to grow in proportion: every displacement load
//! follows `velocity x ramp_displacement(t, T)` with one ramp time T, and there is no
//! traction load ([`proportional_ramp`] checks it). Then, on a fixed mesh, the linear static
//! solution is
//!
//! ```text
//!   u(t) = g(t) / g(t_ref) u_ref,   g = ramp_displacement(., T),   u_ref = K^-1 f(t_ref)
//! ```
//!
//! and every stress, in particular the trigger value s_i of tip i (largest sigma_norm on the
//! trigger ring, [`crate::tip::criterion::trigger_value`]), scales with the load factor
//! lambda = g(t) / g(t_ref) (a maximum of linear functions, scaled by lambda > 0). One solve
//! at t_ref = end_time gives everything:
//!
//! ```text
//!   lambda_i = s_trigger / s_i(u_ref)    (tips with s_i > 0 only)
//!   lambda*  = min_i lambda_i,           t* = g^-1(lambda* g(t_ref))   (case::ramp_time_at)
//! ```
//!
//! The trigger stress s_trigger is `propagation.trigger.stress`; with a damage trigger it is
//! the cohesive strength (the crack faces are free, there is no damage to read; the same
//! rule as for a notch tip in the explicit mode). Tips with lambda_i within [`TIE`] of
//! lambda* trigger together (a symmetric pair of tips).
//!
//! # The quasi-static velocity field
//! Along the same programme du/dt = g'(t) / g(t_ref) u_ref, g' = ramp_velocity: the velocity
//! of a body loaded slowly enough to stay in equilibrium (kinetic energy is neglected in the
//! static solve). The static start uses it as the explicit solver's initial velocity.

use crate::case::{
    ramp_displacement, ramp_time_at, ramp_velocity, Case, Load, MaterialModel, Trigger,
};
use crate::error::{Error, Result};
use crate::fem::material::Lame;
use crate::mesh::Mesh;
use crate::solve::explicit::{EnergyCounters, Solver};
use crate::solve::linear::StaticProblem;
use crate::tip::criterion::{self, DirectionSettings, TipPatch};

/// Tips whose load factor is within this relative margin of the smallest trigger together
/// \[-\].
pub const TIE: f64 = 1e-3;

/// The ramp time T \[s\] shared by all displacement loads, if the programme is proportional
/// (module doc); otherwise an error naming what breaks it.
pub fn proportional_ramp(case: &Case) -> Result<f64> {
    let err = |message: String| Error::CaseValue {
        path: case.source.clone(),
        field: "loads".into(),
        message,
    };
    let mut ramp: Option<f64> = None;
    for (i, l) in case.loads.iter().enumerate() {
        match l {
            Load::Fixed { .. } => {}
            Load::Displacement { ramp_time, .. } => match ramp {
                None => ramp = Some(*ramp_time),
                Some(t) if (t - ramp_time).abs() <= 1e-12 * t.abs().max(*ramp_time) => {}
                Some(t) => {
                    return Err(err(format!(
                        "loads[{i}] ramps over {ramp_time} s, an earlier displacement load over {t} s: \
                         the static solve needs proportional loading (one ramp time)"
                    )))
                }
            },
            Load::Traction { .. } => {
                return Err(err(format!(
                    "loads[{i}] is a traction: the static solve (quasi-static mode, static start) \
                     supports displacement loads only (a traction's step ramp is not \
                     proportional to a displacement's)"
                )))
            }
        }
    }
    ramp.ok_or_else(|| err("the static solve needs at least one displacement load to scale".into()))
}

/// The case the static field is computed for: the same, linear elastic with the case's E
/// and nu. For a neo-Hookean case these are its small-strain moduli (the cheap
/// approximation of a body that strains by tens of percent before it tears).
pub fn linear_case(case: &Case) -> Case {
    let mut c = case.clone();
    c.material.model = MaterialModel::LinearElastic;
    c
}

/// The stress the trigger value is compared with \[Pa\] (module doc).
pub fn trigger_stress(case: &Case) -> f64 {
    match case.propagation.trigger {
        Trigger::Stress(s) => s,
        Trigger::Damage(_) => case.cohesive.strength,
    }
}

/// The static field of one mesh at the reference time, and the trigger values it gives.
#[derive(Debug, Clone)]
pub struct StaticField {
    /// Reference time t_ref \[s\].
    pub t_ref: f64,
    /// g(t_ref) = ramp_displacement(t_ref, T) \[s\].
    pub g_ref: f64,
    /// Ramp time T \[s\].
    pub ramp_time: f64,
    /// u_ref, flat \[m\] (crack faces free).
    pub u_ref: Vec<f64>,
    /// Per growing tip (index into `mesh.tips`): its trigger value at u_ref \[Pa\].
    pub values: Vec<(usize, f64)>,
}

/// When the first tip reaches a given fraction of the trigger stress.
#[derive(Debug, Clone, PartialEq)]
pub struct Reached {
    /// lambda = g(t*) / g(t_ref) \[-\].
    pub load_factor: f64,
    /// t* \[s\] (may lie beyond t_ref: the programme does not reach it).
    pub time: f64,
    /// The tips that reach it, with their trigger value at t* \[Pa\].
    pub tips: Vec<(usize, f64)>,
}

impl StaticField {
    /// Solve the linear static problem of `case` on `mesh` at `t_ref` (crack faces free: no
    /// springs) and evaluate each growing tip's trigger value on the ring of radius
    /// `propagation.trigger_radius` (the same code as the explicit trigger).
    pub fn solve(mesh: &Mesh, case: &Case, t_ref: f64) -> Result<StaticField> {
        let ramp_time = proportional_ramp(case)?;
        let g_ref = ramp_displacement(t_ref, ramp_time);
        if g_ref.is_nan() || g_ref <= 0.0 {
            return Err(Error::StaticSolve(format!(
                "reference time {t_ref} s: the load programme has not started"
            )));
        }
        let u_ref = StaticProblem::from_case(mesh, case, t_ref)?.solve()?;
        let rings = DirectionSettings::trigger(&case.propagation);
        let lame = Lame::of(&case.material);
        let values = (0..mesh.tips.len())
            .filter(|&i| mesh.tips[i].grows)
            .map(|i| {
                let t = &mesh.tips[i];
                let mut patch = TipPatch::new(mesh, t.position, &rings.ring_radii);
                patch.update_linear(&u_ref, lame);
                (
                    i,
                    criterion::trigger_value(&patch, t.position, t.direction, &rings),
                )
            })
            .collect();
        Ok(StaticField {
            t_ref,
            g_ref,
            ramp_time,
            u_ref,
            values,
        })
    }

    /// The first load at which a tip's trigger value reaches `stress` \[Pa\]; `None` if no
    /// growing tip is in tension on its ring (the load never triggers it).
    pub fn reach(&self, stress: f64) -> Option<Reached> {
        self.reach_tied(stress, TIE)
    }

    /// [`StaticField::reach`] with the tips whose load factor is within `tie` of the
    /// smallest triggering together (`propagation.trigger_tie`).
    pub fn reach_tied(&self, stress: f64, tie: f64) -> Option<Reached> {
        let factors: Vec<(usize, f64, f64)> = self
            .values
            .iter()
            .filter(|(_, s)| *s > 0.0 && s.is_finite())
            .map(|&(i, s)| (i, stress / s, s))
            .collect();
        let lam = factors.iter().map(|f| f.1).fold(f64::INFINITY, f64::min);
        if !lam.is_finite() {
            return None;
        }
        let tips = factors
            .iter()
            .filter(|f| f.1 <= lam * (1.0 + tie))
            .map(|&(i, _, s)| (i, lam * s))
            .collect();
        Some(Reached {
            load_factor: lam,
            time: ramp_time_at(lam * self.g_ref, self.ramp_time),
            tips,
        })
    }

    /// The quasi-static displacement and velocity at time t (module doc) \[m\], \[m/s\].
    pub fn state_at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let a = ramp_displacement(t, self.ramp_time) / self.g_ref;
        let b = ramp_velocity(t, self.ramp_time) / self.g_ref;
        (
            self.u_ref.iter().map(|x| a * x).collect(),
            self.u_ref.iter().map(|x| b * x).collect(),
        )
    }
}

/// The cohesive history [`set_static_state`] leaves in the solver.
#[derive(Debug, Clone, PartialEq)]
pub enum CohesiveStart {
    /// The solver's own.
    Keep,
    /// Every cohesive element removed: the crack faces free.
    Free,
    /// This delta_max per mesh pair \[m\], with the energy its damage has dissipated \[J\].
    Given {
        history: Vec<[f64; 2]>,
        dissipated: f64,
    },
}

/// Put `solver` in the state (u, v) at time `t`, resuming its step count, with the cohesive
/// history `cohesive`. `v = None` is a static snapshot: every velocity zero, the prescribed
/// nodes' too ([`Solver::hold_still`]).
/// The energy counters declare the state reached by work: W_ext = strain + kinetic + stored
/// cohesive energy + the dissipation of a given history, so the energy balance starts at
/// zero error.
pub fn set_static_state(
    solver: &mut Solver,
    case: &Case,
    u: Vec<f64>,
    v: Option<Vec<f64>>,
    t: f64,
    cohesive: CohesiveStart,
) -> Result<()> {
    let mut s = solver.state()?;
    let still = v.is_none();
    s.v = v.unwrap_or_else(|| vec![0.0; u.len()]);
    s.u = u;
    s.time = t;
    s.counters = EnergyCounters::default();
    let mut dissipated = 0.0;
    match cohesive {
        CohesiveStart::Keep => {}
        CohesiveStart::Free => {
            let df = case.cohesive.delta_f();
            for d in &mut s.cohesive_delta_max {
                *d = [df, df];
            }
        }
        CohesiveStart::Given {
            history,
            dissipated: w,
        } => {
            s.cohesive_delta_max = history;
            dissipated = w;
        }
    }
    solver.set_state(&s)?;
    if still {
        solver.hold_still();
    }
    let e = solver.energies();
    solver.set_counters(EnergyCounters {
        external_work: e.strain + e.kinetic + e.cohesive_elastic + dissipated,
        cohesive_dissipated: dissipated,
        ..EnergyCounters::default()
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(loads: &str) -> Case {
        let text = format!(
            r#"{{
            "name": "t",
            "geometry": {{"outer": [[0,0],[1,0],[1,1],[0,1]],
                         "cracks": [{{"points": [[0,0.5],[0.3,0.5]], "start": "mouth", "end": "tip"}}]}},
            "boundaries": {{"bottom": {{"edge": 0}}, "top": {{"edge": 2}}}},
            "thickness": 0.01,
            "material": {{"model": "linear_elastic", "young_modulus": 1e9, "poisson_ratio": 0.3, "density": 1000}},
            "cohesive": {{"strength": 1e6, "fracture_energy": 100}},
            "loads": [{loads}],
            "mesh": {{"size_tip": 0.01, "size_crack": 0.02, "size_far": 0.1}}
        }}"#
        );
        Case::from_json(&text, std::path::Path::new("t.json")).expect("valid")
    }

    #[test]
    fn proportional_loading_is_required_and_named() {
        let fixed = r#"{"type": "fixed", "boundary": "bottom", "components": ["x", "y"]}"#;
        let disp = |ramp: f64| {
            format!(
                r#"{{"type": "displacement", "boundary": "top", "component": "y", "velocity": 0.01, "ramp_time": {ramp}}}"#
            )
        };
        let ok = case(&format!("{fixed}, {}", disp(1e-3)));
        assert_eq!(proportional_ramp(&ok).expect("proportional"), 1e-3);
        // the top moved up and, on another ramp, sideways
        let sideways = disp(2e-3).replace(r#""component": "y""#, r#""component": "x""#);
        let two = case(&format!("{fixed}, {}, {sideways}", disp(1e-3)));
        let msg = proportional_ramp(&two).expect_err("two ramps").to_string();
        assert!(
            msg.contains("loads[2]") && msg.contains("one ramp time"),
            "{msg}"
        );
        let trac = case(&format!(
            r#"{fixed}, {{"type": "traction", "boundary": "top", "traction": [0, 1e5], "ramp_time": 1e-3}}"#
        ));
        let msg = proportional_ramp(&trac).expect_err("traction").to_string();
        assert!(msg.contains("traction"), "{msg}");
    }

    #[test]
    fn reach_scales_the_reference_to_the_trigger() {
        // Two tips: the one with the larger stress at the reference triggers first, at the
        // load factor that brings it exactly to the trigger stress.
        let f = StaticField {
            t_ref: 1.0,
            g_ref: ramp_displacement(1.0, 0.1),
            ramp_time: 0.1,
            u_ref: vec![1.0, -2.0],
            values: vec![(0, 4e6), (1, 2e6), (2, -1e6)],
        };
        let r = f.reach(1e6).expect("reached");
        assert!((r.load_factor - 0.25).abs() < 1e-15);
        assert_eq!(r.tips.len(), 1);
        assert!((r.tips[0].1 - 1e6).abs() < 1e-6);
        // t*: g(t*) = 0.25 g(1) = 0.2375 s, past the ramp: t* = 0.2375 + 0.05.
        assert!((r.time - 0.2875).abs() < 1e-12, "{}", r.time);
        let (u, v) = f.state_at(r.time);
        assert!((u[0] - 0.25).abs() < 1e-12 && (u[1] + 0.5).abs() < 1e-12);
        // Past the ramp: v = u_ref / g_ref (unit programme velocity).
        assert!((v[0] - 1.0 / f.g_ref).abs() < 1e-12);
        // No tip in tension: never reached.
        let none = StaticField {
            values: vec![(0, -1.0), (1, f64::NAN)],
            ..f
        };
        assert!(none.reach(1e6).is_none());
    }
}
