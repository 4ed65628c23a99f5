//! The propagation loop (paper Fig. 1): mesh, map, solve to trigger, choose direction,
//! advance, write — until the body is cut, the load programme ends, or the increment limit.
//!
//! ```text
//!   geometry_0 (case) ──► mesh ──► map state ──► solve until trigger ──► write iteration
//!        ▲                                                   │
//!        └──────── advance tips by da ◄── choose theta_P ◄───┘
//! ```
//!
//! [`Run::iterate`] is that loop; each step is one method in a file of its own, and says
//! what it reads and writes:
//!
//! | step | file | what it does |
//! |---|---|---|
//! | mesh | here, [`crate::mesh::iteration`] | the `.geo` of the current cracks, gmsh, split, check, write `iter_kkk/mesh.*` |
//! | map | [`map`] | the previous state onto the new mesh |
//! | solve | [`explicit`], [`static_lefm`], [`static_cohesive`] | to the trigger ([`trigger`]), one strategy per `solver.method` |
//! | direction | [`direction`] | theta_P at each triggered tip |
//! | advance | [`advance`] | one segment of length da per triggered tip |
//! | write | [`write`], [`history`] | `fields.vtu`, `path.json`, `history.csv`, `summary.json` ([`records`]) |
//!
//! The solve step depends on `solver.method`:
//! - explicit (the paper's): the map step carries the state over, the explicit solver runs
//!   to the trigger. On iteration 0 the static start may first put it at the static state
//!   just below the trigger (`solver.static_start`).
//! - quasi-static: the static linear elastic problem on the new mesh (crack faces free,
//!   LEFM), the load scaled until the tip reaches the trigger
//!   ([`crate::solve::quasi_static`]); there is no history to map.
//! - quasi-static with cohesive springs: the cohesive history is mapped, and the static
//!   state with the cohesive elements as secant springs is found at the load where a tip
//!   reaches the trigger ([`crate::solve::secant`]).
//!
//! The library never prints: what a user may want to see while a run goes arrives at an
//! [`Observer`] as [`Event`]s (the command line prints them).

mod advance;
mod bridge;
pub mod checkpoint;
mod direction;
mod energy;
mod explicit;
mod history;
mod initiation;
mod map;
pub mod merge;
pub mod records;
mod static_cohesive;
mod static_lefm;
pub mod tool_summary;
mod trigger;
pub mod verdict;
mod write;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::case::{Case, CrackEnd, Geometry, Method, OnCut};
use crate::error::{Error, Result, Stage};
use crate::geometry;
use crate::mesh::gmsh;
use crate::mesh::iteration::{self, Meshed};
use crate::mesh::Mesh;
use crate::output;
use crate::solve::explicit::Solver;
use crate::solve::quasi_static;

use self::checkpoint::Checkpoint;
use self::history::History;
use self::map::{map_history, Previous};

pub use self::advance::{advance_tip, TipStep, CUT_MARGIN};
pub use self::bridge::{BridgeStats, BRIDGE_FRACTION};
pub use self::energy::BALANCE_LIMIT;
pub use self::explicit::{approach_ratio, QUASI_STATIC_LIMIT};
pub use self::history::BALANCE_FLOOR;
pub use self::initiation::InitiationRecord;
pub use self::records::{
    CriterionAngles, EquilibriumStats, IncrementRecord, PathCrack, PathFile, RemeshRecord,
    RunStatus, RunSummary, SecantStats, StaticStartRecord, TipEnd, WallTime,
};
pub use self::trigger::CHECK_EVERY;
pub use crate::case::warnings::{case_warnings, COHESIVE_ZONE_MIN_ELEMENTS};

/// What a run reports while it goes (the command line prints them; a study may ignore
/// them). Each event is also in the run's files: the warnings in `summary.json`, the
/// increments in `path.json`.
#[derive(Debug, Clone, Copy)]
pub enum Event<'a> {
    /// Something the program cannot vouch for (also in `summary.json` `warnings`).
    Warning(&'a str),
    /// Iteration `iteration` is meshed and its solver set up.
    Meshed {
        iteration: usize,
        nodes: usize,
        triangles: usize,
        /// Explicit time step \[s\].
        dt: f64,
    },
    /// The explicit run starts at the static state at `time` \[s\], at `fraction` of the
    /// trigger stress.
    StaticStart { time: f64, fraction: f64 },
    /// A tip grew: the `count`-th increment of the run.
    Increment {
        count: usize,
        record: &'a IncrementRecord,
        /// Where the tip is now \[m\].
        new_tip: crate::case::Point,
    },
}

