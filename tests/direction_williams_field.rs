//! Direction criterion against the closed-form LEFM kink angles.
//!
//! Reference: the near-tip Williams field (Anderson, Fracture Mechanics, 3rd ed., Table 2.2,
//! plane strain) prescribed on the outer circle of a cracked disk; the maximum tangential
//! stress angle (Erdogan and Sih 1963) and the minimum strain energy density angle (Sih
//! 1974), `lefm::mts_angle` / `min_sed_angle` (formulas in docs/method.md).
//!
//! ```text
//!             boundary: u = Williams(K_I, K_II) on r = R
//!          .-----------.
//!        /               \
//!       |    rings r_k    |        R = 1 m; rings r = 0.05, 0.075, 0.1 m (5-10 % of R),
//!   (-R,0)=======o tip     |        14-28 element sizes from the tip
//!       |    crack faces   |
//!        \   free         /
//!          '-----------'
//! ```
//!
//! A second test meshes the same disk with gmsh (unstructured Frontal-Delaunay, uniform
//! h = 5 mm within 0.15 m of the tip, growing to 0.1 m at 0.6 m; the crack faces are the
//! straight edges of two half-disks meshed as separate surfaces, so they come out
//! duplicated) and samples rings at 12, 18, 24 h = 0.06, 0.09, 0.12 m (asserted), and at
//! 1, 2, 3 h and 4, 6, 8 h (printed only). Measured (worst over mixities and rings):
//! 1-3 h: SED minima tens of degrees off or missing, trigger value 13 % low; 4-8 h:
//! 4.6 deg; 8-16 h: 2.1 deg; 12-24 h: 1.5 deg (SED near pure mode II; the error decays
//! like h / r). The angle error is a discretisation error of the tip field that needs the
//! rings many elements away from the tip, not a property of the criterion.
//!
//! The exact solution of this boundary-value problem is the Williams field itself (no
//! T-stress, no higher terms): the whole disk is K-dominant, so the rings only need to be a
//! few elements away from the tip, where the discretisation error of the singularity has
//! decayed. The FE solution (static solve), recovered field and ring sampling must give the
//! sigma_norm maxima within 2 deg of mts_angle and the SED minima within 2 deg of
//! min_sed_angle, for mixities K_II / K_I from 0 (pure mode I) to infinity (pure mode II).
//! theta_Range is widened to +-100 deg here: the pure-mode-II angles (-70.53 and -84.3 deg)
//! lie at or beyond the paper's +-70.5 deg, and a range end is never a local extremum.

use crate::support;

use support::crack_meshes::polar_crack_disk;
use support::williams::{node_theta, williams_u};
use tearpath::case::Propagation;
use tearpath::fem::material::Lame;
use tearpath::mesh::Mesh;
use tearpath::solve::linear::StaticProblem;
use tearpath::tip::criterion::{choose_direction, DirectionSettings};
use tearpath::tip::lefm::{min_sed_angle, mts_angle};
use tearpath::tip::recovery::RecoveredField;

const E: f64 = 14.2e9;
const NU: f64 = 0.35;

fn settings(ring_radii: &[f64]) -> Propagation {
    support::direction::ring_settings(ring_radii.to_vec(), 100.0)
}

