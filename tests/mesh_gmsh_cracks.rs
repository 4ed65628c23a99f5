//! Real gmsh 4.8.4 meshes of cracked bodies, read, split and checked.
//!
//! Reference: the physical-name contract of the .geo writer (`crack_<i>`, `tip_<i>_start|end`,
//! `mouth_<i>_start|end`, named boundary pieces) and the gmsh lab notes
//! (`docs/gmsh.md`: mouth as a vertex of the outer loop, Distance +
//! Threshold size fields, `NumPointsPerCurve` about 2 L / h + 2). The .geo files are written
//! here by hand (a small writer below), independent of the crate's own .geo writer.
//!
//! ```text
//!   edge crack in a block        20-segment kinked edge crack       interior + edge crack
//!   +-----------+                +----------------------+           +-----------------+
//!   |           |                |                      |           |    tip___/\__tip |
//!   |====> tip  |   mouth  ====> /\/\/\/\__/\/\_> tip   |           |                 |
//!   |           |                |                      |           |        ^ tip    |
//!   +-----------+                +----------------------+           +--------|--------+
//!                                                                            mouth
//! ```
//!
//! What is asserted, each against the geometry rather than against earlier output:
//! face pairs coincide in the reference configuration; the normal n = (-t_y, t_x) of every
//! pair points from its minus-face triangle to its plus-face triangle; each tip is one
//! node shared by both faces; every non-tip crack node got exactly one twin; the free-edge
//! check of `mesh::check` holds; the mesh area equals the polygon area; the mean edge length
//! at each tip is within 30% of the size asked (issue 2).

use std::process::Command;

use tearpath::case::{Crack, CrackEnd, Geometry, Hole, Point};
use tearpath::mesh::check::check;
use tearpath::mesh::msh::{read_msh, write_msh};
use tearpath::mesh::split::split_cracks;
use tearpath::mesh::{Mesh, NodeId};
use tearpath::output::write_mesh_vtu;

/// Sizes asked of gmsh \[m\].
struct Sizes {
    tip: f64,
    crack: f64,
    far: f64,
}

