//! Explicit dynamics of the cracked body: T3 elements (linear elastic or neo-Hookean),
//! zero-thickness cohesive elements on the crack pairs, lumped mass, central differences.
//!
//! Plane strain with thickness t \[m\]; all forces are forces on the slab of thickness t
//! \[N\], energies are energies of that slab \[J\].
//!
//! Time integration (velocity Verlet form of the central-difference method, Belytschko,
//! Liu and Moran, Nonlinear Finite Elements, box 6.1), with mass-proportional damping
//! C = alpha M:
//!
//! ```text
//!   v_{n+1/2} = v_n + dt/2 a_n
//!   u_{n+1}   = u_n + dt v_{n+1/2}            prescribed dofs: u = u_prog(t_{n+1})
//!   a_{n+1}   = M^-1 (f_ext(t_{n+1}) - f_int(u_{n+1})) - alpha v_{n+1/2}
//!   v_{n+1}   = v_{n+1/2} + dt/2 a_{n+1}       prescribed dofs: v = v_prog, a = a_prog
//! ```
//!
//! The lumped mass of a triangle is rho A t / 3 on each node (row sum), rho multiplied by
//! the case's mass scaling. Stable step: see [`StableStep`].
//!
//! Energies \[J\] ([`Energies`]): the external work W_ext is accumulated by the trapezoid
//! rule, 1/2 (R_n + R_{n+1}) (u_{n+1} - u_n) at prescribed dofs (R = the support reaction,
//! including the inertia of the prescribed node) plus 1/2 (f_n + f_{n+1}) (u_{n+1} - u_n)
//! at traction dofs; the damping work by alpha v_{n+1/2}^T M v_{n+1/2} dt; the cohesive
//! dissipation incrementally from the damage history (see [`crate::fem::cohesive`]); strain,
//! kinetic and stored cohesive energies are evaluated from the current state. The balance
//! error is |W_ext + E_0 - (E_strain + E_kin + W_coh + E_coh + W_damp)| / max(W_ext + E_0,
//! sum, tiny), E_0 the energy of the initial condition (see
//! [`Solver::reset_energy_reference`]).
//!
//! Safety: every step checks the kinetic energy for NaN/Inf and against 10 x the largest
//! energy supplied so far (a growing unstable mode), and the element pass checks J > 0
//! (every step for neo-Hookean, every [`LINEAR_J_CHECK_EVERY`] steps for linear
//! elasticity). A failed solver refuses to step or to hand out its state.
//!
//! Threads: [`Solver::run_steps`] and [`Solver::run_until`] run the steps with a team of
//! `solver.threads` threads (at most 4) meeting at spin barriers (see [`team`]);
//! [`Solver::step`] runs one step on the calling thread. The elements are split into 4
//! fixed parts whatever the thread count, so 1, 2 and 4 threads give bit-identical
//! results (tested in `tests/solver_threads.rs`).
//!
//! Construction: [`Solver::new`] in named steps (size check, triangles and lumped mass,
//! parts, cohesive elements, stable step, loads), see `setup.rs`.
//!
//! Memory layout: per triangle 12 bytes of connectivity, 32 bytes of scaled gradients
//! (all the linear kernel streams), 16 bytes of scale and 8 of volume, 4 of index; per
//! node u, v, a, x (flat), mass and 1/mass, plus the per-part force buffers. The bench
//! prints the total (about 120 bytes per triangle on plate_92k).

mod contact;
mod corners;
mod kernel;
mod setup;
mod team;

use std::ops::Range;
use std::sync::atomic::Ordering;

use crate::error::{Error, Result};
use crate::fem::cohesive::Bilinear;
pub(crate) use crate::fem::loads::Prog;
use crate::fem::material::{self, Lame};
pub use contact::{tool_depths, ToolDepths, MAX_TOOLS};
use contact::{ContactSet, ContactSums};
use kernel::{CohElem, Kern, Part, Segment, TriGeo, TriScale, N_PARTS};

/// Steps between two inversion checks of the linear elastic kernel.
pub const LINEAR_J_CHECK_EVERY: u64 = 8;

/// How the step was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StableStep {
    /// min over triangles of h_e / c_d, h_e = 2A / longest edge (the smallest altitude),
    /// c_d = sqrt((lambda + 2 mu) / rho_scaled) \[s\].
    pub dt_bulk: f64,
    /// Triangle (mesh index) that sets `dt_bulk`.
    pub bulk_element: usize,
    /// min over cohesive node pairs of 2 / omega, omega^2 = k (1/m_minus + 1/m_plus), the
    /// two-mass spring, with k = sum over the cohesive elements at the node of
    /// max(1, contact_factor, beta^2) K_0 w (w = tributary length x thickness) \[s\];
    /// `None` without cohesive elements.
    pub dt_cohesive: Option<f64>,
    /// Pair (mesh index) that sets `dt_cohesive`.
    pub cohesive_pair: Option<usize>,
    /// min over the tool contact entries of 2 sqrt(m / k), k the penalty springs a node
    /// can get (`contact.rs`) \[s\]; `None` without tools.
    pub dt_contact: Option<f64>,
    /// Node that sets `dt_contact`.
    pub contact_node: Option<usize>,
    /// Critical estimate: dt_bulk, or 1 / sqrt(1/dt_bulk^2 + 1/dt_cohesive^2 +
    /// 1/dt_contact^2) (stiffnesses add at a node shared by them) \[s\].
    pub dt_critical: f64,
    /// Safety factor of the case \[-\].
    pub safety_factor: f64,
    /// The step used, safety_factor x dt_critical \[s\].
    pub dt: f64,
    /// Mass scaling applied to rho (1 = none) \[-\]: it lengthens dt by its square root.
    pub mass_scaling: f64,
    /// Mass-proportional damping alpha (C = alpha M) \[1/s\].
    pub damping: f64,
}

