//! The body drawings of a run report: a mesh (grey), its crack faces (red), its tips (blue),
//! the loaded boundary pieces (coloured by kind, with an arrow for a prescribed motion or
//! traction), the crack path over it, and the tools where a case has them.
//!
//! Every drawing of one report uses the same [`View`] (the box of the body), so the frames
//! of the iteration strip line up with the final mesh. Coordinates are written with one
//! decimal \[px\]; y points up in the model and down on the canvas.
//!
//! ```text
//!   (lo.x, hi.y) ┌─────────────┐      canvas (0, 0) ┌──────────┐
//!                │   model     │  ─►                │  canvas  │
//!                └─────────────┘ (hi.x, lo.y)       └──────────┘ (w, h)
//! ```

use std::fmt::Write as _;
use std::path::Path;

use crate::case::{Case, Component, Load, Point};
use crate::mesh::msh::{read_msh, RawMesh};

/// Width of every body drawing \[px\].
pub const WIDTH: f64 = 640.0;
/// Margin around the body \[px\].
const PAD: f64 = 12.0;

/// The map from model coordinates \[m\] to the canvas \[px\].
#[derive(Debug, Clone, Copy)]
pub struct View {
    lo: Point,
    hi: Point,
    scale: f64,
    /// Canvas height \[px\].
    pub h: f64,
}

impl View {
    /// The view of the points' bounding box, [`WIDTH`] wide (the height follows; a body
    /// taller than wide is drawn at most 1.2 x [`WIDTH`] tall).
    pub fn new(points: impl Iterator<Item = Point>) -> Option<View> {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points.filter(|p| p[0].is_finite() && p[1].is_finite()) {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let span = [hi[0] - lo[0], hi[1] - lo[1]];
        if !(span[0] > 0.0 && span[1] > 0.0) {
            return None;
        }
        let inner = WIDTH - 2.0 * PAD;
        let scale = (inner / span[0]).min(1.2 * inner / span[1]);
        Some(View {
            lo,
            hi,
            scale,
            h: span[1] * scale + 2.0 * PAD,
        })
    }

    /// Canvas x, y of `p` \[px\].
    pub fn xy(&self, p: Point) -> (f64, f64) {
        (
            PAD + (p[0] - self.lo[0]) * self.scale,
            self.h - PAD - (p[1] - self.lo[1]) * self.scale,
        )
    }

    /// A length in the model \[m\] on the canvas \[px\].
    pub fn len(&self, d: f64) -> f64 {
        d * self.scale
    }

    /// The model box \[m\].
    pub fn model_box(&self) -> (Point, Point) {
        (self.lo, self.hi)
    }
}

/// A mesh read back from `iter_kkk/mesh.msh` for drawing.
pub struct MeshView {
    pub raw: RawMesh,
    /// Crack-face edges (the `crack_*` groups).
    pub crack_edges: Vec<[u32; 2]>,
    /// Tip nodes (the `tip_*` groups).
    pub tips: Vec<u32>,
}

impl MeshView {
    pub fn read(msh: &Path) -> Option<MeshView> {
        let raw = read_msh(msh).ok()?;
        let mut crack_edges = Vec::new();
        let mut tips = Vec::new();
        for ((dim, tag), name) in &raw.physical_names {
            if *dim == 1 && name.starts_with("crack_") {
                crack_edges.extend(raw.lines.iter().filter(|l| l.1 == *tag).map(|l| l.0));
            }
            if *dim == 0 && name.starts_with("tip_") {
                tips.extend(raw.points.iter().filter(|p| p.1 == *tag).map(|p| p.0));
            }
        }
        Some(MeshView {
            raw,
            crack_edges,
            tips,
        })
    }

    fn node(&self, n: u32) -> Point {
        self.raw.nodes[n as usize]
    }
}

/// The opening `<svg>` tag of a drawing of `view`, with a white background; `class` names
/// it for the page (and its tests).
pub fn svg_open(view: &View, class: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"{class}\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>",
        w = WIDTH,
        h = view.h
    )
}

