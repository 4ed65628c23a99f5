//! Every case in `cases/` runs to its end and reproduces its stored path (issue 4, item 7).
//!
//! Reference: `cases/<case>/reference_path.json`, written by `tearpath run` with the case as
//! it is (see each case's README). The comparison is `tearpath compare`'s: the symmetric
//! Hausdorff distance between the crack polylines.
//!
//! Tolerance: 2 x size_tip of the case. The run is deterministic on one machine (gmsh with
//! one thread gives byte-identical meshes; the solver's sums have a fixed order, and 1 and
//! 2 threads are bit-identical), so the tolerance only has to cover floating-point
//! differences between builds; one tip element is the resolution of a path on its mesh, and
//! a difference beyond two means a different path. The paths are sensitive: replacing
//! libm's ln by an inline one in the neo-Hookean kernel moved the gelatin path by 0.55 mm
//! (11 tip sizes, Hausdorff; 0.14 mm mean). A change meant to move the paths regenerates
//! the references deliberately with `scripts/update_reference_paths.sh`.
//!
//! ```text
//!   case.json ──► run ──► path.json ──► hausdorff(path, reference_path) <= 2 h_tip
//! ```

use crate::support;

use std::path::Path;

use support::cases::{self, case_dir};
use tearpath::case::Case;
use tearpath::propagate::{run, RunOptions};
use tearpath::studies::compare::{hausdorff, mean_distance, read_path_file};

/// Largest |load| of `history.csv` averaged over a centred window of `window` \[s\] \[N\].
fn averaged_peak(history: &Path, window: f64) -> f64 {
    let text = std::fs::read_to_string(history).expect("history.csv");
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let mut c = l.split(',').map(|x| x.parse::<f64>().expect("a number"));
            let t = c.next().unwrap();
            let f = c.nth(1).unwrap();
            (t, f.abs())
        })
        .collect();
    let mut best = 0.0f64;
    for &(t, _) in &rows {
        let inside: Vec<f64> = rows
            .iter()
            .filter(|(s, _)| (s - t).abs() <= 0.5 * window)
            .map(|&(_, f)| f)
            .collect();
        best = best.max(inside.iter().sum::<f64>() / inside.len() as f64);
    }
    best
}

/// The run's peak load on the equilibrium states of its triggers against the sampled load:
/// at most the sampled peak (which includes the body's vibration) and within 5% of the
/// sampled load averaged over `window` \[s\] (a fraction of the lowest period).
fn assert_static_peak(
    name: &str,
    s: &tearpath::propagate::RunSummary,
    history: &Path,
    window: f64,
) {
    let stat = s
        .peak_static_load_n
        .expect("equilibrium directions give a static load");
    let avg = averaged_peak(history, window);
    eprintln!(
        "{name}: peak load sampled {:.4e} N, averaged over {window:.1e} s {avg:.4e} N, on the \
         equilibrium states {stat:.4e} N",
        s.peak_load_n
    );
    assert!(
        stat <= 1.001 * s.peak_load_n,
        "{stat} against {}",
        s.peak_load_n
    );
    assert!((stat - avg).abs() < 0.05 * avg, "{stat} against {avg}");
}

fn run_and_compare(name: &str, window: f64) -> tearpath::propagate::RunSummary {
    let dir = case_dir(name);
    let case = Case::from_file(&dir.join("case.json")).expect("the case file is valid");
    let out = tempfile::tempdir().unwrap();
    let s = run(&case, &out.path().join("run"), &RunOptions::default())
        .expect("the case runs to its end");
    assert_eq!(
        s.status,
        tearpath::propagate::RunStatus::Finished,
        "{}",
        s.reason
    );
    let got = read_path_file(&out.path().join("run").join("path.json")).unwrap();
    let want = read_path_file(&dir.join("reference_path.json")).unwrap();
    assert_eq!(got.len(), want.len(), "number of cracks");
    let tol = 2.0 * case.mesh.size_tip;
    for (k, (a, b)) in got.iter().zip(&want).enumerate() {
        let h = hausdorff(a, b);
        let m = mean_distance(a, b);
        eprintln!("{name} crack {k}: Hausdorff {h:.3e} m, mean {m:.3e} m (tolerance {tol:.3e} m)");
        assert!(
            h <= tol,
            "{name} crack {k}: Hausdorff distance {h:.3e} m > {tol:.3e} m"
        );
    }
    // Quasi-static before the first trigger (issue 4: below 5%), over the approach to it
    // (the time integrals over its second half; one instant swings with the vibration's
    // phase). Measured: beam 4.3% (2.6% at the trigger), gelatin 1.5% (0.53%).
    let ratio = s.kinetic_strain_ratio_approach.expect("the crack grew");
    assert!(
        ratio < 0.05,
        "{name}: kinetic / strain energy over the approach to the first trigger {ratio:.3e}"
    );
    assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    assert!(
        s.max_energy_balance_error < 0.02,
        "{name}: balance error {:.2}%",
        100.0 * s.max_energy_balance_error
    );
    assert_static_peak(
        name,
        &s,
        &out.path().join("run").join("history.csv"),
        window,
    );
    s
}

#[test]
fn every_case_folder_is_tested_here() {
    let mut names: Vec<String> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"))
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("case.json").exists())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
    names.sort();
    assert_eq!(
        names,
        // plate_hole_edge_crack: tests/topology_crack_into_hole.rs
        [
            "beam_hole_crack", // tests/topology_beam_hole.rs
            "beam_mixed_mode",
            "gelatin_tension",
            "kirsch_plate_hole",    // tests/kirsch_plate_hole.rs
            "needle_bevel_gelatin", // tests/cases_tools.rs
            "plate_arc_side",       // tests/topology_arcs.rs
            "plate_crack_merging",  // tests/topology_crack_merging.rs
            "plate_hole_edge_crack",
            "pmma_running_crack",      // tests/propagation_pmma_running_crack.rs
            "wedge_symmetric_gelatin"  // tests/cases_tools.rs
        ],
        "add a test below for every new case"
    );
}

#[test]
fn gelatin_tension_tears_across_essentially_horizontally() {
    // Window: one wave crossing of the 15 mm block (3.4 ms).
    let s = run_and_compare("gelatin_tension", 3.4e-3);
    assert!(s.reason.contains("cut"), "{}", s.reason);
    let path = read_path_file(&case_dir("gelatin_tension").join("reference_path.json")).unwrap();
    cases::assert_gelatin_tears_across(&path[0]);
}

#[test]
fn beam_mixed_mode_runs_towards_the_load_point_and_straightens_near_its_axis() {
    // Window: half the beam's lowest bending period (0.95 ms, case README). Measured: the
    // sampled peak 9.64 kN, averaged 7.78 kN, on the equilibrium states 7.58 kN.
    run_and_compare("beam_mixed_mode", 0.5e-3);
    let path = read_path_file(&case_dir("beam_mixed_mode").join("reference_path.json")).unwrap();
    cases::assert_beam_heads_for_the_load_point(&path[0]);
    cases::assert_beam_straightens_near_the_loading_axis(&path[0]);
}