/// Energy counters that are accumulated over time (they carry across a remesh).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct EnergyCounters {
    /// External work W_ext \[J\].
    pub external_work: f64,
    /// Energy dissipated by cohesive elements W_coh \[J\].
    pub cohesive_dissipated: f64,
    /// Work of the mass-proportional damping W_damp \[J\].
    pub damping_work: f64,
    /// Energy of the initial condition E_0 (not supplied by W_ext) \[J\].
    pub initial_energy: f64,
    /// Work of the tools, 1/2 (F_n + F_{n+1}) . (o_{n+1} - o_n) summed over steps and
    /// tools (`contact.rs`) \[J\]. 0 without tools.
    #[serde(default)]
    pub tool_work: f64,
    /// Work of the contact forces on the body's nodes \[J\].
    #[serde(default)]
    pub contact_work: f64,
    /// Energy dissipated by friction between tools and body \[J\].
    #[serde(default)]
    pub friction_dissipated: f64,
}

/// Energies of the current state \[J\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Energies {
    pub external_work: f64,
    /// Sum of W A t over triangles.
    pub strain: f64,
    /// 1/2 v^T M v.
    pub kinetic: f64,
    pub cohesive_dissipated: f64,
    /// Recoverable energy stored in the cohesive elements (incl. contact penalty).
    pub cohesive_elastic: f64,
    pub damping_work: f64,
    pub initial_energy: f64,
    /// Work of the tools W_tool \[J\] (0 without tools).
    #[serde(default)]
    pub tool_work: f64,
    /// Friction dissipation W_fric \[J\].
    #[serde(default)]
    pub friction_dissipated: f64,
    /// Penalty energy stored in the tool contact E_pen \[J\].
    #[serde(default)]
    pub contact_stored: f64,
    /// |W_ext + W_tool + E_0 - (E_strain + E_kin + W_coh + E_coh + W_damp + W_fric +
    /// E_pen)| / max(...) \[-\].
    pub balance_error: f64,
}

/// Everything the solver needs to resume (mesh-sized arrays in mesh order).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    /// Time \[s\].
    pub time: f64,
    /// Steps taken so far (over all meshes, if the loop carries it).
    pub step: u64,
    /// Displacement, flat `[u_x0, u_y0, u_x1, ...]` \[m\].
    pub u: Vec<f64>,
    /// Velocity, flat \[m/s\].
    pub v: Vec<f64>,
    /// Per mesh pair: maximum effective separation reached at its node pairs
    /// (m0,p0) and (m1,p1) \[m\]; 0 for free pairs.
    pub cohesive_delta_max: Vec<[f64; 2]>,
    pub counters: EnergyCounters,
}

/// Why [`Solver::run_until`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    /// The end time was reached.
    EndTime,
    /// The stop callback said so.
    Stopped,
}

/// State of one cohesive element, for tests and the tip trigger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesiveProbe {
    /// Per node pair k: (normal, tangential) opening \[m\] in the current frame.
    pub opening: [[f64; 2]; 2],
    /// Per node pair: (normal, tangential) traction \[Pa\].
    pub traction: [[f64; 2]; 2],
    /// Per node pair: history delta_max \[m\].
    pub delta_max: [f64; 2],
    /// Per node pair: damage D \[-\].
    pub damage: [f64; 2],
    /// Failed and removed.
    pub removed: bool,
    /// Current unit normal (minus to plus face).
    pub normal: [f64; 2],
}

/// Why a step loop stopped early.
enum Stop {
    Inverted,
    NonFinite,
    BlowUp,
}

/// A prescribed dof: its programme and the support reaction.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prescribed {
    pub dof: usize,
    pub prog: Prog,
    /// Support reaction at the last step \[N\].
    pub reaction: f64,
}

/// A dof loaded by an edge traction: its nodal force programme.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TractionDof {
    pub dof: usize,
    /// Nodal force at full load \[N\].
    pub base: f64,
    pub ramp_time: f64,
    /// Force and displacement at the last step.
    pub f_prev: f64,
    pub u_prev: f64,
}

