//! Hand-made meshes (no gmsh): a polar grid around the origin, N = 36 rays 10 degrees
//! apart, rings at r = 1..4. Cracks run along rays and through the centre, so a kink at
//! the centre can turn by any multiple of 10 degrees (up to 160 here: a 20 degree wedge).
//!
//! ```text
//!            ray 9 (90 deg)
//!              |
//!   ray 18 ----0---- ray 0      node 0 = centre, ring i node j at (i cos 10j, i sin 10j)
//!              |
//! ```
use super::*;
use crate::case::Crack;
use crate::geometry::cross_vec;
use crate::mesh::check::check;
use crate::mesh::msh::orient_ccw;

const N: usize = 36;
const RINGS: usize = 4;

fn id(ring: usize, j: usize) -> NodeId {
    if ring == 0 {
        0
    } else {
        (1 + (ring - 1) * N + j % N) as NodeId
    }
}

struct Built {
    raw: RawMesh,
    geometry: Geometry,
    /// crack node paths
    paths: Vec<Vec<NodeId>>,
}

/// Polar mesh with the cracks given as node paths (ring, ray) and their end kinds.
fn polar(cracks: &[(Vec<(usize, usize)>, CrackEnd, CrackEnd)]) -> Built {
    let mut raw = RawMesh::default();
    raw.nodes.push([0.0, 0.0]);
    for i in 1..=RINGS {
        for j in 0..N {
            let a = (10.0 * j as f64).to_radians();
            raw.nodes.push([i as f64 * a.cos(), i as f64 * a.sin()]);
        }
    }
    for j in 0..N {
        // all written clockwise: the reader's orientation step fixes them
        raw.triangles.push([id(0, 0), id(1, j + 1), id(1, j)]);
        for i in 1..RINGS {
            raw.triangles
                .push([id(i, j), id(i, j + 1), id(i + 1, j + 1)]);
            raw.triangles
                .push([id(i, j), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    assert_eq!(
        orient_ccw(&raw.nodes, &mut raw.triangles),
        N * (2 * RINGS - 1)
    );
    raw.tri_physical = vec![1; raw.triangles.len()];
    raw.physical_names.insert((2, 1), "body".into());
    raw.physical_names.insert((1, 50), "outer".into());
    raw.physical_names.insert((0, 60), "pin".into());
    for j in 0..N {
        raw.lines.push(([id(RINGS, j), id(RINGS, j + 1)], 50));
    }
    raw.points.push((id(RINGS, 18), 60));
    let mut geo_cracks = Vec::new();
    let mut paths = Vec::new();
    for (k, (path, start, end)) in cracks.iter().enumerate() {
        let nodes: Vec<NodeId> = path.iter().map(|&(r, j)| id(r, j)).collect();
        let tag = 10 + k as i32;
        raw.physical_names.insert((1, tag), format!("crack_{k}"));
        for w in nodes.windows(2) {
            raw.lines.push(([w[1], w[0]], tag)); // gmsh's orientation is arbitrary
        }
        for (kind, node, which) in [
            (*start, nodes[0], "start"),
            (*end, nodes[nodes.len() - 1], "end"),
        ] {
            let name = match kind {
                CrackEnd::Mouth => format!("mouth_{k}_{which}"),
                _ => format!("tip_{k}_{which}"),
            };
            let tag = 100 + raw.physical_names.len() as i32;
            raw.physical_names.insert((0, tag), name);
            raw.points.push((node, tag));
        }
        // polyline = first point, kinks, last point
        let p: Vec<Point> = nodes.iter().map(|&v| raw.nodes[v as usize]).collect();
        let mut pts = vec![p[0]];
        for i in 1..p.len() - 1 {
            let (a, b) = (sub(p[i], p[i - 1]), sub(p[i + 1], p[i]));
            if cross_vec(a, b).abs() > 1e-9 * (a[0].hypot(a[1]) * b[0].hypot(b[1])) {
                pts.push(p[i]);
            }
        }
        pts.push(p[p.len() - 1]);
        let segs = pts.len() - 1;
        geo_cracks.push(Crack {
            points: pts,
            start: *start,
            end: *end,
            cohesive: (0..segs).map(|s| s % 2 == 1).collect(),
        });
        paths.push(nodes);
    }
    let outer = (0..N).map(|j| raw.nodes[id(RINGS, j) as usize]).collect();
    Built {
        raw,
        geometry: Geometry {
            outer,
            holes: vec![],
            cracks: geo_cracks,
            arcs: vec![],
        },
        paths,
    }
}

fn unit(d: Point) -> Point {
    let l = d[0].hypot(d[1]);
    [d[0] / l, d[1] / l]
}

/// The side (+1 plus = left of the crack direction, -1 minus) of point c seen from the
/// crack node at x: at a vertex with incoming d_in and outgoing d_out, plus is the
/// sector swept counter-clockwise from d_out to -d_in; at an end, the half plane.
fn expected_side(crack: &Crack, x: Point, c: Point) -> i8 {
    let p = &crack.points;
    let (mut d_in, mut d_out) = (None, None);
    for j in 0..p.len() - 1 {
        let d = unit(sub(p[j + 1], p[j]));
        let on = dist_segment_t(p[j], p[j + 1], x) < 1e-9;
        if on && crate::case::dist(x, p[j]) > 1e-9 {
            d_in = Some(d);
        }
        if on && crate::case::dist(x, p[j + 1]) > 1e-9 {
            d_out = Some(d);
        }
    }
    let rel = sub(c, x);
    match (d_in, d_out) {
        (Some(i), Some(o)) => {
            let tau = std::f64::consts::TAU;
            let a0 = o[1].atan2(o[0]);
            let a1 = (-i[1]).atan2(-i[0]);
            let a = rel[1].atan2(rel[0]);
            if (a - a0).rem_euclid(tau) < (a1 - a0).rem_euclid(tau) {
                1
            } else {
                -1
            }
        }
        (Some(d), None) | (None, Some(d)) => {
            if cross_vec(d, rel) > 0.0 {
                1
            } else {
                -1
            }
        }
        (None, None) => panic!("{x:?} is not on the crack"),
    }
}

fn dist_segment_t(a: Point, b: Point, q: Point) -> f64 {
    crate::geometry::point_segment_distance(q, a, b)
}

/// All the assertions of the issue on a split hand-made mesh.
fn assert_split(b: &Built) -> Mesh {
    let mesh = split_cracks(&b.raw, &b.geometry).unwrap();
    let n_tips: usize = b
        .geometry
        .cracks
        .iter()
        .map(|c| {
            [c.start, c.end]
                .iter()
                .filter(|&&e| e != CrackEnd::Mouth)
                .count()
        })
        .sum();
    let crack_nodes: usize = b.paths.iter().map(|p| p.len()).sum();
    // node count: every crack node but the tips got one copy
    assert_eq!(mesh.n_nodes(), b.raw.nodes.len() + crack_nodes - n_tips);
    assert_eq!(mesh.tips.len(), n_tips);
    assert_eq!(mesh.triangles.len(), b.raw.triangles.len());
    let at = |p: Point| -> Vec<NodeId> {
        (0..mesh.n_nodes() as NodeId)
            .filter(|&v| crate::case::dist(mesh.nodes[v as usize], p) < 1e-12)
            .collect()
    };
    for (k, path) in b.paths.iter().enumerate() {
        let crack = &b.geometry.cracks[k];
        for (i, &v) in path.iter().enumerate() {
            let p = b.raw.nodes[v as usize];
            let copies = at(p);
            let is_tip = (i == 0 && crack.start != CrackEnd::Mouth)
                || (i == path.len() - 1 && crack.end != CrackEnd::Mouth);
            if is_tip {
                assert_eq!(copies.len(), 1, "tip {p:?} must not be split");
                assert_eq!(mesh.crack_side[copies[0] as usize], 2);
                assert!(mesh.tips.iter().any(|t| t.node == copies[0]));
                continue;
            }
            assert_eq!(copies.len(), 2, "crack node {p:?} must have one twin");
            let (a, c) = (copies[0] as usize, copies[1] as usize);
            assert!(mesh.twin[a] as usize == c || mesh.twin[c] as usize == a);
            let mut sides = [mesh.crack_side[a], mesh.crack_side[c]];
            sides.sort();
            assert_eq!(sides, [-1, 1]);
            // every triangle at this point uses the copy of its own side
            for t in mesh.triangles.iter() {
                for &w in t {
                    if copies.contains(&w) {
                        let want = expected_side(crack, p, centroid(&mesh.nodes, t));
                        assert_eq!(
                            mesh.crack_side[w as usize], want,
                            "triangle {t:?} at crack node {p:?} uses the other face's copy"
                        );
                    }
                }
            }
        }
    }
    // pairs: one per crack edge, coincident, along the tangent, normals consistent
    let n_edges: usize = b.paths.iter().map(|p| p.len() - 1).sum();
    assert_eq!(mesh.pairs.len(), n_edges);
    for p in &mesh.pairs {
        let [m0, m1, p0, p1] = p.nodes.map(|v| mesh.nodes[v as usize]);
        assert_eq!(m0, p0);
        assert_eq!(m1, p1);
        let crack = &b.geometry.cracks[p.crack];
        let seg = sub(crack.points[p.segment + 1], crack.points[p.segment]);
        let t = sub(m1, m0);
        assert!(cross_vec(seg, t).abs() < 1e-9 && seg[0] * t[0] + seg[1] * t[1] > 0.0);
        assert_eq!(p.cohesive, crack.cohesive[p.segment]);
        let n = [-t[1], t[0]];
        for (face, sign) in [
            ([p.nodes[0], p.nodes[1]], -1.0),
            ([p.nodes[2], p.nodes[3]], 1.0),
        ] {
            let tr: Vec<_> = mesh
                .triangles
                .iter()
                .filter(|t| t.contains(&face[0]) && t.contains(&face[1]))
                .collect();
            assert_eq!(tr.len(), 1);
            let c = sub(centroid(&mesh.nodes, tr[0]), m0);
            assert!(sign * (n[0] * c[0] + n[1] * c[1]) > 0.0);
        }
        // the pair at a tip shares the tip node
        for tip in mesh.tips.iter().filter(|t| t.crack == p.crack) {
            if m0 == tip.position {
                assert_eq!(p.nodes[0], p.nodes[2]);
            }
            if m1 == tip.position {
                assert_eq!(p.nodes[1], p.nodes[3]);
            }
        }
    }
    // the outer boundary group: CCW edges (body on the left), nodes include mouth copies
    let outer = mesh.group("outer").unwrap();
    assert_eq!(outer.edges.len(), N);
    for e in &outer.edges {
        let (a, c) = (mesh.nodes[e[0] as usize], mesh.nodes[e[1] as usize]);
        assert!(
            cross_vec(a, c) > 0.0,
            "outer edge {a:?}->{c:?} is not counter-clockwise"
        );
    }
    let stats = check(&mesh, &b.geometry, Some(1.0)).unwrap();
    assert_eq!(stats.split_nodes, crack_nodes - n_tips);
    assert!((stats.area_m2 - area_of_polygon(&b.geometry.outer)).abs() < 1e-9);
    mesh
}

fn area_of_polygon(p: &[Point]) -> f64 {
    (0..p.len())
        .map(|i| cross_vec(p[i], p[(i + 1) % p.len()]))
        .sum::<f64>()
        / 2.0
}

fn ray(j: usize, rings: std::ops::RangeInclusive<usize>) -> Vec<(usize, usize)> {
    rings.map(|r| (r, j)).collect()
}

fn through_centre(j_in: usize, j_out: usize, r_in: usize, r_out: usize) -> Vec<(usize, usize)> {
    let mut p: Vec<_> = (1..=r_in).rev().map(|r| (r, j_in)).collect();
    p.push((0, 0));
    p.extend((1..=r_out).map(|r| (r, j_out)));
    p
}

#[test]
fn straight_interior_crack_has_two_shared_tips() {
    let b = polar(&[(
        through_centre(18, 0, 2, 2),
        CrackEnd::Tip,
        CrackEnd::Arrested,
    )]);
    let m = assert_split(&b);
    assert!(crate::case::dist(m.tips[0].direction, [-1.0, 0.0]) < 1e-12);
    assert!(m.tips[0].grows && !m.tips[1].grows);
    assert!((m.tips[1].direction[0] - 1.0).abs() < 1e-12);
}

#[test]
fn kinked_interior_crack_up_to_160_degrees() {
    // incoming along +x to the centre, outgoing at angle phi: a turn of phi degrees
    for phi in [30, 90, 120, 150, 160] {
        let j = phi / 10;
        let b = polar(&[(through_centre(18, j, 3, 2), CrackEnd::Tip, CrackEnd::Tip)]);
        let m = assert_split(&b);
        // the kink sits between segment 0 and 1
        assert!(m.pairs.iter().any(|p| p.segment == 1));
        // and the same turn the other way (clockwise)
        let b = polar(&[(
            through_centre(18, 36 - j, 2, 3),
            CrackEnd::Tip,
            CrackEnd::Tip,
        )]);
        assert_split(&b);
    }
}

#[test]
fn edge_crack_mouth_on_the_boundary_is_split() {
    let b = polar(&[(vec![(4, 0), (3, 0), (2, 0)], CrackEnd::Mouth, CrackEnd::Tip)]);
    let m = assert_split(&b);
    let outer = m.group("outer").unwrap();
    // both copies of the mouth are on the outer piece, one edge each
    let mouth = [4.0, 0.0];
    let mouth_nodes: Vec<_> = outer
        .nodes
        .iter()
        .filter(|&&v| m.nodes[v as usize] == mouth)
        .collect();
    assert_eq!(mouth_nodes.len(), 2);
    for &&v in &mouth_nodes {
        assert_eq!(outer.edges.iter().filter(|e| e.contains(&v)).count(), 1);
    }
}

#[test]
fn kinked_edge_crack_160_degrees_and_point_piece() {
    // mouth at 90 deg, down to the centre (direction 270 deg), out at 70 deg: +160 turn
    let mut p: Vec<_> = (1..=4).rev().map(|r| (r, 9)).collect();
    p.push((0, 0));
    p.extend([(1, 7), (2, 7)]);
    let b = polar(&[(p, CrackEnd::Mouth, CrackEnd::Tip)]);
    let m = assert_split(&b);
    assert_eq!(m.group("pin").unwrap().nodes.len(), 1);
}

#[test]
fn several_cracks_at_once() {
    let b = polar(&[
        (ray(9, 1..=3), CrackEnd::Tip, CrackEnd::Tip),
        (
            vec![(4, 27), (3, 27), (2, 27)],
            CrackEnd::Mouth,
            CrackEnd::Tip,
        ),
        (ray(14, 1..=3), CrackEnd::Arrested, CrackEnd::Tip),
    ]);
    let m = assert_split(&b);
    assert_eq!(m.tips.len(), 5);
    // a one-edge interior crack cannot open: a clear error, not a silent closed crack
    let b = polar(&[(ray(14, 2..=3), CrackEnd::Tip, CrackEnd::Tip)]);
    let e = split_cracks(&b.raw, &b.geometry).unwrap_err().to_string();
    assert!(e.contains("at least 2 mesh edges"), "{e}");
}

#[test]
fn split_mouth_as_point_piece_holds_both_copies() {
    let mut b = polar(&[(vec![(4, 18), (3, 18)], CrackEnd::Mouth, CrackEnd::Tip)]);
    b.raw.points.push((id(4, 18), 60)); // "pin" is at ray 18 already; twice is harmless
    let m = split_cracks(&b.raw, &b.geometry).unwrap();
    assert_eq!(m.group("pin").unwrap().nodes.len(), 2);
}

#[test]
fn missing_groups_and_unsplit_mouth_are_reported() {
    let b = polar(&[(ray(9, 1..=3), CrackEnd::Tip, CrackEnd::Tip)]);
    let mut raw = b.raw.clone();
    raw.physical_names.retain(|_, n| n != "tip_0_end");
    let e = split_cracks(&raw, &b.geometry).unwrap_err().to_string();
    assert!(e.contains("tip_0_end"), "{e}");
    let mut raw = b.raw.clone();
    raw.physical_names.retain(|_, n| n != "crack_0");
    let e = split_cracks(&raw, &b.geometry).unwrap_err().to_string();
    assert!(e.contains("crack_0"), "{e}");
    // a "mouth" inside the body is never split: reported, not silently accepted
    let mut g = b.geometry.clone();
    g.cracks[0].start = CrackEnd::Mouth;
    let mut raw = b.raw.clone();
    for n in raw.physical_names.values_mut() {
        if n == "tip_0_start" {
            *n = "mouth_0_start".into();
        }
    }
    let e = split_cracks(&raw, &g).unwrap_err().to_string();
    assert!(
        e.contains("mouth of crack 0") && e.contains("not split"),
        "{e}"
    );
}

#[test]
fn check_rejects_holes_inverted_triangles_and_unclosed_faces() {
    let b = polar(&[(vec![(4, 0), (3, 0), (2, 0)], CrackEnd::Mouth, CrackEnd::Tip)]);
    let good = split_cracks(&b.raw, &b.geometry).unwrap();
    check(&good, &b.geometry, None).unwrap();
    // a missing triangle leaves free edges inside the body
    let mut m = good.clone();
    let k = m
        .triangles
        .iter()
        .position(|t| t.iter().all(|&v| m.crack_side[v as usize] == 0))
        .unwrap();
    m.triangles.remove(k);
    let e = check(&m, &b.geometry, None).unwrap_err().to_string();
    assert!(e.contains("used by one triangle only"), "{e}");
    // an inverted triangle is named with its coordinates
    let mut m = good.clone();
    m.triangles[3].swap(1, 2);
    let e = check(&m, &b.geometry, None).unwrap_err().to_string();
    assert!(
        e.contains("triangle 3 is inverted") && e.contains("at ("),
        "{e}"
    );
    // faces glued back together: the crack-face edges are no longer free
    let mut m = good.clone();
    let twin = m.twin.clone();
    for t in m.triangles.iter_mut() {
        *t = t.map(|v| twin[v as usize]);
    }
    let e = check(&m, &b.geometry, None).unwrap_err().to_string();
    assert!(e.contains("crack 0 pair"), "{e}");
    // swapped faces: the normal points the wrong way
    let mut m = good.clone();
    for p in m.pairs.iter_mut() {
        p.nodes = [p.nodes[2], p.nodes[3], p.nodes[0], p.nodes[1]];
    }
    let e = check(&m, &b.geometry, None).unwrap_err().to_string();
    assert!(e.contains("wrong side"), "{e}");
    // a hole the mesh does not have: the area does not add up
    let mut g = b.geometry.clone();
    g.holes.push(crate::case::Hole::Polygon {
        points: vec![[-0.5, 2.0], [0.5, 2.0], [0.0, 2.5]],
    });
    let e = check(&good, &g, None).unwrap_err().to_string();
    assert!(e.contains("not meshed"), "{e}");
    // a node index out of range is an error, not a panic
    let mut m = good;
    m.pairs[0].nodes[0] = 1_000_000;
    assert!(check(&m, &b.geometry, None).is_err());
}

#[test]
fn corrupted_meshes_give_errors_not_panics() {
    // deterministic LCG: rewire random triangle corners and lines, then split and check
    let b = polar(&[(through_centre(18, 16, 3, 2), CrackEnd::Tip, CrackEnd::Tip)]);
    let mut seed = 12345u64;
    let mut next = |m: usize| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) as usize) % m
    };
    let n = b.raw.nodes.len() as NodeId;
    let (mut ok, mut err) = (0, 0);
    for _ in 0..300 {
        let mut raw = b.raw.clone();
        for _ in 0..1 + next(3) {
            match next(4) {
                0 => {
                    let t = next(raw.triangles.len());
                    raw.triangles[t][next(3)] = next(n as usize + 2) as NodeId;
                }
                1 => {
                    let t = next(raw.triangles.len());
                    raw.triangles.remove(t);
                }
                2 => {
                    let l = next(raw.lines.len());
                    raw.lines[l].0[next(2)] = next(n as usize) as NodeId;
                }
                _ => {
                    let p = next(raw.points.len());
                    raw.points[p].0 = next(n as usize) as NodeId;
                }
            }
        }
        match split_cracks(&raw, &b.geometry).and_then(|m| check(&m, &b.geometry, None)) {
            Ok(_) => ok += 1,
            Err(Error::MeshCheck(_)) => err += 1,
            Err(e) => panic!("unexpected error kind: {e}"),
        }
    }
    assert!(err > 200, "{ok} passed, {err} rejected");
}

/// Split `b`, check it, and compare its pieces with the count from the geometry.
fn split_pieces(b: &Built) -> usize {
    let mesh = split_cracks(&b.raw, &b.geometry).unwrap();
    check(&mesh, &b.geometry, None).unwrap();
    let n = crate::mesh::pieces::count(&mesh);
    assert_eq!(
        n,
        crate::geometry::pieces(&b.geometry),
        "mesh and geometry disagree"
    );
    n
}

#[test]
fn pieces_after_splits_of_edge_and_through_cracks() {
    use CrackEnd::{Mouth, Tip};
    // an edge crack to the centre: one piece; the same crack on through the disc: two
    assert_eq!(
        split_pieces(&polar(&[(through_centre(18, 0, 4, 0), Mouth, Tip)])),
        1
    );
    assert_eq!(
        split_pieces(&polar(&[(through_centre(18, 0, 4, 4), Mouth, Mouth)])),
        2
    );
    // two cracks apart (the T junctions are in `t_junction_*` below)
    let b = polar(&[
        (through_centre(18, 0, 4, 4), Mouth, Mouth),
        (vec![(4, 9), (3, 9), (2, 9)], Mouth, Tip),
    ]);
    assert_eq!(split_pieces(&b), 2);
}

/// The T junction of issue 15 (merging): crack 1 runs from the outer ring down ray `j` and
/// ends on crack 0 at the centre, a node inside crack 0 (a vertex of its mesh edges).
///
/// ```text
///            (4, j)  crack 1 (mouth on the boundary ... mouth on crack 0)
///              \
///    ====0======o======0====   crack 0 along ray 18 -> ray 0 (t = +x, plus face above)
///             centre: 3 sectors: above-left, above-right, below
/// ```
///
/// Asserts: the centre has three coincident nodes, one on crack 0's minus face (the
/// triangles below) and two on its plus face, each used only by the triangles of one
/// sector (told apart by their centroid's polar angle against ray j); every other crack
/// node but the tips has one copy; one pair per crack edge; every mesh check passes; the
/// pieces of the split mesh are the geometry's count. Returns that count.
fn assert_t_junction(crack0: (Vec<(usize, usize)>, CrackEnd, CrackEnd), j: usize) -> usize {
    use CrackEnd::Mouth;
    let mut path1: Vec<_> = (1..=RINGS).rev().map(|r| (r, j)).collect();
    path1.push((0, 0));
    let b = polar(&[crack0, (path1, Mouth, Mouth)]);
    assert_eq!(crate::geometry::mouths(&b.geometry).last().map(|m| m.2), {
        Some(crate::geometry::Touch::Crack(0))
    });
    let mesh = split_cracks(&b.raw, &b.geometry).unwrap();
    let centre: Vec<NodeId> = (0..mesh.n_nodes() as NodeId)
        .filter(|&v| mesh.nodes[v as usize] == [0.0, 0.0])
        .collect();
    assert_eq!(centre.len(), 3, "the junction node must have 3 copies");
    let mut sides: Vec<i8> = centre
        .iter()
        .map(|&v| mesh.crack_side[v as usize])
        .collect();
    sides.sort();
    assert_eq!(sides, [-1, 1, 1]);
    // the sector of a triangle at the centre from its centroid's polar angle [deg]
    let ray_j = 10.0 * j as f64;
    let sector = |c: Point| {
        let a = c[1].atan2(c[0]).to_degrees();
        if a < 0.0 {
            0 // below crack 0
        } else if a < ray_j {
            1
        } else {
            2
        }
    };
    let mut copy_of_sector = [None; 3];
    for t in &mesh.triangles {
        if let Some(&v) = t.iter().find(|v| centre.contains(v)) {
            let s = sector(centroid(&mesh.nodes, t));
            let want = if s == 0 { -1 } else { 1 };
            assert_eq!(mesh.crack_side[v as usize], want, "triangle {t:?}");
            match copy_of_sector[s] {
                None => copy_of_sector[s] = Some(v),
                Some(w) => assert_eq!(w, v, "sector {s} uses two copies"),
            }
        }
    }
    let used: HashSet<_> = copy_of_sector.iter().flatten().collect();
    assert_eq!(used.len(), 3, "each sector its own copy");
    // node count: every crack node but the tips one copy, the junction two
    let n_tips = mesh.tips.len();
    let crack_nodes: usize = b.paths.iter().map(|p| p.len()).sum::<usize>() - 1; // centre twice
    assert_eq!(mesh.n_nodes(), b.raw.nodes.len() + crack_nodes - n_tips + 1);
    let n_edges: usize = b.paths.iter().map(|p| p.len() - 1).sum();
    assert_eq!(mesh.pairs.len(), n_edges);
    // crack 1's last pair: its faces are the two plus-face copies of crack 0
    let last = mesh
        .pairs
        .iter()
        .filter(|p| p.crack == 1)
        .max_by(|a, b| a.s_mid.total_cmp(&b.s_mid))
        .unwrap();
    assert!(centre.contains(&last.nodes[1]) && centre.contains(&last.nodes[3]));
    assert_ne!(last.nodes[1], last.nodes[3]);
    assert_eq!(mesh.crack_side[last.nodes[1] as usize], 1);
    assert_eq!(mesh.crack_side[last.nodes[3] as usize], 1);
    let stats = check(&mesh, &b.geometry, Some(1.0)).unwrap();
    assert!((stats.area_m2 - area_of_polygon(&b.geometry.outer)).abs() < 1e-9);
    split_pieces(&b)
}

#[test]
fn t_junction_on_an_interior_crack_leaves_one_piece() {
    use CrackEnd::Tip;
    // at right angles, and at 60 deg to crack 0
    assert_eq!(
        assert_t_junction((through_centre(18, 0, 2, 2), Tip, Tip), 9),
        1
    );
    assert_eq!(
        assert_t_junction((through_centre(18, 0, 2, 2), Tip, Tip), 6),
        1
    );
}

#[test]
fn t_junction_on_an_edge_crack_cuts_off_a_piece() {
    use CrackEnd::{Mouth, Tip};
    // crack 0 from the boundary at ray 18 to r = 2 on ray 0; crack 1 onto it: the sector
    // between ray 18 and ray j is cut off
    assert_eq!(
        assert_t_junction((through_centre(18, 0, 4, 2), Mouth, Tip), 9),
        2
    );
    assert_eq!(
        assert_t_junction((through_centre(18, 0, 4, 2), Mouth, Tip), 6),
        2
    );
    // crack 0 right across: three pieces
    assert_eq!(
        assert_t_junction((through_centre(18, 0, 4, 4), Mouth, Mouth), 9),
        3
    );
}
