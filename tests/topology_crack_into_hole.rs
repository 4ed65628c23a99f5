//! Issue 15, item 1 ("cut means separated"): a crack that runs into a hole does not cut
//! the body. The case `cases/plate_hole_edge_crack` (our own scene):
//!
//! ```text
//!   (0,20) +-------------------+ (40,20) mm
//!   left   |        ( O )      |  right: u_x = v t (ramp)
//!   u_x=0  |          |        |  O: hole r = 3 mm at (20, 10)
//!          |          |        |  |: the path, straight up from the 2 mm edge crack
//!   (0,0)  +----------^--------+ (40,0)   corner (0,0): u_y = 0
//! ```
//!
//! References: symmetry and topology. Uniform tension along x is symmetric about the
//! crack's line x = 20 mm (the corner support only removes the rigid motion), so the crack
//! grows in mode I straight up (within 1% of its growth; what breaks the symmetry is the
//! unsymmetric mesh) until it reaches the hole and ends on it. A crack from the bottom
//! edge into a hole leaves the plate in one piece (1 + E - V + K = 1 + 2 - 3 + 1), so the
//! run must not say "cut": with no tip left it stops saying so, and `summary.json` names
//! what each mouth lies on. The mesh of the final geometry, split, has one piece too.
//!
//! Measured (quasi-static, 8 increments, about 3 s): the path within 0.016 mm of
//! x = 20 mm, its end on the hole's circle to 1e-18 m.
//!
//! Issue 15, item 2, with initiation (the case as stored has `"initiation": {}`): the run
//! goes on. The ligament above the hole (y = 13 to 20 mm) now carries the load in tension
//! and bending, its largest tension on the hole's far side, the top of the hole (20, 13)
//! mm, by the symmetry about x = 20 mm: a new crack starts there when the hoop stress reaches
//! the strength and runs up to the top edge; with the mouths crack 0 on the outer boundary
//! and the hole, crack 1 on the hole and the outer boundary the plate is in two pieces
//! (1 + E - V + K = 1 + 4 - 4 + 1 = 2): the run stops "cut". Measured: the new crack starts in
//! iteration 8 at (20.000, 13.000) mm, 2.5 deg off the hole's normal, and reaches the top
//! edge at x = 19.981 mm after 11 more increments (19 in all, about 4 s).

use crate::support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::{Case, CrackEnd};
use tearpath::propagate::{run, RunOptions, RunStatus};

const CASE: &str = "plate_hole_edge_crack";

#[test]
fn plate_hole_edge_crack_ends_on_the_hole_and_the_plate_stays_in_one_piece() {
    let mut case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    // without initiation nothing can grow once the crack is in the hole
    case.initiation = None;
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the case runs to its end");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert!(
        s.reason.contains("no crack tip left") && s.reason.contains("crack 0 end on hole 0"),
        "{}",
        s.reason
    );
    assert!(!s.reason.contains("cut"), "{}", s.reason);
    assert_eq!(s.pieces, 1);
    let summary = read_json(&dir.join("summary.json"));
    assert_eq!(
        summary["mouths"],
        serde_json::json!([
            {"crack": 0, "end": "start", "on": {"kind": "outer"}},
            {"crack": 0, "end": "end", "on": {"kind": "hole", "index": 0}}
        ])
    );
    // mode I up to the hole: straight along x = 20 mm, within 1% of the growth
    let path = read_json(&dir.join("path.json"));
    let pts: Vec<[f64; 2]> = serde_json::from_value(path["cracks"][0]["points"].clone()).unwrap();
    let (center, radius) = ([0.02, 0.01], 0.003);
    let growth = center[1] - radius - 0.002;
    for w in pts.windows(2) {
        assert!(w[1][1] > w[0][1], "the path turns back: {w:?}");
    }
    for p in &pts {
        assert!(
            (p[0] - 0.02).abs() < 0.01 * growth,
            "off the symmetry line: {p:?}"
        );
    }
    let end = pts[pts.len() - 1];
    let r = ((end[0] - center[0]).powi(2) + (end[1] - center[1]).powi(2)).sqrt();
    assert!(
        (r - radius).abs() < 1e-12,
        "the end is {r} m from the hole's centre"
    );
    // the final geometry meshes and splits into one piece
    let mut g = case.geometry.clone();
    g.cracks[0].points = pts;
    g.cracks[0].end = CrackEnd::Mouth;
    g.cracks[0].cohesive = serde_json::from_value(path["cracks"][0]["cohesive"].clone()).unwrap();
    assert_eq!(tearpath::geometry::pieces(&g), 1);
    let m = tearpath::mesh::iteration::mesh_iteration(&case, &g, &out.path().join("final"))
        .expect("the crack into the hole meshes and splits");
    assert_eq!(tearpath::mesh::pieces::count(&m.mesh), 1);
    assert!(m.mesh.tips.is_empty());
}