/// The explicit solver. See the module docs.
pub struct Solver {
    n_nodes: usize,
    /// Reference coordinates, flat \[m\].
    x: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Lumped nodal mass \[kg\] and its inverse.
    mass: Vec<f64>,
    inv_mass: Vec<f64>,
    /// Triangles in solver order (sorted by lowest node).
    conn: Vec<[u32; 3]>,
    /// s grad N_1, s grad N_2 (s = sqrt(A t) for linear elasticity, 1 for neo-Hookean).
    geo: Vec<TriGeo>,
    /// s and 1/s.
    sc: Vec<TriScale>,
    /// Volume A t \[m^3\].
    vol: Vec<f64>,
    /// Mesh triangle index -> solver position.
    tri_pos: Vec<u32>,
    parts: Vec<Part>,
    /// Per node chunk, the segments of its dofs.
    segs: Vec<Vec<Segment>>,
    /// Dofs per node chunk (even).
    chunk: usize,
    /// Per mesh pair: (part, index in part) of its cohesive element.
    coh_loc: Vec<Option<(u32, u32)>>,
    kern: Kern,
    law: Bilinear,
    alpha: f64,
    thickness: f64,
    stable: StableStep,
    time: f64,
    step: u64,
    prescribed: Vec<Prescribed>,
    tractions: Vec<TractionDof>,
    /// (group name, indices into `prescribed`) of each boundary piece with a Dirichlet load.
    dirichlet_groups: Vec<(String, Vec<usize>)>,
    counters: EnergyCounters,
    kinetic: f64,
    /// Largest W_ext + E_0 seen (the reference for the blow-up check) \[J\].
    budget: f64,
    /// Per node chunk: its prescribed and traction entries (both sorted by dof).
    presc_ranges: Vec<Range<usize>>,
    trac_ranges: Vec<Range<usize>>,
    /// Per node chunk: sums of the last corrector.
    sums: Vec<team::ChunkSums>,
    /// The tools and the free-surface entries (`contact.rs`); empty without tools.
    contact: ContactSet,
    /// Per node chunk: its contact entries.
    contact_ranges: Vec<Range<usize>>,
    /// Per tool: the force it exerts on the body at the last step \[N\].
    tool_force: Vec<[f64; 2]>,
    /// Stored penalty energy at the last step \[J\].
    contact_stored: f64,
    threads: usize,
    failed: Option<String>,
}

impl Solver {
    /// Use `threads` threads in [`Solver::run_steps`] / [`Solver::run_until`] (at most
    /// the number of parts, 4). Results do not depend on it (fixed partition, fixed
    /// summation order).
    pub fn set_threads(&mut self, threads: usize) -> Result<()> {
        self.threads = threads.clamp(1, N_PARTS);
        Ok(())
    }

    /// Resume from a (mapped) state: lengths must match this mesh. Prescribed dofs are
    /// reset to their programme at `s.time`; forces and accelerations are recomputed.
    pub fn set_state(&mut self, s: &SolverState) -> Result<()> {
        let nd = 2 * self.n_nodes;
        let np = self.coh_loc.len();
        for (what, len, want) in [
            ("u", s.u.len(), nd),
            ("v", s.v.len(), nd),
            ("cohesive_delta_max", s.cohesive_delta_max.len(), np),
        ] {
            if len != want {
                return Err(Error::Mapping(format!(
                    "solver state: `{what}` has {len} entries, the mesh needs {want}"
                )));
            }
        }
        if let Some(i) = s.u.iter().chain(&s.v).position(|x| !x.is_finite()) {
            return Err(Error::Mapping(format!(
                "solver state: entry {i} of u/v is not finite; refusing to resume from it"
            )));
        }
        if !s.time.is_finite() {
            return Err(Error::Mapping(format!(
                "solver state: time {} is not finite",
                s.time
            )));
        }
        self.u.copy_from_slice(&s.u);
        self.v.copy_from_slice(&s.v);
        self.time = s.time;
        self.step = s.step;
        self.counters = s.counters;
        let df = self.law.delta_f;
        for (ip, loc) in self.coh_loc.iter().enumerate() {
            if let Some((kp, i)) = loc {
                let c = &mut self.parts[*kp as usize].coh[*i as usize];
                let d = s.cohesive_delta_max[ip];
                c.set_history([d[0].max(0.0), d[1].max(0.0)], &self.law);
                c.removed = c.dmax[0] >= df && c.dmax[1] >= df;
            }
        }
        self.failed = None;
        self.refresh()
    }

    /// After a remesh, once the mapped state is set: the contact entries inside a tool
    /// count their depth beyond `g_map` only, the old surface's depth mapped onto this
    /// mesh's nodes \[m\], and the tool corners theirs beyond `d_old`, per corner \[m\]
    /// (`contact::seed_entries`, [`tool_depths`]); forces and accelerations are
    /// recomputed. Returns the depth taken off, summed \[m\].
    pub fn seed_contact(&mut self, g_map: &[f64], d_old: &[f64]) -> Result<f64> {
        if self.contact.nodes.is_empty() {
            return Ok(0.0);
        }
        let offs = contact::offsets(&self.contact.tools, self.time);
        let taken =
            contact::seed_entries(&mut self.contact, &self.x, &self.u, &offs, (g_map, d_old));
        self.refresh()?;
        Ok(taken)
    }

