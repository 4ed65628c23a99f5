//! State transfer between two different meshes of the same cracked body (issue 4, item 4).
//!
//! Reference: exactness properties of barycentric interpolation (a linear field is
//! reproduced exactly by linear triangles; interpolating at the nodes of the same mesh is
//! the identity), the crack-face jump of a field that is discontinuous across the crack,
//! and energy conservation: the strain energy of a static solution, mapped to another
//! mesh of the same body, changes by less than 1 %.
//!
//! ```text
//!   (-1,1) +-----------+      mesh A: 40 x 40 grid, jittered, random diagonals
//!          |           |      mesh B: 34 x 34 grid, other jitter and diagonals
//!   mouth  o=====o tip |      crack y = 0, -1 <= x <= 0, faces split
//!          |           |
//!  (-1,-1) +-----------+
//! ```

use crate::support;

use support::crack_meshes::square_edge_crack;
use tearpath::fem::material::Lame;
use tearpath::mesh::map::{map_cohesive_history, map_nodal, NodeMap};
use tearpath::mesh::Mesh;
use tearpath::solve::linear::{linear_strain_energy, StaticProblem};

fn meshes() -> (Mesh, Mesh) {
    (square_edge_crack(40, 0.2, 1), square_edge_crack(34, 0.2, 2))
}

#[test]
fn a_linear_field_maps_exactly_onto_a_different_mesh() {
    let (a, b) = meshes();
    let f = |p: [f64; 2]| {
        [
            0.3 + 2.0 * p[0] - 1.5 * p[1],
            -0.7 + 0.25 * p[0] + 4.0 * p[1],
        ]
    };
    let va: Vec<f64> = a.nodes.iter().flat_map(|&p| f(p)).collect();
    let vb = map_nodal(&a, &b, &va, 2).expect("map");
    for (v, &p) in b.nodes.iter().enumerate() {
        let e = f(p);
        assert!(
            (vb[2 * v] - e[0]).abs() < 1e-12 && (vb[2 * v + 1] - e[1]).abs() < 1e-12,
            "node {v} at {p:?}"
        );
    }
}

#[test]
fn mapping_onto_the_same_mesh_is_the_identity() {
    let (a, _) = meshes();
    let va: Vec<f64> = (0..a.nodes.len())
        .map(|i| ((i * 7919) % 1000) as f64 * 1e-3)
        .collect();
    let m = NodeMap::new(&a, &a).expect("locate");
    assert_eq!(m.clamped, 0);
    let vb = m.apply(&va, 1).expect("map");
    for i in 0..va.len() {
        assert!(
            (vb[i] - va[i]).abs() < 1e-12,
            "node {i}: {} vs {}",
            vb[i],
            va[i]
        );
    }
}

#[test]
fn a_field_with_a_jump_across_the_crack_keeps_its_jump() {
    // f = x + w(x) on the plus (upper) side, f = x on the minus side, w = -x for x < 0 and
    // 0 ahead of the tip: continuous in the body, jump [[f]] = -x across the crack faces.
    let (a, b) = meshes();
    let upper =
        |m: &Mesh, v: usize| m.crack_side[v] == 1 || (m.crack_side[v] == 0 && m.nodes[v][1] > 0.0);
    let va: Vec<f64> = (0..a.nodes.len())
        .map(|v| {
            let x = a.nodes[v][0];
            x + if upper(&a, v) { (-x).max(0.0) } else { 0.0 }
        })
        .collect();
    let vb = map_nodal(&a, &b, &va, 1).expect("map");
    let mut checked = 0;
    for v in 0..b.nodes.len() {
        if b.crack_side[v] == 1 {
            let m = b.twin[v] as usize;
            let x = b.nodes[v][0];
            assert!(
                (vb[v] - vb[m] - (-x)).abs() < 1e-12,
                "jump at x = {x}: {} - {}",
                vb[v],
                vb[m]
            );
            assert!((vb[m] - x).abs() < 1e-12);
            checked += 1;
        }
    }
    assert_eq!(checked, 17);
}

#[test]
fn strain_energy_of_a_loaded_cracked_body_survives_remeshing() {
    // Mode I: bottom edge held (u_y = 0, u_x = 0 at one corner), top edge pulled up by
    // 1e-3 m; E = 14.2 GPa, nu = 0.35, thickness 1 m. Solve on A, map u to B, compare the
    // strain energies; and the other way round.
    let (a, b) = meshes();
    let (e, nu) = (14.2e9, 0.35);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    for (from, to, label) in [(&a, &b, "A -> B"), (&b, &a, "B -> A")] {
        let mut prob = StaticProblem::new(from, Lame { lambda, mu }, 1.0);
        for (v, p) in from.nodes.iter().enumerate() {
            if (p[1] + 1.0).abs() < 1e-12 {
                prob.fix(v, 1, 0.0);
                if (p[0] + 1.0).abs() < 1e-12 {
                    prob.fix(v, 0, 0.0);
                }
            }
            if (p[1] - 1.0).abs() < 1e-12 {
                prob.fix(v, 1, 1e-3);
            }
        }
        let u = prob.solve().expect("solve");
        let w_from = linear_strain_energy(from, Lame { lambda, mu }, 1.0, &u);
        let u_to = map_nodal(from, to, &u, 2).expect("map");
        let w_to = linear_strain_energy(to, Lame { lambda, mu }, 1.0, &u_to);
        let rel = (w_to - w_from) / w_from;
        println!(
            "{label}: strain energy {w_from:.6e} J -> {w_to:.6e} J, change {:.3} %",
            100.0 * rel
        );
        assert!(
            rel.abs() < 0.01,
            "{label}: energy change {:.3} %",
            100.0 * rel
        );
    }
}