/// Solve the disk with the Williams boundary displacement and return the errors (deg) of
/// every ring's sigma_norm and SED angle against the closed forms.
fn angle_errors(
    mesh: &Mesh,
    boundary: &[usize],
    radii: &[f64],
    beta_deg: f64,
) -> (Vec<f64>, Vec<f64>, f64, f64, f64) {
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let mu = E / (2.0 * (1.0 + NU));
    let k = 1.0e6; // Pa sqrt(m)
    let (k1, k2) = (
        k * beta_deg.to_radians().cos(),
        k * beta_deg.to_radians().sin(),
    );
    let mut prob = StaticProblem::new(mesh, Lame { lambda, mu }, 1.0);
    for &v in boundary {
        let p = mesh.nodes[v];
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let u = williams_u(k1, k2, mu, NU, r, node_theta(mesh, v));
        prob.fix(v, 0, u[0]).fix(v, 1, u[1]);
    }
    let u = prob.solve().expect("static solve");
    let material = tearpath::case::Material {
        model: tearpath::case::MaterialModel::LinearElastic,
        young_modulus: E,
        poisson_ratio: NU,
        density: 2400.0,
    };
    let elem = tearpath::fem::values::linear_element_fields(mesh, &material, 1.0, &u);
    let field = RecoveredField::new(mesh, &elem);
    let d = choose_direction(
        &field,
        [0.0, 0.0],
        [1.0, 0.0],
        &DirectionSettings::new(&settings(radii)),
    );
    let t_mts = mts_angle(k1, k2).to_degrees();
    let t_sed = min_sed_angle(k1, k2, NU).to_degrees();
    let en: Vec<f64> = d
        .theta_norm_deg
        .iter()
        .map(|t| t.map_or(f64::INFINITY, |t| t - t_mts))
        .collect();
    let es: Vec<f64> = d
        .theta_sed_deg
        .iter()
        .map(|t| t.map_or(f64::INFINITY, |t| t - t_sed))
        .collect();
    // Trigger value against the Williams hoop-stress maximum on the innermost ring:
    // sigma_tt,max = K_I / sqrt(2 pi r) f(theta_c), computed from the closed-form stress.
    let r = radii[0];
    let tc = mts_angle(k1, k2);
    let hoop = 1.0 / (2.0 * std::f64::consts::PI * r).sqrt()
        * (0.5 * tc).cos()
        * (k1 * (0.5 * tc).cos().powi(2) - 1.5 * k2 * tc.sin());
    let trig_err = d.sigma_norm_max_inner / hoop - 1.0;
    (en, es, t_mts, t_sed, trig_err)
}

/// Worst ring-angle error \[deg\] and worst relative trigger-value error over the mixities.
fn check(mesh: &Mesh, boundary: &[usize], radii: &[f64], label: &str) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    let mut worst_trig: f64 = 0.0;
    for beta in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let (en, es, t_mts, t_sed, trig_err) = angle_errors(mesh, boundary, radii, beta);
        println!(
            "{label}: trigger value / Williams hoop maximum - 1 = {:.4}",
            trig_err
        );
        worst_trig = worst_trig.max(trig_err.abs());
        println!(
            "{label}: atan(K_II/K_I) = {beta:4.1} deg: MTS {t_mts:7.2} deg, errors {:?}; min SED {t_sed:7.2} deg, errors {:?}",
            en.iter().map(|e| (e * 100.0).round() / 100.0).collect::<Vec<_>>(),
            es.iter().map(|e| (e * 100.0).round() / 100.0).collect::<Vec<_>>()
        );
        for e in en.iter().chain(&es) {
            worst = worst.max(e.abs());
        }
    }
    println!(
        "{label}: worst ring-angle error {worst:.2} deg, worst trigger-value error {:.2} %",
        100.0 * worst_trig
    );
    (worst, worst_trig)
}

/// The issue's tolerance on the angles (2 deg) and ours on the trigger value (2 %).
fn assert_within_tolerance(worst: f64, worst_trig: f64) {
    assert!(
        worst < 2.0,
        "worst ring-angle error {worst:.2} deg exceeds 2 deg"
    );
    assert!(
        worst_trig < 0.02,
        "trigger value off the Williams hoop stress by {:.2} %",
        100.0 * worst_trig
    );
}

#[test]
fn ring_directions_match_mts_and_min_sed_on_a_polar_mesh() {
    // 144 sectors (2.5 deg), innermost ring 3.5e-3 m: element size ~ 2.2e-3 m at r = 0.05.
    let (mesh, boundary) = polar_crack_disk(1.0, 0.0035, 144, 7);
    println!(
        "polar mesh: {} nodes, {} triangles",
        mesh.nodes.len(),
        mesh.triangles.len()
    );
    let (worst, worst_trig) = check(&mesh, &boundary, &[0.05, 0.075, 0.1], "polar");
    assert_within_tolerance(worst, worst_trig);
}

