//! gmsh 4.8.4 meshes the .geo that tearpath writes, for both cases of
//! `docs/method.md` (paper's beam and gelatin block) and for a 20-segment kinked
//! crack, with the crack embedded and the sizes from the fields.
//!
//! ```text
//!   beam 375 x 100 mm          gelatin 8 x 15 mm           kinked crack in 60 x 40 mm
//!   +--------v--------+        +-------+  ^ top            +----------------------+
//!   |                 |        |       |                   |                      |
//!   |      |          |        |--     |  <- 1 mm crack    |--/\/\/\/\/\/\/\/\/\  |
//!   +-^----|------^---+        |       |                   |                      |
//!     support  notch           +-------+  fixed            +----------------------+
//! ```
//!
//! Reference: the measured gmsh facts of `docs/gmsh.md` (exit 0, no
//! `Error`, MSH 2.2 with `$Elements`; a 400 x 100 mm beam at h_tip 0.7 mm gave 1,300-3,200
//! triangles, the 8 x 15 mm block at h_tip 0.05 mm 700-2,400). The full MSH reader lives in
//! `tearpath::mesh::msh`; here only the element lines of type 2 (3-node triangle) and 1
//! (2-node line) are counted.

use crate::support;

use std::path::{Path, PathBuf};

use support::cases::case_path;
use tearpath::case::{BoundaryPiece, Case, Crack, CrackEnd, Hole};
use tearpath::mesh::gmsh::{run_gmsh, write_geo_file, GmshLog};

/// Counts of element types in the `$Elements` section of an MSH 2.2 ASCII file:
/// (triangles, lines, points).
fn element_counts(msh: &Path) -> (usize, usize, usize) {
    let text = std::fs::read_to_string(msh).unwrap();
    let body = text
        .split("$Elements")
        .nth(1)
        .unwrap()
        .split("$EndElements")
        .next()
        .unwrap();
    let (mut tri, mut lin, mut pt) = (0, 0, 0);
    for l in body.lines().skip(2) {
        match l.split_whitespace().nth(1) {
            Some("2") => tri += 1,
            Some("1") => lin += 1,
            Some("15") => pt += 1,
            _ => {}
        }
    }
    (tri, lin, pt)
}

/// Write the .geo of `case` into a fresh folder, run gmsh, return the log and the mesh path.
fn mesh(case: &Case, dir: &Path) -> (GmshLog, PathBuf) {
    let geo = dir.join("mesh.geo");
    write_geo_file(case, &case.geometry, &geo, "mesh.msh").unwrap();
    let log = run_gmsh(&geo, 60.0).unwrap_or_else(|e| panic!("{e}"));
    (log, dir.join("mesh.msh"))
}

fn assert_clean(log: &GmshLog) {
    assert!(log.version.starts_with("4.8."), "{}", log.version);
    for l in log.stdout.lines().chain(log.stderr.lines()) {
        assert!(!l.contains("Error"), "gmsh printed an error: {l}");
    }
}

