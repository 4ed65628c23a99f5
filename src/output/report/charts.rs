//! The x-y charts of a run report, built from what the run wrote and drawn by
//! [`crate::output::svg::chart_svg`] (hand-written SVG; see `docs/outputs.md` for why not a
//! plotting crate). A chart with nothing to draw is not made: the page says so instead.
//!
//! Long series (a run's history has a row per sampling interval, 1,000 or more) are thinned
//! to [`MAX_POINTS`] by keeping the lowest and highest point of each of `MAX_POINTS / 2`
//! equal slices, so that peaks survive ([`thin`]).

use crate::output::svg::{chart_svg_styled, Chart, Series, PALETTE};

use super::data::{numeric_fields, History, RunFiles};

/// Most points of one series on a chart.
pub const MAX_POINTS: usize = 800;
/// Chart size \[px\].
pub const CHART_W: f64 = 720.0;
pub const CHART_H: f64 = 380.0;

/// A drawn chart: its id on the page, the SVG, and how many points it holds (the page
/// writes it as `data-points`, which the tests read).
pub struct DrawnChart {
    pub id: String,
    pub svg: String,
    pub points: usize,
}

/// Draw `chart` (lines without dots if `line_dots` is false) unless it has no point.
fn drawn(id: &str, chart: Chart, line_dots: bool) -> Option<DrawnChart> {
    let points: usize = chart
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|p| p[0].is_finite() && p[1].is_finite())
                .count()
        })
        .sum();
    (points > 0).then(|| DrawnChart {
        id: id.to_string(),
        svg: chart_svg_styled(&chart, CHART_W, CHART_H, line_dots),
        points,
    })
}

/// At most [`MAX_POINTS`] of `pts` (in order), keeping each slice's extremes in y.
pub fn thin(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    if pts.len() <= MAX_POINTS {
        return pts;
    }
    let slices = MAX_POINTS / 2;
    let per = pts.len().div_ceil(slices);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for chunk in pts.chunks(per) {
        let lo = (0..chunk.len()).min_by(|&a, &b| chunk[a][1].total_cmp(&chunk[b][1]));
        let hi = (0..chunk.len()).max_by(|&a, &b| chunk[a][1].total_cmp(&chunk[b][1]));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            let (a, b) = (lo.min(hi), lo.max(hi));
            out.push(chunk[a]);
            if b != a {
                out.push(chunk[b]);
            }
        }
    }
    out
}

fn series(label: &str, colour: &str, points: Vec<[f64; 2]>, line: bool) -> Series {
    Series {
        label: label.into(),
        colour: colour.into(),
        points: thin(points),
        line,
    }
}

/// Column pairs (x scaled by `sx`, y by `sy`) of the history, rows where both are finite.
fn columns(h: &History, x: &str, y: &str, sx: f64, sy: f64) -> Vec<[f64; 2]> {
    match (h.column(x), h.column(y)) {
        (Some(xs), Some(ys)) => xs
            .iter()
            .zip(ys)
            .map(|(a, b)| [sx * a, sy * b])
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect(),
        _ => vec![],
    }
}

/// Load against load-point displacement: the sampled history, and the state at every
/// trigger (with the equilibrium state's load where it was recorded).
pub fn load_displacement(run: &RunFiles) -> Option<DrawnChart> {
    let h = &run.history;
    let mut s = vec![series(
        "sampled (history.csv)",
        PALETTE[1],
        columns(h, "load_displacement_m", "load_force_n", 1e3, 1.0),
        true,
    )];
    if let Some(p) = &run.path {
        let at: Vec<[f64; 2]> = p
            .increments
            .iter()
            .map(|i| [1e3 * i.load_displacement, i.load_force])
            .collect();
        s.push(series("at the triggers", PALETTE[0], at, false));
        let eq: Vec<[f64; 2]> = p
            .increments
            .iter()
            .filter_map(|i| Some([1e3 * i.load_displacement, i.static_load_force?]))
            .collect();
        if !eq.is_empty() {
            s.push(series(
                "equilibrium state at the triggers",
                PALETTE[2],
                eq,
                false,
            ));
        }
    }
    drawn(
        "load_displacement",
        Chart {
            title: "Load against load-point displacement".into(),
            x_label: "load-point displacement [mm]".into(),
            y_label: "load-point reaction [N]".into(),
            series: s,
            ..Chart::default()
        },
        false,
    )
}

