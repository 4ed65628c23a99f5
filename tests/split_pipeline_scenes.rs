//! The crack surgery on meshes from the crate's own .geo writer (pipeline::mesh_iteration:
//! geometry -> .geo -> gmsh 4.8.4 -> read -> split -> check), for the mouth configurations
//! the hand-made tests cannot reach: a crack cutting the body in two (two mouths, no tip),
//! a mouth on a circular hole, and a mouth at a corner of the outer polygon.
//!
//! ```text
//!   two mouths                  mouth on a hole            mouth at a corner
//!   +-----------+               +-----------+              +-----------+
//!   |           |               |   ( o )==> tip           |           |
//!   |===========|  body cut     |           |              | tip       |
//!   |           |  in two       |           |              |/          |
//!   +-----------+               +-----------+              +-----------+
//! ```
//!
//! Reference: the issue's rules for the split (the tip is never split, a mouth always is;
//! boundary pieces take the copy on their own side; n = (-t_y, t_x) points into the plus
//! face) and the geometry of each scene (block 8 x 15 mm of case B, `cases/gelatin_tension`).

use crate::support;

use support::cases::case_path;
use support::read_json;
use tearpath::case::{Case, CrackEnd, Point};
use tearpath::mesh::iteration::mesh_iteration;
use tearpath::mesh::Mesh;

/// Case B with extra boundary pieces `left` (edge 3) and `ring` (hole 0, if any).
fn case(holes: &str) -> Case {
    let path = case_path("gelatin_tension");
    let mut v = read_json(&path);
    v["geometry"]["holes"] = serde_json::from_str(holes).unwrap();
    v["boundaries"]["left"] = serde_json::json!({"edge": 3});
    if holes != "[]" {
        v["boundaries"]["ring"] = serde_json::json!({"hole": 0});
    }
    Case::from_json(&v.to_string(), &path).unwrap()
}

fn nodes_at(mesh: &Mesh, p: Point) -> Vec<u32> {
    (0..mesh.n_nodes() as u32)
        .filter(|&v| {
            let q = mesh.nodes[v as usize];
            (q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12
        })
        .collect()
}

#[test]
fn crack_through_the_body_splits_both_mouths_and_has_no_tip() {
    let c = case("[]");
    let mut g = c.geometry.clone();
    g.cracks[0].points = vec![[0.0, 0.010], [0.004, 0.0105], [0.008, 0.010]];
    g.cracks[0].end = CrackEnd::Mouth;
    g.cracks[0].cohesive = vec![false, true];
    let dir = tempfile::tempdir().unwrap();
    let m = mesh_iteration(&c, &g, dir.path()).unwrap();
    assert!(m.mesh.tips.is_empty());
    assert_eq!(m.stats.n_tips, 0);
    for mouth in [[0.0, 0.010], [0.008, 0.010]] {
        assert_eq!(nodes_at(&m.mesh, mouth).len(), 2, "mouth {mouth:?}");
    }
    // every crack node is split: pairs share no node between the faces
    assert!(m
        .mesh
        .pairs
        .iter()
        .all(|p| p.nodes[0] != p.nodes[2] && p.nodes[1] != p.nodes[3]));
    assert!(m.stats.cohesive_elements > 0 && m.stats.free_crack_pairs > 0);
    assert!((m.stats.area_m2 - 0.008 * 0.015).abs() < 1e-15);
}

#[test]
fn mouth_on_a_circular_hole_is_split_and_both_copies_are_on_the_hole() {
    let c = case(r#"[{"circle": {"center": [0.004, 0.005], "radius": 0.001}}]"#);
    let mut g = c.geometry.clone();
    g.cracks[0].points = vec![[0.005, 0.005], [0.006, 0.005]];
    g.cracks[0].start = CrackEnd::Mouth;
    g.cracks[0].end = CrackEnd::Tip;
    let dir = tempfile::tempdir().unwrap();
    let m = mesh_iteration(&c, &g, dir.path()).unwrap();
    let mouth = nodes_at(&m.mesh, [0.005, 0.005]);
    assert_eq!(mouth.len(), 2);
    let ring = m.mesh.group("ring").unwrap();
    for v in &mouth {
        assert!(ring.nodes.contains(v));
        assert_eq!(ring.edges.iter().filter(|e| e.contains(v)).count(), 1);
        // the copy above the crack (y > 5 mm side) is the plus face: n = (0, 1)
        let e = ring.edges.iter().find(|e| e.contains(v)).unwrap();
        let other = if e[0] == *v { e[1] } else { e[0] };
        let above = m.mesh.nodes[other as usize][1] > 0.005;
        assert_eq!(m.mesh.crack_side[*v as usize], if above { 1 } else { -1 });
    }
    assert_eq!(
        nodes_at(&m.mesh, [0.006, 0.005]).len(),
        1,
        "the tip is not split"
    );
    let r = m.stats.tips[0].ratio_to_size_tip.unwrap();
    assert!((0.7..=1.3).contains(&r), "{r}");
}

#[test]
fn mouth_at_a_corner_gives_each_edge_its_own_copy() {
    let c = case("[]");
    let mut g = c.geometry.clone();
    g.cracks[0].points = vec![[0.0, 0.0], [0.001, 0.001]];
    let dir = tempfile::tempdir().unwrap();
    let m = mesh_iteration(&c, &g, dir.path()).unwrap();
    let corner = nodes_at(&m.mesh, [0.0, 0.0]);
    assert_eq!(corner.len(), 2);
    // crack direction (1, 1)/sqrt 2, n = (-1, 1)/sqrt 2: the left edge is on the plus side
    let side_in = |name: &str| -> Vec<i8> {
        let grp = m.mesh.group(name).unwrap();
        corner
            .iter()
            .filter(|v| grp.nodes.contains(v))
            .map(|&v| m.mesh.crack_side[v as usize])
            .collect()
    };
    assert_eq!(side_in("bottom"), vec![-1]);
    assert_eq!(side_in("left"), vec![1]);
}
