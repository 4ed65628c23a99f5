//! `tearpath run`: the propagation loop, with its events printed on stderr and its summary
//! on stdout.

use std::path::Path;

use tearpath::case::{Case, Method};
use tearpath::propagate::{self, Event, Flow, Observer, RunOptions, RunStatus, RunSummary};
use tearpath::Result;

/// `tearpath run CASE.json --out DIR [--method M]`: `method` overrides `solver.method`.
/// Exit code 0 when the run finished, 128 + signo when a signal stopped it.
pub fn run(case_path: &Path, out: &Path, method: Option<Method>) -> Result<i32> {
    let mut case = Case::from_file(case_path)?;
    if let Some(m) = method {
        case.solver.method = m;
    }
    tearpath::mesh::gmsh::gmsh_version()?;
    let summary = propagate::run_with(&case, out, &RunOptions::default(), &mut Lines)?;
    Ok(close(&summary, out))
}

/// `tearpath run --resume DIR`: go on with the interrupted or failed run in DIR.
pub fn resume(dir: &Path) -> Result<i32> {
    tearpath::mesh::gmsh::gmsh_version()?;
    let summary = propagate::resume(dir, &mut Lines)?;
    Ok(close(&summary, dir))
}

/// Print the closing lines; the exit code: 0 when the run finished, 128 + signo when a
/// signal stopped it.
fn close(summary: &RunSummary, out: &Path) -> i32 {
    out!("{}", closing_line(summary));
    out!("wrote {}", out.display());
    match (summary.status, tearpath::interrupt::requested()) {
        (RunStatus::Interrupted, Some(signo)) => tearpath::interrupt::exit_code(signo),
        _ => 0,
    }
}

/// One line on stderr per event worth a line.
struct Lines;

impl Observer for Lines {
    fn event(&mut self, event: &Event<'_>) -> Flow {
        match *event {
            Event::Warning(w) => err!("warning: {w}"),
            Event::StaticStart { time, fraction } => err!(
                "static start at t = {time:.4e} s ({:.0}% of the trigger stress)",
                100.0 * fraction
            ),
            Event::Meshed {
                iteration: 0,
                nodes,
                triangles,
                dt,
            } => err!("iteration 0: {nodes} nodes, {triangles} triangles, dt = {dt:.3e} s"),
            Event::Meshed { .. } => {}
            Event::Increment {
                count,
                record: r,
                new_tip,
            } => err!(
                "increment {count:>3}  t = {:.4e} s  load u = {:+.4e} m  F = {:+.4e} N  tip ({:.4e}, {:.4e}) m  theta_P = {:+6.2} deg{}",
                r.time,
                r.load_displacement,
                r.load_force,
                new_tip[0],
                new_tip[1],
                r.theta_p_deg,
                if r.cut { "  (ended on the boundary)" } else { "" }
            ),
        }
        Flow::Continue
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
