use std::path::Path;

use super::*;
use crate::mesh::gmsh::process::save_target;

/// Unit square, edge crack from the left edge at mid-height, a load point on the top
/// edge, an edge part on the bottom, a circle hole carrying a boundary name.
const SMALL: &str = r#"{
    "name": "small",
    "geometry": {"outer": [[0,0],[1,0],[1,1],[0,1]],
                 "holes": [{"circle": {"center": [0.7, 0.3], "radius": 0.1}}],
                 "cracks": [{"points": [[0,0.5],[0.2,0.5],[0.3,0.55]], "start": "mouth", "end": "tip"}]},
    "boundaries": {"bottom": {"edge": 0}, "load": {"point": [0.5, 1.0]},
                   "pad": {"edge_part": {"edge": 0, "from": [0.6, 0], "to": [0.2, 0]}},
                   "ring": {"hole": 0}},
    "thickness": 0.01,
    "material": {"model": "linear_elastic", "young_modulus": 1e9, "poisson_ratio": 0.3, "density": 1000},
    "cohesive": {"strength": 1e6, "fracture_energy": 100},
    "loads": [{"type": "fixed", "boundary": "bottom", "components": ["x", "y"]}],
    "mesh": {"size_tip": 0.01, "size_crack": 0.02, "size_far": 0.1}
}"#;

fn small() -> Case {
    Case::from_json(SMALL, Path::new("small.json")).unwrap()
}

/// Coordinates of `Point(tag)` in the text.
fn point(text: &str, tag: usize) -> Point {
    let head = format!("Point({tag}) = {{");
    let l = text.lines().find(|l| l.starts_with(&head)).unwrap();
    let inner = &l[head.len()..l.find('}').unwrap()];
    let v: Vec<f64> = inner
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect();
    [v[0], v[1]]
}

fn braces(l: &str) -> Vec<usize> {
    let a = l.rfind('{').unwrap();
    let b = l.rfind('}').unwrap();
    l[a + 1..b]
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect()
}

fn line_with<'a>(text: &'a str, start: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("no line `{start}` in\n{text}"))
}

#[test]
fn physical_groups_follow_the_contract() {
    let c = small();
    let t = write_geo(&c, &c.geometry, "mesh.msh").unwrap();
    // exact names, tags 1.. in the documented order (boundaries in name order)
    for (k, head) in [
        "Physical Surface(\"body\", 1)",
        "Physical Curve(\"crack_0\", 2)",
        "Physical Point(\"mouth_0_start\", 3)",
        "Physical Point(\"tip_0_end\", 4)",
        "Physical Curve(\"bottom\", 5)",
        "Physical Point(\"load\", 6)",
        "Physical Curve(\"pad\", 7)",
        "Physical Curve(\"ring\", 8)",
    ]
    .iter()
    .enumerate()
    {
        let l = line_with(&t, head);
        assert!(l.contains(&format!(", {})", k + 1)), "{l}");
    }
    assert_eq!(t.matches("Physical ").count(), 8);
    // crack: 2 segments, both embedded, listed in polyline order
    let crack = braces(line_with(&t, "Physical Curve(\"crack_0\""));
    assert_eq!(crack.len(), 2);
    let emb = line_with(&t, "Line{");
    assert_eq!(braces(&emb[..emb.find('}').unwrap() + 1]), crack);
    assert!(line_with(&t, "Line{").ends_with("In Surface{1};"));
    let seg0 = braces(line_with(&t, &format!("Line({}) =", crack[0])));
    let seg1 = braces(line_with(&t, &format!("Line({}) =", crack[1])));
    assert_eq!(seg0[1], seg1[0], "segments share their middle point");
    assert_eq!(point(&t, seg1[1]), [0.3, 0.55]);
    // the tip group is the last crack point
    assert_eq!(
        braces(line_with(&t, "Physical Point(\"tip_0_end\"")),
        vec![seg1[1]]
    );
    // the mouth is a vertex of the outer loop, at the crack's first point
    let mouth = braces(line_with(&t, "Physical Point(\"mouth_0_start\""))[0];
    assert_eq!(mouth, seg0[0]);
    assert_eq!(point(&t, mouth), [0.0, 0.5]);
    let outer = braces(line_with(&t, "Curve Loop(1)"));
    let loop_points: Vec<usize> = outer
        .iter()
        .flat_map(|l| braces(line_with(&t, &format!("Line({l}) ="))))
        .collect();
    assert!(loop_points.contains(&mouth));
    // outer loop: 4 edges + load point on edge 2, pad ends on edge 0, mouth on edge 3 = 8 lines
    assert_eq!(outer.len(), 8);
    // consecutive loop lines are connected
    for w in outer.windows(2) {
        let a = braces(line_with(&t, &format!("Line({}) =", w[0])));
        let b = braces(line_with(&t, &format!("Line({}) =", w[1])));
        assert_eq!(a[1], b[0]);
    }
    // bottom edge = 3 pieces, the pad the middle one, from x = 0.2 to 0.6
    let bottom = braces(line_with(&t, "Physical Curve(\"bottom\""));
    assert_eq!(bottom.len(), 3);
    let pad = braces(line_with(&t, "Physical Curve(\"pad\""));
    assert_eq!(pad, vec![bottom[1]]);
    let ends = braces(line_with(&t, &format!("Line({}) =", pad[0])));
    assert_eq!(
        (point(&t, ends[0]), point(&t, ends[1])),
        ([0.2, 0.0], [0.6, 0.0])
    );
    // load point is on the top edge at x = 0.5
    let load = braces(line_with(&t, "Physical Point(\"load\""))[0];
    assert_eq!(point(&t, load), [0.5, 1.0]);
    // circle hole: 4 arcs
    assert_eq!(braces(line_with(&t, "Physical Curve(\"ring\"")).len(), 4);
    assert_eq!(t.matches("Circle(").count(), 4);
    assert!(line_with(&t, "Plane Surface(1)").contains("{1, 2}"));
}

