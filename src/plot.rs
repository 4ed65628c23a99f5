//! SVG drawings: a mesh with its crack, crack paths over the body outline, and x-y charts.
//!
//! Plain SVG text, no dependencies; y points up in model space and is flipped on output.

use std::fmt::Write as _;

use crate::case::{Geometry, Hole, Point};
use crate::mesh::Mesh;

/// Model-space bounding box and the map to an SVG canvas of width `w` pixels.
struct Frame {
    lo: Point,
    scale: f64,
    h: f64,
    pad: f64,
}

impl Frame {
    fn new(points: impl Iterator<Item = Point>, w: f64) -> Frame {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let pad = 10.0;
        let span = (hi[0] - lo[0]).max(1e-300);
        let scale = (w - 2.0 * pad) / span;
        let h = (hi[1] - lo[1]) * scale + 2.0 * pad;
        Frame { lo, scale, h, pad }
    }
    fn x(&self, p: Point) -> f64 {
        self.pad + (p[0] - self.lo[0]) * self.scale
    }
    fn y(&self, p: Point) -> f64 {
        self.h - self.pad - (p[1] - self.lo[1]) * self.scale
    }
    fn header(&self, w: f64) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{:.0}\" viewBox=\"0 0 {w:.0} {:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
            self.h, self.h
        )
    }
}

fn polyline(f: &Frame, pts: &[Point], closed: bool, style: &str) -> String {
    let mut s = String::from(if closed {
        "<polygon points=\""
    } else {
        "<polyline points=\""
    });
    for p in pts {
        let _ = write!(s, "{:.2},{:.2} ", f.x(*p), f.y(*p));
    }
    let _ = writeln!(s, "\" fill=\"none\" {style}/>");
    s
}

fn outline(f: &Frame, g: &Geometry) -> String {
    let mut s = polyline(f, &g.outer, true, "stroke=\"black\" stroke-width=\"1.5\"");
    for h in &g.holes {
        match h {
            Hole::Circle { center, radius } => {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>",
                    f.x(*center),
                    f.y(*center),
                    radius * f.scale
                );
            }
            Hole::Polygon { points } => s.push_str(&polyline(
                f,
                points,
                true,
                "stroke=\"black\" stroke-width=\"1.5\"",
            )),
        }
    }
    s
}

/// The mesh (thin grey edges), the crack faces (red) and the tips (blue dots), `w` pixels
/// wide. Zoom on a region with `window = Some((lo, hi))`.
pub fn mesh_svg(mesh: &Mesh, w: f64, window: Option<(Point, Point)>) -> String {
    let f = match window {
        Some((lo, hi)) => Frame::new([lo, hi].into_iter(), w),
        None => Frame::new(mesh.nodes.iter().copied(), w),
    };
    let inside = |p: Point| match window {
        Some((lo, hi)) => p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1],
        None => true,
    };
    let mut s = f.header(w);
    if window.is_some() {
        let _ = writeln!(s, "<clipPath id=\"c\"><rect x=\"0\" y=\"0\" width=\"{w:.0}\" height=\"{:.0}\"/></clipPath><g clip-path=\"url(#c)\">", f.h);
    } else {
        s.push_str("<g>\n");
    }
    let mut d = String::new();
    for t in &mesh.triangles {
        let p = t.map(|n| mesh.nodes[n as usize]);
        if !p.iter().any(|&q| inside(q)) {
            continue;
        }
        let _ = write!(
            d,
            "M{:.2} {:.2}L{:.2} {:.2}L{:.2} {:.2}Z",
            f.x(p[0]),
            f.y(p[0]),
            f.x(p[1]),
            f.y(p[1]),
            f.x(p[2]),
            f.y(p[2])
        );
    }
    let _ = writeln!(
        s,
        "<path d=\"{d}\" fill=\"#f4f4f4\" stroke=\"#888\" stroke-width=\"0.3\"/>"
    );
    let mut c = String::new();
    for pr in &mesh.pairs {
        let (a, b) = (
            mesh.nodes[pr.nodes[0] as usize],
            mesh.nodes[pr.nodes[1] as usize],
        );
        let _ = write!(
            c,
            "M{:.2} {:.2}L{:.2} {:.2}",
            f.x(a),
            f.y(a),
            f.x(b),
            f.y(b)
        );
    }
    let _ = writeln!(
        s,
        "<path d=\"{c}\" fill=\"none\" stroke=\"#d00\" stroke-width=\"1.5\"/>"
    );
    for t in &mesh.tips {
        let _ = writeln!(
            s,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"3\" fill=\"#06c\"/>",
            f.x(t.position),
            f.y(t.position)
        );
    }
    s.push_str("</g>\n</svg>\n");
    s
}

/// Crack paths drawn over the body outline; `paths[i] = (label, colour, polylines)`.
pub fn paths_svg(g: &Geometry, paths: &[(String, String, Vec<Vec<Point>>)], w: f64) -> String {
    let f = Frame::new(g.outer.iter().copied(), w);
    let mut s = f.header(w);
    s.push_str(&outline(&f, g));
    for (i, (label, colour, lines)) in paths.iter().enumerate() {
        for l in lines {
            s.push_str(&polyline(
                &f,
                l,
                false,
                &format!("stroke=\"{colour}\" stroke-width=\"1.5\""),
            ));
        }
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"11\" fill=\"{colour}\">{}</text>",
            f.pad + 4.0,
            f.pad + 14.0 * (i as f64 + 1.0),
            escape(label)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_maps_corners_inside_the_canvas_with_y_up() {
        let f = Frame::new([[0.0, 0.0], [2.0, 1.0]].into_iter(), 220.0);
        assert!((f.x([0.0, 0.0]) - 10.0).abs() < 1e-12);
        assert!((f.x([2.0, 0.0]) - 210.0).abs() < 1e-12);
        // y = 0 at the bottom, y = 1 at the top
        assert!(f.y([0.0, 0.0]) > f.y([0.0, 1.0]));
        assert!((f.y([0.0, 1.0]) - 10.0).abs() < 1e-12);
    }
}
