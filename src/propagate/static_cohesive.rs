//! The quasi-static strategy with cohesive springs: the static equilibrium, every cohesive
//! element a spring of its secant stiffness, at the load where a tip reaches the trigger.

use std::time::Instant;

use super::initiation::{select_by_ratio, Site, SurfaceWatch};
use super::records::SecantStats;
use super::trigger::{trigger_check, watched_dofs, TriggerTips};
use super::{Run, SolveEnd};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::solve::explicit::Solver;
use crate::solve::quasi_static::{self, CohesiveStart};
use crate::tip::criterion::{self, TipPatch};

impl Run<'_> {
    /// Solve (quasi-static with cohesive springs): reads the mesh and the cohesive history
    /// `floor` mapped onto it; finds the smallest load, from the last trigger's up (the
    /// programme never unloads), at which a growing tip reaches the trigger, every cohesive
    /// element a spring of its secant stiffness and its damage grown with the load
    /// ([`crate::solve::secant`]). The solver then holds that state (v = 0, the grown history,
    /// time t* on the programme) for the direction and write steps; one history row per
    /// increment. The end of the load programme if no tip triggers before it. With
    /// `initiation`, the free surfaces compete with the tips: a watched surface node's
    /// ratio is sigma_1 / sigma_max at the same equilibrium, and the sites within the tie of
    /// the largest ratio start cracks (`carry.initiations`, [`super::initiation`]).
    pub(super) fn secant_solve_step(
        &mut self,
        mesh: &Mesh,
        solver: &mut Solver,
        end_time: f64,
        floor: Vec<[f64; 2]>,
    ) -> Result<SolveEnd> {
        let t0 = Instant::now();
        let case = self.case;
        self.carry.initiations.clear();
        let ramp_time = quasi_static::proportional_ramp(case)?;
        let g_ref = crate::case::ramp_displacement(end_time, ramp_time);
        let law = crate::fem::cohesive::Bilinear::new(&case.cohesive);
        let TriggerTips {
            growing,
            rings,
            mut patches,
            pairs: tip_pairs,
        } = TriggerTips::new(mesh, case);
        let watch = watched_dofs(mesh, &patches);
        let prob =
            crate::solve::linear::StaticProblem::from_case(mesh, &self.solve_case, end_time)?;
        let sys = crate::solve::secant::CrackSystem::new(
            &prob,
            law,
            &floor,
            watch,
            crate::solve::secant::SecantParams::default(),
        )?;
        let lame = crate::fem::material::Lame::of(&case.material);
        let mut u_buf = vec![0.0; 2 * mesh.n_nodes()];
        // (tip, trigger value, value / limit) of every growing tip at an equilibrium.
        let mut tip_ratios = |eq: &crate::solve::secant::Secant| -> Vec<(usize, f64, f64)> {
            sys.watched_displacement(eq, &mut u_buf);
            growing
                .iter()
                .enumerate()
                .map(|(j, &tip)| {
                    let t = &mesh.tips[tip];
                    let stress = |patch: &mut TipPatch| {
                        patch.update_linear(&u_buf, lame);
                        criterion::trigger_value(&*patch, t.position, t.direction, &rings)
                    };
                    let damage = tip_pairs[j].map(|p| {
                        let h = eq.history[p];
                        law.damage(h[0].max(h[1]))
                    });
                    let (value, limit) = trigger_check(case, damage, || stress(&mut patches[j]));
                    (tip, value, value / limit)
                })
                .collect()
        };
        // (site, sigma_1 / sigma_max) of every watched surface node in tension
        let mut watch = case
            .initiation
            .map(|i| SurfaceWatch::new(mesh, case, &self.geometry, i.min_spacing));
        let strength = case.cohesive.strength;
        let theta_range = case.propagation.theta_range_rad;
        let mut site_ratios = |eq: &crate::solve::secant::Secant| -> Result<Vec<(Site, f64)>> {
            let Some(w) = watch.as_mut() else {
                return Ok(Vec::new());
            };
            let u = sys.displacement(eq)?;
            Ok(w.sites_linear(mesh, &u, &case.material, theta_range)
                .into_iter()
                .map(|s| (s, s.sigma_1 / strength))
                .collect())
        };
        let lambda_from = self.carry.load_factor.unwrap_or(0.0);
        let range = crate::solve::secant::LoadRange {
            from: lambda_from,
            max: 1.0,
        };
        let reach = crate::solve::secant::reach_trigger(&sys, range, &floor, |eq| {
            let sites = site_ratios(eq)?;
            Ok(tip_ratios(eq)
                .iter()
                .map(|r| r.2)
                .chain(sites.iter().map(|s| s.1))
                .fold(f64::NEG_INFINITY, f64::max))
        })?;
        let (eq, evaluations, end) = match reach {
            crate::solve::secant::Reach::Triggered {
                eq, evaluations, ..
            } => {
                let ratios = tip_ratios(&eq);
                let sites = site_ratios(&eq)?;
                let top = ratios
                    .iter()
                    .map(|r| r.2)
                    .chain(sites.iter().map(|s| s.1))
                    .fold(f64::NEG_INFINITY, f64::max);
                let tie = self.case.propagation.trigger_tie;
                let tips = ratios
                    .iter()
                    .filter(|r| r.2 >= top * (1.0 - tie))
                    .map(|r| (r.0, r.1))
                    .collect();
                if let Some(init) = case.initiation {
                    self.carry.initiations = select_by_ratio(&sites, top, tie, &init);
                }
                (eq, evaluations, SolveEnd::Triggered(tips))
            }
            crate::solve::secant::Reach::NotReached {
                eq, evaluations, ..
            } => (eq, evaluations, SolveEnd::EndOfLoad),
        };
        let stats = self
            .rec
            .summary
            .secant
            .get_or_insert_with(SecantStats::default);
        stats.load_factors += evaluations;
        stats.iterations += eq.iterations;
        stats.fallbacks += usize::from(eq.fallback);
        stats.springs_max = stats.springs_max.max(sys.n_springs());
        self.carry.load_factor = Some(eq.lambda);
        let t = if matches!(end, SolveEnd::EndOfLoad) {
            end_time
        } else {
            crate::case::ramp_time_at(eq.lambda * g_ref, ramp_time)
        };
        let u = sys.displacement(&eq)?;
        let dissipated = crate::solve::secant::dissipated(mesh, &law, case.thickness, &eq.history);
        quasi_static::set_static_state(
            solver,
            &self.solve_case,
            u,
            None,
            t,
            CohesiveStart::Given {
                history: eq.history,
                dissipated,
            },
        )?;
        self.static_row(solver, t0)?;
        Ok(end)
    }
}
