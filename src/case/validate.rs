//! Validation: the raw file ([`CaseFile`]) into the typed [`Case`], one function per section.
//!
//! Each section function reads its part of the file (and, where a default or a rule depends
//! on it, an already validated earlier section), checks every value, applies the defaults
//! documented in [`super::raw`] and returns the typed part; [`Case::validate`] calls them in
//! the order of the file and assembles the [`Case`]. The first error wins, as
//! [`Error::CaseValue`] naming the file, the field (`mesh.size_tip`, `loads[1].boundary`, ...)
//! and what was expected. Geometry-level checks of the cracks against the body
//! (intersections, distances) are [`crate::geometry::validate`]'s.

use std::collections::BTreeMap;
use std::path::Path;

use super::raw::{
    BoundaryPiece, CaseFile, CohesiveFile, Component, GeometryFile, Hole, LoadFile, MaterialFile,
    MaterialModel, MeshFile, OnCut, PropagationFile, SolverFile, ToolFile, ToolMotionFile,
    ToolShapeFile, TriggerFile,
};
use super::tools::{self as tl, Tool, ToolContact, ToolMotion};
use super::{
    Case, CohesiveLaw, Crack, Criterion, Geometry, Load, Material, MeshSizes, Point, Propagation,
    SolverSettings, Trigger,
};
use crate::error::{Error, Result};

/// Longest case name \[characters\].
pub const NAME_MAX: usize = 64;

/// The rule for a case's `name`: 1 to [`NAME_MAX`] characters, each an ASCII letter, a
/// digit, `_`, `-`, `.` or `+`, not starting with `.` or `-`. The name goes into every
/// `.geo` (a comment), `path.json`, `summary.json` and chart titles; the narrow set keeps it
/// printable, a valid file name, and free of anything gmsh could read as code (the `.geo`
/// writer also passes it through [`crate::mesh::gmsh::GeoText`]). Returns what is wrong.
pub fn check_name(name: &str) -> std::result::Result<(), String> {
    if name.is_empty() || name.chars().count() > NAME_MAX {
        return Err(format!(
            "expected 1 to {NAME_MAX} characters, found {}",
            name.chars().count()
        ));
    }
    if let Some(ch) = name
        .chars()
        .find(|&ch| !(ch.is_ascii_alphanumeric() || "_-.+".contains(ch)))
    {
        return Err(format!(
            "{name:?} holds {ch:?}: expected ASCII letters, digits, '_', '-', '.' or '+'"
        ));
    }
    if name.starts_with(['.', '-']) {
        return Err(format!(
            "{name:?} starts with '.' or '-'; expected a letter, a digit, '_' or '+'"
        ));
    }
    Ok(())
}

/// Builds the errors of one case file and holds the common value checks.
pub(super) struct Checker<'a> {
    path: &'a Path,
}

impl Checker<'_> {
    pub(super) fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::CaseValue {
            path: self.path.to_path_buf(),
            field: field.into(),
            message: message.into(),
        }
    }
    pub(super) fn positive(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                field,
                format!("expected a finite positive number, found {v}"),
            ))
        }
    }
    pub(super) fn finite_point(&self, field: &str, p: Point) -> Result<Point> {
        if p[0].is_finite() && p[1].is_finite() {
            Ok(p)
        } else {
            Err(self.err(
                field,
                format!("expected finite coordinates, found [{}, {}]", p[0], p[1]),
            ))
        }
    }
}

impl Case {
    /// Validate a raw case into a typed one, section by section (module doc); `path` is
    /// used in messages and kept as [`Case::source`]. Geometry-level checks of the crack
    /// against the body (intersections, distances) are done by
    /// [`crate::geometry::validate`].
    pub fn validate(raw: CaseFile, path: &Path) -> Result<Case> {
        let c = Checker { path };
        name_and_description(&c, &raw.name, &raw.description)?;
        let cracks = geometry(&c, &raw.geometry, raw.initiation.is_some())?;
        boundaries(&c, &raw.boundaries, &raw.geometry)?;
        let thickness = c.positive("thickness", raw.thickness)?;
        let material = material(&c, &raw.material)?;
        let cohesive = cohesive(&c, &raw.cohesive)?;
        let loads = loads(&c, &raw.loads, &raw.boundaries)?;
        let mesh = mesh(&c, &raw.mesh)?;
        let solver = solver(&c, &raw.solver, &material)?;
        let mut propagation = propagation(&c, &raw.propagation, &mesh, &cohesive, &material)?;
        if raw.propagation.trigger_tie.is_none() && solver.method == super::raw::Method::Explicit {
            // the explicit method's old rule, unchanged: only the tips past their limit
            propagation.trigger_tie = 0.0;
        }
        let tools = tools(
            &c,
            &raw.tools,
            &raw.geometry,
            (&material, &mesh, &solver, &propagation),
        )?;
        tool_direction_state(&c, &raw.propagation, &tools, &mut propagation)?;
        let mesh = refine_for_rings(mesh, &raw.propagation, &propagation);
        let err = |f: String, m: String| c.err(f, m);
        let initiation =
            super::initiation::initiation(&err, raw.initiation.as_ref(), &mesh, &propagation)?;
        Ok(Case {
            source: path.to_path_buf(),
            name: raw.name,
            description: raw.description,
            geometry: Geometry {
                outer: raw.geometry.outer,
                holes: raw.geometry.holes,
                cracks,
                arcs: raw.geometry.arcs,
            },
            boundaries: raw.boundaries,
            thickness,
            material,
            cohesive,
            loads,
            mesh,
            solver,
            propagation,
            tools,
            initiation,
        })
    }
}

