//! SVG drawings: a mesh with its crack, crack paths over the body outline, and x-y charts.
//!
//! Plain SVG text, no dependencies; y points up in model space and is flipped on output.

use std::cell::Cell;
use std::fmt::Write as _;

use crate::case::{Geometry, Hole, Point};
use crate::mesh::Mesh;

/// Largest canvas coordinate written \[px\]: a figure is a few thousand pixels wide, and a
/// coordinate beyond this is an overflow (a model coordinate near 1e308 maps to `inf`) or a
/// point so far outside the figure that no viewer places it reliably. Such coordinates are
/// clamped to +-`CANVAS_LIMIT` (NaN to 0) and the drawing says how many were
/// ([`clamp_note`]); `tearpath plot` refuses them instead ([`plot_command`]).
pub const CANVAS_LIMIT: f64 = 1e6;

/// `v` \[px\] within +-[`CANVAS_LIMIT`] (NaN: 0), counting in `clamped` the values changed.
fn on_canvas(v: f64, clamped: &Cell<usize>) -> f64 {
    if v.is_finite() && v.abs() <= CANVAS_LIMIT {
        return v;
    }
    clamped.set(clamped.get() + 1);
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-CANVAS_LIMIT, CANVAS_LIMIT)
    }
}

/// The note of a drawing that clamped `n` coordinates (none if `n` is 0), at `(x, y)` \[px\].
fn clamp_note(n: usize, x: f64, y: f64) -> String {
    if n == 0 {
        return String::new();
    }
    format!(
        "<text x=\"{x:.1}\" y=\"{y:.1}\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#c00\">{n} coordinate(s) outside the drawable range (+-{CANVAS_LIMIT:e} px, e.g. overflowing model coordinates) clamped to its edge</text>\n"
    )
}

