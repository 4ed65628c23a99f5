//! The element budget of `tearpath check` (issue 12, item 6) estimates a mesh's triangle
//! count from the size fields before gmsh runs; here the estimate meets gmsh's real count.
//!
//! ```text
//!   case (and its tip size halved, and doubled) ──► estimated_triangles(case)  = N_est
//!                                               └─► gmsh, iteration 0          = N_gmsh
//!   N_est / N_gmsh within [0.8, 1.25]  (measured: 0.97-1.05)
//! ```
//!
//! Reference: gmsh 4.8.4's meshes of the repository's cases (the count of an equilateral
//! mesh of area A at size h is A / (sqrt(3)/4 h^2); gmsh's frontal-Delaunay triangles are
//! near equilateral).

use tearpath::case::plausibility::{estimated_triangles, ELEMENT_BUDGET};
use tearpath::mesh::iteration::mesh_iteration;

use crate::support;

#[test]
fn the_estimate_follows_gmsh_on_every_case_and_tip_size() {
    let t = tempfile::tempdir().unwrap();
    for name in ["gelatin_tension", "beam_mixed_mode"] {
        for scale in [0.5, 1.0, 2.0] {
            let mut case = support::cases::load(name);
            case.mesh.size_tip *= scale;
            let est = estimated_triangles(&case);
            let dir = t.path().join(format!("{name}_{scale}"));
            let m = mesh_iteration(&case, &case.geometry, &dir).expect("gmsh meshes the case");
            let n = m.stats.triangles as f64;
            let ratio = est / n;
            eprintln!("{name} size_tip x{scale}: estimated {est:.0}, gmsh {n:.0} ({ratio:.2})");
            assert!(
                (0.8..=1.25).contains(&ratio),
                "{name} size_tip x{scale}: estimated {est:.0} triangles, gmsh made {n:.0}"
            );
        }
    }
}

#[test]
fn a_two_micrometre_tip_on_the_gelatin_is_over_the_budget() {
    // issue 12: size_tip 2e-6 m made 243 thousand triangles
    let mut case = support::cases::load("gelatin_tension");
    case.mesh.size_tip = 2e-6;
    let est = estimated_triangles(&case);
    eprintln!("estimated {est:.0} (gmsh made 243 thousand)");
    assert!(est > ELEMENT_BUDGET, "estimated {est:.0}");
    let w = tearpath::case::plausibility::plausibility_warnings(&case);
    assert!(w.iter().any(|s| s.contains("budget")), "{w:?}");
}