#[test]
fn options_fields_and_save() {
    let c = small();
    let t = write_geo(&c, &c.geometry, "mesh.msh").unwrap();
    for l in [
        "General.NumThreads = 1;",
        "Geometry.AutoCoherence = 0;",
        "Mesh.Algorithm = 6;",
        "Mesh.RandomSeed = 1;",
        "Mesh.MeshSizeExtendFromBoundary = 0;",
        "Mesh.MeshSizeFromPoints = 0;",
        "Mesh.MeshSizeFromCurvature = 0;",
        "Mesh.MshFileVersion = 2.2;",
        "Mesh.Binary = 0;",
        "Mesh.SaveAll = 0;",
        "Field[1] = Distance;",
        "Field[2] = Threshold;",
        "Field[2].SizeMin = 0.01;",
        "Field[2].SizeMax = 0.1;",
        "Field[2].DistMax = 0.2;",
        "Field[3] = Distance;",
        "Field[4].SizeMin = 0.02;",
        "Field[4].DistMax = 0.4;",
        "Field[5] = Min;",
        "Field[5].FieldsList = {2, 4};",
        "Background Field = 5;",
    ] {
        assert!(t.lines().any(|x| x == l), "missing `{l}`");
    }
    // tip field on the tip point; crack field on both segments
    let tip = braces(line_with(&t, "Physical Point(\"tip_0_end\""));
    assert_eq!(braces(line_with(&t, "Field[1].PointsList")), tip);
    assert_eq!(
        braces(line_with(&t, "Field[3].CurvesList")),
        braces(line_with(&t, "Physical Curve(\"crack_0\""))
    );
    // longest segment 0.2 m, h 0.01: 2 * 0.2 / 0.01 + 2 = 42 points
    assert!(t.contains("Field[3].NumPointsPerCurve = 42;"));
    // ends by meshing and saving
    let tail: Vec<&str> = t.lines().rev().take(2).collect();
    assert_eq!(tail, vec!["Save \"mesh.msh\";", "Mesh 2;"]);
    assert_eq!(save_target(&t).as_deref(), Some("mesh.msh"));
}

#[test]
fn numbers_round_trip() {
    let mut c = small();
    let x = 0.1 + 0.2; // 0.30000000000000004: needs 17 digits
    let y = 1.0 / 3.0;
    c.geometry.cracks[0].points[2] = [x, y];
    let t = write_geo(&c, &c.geometry, "m.msh").unwrap();
    let tip = braces(line_with(&t, "Physical Point(\"tip_0_end\""))[0];
    let p = point(&t, tip);
    assert_eq!(p[0].to_bits(), x.to_bits());
    assert_eq!(p[1].to_bits(), y.to_bits());
}

