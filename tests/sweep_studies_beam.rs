//! The stability studies of docs/studies.md that concern the beam (paper case A), pinned with
//! one small sweep (`tearpath::studies::sweep`): each test states the finding of the full study
//! (`tearpath sweep cases/beam_mixed_mode/case.json --preset P`) and asserts it on the runs
//! of this grid, with a margin.
//!
//! ```text
//!   one sweep, one-at-a-time around the case, path errors against the default run:
//!     default (-30 mm/s, K/U 4.3% over the approach to the first trigger, 2.6% at it)
//!     load_time 0.1 (-300 mm/s) | trigger 0.5 (1.78 MPa instead of the 3.56 MPa strength)
//! ```
//!
//! Scales: specimen size L = 100 mm (the depth the crack crosses); 1% of L = 1 mm; the
//! path's scatter over equally fine meshes (preset `perturb`) is 0.36-0.93 mm (Hausdorff).

use std::path::Path;
use std::sync::OnceLock;

use tearpath::propagate::RunStatus;
use tearpath::studies::sweep::{self, GridFile, Reference, RunResult, Sweep, SweepOptions};

fn study() -> &'static Sweep {
    static SWEEP: OnceLock<Sweep> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temporary directory");
        let grid = GridFile {
            load_time: vec![0.1],
            trigger: vec![0.5],
            reference: Some(Reference::Default),
            ..GridFile::default()
        };
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/beam_mixed_mode/case.json");
        sweep::sweep(
            &case,
            &grid,
            &dir.path().join("sweep"),
            &SweepOptions {
                jobs: 2,
                progress: false,
                replot: false,
                repeat: 1,
            },
        )
        .expect("the sweep runs")
    })
}

fn run<'a>(sw: &'a Sweep, id_part: &str) -> &'a RunResult {
    sw.runs
        .iter()
        .find(|r| r.id.ends_with(id_part))
        .unwrap_or_else(|| panic!("no run `{id_part}`"))
}

#[test]
fn ten_times_faster_loading_is_flagged_and_moves_the_beam_path() {
    // Study `loading_rate` (0.1-2 x the case's loading time): K/U over the approach to the
    // first trigger 1.1% (2x) to 101% (0.1x); the path stays within 0.36 mm of the slowest
    // run up to K/U = 17.9% (0.5x) and moves by 1.3 mm at 52% (0.25x) and 3.9 mm at 101%
    // (0.1x): the 5% warning is conservative for this case, by a factor of about 4-10.
    let sw = study();
    let (d, fast) = (run(sw, "default"), run(sw, "T0.1"));
    assert!(
        d.kinetic_strain_ratio.expect("K/U") < 0.05 && d.warnings.is_empty(),
        "{:?}",
        d.warnings
    );
    assert!(
        fast.kinetic_strain_ratio.expect("K/U") > 0.5,
        "{:?}",
        fast.kinetic_strain_ratio
    );
    assert!(
        fast.warnings.iter().any(|w| w.contains("quasi-static")),
        "{:?}",
        fast.warnings
    );
    assert!(
        fast.hausdorff_error > 1.5e-3,
        "moved {:.2} mm, study: 3.9 mm",
        1e3 * fast.hausdorff_error
    );
}

#[test]
fn halving_the_trigger_stress_moves_the_beam_path_beyond_the_mesh_scatter() {
    // Study `trigger` (0.5-1 x the strength): the path moves by 0.61 mm (0.85 x), 1.29 mm
    // (0.7 x) and 2.0 mm (0.5 x): on the beam the path depends on the trigger stress, as
    // the paper says, beyond the 0.36-0.93 mm mesh scatter below 0.7 x. (The earlier
    // triggers come at K/U 5.2-8.6% over the approach and warn; the loading-rate study
    // moves the path by 0.36 mm at 17.9%, so the move is the trigger's, not the dynamics'.)
    let sw = study();
    let r = run(sw, "trig0.5");
    assert_eq!(r.status, RunStatus::Finished, "{}", r.reason);
    assert!(
        r.hausdorff_error > 1.2e-3,
        "moved {:.2} mm, study: 2.0 mm",
        1e3 * r.hausdorff_error
    );
    assert!(
        r.hausdorff_error < 5e-3,
        "moved {:.2} mm: more than a sensitivity",
        1e3 * r.hausdorff_error
    );
}
