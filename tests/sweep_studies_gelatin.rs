//! The stability studies of docs/studies.md, pinned on the gelatin case (paper case B) with one
//! small sweep (`tearpath::studies::sweep`, the library behind `tearpath sweep`): each test states a
//! finding of the full study (`tearpath sweep cases/gelatin_tension/case.json --preset P`)
//! and asserts it on the runs of this grid, with a margin.
//!
//! ```text
//!   one sweep, one-at-a-time around the case, path errors against the default run:
//!     default (sigma_norm, directions on the equilibrium state, h = 0.09 mm, da = 0.72 mm,
//!     one ring at 0.3 mm, safety 0.5, load as in the case)
//!     criterion sed | load_time 0.25 | safety_factor 1.5 | trigger 0.5 | mesh_algorithm 5
//! ```
//!
//! Scales: specimen size L = 8 mm (the block's width, the distance the tear crosses); the
//! path scatter over equally fine meshes (preset `perturb`) is 0.004-0.031 mm (Hausdorff),
//! a third of a tip size, so "the path does not change" means within 0.05 mm here. (At the
//! previous settings, h = 0.07 mm and da = 0.2 mm, it was 0.002-0.008 mm; with the
//! directions on the explicit state 0.11-0.17 mm, up to 2.4 tip sizes.)

use std::path::Path;
use std::sync::OnceLock;

use tearpath::propagate::RunStatus;
use tearpath::studies::sweep::{self, GridFile, Reference, RunResult, Sweep, SweepOptions};

/// Above the mesh-perturbation scatter of the path (0.031 mm) [m].
const UNCHANGED: f64 = 0.05e-3;

fn study() -> &'static Sweep {
    static SWEEP: OnceLock<Sweep> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temporary directory");
        let grid = GridFile {
            criterion: vec!["sed".into()],
            load_time: vec![0.25],
            safety_factor: vec![1.5],
            trigger: vec![0.5],
            mesh_algorithm: vec![5],
            reference: Some(Reference::Default),
            ..GridFile::default()
        };
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/gelatin_tension/case.json");
        let out = dir.path().join("sweep");
        let sw = sweep::sweep(
            &case,
            &grid,
            &out,
            &SweepOptions {
                jobs: 2,
                progress: false,
                replot: false,
                repeat: 1,
            },
        )
        .expect("the sweep runs");
        for f in [
            "sweep.csv",
            "speed_accuracy.svg",
            "convergence.svg",
            "paths.svg",
            "study.svg",
        ] {
            let p = out.join(f);
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            assert!(text.len() > 100, "{} missing or empty", p.display());
        }
        let csv = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
        assert_eq!(
            csv.lines().count(),
            1 + sw.runs.len(),
            "one CSV row per run"
        );
        sw
    })
}

fn run<'a>(sw: &'a Sweep, id_part: &str) -> &'a RunResult {
    sw.runs
        .iter()
        .find(|r| r.id.ends_with(id_part))
        .unwrap_or_else(|| {
            panic!(
                "no run `{id_part}` in {:?}",
                sw.runs.iter().map(|r| &r.id).collect::<Vec<_>>()
            )
        })
}

#[test]
fn sed_only_zig_zags_where_sigma_norm_only_runs_straight() {
    // Study `criterion` (h = 0.18, 0.09, 0.063 mm), directions on the equilibrium state:
    // with sigma_norm only RMS theta_P is 0.17-0.64 deg; with SED only 22-31 deg (45-130
    // times as much) and the path moves 0.29-5.2 mm off sigma_norm's (at h = 0.09 mm SED
    // only loses the tear). The paper found SED the more stable; on this case it is the
    // less stable. (At h = 0.14-0.049 mm and da = 0.2 mm: 0.29-0.49 against 6.5-13.6 deg.)
    let sw = study();
    let (d, s) = (run(sw, "default"), run(sw, "sed"));
    let rd = d.rms_turning_deg.expect("default turns");
    assert!(
        rd < 1.0,
        "sigma_norm-only zig-zag {rd:.2} deg, study: 0.29-0.49 deg"
    );
    let rs = s.rms_turning_deg.expect("SED-only turns");
    assert!(
        rs > 10.0 * rd && s.hausdorff_error > 5.0 * UNCHANGED,
        "SED-only RMS {rs:.2} deg (sigma_norm {rd:.2}), path {:.3} mm from sigma_norm's; \
         study: 22-31 deg, 0.29-5.2 mm",
        1e3 * s.hausdorff_error
    );
}

