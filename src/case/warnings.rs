//! What of a case the program cannot vouch for, known before a run starts (the loading rate
//! is judged during the run, by the propagation loop).

use super::validate::{RING_REFINEMENT_MAX, RING_RESOLUTION};
use super::{Case, MaterialModel, Method};

/// Fewest tip elements the cohesive zone may span before a run is reported as
/// under-resolved \[-\]. Published minimums range from 2 to more than 10 (reviewed by Turon,
/// Davila, Camanho and Costa 2007); 3 is at the lenient end. Measured on the gelatin (a
/// one-off `sweep --grid` over tip sizes 0.049-0.196 mm at its earlier settings): the peak
/// load is within 0.9% of the finest run's at 3.7 elements and 1.9% at 2.7, so on that case
/// the limit is conservative.
pub const COHESIVE_ZONE_MIN_ELEMENTS: f64 = 3.0;

/// What of the case the program cannot vouch for, known before the run, one sentence each
/// (empty when nothing): reads the method, the mesh sizes, the cohesive law, the material
/// and the trigger ring. Checked once before iteration 0; the run goes on and
/// `summary.json` lists them (the loading rate is checked during the run).
///
/// - the trigger ring inside the tip elements: `trigger_radius < size_tip`. A linear
///   triangle's stress is constant, so a ring closer to the tip than one element reads the
///   elements touching the tip, whose stress depends on the mesh (the trigger stress sets
///   when the crack grows: the paper notes the path depends on it). Measured on the gelatin
///   (the same one-off grid, trigger ring 0.1 mm): the load when the tear starts is 1.7%
///   above the finest run's at h = 0.07 mm (ring at 1.4 h), 3.6% at 0.14 mm (0.71 h) and
///   11.6% at 0.196 mm (0.51 h);
/// - direction rings given as a material length (`ring_fractions`) that the refined tip
///   ([`super::validate::RING_REFINEMENT_MAX`]) still does not resolve: the innermost ring
///   spans fewer than [`super::validate::RING_RESOLUTION`] tip sizes;
/// - a neo-Hookean case in a quasi-static mode: a small-strain approximation of a
///   finite-strain model (LEFM too, with the faces free);
/// - the cohesive zone l_cz = E G_c / sigma_max^2 (method notes; Hillerborg's characteristic
///   length) spanning fewer than [`COHESIVE_ZONE_MIN_ELEMENTS`] tip elements: the softening
///   traction profile is not resolved. Not in the quasi-static LEFM mode (it has no
///   cohesive elements).
pub fn case_warnings(case: &Case) -> Vec<String> {
    let mut warnings = Vec::new();
    if case.solver.method.is_static() && case.material.model == MaterialModel::NeoHookean {
        warnings.push(if case.solver.method == Method::QuasiStatic {
            "quasi-static on a neo-Hookean case: its small-strain moduli are used and the \
             crack faces are free (the cheap approximation; the tissue strains by tens of \
             percent before tearing and the cohesive zone is left out)"
                .into()
        } else {
            "quasi-static on a neo-Hookean case: its small-strain moduli are used (the cheap \
             approximation; the tissue strains by tens of percent before tearing)"
                .into()
        });
    }
    let h = case.mesh.size_tip;
    let r_trig = case.propagation.trigger_radius;
    if r_trig < h {
        warnings.push(format!(
            "propagation.trigger_radius {r_trig:.3e} m is inside the tip elements (mesh.size_tip \
             {h:.3e} m): the trigger reads the constant stress of the elements touching the tip, \
             which depends on the mesh; make the trigger radius at least the tip size"
        ));
    }
    let r_ring = case.propagation.ring_radii[0];
    if case.propagation.rings_from_critical_distance && r_ring < RING_RESOLUTION * h * 0.999 {
        warnings.push(format!(
            "the innermost direction ring ({r_ring:.3e} m, a fraction of \
             propagation.critical_distance) spans {:.1} tip sizes of {h:.3e} m, fewer than \
             {RING_RESOLUTION:.0} even with the tip refined {RING_REFINEMENT_MAX:.0}x: the ring \
             angles scatter on the first elements around the tip; refine mesh.size_tip or \
             take larger ring_fractions",
            r_ring / h
        ));
    }
    if case.solver.method != Method::QuasiStatic {
        let l_cz = case.material.young_modulus * case.cohesive.fracture_energy
            / (case.cohesive.strength * case.cohesive.strength);
        let n = l_cz / h;
        if n < COHESIVE_ZONE_MIN_ELEMENTS {
            warnings.push(format!(
                "the cohesive zone (E G_c / sigma_max^2 = {l_cz:.3e} m) spans {n:.1} tip elements \
                 of {h:.3e} m, fewer than {COHESIVE_ZONE_MIN_ELEMENTS:.0}: the softening is not \
                 resolved and the load response is mesh-dependent; refine mesh.size_tip"
            ));
        }
    }
    warnings
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::path::Path;

    /// A 1 m square, vertical edge notch to (0.5, 0.2), tip size 0.01 m.
    pub(crate) fn square_case(da: f64) -> Case {
        let text = format!(
            r#"{{"name": "sq", "geometry": {{"outer": [[0,0],[1,0],[1,1],[0,1]],
              "cracks": [{{"points": [[0.5, 0.0], [0.5, 0.2]], "start": "mouth", "end": "tip"}}]}},
              "boundaries": {{"bottom": {{"edge": 0}}, "top": {{"edge": 2}}}}, "thickness": 1.0,
              "material": {{"model": "linear_elastic", "young_modulus": 1e9, "poisson_ratio": 0.3, "density": 1000}},
              "cohesive": {{"strength": 1e6, "fracture_energy": 100}},
              "loads": [{{"type": "fixed", "boundary": "bottom", "components": ["x", "y"]}}],
              "mesh": {{"size_tip": 0.01, "size_crack": 0.02, "size_far": 0.1}},
              "propagation": {{"increment_length": {da}}}}}"#
        );
        Case::from_json(&text, Path::new("square.json")).expect("valid case")
    }

    #[test]
    fn coarse_tip_elements_are_reported_for_the_trigger_ring_and_the_cohesive_zone() {
        // l_cz = 1e9 * 100 / 1e12 = 0.1 m: 10 tip elements of 0.01 m, and the trigger ring
        // at 0.02 m outside the tip elements.
        let mut case = square_case(0.02);
        case.propagation.trigger_radius = 0.02;
        assert!(
            case_warnings(&case).is_empty(),
            "{:?}",
            case_warnings(&case)
        );
        // 0.04 m: 2.5 elements in the cohesive zone; the ring at 0.02 m inside the tip's.
        case.mesh.size_tip = 0.04;
        let w = case_warnings(&case);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].contains("trigger_radius") && w[1].contains("2.5 tip elements"),
            "{w:?}"
        );
        // The quasi-static mode has no cohesive elements: only the trigger ring is reported.
        case.solver.method = Method::QuasiStatic;
        assert_eq!(case_warnings(&case).len(), 1);
        // With cohesive springs it has: both.
        case.solver.method = Method::QuasiStaticCohesive;
        assert_eq!(case_warnings(&case).len(), 2);
        // Exactly 3 elements and a ring at one tip size pass.
        case.solver.method = Method::Explicit;
        case.mesh.size_tip = 0.1 / 3.0;
        case.propagation.trigger_radius = case.mesh.size_tip;
        assert!(
            case_warnings(&case).is_empty(),
            "{:?}",
            case_warnings(&case)
        );
    }
}