/// The disk as two half-disks (upper, lower) sharing the line ahead of the tip: the crack
/// faces are the two coincident straight edges from (-R, 0) to the tip.
const DISK_GEO: &str = r#"
Geometry.AutoCoherence = 0;
R = 1; h = 0.005; H = 0.1;
Point(1) = {0, 0, 0, h};
Point(2) = {R, 0, 0, H};
Point(3) = {-R, 0, 0, H};
Point(4) = {-R, 0, 0, H};
Point(6) = {0, R, 0, H};
Point(7) = {0, -R, 0, H};
Line(1) = {1, 2};
Circle(2) = {2, 1, 6};
Circle(3) = {6, 1, 3};
Line(4) = {3, 1};
Line(5) = {1, 4};
Circle(6) = {4, 1, 7};
Circle(7) = {7, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, -1};
Plane Surface(2) = {2};
Physical Surface("body") = {1, 2};
Physical Curve("outer") = {2, 3, 6, 7};
Physical Curve("crack_plus") = {4};
Physical Curve("crack_minus") = {5};
Field[1] = Distance;
Field[1].PointsList = {1};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = h;
Field[2].SizeMax = H;
Field[2].DistMin = 0.15;
Field[2].DistMax = 0.6;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;
General.NumThreads = 1;
Mesh.MshFileVersion = 2.2;
Mesh 2;
Save "disk.msh";
"#;

#[test]
fn ring_directions_match_mts_and_min_sed_on_a_gmsh_mesh() {
    let dir = tempfile::tempdir().expect("tmp");
    let geo = dir.path().join("disk.geo");
    std::fs::write(&geo, DISK_GEO).expect("write geo");
    tearpath::mesh::gmsh::run_gmsh(&geo, 60.0).expect("gmsh");
    let raw = tearpath::mesh::msh::read_msh(&dir.path().join("disk.msh")).expect("read msh");
    let n = raw.nodes.len();
    let mut crack_side = vec![0i8; n];
    for (name, side) in [("crack_plus", 1i8), ("crack_minus", -1)] {
        for e in raw.lines_named(name) {
            for v in e {
                let v = v as usize;
                // The tip node lies on both faces.
                crack_side[v] = if crack_side[v] == -side || raw.nodes[v] == [0.0, 0.0] {
                    2
                } else {
                    side
                };
            }
        }
    }
    let mut boundary: Vec<usize> = raw
        .lines_named("outer")
        .iter()
        .flat_map(|e| e.map(|v| v as usize))
        .collect();
    boundary.sort_unstable();
    boundary.dedup();
    let mesh = Mesh {
        nodes: raw.nodes.clone(),
        triangles: raw.triangles.clone(),
        twin: (0..n as u32).collect(),
        crack_side,
        ..Default::default()
    };
    assert_eq!(
        mesh.crack_side.iter().filter(|&&s| s == 2).count(),
        1,
        "one tip node"
    );
    let h = 0.005;
    println!(
        "gmsh mesh: {} nodes, {} triangles",
        mesh.nodes.len(),
        mesh.triangles.len()
    );
    // Measured only (printed): rings close to the tip, where the discrete field is far
    // from the continuum one.
    for ks in [[1.0, 2.0, 3.0], [4.0, 6.0, 8.0]] {
        let radii = ks.map(|k| k * h);
        let (w, t) = check(&mesh, &boundary, &radii, &format!("gmsh, rings {ks:?} h"));
        println!(
            "gmsh, rings {ks:?} h: worst {w:.2} deg, trigger {:.2} %",
            100.0 * t
        );
    }
    let (worst, worst_trig) = check(
        &mesh,
        &boundary,
        &[12.0 * h, 18.0 * h, 24.0 * h],
        "gmsh, rings 12-24 h",
    );
    assert_within_tolerance(worst, worst_trig);
}
