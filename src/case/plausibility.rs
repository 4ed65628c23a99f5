//! Cases that are valid but will not give an answer worth having, known before gmsh runs
//! (issue 12, item 6): nothing loads the body, a near-incompressible material on linear
//! triangles, a mesh far beyond what the scene needs, sampling rings larger than the body
//! allows. Each is one sentence for `tearpath check` and for `summary.json`'s warnings; the
//! run goes on. (Contradictory loads are refused by the validator instead.)

use super::{Case, CrackEnd, Load, Point};
use crate::geometry;

/// Most triangles a mesh of the case may be estimated at before a warning \[-\]. The
/// cases here mesh to 2-20 thousand triangles; the solver benchmark mesh has 92 thousand.
/// A tip size of 2 um on the gelatin made 243 thousand and gmsh ran for a minute in
/// silence (issue 12).
pub const ELEMENT_BUDGET: f64 = 200_000.0;

/// Poisson's ratio above which linear triangles lock (volumetric locking: the constant
/// strain triangle cannot deform at constant volume, the body comes out too stiff) \[-\].
pub const NU_LOCKING: f64 = 0.49;

/// The warnings of this module for `case`, one sentence each (empty when nothing).
pub fn plausibility_warnings(case: &Case) -> Vec<String> {
    let mut w = Vec::new();
    if !case.loads.iter().any(drives) && case.tools.is_empty() {
        w.push(
            "nothing loads the body (no displacement with a non-zero velocity, no non-zero \
             traction, no tool): the crack cannot grow"
                .into(),
        );
    }
    let nu = case.material.poisson_ratio;
    if nu > NU_LOCKING {
        w.push(format!(
            "material.poisson_ratio {nu} > {NU_LOCKING}: linear triangles lock near \
             incompressibility (too stiff a body, spurious pressure); expect loads too high"
        ));
    }
    let n = estimated_triangles(case);
    if n > ELEMENT_BUDGET {
        w.push(format!(
            "the mesh sizes make about {n:.0} triangles (estimated from mesh.size_tip, \
             size_crack, size_far and their radii), more than the budget of \
             {ELEMENT_BUDGET:.0}: gmsh and every solve will be slow; coarsen mesh.size_tip or \
             shrink mesh.tip_radius"
        ));
    }
    w.extend(ring_warnings(case));
    w
}

/// A load that can make the body deform: a moving displacement or a non-zero traction.
fn drives(l: &Load) -> bool {
    match l {
        Load::Fixed { .. } => false,
        Load::Displacement { velocity, .. } => *velocity != 0.0,
        Load::Traction { traction, .. } => traction[0] != 0.0 || traction[1] != 0.0,
    }
}

/// Triangles of a mesh of `case`, estimated from its size fields \[-\].
///
/// An equilateral triangle of edge h has area c h^2, c = sqrt(3)/4, so a region meshed
/// at size h(x) holds N = int dA / (c h(x)^2). Summed over three zones (their overlaps
/// counted twice: an upper estimate):
/// - around each tip, h(r) = size_tip up to the plateau, then linear to size_far at
///   tip_radius: N_tip = int_0^R 2 pi r dr / (c h(r)^2);
/// - along each crack of length L, a strip of half-width crack_radius graded from
///   size_crack: N_crack = 2 L int_0^Rc dr / (c h(r)^2);
/// - the body's area at size_far.
pub fn estimated_triangles(case: &Case) -> f64 {
    let ms = &case.mesh;
    let c = 3f64.sqrt() / 4.0;
    let area = super::signed_area(&case.geometry.outer).abs();
    let graded = |h0: f64, plateau: f64, radius: f64, r: f64| {
        if r <= plateau {
            h0
        } else if r >= radius {
            ms.size_far
        } else {
            h0 + (ms.size_far - h0) * (r - plateau) / (radius - plateau).max(f64::MIN_POSITIVE)
        }
    };
    // midpoint rule on a geometric grid (the integrands vary over decades of r)
    let integrate = |f: &dyn Fn(f64) -> f64, r_max: f64, r_min: f64| {
        let steps = 400;
        let (lo, hi) = (r_min.max(1e-300).ln(), r_max.max(r_min * 1.0001).ln());
        let mut s = r_min * f(0.5 * r_min); // the core disc [0, r_min]
        for k in 0..steps {
            let a = (lo + (hi - lo) * k as f64 / steps as f64).exp();
            let b = (lo + (hi - lo) * (k + 1) as f64 / steps as f64).exp();
            s += (b - a) * f(0.5 * (a + b));
        }
        s
    };
    let plateau = crate::mesh::gmsh::tip_plateau(case);
    // the size field refines at every end but a mouth (arrested tips too: mesh::gmsh::geo)
    let tips = crack_ends(case, |e| e != CrackEnd::Mouth).len() as f64;
    let per_tip = integrate(
        &|r| {
            2.0 * std::f64::consts::PI * r
                / (c * graded(ms.size_tip, plateau, ms.tip_radius, r).powi(2))
        },
        ms.tip_radius,
        ms.size_tip.min(plateau).max(1e-12),
    );
    let crack_length: f64 = case.geometry.cracks.iter().map(|cr| cr.length()).sum();
    let d0 = ms.size_crack.min(0.5 * ms.crack_radius);
    let per_length = 2.0
        * integrate(
            &|r| 1.0 / (c * graded(ms.size_crack, d0, ms.crack_radius, r).powi(2)),
            ms.crack_radius,
            ms.size_crack.max(1e-12),
        );
    let far = area / (c * ms.size_far * ms.size_far);
    (tips * per_tip + crack_length * per_length + far).min(f64::MAX)
}