/// Write a .geo for `outer` (CCW) with circular `holes` (centre, radius) and `cracks`; every
/// outer edge i is the physical curve `edge_<i>` (split at mouths, the pieces keep the
/// name), hole k is `hole_<k>`, corner 0 is the point `corner`.
fn geo(outer: &[Point], holes: &[(Point, f64)], cracks: &[Crack], s: &Sizes) -> String {
    let mut g = String::from(
        "Geometry.AutoCoherence = 0;\nGeneral.NumThreads = 1;\nMesh.Algorithm = 6;\n\
         Mesh.MshFileVersion = 2.2;\nMesh.SaveAll = 0;\nMesh.MeshSizeExtendFromBoundary = 0;\n\
         Mesh.MeshSizeFromPoints = 0;\nMesh.MeshSizeFromCurvature = 0;\n",
    );
    let mut pid = 0;
    let mut point = |g: &mut String, p: Point| {
        pid += 1;
        g.push_str(&format!("Point({pid}) = {{{:e}, {:e}, 0}};\n", p[0], p[1]));
        pid
    };
    // mouths, inserted into the outer loop
    let on_edge = |q: Point| -> Option<(usize, f64)> {
        (0..outer.len()).find_map(|i| {
            let (a, b) = (outer[i], outer[(i + 1) % outer.len()]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let u = ((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2;
            let cr = (q[0] - a[0]) * d[1] - (q[1] - a[1]) * d[0];
            (cr.abs() < 1e-12 * l2 && u > 0.0 && u < 1.0).then_some((i, u))
        })
    };
    let mut mouth_id: Vec<[Option<usize>; 2]> = vec![[None; 2]; cracks.len()];
    let mut loop_pts: Vec<(usize, f64, usize)> = Vec::new(); // (edge, u, point id)
    for (i, p) in outer.iter().enumerate() {
        let id = point(&mut g, *p);
        loop_pts.push((i, 0.0, id));
    }
    for (k, c) in cracks.iter().enumerate() {
        for (e, end) in [(c.start, 0), (c.end, 1)] {
            if e == CrackEnd::Mouth {
                let q = c.points[if end == 0 { 0 } else { c.points.len() - 1 }];
                let (edge, u) = on_edge(q).expect("mouth on the outer boundary");
                let id = point(&mut g, q);
                loop_pts.push((edge, u, id));
                mouth_id[k][end] = Some(id);
            }
        }
    }
    loop_pts.sort_by(|a, b| (a.0, a.1).partial_cmp(&(b.0, b.1)).unwrap());
    let mut lid = 0;
    let mut edge_lines: Vec<Vec<usize>> = vec![Vec::new(); outer.len()];
    for k in 0..loop_pts.len() {
        let (a, b) = (loop_pts[k], loop_pts[(k + 1) % loop_pts.len()]);
        lid += 1;
        g.push_str(&format!("Line({lid}) = {{{}, {}}};\n", a.2, b.2));
        edge_lines[a.0].push(lid);
    }
    let all: Vec<String> = (1..=lid).map(|l| l.to_string()).collect();
    g.push_str(&format!("Curve Loop(1) = {{{}}};\n", all.join(", ")));
    // circular holes: four arcs each, physical curve `hole_<k>`
    let mut loops = vec!["1".to_string()];
    let mut hole_physical = String::new();
    for (k, (c, r)) in holes.iter().enumerate() {
        let centre = point(&mut g, *c);
        let q: Vec<usize> = (0..4)
            .map(|j| {
                let a = std::f64::consts::FRAC_PI_2 * j as f64;
                point(&mut g, [c[0] + r * a.cos(), c[1] + r * a.sin()])
            })
            .collect();
        let mut arcs = Vec::new();
        for j in 0..4 {
            lid += 1;
            g.push_str(&format!(
                "Circle({lid}) = {{{}, {centre}, {}}};\n",
                q[j],
                q[(j + 1) % 4]
            ));
            arcs.push(lid.to_string());
        }
        let loop_id = k + 2;
        g.push_str(&format!(
            "Curve Loop({loop_id}) = {{{}}};\n",
            arcs.join(", ")
        ));
        loops.push(loop_id.to_string());
        hole_physical.push_str(&format!(
            "Physical Curve(\"hole_{k}\") = {{{}}};\n",
            arcs.join(", ")
        ));
    }
    g.push_str(&format!("Plane Surface(1) = {{{}}};\n", loops.join(", ")));
    // cracks
    let mut tip_ids = Vec::new();
    let mut crack_lines_all = Vec::new();
    let mut physical = String::from("Physical Surface(\"body\") = {1};\n");
    physical.push_str(&hole_physical);
    let mut n_points_per_curve = 20usize;
    for (k, c) in cracks.iter().enumerate() {
        let n = c.points.len();
        let mut ids = Vec::new();
        for (j, p) in c.points.iter().enumerate() {
            let m = match j {
                0 => mouth_id[k][0],
                _ if j == n - 1 => mouth_id[k][1],
                _ => None,
            };
            ids.push(m.unwrap_or_else(|| point(&mut g, *p)));
        }
        let mut lines = Vec::new();
        for w in ids.windows(2) {
            lid += 1;
            g.push_str(&format!("Line({lid}) = {{{}, {}}};\n", w[0], w[1]));
            lines.push(lid.to_string());
        }
        for w in c.points.windows(2) {
            let l = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            n_points_per_curve = n_points_per_curve.max((2.0 * l / s.crack) as usize + 2);
        }
        g.push_str(&format!("Line{{{}}} In Surface{{1}};\n", lines.join(", ")));
        physical.push_str(&format!(
            "Physical Curve(\"crack_{k}\") = {{{}}};\n",
            lines.join(", ")
        ));
        crack_lines_all.extend(lines);
        for (e, which, id) in [(c.start, "start", ids[0]), (c.end, "end", ids[n - 1])] {
            let name = if e == CrackEnd::Mouth { "mouth" } else { "tip" };
            physical.push_str(&format!(
                "Physical Point(\"{name}_{k}_{which}\") = {{{id}}};\n"
            ));
            if e != CrackEnd::Mouth {
                tip_ids.push(id.to_string());
            }
        }
    }
    for (i, ls) in edge_lines.iter().enumerate() {
        let ls: Vec<String> = ls.iter().map(|l| l.to_string()).collect();
        physical.push_str(&format!(
            "Physical Curve(\"edge_{i}\") = {{{}}};\n",
            ls.join(", ")
        ));
    }
    physical.push_str("Physical Point(\"corner\") = {1};\n");
    g.push_str(&physical);
    let tip_radius = 20.0 * s.tip;
    g.push_str(&format!(
        "Field[1] = Distance;\nField[1].PointsList = {{{}}};\n\
         Field[2] = Threshold;\nField[2].InField = 1;\nField[2].SizeMin = {:e};\n\
         Field[2].SizeMax = {:e};\nField[2].DistMin = {:e};\nField[2].DistMax = {:e};\n\
         Field[3] = Distance;\nField[3].CurvesList = {{{}}};\nField[3].NumPointsPerCurve = {};\n\
         Field[4] = Threshold;\nField[4].InField = 3;\nField[4].SizeMin = {:e};\n\
         Field[4].SizeMax = {:e};\nField[4].DistMin = 0;\nField[4].DistMax = {:e};\n\
         Field[5] = Min;\nField[5].FieldsList = {{2, 4}};\nBackground Field = 5;\n",
        tip_ids.join(", "),
        s.tip,
        s.far,
        2.0 * s.tip,
        tip_radius,
        crack_lines_all.join(", "),
        n_points_per_curve,
        s.crack,
        s.far,
        20.0 * s.crack,
    ));
    g
}

/// Mesh `outer` + `cracks` with gmsh in a temporary folder and return (dir, msh path).
fn mesh_with_gmsh(
    outer: &[Point],
    holes: &[(Point, f64)],
    cracks: &[Crack],
    s: &Sizes,
) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let geo_path = dir.path().join("mesh.geo");
    std::fs::write(&geo_path, geo(outer, holes, cracks, s)).unwrap();
    let home = dir.path().join("gmsh_home");
    std::fs::create_dir(&home).unwrap();
    let msh = dir.path().join("mesh.msh");
    let out = Command::new("gmsh")
        .arg(&geo_path)
        .args(["-2", "-o"])
        .arg(&msh)
        .env("GMSH_HOME", &home)
        .output()
        .expect("gmsh 4.8.4 must be installed (sudo apt-get install -y gmsh)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && !stderr.contains("Error"),
        "gmsh failed: {stderr}"
    );
    (dir, msh)
}

fn crack(points: Vec<Point>, start: CrackEnd, end: CrackEnd) -> Crack {
    let n = points.len() - 1;
    Crack {
        points,
        start,
        end,
        cohesive: (0..n).map(|s| s + 1 == n).collect(), // last segment cohesive
    }
}

fn dist(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

fn polygon_area(p: &[Point]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        / 2.0
}

/// Read, split, check, and assert the issue's properties; returns the mesh.
fn split_and_assert(
    outer: &[Point],
    holes: &[(Point, f64)],
    cracks: Vec<Crack>,
    s: &Sizes,
) -> (Mesh, tempfile::TempDir) {
    let (dir, msh) = mesh_with_gmsh(outer, holes, &cracks, s);
    let raw = read_msh(&msh).unwrap();
    let geometry = Geometry {
        outer: outer.to_vec(),
        holes: holes
            .iter()
            .map(|&(center, radius)| Hole::Circle { center, radius })
            .collect(),
        cracks,
        arcs: vec![],
    };
    let mesh = split_cracks(&raw, &geometry).unwrap();
    let stats = check(&mesh, &geometry, Some(s.tip)).unwrap();
    eprintln!("{}", serde_json::to_string(&stats).unwrap());

    // node count: every crack node except the tips got exactly one copy
    let mut crack_nodes: Vec<NodeId> = (0..geometry.cracks.len())
        .flat_map(|i| raw.lines_named(&format!("crack_{i}")))
        .flatten()
        .collect();
    crack_nodes.sort_unstable();
    crack_nodes.dedup();
    let n_tips = mesh.tips.len();
    assert_eq!(mesh.n_nodes(), raw.nodes.len() + crack_nodes.len() - n_tips);
    assert_eq!(stats.split_nodes, crack_nodes.len() - n_tips);
    for &v in &crack_nodes {
        let p = raw.nodes[v as usize];
        let here = mesh.nodes.iter().filter(|&&q| q == p).count();
        let is_tip = mesh.tips.iter().any(|t| t.position == p);
        assert_eq!(here, if is_tip { 1 } else { 2 }, "crack node at {p:?}");
    }

    // pairs coincide, and n points from the minus-face triangle to the plus-face triangle
    let x = |v: NodeId| mesh.nodes[v as usize];
    let tri_with = |a: NodeId, b: NodeId| -> Vec<[NodeId; 3]> {
        mesh.triangles
            .iter()
            .copied()
            .filter(|t| t.contains(&a) && t.contains(&b))
            .collect()
    };
    for p in &mesh.pairs {
        let [m0, m1, p0, p1] = p.nodes;
        assert_eq!(x(m0), x(p0));
        assert_eq!(x(m1), x(p1));
        let t = [x(m1)[0] - x(m0)[0], x(m1)[1] - x(m0)[1]];
        let n = [-t[1], t[0]];
        for (a, b, sign) in [(m0, m1, -1.0), (p0, p1, 1.0)] {
            let tr = tri_with(a, b);
            assert_eq!(tr.len(), 1, "a crack face edge has exactly one triangle");
            let c = tr[0].map(x);
            let cen = [
                (c[0][0] + c[1][0] + c[2][0]) / 3.0,
                (c[0][1] + c[1][1] + c[2][1]) / 3.0,
            ];
            let side = n[0] * (cen[0] - x(m0)[0]) + n[1] * (cen[1] - x(m0)[1]);
            assert!(sign * side > 0.0, "pair normal inconsistent at {:?}", x(m0));
        }
        // the tangent follows the polyline direction of its segment
        let c = &geometry.cracks[p.crack];
        let seg = [
            c.points[p.segment + 1][0] - c.points[p.segment][0],
            c.points[p.segment + 1][1] - c.points[p.segment][1],
        ];
        assert!(seg[0] * t[0] + seg[1] * t[1] > 0.0);
    }

    // each tip is one node used by both faces (one minus and one plus edge) and is refined
    for (tip, ts) in mesh.tips.iter().zip(&stats.tips) {
        let minus = mesh
            .pairs
            .iter()
            .filter(|p| p.nodes[..2].contains(&tip.node))
            .count();
        let plus = mesh
            .pairs
            .iter()
            .filter(|p| p.nodes[2..].contains(&tip.node))
            .count();
        assert_eq!((minus, plus), (1, 1), "tip at {:?}", tip.position);
        let r = ts.ratio_to_size_tip.unwrap();
        assert!(
            (0.7..=1.3).contains(&r),
            "tip edge {} m vs asked {} m",
            ts.edge_length_m,
            s.tip
        );
    }
    // area: the polygon minus the holes, each hole being the polygon of its mesh edges
    let holes_area: f64 = (0..holes.len())
        .map(|k| {
            let g = mesh.group(&format!("hole_{k}")).unwrap();
            let a2: f64 = g
                .edges
                .iter()
                .map(|e| {
                    let (a, b) = (mesh.nodes[e[0] as usize], mesh.nodes[e[1] as usize]);
                    a[0] * b[1] - a[1] * b[0]
                })
                .sum();
            (a2 / 2.0).abs()
        })
        .sum();
    let want = polygon_area(outer) - holes_area;
    assert!(
        (stats.area_m2 - want).abs() < 1e-9 * want,
        "{} vs {want}",
        stats.area_m2
    );
    assert!(
        stats.min_angle_deg > 10.0,
        "min angle {}",
        stats.min_angle_deg
    );
    (mesh, dir)
}

const BLOCK: [Point; 4] = [[0.0, 0.0], [0.008, 0.0], [0.008, 0.015], [0.0, 0.015]];

#[test]
fn edge_crack_in_a_block_splits_at_the_mouth_and_not_at_the_tip() {
    // Case B geometry: 8 x 15 mm block, 1 mm crack from the left side at 10 mm height.
    let s = Sizes {
        tip: 5e-5,
        crack: 1e-4,
        far: 1e-3,
    };
    let c = crack(
        vec![[0.0, 0.010], [0.001, 0.010]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let (mesh, dir) = split_and_assert(&BLOCK, &[], vec![c], &s);
    assert_eq!(mesh.tips.len(), 1);
    assert!(mesh.tips[0].grows);
    assert!(dist(mesh.tips[0].direction, [1.0, 0.0]) < 1e-12);
    // the left edge (edge 3, from (0,15) down to (0,0)) is split at the mouth: each of the two
    // mouth copies is in that piece, each on one edge, and its edges run downwards (body on
    // the left)
    let left = mesh.group("edge_3").unwrap();
    let mouth: Vec<_> = left
        .nodes
        .iter()
        .filter(|&&v| mesh.nodes[v as usize] == [0.0, 0.010])
        .collect();
    assert_eq!(mouth.len(), 2);
    for e in &left.edges {
        assert!(mesh.nodes[e[1] as usize][1] < mesh.nodes[e[0] as usize][1]);
    }
    // the upper mouth copy is the plus face (n = (0, 1) for a crack running in +x)
    for &&v in &mouth {
        let e = left.edges.iter().find(|e| e.contains(&v)).unwrap();
        let other = if e[0] == v { e[1] } else { e[0] };
        let above = mesh.nodes[other as usize][1] > 0.010;
        assert_eq!(mesh.crack_side[v as usize], if above { 1 } else { -1 });
    }
    assert_eq!(mesh.group("corner").unwrap().nodes.len(), 1);

    // the split mesh written as MSH 2.2 reads back with its crack faces
    let out = dir.path().join("split.msh");
    write_msh(&mesh, &out).unwrap();
    let back = read_msh(&out).unwrap();
    assert_eq!(back.nodes, mesh.nodes);
    assert_eq!(back.triangles.len(), mesh.triangles.len());
    assert_eq!(back.lines_named("crack_0_minus").len(), mesh.pairs.len());
    assert_eq!(back.lines_named("crack_0_plus").len(), mesh.pairs.len());
    assert_eq!(back.points_named("tip_0_end").len(), 1);
    // the ParaView file: triangles, one quad per pair, two face lines per pair
    let vtu = dir.path().join("mesh.vtu");
    write_mesh_vtu(&mesh, &vtu).unwrap();
    let text = std::fs::read_to_string(&vtu).unwrap();
    let cells = mesh.triangles.len() + 3 * mesh.pairs.len();
    assert!(text.contains(&format!(
        "NumberOfPoints=\"{}\" NumberOfCells=\"{cells}\"",
        mesh.n_nodes()
    )));
    // ...and gmsh itself accepts it
    let o = Command::new("gmsh")
        .arg(&out)
        .args(["-0", "-o"])
        .arg(dir.path().join("again.msh"))
        .env("GMSH_HOME", dir.path().join("gmsh_home"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !stderr.contains("Error"), "{stderr}");
}

#[test]
fn twenty_segment_kinked_crack_with_turns_up_to_160_degrees() {
    // Segment directions [deg]; turns between them reach 160 (80 -> -80) several times.
    let dirs: [f64; 20] = [
        0.0, 80.0, -80.0, 80.0, -80.0, 30.0, -30.0, 30.0, -30.0, 0.0, 70.0, -70.0, 50.0, -50.0,
        20.0, -20.0, 80.0, -80.0, 10.0, 0.0,
    ];
    let outer = [[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]];
    let mut pts = vec![[0.0, 0.005]];
    for d in dirs {
        let (sn, cs) = d.to_radians().sin_cos();
        let last = *pts.last().unwrap();
        pts.push([last[0] + 4e-4 * cs, last[1] + 4e-4 * sn]);
    }
    let s = Sizes {
        tip: 5e-5,
        crack: 1e-4,
        far: 2e-3,
    };
    let (mesh, _dir) = split_and_assert(
        &outer,
        &[],
        vec![crack(pts, CrackEnd::Mouth, CrackEnd::Tip)],
        &s,
    );
    // every segment got its pairs, in order along the crack
    for seg in 0..20 {
        assert!(mesh.pairs.iter().any(|p| p.segment == seg), "segment {seg}");
    }
    assert!(mesh.pairs.windows(2).all(|w| w[0].s_mid < w[1].s_mid));
    assert!(mesh
        .pairs
        .iter()
        .filter(|p| p.cohesive)
        .all(|p| p.segment == 19));
}

#[test]
fn interior_crack_with_two_tips_an_edge_crack_and_a_hole() {
    let outer = [[0.0, 0.0], [0.01, 0.0], [0.01, 0.01], [0.0, 0.01]];
    let interior = crack(
        vec![[0.003, 0.006], [0.005, 0.007], [0.007, 0.0065]],
        CrackEnd::Tip,
        CrackEnd::Arrested,
    );
    let edge = crack(
        vec![[0.005, 0.0], [0.005, 0.002]],
        CrackEnd::Mouth,
        CrackEnd::Tip,
    );
    let s = Sizes {
        tip: 1e-4,
        crack: 2e-4,
        far: 1e-3,
    };
    let (mesh, _dir) = split_and_assert(
        &outer,
        &[([0.0025, 0.0025], 0.001)],
        vec![interior, edge],
        &s,
    );
    assert_eq!(mesh.tips.len(), 3);
    let t0 = &mesh.tips[0];
    assert!(!t0.at_end && t0.grows && t0.crack == 0);
    let d = [-2.0 / 5f64.sqrt(), -1.0 / 5f64.sqrt()];
    assert!(dist(t0.direction, d) < 1e-12, "{:?}", t0.direction);
    assert!(!mesh.tips[1].grows);
    // the interior crack is cut in two faces but both tips are shared
    let n0 = mesh.pairs.iter().filter(|p| p.crack == 0).count();
    let n1 = mesh.pairs.iter().filter(|p| p.crack == 1).count();
    assert!(n0 >= 10 && n1 >= 5, "{n0} {n1}");
    // the hole boundary: edges on the circle, oriented with the body on the left (clockwise
    // around the hole)
    let hole = mesh.group("hole_0").unwrap();
    assert!(hole.edges.len() >= 4);
    for e in &hole.edges {
        let (a, b) = (mesh.nodes[e[0] as usize], mesh.nodes[e[1] as usize]);
        assert!((dist(a, [0.0025, 0.0025]) - 0.001).abs() < 1e-12);
        let (ra, rb) = (
            [a[0] - 0.0025, a[1] - 0.0025],
            [b[0] - 0.0025, b[1] - 0.0025],
        );
        assert!(ra[0] * rb[1] - ra[1] * rb[0] < 0.0);
    }
}
