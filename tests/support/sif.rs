//! The stress-intensity tests' scenes: the two handbook geometries as cases, meshed by the
//! crate's own pipeline (gmsh 4.8.4), and the static solve under uniform end tension with
//! the rigid modes held at two corners only.
//!
//! ```text
//!   edge crack in a strip (SENT)             inclined central crack in a square plate
//!        sigma (top, traction)                     sigma (top, traction)
//!   +-----------+ H                           +-------------------+ L
//!   |           |                             |         / tip 1   |
//!   |====o tip  |  H/2 (mouth on the left)    |        /  beta    |
//!   |           |                             | tip 0 /___        |
//!   +-----------+ 0                           +-------------------+ 0
//!   0  sigma (bottom, -sigma)  W              0  (bottom, -sigma)   L
//!   corners (0,0): u = 0; (W,0): u_y = 0     corners (0,0): u = 0; (L,0): u_y = 0
//! ```
//!
//! The loads are self-equilibrated, so the two corner supports carry no force: the body is
//! in uniform remote tension with free sides, the loading of the handbook solutions.

use std::path::Path;

use tearpath::case::Case;
use tearpath::fem::material::Lame;
use tearpath::mesh::iteration::{mesh_iteration, Meshed};
use tearpath::mesh::Mesh;
use tearpath::solve::linear::StaticProblem;

/// Young's modulus of both plates (steel) \[Pa\].
pub const E: f64 = 200.0e9;
/// Poisson's ratio of both plates \[-\].
pub const NU: f64 = 0.3;

/// Lame's lambda and mu of [`E`] and [`NU`] \[Pa\].
pub fn lame() -> (f64, f64) {
    (
        E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU)),
        E / (2.0 * (1.0 + NU)),
    )
}

/// Mesh sizes \[m\] asked of gmsh.
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    pub tip: f64,
    pub crack: f64,
    pub far: f64,
    pub tip_radius: f64,
    pub crack_radius: f64,
}

/// The boundary names of the tension scenes: the bottom (edge 0) and the top (edge 2).
const ENDS: &str = r#"{"bottom": {"edge": 0}, "top": {"edge": 2}}"#;
/// The boundary names of the shear scenes: all four sides, counter-clockwise from the bottom.
const SIDES: &str =
    r#"{"bottom": {"edge": 0}, "right": {"edge": 1}, "top": {"edge": 2}, "left": {"edge": 3}}"#;

/// A case JSON for a rectangle `outer` (CCW, bottom edge 0, top edge 2) with `cracks`
/// (JSON text of the crack list).
fn case_json(name: &str, outer: [[f64; 2]; 4], cracks: &str, s: Sizes) -> String {
    case_json_named(name, outer, cracks, ENDS, s)
}

/// [`case_json`] with the boundary names `boundaries` (JSON text).
fn case_json_named(
    name: &str,
    outer: [[f64; 2]; 4],
    cracks: &str,
    boundaries: &str,
    s: Sizes,
) -> String {
    let pts: Vec<String> = outer
        .iter()
        .map(|p| format!("[{:e}, {:e}]", p[0], p[1]))
        .collect();
    format!(
        r#"{{
  "name": "{name}",
  "geometry": {{"outer": [{}], "cracks": {cracks}}},
  "boundaries": {boundaries},
  "thickness": 1.0,
  "material": {{"model": "linear_elastic", "young_modulus": {E:e}, "poisson_ratio": {NU}, "density": 7800}},
  "cohesive": {{"strength": 1e9, "fracture_energy": 1e4}},
  "loads": [
    {{"type": "traction", "boundary": "top", "traction": [0, 1e6], "ramp_time": 0}},
    {{"type": "traction", "boundary": "bottom", "traction": [0, -1e6], "ramp_time": 0}}
  ],
  "mesh": {{"size_tip": {:e}, "size_crack": {:e}, "size_far": {:e}, "tip_radius": {:e}, "crack_radius": {:e}}}
}}"#,
        pts.join(", "),
        s.tip,
        s.crack,
        s.far,
        s.tip_radius,
        s.crack_radius
    )
}

fn mesh_case(json: &str, dir: &Path) -> Meshed {
    let case = Case::from_json(json, &dir.join("case.json")).expect("valid case");
    mesh_iteration(&case, &case.geometry, &dir.join("iter_000")).expect("meshing")
}

