//! Case files: the scene, the material, the loads and every setting of a run.
//!
//! A case is JSON ([`CaseFile`], the raw serde form of [`raw`], unknown fields rejected) and
//! is validated once by [`Case::from_file`] / [`Case::from_json`] ([`validate`], one
//! function per section) into the typed [`Case`] that the rest of the program uses. The load
//! programme (the smooth ramps every load follows) is [`program`]. All quantities are SI: m,
//! Pa, J/m^2, kg/m^3, s. Angles are degrees in the file and radians inside [`Case`] (fields
//! named `*_rad`).
//!
//! `docs/case-file.md` documents the same fields for users.

pub mod plausibility;
pub mod warnings;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

pub mod initiation;
mod json_path;
pub mod program;
pub mod raw;
pub mod tools;
pub mod topology;
pub mod validate;

pub use program::{ramp_displacement, ramp_factor, ramp_time_at, ramp_velocity};
pub use raw::{
    BoundaryPiece, CaseFile, CohesiveFile, Component, CrackEnd, CrackFile, Criterion,
    DirectionState, GeometryFile, Hole, LoadFile, MaterialFile, MaterialModel, MeshFile, Method,
    OnCut, PropagationFile, Remesh, RingRule, SolverFile, ToolContactFile, ToolFile,
    ToolMotionFile, ToolShapeFile, ToolSide, TriggerFile, VelocityTransfer,
};
pub use tools::{Tool, ToolContact, ToolMotion, ToolShape};
pub use topology::{Arc, Turn};
pub use validate::{check_name, NAME_MAX};

/// A point in the plane \[m\].
pub type Point = [f64; 2];

// =========================================================================================
// Typed form (validated)
// =========================================================================================

/// A validated crack polyline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Crack {
    /// Points \[m\], at least two.
    pub points: Vec<Point>,
    /// What the first point is.
    pub start: CrackEnd,
    /// What the last point is.
    pub end: CrackEnd,
    /// Per segment (points.len() - 1 entries): true where the segment carries cohesive
    /// elements (grown increments), false where it is a free notch or has failed.
    pub cohesive: Vec<bool>,
}

impl Crack {
    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.points.len() - 1
    }

    /// Total length \[m\].
    pub fn length(&self) -> f64 {
        self.points.windows(2).map(|w| dist(w[0], w[1])).sum()
    }
}

/// Euclidean distance \[m\].
pub fn dist(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The body: outer polygon, holes, cracks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Counter-clockwise outer polygon \[m\].
    pub outer: Vec<Point>,
    /// Holes, as the file gave them \[m\].
    pub holes: Vec<Hole>,
    /// The cracks: the initial ones, then as grown \[m\].
    pub cracks: Vec<Crack>,
    /// Edges of the outer polygon or of polygon holes that are circular arcs.
    #[serde(default)]
    pub arcs: Vec<Arc>,
}

/// Validated material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Small-strain linear elastic or finite-strain neo-Hookean.
    pub model: MaterialModel,
    /// E \[Pa\].
    pub young_modulus: f64,
    /// nu \[-\].
    pub poisson_ratio: f64,
    /// rho \[kg/m^3\] (before mass scaling).
    pub density: f64,
}

impl Material {
    /// Lame's first parameter lambda = E nu / ((1+nu)(1-2nu)) \[Pa\].
    pub fn lambda(&self) -> f64 {
        let (e, nu) = (self.young_modulus, self.poisson_ratio);
        e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }
    /// Shear modulus mu = E / (2(1+nu)) \[Pa\].
    pub fn mu(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
    /// Plane-strain dilatational wave speed c = sqrt((lambda + 2 mu) / rho) \[m/s\].
    pub fn wave_speed(&self) -> f64 {
        ((self.lambda() + 2.0 * self.mu()) / self.density).sqrt()
    }
}

/// Validated bilinear cohesive law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CohesiveLaw {
    /// sigma_max \[Pa\].
    pub strength: f64,
    /// G_c \[J/m^2\].
    pub fracture_energy: f64,
    /// delta_0 / delta_f \[-\].
    pub elastic_fraction: f64,
    /// beta \[-\].
    pub shear_weight: f64,
    /// Contact penalty / initial stiffness \[-\].
    pub contact_factor: f64,
}

