//! The trigger: when a tip grows. Read on the triangles around each growing tip only.

use crate::case::{Case, Trigger};
use crate::mesh::Mesh;
use crate::solve::explicit::Solver;
use crate::tip::criterion::TipPatch;

/// The trigger is checked every this many solver steps (the tip patch only; at quasi-static
/// loading rates the load changes by a negligible amount in that many steps).
pub const CHECK_EVERY: u64 = 10;

/// The growing tips of a mesh and what the trigger reads at each: the patch of triangles
/// around the tip (the ring stress) and the cohesive pair that ends at it (the damage).
pub(super) struct TriggerTips<'m> {
    /// Indices into `mesh.tips`.
    pub(super) growing: Vec<usize>,
    /// The direction settings with the trigger ring as the only ring.
    pub(super) rings: crate::tip::criterion::DirectionSettings,
    pub(super) patches: Vec<TipPatch<'m>>,
    pub(super) pairs: Vec<Option<usize>>,
}
impl<'m> TriggerTips<'m> {
    pub(super) fn new(mesh: &'m Mesh, case: &Case) -> Self {
        let rings = crate::tip::criterion::DirectionSettings::trigger(&case.propagation);
        let growing: Vec<usize> = (0..mesh.tips.len())
            .filter(|&i| mesh.tips[i].grows)
            .collect();
        let patches = growing
            .iter()
            .map(|&i| TipPatch::new(mesh, mesh.tips[i].position, &rings.ring_radii))
            .collect();
        let pairs = growing
            .iter()
            .map(|&i| tip_pair(mesh, mesh.tips[i].node))
            .collect();
        TriggerTips {
            growing,
            rings,
            patches,
            pairs,
        }
    }
}

/// The dofs the trigger reads on a static state: both dofs of every node of every patch's
/// recovery triangles, sorted, each once.
pub(super) fn watched_dofs(mesh: &Mesh, patches: &[TipPatch<'_>]) -> Vec<usize> {
    let mut watch: Vec<usize> = patches
        .iter()
        .flat_map(|p| p.recovery_triangles().iter())
        .flat_map(|&e| mesh.triangles[e as usize])
        .flat_map(|v| [2 * v as usize, 2 * v as usize + 1])
        .collect();
    watch.sort_unstable();
    watch.dedup();
    watch
}

/// (trigger value, its limit) of one tip: the ring stress against the trigger stress, or the
/// damage of the tip's cohesive element against the threshold. A tip without a cohesive
/// element (the initial notch) has no damage to read: it triggers on the stress at the
/// cohesive strength.
pub(super) fn trigger_check(
    case: &Case,
    damage: Option<f64>,
    stress: impl FnOnce() -> f64,
) -> (f64, f64) {
    match (case.propagation.trigger, damage) {
        (Trigger::Stress(limit), _) => (stress(), limit),
        (Trigger::Damage(limit), Some(d)) => (d, limit),
        (Trigger::Damage(_), None) => (stress(), case.cohesive.strength),
    }
}

/// The cohesive pair that ends at the tip node, if any.
pub(super) fn tip_pair(mesh: &Mesh, tip_node: u32) -> Option<usize> {
    mesh.pairs
        .iter()
        .position(|p| p.cohesive && (p.nodes[1] == tip_node || p.nodes[0] == tip_node))
}

/// Have all cohesive elements failed (or are there none)?
pub(super) fn all_failed(s: &Solver) -> bool {
    s.n_cohesive_active() == 0
}

// History
