//! Issue 15, item 3: the two tips of an interior crack under a symmetric load grow in the
//! same increments and stay symmetric. Our own scene:
//!
//! ```text
//!   (0,40) +-----------------+ (40,40) mm   top: u_y = v t (ramp)
//!          |        /        |
//!          |       /  crack  |   (17.5, 17.5) -> (22.5, 22.5) mm, 45 deg, tips at both ends
//!          |      /          |
//!   (0,0)  +-----------------+ (40,0)       bottom: u_y = 0; corner (0,0): u_x = 0
//! ```
//!
//! Reference: symmetry and the direction of mode I. Rotating the scene by 180 deg about
//! the centre (20, 20) mm maps it onto itself (up to a rigid motion), so the two tips'
//! paths are point-symmetric: point i of the polyline and point n - 1 - i add up to twice
//! the centre (asserted within 1% of the crack length). Each tip kinks (MTS for a 45 deg
//! crack: about -53 deg) and then runs normal to the load, along x (the last segments
//! within 5 deg of it).
//!
//! On a gmsh mesh the two load factors differ by up to 2.4% (measured below), more than
//! the default tie of 1e-3: then the tips take turns (measured 8 and 8 of 16 increments, in
//! runs of up to 5). `propagation.trigger_tie = 0.05` ties them: measured, both tips in
//! every one of the 8 iterations, asymmetry 0.024 mm = 0.15% of the 16.7 mm crack.

use std::path::Path;

use tearpath::case::Case;
use tearpath::propagate::{run, RunOptions, RunStatus};

fn case_text(tie: &str) -> String {
    format!(
        r#"{{
  "name": "two_tips",
  "geometry": {{
    "outer": [[0.0, 0.0], [0.04, 0.0], [0.04, 0.04], [0.0, 0.04]],
    "cracks": [{{"points": [[0.0175, 0.0175], [0.0225, 0.0225]], "start": "tip", "end": "tip"}}]
  }},
  "boundaries": {{"bottom": {{"edge": 0}}, "top": {{"edge": 2}}, "corner": {{"point": [0.0, 0.0]}}}},
  "thickness": 0.005,
  "material": {{"model": "linear_elastic", "young_modulus": 3.0e9, "poisson_ratio": 0.35, "density": 1190.0}},
  "cohesive": {{"strength": 60.0e6, "fracture_energy": 400.0}},
  "loads": [
    {{"type": "fixed", "boundary": "bottom", "components": ["y"]}},
    {{"type": "fixed", "boundary": "corner", "components": ["x"]}},
    {{"type": "displacement", "boundary": "top", "component": "y", "velocity": 0.2, "ramp_time": 0.001}}
  ],
  "mesh": {{"size_tip": 0.00015, "size_crack": 0.0003, "size_far": 0.003, "tip_radius": 0.003, "crack_radius": 0.002}},
  "solver": {{"method": "quasi_static", "end_time": 0.01}},
  "propagation": {{"increment_length": 0.0006, "ring_radii": [0.0006], "trigger_radius": 0.00015, "max_increments": 16{tie}}}
}}"#
    )
}

#[test]
fn two_tips_of_an_inclined_interior_crack_grow_together_and_point_symmetric() {
    let case = Case::from_json(
        &case_text(r#", "trigger_tie": 0.05"#),
        Path::new("two_tips.json"),
    )
    .expect("valid case");
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("runs");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    let path: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("path.json")).unwrap()).unwrap();
    let inc = path["increments"].as_array().unwrap();
    assert_eq!(inc.len(), 16);
    for pair in inc.chunks(2) {
        assert_eq!(pair[0]["iteration"], pair[1]["iteration"], "{pair:?}");
        assert_ne!(pair[0]["end"], pair[1]["end"], "{pair:?}");
    }
    let pts: Vec<[f64; 2]> = serde_json::from_value(path["cracks"][0]["points"].clone()).unwrap();
    let n = pts.len();
    let length: f64 = pts
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    for i in 0..n {
        let (a, b) = (pts[i], pts[n - 1 - i]);
        let off = 0.5 * (a[0] + b[0] - 0.04).hypot(a[1] + b[1] - 0.04);
        assert!(
            off < 0.01 * length,
            "points {i} and {}: {off:e} m off symmetry",
            n - 1 - i
        );
    }
    for (p, q) in [(pts[1], pts[0]), (pts[n - 2], pts[n - 1])] {
        let deg = (q[1] - p[1]).atan2(q[0] - p[0]).to_degrees();
        let off = deg.abs().min(180.0 - deg.abs());
        assert!(off < 5.0, "the last segment is {deg} deg from +x");
    }
}