#[test]
fn beam_case_meshes_with_crack_and_supports() {
    let case = Case::from_file(&case_path("beam_mixed_mode")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (log, msh) = mesh(&case, dir.path());
    assert_clean(&log);
    let (tri, lines, points) = element_counts(&msh);
    // notes: 1,300-3,200 triangles for a 400 x 100 mm beam at these sizes; allow a margin
    assert!((800..=6000).contains(&tri), "{tri} triangles");
    // the notch, 19 mm at 1.5 mm along the crack and 0.7 mm at the tip: at least 19/1.5 edges
    assert!(lines >= 13, "{lines} crack edges");
    // mouth, tip, two supports, load point
    assert_eq!(points, 5);
}

#[test]
fn gelatin_case_meshes_reproducibly() {
    let case = Case::from_file(&case_path("gelatin_tension")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (log, msh) = mesh(&case, dir.path());
    assert_clean(&log);
    let (tri, lines, points) = element_counts(&msh);
    assert!((300..=8000).contains(&tri), "{tri} triangles");
    // the 1 mm crack at 0.18 mm along the crack, 0.09 mm at the tip: >= 6 edges;
    // plus the bottom and top edges at <= 1 mm: >= 8 + 8 edges
    assert!(lines >= 6 + 16, "{lines} line elements");
    assert_eq!(points, 2, "mouth and tip");
    // one thread, fixed seed: the same .geo gives the same bytes (notes: 10 of 10 runs)
    let first = std::fs::read(&msh).unwrap();
    run_gmsh(&dir.path().join("mesh.geo"), 60.0).unwrap();
    assert!(first == std::fs::read(&msh).unwrap(), "second run differs");
}

/// Crack of 20 straight segments of 2.5 mm from a mouth on the left edge of a 60 x 40 mm
/// block: the first horizontal, then alternately +45 and -45 deg (turns of 45 then 90 deg).
pub fn kinked_case() -> Case {
    let mut case = Case::from_file(&case_path("beam_mixed_mode")).unwrap();
    case.geometry.outer = vec![[0.0, 0.0], [0.06, 0.0], [0.06, 0.04], [0.0, 0.04]];
    let mut pts = vec![[0.0, 0.02]];
    for k in 0..20 {
        let a: f64 = if k == 0 {
            0.0
        } else if k % 2 == 1 {
            45f64.to_radians()
        } else {
            -45f64.to_radians()
        };
        let p: [f64; 2] = pts[k];
        pts.push([p[0] + 0.0025 * a.cos(), p[1] + 0.0025 * a.sin()]);
    }
    let c = &mut case.geometry.cracks[0];
    c.points = pts;
    c.start = CrackEnd::Mouth;
    c.end = CrackEnd::Tip;
    c.cohesive = (0..20).map(|s| s > 0).collect();
    case.boundaries.clear();
    case.loads.clear();
    case.mesh.size_tip = 4e-4;
    case.mesh.size_crack = 6e-4;
    case.mesh.size_far = 5e-3;
    case.mesh.tip_radius = 8e-3;
    case.mesh.crack_radius = 1e-2;
    case
}

#[test]
fn twenty_segment_kinked_crack_meshes() {
    let case = kinked_case();
    tearpath::geometry::validate(&case, &case.geometry).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (log, msh) = mesh(&case, dir.path());
    assert_clean(&log);
    let (tri, lines, points) = element_counts(&msh);
    assert!(tri > 1000, "{tri} triangles");
    // 20 segments of 2.5 mm meshed at <= 0.6 mm: at least 5 edges each
    assert!(lines >= 20 * 5, "{lines} crack edges");
    assert_eq!(points, 2, "mouth and tip");
}

/// 100 x 100 mm plate with a circular and a square hole and four cracks: from the circle
/// (mouth on the hole), interior (two tips), from the square hole, and one cutting a corner
/// off (two mouths, as after growth to the boundary).
pub fn holes_case() -> Case {
    let mut case = kinked_case();
    case.geometry.outer = vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]];
    case.geometry.holes = vec![
        Hole::Circle {
            center: [0.05, 0.05],
            radius: 0.01,
        },
        Hole::Polygon {
            points: vec![[0.02, 0.02], [0.035, 0.02], [0.035, 0.03], [0.02, 0.03]],
        },
    ];
    let crack = |pts: &[[f64; 2]], start, end| Crack {
        points: pts.to_vec(),
        start,
        end,
        cohesive: vec![false; pts.len() - 1],
    };
    use CrackEnd::{Mouth, Tip};
    case.geometry.cracks = vec![
        crack(&[[0.06, 0.05], [0.07, 0.052], [0.08, 0.05]], Mouth, Tip),
        crack(&[[0.02, 0.08], [0.04, 0.085]], Tip, Tip),
        crack(&[[0.035, 0.025], [0.045, 0.015]], Mouth, Tip),
        crack(&[[0.07, 0.0], [0.085, 0.012], [0.1, 0.02]], Mouth, Mouth),
    ];
    case.boundaries
        .insert("ring".to_string(), BoundaryPiece::Hole(0));
    case.mesh.size_far = 8e-3;
    case
}

#[test]
fn holes_interior_cracks_and_two_mouths_mesh() {
    let case = holes_case();
    let dir = tempfile::tempdir().unwrap();
    let (log, msh) = mesh(&case, dir.path());
    assert_clean(&log);
    let (tri, lines, points) = element_counts(&msh);
    assert!(tri > 1000, "{tri} triangles");
    // crack curves at <= 0.6 mm: 20.4 + 20.6 + 14.1 + 34.2 mm; the ring at <= 8 mm: >= 8
    assert!(lines >= 150 + 8, "{lines} line elements");
    // 2 + 2 + 2 + 2 crack ends
    assert_eq!(points, 8);
}
