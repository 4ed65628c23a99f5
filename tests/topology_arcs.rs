//! Issue 15, item 5: outer boundaries with circular arcs (`geometry.arcs`, gmsh `Circle`),
//! on our own scenes: a semicircular specimen with an edge crack from its flat side, and a
//! disc (four quarter arcs) with an interior crack.
//!
//! ```text
//!            ___(0,R)___               ,--(0,R)--.
//!          /             \            /           \
//!         |      |        |      (-R,0)   ----   (R,0)     interior crack on y = 0
//!   (-R,0) -------^-------- (R,0)     \           /
//!           edge crack at x = 5 mm     `--(0,-R)-'
//! ```
//!
//! References: geometry. Every node gmsh puts on an arc lies on its circle (to 1e-9 of
//! the radius: coordinates are printed with 16 digits); the triangles tile the exact area
//! (pi R^2 / 2, pi R^2) less the chords' segments, r^2 |sweep| theta^2 / 12 with theta =
//! h / R; and the chord tolerance (sagitta) of every boundary edge on an arc is
//! h^2 / (8 R) with h its length, so with edges of at most 1.5 h_far it stays below
//! (1.5 h_far)^2 / (8 R) (R = 20 mm, h_far = 2 mm: 0.056 mm).

use std::path::Path;

use tearpath::case::Case;
use tearpath::mesh::iteration::mesh_iteration;
use tearpath::mesh::Mesh;

const R: f64 = 0.02;
const H_FAR: f64 = 0.002;

/// A case with `outer`, `arcs` (JSON), `cracks` (JSON) and `boundaries` (JSON).
fn case(outer: &str, arcs: &str, cracks: &str, boundaries: &str, load_on: &str) -> String {
    format!(
        r#"{{
  "name": "arcs",
  "geometry": {{"outer": {outer}, "arcs": {arcs}, "cracks": {cracks}}},
  "boundaries": {boundaries},
  "thickness": 0.005,
  "material": {{"model": "linear_elastic", "young_modulus": 3e9, "poisson_ratio": 0.35, "density": 1190}},
  "cohesive": {{"strength": 6e7, "fracture_energy": 400}},
  "loads": [{{"type": "fixed", "boundary": "{load_on}", "components": ["x", "y"]}}],
  "mesh": {{"size_tip": 0.00025, "size_crack": 0.0005, "size_far": {H_FAR}, "tip_radius": 0.004}},
  "solver": {{"end_time": 1e-3}},
  "propagation": {{"increment_length": 0.001, "ring_radii": [0.001], "trigger_radius": 0.00025}}
}}"#
    )
}

fn semicircle(cracks: &str, extra_boundaries: &str) -> String {
    let arcs = r#"[{"edge": 1, "center": [0, 0], "turn": "ccw"}, {"edge": 2, "center": [0, 0], "turn": "ccw"}]"#;
    let b = format!(
        r#"{{"flat": {{"edge": 0}}, "right_arc": {{"edge": 1}}, "left_arc": {{"edge": 2}}{extra_boundaries}}}"#
    );
    case(
        "[[-0.02, 0], [0.02, 0], [0, 0.02]]",
        arcs,
        cracks,
        &b,
        "flat",
    )
}

fn disc() -> String {
    let arcs: Vec<String> = (0..4)
        .map(|e| format!(r#"{{"edge": {e}, "center": [0, 0], "turn": "ccw"}}"#))
        .collect();
    case(
        "[[0.02, 0], [0, 0.02], [-0.02, 0], [0, -0.02]]",
        &format!("[{}]", arcs.join(", ")),
        r#"[{"points": [[-0.004, 0], [0.004, 0]], "start": "tip", "end": "tip"}]"#,
        r#"{"rim": {"edge": 0}, "rim1": {"edge": 1}, "rim2": {"edge": 2}, "rim3": {"edge": 3}}"#,
        "rim",
    )
}

fn mesh(text: &str, dir: &Path) -> (Case, Mesh) {
    let c = Case::from_json(text, Path::new("arcs.json")).expect("valid case");
    let m = mesh_iteration(&c, &c.geometry, dir).expect("meshes and passes the mesh checks");
    (c, m.mesh)
}

/// Every node of the groups `arcs` on the circle of radius R round the origin (1e-9 R), and
/// the largest sagitta of their edges \[m\], checked against the stated chord tolerance.
fn assert_on_circle(m: &Mesh, arcs: &[&str]) -> f64 {
    let mut sagitta: f64 = 0.0;
    for name in arcs {
        let g = m.group(name).unwrap_or_else(|| panic!("group {name}"));
        assert!(g.edges.len() >= 4, "{name}: {} edges", g.edges.len());
        for &v in &g.nodes {
            let p = m.nodes[v as usize];
            let r = p[0].hypot(p[1]);
            assert!((r - R).abs() <= 1e-9 * R, "{name}: node {p:?} at r = {r}");
        }
        for e in &g.edges {
            let (a, b) = (m.nodes[e[0] as usize], m.nodes[e[1] as usize]);
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            sagitta = sagitta.max(R - mid[0].hypot(mid[1]));
        }
    }
    assert!(
        sagitta <= (1.5 * H_FAR).powi(2) / (8.0 * R),
        "sagitta {sagitta:e} m"
    );
    sagitta
}

fn area(m: &Mesh) -> f64 {
    m.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| m.nodes[v as usize]);
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
        })
        .sum()
}