impl CohesiveLaw {
    /// Final separation delta_f = 2 G_c / sigma_max \[m\].
    pub fn delta_f(&self) -> f64 {
        2.0 * self.fracture_energy / self.strength
    }
    /// Separation at peak traction delta_0 \[m\].
    pub fn delta_0(&self) -> f64 {
        self.elastic_fraction * self.delta_f()
    }
    /// Initial stiffness K_0 = sigma_max / delta_0 \[Pa/m\].
    pub fn initial_stiffness(&self) -> f64 {
        self.strength / self.delta_0()
    }
}

/// Validated boundary condition; `boundary` is a key of [`Case::boundaries`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Load {
    /// Zero displacement of `components` (sorted, no repeats).
    Fixed {
        boundary: String,
        components: Vec<Component>,
    },
    /// Displacement of `component`: `velocity` \[m/s\] x [`ramp_displacement`] of
    /// `ramp_time` \[s\] (> 0).
    Displacement {
        boundary: String,
        component: Component,
        velocity: f64,
        ramp_time: f64,
    },
    /// Traction \[Pa\] on an edge piece: `traction` x [`ramp_factor`] of `ramp_time` \[s\]
    /// (>= 0).
    Traction {
        boundary: String,
        traction: Point,
        ramp_time: f64,
    },
}

impl Load {
    /// Name of the boundary piece the load acts on.
    pub fn boundary(&self) -> &str {
        match self {
            Load::Fixed { boundary, .. }
            | Load::Displacement { boundary, .. }
            | Load::Traction { boundary, .. } => boundary,
        }
    }
}

/// Validated mesh sizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshSizes {
    /// Edge length at a tip \[m\].
    pub size_tip: f64,
    /// Edge length along the crack \[m\].
    pub size_crack: f64,
    /// Edge length far from the crack \[m\].
    pub size_far: f64,
    /// Grading distance from a tip \[m\].
    pub tip_radius: f64,
    /// Grading distance from the crack \[m\].
    pub crack_radius: f64,
    /// gmsh 2D algorithm, 5 or 6.
    pub algorithm: u32,
    /// gmsh `Mesh.Smoothing` passes; `None`: the method's default ([`MeshSizes::smoothing_for`]).
    pub smoothing: Option<u32>,
    /// Time limit of one gmsh run \[s\].
    pub gmsh_timeout: f64,
    /// Full or patch remeshing (`mesh.remesh`).
    #[serde(default)]
    pub remesh: Remesh,
    /// Patch radius \[m\]; `None`: the default ([`crate::mesh::patch::patch_radius`]).
    #[serde(default)]
    pub patch_radius: Option<f64>,
}

impl MeshSizes {
    /// gmsh smoothing passes for `method`: the case's `mesh.smoothing`, else 1 for the
    /// explicit method (gmsh's default; better worst angles, a longer stable time step) and
    /// 0 for the quasi-static ones (no time step; about 40% less gmsh work per mesh).
    pub fn smoothing_for(&self, method: Method) -> u32 {
        self.smoothing
            .unwrap_or(if method.is_static() { 0 } else { 1 })
    }
}

/// Validated solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverSettings {
    /// Time step / stable limit \[-\].
    pub safety_factor: f64,
    /// End of the load programme \[s\]; `None` when the case does not say (only
    /// `mesh`/`check` allowed then).
    pub end_time: Option<f64>,
    /// Mass-proportional damping alpha \[1/s\].
    pub damping: f64,
    /// Density multiplier \[-\].
    pub mass_scaling: f64,
    /// History sampling interval \[s\]; `None` means end_time / 1000.
    pub output_interval: Option<f64>,
    /// Threads of the time-step loop.
    pub threads: usize,
    /// Explicit (default) or quasi-static increments.
    pub method: Method,
    /// Explicit mode: start at the static state at [`STATIC_START_FRACTION`] of the first
    /// trigger (linear elastic cases only).
    pub static_start: bool,
    /// Explicit mode: jump to the static state below each next trigger after a remesh
    /// (linear elastic cases only).
    #[serde(default)]
    pub bridge: bool,
    /// Explicit mode: how the velocity is carried onto a new mesh.
    #[serde(default)]
    pub velocity_transfer: VelocityTransfer,
}