#[test]
fn cohesive_history_maps_by_arc_length_and_new_pairs_start_undamaged() {
    // Old: the crack of A (20 pairs of 0.05 m), history h(s) = s (linear, so interpolation
    // is exact between midpoints). New: the crack of B (17 pairs of 1/17 m).
    let (a, b) = meshes();
    let hist: Vec<f64> = a.pairs.iter().map(|p| p.s_mid).collect();
    let hb = map_cohesive_history(&a, &hist, &b).expect("map");
    let (s_first, s_last) = (a.pairs[0].s_mid, a.pairs[a.pairs.len() - 1].s_mid);
    for (p, &h) in b.pairs.iter().zip(&hb) {
        let expect = p.s_mid.clamp(s_first, s_last);
        assert!(
            (h - expect).abs() < 1e-12,
            "s = {}: {h} vs {expect}",
            p.s_mid
        );
    }
    // A longer new crack: pairs beyond the old crack get 0.
    let mut longer = b.clone();
    let extra = tearpath::mesh::CrackPair {
        s_mid: 1.2,
        ..b.pairs[0]
    };
    longer.pairs.push(extra);
    let hl = map_cohesive_history(&a, &hist, &longer).expect("map");
    assert_eq!(*hl.last().expect("one"), 0.0);
}

#[test]
fn a_node_far_outside_the_old_mesh_is_an_error_naming_it() {
    let (a, mut b) = meshes();
    let last = b.nodes.len() - 1;
    b.nodes[last] = [1.5, 0.2];
    let err = map_nodal(&a, &b, &vec![0.0; a.nodes.len()], 1).expect_err("outside");
    let msg = err.to_string();
    assert!(
        msg.contains(&format!("new node {last}")) && msg.contains("outside the old mesh"),
        "{msg}"
    );
}

#[test]
fn mapping_a_large_mesh_is_fast_enough_to_report() {
    // 100k-node meshes; prints the wall time (no timing assertion), checks a linear field.
    let a = square_edge_crack(316, 0.2, 5);
    let b = square_edge_crack(300, 0.2, 6);
    let va: Vec<f64> = a.nodes.iter().map(|p| 1.0 + p[0] - 2.0 * p[1]).collect();
    let t0 = std::time::Instant::now();
    let vb = map_nodal(&a, &b, &va, 1).expect("map");
    println!(
        "mapped {} -> {} nodes in {:.3} s",
        a.nodes.len(),
        b.nodes.len(),
        t0.elapsed().as_secs_f64()
    );
    for (v, p) in b.nodes.iter().enumerate() {
        assert!((vb[v] - (1.0 + p[0] - 2.0 * p[1])).abs() < 1e-11);
    }
}

#[test]
fn a_node_just_outside_the_old_mesh_takes_the_nearest_boundary_value() {
    // A boundary node of B moved outwards by 1e-11 m (rounding of a boundary point): it
    // takes the value at the nearest point of the old mesh, exact for a linear field.
    let (a, mut b) = meshes();
    let v = b
        .nodes
        .iter()
        .position(|p| (p[0] - 1.0).abs() < 1e-12 && p[1].abs() < 0.5)
        .expect("right-edge node");
    let p0 = b.nodes[v];
    b.nodes[v][0] += 1e-11;
    let va: Vec<f64> = a.nodes.iter().map(|p| 2.0 * p[0] + 3.0 * p[1]).collect();
    let m = NodeMap::new(&a, &b).expect("locate");
    assert_eq!(m.clamped, 1);
    assert!((m.max_clamp_distance - 1e-11).abs() < 1e-13);
    let vb = m.apply(&va, 1).expect("map");
    assert!((vb[v] - (2.0 * p0[0] + 3.0 * p0[1])).abs() < 1e-10);
}

#[test]
fn the_recovered_field_is_side_aware_on_the_crack_faces() {
    // Element value 1 in triangles on the plus side of the crack line region (centroid
    // y > 0), 0 below; at a crack-face point the plus hint sees the upper average, the
    // minus hint the lower one.
    let (a, _) = meshes();
    let elem: Vec<[f64; 4]> = (0..a.triangles.len())
        .map(|t| {
            let y: f64 = a.triangles[t]
                .iter()
                .map(|&v| a.nodes[v as usize][1])
                .sum::<f64>()
                / 3.0;
            if y > 0.0 {
                [1.0; 4]
            } else {
                [0.0; 4]
            }
        })
        .collect();
    let f = tearpath::tip::recovery::RecoveredField::new(&a, &elem);
    let p = [-0.5125, 0.0];
    let up = f.eval(p, 1).expect("inside")[0];
    let down = f.eval(p, -1).expect("inside")[0];
    assert!(
        (up - 1.0).abs() < 1e-12 && down.abs() < 1e-12,
        "up {up}, down {down}"
    );
}
