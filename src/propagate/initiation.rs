//! Initiation from free surfaces (issue 15, item 2): where the stress on a free surface
//! reaches the cohesive strength, a new crack starts there.
//!
//! # Where it is read
//! The watched nodes are the nodes of the mesh boundary (edges used by one triangle: the
//! outer boundary, the holes, notch roots) that
//! - are not on a crack (crack faces, mouths, tips: `crack_side != 0`),
//! - are not on a boundary piece with a displacement load or a fixed support (not free),
//! - lie at least `initiation.min_spacing` from every crack of the geometry.
//!
//! # The surface stress
//! At a free surface the traction vanishes (sigma_nn = sigma_nt = 0), so the largest
//! principal stress there is the tangential stress, and in plane strain it follows from the
//! tangential strain alone:
//!
//! ```text
//!   sigma_1 = sigma_tt = E' eps_tt,   E' = E / (1 - nu^2)                        [Pa]
//!   eps_tt of a boundary edge a-b = (u_b - u_a) . t / L,  t = (x_b - x_a) / L    [-]
//! ```
//!
//! (small strain; for a neo-Hookean body it is the small-strain estimate). The node's value
//! is the length-weighted mean of its (one or two) boundary edges': the exact mean strain
//! of each edge for linear triangles, O(h^2) below a smooth peak. The recovered nodal
//! stress tensor is not used for the magnitude: the superconvergent patch recovery
//! (Zienkiewicz and Zhu 1992, [`crate::tip::recovery`]) extrapolates to a boundary node
//! from the centroids inside and came out high at the Kirsch hole: the remote stress at
//! initiation 16.91 and 18.13 MPa for h = a/20 and a/40 against 19.84 MPa (15% and 8.6%
//! low), with the edge strain 19.91 and 19.93 MPa (0.4% high; `tests/kirsch_plate_hole.rs`).
//! It gives the sigma_1 direction the first
//! segment is normal to (below), over the triangles around the watched nodes only: a band
//! one element deep along the surface, O(sqrt(N)) triangles, the cost class of a tip
//! patch.
//!
//! # When and where a crack starts
//! The direction of sigma_1, from the recovered tensor:
//!
//! ```text
//!   phi_1 = 1/2 atan2(2 s_xy, s_xx - s_yy)                                      [rad]
//! ```
//!
//! A node initiates when sigma_1 reaches the cohesive strength sigma_max. The new crack has
//! its mouth at the node and its first segment, of length da, normal to the sigma_1
//! direction, the sense pointing into the body, turned back to within theta_range of the
//! inward surface normal n_in if it leaves that cone:
//!
//! ```text
//!        body          d = +-(-sin phi_1, cos phi_1),  d . n_in > 0
//!         ^ d          angle(d, n_in) <= theta_range
//!   ------o------  surface (node o, n_in up)
//! ```
//!
//! In the static modes the stresses scale with the load factor lambda, so node i initiates
//! at lambda_i = sigma_max / sigma_1,i(u_ref); the surface competes with the tips: the
//! smallest lambda of tips and nodes wins, and every tip and node within
//! `propagation.trigger_tie` of it grows or starts in the same increment. Of the nodes that
//! qualify, the sites are taken in the order of their lambda (then node number), each at
//! least `min_spacing` from those taken, at most `max_simultaneous` of them.
//!
//! Implemented in all three modes: quasi-static LEFM (the stresses scale with the load
//! factor), quasi-static cohesive (a surface node's sigma_1 / sigma_max is compared with the
//! tips' trigger ratios at each equilibrium of the load search) and explicit (the same
//! ratio at every trigger check of the time march, [`SurfaceWatch::top_ratio`]; the sites
//! and their headings are read only once the march stops; `docs/topology.md`).

use serde::{Deserialize, Serialize};

use super::history::load_point;
use super::Run;
use crate::case::{dist, ramp_time_at, Case, Crack, CrackEnd, Geometry, Load, Material, Point};
use crate::error::Result;
use crate::fem::material::Lame;
use crate::fem::values::{linear_element_value, N_COMP};
use crate::geometry::{self, Touch};
use crate::mesh::Mesh;
use crate::solve::explicit::Solver;
use crate::solve::quasi_static::{self, Reached, StaticField};
use crate::tip::recovery::{RecoveredField, Recovery};

