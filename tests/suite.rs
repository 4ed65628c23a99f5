//! The integration tests, compiled as one binary.
//!
//! Each file in `tests/` is one module here (its own doc says what it verifies), so the
//! suite links once instead of once per file: 58 test binaries (before this file), each linking the crate and
//! its dependencies at opt-level 3, made the build most of `.ci/run`'s time. Two files stay
//! binaries of their own (`Cargo.toml`): `gmsh_env` and `propagation_gmsh_failure` set
//! process-wide environment variables (`TEARPATH_GMSH`, `PATH`) that would reach the other
//! tests' gmsh runs in this process.
//!
//! A new test file is added here; [`every_test_file_is_compiled`] fails when one is not.

mod support;

mod cases_quasi_static;
mod cases_reference_paths;
mod cases_tools;
mod cli_bad_input;
mod cli_bad_tools;
mod cli_overwrite;
mod compare_paths;
mod contact_flat_punch;
mod contact_friction_shaft;
mod contact_hertz_cylinder;
mod direction_k_criteria;
mod direction_robust_rings;
mod direction_rotated_crack;
mod direction_shear_and_edge_crack;
mod direction_symmetric_tension;
mod direction_williams_field;
mod fuzz_case_and_msh;
mod geometry_cases_validate;
mod gmsh_cases;
mod gmsh_failures;
mod gmsh_server;
mod kirsch_plate_hole;
mod mapping_between_meshes;
mod mapping_pipeline_remesh;
mod mesh_element_estimate;
mod mesh_gmsh_cracks;
mod mesh_plate_92k;
mod patch_remesh;
mod propagation_block_tension;
mod propagation_bridge;
mod propagation_gelatin_symmetric;
mod propagation_pmma_running_crack;
mod quasi_static;
mod readme_case;
mod report_html;
mod run_disk_full;
mod run_interrupt_resume;
mod run_signals;
mod run_verdicts;
mod security_gmsh_injection;
mod sif_handbook;
mod sif_ring_direction;
mod sif_williams_field;
mod solver_cohesive;
mod solver_energy;
mod solver_neo_hookean_stretch;
mod solver_patch_test;
mod solver_resume;
mod solver_threads;
mod solver_traction;
mod solver_wave_speed;
mod split_pipeline_scenes;
mod static_start;
mod statics_neo_hookean_stretch;
mod sweep_studies_beam;
mod sweep_studies_gelatin;
mod topology_arcs;
mod topology_beam_hole;
mod topology_crack_into_hole;
mod topology_crack_merging;
mod topology_two_tips;

/// Every `tests/*.rs` is a module of this suite or a binary of its own in `Cargo.toml`
/// (with `autotests = false`, cargo would silently skip a file listed in neither).
#[test]
fn every_test_file_is_compiled() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let suite = std::fs::read_to_string(dir.join("tests/suite.rs")).unwrap();
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(dir.join("tests")).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".rs") else {
            continue;
        };
        if stem == "suite" {
            continue;
        }
        let in_suite = suite.lines().any(|l| l.trim() == format!("mod {stem};"));
        let own_binary = manifest.contains(&format!("path = \"tests/{name}\""));
        if !in_suite && !own_binary {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "test files compiled by nothing: {missing:?}"
    );
}