/// A tool's force against its insertion depth (issue 14), from the tool columns of
/// `history.csv` (`src/propagate/history.rs` `tool_header`): the first tool's
/// `<name>_depth_m` against its `<name>_axial_force_n` and `<name>_lateral_force_n`. None
/// for a run without a tool.
pub fn tool_force(run: &RunFiles) -> Option<DrawnChart> {
    let h = &run.history;
    let depth = h.columns.iter().find(|c| c.ends_with("_depth_m"))?;
    let tool = depth.strip_suffix("_depth_m")?;
    let forces: Vec<&String> = h
        .columns
        .iter()
        .filter(|c| {
            c.strip_prefix(tool)
                .is_some_and(|rest| rest == "_axial_force_n" || rest == "_lateral_force_n")
        })
        .collect();
    let s = forces
        .iter()
        .enumerate()
        .map(|(i, f)| {
            series(
                f,
                PALETTE[i % PALETTE.len()],
                columns(h, depth, f, 1e3, 1.0),
                true,
            )
        })
        .collect();
    drawn(
        "tool_force",
        Chart {
            title: "Tool force against insertion depth".into(),
            x_label: format!("{depth} x 1e3 [mm]"),
            y_label: "force [N]".into(),
            series: s,
            ..Chart::default()
        },
        false,
    )
}

/// The energy columns of `history.csv` and their labels.
const ENERGIES: [(&str, &str); 5] = [
    ("external_work_j", "external work"),
    ("strain_energy_j", "strain"),
    ("kinetic_energy_j", "kinetic"),
    ("cohesive_dissipated_j", "cohesive, dissipated"),
    ("damping_work_j", "damping"),
];

/// The energies against time.
pub fn energies(run: &RunFiles) -> Option<DrawnChart> {
    let h = &run.history;
    let s = ENERGIES
        .iter()
        .enumerate()
        .map(|(i, (col, label))| {
            series(label, PALETTE[i], columns(h, "time_s", col, 1e3, 1.0), true)
        })
        .filter(|s| s.points.iter().any(|p| p[1] != 0.0))
        .collect();
    drawn(
        "energies",
        Chart {
            title: "Energies against time".into(),
            x_label: "time [ms]".into(),
            y_label: "energy [J]".into(),
            series: s,
            ..Chart::default()
        },
        false,
    )
}

/// The energy balance error against time, with the run's worst (after the floor) marked.
pub fn balance(run: &RunFiles) -> Option<DrawnChart> {
    let h = &run.history;
    let notes = run
        .summary
        .as_ref()
        .map(|s| {
            vec![format!(
                "|W_ext - (strain + kinetic + cohesive + damping)| / W_ext; worst once W_ext > {:.0}% of its peak: {:.2}%",
                100.0 * crate::propagate::BALANCE_FLOOR,
                100.0 * s.max_energy_balance_error
            )]
        })
        .unwrap_or_default();
    drawn(
        "balance",
        Chart {
            title: "Energy balance error against time".into(),
            x_label: "time [ms]".into(),
            y_label: "balance error [%]".into(),
            series: vec![series(
                "balance error",
                PALETTE[0],
                columns(h, "time_s", "energy_balance_error", 1e3, 100.0),
                true,
            )],
            notes,
            ..Chart::default()
        },
        false,
    )
}

/// The crack length against time.
pub fn crack_length(run: &RunFiles) -> Option<DrawnChart> {
    drawn(
        "crack_length",
        Chart {
            title: "Crack length against time".into(),
            x_label: "time [ms]".into(),
            y_label: "crack length, all cracks [mm]".into(),
            series: vec![series(
                "crack length",
                PALETTE[1],
                columns(&run.history, "time_s", "crack_length_m", 1e3, 1e3),
                true,
            )],
            ..Chart::default()
        },
        false,
    )
}

/// theta_P and the heading of every increment.
pub fn directions(run: &RunFiles) -> Option<DrawnChart> {
    let p = run.path.as_ref()?;
    let idx = |i: usize| (i + 1) as f64;
    let tp = p
        .increments
        .iter()
        .enumerate()
        .map(|(i, r)| [idx(i), r.theta_p_deg])
        .collect();
    let hd = p
        .increments
        .iter()
        .enumerate()
        .map(|(i, r)| [idx(i), r.heading_deg])
        .collect();
    drawn(
        "directions",
        Chart {
            title: "Direction taken at every increment".into(),
            x_label: "increment".into(),
            y_label: "angle [deg]".into(),
            series: vec![
                series("theta_P (from the crack's direction)", PALETTE[0], tp, true),
                series("heading (from +x, CCW)", PALETTE[1], hd, true),
            ],
            ..Chart::default()
        },
        true,
    )
}

