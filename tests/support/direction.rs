//! Direction settings for the tests that sample a known field on rings around a tip.

use tearpath::case::{Criterion, DirectionState, OnCut, Propagation, RingRule, Trigger};

/// Rings of `ring_radii` \[m\] sampled every 0.5 deg across +-`theta_range_deg`, the
/// paper's mean criterion and largest-extremum rule, the explicit state; the increment
/// length 0.01 m and the trigger fields are not read by a direction alone. Tests override
/// what they vary with struct update syntax (`Propagation { criterion, ..ring_settings(..) }`).
pub fn ring_settings(ring_radii: Vec<f64>, theta_range_deg: f64) -> Propagation {
    Propagation {
        increment_length: 0.01,
        criterion: Criterion::Mean,
        theta_range_rad: theta_range_deg.to_radians(),
        ring_radii,
        angle_step_rad: 0.5f64.to_radians(),
        trigger: Trigger::Stress(1.0),
        trigger_radius: 1.0,
        max_increments: 1,
        on_cut: OnCut::Stop,
        direction_state: DirectionState::Explicit,
        critical_distance: 1e-3,
        rings_from_critical_distance: false,
        ring_rule: RingRule::Largest,
        trigger_tie: tearpath::solve::quasi_static::TIE,
    }
}
