//! The two case files of `cases/` load, and their geometry passes the pre-meshing checks;
//! broken variants of the gelatin block are rejected with messages naming the segment.
//!
//! Reference: the case data of `docs/method.md` (beam 375 x 100 mm, notch
//! 19 mm at x = 137.5 mm; gelatin 8 x 15 mm, 1 mm crack at 10 mm height) and the silent
//! gmsh failures of `docs/gmsh.md` the checks exist for.
//!
//! ```text
//!   gelatin block (8 x 15 mm), crack from the left edge:
//!   +--------+ 15 mm        variants: self-crossing crack, tip outside the body,
//!   |        |                        tip 0.02 mm below the top edge, a 1e-9 m segment,
//!   |--      | 10 mm                  a crack running through a circular hole
//!   |        |
//!   +--------+ 0
//! ```

use crate::support;

use support::cases::case_path;
use tearpath::case::{BoundaryPiece, Case, CrackEnd, Hole};
use tearpath::geometry::validate;
use tearpath::Error;

fn gelatin() -> Case {
    Case::from_file(&case_path("gelatin_tension")).unwrap()
}

/// Replace the crack polyline of `case` (mouth at the first point, tip at the last).
fn with_crack(mut case: Case, pts: &[[f64; 2]]) -> Case {
    let c = &mut case.geometry.cracks[0];
    c.points = pts.to_vec();
    c.start = CrackEnd::Mouth;
    c.end = CrackEnd::Tip;
    c.cohesive = vec![false; pts.len() - 1];
    case
}

fn geometry_error(case: &Case) -> String {
    match validate(case, &case.geometry) {
        Err(Error::Geometry(m)) => m,
        other => panic!("expected Error::Geometry, got {other:?}"),
    }
}

#[test]
fn both_case_files_load_and_validate() {
    let beam = Case::from_file(&case_path("beam_mixed_mode")).unwrap();
    validate(&beam, &beam.geometry).unwrap();
    // the data of the method notes, in SI units
    assert_eq!(beam.geometry.outer[2], [0.375, 0.1]);
    assert_eq!(
        beam.geometry.cracks[0].points,
        vec![[0.1375, 0.0], [0.1375, 0.019]]
    );
    assert_eq!(beam.boundaries["load"], BoundaryPiece::Point([0.1875, 0.1]));
    let (l, r) = match (
        &beam.boundaries["support_left"],
        &beam.boundaries["support_right"],
    ) {
        (BoundaryPiece::Point(l), BoundaryPiece::Point(r)) => (*l, *r),
        other => panic!("{other:?}"),
    };
    assert!((r[0] - l[0] - 0.324).abs() < 1e-12, "span 324 mm");
    assert!(
        ((l[0] + r[0]) / 2.0 - 0.1875).abs() < 1e-12,
        "symmetric about mid-span"
    );
    assert!(
        (0.1875 - 0.1375 - 0.05f64).abs() < 1e-12,
        "notch 50 mm from mid-span"
    );
    assert!(beam.solver.end_time.is_some());

    let gel = gelatin();
    validate(&gel, &gel.geometry).unwrap();
    assert_eq!(
        gel.geometry.cracks[0].points,
        vec![[0.0, 0.01], [0.001, 0.01]]
    );
    // wave speed about 4.4 m/s (method notes): a wave crosses the 15 mm block in 3.4 ms;
    // the loading programme must be many crossings long (the tear takes 0.093 s, 27
    // crossings; whether that is quasi-static enough is the run's own check, the kinetic /
    // strain energy on the approach to the first trigger: 1.5%)
    let c = gel.material.wave_speed();
    assert!((c - 4.4).abs() < 0.2, "{c}");
    assert!(gel.solver.end_time.unwrap() > 50.0 * 0.015 / c);
}

#[test]
fn self_crossing_crack_is_rejected() {
    let case = with_crack(
        gelatin(),
        &[
            [0.0, 0.01],
            [0.003, 0.01],
            [0.003, 0.012],
            [0.002, 0.012],
            [0.002, 0.008],
        ],
    );
    let m = geometry_error(&case);
    assert!(m.contains("crack 0 segment 3 ((0.002, 0.012)-(0.002, 0.008)) crosses or touches crack 0 segment 0"), "{m}");
}

#[test]
fn crack_outside_the_body_is_rejected() {
    let case = with_crack(gelatin(), &[[0.0, 0.01], [-0.001, 0.01]]);
    let m = geometry_error(&case);
    assert!(
        m.contains("crack 0 point 1 (-0.001, 0.01) end (tip) is outside the body"),
        "{m}"
    );
}

#[test]
fn tip_too_close_to_the_boundary_is_rejected() {
    // tip 0.02 mm below the top edge, size_tip 0.05 mm
    let case = with_crack(gelatin(), &[[0.0, 0.01], [0.003, 0.01], [0.003, 0.01498]]);
    let m = geometry_error(&case);
    assert!(
        m.contains("crack 0 end (tip) at (0.003, 0.01498) on segment 1"),
        "{m}"
    );
    assert!(m.contains("from outer edge 2"), "{m}");
}

#[test]
fn tiny_segment_is_rejected() {
    let case = with_crack(
        gelatin(),
        &[
            [0.0, 0.01],
            [0.0005, 0.01],
            [0.0005 + 1e-9, 0.01],
            [0.001, 0.01],
        ],
    );
    let m = geometry_error(&case);
    assert!(
        m.contains("crack 0 segment 1") && m.contains("is tiny"),
        "{m}"
    );
}

#[test]
fn crack_through_a_hole_is_rejected() {
    let mut case = with_crack(gelatin(), &[[0.0, 0.01], [0.006, 0.01]]);
    case.geometry.holes.push(Hole::Circle {
        center: [0.004, 0.0102],
        radius: 0.001,
    });
    let m = geometry_error(&case);
    assert!(
        m.contains("crack 0 segment 0 ((0, 0.01)-(0.006, 0.01)) crosses or touches hole 0"),
        "{m}"
    );
}