/// Receives the [`Event`]s of a run; its answer may ask the run to stop at its next safe
/// point, as a signal would ([`crate::interrupt`]): the run then ends "interrupted" with
/// complete files and can be resumed.
pub trait Observer {
    fn event(&mut self, event: &Event<'_>) -> Flow;
}

/// What an [`Observer`] wants after an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// Stop at the next safe point, as on a signal.
    Stop,
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Observer for Quiet {
    fn event(&mut self, _: &Event<'_>) -> Flow {
        Flow::Continue
    }
}

/// Options of a run that do not belong in the case file.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {}

/// Why the loop ends.
#[derive(Debug, Clone, PartialEq)]
enum Stop {
    EndOfLoad,
    MaxIncrements,
    /// The cracks separate the body into this many pieces.
    Cut(usize),
    CutAndFailed,
    /// Every crack end is a mouth or arrested, the body still in one piece: the mouths and
    /// what they lie on.
    NoTipLeft(String),
    /// The next increment would meet a crack where merging is not supported (its own
    /// crack, or another crack near its end: [`merge`]).
    WouldMerge(String),
    /// A signal asked to stop ([`crate::interrupt`]).
    Interrupted,
}

impl Stop {
    fn describe(&self) -> String {
        match self {
            Stop::Interrupted => "interrupted".into(),
            Stop::WouldMerge(m) => format!("stopped before merging cracks: {m}"),
            Stop::EndOfLoad => "end of the load programme".into(),
            Stop::MaxIncrements => "maximum number of increments reached".into(),
            Stop::Cut(n) => {
                format!("the cracks separate the body into {n} pieces: the body is cut")
            }
            Stop::NoTipLeft(m) => {
                format!("no crack tip left to grow ({m}); the body is still in one piece")
            }
            Stop::CutAndFailed => {
                "the body is cut and the last cohesive elements have failed".into()
            }
        }
    }
}

/// Everything the loop carries from one iteration to the next.
struct Run<'a> {
    case: &'a Case,
    /// The case the solver is built from: `case`, or in the static modes its linear
    /// elastic version ([`quasi_static::linear_case`]).
    solve_case: Case,
    out: PathBuf,
    observer: &'a mut dyn Observer,
    /// The observer asked to stop ([`Flow::Stop`]).
    stop_asked: bool,
    /// The cracks as they grow.
    geometry: Geometry,
    /// The loop's own state between iterations.
    carry: Carry,
    /// What the run writes about itself.
    rec: Record,
    /// The run's gmsh, background writer and open history file.
    io: Io,
}

/// The loop's state between iterations, besides the geometry.
#[derive(Default)]
struct Carry {
    /// Static modes: the load factor of the last trigger.
    load_factor: Option<f64>,
    /// The cracks separate the body into pieces ([`crate::geometry::pieces`]).
    cut: bool,
    /// Displacement of the last equilibrium direction state \[m\] (taken by the advance).
    equilibrium_u: Option<Vec<f64>>,
    /// `mesh.remesh = "patch"`: the last unsplit mesh (the next patch starts from it).
    patch_raw: Option<crate::mesh::msh::RawMesh>,
    /// The nodes the last patch remesh kept (their state is copied, not interpolated).
    kept: Option<crate::mesh::patch::KeptNodes>,
    /// The surface sites the solve step chose to start new cracks at, with sigma_1 there at
    /// the trigger \[Pa\] (taken by [`Run::initiate_step`]).
    initiations: Vec<(initiation::Site, f64)>,
}

/// What the run writes about itself, as it goes.
struct Record {
    path: PathFile,
    summary: RunSummary,
    /// (time \[s\], file) of every `fields.vtu`, for `series.pvd`.
    pvd: Vec<(f64, String)>,
    started: Instant,
    /// (external work plus tool work \[J\], balance error \[-\]) at every history sample.
    balance: Vec<(f64, f64)>,
    /// (t \[s\], kinetic \[J\], strain \[J\]) every trigger check until the first trigger.
    approach: Vec<(f64, f64, f64)>,
}

