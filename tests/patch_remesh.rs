//! Patch remeshing (`mesh.remesh = "patch"`, issue 17 item 1, `src/mesh/patch/`).
//!
//! Reference: what a patch remesh promises, checked against the previous mesh itself, and
//! the full remesh's path.
//!
//! ```text
//!   iteration 0 (full)            iteration 1 (patch)
//!   +-------------------+         +-------------------+
//!   |  kept   kept      |         |  kept  +-----+    |   kept triangles: bit-identical
//!   |      o  tip       |   -->   |        | o-* |    |   seam: one kept, one patch
//!   |      |            |         |        +--|--+    |   triangle on every rim edge
//!   +------+------------+         +-----------+-------+   state: copied exactly
//! ```
//!
//! - the kept triangles and their nodes are bit-identical to the previous mesh's, the
//!   patch fills exactly the area it replaced, and the state of the kept nodes (a
//!   displacement field with per-node noise that no interpolation reproduces) is copied
//!   bit for bit, the cohesive history of the kept pairs too;
//! - the seam is conforming: every edge of the stitched mesh with one triangle is an edge
//!   of the previous mesh's boundary (no hanging node, no gap), every seam edge has one
//!   kept and one patch triangle, and the split mesh passes every mesh check;
//! - `mesh.geo` of a patch iteration, run by gmsh alone, gives the same triangles;
//! - on both paper cases (quasi-static cohesive: the beam's first 15 increments, the
//!   gelatin's whole tear) the patch path equals the full-remesh path within half a tip
//!   element (measured: 0.011 mm on the beam, h_tip 0.7 mm; 0.011 mm on the gelatin, h_tip
//!   0.09 mm), far inside the issue's 1% of the specimen size.

use crate::support;

use std::collections::{BTreeMap, BTreeSet, HashMap};

use support::cases;
use tearpath::case::{Case, Method, Remesh};
use tearpath::mesh::map::{map_cohesive_history_k, NodeMap};
use tearpath::mesh::msh::{read_msh, RawMesh};
use tearpath::mesh::patch::{self, copy::copy_kept, copy_map};
use tearpath::mesh::{gmsh, iteration};
use tearpath::propagate::{run, RunOptions};
use tearpath::studies::compare::{hausdorff, read_path_file};

type Tri = [(u64, u64); 3];

/// A triangle by its corners' coordinate bits, rotated to start at the smallest.
fn tri_key(raw: &RawMesh, t: usize) -> Tri {
    let k = raw.triangles[t].map(|v| {
        let p = raw.nodes[v as usize];
        (p[0].to_bits(), p[1].to_bits())
    });
    let i = (0..3).min_by_key(|&i| k[i]).unwrap();
    [k[i], k[(i + 1) % 3], k[(i + 2) % 3]]
}

