//! Every case in `cases/` also runs in both quasi-static modes (issue 5, item 1):
//! `quasi_static` gives the path LEFM growth predicts for it, `quasi_static_cohesive` the
//! static path of the same cohesive model the explicit run integrates.
//!
//! References:
//! - LEFM: the physics of each case, as for the explicit runs
//!   (`tests/cases_reference_paths.rs`), not a stored quasi-static path. Gelatin: a tear
//!   essentially horizontal across the block (mode I, the crack is nearly on a symmetry
//!   line), ending on the right edge. Beam: the first 40 mm of growth head up and towards
//!   mid-span (the load point). Every increment triggers exactly at the trigger stress (the
//!   load is scaled to it) at a load inside the programme; nothing is dissipated or kinetic.
//! - cohesive springs: the stored explicit reference path of the case
//!   (`reference_path.json`). Its run is quasi-static by its own measure (kinetic / strain
//!   energy 4.3% on the beam's approach to the first trigger, 1.5% on the gelatin's), so the
//!   static cohesive model must follow it: within 1% of the specimen size (the tolerance of
//!   the defaults' path error, issue 5), and on the linear elastic beam at the peak load of
//!   the explicit run's equilibrium states (`static_load_force`) within 5%.

use crate::support;

use support::cases::{self, case_dir};
use support::read_json;
use tearpath::case::{Case, Method};
use tearpath::propagate::{run, RunOptions, RunSummary};
use tearpath::solve::quasi_static::trigger_stress;
use tearpath::studies::compare::read_path_file;

/// Run `name` quasi-statically; returns the summary and the crack polyline.
fn run_quasi_static(name: &str) -> (RunSummary, Vec<[f64; 2]>) {
    run_static(name, Method::QuasiStatic)
}

/// Run `name` with a static `method`; returns the summary and the crack polyline.
fn run_static(name: &str, method: Method) -> (RunSummary, Vec<[f64; 2]>) {
    let mut case = Case::from_file(&case_dir(name).join("case.json")).expect("valid case");
    case.solver.method = method;
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the case runs to its end");
    assert_eq!(
        s.status,
        tearpath::propagate::RunStatus::Finished,
        "{}",
        s.reason
    );
    assert_eq!(s.method, method);
    let path = read_json(&dir.join("path.json"));
    let s_trig = trigger_stress(&case);
    let mut previous_load = 0.0;
    for r in path["increments"].as_array().unwrap() {
        let v = r["trigger_value"].as_f64().unwrap();
        let lf = r["load_factor"].as_f64().unwrap();
        assert!(lf > 0.0 && lf <= 1.0, "{name}: load factor {lf}");
        if method == Method::QuasiStatic {
            assert!(
                (v - s_trig).abs() < 1e-9 * s_trig,
                "{name}: trigger value {v}"
            );
        } else {
            // At the trigger, or past it at the load the last increment stopped at (the new
            // tip already beyond the trigger: growth without more load); the load never falls.
            assert!(v >= s_trig * (1.0 - 1e-9), "{name}: trigger value {v}");
            assert!(
                lf >= previous_load,
                "{name}: load factor {lf} after {previous_load}"
            );
            if lf > previous_load * (1.0 + 1e-12) {
                assert!(
                    v <= s_trig * (1.0 + tearpath::solve::secant::TRIGGER_TOL),
                    "{name}: trigger value {v} at a searched load {lf}"
                );
            }
        }
        previous_load = lf;
    }
    let e = s.final_energies.expect("energies");
    assert_eq!(e.kinetic, 0.0);
    if method == Method::QuasiStatic {
        assert_eq!(e.cohesive_dissipated, 0.0);
    } else {
        assert!(
            e.cohesive_dissipated > 0.0,
            "{name}: the springs were damaged"
        );
    }
    let pts = read_path_file(&dir.join("path.json")).unwrap().remove(0);
    eprintln!(
        "{name} {}: {} increments, {}, peak load {:.4e} N, wall {:.1} s (meshing {:.1} s, solving {:.1} s)",
        method.name(),
        s.increments,
        s.reason,
        s.peak_load_n,
        s.wall_s.total,
        s.wall_s.meshing,
        s.wall_s.solving
    );
    (s, pts)
}

