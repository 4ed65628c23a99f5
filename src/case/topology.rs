//! The case file's settings for the body's topology (issue 15): circular arcs in the
//! outline (`geometry.arcs`), same in the file and in the validated case, and their
//! validation (called from [`super::validate`]). Documented for users in
//! `docs/topology.md`.

use serde::{Deserialize, Serialize};

use super::raw::{GeometryFile, Hole};
use super::Point;
use crate::error::{Error, Result};

/// Which way an arc runs round its centre, from the edge's first point to its second.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Turn {
    /// Counter-clockwise (a bulge out of a counter-clockwise outline: a disc, a semicircle).
    Ccw,
    /// Clockwise (a bulge into it: a rounded notch).
    Cw,
}

/// An edge of the outer polygon, or of a polygon hole, that is a circular arc (gmsh
/// `Circle`). Same in the file and in the validated [`super::Geometry`].
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Arc {
    /// The polygon hole whose edge this is \[-\]; absent: the outer polygon.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hole: Option<usize>,
    /// The edge \[-\]: from point `edge` to point `edge + 1` (the last point to the first).
    pub edge: usize,
    /// Centre of the circle \[m\]; both ends of the edge lie on it.
    pub center: Point,
    /// `ccw` or `cw`: which way the arc runs round the centre from the edge's first point.
    pub turn: Turn,
}

/// Reads `geometry.arcs` and the sizes of the loops; produces nothing (the arcs are kept as
/// written). Each names an existing edge of the outer polygon or of a polygon hole, once,
/// with a finite centre. Where the centre lies (both ends on its circle) is
/// [`crate::geometry::validate`]'s.
pub(super) fn arcs(err: &dyn Fn(String, String) -> Error, g: &GeometryFile) -> Result<()> {
    for (k, a) in g.arcs.iter().enumerate() {
        let f = format!("geometry.arcs[{k}]");
        if !(a.center[0].is_finite() && a.center[1].is_finite()) {
            return Err(err(
                format!("{f}.center"),
                "expected finite coordinates".into(),
            ));
        }
        let n = match a.hole {
            None => g.outer.len(),
            Some(h) => match g.holes.get(h) {
                Some(Hole::Polygon { .. }) => {
                    return Err(err(
                        format!("{f}.hole"),
                        "arcs on polygon holes are not supported yet (a circle hole is exact); expected no `hole`".into(),
                    ))
                }
                Some(Hole::Circle { .. }) => {
                    return Err(err(
                        format!("{f}.hole"),
                        format!("hole {h} is a circle already; arcs go on polygon holes"),
                    ))
                }
                None => {
                    return Err(err(
                        format!("{f}.hole"),
                        format!("hole {h} does not exist: the case has {} holes", g.holes.len()),
                    ))
                }
            },
        };
        if a.edge >= n {
            return Err(err(
                format!("{f}.edge"),
                format!("edge {} does not exist: the polygon has {n} edges", a.edge),
            ));
        }
        if g.arcs[..k]
            .iter()
            .any(|b| b.hole == a.hole && b.edge == a.edge)
        {
            return Err(err(
                format!("{f}.edge"),
                format!("edge {} has an arc already", a.edge),
            ));
        }
    }
    Ok(())
}
