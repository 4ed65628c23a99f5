//! `DIR/report.html`: one self-contained page about a run (finished, failed or
//! interrupted), built only from the files the run left in DIR, so `tearpath report DIR`
//! rebuilds it at any time; a sweep's page ([`sweep`]) likewise from its folder.
//!
//! ```text
//!   DIR/{summary.json, path.json, history.csv, case.json, iter_kkk/mesh.*}
//!        │ data.rs (each file optional, unknown fields kept)
//!        ▼
//!   sections.rs ── charts.rs (x-y charts, output::svg)   strip.rs (final mesh, iteration slider)
//!        │                                               drawing.rs (mesh, cracks, loads, tools)
//!        ▼
//!   page.rs: inline CSS, inline SVG, one inline script ─► DIR/report.html
//! ```
//!
//! Size: the iteration frames share [`strip::FRAMES_BUDGET`] bytes and each chart series at
//! most [`charts::MAX_POINTS`] points, so a page stays under [`PAGE_LIMIT`] bytes for runs
//! of the paper's size (the beam's report: see `docs/outputs.md`).
//!
//! Where later work plugs in: a tool's force against depth ([`charts::tool_force`], from
//! `history.csv` tool columns `<name>_depth_m`, `<name>_axial_force_n`, `<name>_lateral_force_n`), tool outlines
//! ([`drawing::tools`], from the case's `tools`), and any number recorded per increment
//! (K_I, K_II, T: [`charts::recorded`] charts every numeric field of the increment records
//! that the other charts do not show).

pub mod charts;
pub mod data;
pub mod drawing;
pub mod page;
pub mod sections;
pub mod strip;
pub mod sweep;

use std::path::{Path, PathBuf};

use crate::error::Result;

pub use data::RunFiles;

/// The report's file name in the run folder.
pub const REPORT: &str = "report.html";

/// The size a run report is kept under for the paper's cases \[bytes\] (stated, and checked
/// by the tests on both cases).
pub const PAGE_LIMIT: usize = 5_000_000;

/// The report of the run in `dir`, as HTML text.
pub fn run_report(dir: &Path) -> String {
    let run = RunFiles::read(dir);
    let mut p = page::Page::default();
    p.section("summary", "Summary", &sections::summary(&run));
    p.section("warnings", "Warnings and notes", &sections::warnings(&run));
    p.section("path", "Path", &sections::path_figure(&run));
    p.section("iterations", "Iterations", &sections::iterations(&run));
    p.section("loads", "Load", &sections::loads(&run));
    p.section("energies", "Energies", &sections::energies(&run));
    p.section("directions", "Directions", &sections::directions(&run));
    p.section("wall", "Wall time", &sections::wall(&run));
    p.section("settings", "Settings", &sections::settings(&run));
    p.section("files", "Files", &sections::files(&run));
    let title = match &run.summary {
        Some(s) => format!("tearpath: {} ({})", s.case, s.status),
        None => "tearpath run report".into(),
    };
    p.finish(&title, &sections::header(&run))
}

/// Write `dir/report.html` for a sweep folder (it holds `sweep.csv`) or a run folder;
/// returns its path.
pub fn write_report(dir: &Path) -> Result<PathBuf> {
    if dir.join("sweep.csv").is_file() {
        write_sweep_report(dir)
    } else {
        write_run_report(dir)
    }
}

/// Write the sweep report `dir/report.html` ([`sweep`]) from the files in `dir`.
pub fn write_sweep_report(dir: &Path) -> Result<PathBuf> {
    let file = dir.join(REPORT);
    crate::output::atomic_write(&file, sweep::sweep_report(dir).as_bytes())?;
    Ok(file)
}

/// Write `dir/report.html` from the run's files; returns its path.
pub fn write_run_report(dir: &Path) -> Result<PathBuf> {
    if !dir.join("summary.json").is_file() && !dir.join("path.json").is_file() {
        return Err(crate::Error::Usage(format!(
            "{} holds neither summary.json nor path.json (a run) nor sweep.csv (a sweep): not a tearpath run or sweep folder",
            dir.display()
        )));
    }
    let file = dir.join(REPORT);
    crate::output::atomic_write(&file, run_report(dir).as_bytes())?;
    Ok(file)
}
