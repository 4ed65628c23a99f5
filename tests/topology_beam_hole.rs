//! Issue 15, "a crack into a hole goes on", in a beam: `cases/beam_hole_crack` (our own
//! scene; its README gives every number's source), a notched beam in four-point bending
//! with a hole on the notch's line.
//!
//! ```text
//!        load (30, 20)     load (50, 20)
//!   +-----------v-------------v---------------+
//!   |                 ( o )  hole r 2.5 mm at (40, 10) mm: crack 1 from its top
//!   |                   |    notch crack 0 from (40, 0) mm into the hole's bottom
//!   +---^---------------+-------------------^-+
//! ```
//!
//! References: topology and symmetry. Crack 0 grows in mode I (the scene is symmetric
//! about x = 40 mm) and ends on the hole: the beam is still one piece. The hoop stress is
//! then largest at the hole's top, the lower fibre of the bent ligament above it, so the
//! new crack starts there, normal to the beam's axis, and runs to the top edge between
//! the load points (constant moment): the beam separates into 2 pieces. Tolerances: crack
//! 0 within a third of the tip element (0.05 mm; the scatter of an unsymmetric mesh,
//! measured 0.042 mm) of x = 40 mm; the initiation within one surface edge
//! (size_crack) of the hole's top; crack 1 ends on the top edge within 10% of the 20 mm
//! depth of x = 40 mm (measured 0.99 mm: its last increments turn in the ligament of under
//! 2 mm that its 0.6 mm ring samples).

use crate::support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::Case;
use tearpath::propagate::{run, RunOptions, RunStatus};

#[test]
fn beam_hole_crack_enters_the_hole_and_a_new_crack_from_its_top_cuts_the_beam() {
    let case = Case::from_file(&case_dir("beam_hole_crack").join("case.json")).expect("valid case");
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
    let summary = read_json(&dir.join("summary.json"));
    assert_eq!(
        summary["mouths"],
        serde_json::json!([
            {"crack": 0, "end": "start", "on": {"kind": "outer"}},
            {"crack": 0, "end": "end", "on": {"kind": "hole", "index": 0}},
            {"crack": 1, "end": "start", "on": {"kind": "hole", "index": 0}},
            {"crack": 1, "end": "end", "on": {"kind": "outer"}}
        ])
    );
    // one initiation, at the hole's top, after crack 0 reached the hole
    assert_eq!(s.initiations.len(), 1, "{:?}", s.initiations);
    let i = &s.initiations[0];
    let top = [0.04, 0.0125];
    let d = (i.point[0] - top[0]).hypot(i.point[1] - top[1]);
    assert!(d <= case.mesh.size_crack, "initiation at {:?}", i.point);
    let path = read_json(&dir.join("path.json"));
    let crack = |c: usize| -> Vec<[f64; 2]> {
        serde_json::from_value(path["cracks"][c]["points"].clone()).unwrap()
    };
    let (c0, c1) = (crack(0), crack(1));
    for p in &c0 {
        assert!(
            (p[0] - 0.04).abs() < case.mesh.size_tip / 3.0,
            "crack 0 off the axis: {p:?}"
        );
    }
    let end0 = c0[c0.len() - 1];
    let r = (end0[0] - 0.04).hypot(end0[1] - 0.01);
    assert!(
        (r - 0.0025).abs() < 1e-12,
        "crack 0 ends {r} m from the centre"
    );
    for w in c1.windows(2) {
        assert!(w[1][1] > w[0][1], "crack 1 turns back down: {w:?}");
    }
    let end1 = c1[c1.len() - 1];
    assert!((end1[1] - 0.02).abs() < 1e-12, "crack 1 ends at {end1:?}");
    assert!(
        (end1[0] - 0.04).abs() < 0.1 * 0.02,
        "crack 1 ends at {end1:?}"
    );
}
