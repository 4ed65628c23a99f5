//! `history.csv`: the load-point response and the energies, sampled as the run goes; and the
//! energy-balance figures read from it.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::Run;
use crate::case::Case;
use crate::error::{Error, Result};
use crate::solve::explicit::{Energies, Solver};

/// The balance error counts once the external work exceeds this fraction of the largest
/// external work of the run (before that it is a ratio of round-off terms) \[-\].
pub const BALANCE_FLOOR: f64 = 0.05;

/// Largest balance error over the samples whose external work is at least
/// [`BALANCE_FLOOR`] x the largest of the run.
pub(super) fn max_balance_error(samples: &[(f64, f64)]) -> f64 {
    let peak = samples.iter().map(|s| s.0).fold(0.0, f64::max);
    samples
        .iter()
        .filter(|s| s.0 >= BALANCE_FLOOR * peak && peak > 0.0)
        .map(|s| s.1)
        .fold(0.0, f64::max)
}

/// Load-point displacement and reaction of the first displacement load \[m\], \[N\].
/// The load-point reaction \[N\] of the displacement `u` \[m\] held still at the solver's
/// time: reads and writes `solver`, which is put back to its own state afterwards (its
/// forces, accelerations and cohesive history recomputed from it, as after mapping). The
/// reaction is the internal force on the loaded boundary (plus its mass times the
/// programme's acceleration, which vanishes after the ramp).
pub(super) fn static_load_force(case: &Case, solver: &mut Solver, u: Vec<f64>) -> Result<f64> {
    let own = solver.state()?;
    let mut held = own.clone();
    held.u = u;
    held.v.iter_mut().for_each(|v| *v = 0.0);
    solver.set_state(&held)?;
    let f = load_point(case, solver).1;
    solver.set_state(&own)?;
    Ok(f)
}

pub(super) fn load_point(case: &Case, solver: &Solver) -> (f64, f64) {
    use crate::case::Load;
    for l in &case.loads {
        if let Load::Displacement {
            boundary,
            component,
            velocity,
            ramp_time,
        } = l
        {
            let u = velocity * crate::case::ramp_displacement(solver.time(), *ramp_time);
            let f = solver
                .reactions()
                .iter()
                .find(|(n, _)| n == boundary)
                .map(|(_, r)| r[component.index()])
                .unwrap_or(0.0);
            return (u, f);
        }
    }
    (0.0, 0.0)
}

pub(super) struct HistoryRow {
    pub(super) time: f64,
    pub(super) load_displacement: f64,
    pub(super) load_force: f64,
    pub(super) energies: Energies,
    pub(super) crack_length: f64,
    /// Per tool of the case: [`ToolSample`].
    pub(super) tools: Vec<ToolSample>,
}

/// One tool at a history sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ToolSample {
    /// Insertion depth: the offset along the tool's axis, o . a \[m\].
    pub(super) depth: f64,
    /// Offset from the start position \[m\].
    pub(super) offset: [f64; 2],
    /// Force the tool exerts on the body along its axis (the insertion force, positive
    /// when the body resists) and across it (positive to the axis's left) \[N\].
    pub(super) axial: f64,
    pub(super) lateral: f64,
}

impl HistoryRow {
    pub(super) fn sample(case: &Case, s: &Solver, crack_length: f64) -> HistoryRow {
        let (u, f) = load_point(case, s);
        HistoryRow {
            time: s.time(),
            load_displacement: u,
            load_force: f,
            energies: s.energies(),
            crack_length,
            tools: tool_samples(case, s),
        }
    }
}

/// Per tool of `case`: its depth, offset and force resolved on its axis (`a`) and the
/// axis's left (`l = (-a_y, a_x)`), from the solver's last step.
pub(super) fn tool_samples(case: &Case, s: &Solver) -> Vec<ToolSample> {
    let offsets = s.tool_offsets();
    case.tools
        .iter()
        .zip(offsets.iter().zip(s.tool_forces()))
        .map(|(t, (o, f))| {
            let a = t.axis;
            ToolSample {
                depth: o[0] * a[0] + o[1] * a[1],
                offset: *o,
                axial: f[0] * a[0] + f[1] * a[1],
                lateral: -f[0] * a[1] + f[1] * a[0],
            }
        })
        .collect()
}

/// The columns `history.csv` appends after [`HISTORY_HEADER`] for a case with tools (none
/// without): the tools' work and the friction dissipation, then per tool (its name first)
/// depth, offset, axial and lateral force.
pub(super) fn tool_header(case: &Case) -> String {
    if case.tools.is_empty() {
        return String::new();
    }
    let mut h = String::from(",tool_work_j,friction_dissipated_j,contact_stored_j");
    for t in &case.tools {
        let n = &t.name;
        h.push_str(&format!(
            ",{n}_depth_m,{n}_x_m,{n}_y_m,{n}_axial_force_n,{n}_lateral_force_n"
        ));
    }
    h
}