/// The ring extrema of every increment: sigma_norm maxima and SED minima, one series per
/// ring.
pub fn rings(run: &RunFiles) -> Option<DrawnChart> {
    let p = run.path.as_ref()?;
    let n = p
        .increments
        .iter()
        .map(|r| r.theta_norm_deg.len().max(r.theta_sed_deg.len()))
        .max()
        .unwrap_or(0);
    let mut s = Vec::new();
    for k in 0..n {
        let pick = |sed: bool| -> Vec<[f64; 2]> {
            p.increments
                .iter()
                .enumerate()
                .filter_map(|(i, r)| {
                    let v = if sed {
                        &r.theta_sed_deg
                    } else {
                        &r.theta_norm_deg
                    };
                    Some([(i + 1) as f64, (*v.get(k)?)?])
                })
                .collect()
        };
        let ring = format!("ring {}", k + 1);
        s.push(series(
            &format!("sigma_norm max, {ring}"),
            PALETTE[k % 4],
            pick(false),
            false,
        ));
        s.push(series(
            &format!("SED min, {ring}"),
            PALETTE[4 + k % 4],
            pick(true),
            false,
        ));
    }
    drawn(
        "rings",
        Chart {
            title: "Ring extrema at every increment (inner ring first)".into(),
            x_label: "increment".into(),
            y_label: "angle from the crack's direction [deg]".into(),
            series: s,
            notes: vec!["a ring without a local extremum has no point".into()],
            ..Chart::default()
        },
        true,
    )
}

/// The trigger value at every increment.
pub fn trigger(run: &RunFiles) -> Option<DrawnChart> {
    let p = run.path.as_ref()?;
    let v = p
        .increments
        .iter()
        .enumerate()
        .map(|(i, r)| [(i + 1) as f64, r.trigger_value])
        .collect();
    drawn(
        "trigger",
        Chart {
            title: "Trigger value at every increment".into(),
            x_label: "increment".into(),
            y_label: "sigma_norm [Pa] or damage [-]".into(),
            series: vec![series("trigger value", PALETTE[3], v, true)],
            ..Chart::default()
        },
        true,
    )
}

/// Keys of the increment records the other charts and the table already show.
pub const SHOWN: [&str; 9] = [
    "iteration",
    "crack",
    "time",
    "load_factor",
    "load_displacement",
    "load_force",
    "static_load_force",
    "theta_p_deg",
    "heading_deg",
];

/// Every other number recorded per increment (K_I, K_II, T where a criterion records them,
/// or whatever later versions add): one chart per field, its name as the label (the unit is
/// in the name, by the records' convention).
pub fn recorded(run: &RunFiles) -> Vec<DrawnChart> {
    let mut skip: Vec<&str> = SHOWN.to_vec();
    skip.push("trigger_value");
    numeric_fields(&run.increments_raw, &skip)
        .into_iter()
        .enumerate()
        .filter_map(|(j, (key, vals))| {
            let pts = vals
                .iter()
                .enumerate()
                .filter_map(|(i, v)| Some([(i + 1) as f64, (*v)?]))
                .collect();
            drawn(
                &format!("recorded_{key}"),
                Chart {
                    title: format!("{key} at every increment"),
                    x_label: "increment".into(),
                    y_label: key.clone(),
                    series: vec![series(&key, PALETTE[j % PALETTE.len()], pts, true)],
                    ..Chart::default()
                },
                true,
            )
        })
        .collect()
}

/// The change of strain and kinetic energy at every remesh (the state mapping's error).
pub fn remeshes(run: &RunFiles) -> Option<DrawnChart> {
    let s = run.summary.as_ref()?;
    let rel = |a: f64, b: f64| {
        if b.abs() > 0.0 {
            100.0 * (a - b) / b.abs()
        } else {
            f64::NAN
        }
    };
    let strain = s
        .remeshes
        .iter()
        .map(|r| [r.iteration as f64, rel(r.strain_after, r.strain_before)])
        .collect();
    let kinetic = s
        .remeshes
        .iter()
        .map(|r| [r.iteration as f64, rel(r.kinetic_after, r.kinetic_before)])
        .collect();
    drawn(
        "remeshes",
        Chart {
            title: "Energy change at every remesh (after / before - 1)".into(),
            x_label: "iteration".into(),
            y_label: "change [%]".into(),
            series: vec![
                series("strain energy", PALETTE[1], strain, true),
                series("kinetic energy", PALETTE[3], kinetic, true),
            ],
            ..Chart::default()
        },
        true,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_peak_and_the_order() {
        let pts: Vec<[f64; 2]> = (0..10_000)
            .map(|i| [i as f64, if i == 4321 { 99.0 } else { (i as f64).sin() }])
            .collect();
        let t = thin(pts);
        assert!(t.len() <= MAX_POINTS);
        assert!(t.iter().any(|p| p[1] == 99.0), "the peak survives");
        assert!(t.windows(2).all(|w| w[0][0] < w[1][0]), "x in order");
        assert_eq!(thin(vec![[0.0, 1.0]]).len(), 1);
    }
}