#[test]
fn plate_hole_edge_crack_goes_on_from_the_far_side_of_the_hole_until_the_plate_separates() {
    let case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    assert!(case.initiation.is_some(), "the stored case initiates");
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the case runs to its end");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert!(
        s.reason.contains("separate the body into 2 pieces"),
        "{}",
        s.reason
    );
    assert_eq!(s.pieces, 2);
    // one new crack, from the hole's far side (its top), after crack 0 reached the hole
    let (center, radius) = ([0.02, 0.01], 0.003);
    assert_eq!(s.initiations.len(), 1, "{:?}", s.initiations);
    let i = &s.initiations[0];
    assert_eq!((i.crack, i.on), (1, tearpath::geometry::Touch::Hole(0)));
    let top = [center[0], center[1] + radius];
    let h_far = case.mesh.size_far;
    assert!(
        ((i.point[0] - top[0]).powi(2) + (i.point[1] - top[1]).powi(2)).sqrt() < h_far,
        "the new crack starts at {:?}, not at the hole's top",
        i.point
    );
    assert!((i.sigma_1 / case.cohesive.strength - 1.0).abs() < 1e-9);
    let path = read_json(&dir.join("path.json"));
    let first: Vec<[f64; 2]> = serde_json::from_value(path["cracks"][0]["points"].clone()).unwrap();
    let entered = path["increments"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["crack"] == 0)
        .map(|r| r["iteration"].as_u64().unwrap())
        .max()
        .unwrap();
    assert!(
        i.iteration > entered as usize,
        "started before crack 0 reached the hole"
    );
    let end = first[first.len() - 1];
    let r = ((end[0] - center[0]).powi(2) + (end[1] - center[1]).powi(2)).sqrt();
    assert!(
        (r - radius).abs() < 1e-12,
        "crack 0 ends {r} m from the centre"
    );
    // the new crack runs up to the top edge, mode I by symmetry: within 1% of its length
    let second: Vec<[f64; 2]> =
        serde_json::from_value(path["cracks"][1]["points"].clone()).unwrap();
    let last = second[second.len() - 1];
    assert!((last[1] - 0.02).abs() < 1e-12, "crack 1 ends at {last:?}");
    let length = last[1] - second[0][1];
    for p in &second {
        assert!((p[0] - 0.02).abs() < 0.01 * length, "off x = 20 mm: {p:?}");
    }
    assert_eq!(
        summary_mouths(&dir),
        serde_json::json!([
            {"crack": 0, "end": "start", "on": {"kind": "outer"}},
            {"crack": 0, "end": "end", "on": {"kind": "hole", "index": 0}},
            {"crack": 1, "end": "start", "on": {"kind": "hole", "index": 0}},
            {"crack": 1, "end": "end", "on": {"kind": "outer"}}
        ])
    );
}

fn summary_mouths(dir: &std::path::Path) -> serde_json::Value {
    read_json(&dir.join("summary.json"))["mouths"].clone()
}
