//! Planar geometry: the primitives every module measures with, where points lie on the
//! boundary of the body, and the checks of the body and the crack polylines that run before
//! every meshing.
//!
//! - [`primitives`]: orientation ([`cross`]), projection on a segment
//!   ([`project_on_segment`]), distances, point in polygon, bounding boxes
//!   ([`bbox_diagonal`], [`smaller_side`]), the message format of a point ([`fmt_pt`]);
//! - [`boundary`]: the nearest spot of the outer polygon or a hole ([`locate_mouth`]), its
//!   point, the first crossing of an increment with the boundary ([`first_boundary_hit`]);
//! - [`curve`]: edges of the outline that are straight or circular arcs ([`Loop`]);
//! - [`topology`]: what each crack mouth lies on ([`end_touch`]) and into how many pieces
//!   the cracks cut the body ([`pieces`]);
//! - [`checks`]: [`validate`] and its tolerances, and the one rule for reserved boundary
//!   names ([`reserved_name`]).

pub mod boundary;
pub mod checks;
pub mod curve;
pub mod primitives;
pub mod topology;

pub use boundary::{
    first_boundary_hit, locate_mouth, locate_on_hole, locate_on_outer, outer_loop_marks,
    spot_point, BoundaryHit, HoleSpot, LoopMark, LoopMarkKind, MouthSpot,
};
pub use checks::{reserved_name, validate, validate_parts, Tolerances};
pub use curve::{drawn_outline, hole_loop, ArcGeom, Edge, Loop};
pub use primitives::{
    bbox_diagonal, circle_polygon, circle_segment_distance, cross, cross_vec, fmt_pt, fmt_seg,
    point_in_polygon, point_segment_distance, project_on_segment, segment_distance,
    segments_intersect, smaller_side, sub, triangle_centroid,
};
pub use topology::{end_touch, junction, mouths, pieces, Touch};

/// Scenes and helpers shared by the unit tests of the geometry modules.
#[cfg(test)]
pub(crate) mod testing {
    use std::collections::BTreeMap;

    use super::validate_parts;
    use crate::case::{Crack, CrackEnd, Hole, Point};
    use crate::error::{Error, Result};

    /// A crack through `points` with free segments.
    pub fn crack(points: &[Point], start: CrackEnd, end: CrackEnd) -> Crack {
        Crack {
            points: points.to_vec(),
            start,
            end,
            cohesive: vec![false; points.len() - 1],
        }
    }

    /// The unit square, counter-clockwise \[m\].
    pub const SQUARE: [Point; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    /// Validate `cracks` and `holes` in [`SQUARE`] with size_tip = 0.01 m, no boundary pieces.
    pub fn check(cracks: &[Crack], holes: &[Hole]) -> Result<()> {
        validate_parts(&SQUARE, holes, cracks, &BTreeMap::new(), 0.01)
    }

    /// The message of a geometry error (panics on anything else).
    pub fn msg(r: Result<()>) -> String {
        match r {
            Err(Error::Geometry(m)) => m,
            other => panic!("expected a geometry error, got {other:?}"),
        }
    }
}
