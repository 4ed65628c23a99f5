//! The direction step: theta_P at each triggered tip (paper eqs. 3-5), on the explicit state
//! or on the static equilibrium at the trigger's load.

use std::time::Instant;

use super::records::EquilibriumStats;
use super::Run;
use crate::case::{Case, DirectionState, Geometry, MaterialModel, Method};
use crate::error::Result;
use crate::mesh::{Mesh, Tip};
use crate::solve::explicit::Solver;
use crate::solve::newton::{NewtonReport, NewtonSettings};
use crate::tip::criterion::{self, Direction};
use crate::tip::kink::{self, TipK};
use crate::tip::recovery::RecoveredField;

impl Run<'_> {
    /// Choose direction: reads the stress field of the solver around each triggered tip;
    /// returns theta_P per tip (paper eqs. 3-5).
    pub(super) fn direction_step(
        &mut self,
        mesh: &Mesh,
        solver: &Solver,
        tips: &[(usize, f64)],
    ) -> Result<Vec<Direction>> {
        let t0 = Instant::now();
        // In the quasi-static mode the solver already holds the static state (crack faces
        // free): that is the state the direction is taken on, whatever direction_state says.
        let state = match self.case.solver.method {
            Method::QuasiStatic | Method::QuasiStaticCohesive => DirectionState::Explicit,
            Method::Explicit => self.case.propagation.direction_state,
        };
        let mut equilibrium_u = None;
        let values: Vec<[f64; 4]> = match state {
            DirectionState::Explicit => (0..mesh.triangles.len())
                .map(|e| {
                    let s = solver.element_stress(e);
                    [s[0], s[1], s[2], solver.element_sed(e)]
                })
                .collect(),
            DirectionState::Equilibrium => {
                let t1 = Instant::now();
                let (values, report, u) = equilibrium_element_values(self.case, mesh, solver)?;
                let stats = self
                    .rec
                    .summary
                    .equilibrium
                    .get_or_insert_with(EquilibriumStats::default);
                stats.add(report.as_ref(), t1.elapsed().as_secs_f64());
                equilibrium_u = Some(u);
                values
            }
        };
        let field = RecoveredField::new(mesh, &values);
        let settings = criterion::DirectionSettings::new(&self.case.propagation);
        let u_k = equilibrium_u.as_deref().unwrap_or(solver.displacement());
        let dirs = tips
            .iter()
            .map(|&(i, _)| {
                let t = &mesh.tips[i];
                let mut d = criterion::choose_direction(&field, t.position, t.direction, &settings);
                k_direction(self.case, &self.geometry, mesh, u_k, t, &mut d);
                d
            })
            .collect();
        self.carry.equilibrium_u = equilibrium_u;
        self.rec.summary.wall_s.direction += t0.elapsed().as_secs_f64();
        Ok(dirs)
    }
}

/// The K's, T and the K-based angles at `tip` ([`crate::tip::kink`]) into `d`, from the
/// displacement `u` \[m\] of the state the direction is taken on; with a K-based
/// `propagation.criterion`, theta_P becomes that criterion's angle. Reads the case (the
/// material, r_c, the rings, the theta range), the geometry (the clearance of the domain)
/// and the mesh. Where no K can be had (finite strain; the tip too near a boundary for a
/// domain; the integral failed) `d.k_note` says why, and a K-based criterion falls back to
/// the rings' mean (said in `d.fallback`).
fn k_direction(
    case: &Case,
    geometry: &Geometry,
    mesh: &Mesh,
    u: &[f64],
    tip: &Tip,
    d: &mut Direction,
) {
    let prop = &case.propagation;
    let k = tip_k(case, geometry, mesh, u, tip);
    match k {
        Ok(k) => d.k = Some(k),
        Err(why) => d.k_note = Some(why),
    }
    if !prop.criterion.is_k_based() {
        return;
    }
    match d.k.and_then(|k| k.angle_of(prop.criterion)) {
        Some(angle) => {
            d.theta_p_deg = angle;
            d.fallback = None;
        }
        None => {
            let why = d
                .k_note
                .clone()
                .unwrap_or_else(|| "GMTS found no angle".into());
            if let Some(mean) = d.rings_mean_deg {
                d.theta_p_deg = mean;
            }
            d.fallback = Some(format!(
                "no {} angle at this tip ({why}): the rings' mean {} taken",
                prop.criterion.name(),
                d.rings_mean_deg
                    .map_or("(none: straight ahead)".into(), |m| format!("{m:.2} deg"))
            ));
        }
    }
}