/// Model-space bounding box and the map to an SVG canvas of width `w` pixels.
struct Frame {
    lo: Point,
    scale: f64,
    h: f64,
    pad: f64,
    /// Canvas coordinates clamped so far ([`on_canvas`]).
    clamped: Cell<usize>,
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
        let clamped = Cell::new(0);
        let h = on_canvas((hi[1] - lo[1]) * scale + 2.0 * pad, &clamped);
        Frame {
            lo,
            scale,
            h,
            pad,
            clamped,
        }
    }
    /// Canvas x of `p` \[px\], unclamped.
    fn raw_x(&self, p: Point) -> f64 {
        self.pad + (p[0] - self.lo[0]) * self.scale
    }
    /// Canvas y of `p` \[px\] (y up in the model, down on the canvas), unclamped.
    fn raw_y(&self, p: Point) -> f64 {
        self.h - self.pad - (p[1] - self.lo[1]) * self.scale
    }
    fn x(&self, p: Point) -> f64 {
        on_canvas(self.raw_x(p), &self.clamped)
    }
    fn y(&self, p: Point) -> f64 {
        on_canvas(self.raw_y(p), &self.clamped)
    }
    /// Whether `p` maps inside +-[`CANVAS_LIMIT`] without clamping.
    fn drawable(&self, p: Point) -> bool {
        [self.raw_x(p), self.raw_y(p)]
            .iter()
            .all(|v| v.is_finite() && v.abs() <= CANVAS_LIMIT)
    }
    fn header(&self, w: f64) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{:.0}\" viewBox=\"0 0 {w:.0} {:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
            self.h, self.h
        )
    }
    /// The closing tags, after the note of the coordinates clamped, if any.
    fn footer(&self) -> String {
        let note = clamp_note(self.clamped.get(), self.pad + 4.0, self.h - self.pad - 18.0);
        format!("{note}</g>\n</svg>\n")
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
    let drawn = crate::geometry::drawn_outline(g);
    let mut s = polyline(f, &drawn, true, "stroke=\"black\" stroke-width=\"1.5\"");
    for h in &g.holes {
        match h {
            Hole::Circle { center, radius } => {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>",
                    f.x(*center),
                    f.y(*center),
                    on_canvas(radius * f.scale, &f.clamped)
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
    mesh_svg_with_tools(mesh, w, window, &[])
}

/// Tool outlines \[m\] as closed grey polygons (`class="tool"`), half transparent so the
/// mesh under a tool stays visible.
fn tool_polygons(f: &Frame, tools: &[Vec<Point>]) -> String {
    let mut s = String::new();
    for t in tools.iter().filter(|t| t.len() >= 3) {
        s.push_str("<polygon class=\"tool\" points=\"");
        for p in t {
            let _ = write!(s, "{:.2},{:.2} ", f.x(*p), f.y(*p));
        }
        s.push_str("\" fill=\"#888\" fill-opacity=\"0.5\" stroke=\"#333\" stroke-width=\"1\"/>\n");
    }
    s
}

/// [`mesh_svg`] with the `tools` outlines \[m\] drawn over the mesh (the tools where they
/// were when the mesh was made; the frame stays the mesh's, so a long shaft is cut at the
/// figure's edge).
pub fn mesh_svg_with_tools(
    mesh: &Mesh,
    w: f64,
    window: Option<(Point, Point)>,
    tools: &[Vec<Point>],
) -> String {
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
    s.push_str(&tool_polygons(&f, tools));
    for t in &mesh.tips {
        let _ = writeln!(
            s,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"3\" fill=\"#06c\"/>",
            f.x(t.position),
            f.y(t.position)
        );
    }
    s.push_str(&f.footer());
    s
}

/// Crack paths drawn over the body outline; `paths[i] = (label, colour, polylines)`.
/// [`paths_svg_window`] also draws tool outlines.
pub fn paths_svg(g: &Geometry, paths: &[(String, String, Vec<Vec<Point>>)], w: f64) -> String {
    paths_svg_window(g, paths, w, None, &[])
}

/// [`paths_svg`] zoomed on `window = Some((lo, hi))` \[m\] (clipped), or the whole body.
pub fn paths_svg_window(
    g: &Geometry,
    paths: &[(String, String, Vec<Vec<Point>>)],
    w: f64,
    window: Option<(Point, Point)>,
    tools: &[Vec<Point>],
) -> String {
    let f = match window {
        Some((lo, hi)) => Frame::new([lo, hi].into_iter(), w),
        None => Frame::new(crate::geometry::drawn_outline(g).into_iter(), w),
    };
    let mut s = f.header(w);
    let _ = writeln!(s, "<clipPath id=\"c\"><rect x=\"0\" y=\"0\" width=\"{w:.0}\" height=\"{:.0}\"/></clipPath><g clip-path=\"url(#c)\">", f.h);
    s.push_str(&outline(&f, g));
    s.push_str(&tool_polygons(&f, tools));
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
    if let Some((lo, hi)) = window {
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#444\">window x {:.2}..{:.2} mm, y {:.2}..{:.2} mm</text>",
            f.pad + 4.0,
            f.h - f.pad - 4.0,
            1e3 * lo[0],
            1e3 * hi[0],
            1e3 * lo[1],
            1e3 * hi[1]
        );
    }
    s.push_str(&f.footer());
    s
}

/// `tearpath plot CASE.json PATH.json... --out FIG.svg`: the paths over the body outline.
///
/// Refused, instead of clamped ([`CANVAS_LIMIT`]): a body outline or a path point that does
/// not map into the drawable range of the figure (an overflowing coordinate such as 1e308,
/// or a path far off the body, e.g. not in metres); the error names the point.
pub fn plot_command(
    case: &std::path::Path,
    paths: &[std::path::PathBuf],
    out: &std::path::Path,
    overwrite: crate::output::claim::Overwrite,
) -> crate::Result<()> {
    const WIDTH: f64 = 800.0;
    let inputs: Vec<&std::path::Path> = std::iter::once(case)
        .chain(paths.iter().map(|p| p.as_path()))
        .collect();
    crate::output::claim::file_for(out, &inputs, overwrite)?;
    let case_path = case;
    let case = crate::case::Case::from_file(case)?;
    const COLOURS: [&str; 6] = ["#d00", "#06c", "#090", "#c60", "#909", "#000"];
    let frame = Frame::new(
        crate::geometry::drawn_outline(&case.geometry).into_iter(),
        WIDTH,
    );
    if let Some(p) = case.geometry.outer.iter().find(|p| !frame.drawable(**p)) {
        return Err(crate::Error::Output(format!(
            "plot: {}: the body outline point ({:e}, {:e}) m does not map into a {WIDTH} px \
             figure (beyond +-{CANVAS_LIMIT:e} px: the outline's extent overflows)",
            case_path.display(),
            p[0],
            p[1]
        )));
    }
    let mut series = Vec::new();
    for (i, p) in paths.iter().enumerate() {
        let lines = crate::studies::compare::read_path_file(p)?;
        check_drawable(&frame, p, &lines)?;
        series.push((
            p.display().to_string(),
            COLOURS[i % COLOURS.len()].to_string(),
            lines,
        ));
    }
    // the tools in their start position: the paths of several runs share no later time
    let tools: Vec<Vec<Point>> = case.tools.iter().map(|t| t.outline_at(0.0)).collect();
    let svg = paths_svg_window(&case.geometry, &series, WIDTH, None, &tools);
    crate::output::atomic_write(out, svg.as_bytes())
}

/// Every point of the path file `file`'s `lines` maps into the drawable range of `frame`.
fn check_drawable(
    frame: &Frame,
    file: &std::path::Path,
    lines: &[Vec<Point>],
) -> crate::Result<()> {
    for (i, line) in lines.iter().enumerate() {
        if let Some((j, p)) = line.iter().enumerate().find(|(_, p)| !frame.drawable(**p)) {
            return Err(crate::Error::PathFile {
                path: file.to_path_buf(),
                message: format!(
                    "`cracks[{i}].points[{j}]` = ({:e}, {:e}) m lies beyond the drawable \
                     range of the figure (+-{CANVAS_LIMIT:e} px around the body outline): \
                     an overflowing coordinate, or a path not in metres",
                    p[0], p[1]
                ),
            });
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// x-y charts
// ---------------------------------------------------------------------------------------

/// One series of an x-y chart: points joined by a line (if `line`) and drawn as dots.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub colour: String,
    pub points: Vec<[f64; 2]>,
    pub line: bool,
}

/// An x-y chart. On a log axis, points with a value <= 0 are left out (and counted in a
/// note on the chart, so nothing disappears silently).
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
    /// Highlighted points (ring around the dot, label beside it), e.g. the default settings.
    pub marks: Vec<(String, [f64; 2])>,
    /// A horizontal reference line `(label, y)`, e.g. a tolerance.
    pub h_lines: Vec<(String, f64)>,
    /// Text lines under the title (fitted rates, what the reference is).
    pub notes: Vec<String>,
}

/// Colours of successive series.
pub const PALETTE: [&str; 8] = [
    "#d00", "#06c", "#090", "#c60", "#909", "#000", "#0aa", "#888",
];

/// Tick values for an axis spanning `[lo, hi]`: 1-2-5 steps on a linear axis, decades (and
/// 2, 5 within them when the span is under two decades) on a log axis.
fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    let mut t = Vec::new();
    if log {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let fine = b - a <= 2;
        for e in a..=b {
            let d = 10f64.powi(e);
            for m in if fine {
                &[1.0, 2.0, 5.0][..]
            } else {
                &[1.0][..]
            } {
                let v = m * d;
                if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                    t.push(v);
                }
            }
        }
    } else {
        let raw = (hi - lo) / 5.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut v = (lo / step).ceil() * step;
        // a step below the values' resolution would never advance: at most 100 ticks
        while v <= hi + 1e-9 * step && t.len() < 100 {
            t.push(if v.abs() < 1e-12 * step { 0.0 } else { v });
            v += step;
        }
    }
    t
}

fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Draw `c` as an SVG of `w` x `h` pixels: the plot area and its axes ([`ChartArea`]),
/// then, in this order, the title and notes, the frame and ticks, the reference lines, the
/// series with their legend, the marks and the notes on points left out or clamped.
pub fn chart_svg(c: &Chart, w: f64, h: f64) -> String {
    chart_svg_styled(c, w, h, true)
}

/// [`chart_svg`] with the series that are lines drawn without their dots (`dots` false):
/// for long sampled series such as a run's history, where a dot per sample hides the line.
pub fn chart_svg_styled(c: &Chart, w: f64, h: f64, dots: bool) -> String {
    let area = ChartArea::new(c, w, h);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    chart_title(&mut s, c, &area);
    chart_axes(&mut s, c, &area);
    chart_h_lines(&mut s, c, &area);
    chart_series(&mut s, c, &area, dots);
    chart_marks(&mut s, c, &area);
    chart_footnotes(&mut s, &area);
    s.push_str("</svg>\n");
    s
}

/// Whether the chart draws `p`: finite, and positive on a log axis.
fn chart_keeps(c: &Chart, p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite() && (!c.x_log || p[0] > 0.0) && (!c.y_log || p[1] > 0.0)
}

/// Value range `(lo, hi)` of an axis over `vals` (and `extra`, e.g. reference lines), padded:
/// x 1.3 either way on a log axis, 6% on a linear one (not below 0 for data >= 0).
fn axis_range(vals: impl Iterator<Item = f64>, log: bool, extra: &[f64]) -> (f64, f64) {
    let vals = vals.chain(extra.iter().copied().filter(|v| !log || *v > 0.0));
    let (mut lo, mut hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo * 1.000001 {
            lo /= 2.0;
            hi *= 2.0;
        }
        (lo / 1.3, hi * 1.3)
    } else {
        // equal values, or equal but for rounding (1e-9 of their size): a span around them
        if hi - lo <= 1e-9 * lo.abs().max(hi.abs()) || hi - lo <= 1e-300 {
            lo -= 0.5 * lo.abs().max(1.0);
            hi += 0.5 * hi.abs().max(1.0);
        }
        let pad = 0.06 * (hi - lo);
        (
            if lo >= 0.0 && lo - pad < 0.0 {
                0.0
            } else {
                lo - pad
            },
            hi + pad,
        )
    }
}

/// The plot area of a chart \[px\] and the map from data to it.
struct ChartArea {
    /// Height of the chart \[px\].
    h: f64,
    x_log: bool,
    y_log: bool,
    /// Axis ranges (data units).
    x: (f64, f64),
    y: (f64, f64),
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    /// Series points not drawn (zero or negative on a log axis, not finite).
    dropped: usize,
    /// Canvas coordinates clamped ([`on_canvas`]).
    clamped: Cell<usize>,
}

impl ChartArea {
    fn new(c: &Chart, w: f64, h: f64) -> ChartArea {
        let all: Vec<[f64; 2]> = c
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(c.marks.iter().map(|m| m.1))
            .filter(|p| chart_keeps(c, p))
            .collect();
        let dropped = c
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| !chart_keeps(c, p))
            .count();
        let hl: Vec<f64> = c.h_lines.iter().map(|l| l.1).collect();
        ChartArea {
            h,
            x_log: c.x_log,
            y_log: c.y_log,
            x: axis_range(all.iter().map(|p| p[0]), c.x_log, &[]),
            y: axis_range(all.iter().map(|p| p[1]), c.y_log, &hl),
            left: 70.0,
            right: w - 170.0,
            top: 40.0 + 14.0 * c.notes.len() as f64,
            bottom: h - 50.0,
            dropped,
            clamped: Cell::new(0),
        }
    }

    /// Canvas x of the data value `x` \[px\].
    fn fx(&self, x: f64) -> f64 {
        let (x0, x1) = self.x;
        let (a, b, v) = if self.x_log {
            (x0.log10(), x1.log10(), x.log10())
        } else {
            (x0, x1, x)
        };
        on_canvas(
            self.left + (v - a) / (b - a) * (self.right - self.left),
            &self.clamped,
        )
    }

    /// Canvas y of the data value `y` \[px\].
    fn fy(&self, y: f64) -> f64 {
        let (y0, y1) = self.y;
        let (a, b, v) = if self.y_log {
            (y0.log10(), y1.log10(), y.log10())
        } else {
            (y0, y1, y)
        };
        on_canvas(
            self.bottom - (v - a) / (b - a) * (self.bottom - self.top),
            &self.clamped,
        )
    }
}