/// Assert that `pts` lie within 1% of the specimen size `l` \[m\] (Hausdorff) of the case's
/// stored explicit reference path; returns the reference's peak load on its equilibrium
/// states \[N\].
fn assert_follows_reference(name: &str, pts: &[[f64; 2]], l: f64) -> f64 {
    let file = case_dir(name).join("reference_path.json");
    let reference = read_path_file(&file).unwrap().remove(0);
    let d = tearpath::studies::compare::hausdorff(&reference, pts);
    eprintln!(
        "{name} with cohesive springs: Hausdorff {:.4} mm to the explicit reference",
        1e3 * d
    );
    assert!(
        d <= 0.01 * l,
        "{name}: Hausdorff {d:.3e} m, more than 1% of {l:.3e} m"
    );
    let path = read_json(&file);
    path["increments"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|r| r["static_load_force"].as_f64())
        .fold(0.0, |m: f64, f| m.max(f.abs()))
}

#[test]
fn gelatin_tension_tears_across_horizontally_quasi_statically() {
    let (s, pts) = run_quasi_static("gelatin_tension");
    assert!(s.reason.contains("cut"), "{}", s.reason);
    assert!(
        s.warnings.iter().any(|n| n.contains("small-strain moduli")),
        "the approximation is warned about: {:?}",
        s.warnings
    );
    cases::assert_gelatin_tears_across(&pts);
}

#[test]
fn beam_mixed_mode_grows_from_the_notch_towards_the_load_point_quasi_statically() {
    let (_, pts) = run_quasi_static("beam_mixed_mode");
    cases::assert_beam_heads_for_the_load_point(&pts);
}

#[test]
fn beam_mixed_mode_with_cohesive_springs_follows_the_explicit_path_and_peak_load() {
    // Measured: 0.26 mm Hausdorff, peak 7.69 kN against 7.58 kN (+1.5%). The LEFM mode, on
    // the same mesh settings, is 23 mm off and carries 2.92 kN: the beam's cohesive zone
    // (E G_c / sigma_max^2 = 0.27 m) is longer than the beam, and the springs carry the load.
    let (s, pts) = run_static("beam_mixed_mode", Method::QuasiStaticCohesive);
    let peak = assert_follows_reference("beam_mixed_mode", &pts, 0.1);
    assert!(peak > 0.0, "the reference stores its equilibrium loads");
    assert!(
        (s.peak_load_n - peak).abs() <= 0.05 * peak,
        "peak {:.4e} N against the explicit run's {peak:.4e} N",
        s.peak_load_n
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let stats = s.secant.expect("secant statistics");
    assert!(stats.springs_max > 0 && stats.load_factors >= s.increments);
    cases::assert_beam_heads_for_the_load_point(&pts);
    cases::assert_beam_straightens_near_the_loading_axis(&pts);
}

#[test]
fn gelatin_tension_with_cohesive_springs_follows_the_explicit_tear() {
    // Measured: 0.0095 mm Hausdorff (LEFM: 0.071 mm). The load is not compared: the explicit
    // run is neo-Hookean, this one small-strain (warned), and at 30% stretch the linear body
    // is the stiffer (peak 0.130 N against 0.094 N).
    let (s, pts) = run_static("gelatin_tension", Method::QuasiStaticCohesive);
    assert_follows_reference("gelatin_tension", &pts, 8e-3);
    assert!(s.reason.contains("cut"), "{}", s.reason);
    assert!(
        s.warnings.iter().any(|n| n.contains("small-strain moduli")),
        "{:?}",
        s.warnings
    );
    cases::assert_gelatin_tears_across(&pts);
}