/// The triangles of `m` as one grey path.
pub fn mesh_path(view: &View, m: &MeshView) -> String {
    let mut d = String::with_capacity(24 * m.raw.triangles.len());
    for t in &m.raw.triangles {
        let p = t.map(|n| view.xy(m.node(n)));
        let _ = write!(
            d,
            "M{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z",
            p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1
        );
    }
    format!(
        "<path class=\"mesh\" d=\"{d}\" fill=\"#f6f6f6\" stroke=\"#999\" stroke-width=\"0.3\"/>"
    )
}

/// The crack faces (red) and the tips (blue dots) of `m`.
pub fn cracks_and_tips(view: &View, m: &MeshView) -> String {
    let mut d = String::new();
    for e in &m.crack_edges {
        let (a, b) = (view.xy(m.node(e[0])), view.xy(m.node(e[1])));
        let _ = write!(d, "M{:.1} {:.1}L{:.1} {:.1}", a.0, a.1, b.0, b.1);
    }
    let mut s = format!(
        "<path class=\"crack\" d=\"{d}\" fill=\"none\" stroke=\"#d00\" stroke-width=\"1.6\"/>"
    );
    for &t in &m.tips {
        let (x, y) = view.xy(m.node(t));
        let _ = write!(
            s,
            "<circle class=\"tip\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3.5\" fill=\"#06c\"/>"
        );
    }
    s
}

/// The `points` attribute of a polyline or polygon through `pts` \[m\]: `x,y x,y ...` \[px\].
fn points_attr(view: &View, pts: &[Point]) -> String {
    let xy: Vec<String> = pts
        .iter()
        .map(|p| {
            let (x, y) = view.xy(*p);
            format!("{x:.1},{y:.1}")
        })
        .collect();
    xy.join(" ")
}

/// The crack polylines \[m\] as dark lines (the final path).
pub fn path_lines(view: &View, cracks: &[Vec<Point>], colour: &str, width: f64) -> String {
    let mut s = String::new();
    for c in cracks {
        let _ = write!(
            s,
            "<polyline class=\"path\" points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"/>",
            points_attr(view, c)
        );
    }
    s
}

/// Colour of a load's kind, for the drawing and its legend.
pub fn load_colour(l: &Load) -> &'static str {
    match l {
        Load::Fixed { .. } => "#090",
        Load::Displacement { .. } => "#06c",
        Load::Traction { .. } => "#c60",
    }
}

/// The loaded boundary pieces of `case` on `m`'s boundary groups: each piece drawn thick in
/// its load's colour, with an arrow along a prescribed motion or traction.
pub fn loads(view: &View, m: &MeshView, case: &Case) -> String {
    let mut s = String::new();
    for l in &case.loads {
        let colour = load_colour(l);
        let edges = m.raw.lines_named(l.boundary());
        let mut pts: Vec<Point> = m
            .raw
            .points_named(l.boundary())
            .iter()
            .map(|&n| m.node(n))
            .collect();
        let mut d = String::new();
        for e in &edges {
            let (a, b) = (m.node(e[0]), m.node(e[1]));
            pts.push(a);
            pts.push(b);
            let (a, b) = (view.xy(a), view.xy(b));
            let _ = write!(d, "M{:.1} {:.1}L{:.1} {:.1}", a.0, a.1, b.0, b.1);
        }
        if !d.is_empty() {
            let _ = write!(s, "<path class=\"load\" d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"4\" stroke-opacity=\"0.7\"/>");
        }
        if pts.is_empty() {
            continue;
        }
        let n = pts.len() as f64;
        let c = [
            pts.iter().map(|p| p[0]).sum::<f64>() / n,
            pts.iter().map(|p| p[1]).sum::<f64>() / n,
        ];
        let (x, y) = view.xy(c);
        let _ = write!(
            s,
            "<circle class=\"load\" cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{colour}\"/>"
        );
        if let Some(dir) = load_direction(l) {
            s.push_str(&arrow(x, y, dir, colour));
        }
    }
    s
}

