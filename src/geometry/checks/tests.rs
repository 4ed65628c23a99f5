use std::collections::BTreeMap;

use super::*;
use crate::geometry::testing::{check, crack, msg, SQUARE};

#[test]
fn edge_crack_and_interior_crack_pass() {
    let edge = crack(
        &[[0.0, 0.5], [0.3, 0.5], [0.4, 0.6]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let interior = crack(&[[0.6, 0.2], [0.8, 0.3]], CrackEnd::Tip, CrackEnd::Arrested);
    check(&[edge, interior], &[]).unwrap();
}

#[test]
fn crack_cut_through_with_two_mouths_passes() {
    let c = crack(
        &[[0.0, 0.5], [0.5, 0.55], [1.0, 0.5]],
        CrackEnd::Mouth,
        CrackEnd::Mouth,
    );
    check(&[c], &[]).unwrap();
}

#[test]
fn mouth_on_a_hole_passes_and_mouth_off_boundary_fails() {
    let hole = Hole::Circle {
        center: [0.5, 0.5],
        radius: 0.1,
    };
    let c = crack(&[[0.6, 0.5], [0.8, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    check(&[c], std::slice::from_ref(&hole)).unwrap();
    let c = crack(&[[0.2, 0.5], [0.3, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 start is a mouth") && m.contains("(0.2, 0.5)"),
        "{m}"
    );
}

#[test]
fn self_crossing_crack_names_both_segments() {
    let c = crack(
        &[[0.0, 0.5], [0.5, 0.5], [0.5, 0.7], [0.4, 0.7], [0.4, 0.3]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains(
            "crack 0 segment 3 ((0.4, 0.7)-(0.4, 0.3)) crosses or touches crack 0 segment 0"
        ),
        "{m}"
    );
}

#[test]
fn folded_segment_is_reported() {
    let c = crack(
        &[[0.0, 0.5], [0.5, 0.5], [0.3, 0.5]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 segment 1") && m.contains("folds back onto crack 0 segment 0"),
        "{m}"
    );
}

#[test]
fn tiny_segment_is_reported_with_its_length() {
    let c = crack(
        &[[0.0, 0.5], [0.3, 0.5], [0.3 + 1e-9, 0.5], [0.4, 0.5]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 segment 1") && m.contains("is tiny"),
        "{m}"
    );
}

#[test]
fn tip_near_boundary_and_near_own_crack() {
    // tip 0.005 from the top edge (size_tip 0.01)
    let c = crack(&[[0.0, 0.5], [0.5, 0.995]], CrackEnd::Mouth, CrackEnd::Tip);
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 end (tip)") && m.contains("outer edge 2"),
        "{m}"
    );
    // tip hooks back to 0.004 from its own segment 0
    let c = crack(
        &[
            [0.0, 0.5],
            [0.5, 0.5],
            [0.5, 0.52],
            [0.45, 0.52],
            [0.45, 0.504],
        ],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 end (tip)") && m.contains("from crack 0 segment 0"),
        "{m}"
    );
}

#[test]
fn increment_of_exactly_one_tip_size_passes_despite_round_off() {
    // size_tip 0.01 (see `check`); 0.001 + 0.01 is not exactly 0.011 in binary, and the
    // tip ends 0.0099999... from segment 0: that is not "closer than size_tip".
    let x = 0.001 + 0.01;
    let c = crack(
        &[[0.0, 0.5], [0.001, 0.5], [x, 0.5 + 1e-15]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    check(&[c], &[]).unwrap();
}

#[test]
fn crack_outside_or_through_boundary_or_hole() {
    let c = crack(&[[0.0, 0.5], [1.2, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let m = msg(check(&[c], &[]));
    assert!(
        m.contains("crack 0 point 1 (1.2, 0.5) end (tip) is outside the body"),
        "{m}"
    );
    assert!(
        m.contains("crack 0 segment 0") && m.contains("outer edge 1"),
        "{m}"
    );
    let hole = Hole::Polygon {
        points: vec![[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]],
    };
    let c = crack(&[[0.0, 0.5], [0.8, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let m = msg(check(&[c], &[hole]));
    assert!(
        m.contains("crack 0 segment 0 ((0, 0.5)-(0.8, 0.5)) crosses or touches hole 0 edge 1"),
        "{m}"
    );
}

#[test]
fn two_cracks_crossing() {
    let a = crack(&[[0.0, 0.5], [0.6, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let b = crack(&[[0.3, 0.2], [0.3, 0.8]], CrackEnd::Tip, CrackEnd::Tip);
    let m = msg(check(&[a, b], &[]));
    assert!(
        m.contains(
            "crack 1 segment 0 ((0.3, 0.2)-(0.3, 0.8)) crosses or touches crack 0 segment 0"
        ),
        "{m}"
    );
}

#[test]
fn bad_holes_and_polygon() {
    let c = crack(&[[0.0, 0.5], [0.2, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let h1 = Hole::Circle {
        center: [0.9, 0.5],
        radius: 0.2,
    };
    let m = msg(check(std::slice::from_ref(&c), &[h1]));
    assert!(m.contains("hole 0") && m.contains("outer edge 1"), "{m}");
    let h1 = Hole::Circle {
        center: [0.5, 0.5],
        radius: 0.1,
    };
    let h2 = Hole::Polygon {
        points: vec![[0.55, 0.45], [0.7, 0.45], [0.7, 0.55]],
    };
    let m = msg(check(std::slice::from_ref(&c), &[h1, h2]));
    assert!(m.contains("hole 1 overlaps or touches hole 0"), "{m}");
    let bowtie = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    let m = msg(validate_parts(&bowtie, &[], &[], &BTreeMap::new(), 0.01));
    assert!(m.contains("outer polygon is not simple: edge 0"), "{m}");
}

#[test]
fn boundary_pieces_reserved_names_and_off_edge_points() {
    let c = crack(&[[0.0, 0.5], [0.2, 0.5]], CrackEnd::Mouth, CrackEnd::Tip);
    let mut b = BTreeMap::new();
    b.insert("tip_load".to_string(), BoundaryPiece::Point([0.5, 1.0]));
    b.insert("support".to_string(), BoundaryPiece::Point([0.5, 0.01]));
    b.insert(
        "strip".to_string(),
        BoundaryPiece::EdgePart {
            edge: 2,
            from: [0.8, 1.0],
            to: [0.2, 0.9],
        },
    );
    let m = msg(validate_parts(&SQUARE, &[], &[c], &b, 0.01));
    assert!(m.contains("`tip_load`: the name is reserved"), "{m}");
    assert!(
        m.contains("`support`: point (0.5, 0.01) is not on the outer boundary"),
        "{m}"
    );
    assert!(
        m.contains("`strip`: `to` point (0.2, 0.9) is not on outer edge 2"),
        "{m}"
    );
}

#[test]
fn loop_points_too_close_but_not_merged() {
    let c = crack(&[[0.5, 0.0], [0.5, 0.2]], CrackEnd::Mouth, CrackEnd::Tip);
    let mut b = BTreeMap::new();
    b.insert("p".to_string(), BoundaryPiece::Point([0.5 + 1e-6, 0.0]));
    let m = msg(validate_parts(
        &SQUARE,
        &[],
        std::slice::from_ref(&c),
        &b,
        0.01,
    ));
    assert!(
        m.contains("on outer edge 0") && m.contains("point piece `p`"),
        "{m}"
    );
    // coincident within on_boundary: merged, fine
    b.insert("p".to_string(), BoundaryPiece::Point([0.5, 0.0]));
    validate_parts(&SQUARE, &[], &[c], &b, 0.01).unwrap();
}

#[test]
fn t_junction_passes_only_at_an_interior_point_of_the_other_crack() {
    // crack 1 from the bottom edge ends on crack 0 at its interior point (0.5, 0.5)
    let across = crack(
        &[[0.2, 0.5], [0.5, 0.5], [0.8, 0.5]],
        CrackEnd::Tip,
        CrackEnd::Tip,
    );
    let onto = crack(&[[0.5, 0.0], [0.5, 0.5]], CrackEnd::Mouth, CrackEnd::Mouth);
    check(&[across.clone(), onto.clone()], &[]).unwrap();
    // a shallow T, 20 deg between the cracks, from an interior tip: passes too
    let a = 20f64.to_radians();
    let shallow = crack(
        &[[0.5 - 0.3 * a.cos(), 0.5 - 0.3 * a.sin()], [0.5, 0.5]],
        CrackEnd::Tip,
        CrackEnd::Mouth,
    );
    check(&[across.clone(), shallow], &[]).unwrap();
    // a crack that runs on through the point is not a T junction
    let through = crack(
        &[[0.5, 0.0], [0.5, 0.5], [0.5, 0.7]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let m = msg(check(&[across.clone(), through], &[]));
    assert!(m.contains("crosses or touches crack 0"), "{m}");
    // on crack 0 but not at one of its points: refused, naming the segment
    let straight = crack(&[[0.2, 0.5], [0.8, 0.5]], CrackEnd::Tip, CrackEnd::Tip);
    let m = msg(check(&[straight, onto], &[]));
    assert!(
        m.contains("crack 1 end is a mouth at (0.5, 0.5) on crack 0 segment 0"),
        "{m}"
    );
    // nowhere near a crack or the boundary: the old message, naming the crack option
    let short = crack(&[[0.5, 0.0], [0.5, 0.3]], CrackEnd::Mouth, CrackEnd::Mouth);
    let m = msg(check(&[across, short], &[]));
    assert!(m.contains("interior point of another crack"), "{m}");
}
