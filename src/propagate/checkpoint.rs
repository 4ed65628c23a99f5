//! `DIR/checkpoint.json`: everything the loop needs to go on after its last complete
//! iteration, so that `tearpath run --resume DIR` continues an interrupted or failed run and
//! gets the path the uninterrupted run gets.
//!
//! ```text
//!   iteration k: mesh, map, solve, write, direction, advance ──► checkpoint after k
//!                                                                  (queued on the writer,
//!                                                                   after k's own files)
//!   resume: read checkpoint ──► drop iter_(k+1).. (the cut-short iteration's files)
//!           ──► history.csv cut back to the checkpoint's length ──► iteration k + 1
//! ```
//!
//! What it holds is the loop's whole state between iterations: the typed case (the run's
//! own, method override included), the cracks, the previous iteration's mesh and solver
//! state (what the map step reads), the loop's carry, and the records written so far. Every
//! number goes through JSON exactly (serde_json with `float_roundtrip`): a resumed run does
//! the same arithmetic as the uninterrupted one. Written atomically (temporary file, rename);
//! the history file is flushed first, so the length the checkpoint names is on disk.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::map::Previous;
use super::records::{PathFile, RunStatus, RunSummary};
use crate::case::{Case, Geometry};
use crate::error::{Error, Result};

/// Name of the checkpoint in a run's folder.
pub const CHECKPOINT: &str = "checkpoint.json";

/// Version of the checkpoint's layout; a checkpoint of another version is refused.
const FORMAT: u32 = 1;

/// The loop's state after a complete iteration (see the module doc).
#[derive(Serialize, Deserialize)]
pub(super) struct Checkpoint {
    pub(super) format: u32,
    /// The case the run was started with (validated; `--method` applied).
    pub(super) case: Case,
    /// The iteration the resumed run starts with.
    pub(super) next_iteration: usize,
    pub(super) geometry: Geometry,
    pub(super) previous: Option<Previous>,
    pub(super) load_factor: Option<f64>,
    pub(super) cut: bool,
    pub(super) path: PathFile,
    pub(super) summary: RunSummary,
    pub(super) pvd: Vec<(f64, String)>,
    pub(super) balance: Vec<(f64, f64)>,
    pub(super) approach: Vec<(f64, f64, f64)>,
    /// Bytes of `history.csv` written (and flushed) at the checkpoint.
    pub(super) history_bytes: u64,
    /// Time of the next history sample \[s\].
    pub(super) history_next_time: f64,
    /// Wall time of the run so far \[s\].
    pub(super) wall_s: f64,
    /// Per tool of the case: its name and offset from the start position at the time of
    /// `previous` \[m\] (the tool's state: it moves on from there). Empty without tools or
    /// before the first solve; absent in older checkpoints.
    #[serde(default)]
    pub(super) tools: Vec<(String, [f64; 2])>,
}

/// The tools' positions at the time of `previous` (see [`Checkpoint::tools`]).
pub(super) fn tool_positions(case: &Case, previous: Option<&Previous>) -> Vec<(String, [f64; 2])> {
    let Some(p) = previous else {
        return Vec::new();
    };
    case.tools
        .iter()
        .map(|t| (t.name.clone(), t.motion.offset(p.state.time)))
        .collect()
}

impl Checkpoint {
    /// The tools where the checkpoint left them are where their motion puts them at the
    /// resumed time (the motion is a function of time, so the resumed run moves them on
    /// exactly); an error if the checkpoint's record disagrees (an edited checkpoint).
    pub(super) fn check_tools(&self, dir: &Path) -> Result<()> {
        let now = tool_positions(&self.case, self.previous.as_ref());
        if !self.tools.is_empty() && self.tools != now {
            return Err(Error::PathFile {
                path: dir.join(CHECKPOINT),
                message: format!(
                    "the tool positions it records ({:?}) are not where the tools' motion puts them at its time ({now:?})",
                    self.tools
                ),
            });
        }
        Ok(())
    }
}

impl Checkpoint {
    pub(super) fn format() -> u32 {
        FORMAT
    }

    /// Read the checkpoint of the run in `dir`, refusing a run that has nothing to resume.
    pub(super) fn read(dir: &Path) -> Result<Checkpoint> {
        let path = dir.join(CHECKPOINT);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                Error::Usage(format!(
                    "{} has no {CHECKPOINT}: it is not a tearpath run folder, or the run stopped \
                     before its first iteration was complete (start it again instead)",
                    dir.display()
                ))
            } else {
                Error::io(&path, "cannot read", e)
            }
        })?;
        let cp: Checkpoint = serde_json::from_str(&text).map_err(|e| Error::PathFile {
            path: path.clone(),
            message: format!("not a readable checkpoint: {e}"),
        })?;
        if cp.format != FORMAT {
            return Err(Error::PathFile {
                path,
                message: format!(
                    "checkpoint format {} is not this tearpath's ({FORMAT})",
                    cp.format
                ),
            });
        }
        if let Some(status) = summary_status(dir) {
            if status == RunStatus::Finished {
                return Err(Error::Usage(format!(
                    "the run in {} finished: there is nothing to resume",
                    dir.display()
                )));
            }
        }
        Ok(cp)
    }
}

/// The status in `dir/summary.json`, if it can be read.
fn summary_status(dir: &Path) -> Option<RunStatus> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    serde_json::from_str::<RunSummary>(&text)
        .ok()
        .map(|s| s.status)
}

/// The iteration folders of `dir` numbered `from` and above (those of an iteration the
/// interruption cut short, and any after it).
pub(super) fn iterations_from(dir: &Path, from: usize) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let entries =
        std::fs::read_dir(dir).map_err(|e| Error::io(dir, "cannot read the run folder", e))?;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(k) = name
            .to_str()
            .and_then(|n| n.strip_prefix("iter_"))
            .and_then(|n| n.parse::<usize>().ok())
        else {
            continue;
        };
        if k >= from {
            found.push(entry.path());
        }
    }
    found.sort();
    Ok(found)
}