    /// Recompute forces, accelerations, reactions and kinetic energy at the current u, v, t.
    fn refresh(&mut self) -> Result<()> {
        let t = self.time;
        for p in &self.prescribed {
            self.u[p.dof] = p.prog.u(t);
            self.v[p.dof] = p.prog.v(t);
        }
        let saved: Vec<[f64; 2]> = self
            .parts
            .iter()
            .flat_map(|p| p.coh.iter().map(|c| c.dmax))
            .collect();
        let counters = self.counters;
        self.forces()?;
        self.counters = counters;
        // the refresh evaluates forces but must not advance the history
        let mut it = saved.into_iter();
        for p in self.parts.iter_mut() {
            for c in p.coh.iter_mut() {
                if let Some(d) = it.next() {
                    c.set_history(d, &self.law);
                }
            }
        }
        let f = self.internal_force();
        for (i, ai) in self.a.iter_mut().enumerate() {
            *ai = -f[i] * self.inv_mass[i / 2] - self.alpha * self.v[i];
        }
        for tr in self.tractions.iter_mut() {
            tr.f_prev = tr.base * crate::case::ramp_factor(t, tr.ramp_time);
            tr.u_prev = self.u[tr.dof];
            self.a[tr.dof] += tr.f_prev * self.inv_mass[tr.dof / 2];
        }
        self.refresh_contact();
        for p in self.prescribed.iter_mut() {
            let m = self.mass[p.dof / 2];
            let ap = p.prog.a(t);
            p.reaction = m * (ap - self.a[p.dof]);
            self.a[p.dof] = ap;
        }
        self.kinetic = 0.5
            * self
                .v
                .iter()
                .enumerate()
                .map(|(i, v)| self.mass[i / 2] * v * v)
                .sum::<f64>();
        self.budget = self.supplied().max(0.0);
        Ok(())
    }

    /// W_ext + W_tool + E_0 \[J\].
    fn supplied(&self) -> f64 {
        let c = &self.counters;
        c.external_work + c.tool_work + c.initial_energy
    }

    /// The tool contact forces at the current u and t added to the accelerations, without
    /// advancing the friction state: each entry's last force and displacement, each tool's
    /// force and the stored penalty energy set (the start of the work sums).
    fn refresh_contact(&mut self) {
        let offs = contact::offsets(&self.contact.tools, self.time);
        let mut sums = ContactSums::default();
        let cs = &mut self.contact;
        corners::claim_corners(
            &cs.surface,
            &cs.tools,
            (&self.x, &self.u),
            &offs,
            &mut cs.claims,
        );
        for e in self.contact.nodes.iter_mut() {
            let mut probe = *e;
            let k = e.tool as usize;
            let tool = &self.contact.tools[k];
            let claims = &self.contact.claims;
            let f = contact::entry_force(
                &mut probe, tool, &self.x, &self.u, offs[k], claims, &mut sums,
            );
            let i = e.node as usize;
            e.f_prev = f;
            e.u_prev = [self.u[2 * i], self.u[2 * i + 1]];
            for c in 0..2 {
                sums.force[k][c] += f[c];
                self.a[2 * i + c] += f[c] * self.inv_mass[i];
            }
        }
        self.contact_stored = sums.stored;
        let n = self.contact.tools.len();
        self.tool_force = sums.force[..n].to_vec();
    }

    /// A static snapshot: every velocity zero, the prescribed nodes' too (their programme
    /// velocity is re-applied by the next step). For the quasi-static mode's output.
    pub fn hold_still(&mut self) {
        self.v.iter_mut().for_each(|v| *v = 0.0);
        self.kinetic = 0.0;
    }

    /// Replace the energy counters (a state whose history was not integrated, e.g. the
    /// static start, declares the work that brought it there).
    pub fn set_counters(&mut self, c: EnergyCounters) {
        self.counters = c;
        self.budget = self.supplied().max(0.0);
    }

    /// Declare the present state the initial condition of an energy balance: zero the
    /// counters and set E_0 = strain + kinetic + stored cohesive energy now.
    pub fn reset_energy_reference(&mut self) {
        self.counters = EnergyCounters::default();
        let e = self.energies();
        self.counters.initial_energy = e.strain + e.kinetic + e.cohesive_elastic + e.contact_stored;
        self.budget = self.counters.initial_energy;
    }

    /// Element pass at the current u, all parts, on this thread, J checked (the step loop
    /// runs its own passes, see [`team`]). The linear kernel checks J only every
    /// [`LINEAR_J_CHECK_EVERY`] steps in the loop: a small-strain element does not
    /// produce NaN when it inverts, its displacement grows smoothly, so a check every few
    /// steps finds it a few steps later at a quarter less memory traffic per step. The
    /// neo-Hookean kernel checks every step (it needs ln J).
    fn forces(&mut self) -> Result<()> {
        let (conn, geo, sc, vol, x, u, k, law) = (
            &self.conn[..],
            &self.geo[..],
            &self.sc[..],
            &self.vol[..],
            &self.x[..],
            &self.u[..],
            &self.kern,
            &self.law,
        );
        for p in self.parts.iter_mut() {
            p.forces(conn, geo, sc, vol, x, u, k, law, true);
        }
        let mut min_j = f64::INFINITY;
        for p in &self.parts {
            min_j = min_j.min(p.min_j);
            self.counters.cohesive_dissipated += p.dissipated;
        }
        if !(min_j > 0.0) {
            return Err(self.fail_inverted());
        }
        Ok(())
    }