/// A watched surface node ([`SurfaceWatch`]).
#[derive(Debug, Clone, Copy)]
struct SurfaceNode {
    node: u32,
    /// Unit normal into the body \[-\].
    inward: Point,
    /// The other ends of its boundary edges (one or two; `u32::MAX`: none).
    along: [u32; 2],
}

/// The free-surface nodes of one mesh and the recovered stress over the band of triangles
/// around them (module doc).
pub(super) struct SurfaceWatch<'m> {
    nodes: Vec<SurfaceNode>,
    field: Option<RecoveredField<'m>>,
}

/// A surface node where sigma_1 is positive: a possible initiation site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Site {
    pub(super) node: u32,
    /// Where it is \[m\].
    pub(super) point: Point,
    /// Largest principal stress at the reference load \[Pa\].
    pub(super) sigma_1: f64,
    /// Direction of the first segment \[-\] (unit).
    pub(super) heading: Point,
    /// Unit normal into the body \[-\].
    pub(super) inward: Point,
}

impl<'m> SurfaceWatch<'m> {
    /// The watched nodes of `mesh` (module doc): boundary nodes off the cracks, off the
    /// loaded and supported pieces of `case`, at least `min_spacing` from every crack of
    /// `g`. Costs O(triangles) once per mesh.
    pub(super) fn new(mesh: &'m Mesh, case: &Case, g: &Geometry, min_spacing: f64) -> Self {
        let (inward, along) = boundary_normals(mesh);
        let mut held = vec![false; mesh.n_nodes()];
        for l in &case.loads {
            if matches!(l, Load::Fixed { .. } | Load::Displacement { .. }) {
                if let Some(group) = mesh.group(l.boundary()) {
                    for &n in &group.nodes {
                        held[n as usize] = true;
                    }
                }
            }
        }
        let nodes: Vec<SurfaceNode> = (0..mesh.n_nodes())
            .filter_map(|n| {
                let normal = inward[n]?;
                let p = mesh.nodes[n];
                let clear = g.cracks.iter().all(|c| crack_distance(c, p) >= min_spacing);
                (mesh.crack_side[n] == 0 && !held[n] && clear).then_some(SurfaceNode {
                    node: n as u32,
                    inward: normal,
                    along: along[n],
                })
            })
            .collect();
        let mut watched = vec![false; mesh.n_nodes()];
        for s in &nodes {
            watched[s.node as usize] = true;
        }
        let located: Vec<u32> = (0..mesh.triangles.len() as u32)
            .filter(|&t| {
                mesh.triangles[t as usize]
                    .iter()
                    .any(|&v| watched[v as usize])
            })
            .collect();
        let field =
            (!located.is_empty()).then(|| RecoveredField::subset(mesh, &located, Recovery::Spr));
        SurfaceWatch { nodes, field }
    }

