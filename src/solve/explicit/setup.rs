//! Building the explicit solver for a mesh and a case ([`Solver::new`]), in named steps:
//!
//! 1. [`check_size`]: a mesh with triangles, within the u32 dof limit;
//! 2. [`Triangles::build`]: the triangles in solver order (sorted by lowest node), their
//!    scaled gradients, scales and volumes, the lumped mass, the bulk stable step;
//! 3. [`empty_parts`]: the 4 fixed parts of equal triangle counts and their node ranges;
//! 4. [`Cohesive::place`]: a cohesive element on every cohesive crack pair, in the part of
//!    its lowest node (which widens that part's node range), and the cohesive stable step;
//! 5. [`size_force_buffers`], then the node chunks and their segments ([`kernel::segments`]);
//! 6. the tool contact entries (`contact.rs`) and [`stable_step`]: the step from the
//!    bulk, cohesive and contact estimates;
//! 7. the loads ([`crate::fem::loads::map_loads`]): [`Dirichlet::new`] (the prescribed
//!    dofs, and per boundary piece its entries) and [`traction_dofs`] (nodal forces of the
//!    edge tractions);
//! 8. per node chunk, its prescribed and traction entries ([`by_chunk`]),
//!
//! then the solver at rest, its threads set, and its forces evaluated.

use std::ops::Range;

use super::contact::ContactSet;
use super::kernel::{self, CohElem, Kern, Part, TriGeo, TriScale, N_PARTS};
use super::{team, EnergyCounters, Prescribed, Solver, StableStep, TractionDof};
use crate::case::{Case, MaterialModel};
use crate::error::{Error, Result};
use crate::fem::cohesive::Bilinear;
use crate::fem::element::T3;
use crate::fem::loads::{map_loads, DofLoads};
use crate::fem::material::Lame;
use crate::mesh::Mesh;

impl Solver {
    /// Build the solver at rest (u = v = 0, t = 0) on `mesh` for `case`: element data,
    /// lumped mass, prescribed dofs from the mesh groups named by the loads, stable step
    /// (the steps of the module doc).
    pub fn new(mesh: &Mesh, case: &Case) -> Result<Solver> {
        check_size(mesh)?;
        let n = mesh.nodes.len();
        let nd = 2 * n;
        let t = case.thickness;
        let lame = Lame::of(&case.material);
        let neo_hookean = case.material.model == MaterialModel::NeoHookean;
        let tris = Triangles::build(mesh, case, lame, neo_hookean)?;
        let inv_mass: Vec<f64> = tris
            .mass
            .iter()
            .map(|&m| if m > 0.0 { 1.0 / m } else { 0.0 })
            .collect();
        let (mut parts, mut range) = empty_parts(&tris.conn);
        let law = Bilinear::new(&case.cohesive);
        let coh = Cohesive::place(mesh, case, &law, &tris.mass, &mut parts, &mut range)?;
        size_force_buffers(&mut parts, &range);
        let chunk = 2 * n.div_ceil(N_PARTS).max(1);
        let mut segs = kernel::segments(&parts, nd, chunk);
        segs.resize(N_PARTS.max(segs.len()), Vec::new());
        let n_chunks = segs.len();
        let contact = ContactSet::build(mesh, case);
        let stable = stable_step(case, &tris, &coh, contact.dt(&tris.mass));
        let loads = map_loads(mesh, case)?;
        let Dirichlet { prescribed, groups } = Dirichlet::new(&loads);
        let tractions = traction_dofs(mesh, &loads, t);
        let presc_ranges = by_chunk(prescribed.iter().map(|p| p.dof).collect(), n_chunks, chunk);
        let trac_ranges = by_chunk(tractions.iter().map(|t| t.dof).collect(), n_chunks, chunk);
        let contact_ranges = by_chunk(
            contact.nodes.iter().map(|e| 2 * e.node as usize).collect(),
            n_chunks,
            chunk,
        );
        let n_tools = contact.tools.len();
        let mut s = Solver {
            n_nodes: n,
            x: mesh.nodes.iter().flat_map(|p| [p[0], p[1]]).collect(),
            u: vec![0.0; nd],
            v: vec![0.0; nd],
            a: vec![0.0; nd],
            mass: tris.mass,
            inv_mass,
            conn: tris.conn,
            geo: tris.geo,
            sc: tris.sc,
            vol: tris.vol,
            tri_pos: tris.tri_pos,
            parts,
            segs,
            chunk,
            coh_loc: coh.loc,
            kern: Kern {
                lambda: lame.lambda,
                mu: lame.mu,
                neo_hookean,
            },
            law,
            alpha: case.solver.damping,
            thickness: t,
            stable,
            time: 0.0,
            step: 0,
            prescribed,
            tractions,
            dirichlet_groups: groups,
            counters: EnergyCounters::default(),
            kinetic: 0.0,
            budget: 0.0,
            sums: vec![team::ChunkSums::default(); n_chunks],
            presc_ranges,
            trac_ranges,
            contact,
            contact_ranges,
            tool_force: vec![[0.0; 2]; n_tools],
            contact_stored: 0.0,
            threads: 1,
            failed: None,
        };
        s.set_threads(case.solver.threads)?;
        s.refresh()?;
        Ok(s)
    }
}