/// Reads `name` and `description`; produces nothing. The name follows [`check_name`]; the
/// description holds no control character but line breaks and tabs.
fn name_and_description(c: &Checker, name: &str, description: &str) -> Result<()> {
    check_name(name).map_err(|m| c.err("name", m))?;
    if let Some(ch) = description
        .chars()
        .find(|&ch| ch.is_control() && ch != '\n' && ch != '\t')
    {
        return Err(c.err(
            "description",
            format!("holds the control character U+{:04X}; expected text (line breaks and tabs allowed)", ch as u32),
        ));
    }
    Ok(())
}

/// Reads `geometry`; produces the initial cracks (no segment cohesive yet). The outer
/// polygon has at least 3 finite points and is counter-clockwise (its arcs counted); holes
/// and arcs are well formed; there is at least one crack (unless `initiates`: the case has
/// an `initiation` section, cracks may start from the surfaces), each of at least 2 finite
/// points (a crack may have two mouths: from the boundary into a hole, say).
fn geometry(c: &Checker, g: &GeometryFile, initiates: bool) -> Result<Vec<Crack>> {
    if g.outer.len() < 3 {
        return Err(c.err(
            "geometry.outer",
            format!("expected at least 3 points, found {}", g.outer.len()),
        ));
    }
    for (i, p) in g.outer.iter().enumerate() {
        c.finite_point(&format!("geometry.outer[{i}]"), *p)?;
    }
    let err = |f: String, m: String| c.err(f, m);
    super::topology::arcs(&err, g)?;
    let area = crate::geometry::Loop::new(&g.outer, &g.arcs, None).signed_area();
    if !(area > 0.0) {
        return Err(c.err(
            "geometry.outer",
            format!("expected a counter-clockwise polygon (positive signed area), found signed area {area:e} m^2"),
        ));
    }
    for (i, h) in g.holes.iter().enumerate() {
        hole(c, i, h)?;
    }
    if g.cracks.is_empty() && !initiates {
        return Err(c.err(
            "geometry.cracks",
            "expected at least one initial crack (or an `initiation` section: cracks that start from the surfaces)",
        ));
    }
    let mut cracks = Vec::new();
    for (i, cr) in g.cracks.iter().enumerate() {
        let f = format!("geometry.cracks[{i}]");
        if cr.points.len() < 2 {
            return Err(c.err(
                format!("{f}.points"),
                format!("expected at least 2 points, found {}", cr.points.len()),
            ));
        }
        for (j, p) in cr.points.iter().enumerate() {
            c.finite_point(&format!("{f}.points[{j}]"), *p)?;
        }
        cracks.push(Crack {
            points: cr.points.clone(),
            start: cr.start,
            end: cr.end,
            cohesive: vec![false; cr.points.len() - 1],
        });
    }
    Ok(cracks)
}

/// Reads `geometry.holes[i]`; produces nothing. A circle has a finite centre and a positive
/// radius, a polygon at least 3 finite points.
fn hole(c: &Checker, i: usize, h: &Hole) -> Result<()> {
    match h {
        Hole::Circle { center, radius } => {
            c.finite_point(&format!("geometry.holes[{i}].circle.center"), *center)?;
            c.positive(&format!("geometry.holes[{i}].circle.radius"), *radius)?;
        }
        Hole::Polygon { points } => {
            if points.len() < 3 {
                return Err(c.err(
                    format!("geometry.holes[{i}].polygon.points"),
                    "expected at least 3 points",
                ));
            }
            for (j, p) in points.iter().enumerate() {
                c.finite_point(&format!("geometry.holes[{i}].polygon.points[{j}]"), *p)?;
            }
        }
    }
    Ok(())
}