    /// Slow path: find the inverted element and build the error.
    fn fail_inverted(&mut self) -> Error {
        let mut bad = None;
        for (e, &k) in self.tri_pos.iter().enumerate() {
            let j = self.jacobian(k as usize);
            if !(j > 0.0) {
                bad = Some((e, j));
                break;
            }
        }
        let (element, message) = match bad {
            Some((e, j)) => (
                Some(e),
                format!("inverted element: J = det F = {j:.3e} <= 0"),
            ),
            None => (
                None,
                "non-finite displacement in the element pass".to_string(),
            ),
        };
        let msg = format!("{message} (dt = {:.3e} s)", self.stable.dt);
        self.failed = Some(msg.clone());
        Error::Solver {
            step: self.step,
            time: self.time,
            element,
            message: msg,
            hint: "lower solver.safety_factor or the loading rate (a longer ramp_time, a lower velocity), or refine the mesh where elements invert".into(),
        }
    }

    fn jacobian(&self, k: usize) -> f64 {
        let h = self.grad_u(k);
        (1.0 + h[0]) * (1.0 + h[3]) - h[1] * h[2]
    }

    /// Displacement gradient H (row-major) of the triangle at solver position k.
    fn grad_u(&self, k: usize) -> [f64; 4] {
        let c = self.conn[k];
        let g = &self.geo[k];
        let (i0, i1, i2) = (2 * c[0] as usize, 2 * c[1] as usize, 2 * c[2] as usize);
        let u = &self.u;
        let (d1x, d1y) = (u[i1] - u[i0], u[i1 + 1] - u[i0 + 1]);
        let (d2x, d2y) = (u[i2] - u[i0], u[i2 + 1] - u[i0 + 1]);
        let r = self.sc[k].inv_s;
        [
            r * (d1x * g.g[0] + d2x * g.g[2]),
            r * (d1x * g.g[1] + d2x * g.g[3]),
            r * (d1y * g.g[0] + d2y * g.g[2]),
            r * (d1y * g.g[1] + d2y * g.g[3]),
        ]
    }

    /// One central-difference step of size [`Solver::dt`] (on the calling thread; use
    /// [`Solver::run_steps`] or [`Solver::run_until`] for threads).
    pub fn step(&mut self) -> Result<()> {
        self.run_team(1, 1)
    }

    /// `n` steps, with the solver's threads when `n` is large enough to pay for starting
    /// them (the threads live for this call).
    pub fn run_steps(&mut self, n: u64) -> Result<()> {
        let t = if n >= 16 { self.threads } else { 1 };
        self.run_team(n, t)
    }

