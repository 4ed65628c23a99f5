//! The energy balance a run vouches for (issue 17, item 3; issue 6's rule: a run outside
//! what the program vouches for says so).

use super::Run;

/// The largest sampled energy balance error an explicit run may reach without a warning
/// \[-\]: the quasi-static runs of the cases stay below 1.2% (README), and issue 17 asks a
/// running crack to stay within 2%.
pub const BALANCE_LIMIT: f64 = 0.02;

impl Run<'_> {
    /// After the loop: warn when the largest sampled balance error exceeded
    /// [`BALANCE_LIMIT`], with what the remeshes changed (`summary.json` `remeshes`: the
    /// energy each mapping created or destroyed). Reads the summary; writes a warning.
    pub(super) fn balance_warning(&mut self) {
        let s = &self.rec.summary;
        if s.method.is_static() || s.max_energy_balance_error <= BALANCE_LIMIT {
            return;
        }
        let changed: f64 = s.remeshes.iter().map(|r| r.energy_change_j).sum();
        let worst = s
            .remeshes
            .iter()
            .map(|r| r.balance_error_after - r.balance_error_before)
            .fold(0.0, f64::max);
        let w = format!(
            "the energy balance error reached {:.1}% (limit {:.0}%): the {} remeshes changed \
             strain + kinetic + cohesive energy by {:+.3e} J in total (the worst raised the \
             error by {:.2} points; summary.json `remeshes`); the energies of this run are \
             not conserved to the program's standard: a crack running on its own dynamics \
             loses energy at every remesh (docs/remesh.md)",
            100.0 * s.max_energy_balance_error,
            100.0 * BALANCE_LIMIT,
            s.remeshes.len(),
            changed,
            100.0 * worst
        );
        self.warn(w);
    }
}
