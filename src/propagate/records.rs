//! What a run writes about itself: `path.json` (the crack polylines and one record per
//! increment) and `summary.json` (how the run went). The types derive `Deserialize` so that
//! studies read finished runs back through them.

use serde::{Deserialize, Serialize};

use crate::case::{Case, Criterion, Method, Point};
use crate::solve::explicit::Energies;
use crate::solve::newton::NewtonReport;
use crate::tip::criterion::Direction;
use crate::tip::kink::TipK;
use crate::tip::rings::RingReport;

/// One increment of one tip, as written in `path.json`.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct IncrementRecord {
    pub iteration: usize,
    pub crack: usize,
    /// Which end of the crack grew.
    pub end: TipEnd,
    /// \[s\]. Quasi-static mode: the time on the load programme at which the tip reaches
    /// the trigger (the load below is the programme's at this time).
    pub time: f64,
    /// Quasi-static mode: the load at the trigger / the load programme at end_time \[-\].
    pub load_factor: Option<f64>,
    /// Load-point displacement (first displacement load) \[m\].
    pub load_displacement: f64,
    /// Reaction force on that boundary piece, along its component \[N\].
    pub load_force: f64,
    /// The same reaction on the equilibrium state the direction was taken on (explicit
    /// mode with `direction_state = "equilibrium"`): the load without the body's vibration
    /// \[N\].
    pub static_load_force: Option<f64>,
    /// Tip position before the increment \[m\].
    pub tip: Point,
    /// Direction taken, relative to the previous crack direction \[deg\].
    pub theta_p_deg: f64,
    /// Absolute direction of the new segment, from +x, CCW \[deg\].
    pub heading_deg: f64,
    /// Per ring: local maximum of sigma_norm \[deg\] (null where none).
    pub theta_norm_deg: Vec<Option<f64>>,
    /// Per ring: local minimum of SED \[deg\] (null where none).
    pub theta_sed_deg: Vec<Option<f64>>,
    /// Trigger value at the trigger (sigma_norm \[Pa\] or damage \[-\]).
    pub trigger_value: f64,
    /// Why straight ahead was taken, if it was.
    pub fallback: Option<String>,
    /// The segment ended on the outer boundary or a hole (its end is now a mouth; whether
    /// the body is separated is the summary's `pieces`).
    pub cut: bool,
    /// Per ring: its radius and what the robust rule made of its extrema (kept, rejected,
    /// why; [`crate::tip::rings`]). Empty in files written before it existed.
    #[serde(default)]
    pub rings: Vec<RingReport>,
    /// K_I, K_II, T at the tip and every K-based criterion's angle, whatever the criterion
    /// in use ([`crate::tip::kink`]); null where the state allows none (`k_note` says why).
    #[serde(default)]
    pub k: Option<TipK>,
    /// Why `k` is null.
    #[serde(default)]
    pub k_note: Option<String>,
    /// Every criterion's angle at this increment \[deg\] (null where it has none), so that
    /// one run compares them all.
    #[serde(default)]
    pub criteria: CriterionAngles,
}

/// Every criterion's angle at one increment \[deg\]: the rings' (on the kept extrema) and
/// the K-based ones (`path.json`, `criteria`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize)]
pub struct CriterionAngles {
    pub mean: Option<f64>,
    pub sigma_norm: Option<f64>,
    pub sed: Option<f64>,
    pub mts: Option<f64>,
    pub gmts: Option<f64>,
    pub k_sed: Option<f64>,
    pub g_max: Option<f64>,
}

impl CriterionAngles {
    /// The angles of the direction `d`.
    pub fn of(d: &Direction) -> CriterionAngles {
        let k = d.k.map(|k| k.angles);
        CriterionAngles {
            mean: d.rings_mean_deg,
            sigma_norm: d.rings_sigma_norm_deg,
            sed: d.rings_sed_deg,
            mts: k.map(|a| a.mts_deg),
            gmts: k.and_then(|a| a.gmts_deg),
            k_sed: k.map(|a| a.k_sed_deg),
            g_max: k.map(|a| a.g_max_deg),
        }
    }