    /// The largest sigma_1 / sigma_max \[-\] over the watched nodes, sigma_1 from the edges'
    /// tangential strain of `u` \[m\] (module doc; `e_plane` = E' \[Pa\], `strength` =
    /// sigma_max \[Pa\]); -inf without watched nodes. O(watched nodes), no allocation: the
    /// explicit method's check at every trigger check.
    pub(super) fn top_ratio(&self, mesh: &Mesh, u: &[f64], e_plane: f64, strength: f64) -> f64 {
        self.nodes
            .iter()
            .map(|s| e_plane * tangential_strain(mesh, u, s.node, s.along) / strength)
            .filter(|r| r.is_finite())
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The sites of the small-strain field of `u` \[m\] (module doc): every watched node in
    /// tension, with its sigma_1 and the heading of a crack started there.
    pub(super) fn sites_linear(
        &mut self,
        mesh: &Mesh,
        u: &[f64],
        material: &Material,
        theta_range: f64,
    ) -> Vec<Site> {
        let lame = Lame::of(material);
        self.sites(
            mesh,
            u,
            material,
            |e| linear_element_value(mesh, lame, u, e),
            theta_range,
        )
    }

    /// The sites of the displacement `u` \[m\] (sigma_1 from the edges' tangential strain)
    /// and its element values `value(e) = [s_xx, s_yy, s_xy, W]` (the sigma_1 direction;
    /// read on the band's triangles only).
    pub(super) fn sites(
        &mut self,
        mesh: &Mesh,
        u: &[f64],
        material: &Material,
        value: impl Fn(usize) -> [f64; N_COMP],
        theta_range: f64,
    ) -> Vec<Site> {
        let e_plane = plane_modulus(material);
        let Some(field) = self.field.as_mut() else {
            return Vec::new();
        };
        field.recover(value);
        let field = &*field;
        self.nodes
            .iter()
            .filter_map(|s| {
                let v = field.nodal(s.node as usize)?;
                let sigma_1 = e_plane * tangential_strain(mesh, u, s.node, s.along);
                let phi = principal(v).1;
                (sigma_1 > 0.0 && sigma_1.is_finite()).then(|| Site {
                    node: s.node,
                    point: mesh.nodes[s.node as usize],
                    sigma_1,
                    heading: first_heading(phi, s.inward, theta_range),
                    inward: s.inward,
                })
            })
            .collect()
    }
}

/// The plane-strain modulus E' = E / (1 - nu^2) \[Pa\] (module doc).
pub(super) fn plane_modulus(material: &Material) -> f64 {
    let (e, nu) = (material.young_modulus, material.poisson_ratio);
    e / (1.0 - nu * nu)
}

/// Largest principal stress \[Pa\] of `[s_xx, s_yy, s_xy, ..]` and its direction \[rad\]
/// (module doc).
pub(super) fn principal(v: [f64; N_COMP]) -> (f64, f64) {
    let (c, d) = (0.5 * (v[0] + v[1]), 0.5 * (v[0] - v[1]));
    let r = (d * d + v[2] * v[2]).sqrt();
    (c + r, 0.5 * (2.0 * v[2]).atan2(v[0] - v[1]))
}

/// The unit direction of a first segment: normal to the sigma_1 direction `phi` \[rad\],
/// into the body (`inward`), within `theta_range` \[rad\] of `inward` (module doc).
pub(super) fn first_heading(phi: f64, inward: Point, theta_range: f64) -> Point {
    let mut d = [-phi.sin(), phi.cos()];
    if d[0] * inward[0] + d[1] * inward[1] < 0.0 {
        d = [-d[0], -d[1]];
    }
    let n_angle = inward[1].atan2(inward[0]);
    let mut off = d[1].atan2(d[0]) - n_angle;
    off =
        (off + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    let off = off.clamp(-theta_range, theta_range);
    [(n_angle + off).cos(), (n_angle + off).sin()]
}

/// The length-weighted mean tangential strain of the boundary edges from `node` to the
/// nodes `along` (module doc) \[-\].
fn tangential_strain(mesh: &Mesh, u: &[f64], node: u32, along: [u32; 2]) -> f64 {
    let (mut sum, mut len) = (0.0, 0.0);
    for b in along.into_iter().filter(|&b| b != u32::MAX) {
        let (a, b) = (node as usize, b as usize);
        let d = [
            mesh.nodes[b][0] - mesh.nodes[a][0],
            mesh.nodes[b][1] - mesh.nodes[a][1],
        ];
        let du = [u[2 * b] - u[2 * a], u[2 * b + 1] - u[2 * a + 1]];
        let l = d[0].hypot(d[1]);
        // eps L = du . t, weighted by L: sum du . d / L
        sum += (du[0] * d[0] + du[1] * d[1]) / l;
        len += l;
    }
    if len > 0.0 {
        sum / len
    } else {
        0.0
    }
}

/// Per node: the unit normal into the body if the node is on the mesh boundary (an edge of
/// one triangle only), the mean of its boundary edges' normals weighted by their lengths;
/// crack-face edges (both ends on a crack) left out. And the other ends of those edges.
///
/// ```text
///   a ---- b   boundary edge of a counter-clockwise triangle (a, b, c):
///      c       the body on its left, inward normal = (b - a) turned +90 deg
/// ```
fn boundary_normals(mesh: &Mesh) -> (Vec<Option<Point>>, Vec<[u32; 2]>) {
    let mut edges: Vec<([u32; 2], [u32; 2])> = Vec::with_capacity(3 * mesh.triangles.len());
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.push(([a.min(b), a.max(b)], [a, b]));
        }
    }
    edges.sort_unstable();
    let mut sum = vec![[0.0f64; 2]; mesh.n_nodes()];
    let mut on = vec![false; mesh.n_nodes()];
    let mut along = vec![[u32::MAX; 2]; mesh.n_nodes()];
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        let [a, b] = edges[i].1;
        let on_crack = mesh.crack_side[a as usize] != 0 && mesh.crack_side[b as usize] != 0;
        if j - i == 1 && !on_crack {
            let (pa, pb) = (mesh.nodes[a as usize], mesh.nodes[b as usize]);
            let n = [-(pb[1] - pa[1]), pb[0] - pa[0]];
            for (v, w) in [(a, b), (b, a)] {
                sum[v as usize][0] += n[0];
                sum[v as usize][1] += n[1];
                on[v as usize] = true;
                let slot = &mut along[v as usize];
                if let Some(free) = slot.iter_mut().find(|x| **x == u32::MAX) {
                    *free = w;
                }
            }
        }
        i = j;
    }
    let normals = (0..mesh.n_nodes())
        .map(|n| {
            let l = sum[n][0].hypot(sum[n][1]);
            (on[n] && l > 0.0).then(|| [sum[n][0] / l, sum[n][1] / l])
        })
        .collect();
    (normals, along)
}

