//! Progress on the terminal for `run` and `sweep` (indicatif), and the per-increment lines.
//!
//! ```text
//!                      stderr a terminal         stderr a file or a pipe
//!   (default)          bar                       one line per increment / run
//!   --verbose          bar and the lines         the lines
//!   --quiet            nothing but warnings      nothing but warnings
//! ```
//!
//! The bar is drawn on stderr only, never on stdout (whose lines a script reads), and only
//! when stderr is a terminal, so piped or logged output stays clean. Nothing here can stop a
//! run: indicatif ignores a failed write, and the lines go through `err!`, which does too
//! (a closed stderr loses the progress, not the computation).

use std::io::IsTerminal as _;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tearpath::propagate::{Event, Flow, Observer};
use tearpath::studies::sweep::SweepProgress;

/// How much `run` and `sweep` say while they work (`--quiet`, `--verbose`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Verbosity {
    pub quiet: bool,
    pub verbose: bool,
}

impl Verbosity {
    /// Draw a bar: stderr is a terminal and not `--quiet`.
    fn bar(self) -> bool {
        !self.quiet && std::io::stderr().is_terminal()
    }

    /// Print a line per increment (or per run of a sweep): `--verbose`, or stderr is not a
    /// terminal; never with `--quiet`.
    fn lines(self) -> bool {
        !self.quiet && (self.verbose || !std::io::stderr().is_terminal())
    }
}

/// Steps of the bar over the load programme: per mille of its end time.
const STEPS: u64 = 1000;

/// A bar on stderr of `len` steps, or none (see [`Verbosity`]).
fn new_bar(v: Verbosity, len: u64, template: &str) -> Option<ProgressBar> {
    if !v.bar() {
        return None;
    }
    let style = ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    bar.set_style(style);
    bar.enable_steady_tick(Duration::from_millis(250));
    Some(bar)
}

/// Print `line` on stderr above the bar (or plainly when there is none).
fn say(bar: &Option<ProgressBar>, line: &str) {
    match bar {
        Some(b) => b.suspend(|| err!("{line}")),
        None => err!("{line}"),
    }
}

/// The observer of `tearpath run`: the bar over the load programme's time (with the
/// iteration, the increments, the crack's growth and indicatif's ETA), the per-increment
/// lines, the warnings.
pub struct RunProgress {
    v: Verbosity,
    bar: Option<ProgressBar>,
    /// End of the load programme \[s\] (the bar's 100%); None: the bar counts increments.
    end_time: Option<f64>,
    increments: usize,
    /// Length the cracks grew in this run \[m\].
    grown: f64,
    iteration: usize,
    triangles: usize,
}

impl RunProgress {
    pub fn new(v: Verbosity, end_time: Option<f64>) -> RunProgress {
        let bar = new_bar(
            v,
            STEPS,
            "{spinner} {elapsed_precise} [{bar:30}] {percent:>3}% of the load programme  {msg}  ETA {eta}",
        );
        RunProgress {
            v,
            bar,
            end_time: end_time.filter(|t| *t > 0.0),
            increments: 0,
            grown: 0.0,
            iteration: 0,
            triangles: 0,
        }
    }

    /// Move the bar to the programme's time `t` \[s\] and refresh its message.
    fn update(&self, t: Option<f64>) {
        let Some(bar) = &self.bar else { return };
        if let (Some(t), Some(end)) = (t, self.end_time) {
            bar.set_position(((t / end).clamp(0.0, 1.0) * STEPS as f64) as u64);
        }
        bar.set_message(format!(
            "iteration {} ({} triangles), {} increment(s), cracks +{:.2} mm",
            self.iteration,
            self.triangles,
            self.increments,
            1e3 * self.grown
        ));
    }

    /// Take the bar off the terminal (before the closing lines).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Observer for RunProgress {
    fn event(&mut self, event: &Event<'_>) -> Flow {
        let lines = self.v.lines();
        match *event {
            Event::Warning(w) => say(&self.bar, &format!("warning: {w}")),
            Event::StaticStart { time, fraction } => {
                if lines {
                    say(
                        &self.bar,
                        &format!(
                            "static start at t = {time:.4e} s ({:.0}% of the trigger stress)",
                            100.0 * fraction
                        ),
                    );
                }
                self.update(Some(time));
            }
            Event::Meshed {
                iteration,
                nodes,
                triangles,
                dt,
            } => {
                if lines && iteration == 0 {
                    say(
                        &self.bar,
                        &format!(
                            "iteration 0: {nodes} nodes, {triangles} triangles, dt = {dt:.3e} s"
                        ),
                    );
                }
                self.iteration = iteration;
                self.triangles = triangles;
                self.update(None);
            }
            Event::Increment {
                count,
                record: r,
                new_tip,
            } => {
                self.increments = count;
                self.grown += (new_tip[0] - r.tip[0]).hypot(new_tip[1] - r.tip[1]);
                if lines {
                    say(
                        &self.bar,
                        &format!(
                            "increment {count:>3}  t = {:.4e} s  load u = {:+.4e} m  F = {:+.4e} N  tip ({:.4e}, {:.4e}) m  theta_P = {:+6.2} deg{}",
                            r.time,
                            r.load_displacement,
                            r.load_force,
                            new_tip[0],
                            new_tip[1],
                            r.theta_p_deg,
                            if r.cut { "  (ended on the boundary)" } else { "" }
                        ),
                    );
                }
                self.update(Some(r.time));
            }
        }
        Flow::Continue
    }
}

/// The progress of `tearpath sweep`: a bar over the runs of the first round, a line per
/// run. Called from the sweep's worker threads (indicatif's bar is shared safely).
pub struct SweepBar {
    v: Verbosity,
    bar: Option<ProgressBar>,
}

impl SweepBar {
    pub fn new(v: Verbosity) -> SweepBar {
        SweepBar {
            v,
            bar: new_bar(
                v,
                0,
                "{spinner} {elapsed_precise} [{bar:30}] {pos}/{len} runs  {msg}  ETA {eta}",
            ),
        }
    }

    pub fn event(&self, p: SweepProgress<'_>) {
        let lines = self.v.lines();
        match p {
            SweepProgress::Started {
                runs,
                case,
                workers,
                out,
            } => {
                if let Some(b) = &self.bar {
                    b.set_length(runs as u64);
                }
                if !self.v.quiet {
                    say(
                        &self.bar,
                        &format!(
                            "sweep: {runs} runs of {case} on {workers} worker(s) into {}",
                            out.display()
                        ),
                    );
                }
            }
            SweepProgress::RunDone { done, total, run } => {
                if lines {
                    say(
                        &self.bar,
                        &format!(
                            "  [{done}/{total}] {}: {} ({}), {} increments, {:.1} s",
                            run.id, run.status, run.reason, run.increments, run.wall_s
                        ),
                    );
                }
                if let Some(b) = &self.bar {
                    b.set_position(done as u64);
                    b.set_message(format!("last: {} ({})", run.id, run.status));
                }
            }
            SweepProgress::Round { round, rounds } => {
                if let Some(b) = &self.bar {
                    b.set_message(format!("round {round} of {rounds} (wall times only)"));
                }
                if lines {
                    say(
                        &self.bar,
                        &format!("sweep: round {round} of {rounds} (wall times only)"),
                    );
                }
            }
        }
    }

    /// Take the bar off the terminal (before the table).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