/// Unit direction of a load's motion or traction on the canvas (y down), if it has one.
fn load_direction(l: &Load) -> Option<[f64; 2]> {
    let v = match l {
        Load::Fixed { .. } => return None,
        Load::Displacement {
            component,
            velocity,
            ..
        } => match component {
            Component::X => [*velocity, 0.0],
            Component::Y => [0.0, *velocity],
        },
        Load::Traction { traction, .. } => *traction,
    };
    let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| [v[0] / n, -v[1] / n])
}

/// An arrow of 36 px from (x, y) along the canvas direction `d`.
fn arrow(x: f64, y: f64, d: [f64; 2], colour: &str) -> String {
    let (l, hw) = (36.0, 5.0);
    let (ex, ey) = (x + l * d[0], y + l * d[1]);
    let (bx, by) = (ex - 9.0 * d[0], ey - 9.0 * d[1]);
    format!(
        "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{bx:.1}\" y2=\"{by:.1}\" stroke=\"{colour}\" stroke-width=\"2\"/><polygon points=\"{ex:.1},{ey:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/>",
        bx - hw * d[1],
        by + hw * d[0],
        bx + hw * d[1],
        by - hw * d[0]
    )
}

/// The body outline and holes of `case` (black), for a run without a mesh on disk.
pub fn outline(view: &View, case: &Case) -> String {
    let drawn = crate::geometry::drawn_outline(&case.geometry);
    let mut s = path_lines(view, &[closed(&drawn)], "#000", 1.5);
    for h in &case.geometry.holes {
        let pts = match h {
            crate::case::Hole::Circle { center, radius } => {
                crate::geometry::circle_polygon(*center, *radius, 72)
            }
            crate::case::Hole::Polygon { points } => points.clone(),
        };
        s.push_str(&path_lines(view, &[closed(&pts)], "#000", 1.5));
    }
    s
}

fn closed(p: &[Point]) -> Vec<Point> {
    let mut v = p.to_vec();
    if let Some(first) = p.first() {
        v.push(*first);
    }
    v
}

/// Tool outlines of the case, if it has tools (issue 14): each of the validated case's
/// tools where its motion has it at time `t` \[s\] ([`crate::case::Tool::outline_at`],
/// the same outline the solver and `tools.vtu` use), filled grey. A case without tools
/// draws nothing.
pub fn tools(view: &View, case: Option<&Case>, t: f64) -> String {
    let mut s = String::new();
    for tool in case.map_or(&[][..], |c| &c.tools[..]) {
        let _ = write!(
            s,
            "<polygon class=\"tool\" data-tool=\"{}\" points=\"{}\" fill=\"#888\" fill-opacity=\"0.5\" stroke=\"#333\"/>",
            super::page::esc(&tool.name),
            points_attr(view, &tool.outline_at(t))
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_keeps_the_aspect_and_puts_y_up() {
        let v = View::new([[0.0, 0.0], [2.0, 1.0]].into_iter()).unwrap();
        let (x0, y0) = v.xy([0.0, 0.0]);
        let (x1, y1) = v.xy([2.0, 1.0]);
        assert!((x0 - PAD).abs() < 1e-9 && (x1 - (WIDTH - PAD)).abs() < 1e-9);
        assert!(y0 > y1, "y up in the model is up on the canvas");
        assert!(((x1 - x0) / (y0 - y1) - 2.0).abs() < 1e-9, "aspect kept");
        assert!(View::new([[1.0, 1.0]].into_iter()).is_none());
    }

    #[test]
    fn a_displacement_up_points_the_arrow_up_the_canvas() {
        let l = Load::Displacement {
            boundary: "top".into(),
            component: Component::Y,
            velocity: 0.02,
            ramp_time: 1.0,
        };
        assert_eq!(load_direction(&l), Some([0.0, -1.0]));
        let f = Load::Fixed {
            boundary: "b".into(),
            components: vec![Component::X],
        };
        assert_eq!(load_direction(&f), None);
    }
}