    /// The angle of `criterion` \[deg\].
    pub fn get(&self, criterion: Criterion) -> Option<f64> {
        match criterion {
            Criterion::Mean => self.mean,
            Criterion::SigmaNorm => self.sigma_norm,
            Criterion::Sed => self.sed,
            Criterion::Mts => self.mts,
            Criterion::Gmts => self.gmts,
            Criterion::KSed => self.k_sed,
            Criterion::GMax => self.g_max,
        }
    }
}

/// A crack mouth in `summary.json`: which end of which crack, and what it lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub struct MouthRecord {
    pub crack: usize,
    pub end: TipEnd,
    /// `{"kind": "outer"}`, `{"kind": "hole", "index": h}` or `{"kind": "crack", "index": c}`.
    pub on: crate::geometry::Touch,
}

/// The mouths of `g` as [`MouthRecord`]s ([`crate::geometry::mouths`]).
pub fn mouth_records(g: &crate::case::Geometry) -> Vec<MouthRecord> {
    crate::geometry::mouths(g)
        .into_iter()
        .map(|(crack, end, on)| MouthRecord {
            crack,
            end: if end == 0 { TipEnd::Start } else { TipEnd::End },
            on,
        })
        .collect()
}

/// Which end of a crack polyline: its first point or its last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TipEnd {
    Start,
    End,
}

/// How a run ended (`summary.json` `status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Still going (the summary of a run that has not ended).
    Running,
    /// Ended for one of the loop's reasons (see `reason`).
    Finished,
    /// Stopped by an error (the message is `reason`).
    Failed,
    /// Stopped by a signal (Ctrl-C, SIGTERM) or a closed pipe at a safe point.
    Interrupted,
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RunStatus::Running => "running",
            RunStatus::Finished => "finished",
            RunStatus::Failed => "failed",
            RunStatus::Interrupted => "interrupted",
        })
    }
}

/// `path.json`.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct PathFile {
    pub case: String,
    /// Crack polylines \[m\], same shape as `reference_path.json`.
    pub cracks: Vec<PathCrack>,
    pub increments: Vec<IncrementRecord>,
}

/// One crack polyline in `path.json`.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct PathCrack {
    pub points: Vec<Point>,
    /// Per segment: carries cohesive elements (false: initial notch).
    pub cohesive: Vec<bool>,
}

/// Wall time split \[s\].
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize)]
pub struct WallTime {
    pub meshing: f64,
    pub mapping: f64,
    pub solving: f64,
    pub direction: f64,
    pub output: f64,
    pub total: f64,
}

/// One remesh: energy change caused by the mapping.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct RemeshRecord {
    pub iteration: usize,
    pub nodes: usize,
    pub triangles: usize,
    /// Strain energy before / after mapping \[J\].
    pub strain_before: f64,
    pub strain_after: f64,
    /// Kinetic energy before / after mapping \[J\].
    pub kinetic_before: f64,
    pub kinetic_after: f64,
    /// Change of strain + kinetic + stored cohesive + stored tool-contact energy the mapping caused \[J\]
    /// (positive: energy created; the counters carry over, so all of it goes into the
    /// balance error).
    #[serde(default)]
    pub energy_change_j: f64,
    /// The run's energy balance error just before / after the mapping \[-\].
    #[serde(default)]
    pub balance_error_before: f64,
    #[serde(default)]
    pub balance_error_after: f64,
    /// Penalty energy stored in the tool contact before / after the mapping \[J\] (0
    /// without tools).
    #[serde(default)]
    pub contact_stored_before: f64,
    #[serde(default)]
    pub contact_stored_after: f64,
    /// Depth not counted by the new mesh's contact entries that were inside a tool after
    /// the mapping, summed over them \[m\] (`Solver::seed_contact`: a new surface node
    /// inside the tool counts its depth from where the mapping put it).
    #[serde(default)]
    pub contact_depth_taken_m: f64,
    /// `velocity_transfer = "energy_consistent"`: the factor on the interpolated velocity's
    /// fluctuation that restored the old kinetic energy \[-\] (1: out of reach, left
    /// interpolated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_scale: Option<f64>,
}

