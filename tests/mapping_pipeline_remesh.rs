//! Mapping across a real remesh of the gelatin case (issue 4, item 4): the mesh of the
//! initial crack (A) and the mesh after one straight increment (B), both made by the
//! meshing pipeline (gmsh + the crack split), so the face labels of the real split are
//! what the face-aware mapping relies on.
//!
//! Reference: barycentric interpolation reproduces a linear field; a field with a jump
//! across the old crack keeps it on the old faces and is continuous on the new segment
//! (it was continuous there in A); the strain energy of a static solution on A, mapped to
//! B, changes by less than 1 %.
//!
//! ```text
//!   (0,15mm) +--------+            A: crack (0,10)-(1,10) mm
//!            |        |            B: crack (0,10)-(1,10)-(1.2,10) mm (new segment)
//!   mouth    o==o-o   |               plus face above (left of the crack direction +x)
//!            |        |
//!        (0,0) +------+ (8mm,0)
//! ```

use crate::support;

use std::path::Path;

use support::cases;
use tearpath::case::Case;
use tearpath::fem::material::Lame;
use tearpath::mesh::iteration::mesh_iteration;
use tearpath::mesh::map::{map_nodal, NodeMap};
use tearpath::mesh::Mesh;
use tearpath::solve::linear::{linear_strain_energy, StaticProblem};

const X_TIP: f64 = 0.001;
const Y_CRACK: f64 = 0.01;

fn meshes(dir: &Path) -> (Case, Mesh, Mesh) {
    let case = cases::load("gelatin_tension");
    let a = mesh_iteration(&case, &case.geometry, &dir.join("iter_000"))
        .expect("mesh A")
        .mesh;
    let mut g = case.geometry.clone();
    g.cracks[0].points.push([X_TIP + 0.0002, Y_CRACK]);
    g.cracks[0].cohesive.push(true);
    let b = mesh_iteration(&case, &g, &dir.join("iter_001"))
        .expect("mesh B")
        .mesh;
    (case, a, b)
}

#[test]
fn remesh_after_one_increment_maps_linear_jump_and_energy() {
    let dir = tempfile::tempdir().expect("tmp");
    let (case, a, b) = meshes(dir.path());
    println!("A: {} nodes, B: {} nodes", a.nodes.len(), b.nodes.len());

    // Linear field: exact.
    let lin = |p: [f64; 2]| {
        [
            1e-3 + 0.2 * p[0] - 0.1 * p[1],
            -2e-3 + 0.05 * p[0] + 0.3 * p[1],
        ]
    };
    let va: Vec<f64> = a.nodes.iter().flat_map(|&p| lin(p)).collect();
    let map = NodeMap::new(&a, &b).expect("locate");
    let vb = map.apply(&va, 2).expect("map");
    for (v, &p) in b.nodes.iter().enumerate() {
        let e = lin(p);
        assert!(
            (vb[2 * v] - e[0]).abs() < 1e-12 && (vb[2 * v + 1] - e[1]).abs() < 1e-12,
            "node {v}"
        );
    }

    // Jump field: f = (X_TIP - x)^+ on the upper side of A (plus face and nodes above the
    // crack line), 0 below: continuous in A, jump X_TIP - x across the crack.
    let fa: Vec<f64> = (0..a.nodes.len())
        .map(|v| {
            let p = a.nodes[v];
            let upper = a.crack_side[v] == 1 || (a.crack_side[v] == 0 && p[1] > Y_CRACK);
            if upper {
                (X_TIP - p[0]).max(0.0)
            } else {
                0.0
            }
        })
        .collect();
    let fb = map.apply(&fa, 1).expect("map");
    let (mut old_faces, mut new_faces) = (0, 0);
    for v in 0..b.nodes.len() {
        if b.crack_side[v] != 1 {
            continue;
        }
        let m = b.twin[v] as usize;
        assert_eq!(
            b.crack_side[m], -1,
            "twin of plus node {v} is on the minus face"
        );
        let x = b.nodes[v][0];
        let jump = fb[v] - fb[m];
        if x <= X_TIP {
            assert!(
                (jump - (X_TIP - x)).abs() < 1e-12,
                "old face at x = {x}: jump {jump}"
            );
            old_faces += 1;
        } else {
            assert!(jump.abs() < 1e-12, "new segment at x = {x}: jump {jump}");
            new_faces += 1;
        }
    }
    assert!(
        old_faces >= 5 && new_faces >= 2,
        "{old_faces} old, {new_faces} new face nodes"
    );

    // Energy: linear static solution on A under the case's loads, mapped to B.
    let m = case.material;
    let (lambda, mu) = (m.lambda(), m.mu());
    // The case's own loads (StaticProblem::from_case) at t = 2 ms, early in the velocity
    // ramp; the solve is linear, so the relative energy change does not depend on the level.
    let t = 0.002;
    let solve = |mesh: &Mesh| {
        StaticProblem::from_case(mesh, &case, t)
            .expect("loads")
            .solve()
            .expect("solve")
    };
    let ua = solve(&a);
    let top = a.group("top").expect("top").nodes[0] as usize;
    let bottom = a.group("bottom").expect("bottom").nodes[0] as usize;
    let u_top = case
        .loads
        .iter()
        .find_map(|l| match l {
            tearpath::case::Load::Displacement {
                velocity,
                ramp_time,
                ..
            } => Some(velocity * tearpath::case::ramp_displacement(t, *ramp_time)),
            _ => None,
        })
        .expect("the gelatin case pulls its top");
    assert!(
        (ua[2 * top + 1] - u_top).abs() < 1e-15
            && ua[2 * bottom] == 0.0
            && ua[2 * bottom + 1] == 0.0
    );
    let wa = linear_strain_energy(&a, Lame { lambda, mu }, case.thickness, &ua);
    let ub = map_nodal(&a, &b, &ua, 2).expect("map u");
    let wb = linear_strain_energy(&b, Lame { lambda, mu }, case.thickness, &ub);
    let rel = (wb - wa) / wa;
    println!(
        "strain energy A {wa:.6e} J -> B {wb:.6e} J: change {:.4} %",
        100.0 * rel
    );
    assert!(rel.abs() < 0.01, "energy change {:.3} %", 100.0 * rel);
}