/// Step 1: the mesh has at least one triangle and at most 2^31 dofs.
fn check_size(mesh: &Mesh) -> Result<()> {
    let n = mesh.nodes.len();
    if n == 0 || mesh.triangles.is_empty() {
        return Err(Error::MeshCheck(format!(
            "solver: the mesh has {n} nodes and {} triangles; expected at least one triangle",
            mesh.triangles.len()
        )));
    }
    if n > (u32::MAX / 2) as usize {
        return Err(Error::MeshCheck(format!(
            "solver: {n} nodes exceed the 2^31 dof limit"
        )));
    }
    Ok(())
}

/// Step 2: the triangles in solver order and what the kernels read of them.
struct Triangles {
    /// Connectivity in solver order.
    conn: Vec<[u32; 3]>,
    /// s grad N_1, s grad N_2 (s = sqrt(A t) for linear elasticity, 1 for neo-Hookean).
    geo: Vec<TriGeo>,
    /// s and 1/s.
    sc: Vec<TriScale>,
    /// Volume A t \[m^3\].
    vol: Vec<f64>,
    /// Mesh triangle index -> solver position.
    tri_pos: Vec<u32>,
    /// Lumped nodal mass rho A t / 3 per triangle and node \[kg\].
    mass: Vec<f64>,
    /// min over triangles of h_e / c_d \[s\], and the triangle (mesh index) that sets it.
    dt_bulk: f64,
    bulk_element: usize,
}