/// The static start of an explicit run (iteration 0).
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct StaticStartRecord {
    /// Time the explicit run started at \[s\].
    pub time_s: f64,
    /// Trigger value there / trigger stress \[-\].
    pub trigger_fraction: f64,
    /// Strain and kinetic energy of the start state \[J\].
    pub strain_j: f64,
    pub kinetic_j: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct RunSummary {
    pub case: String,
    pub method: Method,
    /// What the method approximates, and settings that were asked for but not applied.
    pub notes: Vec<String>,
    /// Explicit mode with `solver.static_start`: where the run started.
    pub static_start: Option<StaticStartRecord>,
    pub status: RunStatus,
    /// Why it stopped.
    pub reason: String,
    pub increments: usize,
    pub iterations: usize,
    /// Total crack length, all cracks \[m\].
    pub crack_length_m: f64,
    /// Every crack mouth at the end and what it lies on: a tip that ended on the boundary,
    /// a hole or another crack is listed here. Empty in summaries written before it existed.
    #[serde(default)]
    pub mouths: Vec<MouthRecord>,
    /// The pieces the cracks cut the body into at the end \[-\] (1: not separated;
    /// [`crate::geometry::pieces`]). 0 in summaries written before it existed.
    #[serde(default)]
    pub pieces: usize,
    /// The new cracks started from free surfaces (`initiation`), in order.
    #[serde(default)]
    pub initiations: Vec<super::InitiationRecord>,
    /// Largest load-point reaction \[N\].
    pub peak_load_n: f64,
    /// Largest `static_load_force` over the increments \[N\] (None without equilibrium
    /// directions): the peak load at the triggers without the vibration that the sampled
    /// `peak_load_n` includes.
    pub peak_static_load_n: Option<f64>,
    /// Energy balance error at the end (see solver) \[-\].
    pub energy_balance_error: f64,
    /// Largest balance error sampled during the run \[-\].
    pub max_energy_balance_error: f64,
    /// Kinetic / strain energy ratio just before the first trigger \[-\] (one instant: it
    /// swings with the phase of the body's vibration).
    pub kinetic_strain_ratio_first_trigger: Option<f64>,
    /// Kinetic / strain energy over the approach to the first trigger \[-\]: the ratio of
    /// their time integrals over the second half of the time before it (see
    /// [`approach_ratio`]); the quasi-static warning reads this one.
    pub kinetic_strain_ratio_approach: Option<f64>,
    /// History samples before the first increment (None before it) \[-\]: the explicit
    /// method's load rise should have at least [`super::verdict::MIN_SAMPLES`].
    #[serde(default)]
    pub samples_before_first_trigger: Option<usize>,
    /// What the user should know about the run's validity (e.g. loading too fast to be
    /// quasi-static); also printed on the terminal.
    pub warnings: Vec<String>,
    pub final_energies: Option<Energies>,
    pub time_step_s: Vec<f64>,
    pub solver_steps: u64,
    pub remeshes: Vec<RemeshRecord>,
    /// Every mesh of the run: full or patch remesh, its size and wall time
    /// ([`crate::mesh::patch::MeshRecord`]).
    #[serde(default)]
    pub meshes: Vec<crate::mesh::patch::MeshRecord>,
    /// `propagation.direction_state = equilibrium`: the static solves (none otherwise).
    pub equilibrium: Option<EquilibriumStats>,
    /// `quasi_static_cohesive`: the work of the secant solves.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub secant: Option<SecantStats>,
    pub wall_s: WallTime,
    /// Explicit mode with `solver.bridge`: the jumps through the quasi-static load rise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bridge: Option<super::bridge::BridgeStats>,
    /// A case with tools: per tool, the peak insertion force and the tear's deflection
    /// ([`super::tool_summary`]). Absent without tools.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tools: Vec<super::tool_summary::ToolSummary>,
}

impl RunSummary {
    /// The summary of a run of `case` that has not started: status running, the notes on
    /// what its method approximates, every figure zero or absent.
    pub fn new(case: &Case) -> RunSummary {
        let method = case.solver.method;
        let notes = match method {
            Method::Explicit => vec![],
            Method::QuasiStatic => vec![
                "quasi-static: one static linear elastic (small strain) solve per increment, crack \
                 faces free (LEFM, no cohesive elements), load scaled until the tip reaches the \
                 trigger stress"
                    .into(),
            ],
            Method::QuasiStaticCohesive => vec![
                "quasi-static with cohesive springs: static linear elastic (small strain) \
                 equilibria per increment, every cohesive element a spring of its secant \
                 stiffness (damage carried from increment to increment, never healing), load \
                 searched until the tip reaches the trigger; the cut body stops the run"
                    .into(),
            ],
        };
        RunSummary {
            case: case.name.clone(),
            method,
            notes,
            static_start: None,
            status: RunStatus::Running,
            reason: String::new(),
            increments: 0,
            iterations: 0,
            crack_length_m: 0.0,
            mouths: Vec::new(),
            pieces: 0,
            initiations: Vec::new(),
            peak_load_n: 0.0,
            peak_static_load_n: None,
            energy_balance_error: 0.0,
            max_energy_balance_error: 0.0,
            kinetic_strain_ratio_first_trigger: None,
            kinetic_strain_ratio_approach: None,
            samples_before_first_trigger: None,
            warnings: vec![],
            final_energies: None,
            time_step_s: vec![],
            solver_steps: 0,
            remeshes: vec![],
            meshes: vec![],
            equilibrium: None,
            secant: None,
            wall_s: WallTime::default(),
            bridge: None,
            tools: super::tool_summary::start(case),
        }
    }
}

/// The secant solves of a `quasi_static_cohesive` run (`summary.json`).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
pub struct SecantStats {
    /// Load factors evaluated by the load searches.
    pub load_factors: usize,
    /// Newton (or secant) iterations of the accepted equilibria (one per increment).
    pub iterations: usize,
    /// Accepted equilibria that the secant iteration solved (Newton did not settle).
    pub fallbacks: usize,
    /// Most springs (cohesive node pairs) on one mesh.
    pub springs_max: usize,
}

/// The equilibrium direction state's static solves over a run (`summary.json`).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
pub struct EquilibriumStats {
    /// Static solves (one per direction step).
    pub solves: usize,
    /// Neo-Hookean: Newton iterations, all solves and the most in one.
    pub newton_iterations: usize,
    pub newton_iterations_max: usize,
    /// Neo-Hookean: line-search halvings and LU factorisations (a Cholesky pivot was not
    /// positive), all solves.
    pub newton_halvings: usize,
    pub newton_lu_iterations: usize,
    /// Neo-Hookean: the largest final relative residual \[-\].
    pub newton_worst_residual: f64,
    /// Wall time of the solves and the element values (part of `wall_s.direction`) \[s\].
    pub wall_s: f64,
}
impl EquilibriumStats {
    pub(super) fn add(&mut self, newton: Option<&NewtonReport>, wall_s: f64) {
        self.solves += 1;
        self.wall_s += wall_s;
        if let Some(r) = newton {
            self.newton_iterations += r.iterations;
            self.newton_iterations_max = self.newton_iterations_max.max(r.iterations);
            self.newton_halvings += r.halvings;
            self.newton_lu_iterations += r.lu_iterations;
            let last = r.residuals.last().copied().unwrap_or(0.0);
            self.newton_worst_residual = self.newton_worst_residual.max(last);
        }
    }
}

// The loop
