//! The figure of the final mesh with the path, and the strip through every iteration's
//! mesh and tips (a slider on the page; without scripts every frame is shown).
//!
//! Size: a frame is one path of its triangles, about 40 bytes each. The frames share a
//! budget of [`FRAMES_BUDGET`] bytes; when every iteration does not fit, the strip shows
//! evenly spaced iterations (always the first and the last) and says how many it left out
//! (their `mesh.svg` stay linked in the file table).

use std::fmt::Write as _;

use super::data::{Iteration, RunFiles};
use super::drawing::{self, MeshView, View};
use super::page::esc;

/// Bytes the strip's frames may take together.
pub const FRAMES_BUDGET: usize = 2_500_000;
/// Estimated bytes of a frame per triangle (one triangle of the mesh path).
const BYTES_PER_TRIANGLE: usize = 40;

/// The view every drawing of the run shares: the box of the body outline, else of the
/// first mesh.
pub fn view(run: &RunFiles) -> Option<View> {
    if let Some(c) = &run.case {
        if let Some(v) = View::new(crate::geometry::drawn_outline(&c.geometry).into_iter()) {
            return Some(v);
        }
    }
    let it = run.iterations.iter().find(|i| i.has("mesh.msh"))?;
    let m = MeshView::read(&run.dir.join(&it.name).join("mesh.msh"))?;
    View::new(m.raw.nodes.iter().copied())
}

/// The final figure: the last mesh, its crack faces and tips, the loads, the tools, and
/// the path of `path.json` over it (or the body outline when no mesh is on disk).
pub fn final_figure(run: &RunFiles, view: &View) -> String {
    let mut s = drawing::svg_open(view, "body final");
    let mesh = run
        .last_meshed()
        .and_then(|it| MeshView::read(&run.dir.join(&it.name).join("mesh.msh")));
    if let Some(m) = &mesh {
        s.push_str(&drawing::mesh_path(view, m));
        if let Some(c) = &run.case {
            s.push_str(&drawing::loads(view, m, c));
        }
    } else if let Some(c) = &run.case {
        s.push_str(&drawing::outline(view, c));
    }
    s.push_str(&drawing::tools(view, run.case.as_ref(), end_time(run)));
    if let Some(p) = &run.path {
        let lines: Vec<_> = p.cracks.iter().map(|c| c.points.clone()).collect();
        s.push_str(&drawing::path_lines(view, &lines, "#600", 2.2));
    }
    if let Some(m) = &mesh {
        s.push_str(&drawing::cracks_and_tips(view, m));
    }
    s.push_str("</svg>");
    s
}

/// Which iterations get a frame: all if they fit the budget, else evenly spaced ones with
/// the first and the last.
pub fn chosen(its: &[&Iteration]) -> Vec<usize> {
    let bytes: usize = its
        .iter()
        .map(|i| i.stat("triangles").unwrap_or(5000.0) as usize * BYTES_PER_TRIANGLE)
        .sum();
    let n = its.len();
    if bytes <= FRAMES_BUDGET || n <= 2 {
        return (0..n).collect();
    }
    let keep = ((n as f64 * FRAMES_BUDGET as f64 / bytes as f64).floor() as usize).clamp(2, n);
    let mut v: Vec<usize> = (0..keep)
        .map(|j| ((j as f64) * (n - 1) as f64 / (keep - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

/// The strip: a slider over the frames of the chosen iterations, each the iteration's mesh
/// with its crack faces and tips, the final path faint behind it, and a caption.
pub fn strip(run: &RunFiles, view: &View) -> String {
    let its: Vec<&Iteration> = run
        .iterations
        .iter()
        .filter(|i| i.has("mesh.msh"))
        .collect();
    if its.is_empty() {
        return "<p class=\"none\">No iteration has a mesh on disk.</p>".into();
    }
    let pick = chosen(&its);
    let final_path: Vec<_> = run
        .path
        .as_ref()
        .map(|p| p.cracks.iter().map(|c| c.points.clone()).collect())
        .unwrap_or_default();
    let mut frames = String::new();
    let mut shown = 0usize;
    for (j, &i) in pick.iter().enumerate() {
        let it = its[i];
        let Some(m) = MeshView::read(&run.dir.join(&it.name).join("mesh.msh")) else {
            continue;
        };
        let mut svg = drawing::svg_open(view, "body frame-svg");
        svg.push_str(&drawing::mesh_path(view, &m));
        svg.push_str(&drawing::path_lines(view, &final_path, "#caa", 1.0));
        svg.push_str(&drawing::tools(view, run.case.as_ref(), mesh_time(run, it)));
        svg.push_str(&drawing::cracks_and_tips(view, &m));
        svg.push_str("</svg>");
        let _ = write!(
            frames,
            "<figure class=\"frame{}\" data-iteration=\"{}\">{svg}<figcaption>{}</figcaption></figure>",
            if j == 0 { " shown" } else { "" },
            it.index,
            esc(&caption(run, it))
        );
        shown += 1;
    }
    let left_out = its.len() - pick.len();
    let note = if left_out > 0 {
        format!(
            "<p class=\"note\">{shown} of {} iterations drawn (evenly spaced, the page's budget for frames is {:.1} MB); every iteration's <code>mesh.svg</code> is linked under Files.</p>",
            its.len(),
            FRAMES_BUDGET as f64 / 1e6
        )
    } else {
        String::new()
    };
    format!(
        "<div class=\"strip\"><label>iteration <input type=\"range\" id=\"frame-slider\" min=\"0\" max=\"{}\" value=\"0\" step=\"1\"> <output id=\"frame-label\"></output></label>{note}<div class=\"frames\">{frames}</div></div>",
        shown.saturating_sub(1)
    )
}

/// The time the run ended at \[s\]: the last `history.csv` row (0 without one).
fn end_time(run: &RunFiles) -> f64 {
    run.history
        .column("time_s")
        .and_then(|t| t.last().copied())
        .unwrap_or(0.0)
}

/// The time of the state iteration `it`'s mesh was made for \[s\]: that of the increment
/// of the iteration before it (0 for the first mesh), as `mesh.svg` draws it.
fn mesh_time(run: &RunFiles, it: &Iteration) -> f64 {
    run.path
        .as_ref()
        .and_then(|p| {
            p.increments
                .iter()
                .filter(|r| it.index > 0 && r.iteration == it.index - 1)
                .map(|r| r.time)
                .last()
        })
        .unwrap_or(0.0)
}

/// The caption of an iteration's frame: its mesh, and the increment that followed it.
fn caption(run: &RunFiles, it: &Iteration) -> String {
    let mut s = format!("iteration {}", it.index);
    if let (Some(n), Some(t)) = (it.stat("nodes"), it.stat("triangles")) {
        let _ = write!(s, ": {n:.0} nodes, {t:.0} triangles");
    }
    if let Some(a) = it.stat("min_angle_deg") {
        let _ = write!(s, ", smallest angle {a:.1} deg");
    }
    if let Some(p) = &run.path {
        for r in p.increments.iter().filter(|r| r.iteration == it.index) {
            let _ = write!(
                s,
                "; then crack {} grew from ({:.3}, {:.3}) mm at t = {:.4} ms, theta_P {:+.2} deg{}",
                r.crack,
                1e3 * r.tip[0],
                1e3 * r.tip[1],
                1e3 * r.time,
                r.theta_p_deg,
                if r.cut { ", cutting the body" } else { "" }
            );
        }
    }
    s
}