impl Triangles {
    /// Reads the mesh's triangles and nodes, the density (times the mass scaling), the Lame
    /// parameters and the thickness; writes the arrays of [`Triangles`]. An error for a
    /// triangle with a node outside the mesh or without a positive area.
    fn build(mesh: &Mesh, case: &Case, lame: Lame, neo_hookean: bool) -> Result<Triangles> {
        let n = mesh.nodes.len();
        let rho = case.material.density * case.solver.mass_scaling;
        let Lame { lambda, mu } = lame;
        let c_d = ((lambda + 2.0 * mu) / rho).sqrt();
        let t = case.thickness;
        // sort by lowest node for locality of the node-range partition
        let mut order: Vec<u32> = (0..mesh.triangles.len() as u32).collect();
        order.sort_by_key(|&e| {
            let c = mesh.triangles[e as usize];
            (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]))
        });
        let mut out = Triangles {
            conn: Vec::with_capacity(order.len()),
            geo: Vec::with_capacity(order.len()),
            sc: Vec::with_capacity(order.len()),
            vol: Vec::with_capacity(order.len()),
            tri_pos: vec![0u32; order.len()],
            mass: vec![0.0; n],
            dt_bulk: f64::INFINITY,
            bulk_element: 0,
        };
        for (k, &e) in order.iter().enumerate() {
            let c = mesh.triangles[e as usize];
            if let Some(&bad) = c.iter().find(|&&i| i as usize >= n) {
                return Err(Error::MeshCheck(format!(
                    "solver: triangle {e} refers to node {bad}, the mesh has {n} nodes"
                )));
            }
            let xe = c.map(|i| mesh.nodes[i as usize]);
            let t3 = T3::new(xe);
            if !(t3.area > 0.0) {
                return Err(Error::MeshCheck(format!(
                    "solver: triangle {e} (nodes {c:?}) has signed area {:e} m^2; expected a counter-clockwise triangle with positive area",
                    t3.area
                )));
            }
            let s = if neo_hookean {
                1.0
            } else {
                (t3.area * t).sqrt()
            };
            out.vol.push(t3.area * t);
            out.geo.push(TriGeo {
                g: [
                    s * t3.grad[1][0],
                    s * t3.grad[1][1],
                    s * t3.grad[2][0],
                    s * t3.grad[2][1],
                ],
            });
            out.sc.push(TriScale { s, inv_s: 1.0 / s });
            out.conn.push(c);
            out.tri_pos[e as usize] = k as u32;
            for &i in &c {
                out.mass[i as usize] += rho * t3.area * t / 3.0;
            }
            let dte = T3::characteristic_length(xe) / c_d;
            if dte < out.dt_bulk {
                out.dt_bulk = dte;
                out.bulk_element = e as usize;
            }
        }
        Ok(out)
    }
}

/// Step 3: the [`N_PARTS`] parts, equal triangle counts in solver order, no cohesive
/// elements or force buffers yet, and the node range `[lo, hi)` their triangles touch.
fn empty_parts(conn: &[[u32; 3]]) -> (Vec<Part>, Vec<(usize, usize)>) {
    let ne = conn.len();
    let parts: Vec<Part> = (0..N_PARTS)
        .map(|k| Part {
            tri: (k * ne / N_PARTS)..((k + 1) * ne / N_PARTS),
            coh: Vec::new(),
            lo: 0,
            f: Vec::new(),
            min_j: f64::INFINITY,
            dissipated: 0.0,
        })
        .collect();
    let range = parts
        .iter()
        .map(|p| {
            conn[p.tri.clone()]
                .iter()
                .flatten()
                .fold((usize::MAX, 0usize), |(lo, hi), &i| {
                    (lo.min(i as usize), hi.max(i as usize + 1))
                })
        })
        .collect();
    (parts, range)
}

/// Step 4: where the cohesive elements went, and the cohesive stable step.
struct Cohesive {
    /// Per mesh pair: (part, index in part) of its cohesive element.
    loc: Vec<Option<(u32, u32)>>,
    /// min over node pairs of 2 / omega \[s\] (infinite without cohesive elements), and
    /// the pair (mesh index) that sets it.
    dt: f64,
    pair: Option<usize>,
}

