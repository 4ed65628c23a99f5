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
    // a point load on an arc: not supported yet, said so
    let text = semicircle(
        r#"[{"points": [[0.005, 0], [0.005, 0.004]], "start": "mouth", "end": "tip"}]"#,
        r#", "top": {"point": [0.0141421356237309505, 0.0141421356237309505]}"#,
    );
    let c = Case::from_json(&text, Path::new("arcs.json")).expect("the file itself is valid");
    let e = tearpath::geometry::validate(&c, &c.geometry)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("not on the outer boundary") || e.contains("arcs are not supported"),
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