/// The run's processes and open files.
struct Io {
    /// The gmsh this run meshes with (kept up between iterations).
    mesher: gmsh::Mesher,
    /// Writes the per-iteration files in the background (flushed by `finish`).
    writer: output::Writer,
    history: History,
    /// Disk space held for the final files (released by `finish`).
    reserve: output::storage::Reserve,
}

/// Run the propagation loop of `case` into `out` (created; must be empty or absent),
/// reporting nothing while it goes. See [`run_with`].
pub fn run(case: &Case, out: &Path, opts: &RunOptions) -> Result<RunSummary> {
    run_with(case, out, opts, &mut Quiet)
}

/// Run the propagation loop of `case` into `out` (created; must be empty or absent); what
/// happens on the way goes to `observer`. On an error, the finished iterations,
/// `path.json`, `history.csv` and a `summary.json` with status "failed" and the message
/// stay on disk. A signal or the observer may stop it ([`Flow::Stop`]): the summary then
/// says "interrupted", and [`resume`] goes on from the last complete iteration.
pub fn run_with(
    case: &Case,
    out: &Path,
    _opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunSummary> {
    let end_time = end_time(case)?;
    let solve_case = solve_case(case)?;
    prepare_out_dir(out)?;
    let reserve = output::storage::Reserve::claim(out)?;
    // the case as this run reads it (with any command-line override), for the report
    output::write_json(&out.join("case.json"), case)?;
    let history = History::create(&out.join("history.csv"), &history::tool_header(case))?;
    let mut r = Run::new(case, solve_case, out, observer, (history, reserve));
    let plausible = crate::case::plausibility::plausibility_warnings(case);
    for w in case_warnings(case).into_iter().chain(plausible) {
        r.warn(w);
    }
    let outcome = r.iterate(end_time, 0, None);
    r.conclude(outcome)
}

/// Go on with the interrupted or failed run in `dir` from its last complete iteration
/// (its [`checkpoint`]): the iteration that was cut short is dropped and run again, and the
/// path comes out as the uninterrupted run's.
pub fn resume(dir: &Path, observer: &mut dyn Observer) -> Result<RunSummary> {
    let cp = Checkpoint::read(dir)?;
    cp.check_tools(dir)?;
    let end_time = end_time(&cp.case)?;
    let solve_case = solve_case(&cp.case)?;
    for stale in checkpoint::iterations_from(dir, cp.next_iteration)? {
        std::fs::remove_dir_all(&stale)
            .map_err(|e| Error::io(&stale, "cannot remove the cut-short iteration", e))?;
    }
    let history = History::resume(
        &dir.join("history.csv"),
        cp.history_bytes,
        cp.history_next_time,
    )?;
    let reserve = output::storage::Reserve::claim(dir)?;
    let mut r = Run::new(&cp.case, solve_case, dir, observer, (history, reserve));
    r.geometry = cp.geometry;
    r.carry.load_factor = cp.load_factor;
    r.carry.cut = cp.cut;
    r.rec.path = cp.path;
    r.rec.summary = cp.summary;
    r.rec.summary.status = RunStatus::Running;
    r.rec.summary.reason.clear();
    r.rec
        .summary
        .notes
        .push(format!("resumed at iteration {}", cp.next_iteration));
    r.rec.pvd = cp.pvd;
    r.rec.balance = cp.balance;
    r.rec.approach = cp.approach;
    r.rec.started = Instant::now()
        .checked_sub(std::time::Duration::from_secs_f64(cp.wall_s.max(0.0)))
        .unwrap_or_else(Instant::now);
    let outcome = r.iterate(end_time, cp.next_iteration, cp.previous);
    r.conclude(outcome)
}

/// The end of the load programme, which `run` needs \[s\].
fn end_time(case: &Case) -> Result<f64> {
    case.solver.end_time.ok_or_else(|| Error::CaseValue {
        path: case.source.clone(),
        field: "solver.end_time".into(),
        message: "`run` needs the end of the load programme [s]".into(),
    })
}

/// The case the solver is built from: `case`, or in the static modes (which need
/// proportional displacement loading) its linear elastic version.
fn solve_case(case: &Case) -> Result<Case> {
    Ok(match case.solver.method {
        Method::Explicit => case.clone(),
        Method::QuasiStatic | Method::QuasiStaticCohesive => {
            quasi_static::proportional_ramp(case)?;
            quasi_static::linear_case(case)
        }
    })
}

impl<'a> Run<'a> {
    /// A run of `case` into `out` that has not started: the records empty, gmsh not yet up.
    fn new(
        case: &'a Case,
        solve_case: Case,
        out: &Path,
        observer: &'a mut dyn Observer,
        (history, reserve): (History, output::storage::Reserve),
    ) -> Run<'a> {
        Run {
            case,
            solve_case,
            out: out.to_path_buf(),
            observer,
            stop_asked: false,
            geometry: case.geometry.clone(),
            carry: Carry::default(),
            rec: Record {
                path: PathFile {
                    case: case.name.clone(),
                    cracks: vec![],
                    increments: vec![],
                },
                summary: RunSummary::new(case),
                pvd: vec![],
                started: Instant::now(),
                balance: Vec::new(),
                approach: Vec::new(),
            },
            io: Io {
                mesher: gmsh::Mesher::new(),
                writer: output::Writer::new(),
                history,
                reserve,
            },
        }
    }
}

