//! `tearpath check` and `tearpath mesh`: the case described, the first mesh written.

use std::path::Path;

use tearpath::case::Case;
use tearpath::geometry;
use tearpath::mesh::iteration::{iteration_dir, mesh_iteration};
use tearpath::{Error, Result};

/// `tearpath check CASE.json`: validate and print what the case describes.
pub fn check(case_path: &Path) -> Result<()> {
    let case = Case::from_file(case_path)?;
    geometry::validate(&case, &case.geometry).map_err(|e| in_file(e, case_path))?;
    out!("{}", describe(&case).trim_end());
    let warnings = tearpath::case::warnings::case_warnings(&case)
        .into_iter()
        .chain(tearpath::case::plausibility::plausibility_warnings(&case));
    for w in warnings {
        err!("warning: {w}");
    }
    out!("ok: {} is valid", case_path.display());
    Ok(())
}

/// `tearpath mesh CASE.json --out DIR`: mesh the initial scene into DIR/iter_000/.
pub fn mesh(case_path: &Path, out: &Path, force: bool) -> Result<()> {
    use tearpath::output::claim::{dir_for, Overwrite};
    let case = Case::from_file(case_path)?;
    geometry::validate(&case, &case.geometry).map_err(|e| in_file(e, case_path))?;
    tearpath::mesh::gmsh::gmsh_version()?;
    let dir = iteration_dir(out, 0);
    dir_for(&dir, "mesh", Overwrite::from_flag(force))?;
    let m = mesh_iteration(&case, &case.geometry, &dir)?;
    out!(
        "{}",
        serde_json::to_string_pretty(&m.stats).unwrap_or_default()
    );
    out!(
        "wrote {} (gmsh {:.2} s, total {:.2} s)",
        m.dir.display(),
        m.gmsh_s,
        m.total_s
    );
    Ok(())
}

/// Name the case file in a geometry error (the geometry checks do not know the file).
fn in_file(e: Error, case_path: &Path) -> Error {
    match e {
        Error::Geometry(m) => Error::Geometry(format!("{}: {m}", case_path.display())),
        other => other,
    }
}

/// A human-readable description of a case (SI units, angles in degrees).
fn describe(case: &Case) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let g = &case.geometry;
    let _ = writeln!(s, "case `{}`: {}", case.name, case.description);
    let area = tearpath::case::signed_area(&g.outer);
    let _ = writeln!(
        s,
        "  body: outer polygon of {} points, area {:.6e} m^2, size {:.6e} m, {} hole(s), thickness {:e} m (plane strain)",
        g.outer.len(),
        area,
        tearpath::geometry::bbox_diagonal(&g.outer),
        g.holes.len(),
        case.thickness
    );
    for (i, c) in g.cracks.iter().enumerate() {
        let _ = writeln!(
            s,
            "  crack {i}: {} segment(s), length {:.6e} m, start {:?} at ({:e}, {:e}), end {:?} at ({:e}, {:e})",
            c.segments(),
            c.length(),
            c.start,
            c.points[0][0],
            c.points[0][1],
            c.end,
            c.points[c.points.len() - 1][0],
            c.points[c.points.len() - 1][1]
        );
    }
    for (name, piece) in &case.boundaries {
        let _ = writeln!(s, "  boundary `{name}`: {piece:?}");
    }
    let m = &case.material;
    let _ = writeln!(
        s,
        "  material: {:?}, E = {:e} Pa, nu = {}, rho = {:e} kg/m^3, dilatational wave speed {:.4e} m/s",
        m.model,
        m.young_modulus,
        m.poisson_ratio,
        m.density,
        m.wave_speed()
    );
    let c = &case.cohesive;
    let _ = writeln!(
        s,
        "  cohesive: sigma_max = {:e} Pa, G_c = {:e} J/m^2, delta_0 = {:.4e} m, delta_f = {:.4e} m, cohesive length E G_c / sigma_max^2 = {:.4e} m",
        c.strength,
        c.fracture_energy,
        c.delta_0(),
        c.delta_f(),
        m.young_modulus * c.fracture_energy / (c.strength * c.strength)
    );
    for l in &case.loads {
        let _ = writeln!(s, "  load: {l:?}");
    }
    let ms = &case.mesh;
    let _ = writeln!(
        s,
        "  mesh: size at tip {:e} m, along crack {:e} m, far {:e} m (gmsh algorithm {})",
        ms.size_tip, ms.size_crack, ms.size_far, ms.algorithm
    );
    let so = &case.solver;
    let dt_est = ms.size_tip / m.wave_speed() * so.safety_factor * so.mass_scaling.sqrt();
    let _ = writeln!(
        s,
        "  solver: safety factor {}, end time {}, damping {:e} 1/s, mass scaling {}; time step about {:.3e} s (h_tip / c x safety)",
        so.safety_factor,
        so.end_time.map(|t| format!("{t:e} s")).unwrap_or_else(|| "not set".into()),
        so.damping,
        so.mass_scaling,
        dt_est
    );
    let p = &case.propagation;
    let _ = writeln!(
        s,
        "  propagation: da = {:e} m, criterion {:?}, theta_range +-{:.2} deg, rings {:?} m, angle step {:.2} deg, trigger {:?}, at most {} increments, on cut {:?}",
        p.increment_length,
        p.criterion,
        p.theta_range_rad.to_degrees(),
        p.ring_radii,
        p.angle_step_rad.to_degrees(),
        p.trigger,
        p.max_increments,
        p.on_cut
    );
    s
}
