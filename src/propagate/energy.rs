//! The energy balance a run vouches for (issue 17, item 3; issue 6's rule: a run outside
//! what the program vouches for says so).

use super::Run;

/// The largest sampled energy balance error an explicit run may reach without a warning
/// \[-\] (the verdict's, [`super::verdict::ENERGY_WARN`]).
pub const BALANCE_LIMIT: f64 = super::verdict::ENERGY_WARN;

impl Run<'_> {
    /// What the remeshes did to the energy, for the verdict's balance warning
    /// (`summary.json` `remeshes`: the energy each mapping created or destroyed); None for
    /// the static methods or a run without remeshes.
    pub(super) fn remesh_energy_note(&self) -> Option<String> {
        let s = &self.rec.summary;
        if s.method.is_static() || s.remeshes.is_empty() {
            return None;
        }
        let changed: f64 = s.remeshes.iter().map(|r| r.energy_change_j).sum();
        let worst = s
            .remeshes
            .iter()
            .map(|r| r.balance_error_after - r.balance_error_before)
            .fold(0.0, f64::max);
        Some(format!(
            "the {} remeshes changed strain + kinetic + cohesive energy by {:+.3e} J in total \
             (the worst raised the error by {:.2} points; summary.json `remeshes`): a crack \
             running on its own dynamics loses energy at every remesh (docs/remesh.md)",
            s.remeshes.len(),
            changed,
            100.0 * worst
        ))
    }
}