/// Distance from `p` to the polyline of crack `c` \[m\].
fn crack_distance(c: &Crack, p: Point) -> f64 {
    c.points
        .windows(2)
        .map(|s| geometry::point_segment_distance(p, s[0], s[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Of `sites` (each with its load factor), those that start now: the load factor within
/// `tie` of `lambda` (the run's smallest, tips included), taken in the order of their load
/// factor (then node), each at least `min_spacing` \[m\] from those taken, at most `max` of
/// them (module doc).
pub(super) fn select(
    sites: &[(Site, f64)],
    lambda: f64,
    tie: f64,
    min_spacing: f64,
    max: usize,
) -> Vec<(Site, f64)> {
    let mut order: Vec<&(Site, f64)> = sites
        .iter()
        .filter(|(_, l)| *l <= lambda * (1.0 + tie))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.node.cmp(&b.0.node)));
    let mut taken: Vec<(Site, f64)> = Vec::new();
    for &(s, l) in order {
        if taken.len() == max {
            break;
        }
        if taken
            .iter()
            .all(|(t, _)| dist(t.point, s.point) >= min_spacing)
        {
            taken.push((s, l));
        }
    }
    taken
}

/// Of `sites`, each with its trigger ratio r = sigma_1 / sigma_max at the current state,
/// those that start when the largest ratio of the tips and sites is `top` (the modes that
/// search a load, explicit and cohesive static): [`select`] on the load factors 1 / r and
/// 1 / top; each with its sigma_1 at the trigger \[Pa\] (for `carry.initiations`).
pub(super) fn select_by_ratio(
    sites: &[(Site, f64)],
    top: f64,
    tie: f64,
    init: &crate::case::initiation::Initiation,
) -> Vec<(Site, f64)> {
    let as_lambda: Vec<(Site, f64)> = sites.iter().map(|&(s, r)| (s, 1.0 / r)).collect();
    select(
        &as_lambda,
        1.0 / top,
        tie,
        init.min_spacing,
        init.max_simultaneous,
    )
    .into_iter()
    .map(|(s, _)| (s, s.sigma_1))
    .collect()
}

/// One initiation, as `summary.json` lists it (`initiations`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitiationRecord {
    /// The iteration whose solve found it \[-\].
    pub iteration: usize,
    /// The new crack's index in `path.json` `cracks` \[-\].
    pub crack: usize,
    /// What its mouth lies on: `{"kind": "outer"}` or `{"kind": "hole", "index": h}`.
    pub on: Touch,
    /// The mouth \[m\].
    pub point: Point,
    /// Largest principal stress there at the trigger \[Pa\].
    pub sigma_1: f64,
    /// Direction of the first segment, counter-clockwise from +x \[deg\].
    pub heading_deg: f64,
    /// Angle of the first segment from the inward surface normal \[deg\].
    pub from_normal_deg: f64,
    /// Time on the load programme \[s\].
    pub time: f64,
    /// Static modes: the load factor \[-\].
    pub load_factor: Option<f64>,
    /// Load-point displacement \[m\] and reaction \[N\] (the first displacement load).
    pub load_displacement: f64,
    pub load_force: f64,
}

impl Run<'_> {
    /// Quasi-static (LEFM) solve, with `initiation`: reads the static field of this mesh and
    /// the tips' `reach`; the surface sites compete with the tips (module doc). Writes the
    /// sites that start into `carry.initiations`; returns the trigger of tips and sites
    /// together (its tips those within the tie of the smallest load factor), or `reach`
    /// unchanged without `initiation`.
    pub(super) fn static_initiation(
        &mut self,
        mesh: &Mesh,
        field: &StaticField,
        reach: Option<Reached>,
    ) -> Option<Reached> {
        self.carry.initiations.clear();
        let Some(init) = self.case.initiation else {
            return reach;
        };
        let case = self.case;
        let strength = case.cohesive.strength;
        let mut watch = SurfaceWatch::new(mesh, case, &self.geometry, init.min_spacing);
        let sites: Vec<(Site, f64)> = watch
            .sites_linear(
                mesh,
                &field.u_ref,
                &case.material,
                case.propagation.theta_range_rad,
            )
            .into_iter()
            .map(|s| (s, strength / s.sigma_1))
            .collect();
        let lam_s = sites.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
        let lam_t = reach.as_ref().map_or(f64::INFINITY, |r| r.load_factor);
        let lam = lam_s.min(lam_t);
        if !lam.is_finite() {
            return None;
        }
        let tie = case.propagation.trigger_tie;
        let chosen = select(&sites, lam, tie, init.min_spacing, init.max_simultaneous);
        self.carry.initiations = chosen.iter().map(|(s, _)| (*s, lam * s.sigma_1)).collect();
        let stress = quasi_static::trigger_stress(case);
        let tips = field
            .values
            .iter()
            .filter(|(_, s)| *s > 0.0 && s.is_finite() && stress / s <= lam * (1.0 + tie))
            .map(|&(i, s)| (i, lam * s))
            .collect();
        Some(Reached {
            load_factor: lam,
            time: ramp_time_at(lam * field.g_ref, field.ramp_time),
            tips,
        })
    }

    /// Initiate: reads the sites the solve step chose (`carry.initiations`, taken) and the
    /// solver's state (time, load point); writes one new crack per site into the geometry
    /// (mouth at the site, one cohesive segment of da along its heading, ended on the
    /// boundary if it would reach it) and its record into `summary.json`'s `initiations`.
    pub(super) fn initiate_step(&mut self, k: usize, solver: &Solver) -> Result<()> {
        let sites = std::mem::take(&mut self.carry.initiations);
        if sites.is_empty() {
            return Ok(());
        }
        let case = self.case;
        let da = case.propagation.increment_length;
        let (load_u, load_f) = load_point(case, solver);
        for (s, sigma_at_trigger) in sites {
            let crack = self.geometry.cracks.len();
            let (spot, _) = geometry::locate_mouth(
                &self.geometry.outer,
                &self.geometry.arcs,
                &self.geometry.holes,
                s.point,
            );
            let mouth = geometry::spot_point(
                &self.geometry.outer,
                &self.geometry.arcs,
                &self.geometry.holes,
                spot,
            );
            let mut tip = [mouth[0] + da * s.heading[0], mouth[1] + da * s.heading[1]];
            let mut end = CrackEnd::Tip;
            let margin = super::CUT_MARGIN * case.mesh.size_tip;
            let reach = [
                mouth[0] + (da + margin) * s.heading[0],
                mouth[1] + (da + margin) * s.heading[1],
            ];
            // (a contact at the mouth itself is no hit)
            if let Some(hit) = geometry::first_boundary_hit(
                &self.geometry.outer,
                &self.geometry.arcs,
                &self.geometry.holes,
                mouth,
                reach,
            ) {
                tip = hit.point;
                end = CrackEnd::Mouth;
            }
            self.geometry.cracks.push(Crack {
                points: vec![mouth, tip],
                start: CrackEnd::Mouth,
                end,
                cohesive: vec![true],
            });
            let on = geometry::end_touch(&self.geometry, crack, 0).0;
            let heading = s.heading[1].atan2(s.heading[0]);
            let from_normal = (s.heading[0] * s.inward[1] - s.heading[1] * s.inward[0])
                .atan2(s.heading[0] * s.inward[0] + s.heading[1] * s.inward[1]);
            self.rec.summary.initiations.push(InitiationRecord {
                iteration: k,
                crack,
                on,
                point: mouth,
                sigma_1: sigma_at_trigger,
                heading_deg: heading.to_degrees(),
                from_normal_deg: -from_normal.to_degrees(),
                time: solver.time(),
                load_factor: self.carry.load_factor,
                load_displacement: load_u,
                load_force: load_f,
            });
        }
        self.carry.cut = geometry::pieces(&self.geometry) > 1;
        self.write_path()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_principal_stress_of_uniaxial_and_shear_states() {
        // uniaxial along y: sigma_1 = s_yy, along y (phi = 90 deg)
        let (s1, phi) = principal([0.0, 5.0, 0.0, 0.0]);
        assert!(
            (s1 - 5.0).abs() < 1e-12 && (phi.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12
        );
        // pure shear: sigma_1 = tau at 45 deg
        let (s1, phi) = principal([0.0, 0.0, 2.0, 0.0]);
        assert!((s1 - 2.0).abs() < 1e-12 && (phi - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }

    #[test]
    fn the_first_segment_is_normal_to_sigma_1_into_the_body_within_theta_range() {
        let range = 70.5f64.to_radians();
        // surface y = 0, body above (inward +y), tangential tension (phi = 0): straight in
        let d = first_heading(0.0, [0.0, 1.0], range);
        assert!(d[0].abs() < 1e-12 && (d[1] - 1.0).abs() < 1e-12, "{d:?}");
        // sigma_1 at 30 deg: the segment at 120 deg (30 deg off the normal, kept)
        let d = first_heading(30f64.to_radians(), [0.0, 1.0], range);
        assert!(
            (d[1].atan2(d[0]).to_degrees() - 120.0).abs() < 1e-9,
            "{d:?}"
        );
        // sigma_1 nearly normal to the surface: the segment would run along it; turned
        // back to theta_range off the normal
        let d = first_heading(85f64.to_radians(), [0.0, 1.0], range);
        let off = (d[1].atan2(d[0]).to_degrees() - 90.0).abs();
        assert!((off - 70.5).abs() < 1e-9, "{d:?}");
    }

    #[test]
    fn selection_keeps_the_spacing_the_tie_and_the_cap() {
        let site = |node: u32, x: f64| Site {
            node,
            point: [x, 0.0],
            sigma_1: 1.0,
            heading: [0.0, 1.0],
            inward: [0.0, 1.0],
        };
        let sites = [
            (site(0, 0.0), 1.0),
            (site(1, 0.1), 1.001),  // too close to node 0
            (site(2, 2.0), 1.005),  // far enough, within the tie
            (site(3, 4.0), 1.2),    // outside the tie
            (site(4, -2.0), 1.009), // within the tie, beyond the cap of 2
        ];
        let got = select(&sites, 1.0, 0.01, 1.0, 2);
        let nodes: Vec<u32> = got.iter().map(|s| s.0.node).collect();
        assert_eq!(nodes, vec![0, 2]);
        assert_eq!(select(&sites, 1.0, 0.01, 1.0, 5).len(), 3);
    }
}