/// Reads `boundaries` and the number of outer edges and holes of `geometry`; produces
/// nothing (the pieces are kept as written). Names are ASCII letters, digits, `_` or `-`;
/// edges and holes exist. Where a piece lies, and which names are reserved for the mesh's
/// own groups, is [`crate::geometry::validate`]'s.
fn boundaries(
    c: &Checker,
    boundaries: &BTreeMap<String, BoundaryPiece>,
    g: &GeometryFile,
) -> Result<()> {
    let n_outer = g.outer.len();
    for (name, piece) in boundaries {
        let f = format!("boundaries.{name}");
        if name.is_empty()
            || !name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
        {
            return Err(c.err(
                format!("boundaries.{}", name.escape_debug()),
                "expected a name of ASCII letters, digits, '_' or '-'",
            ));
        }
        match piece {
            BoundaryPiece::Edge(e) | BoundaryPiece::EdgePart { edge: e, .. } if *e >= n_outer => {
                return Err(c.err(
                    f,
                    format!(
                        "edge {e} does not exist: the outer polygon has {n_outer} edges (0..{})",
                        n_outer - 1
                    ),
                ));
            }
            BoundaryPiece::Hole(h) if *h >= g.holes.len() => {
                return Err(c.err(
                    f,
                    format!(
                        "hole {h} does not exist: the case has {} holes",
                        g.holes.len()
                    ),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Reads `material`; produces the [`Material`]. E and rho are positive, nu in (-1, 0.5).
fn material(c: &Checker, m: &MaterialFile) -> Result<Material> {
    c.positive("material.young_modulus", m.young_modulus)?;
    c.positive("material.density", m.density)?;
    if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
        return Err(c.err(
            "material.poisson_ratio",
            format!("expected a value in (-1, 0.5), found {}", m.poisson_ratio),
        ));
    }
    Ok(Material {
        model: m.model,
        young_modulus: m.young_modulus,
        poisson_ratio: m.poisson_ratio,
        density: m.density,
    })
}

/// Reads `cohesive`; produces the [`CohesiveLaw`] with its defaults (elastic fraction
/// 0.01, shear weight 1, contact factor 10).
fn cohesive(c: &Checker, co: &CohesiveFile) -> Result<CohesiveLaw> {
    c.positive("cohesive.strength", co.strength)?;
    c.positive("cohesive.fracture_energy", co.fracture_energy)?;
    let elastic_fraction = co.elastic_fraction.unwrap_or(0.01);
    if !(elastic_fraction > 0.0 && elastic_fraction < 1.0) {
        return Err(c.err(
            "cohesive.elastic_fraction",
            format!("expected a value in (0, 1), found {elastic_fraction}"),
        ));
    }
    let shear_weight = co.shear_weight.unwrap_or(1.0);
    c.positive("cohesive.shear_weight", shear_weight)?;
    let contact_factor = co.contact_factor.unwrap_or(10.0);
    c.positive("cohesive.contact_factor", contact_factor)?;
    Ok(CohesiveLaw {
        strength: co.strength,
        fracture_energy: co.fracture_energy,
        elastic_fraction,
        shear_weight,
        contact_factor,
    })
}

/// Reads `loads` and the names and kinds of `boundaries`; produces the [`Load`]s in file
/// order. Each names a known boundary piece; see [`load`] for the rest.
fn loads(
    c: &Checker,
    loads: &[LoadFile],
    boundaries: &BTreeMap<String, BoundaryPiece>,
) -> Result<Vec<Load>> {
    let mut out = Vec::new();
    for (i, l) in loads.iter().enumerate() {
        let f = format!("loads[{i}]");
        let b = l.boundary();
        if !boundaries.contains_key(b) {
            let known: Vec<&str> = boundaries.keys().map(|s| s.as_str()).collect();
            return Err(c.err(
                format!("{f}.boundary"),
                format!("no boundary piece named `{b}`; known: {}", known.join(", ")),
            ));
        }
        out.push(load(c, &f, l, boundaries.get(b))?);
    }
    refuse_contradictions(c, &out)?;
    Ok(out)
}

/// Refuses two loads that prescribe the displacement of the same component of the same
/// boundary piece (fixed and driven, or driven twice): the body cannot do both, and the
/// solver would silently keep one of them.
fn refuse_contradictions(c: &Checker, loads: &[Load]) -> Result<()> {
    let prescribed = |l: &Load| -> Vec<Component> {
        match l {
            Load::Fixed { components, .. } => components.clone(),
            Load::Displacement { component, .. } => vec![*component],
            Load::Traction { .. } => vec![],
        }
    };
    for (j, lj) in loads.iter().enumerate() {
        for (i, li) in loads[..j].iter().enumerate() {
            if li.boundary() != lj.boundary() {
                continue;
            }
            let pi = prescribed(li);
            if let Some(comp) = prescribed(lj).into_iter().find(|k| pi.contains(k)) {
                return Err(c.err(
                    format!("loads[{j}]"),
                    format!(
                        "prescribes the {} displacement of boundary `{}` that loads[{i}] \
                         already prescribes (fixed and moved, or moved twice); keep one",
                        ["x", "y"][comp.index()],
                        lj.boundary()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Reads one load (`f` is its field, `loads[i]`) and the boundary `piece` it names;
/// produces the [`Load`]. A fixed load holds at least one component (sorted, repeats
/// dropped); a displacement has a finite velocity and a positive ramp time; a traction is
/// finite, acts on an edge piece (not a point) and has a finite non-negative ramp time.
fn load(c: &Checker, f: &str, l: &LoadFile, piece: Option<&BoundaryPiece>) -> Result<Load> {
    Ok(match l {
        LoadFile::Fixed {
            boundary,
            components,
        } => {
            if components.is_empty() {
                return Err(c.err(
                    format!("{f}.components"),
                    "expected at least one of \"x\", \"y\"",
                ));
            }
            let mut comps = components.clone();
            comps.sort();
            comps.dedup();
            Load::Fixed {
                boundary: boundary.clone(),
                components: comps,
            }
        }
        LoadFile::Displacement {
            boundary,
            component,
            velocity,
            ramp_time,
        } => {
            if !velocity.is_finite() {
                return Err(c.err(format!("{f}.velocity"), "expected a finite number"));
            }
            c.positive(&format!("{f}.ramp_time"), *ramp_time)?;
            Load::Displacement {
                boundary: boundary.clone(),
                component: *component,
                velocity: *velocity,
                ramp_time: *ramp_time,
            }
        }
        LoadFile::Traction {
            boundary,
            traction,
            ramp_time,
        } => {
            c.finite_point(&format!("{f}.traction"), *traction)?;
            if matches!(piece, Some(BoundaryPiece::Point(_))) {
                return Err(c.err(
                    format!("{f}.boundary"),
                    format!("a traction needs an edge piece, `{boundary}` is a point"),
                ));
            }
            if !(ramp_time.is_finite() && *ramp_time >= 0.0) {
                return Err(c.err(
                    format!("{f}.ramp_time"),
                    "expected a finite non-negative number",
                ));
            }
            Load::Traction {
                boundary: boundary.clone(),
                traction: *traction,
                ramp_time: *ramp_time,
            }
        }
    })
}

/// Reads `mesh`; produces the [`MeshSizes`] with their defaults (tip radius 20 size_tip,
/// crack radius 20 size_crack, algorithm 6, gmsh timeout 120 s; smoothing stays `None`
/// for the method to decide, [`MeshSizes::smoothing_for`]). Sizes are positive and
/// ordered tip <= crack <= far; the algorithm is 5 or 6; smoothing at most 10 passes.
fn mesh(c: &Checker, ms: &MeshFile) -> Result<MeshSizes> {
    let size_tip = c.positive("mesh.size_tip", ms.size_tip)?;
    let size_crack = c.positive("mesh.size_crack", ms.size_crack)?;
    let size_far = c.positive("mesh.size_far", ms.size_far)?;
    if size_tip > size_crack || size_crack > size_far {
        return Err(c.err("mesh", format!("expected size_tip <= size_crack <= size_far, found {size_tip} / {size_crack} / {size_far}")));
    }
    let tip_radius = c.positive("mesh.tip_radius", ms.tip_radius.unwrap_or(20.0 * size_tip))?;
    let crack_radius = c.positive(
        "mesh.crack_radius",
        ms.crack_radius.unwrap_or(20.0 * size_crack),
    )?;
    let algorithm = ms.algorithm.unwrap_or(6);
    if algorithm != 5 && algorithm != 6 {
        return Err(c.err("mesh.algorithm", format!("expected 5 (Delaunay) or 6 (Frontal-Delaunay), found {algorithm} (8 crashes gmsh 4.8.4)")));
    }
    let smoothing = ms.smoothing;
    if let Some(smoothing) = smoothing.filter(|&n| n > 10) {
        return Err(c.err(
            "mesh.smoothing",
            format!("expected 0 to 10 smoothing passes, found {smoothing}"),
        ));
    }
    let gmsh_timeout = c.positive("mesh.gmsh_timeout", ms.gmsh_timeout.unwrap_or(120.0))?;
    let patch_radius = match ms.patch_radius {
        Some(r) => Some(c.positive("mesh.patch_radius", r)?),
        None => None,
    };
    Ok(MeshSizes {
        size_tip,
        size_crack,
        size_far,
        tip_radius,
        crack_radius,
        algorithm,
        smoothing,
        gmsh_timeout,
        remesh: ms.remesh.unwrap_or_default(),
        patch_radius,
    })
}

/// Reads `solver` and the validated material's model; produces the [`SolverSettings`]
/// with their defaults (safety factor 0.7, no damping, no mass scaling, 1 thread, the
/// explicit method, no static start; `end_time` and `output_interval` stay optional). The
/// static start is refused for a neo-Hookean body.
fn solver(c: &Checker, s: &SolverFile, material: &Material) -> Result<SolverSettings> {
    let safety_factor = s.safety_factor.unwrap_or(0.7);
    if !(safety_factor > 0.0 && safety_factor.is_finite()) {
        return Err(c.err(
            "solver.safety_factor",
            format!("expected a positive number, found {safety_factor}"),
        ));
    }
    if let Some(t) = s.end_time {
        c.positive("solver.end_time", t)?;
    }
    let damping = s.damping.unwrap_or(0.0);
    if !(damping >= 0.0 && damping.is_finite()) {
        return Err(c.err(
            "solver.damping",
            format!("expected a finite non-negative number, found {damping}"),
        ));
    }
    let mass_scaling = s.mass_scaling.unwrap_or(1.0);
    if !(mass_scaling >= 1.0 && mass_scaling.is_finite()) {
        return Err(c.err(
            "solver.mass_scaling",
            format!("expected a finite number >= 1, found {mass_scaling}"),
        ));
    }
    if let Some(dt) = s.output_interval {
        c.positive("solver.output_interval", dt)?;
    }
    let threads = s.threads.unwrap_or(1);
    if threads == 0 {
        return Err(c.err("solver.threads", "expected at least 1"));
    }
    let static_start = s.static_start.unwrap_or(false);
    if static_start && material.model != MaterialModel::LinearElastic {
        return Err(c.err(
            "solver.static_start",
            "the static start is the linear elastic static state; a neo-Hookean body is \
             far from it at the trigger (strains of tens of percent), so it must ramp up \
             explicitly: remove `static_start` or set it to false",
        ));
    }
    let bridge = s.bridge.unwrap_or(false);
    if bridge && material.model != MaterialModel::LinearElastic {
        return Err(c.err(
            "solver.bridge",
            "the bridge jumps to the linear elastic static state; a neo-Hookean body is far \
             from it (strains of tens of percent), so it must march explicitly: remove \
             `bridge` or set it to false",
        ));
    }
    Ok(SolverSettings {
        bridge,
        velocity_transfer: s.velocity_transfer.unwrap_or_default(),
        safety_factor,
        end_time: s.end_time,
        damping,
        mass_scaling,
        output_interval: s.output_interval,
        threads,
        method: s.method.unwrap_or_default(),
        static_start,
    })
}

/// Reads `propagation`, the validated tip size (defaults of da and the rings) and the
/// cohesive strength (default trigger stress); produces the [`Propagation`] settings, angles
/// in radians. Defaults: da = 4 size_tip, the mean criterion, theta_range 70.5 deg, rings
/// at 4, 6, 8 size_tip, angle step 0.5 deg, the stress trigger at the cohesive strength on
/// the innermost ring, 200 increments, run until failed, the equilibrium state.
fn propagation(
    c: &Checker,
    p: &PropagationFile,
    mesh: &MeshSizes,
    cohesive: &CohesiveLaw,
    material: &Material,
) -> Result<Propagation> {
    let size_tip = mesh.size_tip;
    let increment_length = c.positive(
        "propagation.increment_length",
        p.increment_length.unwrap_or(4.0 * size_tip),
    )?;
    let theta_range = p.theta_range.unwrap_or(70.5);
    if !(theta_range > 0.0 && theta_range < 90.0) {
        return Err(c.err(
            "propagation.theta_range",
            format!("expected degrees in (0, 90), found {theta_range}"),
        ));
    }
    let critical_distance = c.positive(
        "propagation.critical_distance",
        p.critical_distance
            .unwrap_or_else(|| default_critical_distance(material, cohesive)),
    )?;
    let ring_radii = match &p.ring_fractions {
        Some(f) => ring_fractions(c, p, f, critical_distance)?,
        None => ring_radii(c, p, size_tip)?,
    };
    let criterion = p.criterion.unwrap_or(Criterion::Mean);
    if criterion.is_k_based() && material.model != MaterialModel::LinearElastic {
        return Err(c.err(
            "propagation.criterion",
            format!(
                "`{}` takes the angle from the small-strain interaction integral; a \
                 neo-Hookean body needs a ring criterion (`mean`, `sigma_norm` or `sed`)",
                criterion.name()
            ),
        ));
    }
    let angle_step = p.angle_step.unwrap_or(0.5);
    if !(angle_step > 0.0 && angle_step <= 10.0) {
        return Err(c.err(
            "propagation.angle_step",
            format!("expected degrees in (0, 10], found {angle_step}"),
        ));
    }
    let trigger = trigger(c, p, cohesive)?;
    let trigger_radius = c.positive(
        "propagation.trigger_radius",
        p.trigger_radius.unwrap_or(ring_radii[0]),
    )?;
    Ok(Propagation {
        increment_length,
        criterion,
        theta_range_rad: theta_range.to_radians(),
        ring_radii,
        angle_step_rad: angle_step.to_radians(),
        trigger,
        trigger_radius,
        max_increments: p.max_increments.unwrap_or(200),
        on_cut: p.on_cut.unwrap_or(OnCut::RunUntilFailed),
        // The equilibrium state (`DirectionState`'s default) for both materials: the stress
        // waves of the explicit state put a symmetric crack 4.2 deg off straight and curl the
        // beam; on the gelatin they scatter the path by 0.11-0.17 mm between equally fine
        // meshes (0.002-0.008 mm on the equilibrium state).
        direction_state: p.direction_state.unwrap_or_default(),
        critical_distance,
        rings_from_critical_distance: p.ring_fractions.is_some(),
        ring_rule: p.ring_rule.unwrap_or_default(),
        trigger_tie: trigger_tie(c, p)?,
    })
}

/// The default critical distance \[m\] (`propagation.critical_distance`): the point-method
/// critical distance r_c = (1 / 2 pi) (K_Ic / sigma_max)^2 with K_Ic^2 = E' G_c,
/// E' = E / (1 - nu^2) (plane strain; Taylor 2007, eq. 2.6), from the material and the
/// cohesive law.
pub fn default_critical_distance(material: &Material, cohesive: &CohesiveLaw) -> f64 {
    let nu = material.poisson_ratio;
    let e_prime = material.young_modulus / (1.0 - nu * nu);
    e_prime * cohesive.fracture_energy
        / (2.0 * std::f64::consts::PI * cohesive.strength * cohesive.strength)
}

/// Reads `propagation.ring_fractions` (each > 0, strictly increasing, at least one; not
/// with `ring_radii`) and the critical distance r_c \[m\]; produces the ring radii
/// fraction x r_c \[m\].
fn ring_fractions(
    c: &Checker,
    p: &PropagationFile,
    fractions: &[f64],
    r_c: f64,
) -> Result<Vec<f64>> {
    if p.ring_radii.is_some() {
        return Err(c.err(
            "propagation.ring_fractions",
            "give the rings either as `ring_radii` [m] or as `ring_fractions` of \
             `critical_distance`, not both",
        ));
    }
    if fractions.is_empty() {
        return Err(c.err(
            "propagation.ring_fractions",
            "expected at least one fraction",
        ));
    }
    for (i, f) in fractions.iter().enumerate() {
        c.positive(&format!("propagation.ring_fractions[{i}]"), *f)?;
        if i > 0 && *f <= fractions[i - 1] {
            return Err(c.err(
                "propagation.ring_fractions",
                "expected strictly increasing fractions",
            ));
        }
    }
    Ok(fractions.iter().map(|f| f * r_c).collect())
}

/// Tip sizes the innermost direction ring should span \[-\]: closer rings cut the first
/// elements around the tip, where linear triangles scatter the ring angles (rings of 1-3 tip
/// sizes: SED minima up to 27 deg off per ring, `tests/sif_ring_direction.rs`; from 4 tip
/// sizes on within 2 deg of the closed forms where the K field dominates).
pub const RING_RESOLUTION: f64 = 4.0;

/// Largest refinement of the tip size that rings given as a material length may ask for
/// \[-\]: a finer tip costs elements as 1 / h^2 near the tip; beyond it the case warns
/// ([`crate::case::warnings`]).
pub const RING_REFINEMENT_MAX: f64 = 4.0;

/// Reads the validated mesh sizes, the raw propagation section and the validated rings;
/// produces the mesh sizes with the tip size refined so that rings given as a material
/// length (`ring_fractions`) span [`RING_RESOLUTION`] tip sizes, by at most
/// [`RING_REFINEMENT_MAX`]. Rings given in metres, or already resolved, leave it as it is.
fn refine_for_rings(mut mesh: MeshSizes, p: &PropagationFile, prop: &Propagation) -> MeshSizes {
    if p.ring_fractions.is_none() {
        return mesh;
    }
    let inner = prop.ring_radii[0];
    let wanted = inner / RING_RESOLUTION;
    if wanted < mesh.size_tip {
        mesh.size_tip = wanted.max(mesh.size_tip / RING_REFINEMENT_MAX);
    }
    mesh
}

/// Reads `propagation.trigger_tie`; produces the tie \[-\]: finite, in \[0, 0.5\] (default
/// [`crate::solve::quasi_static::TIE`]; 0 in the explicit method, set by the caller).
fn trigger_tie(c: &Checker, p: &PropagationFile) -> Result<f64> {
    let tie = p.trigger_tie.unwrap_or(crate::solve::quasi_static::TIE);
    if !(tie.is_finite() && (0.0..=0.5).contains(&tie)) {
        return Err(c.err(
            "propagation.trigger_tie",
            format!("expected a fraction in [0, 0.5], found {tie}"),
        ));
    }
    Ok(tie)
}

/// Reads `propagation.ring_radii` and the tip size; produces the radii \[m\]: at least one,
/// each positive, strictly increasing (default 4, 6, 8 size_tip).
fn ring_radii(c: &Checker, p: &PropagationFile, size_tip: f64) -> Result<Vec<f64>> {
    let ring_radii = p
        .ring_radii
        .clone()
        .unwrap_or_else(|| vec![4.0 * size_tip, 6.0 * size_tip, 8.0 * size_tip]);
    if ring_radii.is_empty() {
        return Err(c.err("propagation.ring_radii", "expected at least one radius"));
    }
    for (i, r) in ring_radii.iter().enumerate() {
        c.positive(&format!("propagation.ring_radii[{i}]"), *r)?;
        if i > 0 && *r <= ring_radii[i - 1] {
            return Err(c.err(
                "propagation.ring_radii",
                "expected strictly increasing radii",
            ));
        }
    }
    Ok(ring_radii)
}

/// Reads `propagation.trigger` and the cohesive strength; produces the [`Trigger`]: a
/// positive stress (default: the strength) or a damage threshold in (0, 1].
fn trigger(c: &Checker, p: &PropagationFile, cohesive: &CohesiveLaw) -> Result<Trigger> {
    Ok(
        match p
            .trigger
            .clone()
            .unwrap_or(TriggerFile::Stress { stress: None })
        {
            TriggerFile::Stress { stress } => Trigger::Stress(c.positive(
                "propagation.trigger.stress",
                stress.unwrap_or(cohesive.strength),
            )?),
            TriggerFile::Damage { threshold } => {
                if !(threshold > 0.0 && threshold <= 1.0) {
                    return Err(c.err(
                        "propagation.trigger.threshold",
                        format!("expected a value in (0, 1], found {threshold}"),
                    ));
                }
                Trigger::Damage(threshold)
            }
        },
    )
}

/// Reads `propagation.direction_state` as written and the tools; with tools, the
/// direction is taken on the explicit state (the static equilibrium solve has no tool
/// contact): the default becomes `explicit`, and `equilibrium` written out is an error.
fn tool_direction_state(
    c: &Checker,
    raw: &PropagationFile,
    tools: &[Tool],
    p: &mut Propagation,
) -> Result<()> {
    if tools.is_empty() {
        return Ok(());
    }
    match raw.direction_state {
        None => p.direction_state = super::DirectionState::Explicit,
        Some(super::DirectionState::Equilibrium) => {
            return Err(c.err(
                "propagation.direction_state",
                "`equilibrium` has no tool contact (the static solve leaves the tools out); a case with `tools` takes the direction on the `explicit` state",
            ))
        }
        Some(_) => {}
    }
    Ok(())
}

/// Longest tool name \[characters\].
pub const TOOL_NAME_MAX: usize = 32;

/// Reads `tools`, the outer polygon and holes of `geometry`, and the validated material
/// (default penalty), mesh sizes (default tolerances and sizes), solver (tools need the
/// explicit method) and propagation (default lookahead); produces the [`Tool`]s in file
/// order. Names are unique ([`TOOL_NAME_MAX`] ASCII letters, digits, `_`, `-`); see
/// [`tool`] for each.
fn tools(
    c: &Checker,
    raw: &[ToolFile],
    g: &GeometryFile,
    (material, mesh, solver, propagation): (&Material, &MeshSizes, &SolverSettings, &Propagation),
) -> Result<Vec<Tool>> {
    if !raw.is_empty() && solver.method.is_static() {
        return Err(c.err(
            "solver.method",
            format!(
                "`{}` has no time to move a tool in; a case with `tools` needs the explicit method",
                solver.method.name()
            ),
        ));
    }
    let most = crate::solve::explicit::MAX_TOOLS;
    if raw.len() > most {
        return Err(c.err(
            "tools",
            format!("{} tools: expected at most {most}", raw.len()),
        ));
    }
    let holes: Vec<Vec<Point>> = g
        .holes
        .iter()
        .map(|h| match h {
            Hole::Circle { center, radius } => {
                crate::geometry::circle_polygon(*center, *radius, 256)
            }
            Hole::Polygon { points } => points.clone(),
        })
        .collect();
    let mut out: Vec<Tool> = Vec::new();
    for (i, t) in raw.iter().enumerate() {
        let f = format!("tools[{i}]");
        let name_ok = !t.name.is_empty()
            && t.name.len() <= TOOL_NAME_MAX
            && t.name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-');
        if !name_ok {
            return Err(c.err(
                format!("{f}.name"),
                format!(
                    "{:?}: expected 1 to {TOOL_NAME_MAX} ASCII letters, digits, '_' or '-'",
                    t.name
                ),
            ));
        }
        if out.iter().any(|o| o.name == t.name) {
            return Err(c.err(
                format!("{f}.name"),
                format!("`{}` names two tools; expected unique names", t.name),
            ));
        }
        let tool = tool(c, &f, t, (material, mesh, propagation))?;
        let depth = tl::start_depth(&tool.shape, [0.0, 0.0], &g.outer, &holes);
        if depth > tool.contact.start_tolerance {
            return Err(c.err(
                format!("{f}.shape"),
                format!(
                    "the tool starts {depth:.3e} m inside the body (more than \
                     contact.start_tolerance = {:.3e} m); place it outside, touching at most",
                    tool.contact.start_tolerance
                ),
            ));
        }
        out.push(tool);
    }
    Ok(out)
}

/// Reads one tool (`f` is its field, `tools[i]`), the material, the mesh sizes and the
/// increment length; produces the [`Tool`]: its motion ([`tool_motion`]), its axis (the
/// shape's, or the motion's direction), its outline ([`tool_shape`]), friction >= 0 and
/// the contact settings with their defaults (raw.rs `ToolContactFile`).
fn tool(
    c: &Checker,
    f: &str,
    t: &ToolFile,
    (material, mesh, propagation): (&Material, &MeshSizes, &Propagation),
) -> Result<Tool> {
    let motion = tool_motion(c, f, &t.motion)?;
    let axis = tool_axis(c, f, &t.shape, &motion)?;
    tool_shape(c, f, &t.shape)?;
    let (shape, tip) = tl::generate(&t.shape, axis);
    let friction = t.friction.unwrap_or(0.0);
    if !(friction >= 0.0 && friction.is_finite()) {
        return Err(c.err(
            format!("{f}.friction"),
            format!("expected a finite coefficient >= 0, found {friction}"),
        ));
    }
    let cf = &t.contact;
    let nu = material.poisson_ratio;
    let e_plane = material.young_modulus / (1.0 - nu * nu);
    let field = |k: &str| format!("{f}.contact.{k}");
    let penalty = c.positive(
        &field("penalty"),
        cf.penalty.unwrap_or(10.0 * e_plane / mesh.size_tip),
    )?;
    let tangential_penalty = c.positive(
        &field("tangential_penalty"),
        cf.tangential_penalty.unwrap_or(penalty),
    )?;
    let start_tolerance = cf.start_tolerance.unwrap_or(0.05 * mesh.size_tip);
    if !(start_tolerance >= 0.0 && start_tolerance.is_finite()) {
        return Err(c.err(
            field("start_tolerance"),
            format!("expected a finite length >= 0, found {start_tolerance}"),
        ));
    }
    let contact = ToolContact {
        penalty,
        tangential_penalty,
        start_tolerance,
        mesh_size: c.positive(&field("mesh_size"), cf.mesh_size.unwrap_or(mesh.size_crack))?,
        mesh_radius: c.positive(
            &field("mesh_radius"),
            cf.mesh_radius.unwrap_or(mesh.crack_radius),
        )?,
        lookahead: c.positive(
            &field("lookahead"),
            cf.lookahead.unwrap_or(3.0 * propagation.increment_length),
        )?,
    };
    Ok(Tool {
        name: t.name.clone(),
        shape,
        axis,
        tip,
        motion,
        friction,
        contact,
        generator: t.shape.clone(),
    })
}

/// Reads `tools[i].motion`; produces the [`ToolMotion`]: a finite, non-zero velocity and a
/// positive ramp time, or a path of at least two finite points, the first `[0, 0, 0]`,
/// times strictly increasing.
fn tool_motion(c: &Checker, f: &str, m: &ToolMotionFile) -> Result<ToolMotion> {
    Ok(match m {
        ToolMotionFile::Velocity {
            velocity,
            ramp_time,
        } => {
            c.finite_point(&format!("{f}.motion.velocity"), *velocity)?;
            if tl::unit(*velocity).is_none() {
                return Err(c.err(
                    format!("{f}.motion.velocity"),
                    "expected a non-zero velocity [m/s]",
                ));
            }
            c.positive(&format!("{f}.motion.ramp_time"), *ramp_time)?;
            ToolMotion::Velocity {
                velocity: *velocity,
                ramp_time: *ramp_time,
            }
        }
        ToolMotionFile::Path { points } => {
            let field = format!("{f}.motion.points");
            if points.len() < 2 {
                return Err(c.err(
                    field,
                    format!(
                        "expected at least 2 points [t, d_x, d_y], found {}",
                        points.len()
                    ),
                ));
            }
            if let Some(k) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
                return Err(c.err(format!("{field}[{k}]"), "expected finite numbers"));
            }
            if points[0] != [0.0, 0.0, 0.0] {
                return Err(c.err(
                    format!("{field}[0]"),
                    "expected [0, 0, 0]: the path starts at the shape's position at t = 0",
                ));
            }
            if let Some(k) = (1..points.len()).find(|&k| points[k][0] <= points[k - 1][0]) {
                return Err(c.err(
                    format!("{field}[{k}]"),
                    format!(
                        "time {} s does not follow {} s: expected strictly increasing times",
                        points[k][0],
                        points[k - 1][0]
                    ),
                ));
            }
            ToolMotion::Path {
                points: points.clone(),
            }
        }
    })
}

/// Reads the axis of `tools[i].shape` (or, where it is optional and absent, the motion's
/// direction); produces it as a unit vector. An error for a zero or non-finite axis, or a
/// motion that never moves the tool when the axis is taken from it.
fn tool_axis(c: &Checker, f: &str, s: &ToolShapeFile, motion: &ToolMotion) -> Result<Point> {
    let given = match s {
        ToolShapeFile::BevelNeedle { axis, .. }
        | ToolShapeFile::Wedge { axis, .. }
        | ToolShapeFile::FlatPunch { axis, .. } => Some(*axis),
        ToolShapeFile::Polygon { axis, .. } | ToolShapeFile::Cylinder { axis, .. } => *axis,
    };
    match given {
        Some(a) => {
            c.finite_point(&format!("{f}.shape.axis"), a)?;
            tl::unit(a)
                .ok_or_else(|| c.err(format!("{f}.shape.axis"), "expected a non-zero direction"))
        }
        None => tl::unit(motion.direction()).ok_or_else(|| {
            c.err(
                format!("{f}.shape.axis"),
                "the motion never moves the tool, so it gives no axis: give `axis`",
            )
        }),
    }
}

/// Checks the numbers of `tools[i].shape`: finite points; positive sizes; a bevel angle in
/// (0, 90) deg and a strip longer than its bevel (d cot alpha); a wedge angle in (0, 180)
/// deg, a thickness below the length's and a length beyond the flanks; a simple,
/// non-degenerate polygon ([`tl::polygon_defect`]).
fn tool_shape(c: &Checker, f: &str, s: &ToolShapeFile) -> Result<()> {
    let fl = |k: &str| format!("{f}.shape.{k}");
    let angle_in = |k: &str, v: f64, hi: f64| -> Result<f64> {
        if v > 0.0 && v < hi {
            Ok(v)
        } else {
            Err(c.err(fl(k), format!("expected degrees in (0, {hi}), found {v}")))
        }
    };
    match s {
        ToolShapeFile::Polygon { points, .. } => {
            for (j, p) in points.iter().enumerate() {
                c.finite_point(&fl(&format!("points[{j}]")), *p)?;
            }
            if let Some(m) = tl::polygon_defect(points) {
                return Err(c.err(fl("points"), m));
            }
        }
        ToolShapeFile::BevelNeedle {
            tip,
            diameter,
            bevel_angle,
            length,
            ..
        } => {
            c.finite_point(&fl("tip"), *tip)?;
            let d = c.positive(&fl("diameter"), *diameter)?;
            let a = angle_in("bevel_angle", *bevel_angle, 90.0)?;
            let l = c.positive(&fl("length"), *length)?;
            let heel = d / a.to_radians().tan();
            if l <= heel {
                return Err(c.err(
                    fl("length"),
                    format!("{l:e} m is not longer than the bevel (d cot(alpha) = {heel:e} m)"),
                ));
            }
        }
        ToolShapeFile::Wedge {
            tip,
            angle,
            length,
            thickness,
            ..
        } => {
            c.finite_point(&fl("tip"), *tip)?;
            let a = angle_in("angle", *angle, 180.0)?;
            let l = c.positive(&fl("length"), *length)?;
            if let Some(w) = thickness {
                let w = c.positive(&fl("thickness"), *w)?;
                let flank = 0.5 * w / (0.5 * a.to_radians()).tan();
                if l <= flank {
                    return Err(c.err(
                        fl("length"),
                        format!("{l:e} m is not longer than the flanks ({flank:e} m to thickness {w:e} m)"),
                    ));
                }
            }
        }
        ToolShapeFile::FlatPunch {
            center,
            width,
            length,
            ..
        } => {
            c.finite_point(&fl("center"), *center)?;
            c.positive(&fl("width"), *width)?;
            c.positive(&fl("length"), *length)?;
        }
        ToolShapeFile::Cylinder { center, radius, .. } => {
            c.finite_point(&fl("center"), *center)?;
            c.positive(&fl("radius"), *radius)?;
        }
    }
    Ok(())
}