/// The title and the notes under it.
fn chart_title(s: &mut String, c: &Chart, a: &ChartArea) {
    let left = a.left;
    let _ = writeln!(
        s,
        "<text x=\"{left:.1}\" y=\"20\" font-size=\"14\">{}</text>",
        escape(&c.title)
    );
    for (i, n) in c.notes.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"{left:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"#444\">{}</text>",
            36.0 + 14.0 * i as f64,
            escape(n)
        );
    }
}

/// The frame of the plot area, the grid lines with their tick labels, the axis labels.
fn chart_axes(s: &mut String, c: &Chart, a: &ChartArea) {
    let (left, right, top, bottom) = (a.left, a.right, a.top, a.bottom);
    let _ = writeln!(s, "<rect x=\"{left:.1}\" y=\"{top:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"black\"/>", right - left, bottom - top);
    for v in ticks(a.x.0, a.x.1, a.x_log) {
        let x = a.fx(v);
        let _ = writeln!(s, "<line x1=\"{x:.1}\" y1=\"{top:.1}\" x2=\"{x:.1}\" y2=\"{bottom:.1}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>", bottom + 15.0, tick_label(v));
    }
    for v in ticks(a.y.0, a.y.1, a.y_log) {
        let y = a.fy(v);
        let _ = writeln!(s, "<line x1=\"{left:.1}\" y1=\"{y:.1}\" x2=\"{right:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{}</text>", left - 5.0, y + 4.0, tick_label(v));
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text>",
        0.5 * (left + right),
        a.h - 12.0,
        escape(&c.x_label)
    );
    let _ = writeln!(s, "<text transform=\"translate(16 {:.1}) rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">{}</text>", 0.5 * (top + bottom), escape(&c.y_label));
}

/// The dashed horizontal reference lines with their labels.
fn chart_h_lines(s: &mut String, c: &Chart, a: &ChartArea) {
    let (left, right) = (a.left, a.right);
    for (label, y) in &c.h_lines {
        if c.y_log && *y <= 0.0 {
            continue;
        }
        let yy = a.fy(*y);
        let _ = writeln!(s, "<line x1=\"{left:.1}\" y1=\"{yy:.1}\" x2=\"{right:.1}\" y2=\"{yy:.1}\" stroke=\"#c00\" stroke-dasharray=\"5 4\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"#c00\" text-anchor=\"end\">{}</text>", right - 3.0, yy - 3.0, escape(label));
    }
}

/// Every series: its line (if `line`), its dots, its legend entry.
fn chart_series(s: &mut String, c: &Chart, a: &ChartArea, dots: bool) {
    for (i, se) in c.series.iter().enumerate() {
        let pts: Vec<[f64; 2]> = se
            .points
            .iter()
            .copied()
            .filter(|p| chart_keeps(c, p))
            .collect();
        if se.line && pts.len() > 1 {
            let mut d = String::from("<polyline points=\"");
            for p in &pts {
                let _ = write!(d, "{:.1},{:.1} ", a.fx(p[0]), a.fy(p[1]));
            }
            let _ = writeln!(
                d,
                "\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>",
                se.colour
            );
            s.push_str(&d);
        }
        for p in pts.iter().filter(|_| dots || !se.line) {
            let _ = writeln!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"{}\"/>",
                a.fx(p[0]),
                a.fy(p[1]),
                se.colour
            );
        }
        let ly = a.top + 10.0 + 16.0 * i as f64;
        let _ = writeln!(s, "<circle cx=\"{:.1}\" cy=\"{ly:.1}\" r=\"4\" fill=\"{}\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>", a.right + 14.0, se.colour, a.right + 22.0, ly + 4.0, escape(&se.label));
    }
}

/// The highlighted points: a ring and a label.
fn chart_marks(s: &mut String, c: &Chart, a: &ChartArea) {
    for (label, p) in &c.marks {
        if !chart_keeps(c, p) {
            continue;
        }
        let _ = writeln!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"8\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>", a.fx(p[0]), a.fy(p[1]), a.fx(p[0]) + 10.0, a.fy(p[1]) - 8.0, escape(label));
    }
}

