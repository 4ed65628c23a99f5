//! Issue 15, item 4 (merging): a growing crack that meets another crack ends on it. The
//! case `cases/plate_crack_merging` (our own scene; its README gives every number):
//!
//! ```text
//!   (0,20) +-----------------------------+ (40,20) mm
//!   left   |                             |  right: u_x = v t (ramp)
//!   u_x=0  |                   __.(26,11)|  crack 1: (0,4) -> (26,11), its tip arrested
//!          |           __J.---'          |  crack 0: (20,0) -> (20,2), a tip, grows up
//!   (0,4)  |__.---'      |               |  J: where crack 0 meets crack 1
//!   (0,0)  +-------------^---------------+ (40,0)   corner (0,0): u_y = 0
//!                      (20,0)
//! ```
//!
//! References: geometry and topology. Crack 0 ends on crack 1: its last point lies on crack
//! 1's original segment (to 1e-9 of crack 1's length; it is written as a point of that
//! segment, so to rounding), and crack 1 has a vertex there. Separation is the count
//! 1 + E - V + K (`geometry::topology`): with crack 1 an edge crack, V = 3 (outer, two
//! cracks), E = 3 (crack 0 on the outer boundary and on crack 1, crack 1 on the outer
//! boundary), K = 1: 2 pieces, the part (0,0)-(20,0)-J-(0,4) is cut off, and the run
//! stops "cut". With crack 1 interior (the same line from x = 8 mm, both ends arrested)
//! E = 2: 1 piece, and
//! with no tip left to grow the run stops saying so. The final geometry of each, meshed by
//! gmsh and split (three node copies at J), passes every mesh check and has the same
//! number of pieces.
//!
//! Measured (quasi-static, about 2.5 s each): the edge scene merges after 13 increments
//! at J = (18.857, 9.077) mm, the interior one after 12 at (18.977, 9.109) mm (both bend
//! left towards crack 1 in their last increments; docs/topology.md).

use crate::support;

use support::cases::case_dir;
use support::read_json;
use tearpath::case::{Case, CrackEnd, Geometry, Point};
use tearpath::propagate::{run, RunOptions, RunStatus, RunSummary};

const CASE: &str = "plate_crack_merging";

/// Run `case` into a temporary folder; the summary, the final geometry (from `path.json`)
/// and the folder.
fn run_case(case: &Case) -> (RunSummary, Geometry, tempfile::TempDir) {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(case, &dir, &RunOptions::default()).expect("the case runs to its end");
    let path = read_json(&dir.join("path.json"));
    let mut g = case.geometry.clone();
    for (c, cr) in g.cracks.iter_mut().enumerate() {
        cr.points = serde_json::from_value(path["cracks"][c]["points"].clone()).unwrap();
        cr.cohesive = serde_json::from_value(path["cracks"][c]["cohesive"].clone()).unwrap();
    }
    g.cracks[0].end = CrackEnd::Mouth;
    (s, g, out)
}

/// Distance from `p` to the segment a-b \[m\].
fn to_segment(p: Point, a: Point, b: Point) -> f64 {
    let (d, w) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let t = ((w[0] * d[0] + w[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
    (w[0] - t * d[0]).hypot(w[1] - t * d[1])
}

/// The assertions both scenes share: crack 0's end is a mouth on crack 1, on crack 1's
/// original segment `a`-`b` within 1e-9 of its length and one of crack 1's points; the
/// final geometry meshes, splits (every check) into `pieces` pieces. Returns the junction.
fn assert_ends_on_crack_1(
    case: &Case,
    s: &RunSummary,
    g: &Geometry,
    dir: &std::path::Path,
    pieces: usize,
) -> Point {
    let (a, b) = (
        case.geometry.cracks[1].points[0],
        case.geometry.cracks[1].points[1],
    );
    let mouths = read_json(&dir.join("run").join("summary.json"))["mouths"].clone();
    assert!(
        mouths.as_array().unwrap().contains(
            &serde_json::json!({"crack": 0, "end": "end", "on": {"kind": "crack", "index": 1}})
        ),
        "{mouths}"
    );
    let pts = &g.cracks[0].points;
    let j = pts[pts.len() - 1];
    let len1 = (b[0] - a[0]).hypot(b[1] - a[1]);
    let off = to_segment(j, a, b);
    assert!(off <= 1e-9 * len1, "the junction is {off:e} m off crack 1");
    assert!(
        g.cracks[1].points.contains(&j),
        "crack 1 has no vertex at the junction"
    );
    assert_eq!(g.cracks[1].points.len(), 3);
    assert_eq!(s.pieces, pieces);
    assert_eq!(tearpath::geometry::pieces(g), pieces);
    let m = tearpath::mesh::iteration::mesh_iteration(case, g, &dir.join("final"))
        .expect("the T junction meshes, splits and passes every mesh check");
    assert_eq!(tearpath::mesh::pieces::count(&m.mesh), pieces);
    let at_j = (0..m.mesh.n_nodes())
        .filter(|&v| m.mesh.nodes[v] == j)
        .count();
    assert_eq!(at_j, 3, "the junction node has three copies");
    j
}

#[test]
fn plate_crack_merging_onto_an_edge_crack_cuts_off_a_piece() {
    let case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    let (s, g, out) = run_case(&case);
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert!(
        s.reason.contains("separate the body into 2 pieces"),
        "{}",
        s.reason
    );
    let j = assert_ends_on_crack_1(&case, &s, &g, out.path(), 2);
    // inside the plate, between crack 1's ends (not snapped to one)
    assert!(j[0] > 0.001 && j[0] < 0.025, "{j:?}");
}

#[test]
fn plate_crack_merging_onto_an_interior_crack_leaves_one_piece() {
    let mut case = Case::from_file(&case_dir(CASE).join("case.json")).expect("valid case");
    // crack 1 on the same line, from x = 8 mm: interior, both ends arrested
    let c1 = &mut case.geometry.cracks[1];
    c1.points[0] = [0.008, 0.004 + 0.007 * 8.0 / 26.0];
    c1.start = CrackEnd::Arrested;
    let (s, g, out) = run_case(&case);
    assert_eq!(s.status, RunStatus::Finished, "{}", s.reason);
    assert!(
        s.reason.contains("no crack tip left") && s.reason.contains("crack 0 end on crack 1"),
        "{}",
        s.reason
    );
    assert!(!s.reason.contains("cut"), "{}", s.reason);
    let j = assert_ends_on_crack_1(&case, &s, &g, out.path(), 1);
    assert!(j[0] > 0.009 && j[0] < 0.025, "{j:?}");
}