/// The crack ends `keep` picks, as points.
fn crack_ends(case: &Case, keep: impl Fn(CrackEnd) -> bool) -> Vec<Point> {
    let mut ends = Vec::new();
    for cr in &case.geometry.cracks {
        if keep(cr.start) {
            ends.push(cr.points[0]);
        }
        if keep(cr.end) {
            ends.push(*cr.points.last().unwrap_or(&cr.points[0]));
        }
    }
    ends
}

/// Rings that reach beyond the body at the start: the outermost sampling or trigger ring
/// longer than the distance from a tip to the outer boundary or a hole (the ring's points
/// outside the body read no stress, and the direction falls back).
fn ring_warnings(case: &Case) -> Vec<String> {
    let p = &case.propagation;
    let r = p
        .ring_radii
        .iter()
        .copied()
        .fold(p.trigger_radius, f64::max);
    let mut w = Vec::new();
    for tip in crack_ends(case, |e| e == CrackEnd::Tip) {
        let d = distance_to_boundary(case, tip);
        if r > d {
            w.push(format!(
                "the outermost ring (radius {r:.3e} m, propagation.ring_radii / trigger_radius) \
                 is longer than the distance {d:.3e} m from the tip {} to the body's boundary: \
                 part of it lies outside the body; make the rings smaller",
                geometry::fmt_pt(tip)
            ));
        }
    }
    w
}

/// Distance from `p` to the outer boundary and the holes \[m\].
fn distance_to_boundary(case: &Case, p: Point) -> f64 {
    let g = &case.geometry;
    let mut d = geometry::locate_on_outer(&g.outer, p).2;
    for h in &g.holes {
        d = d.min(geometry::locate_on_hole(h, p).1);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Component;

    /// [`crate::case::warnings::tests::square_case`], its top edge pulled up at 1 m/s.
    fn square_case(da: f64) -> Case {
        let mut case = crate::case::warnings::tests::square_case(da);
        case.loads.push(Load::Displacement {
            boundary: "top".into(),
            component: Component::Y,
            velocity: 1.0,
            ramp_time: 1e-3,
        });
        case
    }

    #[test]
    fn the_estimate_integrates_a_uniform_mesh_exactly() {
        // size_tip = size_crack = size_far: every zone at one size; the far zone alone is
        // area / (c h^2) and the graded zones add their own areas at that size
        let mut case = square_case(0.01);
        let h = 0.05;
        case.mesh.size_tip = h;
        case.mesh.size_crack = h;
        case.mesh.size_far = h;
        let c = 3f64.sqrt() / 4.0;
        let far = 1.0 / (c * h * h);
        let tip_disc = std::f64::consts::PI * case.mesh.tip_radius.powi(2) / (c * h * h);
        let strip = 2.0 * 0.2 * case.mesh.crack_radius / (c * h * h);
        let n = estimated_triangles(&case);
        let want = far + tip_disc + strip;
        assert!((n - want).abs() < 0.01 * want, "{n} vs {want}");
    }

    #[test]
    fn a_tiny_tip_size_exceeds_the_budget_and_a_sane_one_does_not() {
        let case = square_case(0.01);
        assert!(
            plausibility_warnings(&case).is_empty(),
            "{:?}",
            plausibility_warnings(&case)
        );
        let mut fine = case.clone();
        fine.mesh.size_tip = 1e-5;
        fine.mesh.size_crack = 1e-5;
        let w = plausibility_warnings(&fine);
        assert!(w.iter().any(|s| s.contains("budget")), "{w:?}");
    }

    #[test]
    fn no_driving_load_near_incompressibility_and_huge_rings_are_named() {
        let mut case = square_case(0.01);
        for l in &mut case.loads {
            if let Load::Displacement { velocity, .. } = l {
                *velocity = 0.0;
            }
        }
        case.material.poisson_ratio = 0.495;
        case.propagation.ring_radii = vec![0.5];
        let w = plausibility_warnings(&case);
        assert!(w.iter().any(|s| s.contains("nothing loads")), "{w:?}");
        assert!(w.iter().any(|s| s.contains("lock")), "{w:?}");
        assert!(w.iter().any(|s| s.contains("outside the body")), "{w:?}");
    }
}