impl Cohesive {
    /// Reads the mesh's crack pairs, the cohesive law, the thickness and the lumped mass;
    /// writes a [`CohElem`] into the part of each cohesive pair's lowest node (that part's
    /// node range grows to the pair's nodes). The stable step of a node pair is that of the
    /// two-mass spring, with the stiffness gathered at each node from all its cohesive
    /// elements ([`StableStep::dt_cohesive`]). An error for a pair with a node outside the
    /// mesh or of zero length.
    fn place(
        mesh: &Mesh,
        case: &Case,
        law: &Bilinear,
        mass: &[f64],
        parts: &mut [Part],
        range: &mut [(usize, usize)],
    ) -> Result<Cohesive> {
        let n = mesh.nodes.len();
        let t = case.thickness;
        let k_node = node_stiffness(mesh, case, law);
        let mut out = Cohesive {
            loc: vec![None; mesh.pairs.len()],
            dt: f64::INFINITY,
            pair: None,
        };
        for (ip, pr) in mesh.pairs.iter().enumerate() {
            if !pr.cohesive {
                continue;
            }
            if let Some(&bad) = pr.nodes.iter().find(|&&i| i as usize >= n) {
                return Err(Error::MeshCheck(format!(
                    "solver: crack pair {ip} refers to node {bad}, the mesh has {n} nodes"
                )));
            }
            let [m0, m1, _, _] = pr.nodes.map(|i| mesh.nodes[i as usize]);
            let l = ((m1[0] - m0[0]).powi(2) + (m1[1] - m0[1]).powi(2)).sqrt();
            if !(l > 0.0) {
                return Err(Error::MeshCheck(format!(
                    "solver: crack pair {ip} (nodes {:?}) has zero length",
                    pr.nodes
                )));
            }
            let w = 0.5 * l * t;
            for k in 0..2 {
                let (im, ip_) = (pr.nodes[k] as usize, pr.nodes[2 + k] as usize);
                let (mm, mp) = (mass[im], mass[ip_]);
                if mm > 0.0 && mp > 0.0 {
                    let kk = k_node[im].max(k_node[ip_]);
                    let omega = (kk * (1.0 / mm + 1.0 / mp)).sqrt();
                    if 2.0 / omega < out.dt {
                        out.dt = 2.0 / omega;
                        out.pair = Some(ip);
                    }
                }
            }
            let lo = pr.nodes.iter().map(|&i| i as usize).min().unwrap_or(0);
            let kp = range
                .iter()
                .position(|&(a, b)| a <= lo && lo < b)
                .unwrap_or(N_PARTS - 1);
            for &i in &pr.nodes {
                range[kp].0 = range[kp].0.min(i as usize);
                range[kp].1 = range[kp].1.max(i as usize + 1);
            }
            out.loc[ip] = Some((kp as u32, parts[kp].coh.len() as u32));
            parts[kp].coh.push(CohElem {
                dofs: pr.nodes.map(|i| 2 * i),
                w,
                e_ref: [m1[0] - m0[0], m1[1] - m0[1]],
                dmax: [0.0; 2],
                ks: [law.secant(0.0); 2],
                pair: ip as u32,
                removed: false,
            });
        }
        Ok(out)
    }
}

/// Spring stiffness gathered at each node from all its cohesive elements \[N/m\]: the
/// stiffest cohesive spring per unit area, contact (normal) or beta^2 K_0 (shear), times
/// the element's tributary length x thickness. Pairs with a node outside the mesh are
/// skipped here ([`Cohesive::place`] refuses them).
fn node_stiffness(mesh: &Mesh, case: &Case, law: &Bilinear) -> Vec<f64> {
    let n = mesh.nodes.len();
    let t = case.thickness;
    let k_pen = law.k0 * case.cohesive.contact_factor.max(law.beta2).max(1.0);
    let mut k_node = vec![0.0; n];
    for pr in mesh.pairs.iter().filter(|p| p.cohesive) {
        if pr.nodes.iter().all(|&i| (i as usize) < n) {
            let [a, b] = [pr.nodes[0] as usize, pr.nodes[1] as usize].map(|i| mesh.nodes[i]);
            let w = 0.5 * ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt() * t;
            for &i in &pr.nodes {
                k_node[i as usize] += k_pen * w;
            }
        }
    }
    k_node
}

/// Step 5: each part's force buffer covers its node range (both dofs per node).
fn size_force_buffers(parts: &mut [Part], range: &[(usize, usize)]) {
    for (p, &(lo, hi)) in parts.iter_mut().zip(range) {
        if lo < hi {
            p.lo = 2 * lo;
            p.f = vec![0.0; 2 * (hi - lo)];
        }
    }
}