/// `history.csv`, written as the run goes (buffered, flushed at each iteration's end).
pub(super) struct History {
    pub(super) path: PathBuf,
    pub(super) file: std::io::BufWriter<std::fs::File>,
    pub(super) next_time: f64,
    /// Bytes written so far (the file's length once flushed).
    pub(super) bytes: u64,
}

/// The header line of `history.csv` (units in the names).
const HISTORY_HEADER: &str = "time_s,load_displacement_m,load_force_n,external_work_j,strain_energy_j,kinetic_energy_j,cohesive_dissipated_j,damping_work_j,energy_balance_error,crack_length_m";

impl History {
    /// A new history with the header line, `extra` (the tool columns, [`tool_header`])
    /// appended to it.
    pub(super) fn create(path: &Path, extra: &str) -> Result<History> {
        let f = std::fs::File::create(path).map_err(|e| Error::io(path, "cannot create", e))?;
        let mut h = History {
            path: path.to_path_buf(),
            file: std::io::BufWriter::new(f),
            next_time: 0.0,
            bytes: 0,
        };
        h.line(format_args!("{HISTORY_HEADER}{extra}"))?;
        Ok(h)
    }

    /// Reopen the history of a run being resumed, cut back to the `bytes` a checkpoint
    /// recorded (the rows after it belong to the iteration the interruption cut short).
    pub(super) fn resume(path: &Path, bytes: u64, next_time: f64) -> Result<History> {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, "cannot open to resume", e))?;
        let len = f
            .metadata()
            .map_err(|e| Error::io(path, "cannot read the length of", e))?
            .len();
        if len < bytes {
            return Err(Error::Usage(format!(
                "{} holds {len} bytes, fewer than the {bytes} the checkpoint recorded: the run \
                 folder was changed since; start the run again",
                path.display()
            )));
        }
        f.set_len(bytes)
            .map_err(|e| Error::io(path, "cannot cut back", e))?;
        let mut file = std::io::BufWriter::new(f);
        std::io::Seek::seek(&mut file, std::io::SeekFrom::Start(bytes))
            .map_err(|e| Error::io(path, "cannot seek in", e))?;
        Ok(History {
            path: path.to_path_buf(),
            file,
            next_time,
            bytes,
        })
    }

    /// Write one line, counting its bytes.
    fn line(&mut self, args: std::fmt::Arguments<'_>) -> Result<()> {
        let text = format!("{args}\n");
        self.file
            .write_all(text.as_bytes())
            .map_err(|e| Error::io(&self.path, "cannot write", e))?;
        self.bytes += text.len() as u64;
        Ok(())
    }

    pub(super) fn write(&mut self, r: &HistoryRow, interval: f64) -> Result<()> {
        let e = &r.energies;
        let mut tools = String::new();
        if !r.tools.is_empty() {
            tools = format!(
                ",{:e},{:e},{:e}",
                e.tool_work, e.friction_dissipated, e.contact_stored
            );
            for t in &r.tools {
                tools.push_str(&format!(
                    ",{:e},{:e},{:e},{:e},{:e}",
                    t.depth, t.offset[0], t.offset[1], t.axial, t.lateral
                ));
            }
        }
        self.line(format_args!(
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}{tools}",
            r.time,
            r.load_displacement,
            r.load_force,
            e.external_work,
            e.strain,
            e.kinetic,
            e.cohesive_dissipated,
            e.damping_work,
            e.balance_error,
            r.crack_length
        ))?;
        self.next_time = r.time + interval;
        Ok(())
    }

    pub(super) fn flush(&mut self) -> Result<()> {
        self.file
            .flush()
            .map_err(|e| Error::io(&self.path, "cannot write", e))
    }
}

impl Run<'_> {
    /// The history row of a static state (one per increment) and the summary figures it
    /// updates; adds the solve's wall time since `t0`.
    pub(super) fn static_row(&mut self, solver: &Solver, t0: Instant) -> Result<()> {
        let crack_length: f64 = self.geometry.cracks.iter().map(|c| c.length()).sum();
        let row = HistoryRow::sample(self.case, solver, crack_length);
        self.rec.summary.peak_load_n = self.rec.summary.peak_load_n.max(row.load_force.abs());
        self.rec.balance.push((
            row.energies.external_work + row.energies.tool_work,
            row.energies.balance_error,
        ));
        self.io.history.write(&row, 0.0)?;
        self.rec.summary.max_energy_balance_error = max_balance_error(&self.rec.balance);
        self.rec.summary.solver_steps = solver.steps();
        self.rec.summary.wall_s.solving += t0.elapsed().as_secs_f64();
        Ok(())
    }
}