/// The static start puts the explicit run where the trigger value is this fraction of the
/// trigger stress \[-\]: close enough to save most of the ramp-up, far enough below that the
/// explicit dynamics, not the static state, decide the trigger.
pub const STATIC_START_FRACTION: f64 = 0.9;

/// Validated trigger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Trigger {
    /// sigma_norm on the trigger ring ([`Propagation::trigger_radius`]) reaches this stress
    /// \[Pa\].
    Stress(f64),
    /// Tip cohesive damage reaches this value \[-\].
    Damage(f64),
}

/// Validated propagation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Propagation {
    /// da \[m\]
    pub increment_length: f64,
    /// Which extrema theta_P is the mean of.
    pub criterion: Criterion,
    /// Half-width of theta_Range \[rad\].
    pub theta_range_rad: f64,
    /// Sampling-ring radii \[m\], increasing.
    pub ring_radii: Vec<f64>,
    /// Angular resolution on the rings \[rad\].
    pub angle_step_rad: f64,
    /// When an increment starts.
    pub trigger: Trigger,
    /// Ring radius of the stress trigger \[m\].
    pub trigger_radius: f64,
    /// Most increments of a run.
    pub max_increments: usize,
    /// What happens when the path reaches a free boundary or a hole.
    pub on_cut: OnCut,
    /// Which state the direction is taken on.
    pub direction_state: DirectionState,
    /// Critical distance r_c \[m\]: GMTS reads the K + T field there; `ring_fractions`
    /// are fractions of it.
    pub critical_distance: f64,
    /// The rings were given as fractions of `critical_distance` (`ring_fractions`): the
    /// mesh was refined to resolve them ([`validate::RING_RESOLUTION`]).
    pub rings_from_critical_distance: bool,
    /// How the ring criterion picks and keeps the rings' extrema.
    pub ring_rule: RingRule,
    /// Tips (and surface sites) within this fraction of the smallest load factor (static
    /// modes) or of the largest trigger ratio (explicit) trigger together \[-\]
    /// (`propagation.trigger_tie`; default 1e-3, 0 in the explicit method).
    pub trigger_tie: f64,
}

/// A validated case: what every stage of the program reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// The file it came from (for messages); empty for cases built in code.
    pub source: PathBuf,
    /// Short identifier ([`check_name`]).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The body and its cracks.
    pub geometry: Geometry,
    /// Named boundary pieces, as the file gave them.
    pub boundaries: BTreeMap<String, BoundaryPiece>,
    /// Out-of-plane thickness (plane strain) \[m\].
    pub thickness: f64,
    pub material: Material,
    pub cohesive: CohesiveLaw,
    pub loads: Vec<Load>,
    pub mesh: MeshSizes,
    pub solver: SolverSettings,
    pub propagation: Propagation,
    /// Rigid tools driven into the body ([`tools`]); none in most cases.
    #[serde(default)]
    pub tools: Vec<Tool>,
    /// New cracks from the free surfaces ([`initiation`]); none: no initiation.
    #[serde(default)]
    pub initiation: Option<initiation::Initiation>,
}

/// Signed area of a polygon (positive when counter-clockwise) \[m^2\].
pub fn signed_area(poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        * 0.5
}

impl Case {
    /// Read and validate a case file.
    pub fn from_file(path: &Path) -> Result<Case> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::io(path, "cannot read case file", e))?;
        Case::from_json(&text, path)
    }

    /// Parse and validate case JSON; `path` is used in messages only.
    /// A UTF-8 byte order mark at the start (Windows editors write one) is skipped, as RFC
    /// 8259 section 8.1 allows.
    pub fn from_json(text: &str, path: &Path) -> Result<Case> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let raw: CaseFile = serde_json::from_str(text).map_err(|e| Error::CaseSyntax {
            path: path.to_path_buf(),
            message: match json_path::path_at(text, e.line(), e.column()) {
                Some(field) if !e.is_syntax() && !e.is_eof() => format!("{e} (in `{field}`)"),
                _ => e.to_string(),
            },
        })?;
        Case::validate(raw, path)
    }
}

#[cfg(test)]
mod tests;