#[test]
fn two_mouths_and_mouth_on_a_hole() {
    let mut c = small();
    // cut through: from the left edge to the right edge
    c.geometry.cracks[0].points = vec![[0.0, 0.5], [0.5, 0.6], [1.0, 0.6]];
    c.geometry.cracks[0].end = CrackEnd::Mouth;
    c.geometry.cracks[0].cohesive = vec![false, true];
    let t = write_geo(&c, &c.geometry, "m.msh").unwrap();
    assert!(t.contains("Physical Point(\"mouth_0_end\""));
    assert!(!t.contains("tip_0"));
    assert!(!t.contains("Field[1]"), "no tip field without tips");
    assert!(t.contains("Field[5].FieldsList = {4};"));
    let outer = braces(line_with(&t, "Curve Loop(1)"));
    assert_eq!(outer.len(), 9, "two mouths on two edges + load + pad ends");
    // crack ending on the circle hole at angle 180 deg: the arc is split there
    let mut c = small();
    c.geometry.cracks[0].points = vec![[0.0, 0.3], [0.6, 0.3]];
    c.geometry.cracks[0].end = CrackEnd::Mouth;
    c.geometry.cracks[0].cohesive = vec![false];
    let t = write_geo(&c, &c.geometry, "m.msh").unwrap();
    let m = braces(line_with(&t, "Physical Point(\"mouth_0_end\""))[0];
    let p = point(&t, m);
    assert!(
        (p[0] - 0.6).abs() < 1e-15 && (p[1] - 0.3).abs() < 1e-15,
        "{p:?}"
    );
    let arcs = braces(line_with(&t, "Physical Curve(\"ring\""));
    assert_eq!(
        arcs.len(),
        4,
        "default vertex at 180 deg replaced by the mouth"
    );
    assert!(arcs
        .iter()
        .any(|a| braces(line_with(&t, &format!("Circle({a}) ="))).contains(&m)));
}

#[test]
fn mouth_at_a_corner_reuses_the_vertex_and_arrested_tip_is_a_tip() {
    let mut c = small();
    c.geometry.cracks[0].points = vec![[0.0, 0.0], [0.1, 0.1]];
    c.geometry.cracks[0].end = CrackEnd::Arrested;
    c.geometry.cracks[0].cohesive = vec![false];
    c.boundaries.clear();
    let t = write_geo(&c, &c.geometry, "m.msh").unwrap();
    // Point(1) is outer vertex 0 = the mouth; the loop has only the 4 polygon edges
    assert_eq!(
        braces(line_with(&t, "Physical Point(\"mouth_0_start\"")),
        vec![1]
    );
    assert_eq!(braces(line_with(&t, "Curve Loop(1)")).len(), 4);
    let tip = braces(line_with(&t, "Physical Point(\"tip_0_end\""));
    assert_eq!(braces(line_with(&t, "Field[1].PointsList")), tip);
}

#[test]
fn invalid_geometry_and_bad_save_name_are_refused() {
    let mut c = small();
    c.geometry.cracks[0].points[2] = [1.5, 0.5];
    assert!(matches!(
        write_geo(&c, &c.geometry.clone(), "m.msh"),
        Err(Error::Geometry(_))
    ));
    let c = small();
    assert!(matches!(
        write_geo(&c, &c.geometry, "a\"b.msh"),
        Err(Error::ScriptText { .. })
    ));
    assert!(matches!(
        write_geo(&c, &c.geometry, ""),
        Err(Error::Usage(_))
    ));
}

#[test]
fn a_mouth_on_another_crack_is_that_cracks_point() {
    // crack 1 from the bottom edge up onto crack 0's interior point (0.25, 0.525)
    let mut c = small();
    c.geometry.cracks[0].points = vec![[0.0, 0.5], [0.2, 0.5], [0.25, 0.525], [0.3, 0.55]];
    c.geometry.cracks[0].cohesive = vec![false, true, true];
    c.geometry.cracks.push(Crack {
        points: vec![[0.25, 0.0], [0.25, 0.525]],
        start: CrackEnd::Mouth,
        end: CrackEnd::Mouth,
        cohesive: vec![true],
    });
    let t = write_geo(&c, &c.geometry, "m.msh").unwrap();
    let m = braces(line_with(&t, "Physical Point(\"mouth_1_end\""))[0];
    assert_eq!(point(&t, m), [0.25, 0.525]);
    // the Point is used by a Line of each crack, and written once
    let lines_at = |group: &str| {
        braces(line_with(&t, &format!("Physical Curve(\"{group}\"")))
            .into_iter()
            .filter(|l| braces(line_with(&t, &format!("Line({l}) ="))).contains(&m))
            .count()
    };
    assert_eq!(lines_at("crack_0"), 2);
    assert_eq!(lines_at("crack_1"), 1);
    let at_j = t
        .lines()
        .filter(|l| l.starts_with("Point(") && l.contains("{0.25, 0.525, 0}"))
        .count();
    assert_eq!(at_j, 1, "{t}");
    // the bottom edge got crack 1's start as a vertex; nothing went onto the loop for its end
    let outer = braces(line_with(&t, "Curve Loop(1)"));
    assert_eq!(
        outer.len(),
        9,
        "4 corners, mouth 0, crack 1's start, load, 2 pad ends"
    );
}
