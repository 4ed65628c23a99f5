//! Issue 15, item 2 (initiation from free surfaces): the Kirsch problem. A plate in
//! uniaxial tension with a small circular hole and no initial crack; the case
//! `cases/kirsch_plate_hole` (quasi-static LEFM, plane strain):
//!
//! ```text
//!   (0,20) +---------------------------+ (40,20) mm
//!   left   |             ^ crack 0     |  right: u_x = v t (ramp)
//!   u_x=0  |            (o)  a = 1 mm  |  hole at (20, 10): W = 20 mm, d/W = 0.1
//!          |             v crack 1     |
//!   (0,0)  +---------------------------+ (40,0)   corner (0,0): u_y = 0
//! ```
//!
//! Reference: Kirsch (1898), the infinite plate: the hoop stress on the hole is
//! sigma_theta = sigma (1 - 2 cos 2 theta), 3 sigma at theta = +-90 deg from the load axis
//! (the hole's top and bottom). For the finite width W the gross-section factor is
//! K_tg = K_tn / (1 - d/W) with the net-section fit of Howland's (1930) finite-strip
//! solution in Peterson's Stress Concentration Factors (W. D. Pilkey and D. F. Pilkey, 3rd
//! ed., Wiley 2008, chart 4.1; the same polynomial in Roark's Formulas for Stress and
//! Strain, table 17.1):
//!
//! ```text
//!   K_tn = 3.00 - 3.13 (d/W) + 3.66 (d/W)^2 - 1.53 (d/W)^3 = 2.7221 at d/W = 0.1
//!   K_tg = 2.7221 / 0.9 = 3.0245     (0.8% above Kirsch's 3)
//! ```
//!
//! So the two cracks must start at the hole's top and bottom when the remote stress
//! F / (W t) reaches sigma_max / K_tg = 60 MPa / 3.0245 = 19.84 MPa (asserted within 5%),
//! and run normal to the load (along y: mode I by the symmetry about x = 20 mm).
//!
//! Measured (the case as stored, 3,392 triangles): both cracks start in iteration 0 at
//! the hole's top and bottom, remote stress 19.91 MPa (0.36% above 19.84 MPa).

use crate::support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::Case;
use tearpath::propagate::{run, RunOptions, RunStatus};

const CASE: &str = "kirsch_plate_hole";

/// Net-section stress concentration of a central hole in a finite-width strip (Peterson's
/// chart 4.1, Howland 1930; module doc) \[-\].
fn k_tn(d_over_w: f64) -> f64 {
    3.00 - 3.13 * d_over_w + 3.66 * d_over_w.powi(2) - 1.53 * d_over_w.powi(3)
}

#[test]
fn kirsch_plate_hole_initiates_at_three_times_the_remote_stress_and_runs_normal_to_the_load() {
    let case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    initiates_at_the_hole_and_runs_normal_to_the_load(&case);
}

/// The same in the quasi-static mode with cohesive springs: before any crack the
/// equilibrium is the linear elastic one, so the surface's sigma_1 / sigma_max reaches 1 at
/// the same remote stress; the new cracks' cohesive segments then carry load as they open.
#[test]
fn kirsch_plate_hole_initiates_the_same_with_cohesive_springs() {
    let mut case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    case.solver.method = tearpath::case::Method::QuasiStaticCohesive;
    initiates_at_the_hole_and_runs_normal_to_the_load(&case);
}

/// The same in the explicit method (the default), started statically
/// (`solver.static_start`: the static state at 90% of the first surface node's strength,
/// its velocity included, instead of 1.56 ms of ramp-up at dt = 9.8 ns). The load
/// programme ends at 1.733 ms, where the remote stress is 5% above sigma_max / K_tg (the
/// load point moves at v = 0.2 m/s after half the 1 ms ramp: u = v (t - 0.5 ms); the plate's
/// measured stiffness F / u = 8.45 MN/m), so a later initiation fails the test, and the run
/// stops soon after the cracks start: their growth needs the load up by half again (the
/// new cracks' cohesive segments carry load; measured 3.03 kN against 1.99 kN at
/// initiation) at a time step 5 times smaller (2.0 ns), 0.3 million steps. So this test
/// checks where, when and in which direction the cracks start, and that the march is
/// quasi-static (kinetic / strain energy below 1% on the approach).
///
/// Measured: both start in iteration 0 at (20.049, 10.999) and (20.000, 9.000) mm, remote
/// stress 19.95 MPa (0.55% above 19.84 MPa), 0.30 and 0.12 deg off the normal; kinetic /
/// strain energy 0.016% on the approach.
#[test]
fn kirsch_plate_hole_initiates_the_same_in_the_explicit_method() {
    let mut case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    case.solver.method = tearpath::case::Method::Explicit;
    case.solver.static_start = true;
    case.solver.end_time = Some(1.733e-3);
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the case runs to its end");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert!(
        s.static_start.is_some(),
        "started statically: {:?}",
        s.notes
    );
    let ratio = s.kinetic_strain_ratio_approach.expect("a first trigger");
    assert!(
        ratio < 0.01,
        "kinetic / strain energy {ratio} on the approach"
    );
    assert_starts_at_the_hole(&case, &s.initiations);
    // the first segments normal to the load (along y), away from the hole
    let path = read_json(&dir.join("path.json"));
    for c in 0..2 {
        let pts: Vec<[f64; 2]> =
            serde_json::from_value(path["cracks"][c]["points"].clone()).unwrap();
        let (dx, dy) = (pts[1][0] - pts[0][0], pts[1][1] - pts[0][1]);
        let from_y = dx.atan2(dy.abs()).to_degrees();
        assert!(from_y.abs() < 5.0, "crack {c} starts {from_y:.1} deg off y");
        assert_eq!(dy.signum(), (pts[0][1] - 0.01).signum(), "into the body");
    }
}