/// The K's and angles at `tip` (module doc of [`crate::tip::kink`]), or why not: the
/// interaction integral over the disk [`kink::domain_radius`] of the outermost ring, the
/// tip size and the distance to the nearest free boundary or hole.
fn tip_k(
    case: &Case,
    geometry: &Geometry,
    mesh: &Mesh,
    u: &[f64],
    tip: &Tip,
) -> std::result::Result<TipK, String> {
    if case.material.model != MaterialModel::LinearElastic {
        return Err("finite strain: the interaction integral is small-strain".into());
    }
    let prop = &case.propagation;
    let (_, clearance) = crate::geometry::locate_mouth(
        &geometry.outer,
        &geometry.arcs,
        &geometry.holes,
        tip.position,
    );
    let ring_out = prop.ring_radii.iter().copied().fold(0.0, f64::max);
    let h = case.mesh.size_tip;
    let Some(radius) = kink::domain_radius(ring_out, h, clearance) else {
        return Err(format!(
            "a free boundary {clearance:.3e} m from the tip leaves no domain of {} tip sizes",
            kink::DOMAIN_MIN_TIP_SIZES
        ));
    };
    let lame = crate::fem::material::Lame::of(&case.material);
    let sif = crate::tip::sif::interaction_integral(mesh, u, lame, tip, radius)
        .map_err(|e| e.to_string())?;
    Ok(TipK::of(&sif, prop.critical_distance, prop.theta_range_rad))
}

/// `[s_xx, s_yy, s_xy, W]` per triangle of the static equilibrium at the solver's time:
/// the case's loads at that time (`StaticProblem::from_case`), the same mesh and crack,
/// every cohesive element that has not failed as a linear spring of its current secant
/// stiffness K_s(delta_max) (normal and beta^2 K_s tangential; the contact penalty K_c
/// normal where the pair is closed, mean normal opening < 0), failed and free pairs
/// traction-free (`propagation.direction_state = equilibrium`). The explicit state at the
/// trigger carries stress waves (an unsymmetric mesh makes them unsymmetric) that the
/// closed-form criteria do not assume; this is the quasi-static state with the same damage.
///
/// Linear elastic: one sparse solve, small-strain stress and energy. Neo-Hookean: Newton
/// from the explicit state ([`crate::solve::newton`]), then the values the explicit path
/// samples ([`Solver::element_stress`], [`Solver::element_sed`]): the Cauchy stress and
/// the stored energy W per reference volume (`fem::values::neo_hookean_element_value`). The
/// Newton report comes back for the run's summary.
pub(super) fn equilibrium_element_values(
    case: &Case,
    mesh: &Mesh,
    solver: &Solver,
) -> Result<(Vec<[f64; 4]>, Option<NewtonReport>, Vec<f64>)> {
    let law = crate::fem::cohesive::Bilinear::new(&case.cohesive);
    let mut prob = crate::solve::linear::StaticProblem::from_case(mesh, case, solver.time())?;
    for pair in 0..mesh.pairs.len() {
        let Some(p) = solver.cohesive_probe(pair) else {
            continue;
        };
        if p.removed {
            continue;
        }
        let ks = law.secant(p.delta_max[0].max(p.delta_max[1]));
        let closed = p.opening[0][0] + p.opening[1][0] < 0.0;
        prob.springs.push(crate::solve::linear::Spring {
            pair,
            k_normal: if closed { law.k_contact } else { ks },
            k_tangent: law.beta2 * ks,
        });
    }
    let lame = crate::fem::material::Lame::of(&case.material);
    let n = mesh.triangles.len();
    Ok(match case.material.model {
        MaterialModel::LinearElastic => {
            let u = prob.solve()?;
            let values = (0..n)
                .map(|e| crate::fem::values::linear_element_value(mesh, lame, &u, e))
                .collect();
            (values, None, u)
        }
        MaterialModel::NeoHookean => {
            let eq = crate::solve::newton::solve_neo_hookean(
                &prob,
                solver.displacement(),
                &NewtonSettings::default(),
            )?;
            let values = (0..n)
                .map(|e| crate::fem::values::neo_hookean_element_value(mesh, lame, &eq.u, e))
                .collect();
            (values, Some(eq.report), eq.u)
        }
    })
}