#[test]
fn semicircle_and_disc_mesh_with_nodes_on_their_arcs() {
    let out = tempfile::tempdir().unwrap();
    let crack = r#"[{"points": [[0.005, 0], [0.005, 0.004]], "start": "mouth", "end": "tip"}]"#;
    let (_, m) = mesh(&semicircle(crack, ""), &out.path().join("semi"));
    let s_semi = assert_on_circle(&m, &["right_arc", "left_arc"]);
    let exact = std::f64::consts::PI * R * R / 2.0;
    let deficit = R * R * std::f64::consts::PI * (1.5 * H_FAR / R).powi(2) / 12.0;
    let a = area(&m);
    assert!(
        a < exact && exact - a < deficit,
        "semicircle area {a:e} vs {exact:e} m^2"
    );
    assert_eq!(m.tips.len(), 1);
    let (_, m) = mesh(&disc(), &out.path().join("disc"));
    let s_disc = assert_on_circle(&m, &["rim", "rim1", "rim2", "rim3"]);
    let exact = std::f64::consts::PI * R * R;
    let a = area(&m);
    assert!(
        a < exact && exact - a < 2.0 * deficit,
        "disc area {a:e} vs {exact:e} m^2"
    );
    assert_eq!(m.tips.len(), 2);
    assert_eq!(tearpath::mesh::pieces::count(&m), 1);
    eprintln!("largest sagitta: semicircle {s_semi:e} m, disc {s_disc:e} m");
}