impl Run<'_> {
    /// Report `event` to the observer, and note whether it asked to stop.
    fn report(&mut self, event: &Event<'_>) {
        if self.observer.event(event) == Flow::Stop {
            self.stop_asked = true;
        }
    }

    /// A warning: to the observer and into `summary.json`.
    fn warn(&mut self, w: String) {
        self.report(&Event::Warning(&w));
        self.rec.summary.warnings.push(w);
    }

    /// Has a signal or the observer asked to stop? The signal's number (0 for the
    /// observer).
    fn stop_requested(&self) -> Option<i32> {
        crate::interrupt::requested().or(self.stop_asked.then_some(0))
    }

    /// Close the run after the loop: the status and reason from how it ended, then the
    /// final files ([`Run::finish`]). An error of a step that the stop cut short (gmsh
    /// killed by the same Ctrl-C, say) is an interruption, not a failure.
    fn conclude(mut self, outcome: Result<Stop>) -> Result<RunSummary> {
        match (outcome, self.stop_requested()) {
            (Ok(Stop::Interrupted), Some(signo)) => {
                self.interrupted(signo, None);
                let _ = self.verdict();
                self.finish()?;
                Ok(self.rec.summary)
            }
            (Err(e), Some(signo)) => {
                self.interrupted(signo, Some(&e));
                self.finish()?;
                Ok(self.rec.summary)
            }
            (Ok(stop), _) => {
                self.rec.summary.status = RunStatus::Finished;
                self.rec.summary.reason = stop.describe();
                // a run can go to its end and still be wrong: then it is failed
                if let Some(e) = self.verdict() {
                    self.rec.summary.status = RunStatus::Failed;
                    self.rec.summary.reason = format!("{e} (the run itself: {})", stop.describe());
                    self.finish()?;
                    return Err(e);
                }
                self.finish()?;
                Ok(self.rec.summary)
            }
            (Err(e), None) => {
                self.rec.summary.status = RunStatus::Failed;
                self.rec.summary.reason = e.to_string();
                // Best effort: the error itself is what the user must see; a summary that
                // cannot be written (the same full disk, say) is said, not hidden.
                if let Err(lost) = self.finish() {
                    self.report(&Event::Warning(&format!(
                        "summary.json not written after the failure: {lost}"
                    )));
                }
                Err(e)
            }
        }
    }
}

fn prepare_out_dir(out: &Path) -> Result<()> {
    crate::output::claim::new_dir(out, "run")
}

enum Advanced {
    /// Per crack: the length added at its first point.
    Geometry(Vec<f64>),
    /// An increment would meet a crack; the message says where.
    WouldMerge(String),
}

enum SolveEnd {
    /// A signal asked to stop: the solver is between two steps, not at a trigger.
    Interrupted,
    EndOfLoad,
    AllFailed,
    /// (tip index in mesh.tips, trigger value)
    Triggered(Vec<(usize, f64)>),
}

// Advance