    /// `n` steps by a team of `t` threads (see [`team`]): the calling thread is thread 0.
    fn run_team(&mut self, n: u64, t: usize) -> Result<()> {
        if let Some(m) = &self.failed {
            return Err(Error::Solver {
                step: self.step,
                time: self.time,
                element: None,
                message: format!("the solver failed earlier ({m})"),
                hint: "resume from a valid state with set_state".into(),
            });
        }
        if n == 0 {
            return Ok(());
        }
        let t = t.clamp(1, N_PARTS);
        let dt = self.stable.dt;
        let fixed = team::Fixed {
            conn: &self.conn,
            geo: &self.geo,
            sc: &self.sc,
            vol: &self.vol,
            x: &self.x,
            mass: &self.mass,
            inv_mass: &self.inv_mass,
            segs: &self.segs,
            presc_ranges: &self.presc_ranges,
            trac_ranges: &self.trac_ranges,
            contact_ranges: &self.contact_ranges,
            tools: &self.contact.tools,
            surface: &self.contact.surface,
            kern: self.kern,
            law: self.law,
            alpha: self.alpha,
            dt,
            cs: self.chunk,
            nd: 2 * self.n_nodes,
        };
        let raw = team::Raw {
            u: self.u.as_mut_ptr(),
            v: self.v.as_mut_ptr(),
            a: self.a.as_mut_ptr(),
            parts: self.parts.as_mut_ptr(),
            presc: self.prescribed.as_mut_ptr(),
            trac: self.tractions.as_mut_ptr(),
            contact: self.contact.nodes.as_mut_ptr(),
            claims: self.contact.claims.as_mut_ptr(),
            sums: self.sums.as_mut_ptr(),
        };
        let ctl = team::Control::new();
        let bar = team::SpinBarrier::new(t);
        let mut stop = None;
        let (counters, time, step, kinetic, budget) = (
            &mut self.counters,
            &mut self.time,
            &mut self.step,
            &mut self.kinetic,
            &mut self.budget,
        );
        let (tool_force, contact_stored) = (&mut self.tool_force, &mut self.contact_stored);
        std::thread::scope(|scope| {
            for k in 1..t {
                let (f, r, c, b) = (&fixed, &raw, &ctl, &bar);
                scope.spawn(move || team::helper(f, r, c, b, k, t));
            }
            let own = team::owned(0, t);
            for _ in 0..n {
                let (t0, t1) = (*time, *time + dt);
                ctl.publish(t0, t1, (*step + 1) % LINEAR_J_CHECK_EVERY == 0);
                bar.wait(); // B0
                            // SAFETY: the phases touch disjoint data per thread, the barriers order them
                            // (see `team`); thread 0 is this one.
                unsafe { team::phase_a(&fixed, &raw, &ctl, own.clone()) };
                bar.wait(); // B1
                unsafe { team::phase_b(&fixed, &raw, &ctl, own.clone()) };
                // SAFETY: u is final for the step and read-only; the claims are written by
                // this thread only, here, and read by all after B2.
                unsafe { team::claim_corners(&fixed, &raw, t1) };
                bar.wait(); // B2
                unsafe { team::phase_c(&fixed, &raw, &ctl, own.clone()) };
                bar.wait(); // B3: the others wait at B0 while this thread sums up
                *time = t1;
                *step += 1;
                // SAFETY: the helpers are waiting at B0; nobody writes parts or sums.
                let (parts, sums) = unsafe {
                    (
                        std::slice::from_raw_parts(raw.parts as *const Part, N_PARTS),
                        std::slice::from_raw_parts(raw.sums as *const team::ChunkSums, N_PARTS),
                    )
                };
                let mut min_j = f64::INFINITY;
                for p in parts {
                    min_j = min_j.min(p.min_j);
                    counters.cohesive_dissipated += p.dissipated;
                }
                let (mut ke2, mut dp2) = (0.0, 0.0);
                let mut cs = ContactSums::default();
                for c in sums {
                    ke2 += c.ke2;
                    dp2 += c.dp2;
                    counters.external_work += c.w_ext;
                    cs.add(&c.contact);
                }
                if !tool_force.is_empty() {
                    contact::account(fixed.tools, (t0, t1), &cs, tool_force, counters);
                    *contact_stored = cs.stored;
                }
                counters.damping_work += fixed.alpha * dp2 * dt;
                *kinetic = 0.5 * ke2;
                *budget = budget
                    .max(counters.external_work + counters.tool_work + counters.initial_energy);
                if !(min_j > 0.0) {
                    stop = Some(Stop::Inverted);
                } else if !kinetic.is_finite() {
                    stop = Some(Stop::NonFinite);
                } else if *step > 2 && *kinetic > 10.0 * *budget && *kinetic > 0.0 {
                    stop = Some(Stop::BlowUp);
                }
                if stop.is_some() {
                    break;
                }
            }
            ctl.go.store(false, Ordering::Release);
            bar.wait(); // B0: release the helpers to exit
        });
        match stop {
            None => Ok(()),
            Some(Stop::Inverted) => Err(self.fail_inverted()),
            Some(Stop::NonFinite) => Err(self.fail_nonfinite()),
            Some(Stop::BlowUp) => {
                let msg = format!(
                    "energy blow-up: kinetic energy {:.3e} J exceeds 10 x the energy supplied so far ({:.3e} J); the explicit step dt = {:.3e} s (safety factor {} x critical estimate {:.3e} s) is unstable",
                    self.kinetic, self.budget, dt, self.stable.safety_factor, self.stable.dt_critical
                );
                self.failed = Some(msg.clone());
                Err(Error::Solver {
                    step: self.step,
                    time: self.time,
                    element: None,
                    message: msg,
                    hint: "lower solver.safety_factor (at most 1; default 0.7), or stiffen less: raise cohesive.elastic_fraction or lower cohesive.contact_factor".into(),
                })
            }
        }
    }

    /// Slow path: a non-finite kinetic energy; find the first bad node and an element on it.
    fn fail_nonfinite(&mut self) -> Error {
        let bad = (0..self.n_nodes).find(|&i| {
            !(self.u[2 * i].is_finite()
                && self.u[2 * i + 1].is_finite()
                && self.v[2 * i].is_finite()
                && self.v[2 * i + 1].is_finite())
        });
        let element = bad.and_then(|i| {
            let k = self.conn.iter().position(|c| c.contains(&(i as u32)))?;
            self.tri_pos.iter().position(|&p| p as usize == k)
        });
        let msg = format!(
            "NaN or Inf in the velocity{} (dt = {:.3e} s, safety factor {})",
            bad.map(|i| format!(" at node {i}")).unwrap_or_default(),
            self.stable.dt,
            self.stable.safety_factor
        );
        self.failed = Some(msg.clone());
        Error::Solver {
            step: self.step,
            time: self.time,
            element,
            message: msg,
            hint: "lower solver.safety_factor or the loading rate; check the material constants"
                .into(),
        }
    }

    /// Step until `time >= t_end` (the last step may pass it by less than dt), calling
    /// `stop` every `check_every` steps (and returning [`RunEnd::Stopped`] if it says so).
    /// The steps between two calls run as one [`Solver::run_steps`] batch (threads).
    pub fn run_until(
        &mut self,
        t_end: f64,
        check_every: u64,
        stop: &mut dyn FnMut(&Solver) -> bool,
    ) -> Result<RunEnd> {
        let every = check_every.max(1);
        let dt = self.stable.dt;
        let eps = 1e-9 * dt;
        while self.time < t_end - eps {
            // steps to the next check, and to t_end
            let to_check = every - self.step % every;
            let to_end = ((t_end - eps - self.time) / dt).ceil().max(1.0) as u64;
            let n = to_check.min(to_end);
            self.run_steps(n)?;
            if self.step % every == 0 && stop(self) {
                return Ok(RunEnd::Stopped);
            }
        }
        Ok(RunEnd::EndTime)
    }