/// The notes under the plot area: points left out, coordinates clamped.
fn chart_footnotes(s: &mut String, a: &ChartArea) {
    let (left, bottom) = (a.left, a.bottom);
    if a.dropped > 0 {
        let _ = writeln!(s, "<text x=\"{left:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"#c00\">{} point(s) not drawn (zero or negative on a log axis)</text>", bottom + 30.0, a.dropped);
    }
    s.push_str(&clamp_note(a.clamped.get(), left, bottom + 42.0));
}

/// Least-squares slope and intercept of log10(y) against log10(x) over the points with
/// x, y > 0: the rate p of y = C x^p. `None` with fewer than two such points.
pub fn log_log_fit(points: &[[f64; 2]]) -> Option<(f64, f64)> {
    let q: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p[0] > 0.0 && p[1] > 0.0 && p[0].is_finite() && p[1].is_finite())
        .map(|p| (p[0].log10(), p[1].log10()))
        .collect();
    if q.len() < 2 {
        return None;
    }
    let n = q.len() as f64;
    let (mx, my) = (
        q.iter().map(|a| a.0).sum::<f64>() / n,
        q.iter().map(|a| a.1).sum::<f64>() / n,
    );
    let sxx: f64 = q.iter().map(|a| (a.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = q.iter().map(|a| (a.0 - mx) * (a.1 - my)).sum();
    let p = sxy / sxx;
    Some((p, my - p * mx))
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

    #[test]
    fn log_log_fit_recovers_a_power_law() {
        // y = 3 x^1.7 exactly
        let pts: Vec<[f64; 2]> = [0.5, 1.0, 2.0, 4.0]
            .iter()
            .map(|&x| [x, 3.0 * f64::powf(x, 1.7)])
            .collect();
        let (p, c) = log_log_fit(&pts).expect("four points");
        assert!((p - 1.7).abs() < 1e-12 && (10f64.powf(c) - 3.0).abs() < 1e-12);
        assert!(log_log_fit(&pts[..1]).is_none());
    }

    #[test]
    fn ticks_are_inside_the_range_and_evenly_spaced() {
        let t = ticks(0.0, 7.3, false);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0]);
        let l = ticks(0.3, 40.0, true);
        assert!(l.contains(&1.0) && l.contains(&10.0) && l.iter().all(|v| *v >= 0.3 && *v <= 40.0));
    }

    /// A series of values equal but for rounding (a quasi-static run's trigger values, all
    /// the trigger stress to 1e-13) used to give a tick step below their resolution, and
    /// the tick loop never ended.
    #[test]
    fn values_equal_but_for_rounding_get_a_few_ticks() {
        let (lo, hi) = axis_range([2000.0, 2000.0 * (1.0 + 1e-13)].into_iter(), false, &[]);
        assert!(lo < 2000.0 && hi > 2000.0 && hi - lo >= 1.0, "({lo}, {hi})");
        let t = ticks(lo, hi, false);
        assert!((2..=10).contains(&t.len()), "{t:?}");
        assert!(ticks(2000.0, 2000.0 + 1e-12, false).len() <= 100);
    }

    #[test]
    fn chart_leaves_out_nonpositive_points_on_a_log_axis_and_says_so() {
        let c = Chart {
            x_log: true,
            series: vec![Series {
                label: "a".into(),
                colour: "#d00".into(),
                points: vec![[0.0, 1.0], [1.0, 2.0], [10.0, 3.0]],
                line: true,
            }],
            ..Chart::default()
        };
        let svg = chart_svg(&c, 600.0, 400.0);
        assert!(svg.contains("1 point(s) not drawn"));
        assert_eq!(svg.matches("r=\"3.5\"").count(), 2);
    }

    /// No `inf` or `NaN` in the SVG text, and the note of the clamped coordinates.
    fn finite_with_note(svg: &str) {
        assert!(
            !svg.contains("inf") && !svg.contains("NaN"),
            "non-finite coordinate written: {svg}"
        );
        assert!(svg.contains("clamped to its edge"), "{svg}");
    }

    #[test]
    fn overflowing_coordinates_are_clamped_with_a_note() {
        // issue 12 item 7: 1e308 wrote `inf` into the SVG.
        let g = Geometry {
            outer: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            holes: vec![],
            cracks: vec![],
            arcs: vec![],
        };
        let path = vec![(
            "p".to_string(),
            "#d00".to_string(),
            vec![vec![[0.5, 0.5], [1e308, 1e308]]],
        )];
        finite_with_note(&paths_svg(&g, &path, 800.0));
        let huge = Geometry {
            outer: vec![[-1e308, 0.0], [1e308, 0.0], [1e308, 1e308], [-1e308, 1e308]],
            holes: vec![],
            cracks: vec![],
            arcs: vec![],
        };
        finite_with_note(&paths_svg(&huge, &[], 800.0));
        let c = Chart {
            series: vec![Series {
                label: "a".into(),
                colour: "#d00".into(),
                points: vec![[-1e308, 1.0], [1e308, 2.0]],
                line: true,
            }],
            ..Chart::default()
        };
        finite_with_note(&chart_svg(&c, 600.0, 400.0));
        // An ordinary drawing has no note.
        assert!(!paths_svg(&g, &[], 800.0).contains("clamped"));
    }
}
