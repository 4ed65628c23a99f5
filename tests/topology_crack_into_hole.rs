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

mod support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::{Case, CrackEnd};
use tearpath::propagate::{run, RunOptions, RunStatus};

const CASE: &str = "plate_hole_edge_crack";

#[test]
fn plate_hole_edge_crack_ends_on_the_hole_and_the_plate_stays_in_one_piece() {
    let case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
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