    /// The resumable state. Refused after a failure (never hand out a NaN state).
    pub fn state(&self) -> Result<SolverState> {
        if let Some(m) = &self.failed {
            return Err(Error::Solver {
                step: self.step,
                time: self.time,
                element: None,
                message: format!("no valid state to hand out: {m}"),
                hint: "resume from the last state saved before the failure".into(),
            });
        }
        let mut hist = vec![[0.0; 2]; self.coh_loc.len()];
        for p in &self.parts {
            for c in &p.coh {
                hist[c.pair as usize] = c.dmax;
            }
        }
        Ok(SolverState {
            time: self.time,
            step: self.step,
            u: self.u.clone(),
            v: self.v.clone(),
            cohesive_delta_max: hist,
            counters: self.counters,
        })
    }

    /// The step size \[s\].
    pub fn dt(&self) -> f64 {
        self.stable.dt
    }
    /// How the step size was set.
    pub fn stable_step(&self) -> &StableStep {
        &self.stable
    }
    /// Time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }
    /// Displacement, flat \[m\].
    pub fn displacement(&self) -> &[f64] {
        &self.u
    }
    /// Velocity, flat \[m/s\].
    pub fn velocity(&self) -> &[f64] {
        &self.v
    }
    /// Lumped mass per node \[kg\].
    pub fn nodal_mass(&self) -> &[f64] {
        &self.mass
    }
    /// Per dof: free (true) or prescribed by the load programme (false).
    pub fn free_dofs(&self) -> Vec<bool> {
        let mut free = vec![true; 2 * self.n_nodes];
        for p in &self.prescribed {
            free[p.dof] = false;
        }
        free
    }
    /// Threads used by the step.
    pub fn threads(&self) -> usize {
        self.threads
    }
    /// Accumulated energy counters.
    pub fn counters(&self) -> EnergyCounters {
        self.counters
    }

    /// Internal force f_int at the last evaluated state, flat \[N\] (allocates; not for
    /// the hot loop).
    pub fn internal_force(&self) -> Vec<f64> {
        let mut f = vec![0.0; 2 * self.n_nodes];
        for segs in &self.segs {
            for s in segs {
                for (i, fi) in f.iter_mut().enumerate().take(s.end).skip(s.start) {
                    *fi = kernel::f_at(&self.parts, s, i);
                }
            }
        }
        f
    }

    /// Energies now. Evaluates strain and stored cohesive energy (one pass over the
    /// elements): call it at output steps, not every step.
    pub fn energies(&self) -> Energies {
        let strain: f64 = (0..self.conn.len())
            .map(|k| self.sed_at(k) * self.vol[k])
            .sum();
        let mut cohesive_elastic = 0.0;
        for p in &self.parts {
            for c in &p.coh {
                if c.removed {
                    continue;
                }
                let (d, _, _) = kernel::cohesive_opening(c, &self.x, &self.u);
                for k in 0..2 {
                    cohesive_elastic += c.w * self.law.stored(d[k][0], d[k][1], c.dmax[k]);
                }
            }
        }
        let c = self.counters;
        let supplied = self.supplied();
        let held = strain
            + self.kinetic
            + c.cohesive_dissipated
            + cohesive_elastic
            + c.damping_work
            + c.friction_dissipated
            + self.contact_stored;
        let scale = supplied.abs().max(held.abs()).max(f64::MIN_POSITIVE);
        Energies {
            external_work: c.external_work,
            strain,
            kinetic: self.kinetic,
            cohesive_dissipated: c.cohesive_dissipated,
            cohesive_elastic,
            damping_work: c.damping_work,
            initial_energy: c.initial_energy,
            tool_work: c.tool_work,
            friction_dissipated: c.friction_dissipated,
            contact_stored: self.contact_stored,
            balance_error: (supplied - held).abs() / scale,
        }
    }

    /// Support reaction \[N\] on each boundary piece that has a fixed or prescribed
    /// displacement: the sum over its prescribed dofs of the force the support exerts on
    /// the body (including the inertia of the prescribed nodes). A dof shared by two
    /// pieces counts in both.
    pub fn reactions(&self) -> Vec<(String, [f64; 2])> {
        self.dirichlet_groups
            .iter()
            .map(|(name, idx)| {
                let mut r = [0.0; 2];
                for &i in idx {
                    let p = &self.prescribed[i];
                    r[p.dof % 2] += p.reaction;
                }
                (name.clone(), r)
            })
            .collect()
    }

    /// Deformation gradient F (row-major) of mesh triangle `e` (NaNs if out of range).
    pub fn element_deformation_gradient(&self, e: usize) -> [[f64; 2]; 2] {
        match self.tri_pos.get(e) {
            Some(&k) => {
                let h = self.grad_u(k as usize);
                [[1.0 + h[0], h[1]], [h[2], 1.0 + h[3]]]
            }
            None => [[f64::NAN; 2]; 2],
        }
    }

