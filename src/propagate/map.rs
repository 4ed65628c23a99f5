//! The map step: the state of the previous mesh carried onto the new one.

use std::time::Instant;

use super::records::RemeshRecord;
use super::Run;
use crate::case::{Case, VelocityTransfer};
use crate::error::Result;
use crate::mesh::map as mapping;
use crate::mesh::patch;
use crate::mesh::transfer;
use crate::mesh::Mesh;
use crate::solve::explicit::{tool_depths, Energies, Solver, SolverState};

/// What the loop keeps of the previous iteration.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub(super) struct Previous {
    pub(super) mesh: Mesh,
    pub(super) state: SolverState,
    pub(super) energies: Energies,
    /// Per crack: length added at its first point.
    pub(super) s_shift: Vec<f64>,
}

/// The cohesive history delta_max of `prev` on the pairs of `new_mesh`, by position along
/// each crack (`mapping::map_cohesive_history_k`) \[m\]. Arc lengths are measured from each
/// crack's first point: a crack that grew at its start has all its old positions shifted by
/// the new segment's length.
pub(super) fn map_history(prev: &Previous, new_mesh: &Mesh) -> Result<Vec<[f64; 2]>> {
    let mut old_mesh_shifted;
    let old_mesh = if prev.s_shift.iter().any(|&d| d != 0.0) {
        old_mesh_shifted = prev.mesh.clone();
        for p in &mut old_mesh_shifted.pairs {
            p.s_mid += prev.s_shift.get(p.crack).copied().unwrap_or(0.0);
        }
        &old_mesh_shifted
    } else {
        &prev.mesh
    };
    let flat: Vec<f64> = prev
        .state
        .cohesive_delta_max
        .iter()
        .flat_map(|d| [d[0], d[1]])
        .collect();
    let hist = mapping::map_cohesive_history_k(old_mesh, &flat, 2, new_mesh)?;
    Ok(hist.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

impl Run<'_> {
    /// Map: reads the old mesh and state; writes the new solver's state (u, v face-aware by
    /// barycentric interpolation, cohesive history by position along the crack, time,
    /// energy counters). Prescribed values are re-applied exactly by `set_state`. Records
    /// the change of strain and kinetic energy the mapping caused.
    pub(super) fn map_step(
        &mut self,
        k: usize,
        prev: &Previous,
        new_mesh: &Mesh,
        solver: &mut Solver,
    ) -> Result<()> {
        let t0 = Instant::now();
        let old = &prev.state;
        let node_map = mapping::NodeMap::new(&prev.mesh, new_mesh)?;
        let hist = map_history(prev, new_mesh)?;
        let mut mapped = SolverState {
            time: old.time,
            step: old.step,
            u: node_map.apply(&old.u, 2)?,
            v: node_map.apply(&old.v, 2)?,
            cohesive_delta_max: hist,
            counters: old.counters,
        };
        // after a patch remesh: the kept nodes take their old values exactly
        let copied = self
            .carry
            .kept
            .as_ref()
            .map(|kept| patch::copy_map(&prev.mesh, new_mesh, kept));
        if let Some(map) = &copied {
            patch::copy::copy_kept(&mut mapped.u, &old.u, 2, map);
            patch::copy::copy_kept(&mut mapped.v, &old.v, 2, map);
        }
        solver.set_state(&mapped)?;
        let contact_depth_taken_m = if self.case.tools.is_empty() {
            0.0
        } else {
            let g_old = tool_depths(&prev.mesh, self.case, &old.u, old.time);
            solver.seed_contact(&node_map.apply(&g_old.nodes, 1)?, &g_old.corners)?
        };
        let velocity_scale = match self.case.solver.velocity_transfer {
            VelocityTransfer::Interpolated => None,
            VelocityTransfer::EnergyConsistent => Some(consistent_velocity(
                self.case,
                prev,
                solver,
                copied.as_deref(),
            )?),
        };
        let after = solver.energies();
        self.rec.summary.remeshes.push(RemeshRecord {
            iteration: k,
            nodes: new_mesh.nodes.len(),
            triangles: new_mesh.triangles.len(),
            strain_before: prev.energies.strain,
            strain_after: after.strain,
            kinetic_before: prev.energies.kinetic,
            kinetic_after: after.kinetic,
            energy_change_j: held(&after) - held(&prev.energies),
            balance_error_before: prev.energies.balance_error,
            balance_error_after: after.balance_error,
            contact_stored_before: prev.energies.contact_stored,
            contact_stored_after: after.contact_stored,
            contact_depth_taken_m,
            velocity_scale,
        });
        self.rec.summary.wall_s.mapping += t0.elapsed().as_secs_f64();
        Ok(())
    }
}

/// The energy the state holds that a mapping can change: strain + kinetic + stored
/// cohesive energy + stored tool-contact penalty energy \[J\] (the counters carry over
/// unchanged).
fn held(e: &Energies) -> f64 {
    e.strain + e.kinetic + e.cohesive_elastic + e.contact_stored
}

/// `solver.velocity_transfer = "energy_consistent"`: correct the interpolated velocity in
/// `solver` so that it carries the momentum and kinetic energy of `prev`'s
/// ([`transfer::correct_velocity`]); the prescribed dofs keep their programme. Reads the
/// old mesh's lumped masses (density x mass scaling, thickness); returns the factor s on
/// the fluctuation (1 when the target was out of reach and nothing changed). After a patch
/// remesh only the patch's nodes are corrected (`copied`: the kept nodes, whose old
/// velocities are copied exactly, count with their values).
fn consistent_velocity(
    case: &Case,
    prev: &Previous,
    solver: &mut Solver,
    copied: Option<&[Option<crate::mesh::NodeId>]>,
) -> Result<f64> {
    let rho = case.material.density * case.solver.mass_scaling;
    let old_mass = transfer::lumped_mass(&prev.mesh, rho, case.thickness);
    let target = transfer::motion(&prev.state.v, &old_mass, |_| true);
    let mut state = solver.state()?;
    let mut free = solver.free_dofs();
    if let Some(map) = copied {
        for (i, f) in free.iter_mut().enumerate() {
            *f &= map.get(i / 2).map_or(true, |o| o.is_none());
        }
    }
    let t = transfer::correct_velocity(&mut state.v, solver.nodal_mass(), &free, target);
    if t.applied {
        solver.set_state(&state)?;
    }
    Ok(t.scale)
}