#[test]
fn arcs_that_are_not_supported_or_malformed_are_refused_with_the_field() {
    // an arc whose second end is off its circle
    let text = semicircle(
        r#"[{"points": [[0.005, 0], [0.005, 0.004]], "start": "mouth", "end": "tip"}]"#,
        "",
    )
    .replace(r#"[0, 0.02]]"#, r#"[0, 0.021]]"#);
    let c = Case::from_json(&text, Path::new("arcs.json")).expect("the file itself is valid");
    let e = tearpath::geometry::validate(&c, &c.geometry)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("arc 0 on outer edge 1") && e.contains("one radius"),
        "{e}"
    );
    // a point piece off the arc (0.1 mm outside it) is not on the boundary, and says which
    let text = semicircle(
        r#"[{"points": [[0.005, 0], [0.005, 0.004]], "start": "mouth", "end": "tip"}]"#,
        r#", "top": {"point": [0.0142128463, 0.0142128463]}"#,
    );
    let c = Case::from_json(&text, Path::new("arcs.json")).expect("the file itself is valid");
    let e = tearpath::geometry::validate(&c, &c.geometry)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("boundary piece `top`") && e.contains("not on the outer boundary"),
        "{e}"
    );
    // an arc on an edge that does not exist, in the case validation
    let text = disc().replace(r#"{"edge": 3, "#, r#"{"edge": 7, "#);
    let e = Case::from_json(&text, Path::new("arcs.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("geometry.arcs[3].edge") && e.contains("edge 7 does not exist"),
        "{e}"
    );
}

/// A semicircle whose arc is split at 120 deg (edges 1 and 2), with a point piece at the
/// top (0, R), inside edge 1's arc, and a crack whose mouth lies on the arc at 60 deg.
///
/// ```text
///              top (0,R): a point piece on the arc (t = 0.75 of edge 1)
///           ,--*--.
///       120/      \  mouth at 60 deg, crack 3 mm along the inward radius
///         |      /  |
///   (-R,0) -------- (R,0)   flat: fixed
/// ```
#[test]
fn a_point_piece_and_a_crack_mouth_on_an_arc_get_their_own_vertex_on_the_circle() {
    let (c60, s60) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    let mouth = [R * c60, R * s60];
    let tip = [(R - 0.003) * c60, (R - 0.003) * s60];
    let (c120, s120) = (120f64.to_radians().cos(), 120f64.to_radians().sin());
    let text = case(
        &format!(
            "[[-0.02, 0], [0.02, 0], [{:.17}, {:.17}]]",
            R * c120,
            R * s120
        ),
        r#"[{"edge": 1, "center": [0, 0], "turn": "ccw"}, {"edge": 2, "center": [0, 0], "turn": "ccw"}]"#,
        &format!(
            r#"[{{"points": [[{:.17}, {:.17}], [{:.17}, {:.17}]], "start": "mouth", "end": "tip"}}]"#,
            mouth[0], mouth[1], tip[0], tip[1]
        ),
        r#"{"flat": {"edge": 0}, "right_arc": {"edge": 1}, "left_arc": {"edge": 2}, "top": {"point": [0, 0.02]}}"#,
        "flat",
    );
    let out = tempfile::tempdir().unwrap();
    let (_, m) = mesh(&text, out.path());
    assert_on_circle(&m, &["right_arc", "left_arc"]);
    // the point piece is one node, at (0, R)
    let top = m.group("top").expect("the point piece's group");
    assert_eq!(top.nodes.len(), 1, "{:?}", top.nodes);
    let p = m.nodes[top.nodes[0] as usize];
    assert!(
        p[0].abs() <= 1e-9 * R && (p[1] - R).abs() <= 1e-9 * R,
        "top at {p:?}"
    );
    // the crack's mouth: its face nodes at the arc's 60 deg point (both copies), on the circle
    let on_mouth: Vec<[f64; 2]> = m
        .nodes
        .iter()
        .copied()
        .filter(|q| (q[0] - mouth[0]).hypot(q[1] - mouth[1]) <= 1e-9 * R)
        .collect();
    assert_eq!(
        on_mouth.len(),
        2,
        "the mouth node and its copy: {on_mouth:?}"
    );
    assert_eq!(m.tips.len(), 1);
    // the crack opens the arc at the mouth: still one piece
    assert_eq!(tearpath::mesh::pieces::count(&m), 1);
}

/// `cases/plate_arc_side`: a plate whose right side is an arc bulging out, in tension along
/// y, with an edge crack from the left side at mid-height: mode I by symmetry, the crack
/// runs along y = 5 mm and meets the arc, where it ends (on the circle itself, not its
/// chord) as a mouth, and the plate is in two pieces. Quasi-static (LEFM), 14 increments.
///
/// ```text
///   (0,10) +------------+ (20,10)   top: displaced along y, held along x
///          |             `.
///   mouth  |=====>         )  arc round (15, 5), r = sqrt(50) mm: its rightmost point
///          |             ,'         (22.07, 5) mm
///    (0,0) +------------+ (20,0)    bottom: fixed
/// ```
#[test]
fn a_crack_that_reaches_an_arc_ends_on_the_circle_and_separates_the_plate() {
    use tearpath::propagate::{run, RunOptions, RunStatus};
    let file =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases/plate_arc_side/case.json");
    let case = Case::from_file(&file).expect("valid case");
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
    let text = std::fs::read_to_string(dir.join("path.json")).unwrap();
    let path: serde_json::Value = serde_json::from_str(&text).unwrap();
    let pts: Vec<[f64; 2]> = serde_json::from_value(path["cracks"][0]["points"].clone()).unwrap();
    let end = pts[pts.len() - 1];
    let (c, r) = ([0.015, 0.005], 50f64.sqrt() * 1e-3);
    let d = (end[0] - c[0]).hypot(end[1] - c[1]);
    assert!(
        (d - r).abs() <= 1e-12,
        "the end {end:?} is {:e} m off the circle",
        d - r
    );
    // beyond the chord x = 20 mm: on the arc, not on the straight edge it replaces
    assert!(end[0] > 0.0215, "end {end:?}");
    // mode I by symmetry: along y = 5 mm within 1% of the 20 mm growth
    for p in &pts {
        assert!((p[1] - 0.005).abs() < 0.01 * 0.02, "off the line: {p:?}");
    }
}