impl Run<'_> {
    /// The loop of paper Fig. 1: mesh, map and solve to the trigger, write, choose the
    /// direction, advance; until a [`Stop`]. An error is reported with the increment and
    /// the step it happened in ([`Run::at`]).
    ///
    /// Starts at iteration `start` with `previous` (0 and none for a new run; the
    /// checkpoint's for a resumed one), and leaves a checkpoint after every complete
    /// iteration.
    fn iterate(
        &mut self,
        end_time: f64,
        start: usize,
        mut previous: Option<Previous>,
    ) -> Result<Stop> {
        for k in start.. {
            if self.stop_requested().is_some() {
                return Ok(Stop::Interrupted);
            }
            let meshed = self.at(Stage::Mesh(k), |r| r.mesh_step(k))?;
            let mut solver = self.at(Stage::Setup(k), |r| r.solver_step(&meshed.mesh))?;
            let end =
                self.solve_to_trigger(k, previous.take(), &meshed.mesh, &mut solver, end_time)?;
            if matches!(end, SolveEnd::Interrupted) {
                // not at a trigger: nothing of this iteration but its mesh is written
                return Ok(Stop::Interrupted);
            }
            self.at(Stage::Write(k), |r| r.write_step(k, &meshed, &solver))?;
            let tips = match end {
                SolveEnd::Interrupted => return Ok(Stop::Interrupted),
                SolveEnd::EndOfLoad => return Ok(Stop::EndOfLoad),
                SolveEnd::AllFailed => return Ok(Stop::CutAndFailed),
                SolveEnd::Triggered(tips) => tips,
            };
            if self.rec.summary.increments >= self.case.propagation.max_increments {
                return Ok(Stop::MaxIncrements);
            }
            let dirs = self.at(Stage::Direction(solver.time()), |r| {
                r.direction_step(&meshed.mesh, &solver, &tips)
            })?;
            let shifts = match self.at(Stage::Advance, |r| {
                r.advance_step(k, &mut solver, &meshed.mesh, &tips, &dirs)
            })? {
                Advanced::Geometry(shifts) => shifts,
                Advanced::WouldMerge(m) => return Ok(Stop::WouldMerge(m)),
            };
            self.at(Stage::Advance, |r| r.initiate_step(k, &solver))?;
            if self.case.solver.method != Method::QuasiStatic {
                previous = Some(Previous {
                    energies: solver.energies(),
                    state: solver.state()?,
                    mesh: meshed.mesh,
                    s_shift: shifts,
                });
            }
            self.at(Stage::Write(k), |r| {
                r.checkpoint_step(k + 1, previous.as_ref())
            })?;
            if self.stops_when_cut() {
                // Mesh the cut body once more so that its final geometry is on disk.
                self.at(Stage::Mesh(k + 1), |r| r.mesh_step(k + 1))?;
                self.rec.summary.iterations = k + 2;
                return Ok(Stop::Cut(geometry::pieces(&self.geometry)));
            }
            if let Some(mouths) = self.no_tip_left() {
                self.at(Stage::Mesh(k + 1), |r| r.mesh_step(k + 1))?;
                self.rec.summary.iterations = k + 2;
                return Ok(Stop::NoTipLeft(mouths));
            }
        }
        unreachable!("the loop over iterations only ends by returning")
    }

    /// Run `step`; an error comes back as [`Error::Propagation`] with the increment reached
    /// and `stage`, its source kept.
    fn at<T>(&mut self, stage: Stage, step: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        step(self).map_err(|source| Error::Propagation {
            increment: self.rec.summary.increments,
            stage,
            source: Box::new(source),
        })
    }

    /// Set up: the solver on the new mesh (the case's, or its linear version in the static
    /// modes); records its time step.
    fn solver_step(&mut self, mesh: &Mesh) -> Result<Solver> {
        let solver = Solver::new(mesh, &self.solve_case)?;
        self.rec.summary.time_step_s.push(solver.dt());
        Ok(solver)
    }

    /// Map and solve, by the case's method: reads the previous iteration's state (none on
    /// iteration 0); leaves `solver` at the trigger (or the end of the load programme) and
    /// says which tips triggered.
    fn solve_to_trigger(
        &mut self,
        k: usize,
        previous: Option<Previous>,
        mesh: &Mesh,
        solver: &mut Solver,
        end_time: f64,
    ) -> Result<SolveEnd> {
        let method = self.case.solver.method;
        match method {
            Method::Explicit => {
                match previous {
                    Some(prev) => {
                        self.at(Stage::Map(k), |r| r.map_step(k, &prev, mesh, solver))?;
                        if self.case.solver.bridge {
                            self.at(Stage::Solve(method), |r| {
                                r.bridge_step(mesh, solver, end_time)
                            })?;
                        }
                    }
                    None => self.at(Stage::StaticStart, |r| {
                        r.static_start_step(mesh, solver, end_time)
                    })?,
                }
                self.at(Stage::Solve(method), |r| {
                    r.solve_step(mesh, solver, end_time)
                })
            }
            Method::QuasiStatic => self.at(Stage::Solve(method), |r| {
                r.static_solve_step(mesh, solver, end_time)
            }),
            Method::QuasiStaticCohesive => {
                let floor = match previous {
                    Some(prev) => self.at(Stage::Map(k), |_| map_history(&prev, mesh))?,
                    None => solver.state()?.cohesive_delta_max,
                };
                self.at(Stage::Solve(method), |r| {
                    r.secant_solve_step(mesh, solver, end_time, floor)
                })
            }
        }
    }

    /// Mark the summary interrupted by `signo`: where the run was, and the error of the step
    /// the stop cut short, if one failed because of it.
    fn interrupted(&mut self, signo: i32, cut_short: Option<&Error>) {
        let s = &mut self.rec.summary;
        s.status = RunStatus::Interrupted;
        s.reason = format!(
            "stopped by {} in iteration {} (every iteration before it is complete on disk){}",
            crate::interrupt::signal_name(signo),
            s.iterations,
            cut_short
                .map(|e| format!("; the step cut short: {e}"))
                .unwrap_or_default()
        );
    }

    /// Has every tip ended (on the boundary, a hole or a crack) or arrested, the body still
    /// in one piece? Then nothing can grow: the mouths, said as "crack 0 end on hole 1, ...".
    fn no_tip_left(&self) -> Option<String> {
        let g = &self.geometry;
        let tips = g
            .cracks
            .iter()
            .any(|c| c.start == CrackEnd::Tip || c.end == CrackEnd::Tip);
        // with initiation a new crack may still start from a surface
        if tips || self.carry.cut || self.case.initiation.is_some() {
            return None;
        }
        let said: Vec<String> = geometry::mouths(g)
            .iter()
            .map(|(c, end, on)| format!("crack {c} {} on {on}", ["start", "end"][*end]))
            .collect();
        Some(said.join(", "))
    }

    /// Does the run end now that the cracks separate the body? With
    /// `propagation.on_cut = "stop"`, and always in the static modes: there the faces are free
    /// (LEFM), so a cut body has nothing left to fail, or the pieces would hang on the
    /// cohesive springs alone (K_b singular).
    fn stops_when_cut(&self) -> bool {
        self.carry.cut
            && (self.case.propagation.on_cut == OnCut::Stop || self.case.solver.method.is_static())
    }

    /// Mesh: reads the current geometry (and with `mesh.remesh = "patch"` the previous
    /// unsplit mesh, [`crate::mesh::patch`]); writes `iter_kkk/mesh.*` (the tools drawn where
    /// they were at the last trigger, the time of the state mapped onto this mesh), records
    /// the mesh in `summary.json` `meshes`.
    fn mesh_step(&mut self, k: usize) -> Result<Meshed> {
        let t0 = Instant::now();
        let time = self.rec.pvd.last().map_or(0.0, |(t, _)| *t);
        let patch = self.case.mesh.remesh == crate::case::Remesh::Patch;
        if patch && self.carry.patch_raw.is_none() && k > 0 {
            let prev = iteration::iteration_dir(&self.out, k - 1);
            self.carry.patch_raw = crate::mesh::patch::read_previous(&prev)?;
        }
        let r = crate::mesh::patch::mesh_iteration(
            &mut self.io.mesher,
            &mut self.io.writer,
            self.case,
            &self.geometry,
            &iteration::iteration_dir(&self.out, k),
            k,
            self.carry.patch_raw.as_ref(),
            time,
        )?;
        self.carry.patch_raw = patch.then_some(r.raw);
        self.carry.kept = r.kept;
        self.rec.summary.meshes.push(r.record);
        self.rec.summary.wall_s.meshing += t0.elapsed().as_secs_f64();
        Ok(r.meshed)
    }
}