/// Step 6: the stable step (see [`StableStep`]) from the bulk, cohesive and tool contact
/// (`contact`: step and node) estimates and the case's safety factor, mass scaling and
/// damping.
fn stable_step(
    case: &Case,
    tris: &Triangles,
    coh: &Cohesive,
    contact: Option<(f64, usize)>,
) -> StableStep {
    let (dt_bulk, dt_coh) = (tris.dt_bulk, coh.dt);
    let mut inv2 = 1.0 / (dt_bulk * dt_bulk);
    if coh.pair.is_some() {
        inv2 += 1.0 / (dt_coh * dt_coh);
    }
    if let Some((dc, _)) = contact {
        inv2 += 1.0 / (dc * dc);
    }
    let dt_critical = if coh.pair.is_none() && contact.is_none() {
        dt_bulk
    } else {
        1.0 / inv2.sqrt()
    };
    StableStep {
        dt_bulk,
        bulk_element: tris.bulk_element,
        dt_cohesive: coh.pair.map(|_| dt_coh),
        cohesive_pair: coh.pair,
        dt_contact: contact.map(|c| c.0),
        contact_node: contact.map(|c| c.1),
        dt_critical,
        safety_factor: case.solver.safety_factor,
        dt: case.solver.safety_factor * dt_critical,
        mass_scaling: case.solver.mass_scaling,
        damping: case.solver.damping,
    }
}

/// Step 7a: the prescribed dofs and the boundary pieces' entries.
struct Dirichlet {
    /// One entry per prescribed dof, in dof order.
    prescribed: Vec<Prescribed>,
    /// Per boundary piece with a Dirichlet load: name, indices into `prescribed` (sorted,
    /// each once).
    groups: Vec<(String, Vec<usize>)>,
}

impl Dirichlet {
    /// Reads the dofs' programmes and the pieces' dofs of `loads`.
    fn new(loads: &DofLoads) -> Dirichlet {
        let mut by_dof: Vec<Option<usize>> = vec![None; loads.programme.len()];
        let mut prescribed = Vec::new();
        for (d, p) in loads.programme.iter().enumerate() {
            if let Some(p) = p {
                by_dof[d] = Some(prescribed.len());
                prescribed.push(Prescribed {
                    dof: d,
                    prog: *p,
                    reaction: 0.0,
                });
            }
        }
        let groups = loads
            .dirichlet
            .iter()
            .map(|(name, dofs)| {
                let mut idx: Vec<usize> = dofs.iter().filter_map(|&d| by_dof[d]).collect();
                idx.sort_unstable();
                idx.dedup();
                (name.clone(), idx)
            })
            .collect();
        Dirichlet { prescribed, groups }
    }
}

/// Step 7b: the consistent nodal forces of the edge tractions at full load, t L / 2 T on
/// each end and component of every loaded edge (reference length L), sorted by dof (a
/// node on two loaded edges has an entry for each).
fn traction_dofs(mesh: &Mesh, loads: &DofLoads, t: f64) -> Vec<TractionDof> {
    let mut tractions = Vec::new();
    for tr in &loads.tractions {
        let [a, b] = tr.edge.map(|v| v as usize);
        let (xa, xb) = (mesh.nodes[a], mesh.nodes[b]);
        let l = ((xb[0] - xa[0]).powi(2) + (xb[1] - xa[1]).powi(2)).sqrt();
        for node in [a, b] {
            for c in 0..2 {
                tractions.push(TractionDof {
                    dof: 2 * node + c,
                    base: tr.traction[c] * 0.5 * l * t,
                    ramp_time: tr.ramp_time,
                    f_prev: 0.0,
                    u_prev: 0.0,
                });
            }
        }
    }
    tractions.sort_by_key(|t: &TractionDof| t.dof);
    tractions
}

/// Step 8: per node chunk k (dofs `k chunk .. (k + 1) chunk`), the range of entries of the
/// sorted `dofs` that fall in it.
fn by_chunk(dofs: Vec<usize>, n_chunks: usize, chunk: usize) -> Vec<Range<usize>> {
    (0..n_chunks)
        .map(|k| {
            let lo = dofs.partition_point(|&d| d < k * chunk);
            let hi = dofs.partition_point(|&d| d < (k + 1) * chunk);
            lo..hi
        })
        .collect()
}