/// Edge crack of length `a` from the middle of the left side of a `w` x `h` strip.
pub fn edge_crack_strip(w: f64, h: f64, a: f64, s: Sizes, dir: &Path) -> Meshed {
    let cracks = format!(
        r#"[{{"points": [[0, {:e}], [{:e}, {:e}]], "start": "mouth", "end": "tip"}}]"#,
        0.5 * h,
        a,
        0.5 * h
    );
    let outer = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
    mesh_case(&case_json("sent", outer, &cracks, s), dir)
}

/// Sizes for the inclined crack of half-length `a` with tip size `h_tip` \[m\]: crack
/// a / 20, far 2 a, both graded over 10 a (a gentle grading: see tests/sif_handbook.rs).
pub fn inclined_sizes(a: f64, h_tip: f64) -> Sizes {
    Sizes {
        tip: h_tip,
        crack: a / 20.0,
        far: 2.0 * a,
        tip_radius: 10.0 * a,
        crack_radius: 10.0 * a,
    }
}

/// Central crack of length 2a at `beta_deg` from the x axis in an `l` x `l` plate.
pub fn inclined_crack_plate(l: f64, a: f64, beta_deg: f64, s: Sizes, dir: &Path) -> Meshed {
    let (sb, cb) = beta_deg.to_radians().sin_cos();
    let c = [0.5 * l, 0.5 * l];
    let cracks = format!(
        r#"[{{"points": [[{:e}, {:e}], [{:e}, {:e}]], "start": "tip", "end": "tip"}}]"#,
        c[0] - a * cb,
        c[1] - a * sb,
        c[0] + a * cb,
        c[1] + a * sb
    );
    let outer = [[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]];
    mesh_case(&case_json("inclined", outer, &cracks, s), dir)
}

/// Central crack of length 2a along x at the centre of an `l` x `l` plate whose four
/// sides are named (bottom, right, top, left): the shear scene.
pub fn central_crack_plate_sides(l: f64, a: f64, s: Sizes, dir: &Path) -> Meshed {
    let c = 0.5 * l;
    let cracks = format!(
        r#"[{{"points": [[{:e}, {c:e}], [{:e}, {c:e}]], "start": "tip", "end": "tip"}}]"#,
        c - a,
        c + a
    );
    let outer = [[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]];
    mesh_case(&case_json_named("shear", outer, &cracks, SIDES, s), dir)
}