/// Edges used once, by coordinate bits.
fn outline(raw: &RawMesh) -> BTreeSet<((u64, u64), (u64, u64))> {
    let mut count: BTreeMap<((u64, u64), (u64, u64)), usize> = BTreeMap::new();
    for t in 0..raw.triangles.len() {
        let k = tri_key(raw, t);
        for i in 0..3 {
            let (a, b) = (k[i], k[(i + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    count
        .into_iter()
        .filter(|(_, n)| *n == 1)
        .map(|(e, _)| e)
        .collect()
}

fn area(raw: &RawMesh, t: usize) -> f64 {
    let [a, b, c] = raw.triangles[t].map(|v| raw.nodes[v as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
}

/// The beam with patch remeshing; iteration 0 (full) and iteration 1 (patch) after one
/// straight segment of da at the tip.
#[test]
fn patch_remesh_keeps_the_outside_bit_identical_and_stitches_a_conforming_seam() {
    let mut case: Case = cases::load("beam_mixed_mode");
    case.mesh.remesh = Remesh::Patch;
    case.solver.method = Method::QuasiStaticCohesive;
    let out = tempfile::tempdir().unwrap();
    let (mut mesher, mut writer) = (gmsh::Mesher::new(), tearpath::output::Writer::new());
    let d0 = iteration::iteration_dir(out.path(), 0);
    let r0 = patch::mesh_iteration(
        &mut mesher,
        &mut writer,
        &case,
        &case.geometry,
        &d0,
        0,
        None,
        0.0,
    )
    .expect("iteration 0");
    assert_eq!(r0.record.remesh, Remesh::Full, "the first mesh is full");
    let mut geom = case.geometry.clone();
    let cr = &mut geom.cracks[0];
    let tip = *cr.points.last().unwrap();
    let da = case.propagation.increment_length;
    cr.points.push([tip[0] + 0.3 * da, tip[1] + 0.954 * da]);
    cr.cohesive.push(true);
    let d1 = iteration::iteration_dir(out.path(), 1);
    let r1 = patch::mesh_iteration(
        &mut mesher,
        &mut writer,
        &case,
        &geom,
        &d1,
        1,
        Some(&r0.raw),
        0.0,
    )
    .expect("iteration 1");
    writer.flush().unwrap();
    let rec = &r1.record;
    assert_eq!(rec.remesh, Remesh::Patch, "{:?}", rec.full_because);
    let (old, new) = (&r0.raw, &r1.raw);

    // (a) kept triangles bit-identical; the patch fills exactly the area it replaced
    let old_tris: BTreeSet<Tri> = (0..old.triangles.len()).map(|t| tri_key(old, t)).collect();
    let kept: Vec<bool> = (0..new.triangles.len())
        .map(|t| old_tris.contains(&tri_key(new, t)))
        .collect();
    let n_kept = kept.iter().filter(|k| **k).count();
    // gmsh may remake a kept triangle exactly (three rim nodes): identity finds those too
    assert!(
        n_kept >= rec.kept_triangles,
        "{n_kept} < {}",
        rec.kept_triangles
    );
    assert!(
        n_kept > old.triangles.len() / 2,
        "{n_kept} of {} kept",
        old.triangles.len()
    );
    let new_tris: BTreeSet<Tri> = (0..new.triangles.len()).map(|t| tri_key(new, t)).collect();
    let replaced: f64 = (0..old.triangles.len())
        .filter(|&t| !new_tris.contains(&tri_key(old, t)))
        .map(|t| area(old, t))
        .sum();
    let patched: f64 = (0..new.triangles.len())
        .filter(|&t| !kept[t])
        .map(|t| area(new, t))
        .sum();
    assert!(
        (replaced - patched).abs() <= 1e-12 * replaced,
        "replaced {replaced:e}, patched {patched:e} m^2"
    );

    // (b) conforming seam: the outline is the old one, every seam edge has one kept and
    // one patch triangle
    assert_eq!(outline(old), outline(new), "the stitched mesh's boundary");
    let mut by_edge: BTreeMap<((u64, u64), (u64, u64)), Vec<usize>> = BTreeMap::new();
    for t in 0..new.triangles.len() {
        let k = tri_key(new, t);
        for i in 0..3 {
            let (a, b) = (k[i], k[(i + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let mut seam = 0;
    for ts in by_edge.values() {
        assert!(ts.len() <= 2, "an edge in {} triangles", ts.len());
        if ts.iter().any(|&t| kept[t]) && ts.iter().any(|&t| !kept[t]) {
            assert_eq!(ts.len(), 2);
            seam += 1;
        }
    }
    assert!(seam > 10, "seam of {seam} edges");
    assert!(r1.meshed.stats.min_angle_deg > patch::MIN_ANGLE_DEG);

    // (a) the state: a field no interpolation reproduces, copied exactly on kept nodes
    let (m0, m1) = (&r0.meshed.mesh, &r1.meshed.mesh);
    let u0: Vec<f64> = m0
        .nodes
        .iter()
        .enumerate()
        .flat_map(|(i, p)| {
            let noise = ((i * 7919) % 101) as f64 * 1e-7;
            [
                (37.0 * p[0]).sin() * 1e-4 + noise,
                (53.0 * p[1]).cos() * 1e-4 - noise,
            ]
        })
        .collect();
    let mut u1 = NodeMap::new(m0, m1).unwrap().apply(&u0, 2).unwrap();
    let map = copy_map(m0, m1, r1.kept.as_ref().expect("the kept nodes"));
    let copied = copy_kept(&mut u1, &u0, 2, &map);
    let kept_pos: BTreeSet<(u64, u64)> = (0..new.triangles.len())
        .filter(|&t| kept[t])
        .flat_map(|t| tri_key(new, t))
        .collect();
    let patch_pos: BTreeSet<(u64, u64)> = (0..new.triangles.len())
        .filter(|&t| !kept[t])
        .flat_map(|t| tri_key(new, t))
        .collect();
    let mut outside = 0;
    for (v, p) in m1.nodes.iter().enumerate() {
        let k = (p[0].to_bits(), p[1].to_bits());
        if kept_pos.contains(&k) && !patch_pos.contains(&k) {
            outside += 1;
            let o = map[v].unwrap_or_else(|| panic!("kept node {v} at {p:?} not copied")) as usize;
            assert_eq!(m0.nodes[o], *p);
            assert_eq!(m0.crack_side[o], m1.crack_side[v]);
            assert_eq!([u1[2 * v], u1[2 * v + 1]], [u0[2 * o], u0[2 * o + 1]]);
        }
    }
    assert!(
        outside > 1000 && copied >= outside,
        "{outside} outside, {copied} copied"
    );
    // cohesive history of the kept pairs: copied exactly (same arc length)
    let h0: Vec<f64> = (0..m0.pairs.len())
        .map(|i| 1e-6 * (1.0 + i as f64 * 0.37))
        .collect();
    let h1 = map_cohesive_history_k(m0, &h0, 1, m1).unwrap();
    let by_s: HashMap<u64, f64> = m0
        .pairs
        .iter()
        .zip(&h0)
        .map(|(p, h)| (p.s_mid.to_bits(), *h))
        .collect();
    let mut same = 0;
    for (p, h) in m1.pairs.iter().zip(&h1) {
        if p.nodes.iter().all(|&n| map[n as usize].is_some()) {
            assert_eq!(
                by_s.get(&p.s_mid.to_bits()),
                Some(h),
                "pair at s {}",
                p.s_mid
            );
            same += 1;
        }
    }
    assert!(same > 0, "no kept pair");

    // mesh.geo alone reproduces the iteration's triangles
    gmsh::run_gmsh(&d1.join("mesh.geo"), 60.0).expect("gmsh on mesh.geo");
    let rep = read_msh(&d1.join(patch::REPRODUCED_MSH)).unwrap();
    let centroids = |raw: &RawMesh| {
        let mut c: Vec<[i64; 2]> = raw
            .triangles
            .iter()
            .map(|t| {
                let p = t.map(|v| raw.nodes[v as usize]);
                [0, 1].map(|k| ((p[0][k] + p[1][k] + p[2][k]) / 3.0 * 1e11).round() as i64)
            })
            .collect();
        c.sort_unstable();
        c
    };
    assert_eq!(centroids(&rep), centroids(new));
}

/// Run `name` quasi-statically with cohesive springs, full and patch remeshing; the paths
/// agree within half a tip element, and most meshes after the first were patches.
fn patch_path_equals_full(name: &str, max_increments: Option<usize>) {
    let mut case: Case = cases::load(name);
    case.solver.method = Method::QuasiStaticCohesive;
    if let Some(n) = max_increments {
        case.propagation.max_increments = n;
    }
    let out = tempfile::tempdir().unwrap();
    let mut paths = Vec::new();
    for remesh in [Remesh::Full, Remesh::Patch] {
        case.mesh.remesh = remesh;
        let dir = out.path().join(format!("{remesh:?}"));
        let s = run(&case, &dir, &RunOptions::default()).expect("the run");
        if remesh == Remesh::Patch {
            let patches = s
                .meshes
                .iter()
                .filter(|m| m.remesh == Remesh::Patch)
                .count();
            assert!(
                2 * patches >= s.meshes.len() - 1,
                "{name}: {patches} patches of {} meshes",
                s.meshes.len()
            );
        }
        paths.push(read_path_file(&dir.join("path.json")).unwrap());
    }
    let h = hausdorff(&paths[0][0], &paths[1][0]);
    assert!(
        h <= 0.5 * case.mesh.size_tip,
        "{name}: Hausdorff {h:.3e} m, tolerance {:.3e} m",
        0.5 * case.mesh.size_tip
    );
}

#[test]
fn beam_mixed_mode_patch_path_equals_the_full_remesh_path() {
    patch_path_equals_full("beam_mixed_mode", Some(15));
}

#[test]
fn gelatin_tension_patch_path_equals_the_full_remesh_path() {
    patch_path_equals_full("gelatin_tension", None);
}
