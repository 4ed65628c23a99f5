//! `tearpath run`: the propagation loop, with its events printed on stderr and its summary
//! on stdout.

use std::path::Path;

use tearpath::case::{Case, Method};
use tearpath::propagate::{self, RunOptions, RunStatus, RunSummary};
use tearpath::Result;

use super::progress::{RunProgress, Verbosity};

/// `tearpath run CASE.json --out DIR [--method M]`: `method` overrides `solver.method`.
/// Exit code 0 when the run finished, 128 + signo when a signal stopped it.
pub fn run(case_path: &Path, out: &Path, method: Option<Method>, v: Verbosity) -> Result<i32> {
    let mut case = Case::from_file(case_path)?;
    if let Some(m) = method {
        case.solver.method = m;
    }
    tearpath::mesh::gmsh::gmsh_version()?;
    let mut progress = RunProgress::new(v, case.solver.end_time);
    let summary = propagate::run_with(&case, out, &RunOptions::default(), &mut progress);
    progress.finish();
    Ok(close(&summary?, out))
}

/// `tearpath run --resume DIR`: go on with the interrupted or failed run in DIR.
pub fn resume(dir: &Path, v: Verbosity) -> Result<i32> {
    tearpath::mesh::gmsh::gmsh_version()?;
    let end_time = tearpath::output::report::RunFiles::read(dir)
        .case
        .and_then(|c| c.solver.end_time);
    let mut progress = RunProgress::new(v, end_time);
    let summary = propagate::resume(dir, &mut progress);
    progress.finish();
    Ok(close(&summary?, dir))
}

/// `tearpath report DIR`: rebuild the report.html of a run or a sweep folder.
pub fn report(dir: &Path) -> Result<()> {
    let file = tearpath::output::report::write_report(dir)?;
    out!("wrote {}", file.display());
    Ok(())
}

/// Print the closing lines; the exit code: 0 when the run finished, 128 + signo when a
/// signal stopped it.
fn close(summary: &RunSummary, out: &Path) -> i32 {
    out!("{}", closing_line(summary));
    out!("wrote {}", out.display());
    let report = out.join(tearpath::output::report::REPORT);
    if report.is_file() {
        out!("report: {}", report.display());
    }
    match (summary.status, tearpath::interrupt::requested()) {
        (RunStatus::Interrupted, Some(signo)) => tearpath::interrupt::exit_code(signo),
        _ => 0,
    }
}

/// The line that closes a run: status, why it stopped, the headline figures.
fn closing_line(s: &RunSummary) -> String {
    let static_peak = s
        .peak_static_load_n
        .map(|f| format!(" ({f:.4e} N on the equilibrium states)"))
        .unwrap_or_default();
    format!(
        "{}: {} after {} increment(s), crack length {:.4e} m, peak load {:.4e} N{static_peak}, energy balance error {:.2}%, wall {:.1} s",
        s.status,
        s.reason,
        s.increments,
        s.crack_length_m,
        s.peak_load_n,
        100.0 * s.energy_balance_error,
        s.wall_s.total
    )
}