/// Edge crack of length `a` along x from the middle of the left side of an `l` x `l`
/// plate whose four sides are named (bottom, right, top, left).
pub fn edge_crack_plate_sides(l: f64, a: f64, s: Sizes, dir: &Path) -> Meshed {
    let c = 0.5 * l;
    let cracks =
        format!(r#"[{{"points": [[0, {c:e}], [{a:e}, {c:e}]], "start": "mouth", "end": "tip"}}]"#);
    let outer = [[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]];
    mesh_case(&case_json_named("edge", outer, &cracks, SIDES, s), dir)
}

/// The tractions \[Pa\] of a uniform remote stress (s_xx, s_yy, s_xy) on the four sides of
/// an axis-aligned rectangle, t = sigma . n with the outward normals: bottom (0, -1),
/// right (1, 0), top (0, 1), left (-1, 0).
pub fn side_tractions(s: [f64; 3]) -> [(&'static str, [f64; 2]); 4] {
    let [sxx, syy, sxy] = s;
    [
        ("bottom", [-sxy, -syy]),
        ("right", [sxx, sxy]),
        ("top", [sxy, syy]),
        ("left", [-sxx, -sxy]),
    ]
}

/// Static solve of a self-equilibrated set of uniform side tractions `loads` (group name,
/// traction \[Pa\]), rigid modes held as in [`solve_tension`]: u = 0 at (0, 0), u_y = 0 at
/// (`width`, 0). Checks that every loaded group spans `width` (the square's side: a side
/// split at a crack mouth still carries its whole length).
pub fn solve_tractions(mesh: &Mesh, loads: &[(&str, [f64; 2])], width: f64) -> Vec<f64> {
    let (lambda, mu) = lame();
    let mut prob = StaticProblem::new(mesh, Lame { lambda, mu }, 1.0);
    for &(name, t) in loads {
        let g = mesh.group(name).expect("boundary group");
        let length: f64 = g
            .edges
            .iter()
            .map(|&[i, j]| {
                let (p, q) = (mesh.nodes[i as usize], mesh.nodes[j as usize]);
                (p[0] - q[0]).hypot(p[1] - q[1])
            })
            .sum();
        assert!(
            (length - width).abs() < 1e-9 * width,
            "group {name}: {length} m of edges, expected {width} m"
        );
        for &e in &g.edges {
            prob.edge_tractions.push((e, t));
        }
    }
    let c0 = node_at(mesh, [0.0, 0.0]);
    let c1 = node_at(mesh, [width, 0.0]);
    prob.fix(c0, 0, 0.0).fix(c0, 1, 0.0).fix(c1, 1, 0.0);
    prob.solve().expect("static solve")
}

/// The node at `p` (closest).
fn node_at(mesh: &Mesh, p: [f64; 2]) -> usize {
    (0..mesh.n_nodes())
        .min_by(|&a, &b| {
            let d = |v: usize| (mesh.nodes[v][0] - p[0]).hypot(mesh.nodes[v][1] - p[1]);
            d(a).total_cmp(&d(b))
        })
        .expect("a node")
}

/// Static solve: traction (0, sigma) on `top`, (0, -sigma) on `bottom`, u = 0 at the
/// bottom-left corner (0, 0), u_y = 0 at the bottom-right corner (`width`, 0). Prints the
/// mesh size under `label`.
pub fn solve_tension(label: &str, mesh: &Mesh, sigma: f64, width: f64) -> Vec<f64> {
    println!(
        "{label}: {} nodes, {} triangles",
        mesh.n_nodes(),
        mesh.triangles.len()
    );
    let (lambda, mu) = lame();
    let mut prob = StaticProblem::new(mesh, Lame { lambda, mu }, 1.0);
    for (name, ty) in [("top", sigma), ("bottom", -sigma)] {
        let g = mesh.group(name).expect("boundary group");
        assert!(!g.edges.is_empty(), "group {name} has edges");
        for &e in &g.edges {
            prob.edge_tractions.push((e, [0.0, ty]));
        }
    }
    let c0 = node_at(mesh, [0.0, 0.0]);
    let c1 = node_at(mesh, [width, 0.0]);
    prob.fix(c0, 0, 0.0).fix(c0, 1, 0.0).fix(c1, 1, 0.0);
    prob.solve().expect("static solve")
}

/// Exact stress of a central crack on [-a, a] of the x axis in an infinite plate under the
/// remote stress (s11, s22, s12) \[Pa\] (Westergaard 1939; Tada et al., p. 5.1 ff.), at `p`
/// \[m\] in the crack frame, with the plane-strain strain energy density:
/// `[s_xx, s_yy, s_xy, W]`.
///
/// ```text
///   w = sqrt(z - a) sqrt(z + a)  (principal roots: cut on the crack, w ~ z far away)
///   Z_I = s22 z / w,  Z_I' = -s22 a^2 / w^3,   Z_II = s12 z / w,  Z_II' = -s12 a^2 / w^3
///   s_xx = Re Z_I - y Im Z_I' + (s11 - s22) + 2 Im Z_II + y Re Z_II'
///   s_yy = Re Z_I + y Im Z_I' - y Re Z_II'
///   s_xy = -y Re Z_I' + Re Z_II - y Im Z_II'
///   at the tip z = a: K_I = s22 sqrt(pi a), K_II = s12 sqrt(pi a), T = s11 - s22
/// ```
pub fn westergaard_stress(p: [f64; 2], a: f64, s: [f64; 3], mu: f64, nu: f64) -> [f64; 4] {
    use nalgebra::Complex;
    let [s11, s22, s12] = s;
    let z = Complex::new(p[0], p[1]);
    let w = (z - a).sqrt() * (z + a).sqrt();
    let w3 = w * w * w;
    let (z1, dz1) = (z * s22 / w, -(a * a * s22) / w3);
    let (z2, dz2) = (z * s12 / w, -(a * a * s12) / w3);
    let y = p[1];
    let sxx = z1.re - y * dz1.im + (s11 - s22) + 2.0 * z2.im + y * dz2.re;
    let syy = z1.re + y * dz1.im - y * dz2.re;
    let sxy = -y * dz1.re + z2.re - y * dz2.im;
    let exx = ((1.0 - nu) * sxx - nu * syy) / (2.0 * mu);
    let eyy = ((1.0 - nu) * syy - nu * sxx) / (2.0 * mu);
    let exy = sxy / (2.0 * mu);
    [
        sxx,
        syy,
        sxy,
        0.5 * (sxx * exx + syy * eyy + 2.0 * sxy * exy),
    ]
}