#[test]
fn trigger_tie_out_of_range_is_refused_with_its_field() {
    let e = Case::from_json(
        &case_text(r#", "trigger_tie": 0.7"#),
        Path::new("two_tips.json"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("propagation.trigger_tie") && e.contains("[0, 0.5]"),
        "{e}"
    );
}

/// Issue 15, item 3, "cracks from two notches": a plate with an edge notch on each side,
/// 2 mm apart in height, in tension along y (the same plate, material and mesh as above).
///
/// ```text
///   (0,40) +-----------------+ (40,40) mm   top: u_y = v t (ramp)
///          |             ====| (40, 21) -> (37, 21) mm
///          |====             | (0, 19) -> (3, 19) mm
///   (0,0)  +-----------------+ (40,0)       bottom: u_y = 0; corner (0,0): u_x = 0
/// ```
///
/// Reference: symmetry and mode I. The scene is point-symmetric about (20, 20) mm, so the
/// two paths are: point i of crack 0 plus point i of crack 1 is twice the centre (within
/// 1% of a crack's length), and, with the tie, both tips advance in every iteration. Each
/// runs normal to the load, along x (within 5 deg). Measured: both tips in each of the 8
/// iterations, asymmetry 0.034 mm (0.44% of the 7.8 mm cracks), 0.9 s.
#[test]
fn cracks_from_two_notches_grow_in_the_same_increments_and_point_symmetric() {
    let text = r#"{
  "name": "two_notches",
  "geometry": {
    "outer": [[0.0, 0.0], [0.04, 0.0], [0.04, 0.04], [0.0, 0.04]],
    "cracks": [
      {"points": [[0.0, 0.019], [0.003, 0.019]], "start": "mouth", "end": "tip"},
      {"points": [[0.04, 0.021], [0.037, 0.021]], "start": "mouth", "end": "tip"}
    ]
  },
  "boundaries": {"bottom": {"edge": 0}, "top": {"edge": 2}, "corner": {"point": [0.0, 0.0]}},
  "thickness": 0.005,
  "material": {"model": "linear_elastic", "young_modulus": 3.0e9, "poisson_ratio": 0.35, "density": 1190.0},
  "cohesive": {"strength": 60.0e6, "fracture_energy": 400.0},
  "loads": [
    {"type": "fixed", "boundary": "bottom", "components": ["y"]},
    {"type": "fixed", "boundary": "corner", "components": ["x"]},
    {"type": "displacement", "boundary": "top", "component": "y", "velocity": 0.2, "ramp_time": 0.001}
  ],
  "mesh": {"size_tip": 0.00015, "size_crack": 0.0003, "size_far": 0.003, "tip_radius": 0.003, "crack_radius": 0.002},
  "solver": {"method": "quasi_static", "end_time": 0.01},
  "propagation": {"increment_length": 0.0006, "ring_radii": [0.0006], "trigger_radius": 0.00015, "max_increments": 16, "trigger_tie": 0.05}
}"#;
    let case = Case::from_json(text, Path::new("two_notches.json")).expect("valid case");
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("runs");
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    let path: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("path.json")).unwrap()).unwrap();
    let inc = path["increments"].as_array().unwrap();
    assert_eq!(inc.len(), 16);
    for pair in inc.chunks(2) {
        assert_eq!(pair[0]["iteration"], pair[1]["iteration"], "{pair:?}");
        assert_ne!(pair[0]["crack"], pair[1]["crack"], "{pair:?}");
    }
    let crack = |c: usize| -> Vec<[f64; 2]> {
        serde_json::from_value(path["cracks"][c]["points"].clone()).unwrap()
    };
    let (a, b) = (crack(0), crack(1));
    assert_eq!(a.len(), b.len());
    let length: f64 = a
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    for (p, q) in a.iter().zip(&b) {
        let off = (p[0] + q[0] - 0.04).hypot(p[1] + q[1] - 0.04);
        assert!(
            off < 0.01 * length,
            "{p:?} and {q:?}: {off:e} m off symmetry"
        );
    }
    for w in a.windows(2) {
        let heading = (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]).to_degrees();
        assert!(heading.abs() < 5.0, "crack 0 heading {heading} deg");
    }
}