    /// In-plane stress `[s_xx, s_yy, s_xy]` \[Pa\] of mesh triangle `e`: small-strain stress
    /// for linear elasticity, Cauchy stress (current configuration) for neo-Hookean. NaNs
    /// for an index out of range or an inverted element.
    pub fn element_stress(&self, e: usize) -> [f64; 3] {
        let Some(&k) = self.tri_pos.get(e) else {
            return [f64::NAN; 3];
        };
        let h = self.grad_u(k as usize);
        let lame = self.lame();
        if self.kern.neo_hookean {
            material::neo_hookean_cauchy(lame, [[1.0 + h[0], h[1]], [h[2], 1.0 + h[3]]])
                .unwrap_or([f64::NAN; 3])
        } else {
            material::linear_stress(lame, [h[0], h[3], h[1] + h[2]])
        }
    }

    /// Stored energy density W \[J/m^3\] per reference volume of mesh triangle `e` (NaN out of
    /// range or inverted).
    pub fn element_sed(&self, e: usize) -> f64 {
        match self.tri_pos.get(e) {
            Some(&k) => self.sed_at(k as usize),
            None => f64::NAN,
        }
    }

    fn sed_at(&self, k: usize) -> f64 {
        let h = self.grad_u(k);
        let lame = self.lame();
        if self.kern.neo_hookean {
            material::neo_hookean_sed(lame, [[1.0 + h[0], h[1]], [h[2], 1.0 + h[3]]])
                .unwrap_or(f64::NAN)
        } else {
            material::linear_sed(lame, [h[0], h[3], h[1] + h[2]])
        }
    }

    /// The Lame parameters the kernels use \[Pa\].
    fn lame(&self) -> Lame {
        let Kern { lambda, mu, .. } = self.kern;
        Lame { lambda, mu }
    }

    /// Damage per mesh pair (max over its two node pairs; 1 = failed and removed, 0 for
    /// free pairs).
    pub fn cohesive_damage(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.coh_loc.len()];
        for p in &self.parts {
            for c in &p.coh {
                d[c.pair as usize] = if c.removed {
                    1.0
                } else {
                    self.law.damage(c.dmax[0].max(c.dmax[1]))
                };
            }
        }
        d
    }

    /// Opening, traction and history of the cohesive element on mesh pair `pair`
    /// (`None` for a free pair or an index out of range).
    pub fn cohesive_probe(&self, pair: usize) -> Option<CohesiveProbe> {
        let (kp, i) = (*self.coh_loc.get(pair)?)?;
        let c = &self.parts[kp as usize].coh[i as usize];
        let (d, _, n) = kernel::cohesive_opening(c, &self.x, &self.u);
        let mut traction = [[0.0; 2]; 2];
        let mut damage = [1.0; 2];
        if !c.removed {
            for k in 0..2 {
                let t = self.law.traction(d[k][0], d[k][1], c.dmax[k]);
                traction[k] = [t.normal, t.tangential];
                damage[k] = self.law.damage(c.dmax[k]);
            }
        }
        Some(CohesiveProbe {
            opening: d,
            traction,
            delta_max: c.dmax,
            damage,
            removed: c.removed,
            normal: n,
        })
    }

    /// Bytes held by the solver state (all arrays, capacity).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        let f = size_of::<f64>();
        let mut b = f
            * (self.x.capacity()
                + self.u.capacity()
                + self.v.capacity()
                + self.a.capacity()
                + self.mass.capacity()
                + self.inv_mass.capacity());
        b += self.conn.capacity() * size_of::<[u32; 3]>();
        b += self.geo.capacity() * size_of::<TriGeo>();
        b += self.sc.capacity() * size_of::<TriScale>();
        b += self.vol.capacity() * f;
        b += self.tri_pos.capacity() * 4;
        for p in &self.parts {
            b += p.f.capacity() * f + p.coh.capacity() * size_of::<CohElem>();
        }
        b += self.segs.iter().map(|s| s.capacity()).sum::<usize>() * size_of::<Segment>();
        b += self.coh_loc.capacity() * size_of::<Option<(u32, u32)>>();
        b += self.prescribed.capacity() * size_of::<Prescribed>();
        b += self.tractions.capacity() * size_of::<TractionDof>();
        b += self.sums.capacity() * std::mem::size_of::<team::ChunkSums>();
        b += (self.presc_ranges.capacity() + self.trac_ranges.capacity())
            * size_of::<Range<usize>>();
        b
    }

    /// Number of triangles.
    pub fn n_triangles(&self) -> usize {
        self.conn.len()
    }
    /// Number of active (not removed) cohesive elements.
    pub fn n_cohesive_active(&self) -> usize {
        self.parts
            .iter()
            .map(|p| p.coh.iter().filter(|c| !c.removed).count())
            .sum()
    }
    /// Thickness \[m\].
    pub fn thickness(&self) -> f64 {
        self.thickness
    }
    /// Per tool (case order): the force it exerts on the body at the last step \[N\]
    /// (the force that drives it).
    pub fn tool_forces(&self) -> &[[f64; 2]] {
        &self.tool_force
    }
    /// Per tool: its offset from the start position at the current time \[m\].
    pub fn tool_offsets(&self) -> Vec<[f64; 2]> {
        self.contact
            .tools
            .iter()
            .map(|t| t.offset(self.time))
            .collect()
    }
    /// Number of free-surface contact entries (nodes x tools).
    pub fn n_contact_entries(&self) -> usize {
        self.contact.nodes.len()
    }
}
