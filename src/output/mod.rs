//! Output files: atomic writes, VTU (ParaView), PVD time series, pretty JSON, SVG.
//!
//! - [`claim`]: whether a command may write where it was told to (never over a file it did
//!   not create, unless `--force`; never over its own input);
//! - [`writer`]: the background [`Writer`] that formats and writes a run's per-iteration
//!   files in order;
//! - [`json`]: [`atomic_write`] (every writer goes through it: a crash never leaves a
//!   half-written file behind), [`write_json`], [`write_pvd`];
//! - [`vtu`]: [`Vtu`], the VTK XML unstructured grid, and its layout of a mesh;
//! - [`storage`]: what a full disk or a file-size limit looks like, for messages;
//! - [`svg`]: drawings of meshes and paths, and x-y charts;
//! - [`report`]: `report.html`, the page about one run.

pub mod claim;
pub mod json;
pub mod report;
pub mod storage;
pub mod svg;
pub mod vtu;
pub mod writer;

pub use json::{atomic_write, write_json, write_pvd};
pub use vtu::{write_mesh_vtu, Vtu, VTK_LINE, VTK_QUAD, VTK_TRIANGLE, VTK_VERTEX};
pub use writer::Writer;

/// `s` with `&`, `"`, `<` and `>` escaped (for attribute values in double quotes and for
/// text content).
pub(crate) fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