#[test]
fn fast_loading_is_flagged_but_leaves_the_rate_independent_tear_in_place() {
    // Study `loading_rate` (loading time 0.1-2 x): kinetic / strain energy over the approach
    // to the first trigger 0.34% (2x) to 113% (0.1x); above 5% the run warns (0.5x: 5.5%).
    // The path moves by at most 0.01 mm from the slowest run's (within the mesh scatter):
    // the gelatin tear, driven by the far-field opening, is not rate sensitive even when
    // the loading is far from quasi-static (its load is: 32% higher at 0.1x).
    let sw = study();
    let (d, fast) = (run(sw, "default"), run(sw, "T0.25"));
    assert!(
        d.kinetic_strain_ratio.expect("default K/U") < 0.05 && d.warnings.is_empty(),
        "{:?}",
        d.warnings
    );
    let k = fast.kinetic_strain_ratio.expect("fast K/U");
    assert!(k > 0.05, "K/U {k:.4} at 4x the loading rate, study: 26%");
    assert!(
        fast.warnings.iter().any(|w| w.contains("quasi-static")),
        "{:?}",
        fast.warnings
    );
    assert!(
        fast.hausdorff_error < UNCHANGED,
        "{:.3} mm",
        1e3 * fast.hausdorff_error
    );
}

#[test]
fn a_time_step_past_the_limit_stops_with_the_stability_error() {
    // Study `safety` (0.5-1.5): 0.5, 0.7 and 0.9 finish with paths within 0.003 mm (0.9's
    // peak load 27% low); 1.1 stops after 1 increment when a tip element inverts; 1.5
    // stops at step 47 on the energy blow-up check, naming the safety factor.
    let sw = study();
    let r = run(sw, "sf1.5");
    assert_eq!(r.status, RunStatus::Failed);
    assert!(
        r.reason.contains("unstable") && r.reason.contains("safety_factor"),
        "{}",
        r.reason
    );
    let step: u64 = r
        .reason
        .split("stopped at step ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no step in: {}", r.reason));
    assert!(
        step < 1000,
        "stopped at step {step}: the blow-up is caught early"
    );
}

#[test]
fn halving_the_trigger_stress_leaves_the_path_within_the_mesh_scatter() {
    // Study `trigger` (0.5-1 x 2 kPa): Hausdorff 0.004-0.020 mm from the default. The
    // paper says the path depends on the trigger; on this case not beyond the mesh scatter.
    let sw = study();
    let r = run(sw, "trig0.5");
    assert_eq!(r.status, RunStatus::Finished);
    assert!(
        r.hausdorff_error < UNCHANGED,
        "{:.3} mm",
        1e3 * r.hausdorff_error
    );
}

#[test]
fn an_equally_fine_different_mesh_moves_the_path_by_a_fraction_of_a_tip_size() {
    // Study `perturb` (gmsh algorithm 5/6 x tip size 0.97/1/1.03): Hausdorff 0.004-0.031
    // mm from the default, mean 0.002-0.025 mm (0.002-0.008 mm at the previous settings,
    // h = 0.07 mm; 0.11-0.17 mm with the directions on the explicit state).
    let sw = study();
    let r = run(sw, "alg5");
    assert_eq!(r.status, RunStatus::Finished);
    assert!(
        r.hausdorff_error < UNCHANGED,
        "{:.3} mm",
        1e3 * r.hausdorff_error
    );
    assert!(
        r.hausdorff_error > 0.0,
        "a different mesh gives a different path"
    );
}