/// Runs `case` (the Kirsch plate in one of the static modes) and checks the reference of
/// the module doc: two cracks from the hole's top and bottom at sigma_max / K_tg within 5%,
/// both running normal to the load.
fn initiates_at_the_hole_and_runs_normal_to_the_load(case: &Case) {
    assert!(
        case.geometry.cracks.is_empty(),
        "the plate has no initial crack"
    );
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(case, &dir, &RunOptions::default()).expect("the case runs to its end");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert_starts_at_the_hole(case, &s.initiations);
    let center = [0.02, 0.01];
    let path = read_json(&dir.join("path.json"));
    let cracks: Vec<Vec<[f64; 2]>> = (0..2)
        .map(|c| serde_json::from_value(path["cracks"][c]["points"].clone()).unwrap())
        .collect();
    for pts in &cracks {
        assert!(pts.len() >= 3, "the crack grew after it started: {pts:?}");
        let (first, last) = (pts[0], pts[pts.len() - 1]);
        let length = (last[1] - first[1]).abs();
        let up = (last[1] - first[1]).signum();
        assert_eq!(
            up,
            (first[1] - center[1]).signum(),
            "grows away from the hole"
        );
        for s in pts.windows(2) {
            let (dx, dy) = (s[1][0] - s[0][0], s[1][1] - s[0][1]);
            let from_y = dx.atan2(dy * up).to_degrees();
            assert!(
                from_y.abs() < 10.0,
                "a segment {from_y:.1} deg off y: {s:?}"
            );
        }
        assert!(
            (last[0] - first[0]).abs() < 0.05 * length,
            "the crack drifts {:e} m sideways over {length:e} m",
            last[0] - first[0]
        );
    }
}

/// The initiations of a Kirsch run against the module doc's reference: two, in iteration
/// 0, at the hole's top and bottom (within 1.5 surface elements), their first segment
/// within 5 deg of the surface normal, at a remote stress F / (W t) within 5% of
/// sigma_max / K_tg.
fn assert_starts_at_the_hole(case: &Case, initiations: &[tearpath::propagate::InitiationRecord]) {
    let (center, a, w, t) = ([0.02, 0.01], 0.001, 0.02, case.thickness);
    let h = case
        .initiation
        .and_then(|i| i.surface_size)
        .expect("refined");
    assert_eq!(initiations.len(), 2, "{initiations:?}");
    let mut tops = 0;
    for i in initiations {
        assert_eq!(i.iteration, 0, "{i:?}");
        assert_eq!(i.on, tearpath::geometry::Touch::Hole(0), "{i:?}");
        let r = ((i.point[0] - center[0]).powi(2) + (i.point[1] - center[1]).powi(2)).sqrt();
        assert!((r - a).abs() < 1e-9, "the mouth is {r} m from the centre");
        // theta = +-90 deg from the load axis: x at the centre's within 1.5 surface elements
        assert!(
            (i.point[0] - center[0]).abs() < 1.5 * h,
            "not at the hole's top or bottom: {i:?}"
        );
        tops += usize::from(i.point[1] > center[1]);
        // the first segment normal to sigma_1 (tangential): along the surface normal
        assert!(i.from_normal_deg.abs() < 5.0, "{i:?}");
        // the remote stress at initiation against sigma_max / K_tg (finite width)
        let remote = i.load_force.abs() / (w * t);
        let d_over_w = 2.0 * a / w;
        let expected = case.cohesive.strength / (k_tn(d_over_w) / (1.0 - d_over_w));
        assert!(
            (remote / expected - 1.0).abs() < 0.05,
            "remote stress {remote:e} Pa at initiation, expected {expected:e} Pa within 5%"
        );
    }
    assert_eq!(tops, 1, "one crack from the top, one from the bottom");
}
