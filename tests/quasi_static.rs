//! The quasi-static mode (issue 5, item 1): one static LEFM solve per increment, the load
//! scaled to the trigger, the same direction criterion and advance as the explicit loop.
//!
//! References:
//! - symmetry: a centred edge crack under symmetric tension grows straight (exact direction
//!   0; issue 4 asks every theta_P within 1 deg);
//! - the first kink of the beam against the closed forms from its stress intensity factors
//!   (K_I, K_II by the interaction integral, `tearpath::tip::sif`, on the same mesh and the same
//!   static field): maximum tangential stress (Erdogan and Sih 1963) for the sigma_norm
//!   maxima, minimum strain energy density (Sih 1974) for the SED minima, approached as the
//!   ring radius decreases (the closed forms are those of the singular term alone); and the
//!   closed forms of the K + T field at each ring's radius (generalized maximum tangential
//!   stress, Smith, Ayatollahi and Pavier 2001; the K + T field's minimum strain energy
//!   density), with T from the point-force interaction integral (Kfouri 1986) on the same
//!   field;
//! - linearity: the reaction at the trigger equals the trigger load factor times the
//!   reaction of the reference solve.
//!
//! ```text
//!   mesh ──► K u_ref = f(end_time) ──► s_i(u_ref) on the trigger ring ──► lambda = s_trig / s
//!        ──► field lambda u_ref ──► theta_P (same rings) ──► advance da ──► mesh ...
//! ```

use crate::support;

use support::block::block_case;
use support::cases::case_dir;
use support::read_json;

use tearpath::case::{Case, Method};
use tearpath::fem::material::Lame;
use tearpath::propagate::{run, RunOptions};
use tearpath::solve::quasi_static::{trigger_stress, StaticField};

#[test]
fn centred_crack_under_symmetric_tension_grows_straight_quasi_statically() {
    let case = block_case(r#"{"end_time": 4e-3, "method": "quasi_static"}"#);
    assert_eq!(case.solver.method, Method::QuasiStatic);
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let s = run(&case, &dir, &RunOptions::default()).expect("the run finishes");
    assert_eq!(s.method, tearpath::case::Method::QuasiStatic);
    assert!(s.reason.contains("cut"), "{}", s.reason);
    let path = read_json(&dir.join("path.json"));
    let incs = path["increments"].as_array().unwrap();
    // 8 mm of ligament in 1 mm increments (the last one ends on the boundary).
    assert!(incs.len() >= 6, "{} increments ({})", incs.len(), s.reason);
    // Directions from rings that stay inside the body by a tip size: the exact answer is 0.
    // (Measured: the tip at x = 8 mm, whose 2 mm ring touches the right edge, gives
    // theta_P = -4.2 deg from a -25.6 deg sigma_norm maximum on that ring; the explicit loop
    // gives the same 4.2 deg there, tests/propagation_block_tension.rs.)
    let clear = case.propagation.ring_radii[2] + case.mesh.size_tip;
    let mut worst: f64 = 0.0;
    for r in incs.iter().filter(|r| !r["cut"].as_bool().unwrap()) {
        let x = r["tip"][0].as_f64().unwrap();
        let theta = r["theta_p_deg"].as_f64().unwrap();
        eprintln!("tip x = {:.2} mm: theta_P = {theta:+.3} deg", 1e3 * x);
        if 0.01 - x >= clear {
            worst = worst.max(theta.abs());
        }
    }
    eprintln!("quasi-static block: worst |theta_P| = {worst:.3} deg (rings clear of the boundary)");
    assert!(worst < 1.0, "worst |theta_P| = {worst:.2} deg");
    // Every increment triggered at the trigger stress, at a load inside the programme.
    for r in incs {
        let v = r["trigger_value"].as_f64().unwrap();
        assert!((v - 1e7).abs() < 1e-9 * 1e7, "trigger value {v}");
        let lf = r["load_factor"].as_f64().unwrap();
        assert!(lf > 0.0 && lf <= 1.0, "load factor {lf}");
    }
    // fields.vtu per iteration, velocity zero; every iteration's mesh on disk.
    for k in 0..s.iterations.saturating_sub(1) {
        let f = dir.join(format!("iter_{k:03}")).join("fields.vtu");
        assert!(f.exists(), "{}", f.display());
    }
    assert_eq!(
        s.solver_steps, 0,
        "no explicit step in the quasi-static mode"
    );
}

/// The beam's first kink in the quasi-static mode, with `adjust` applied to the case.
struct FirstKink {
    case: Case,
    /// `path.json`'s first increment.
    inc: serde_json::Value,
    /// Per ring: the sigma_norm maximum and the SED minimum \[deg\].
    norm: Vec<f64>,
    sed_rings: Vec<f64>,
    /// The same mesh (gmsh with one thread and a fixed seed is deterministic) and the same
    /// static field at the end of the programme; K_I, K_II, T by the interaction integral
    /// on a 10 mm disk around the tip.
    mesh: tearpath::mesh::Mesh,
    field: StaticField,
    sif: tearpath::tip::sif::Sif,
}

fn beam_first_kink(adjust: impl FnOnce(&mut Case)) -> FirstKink {
    let dir = case_dir("beam_mixed_mode");
    let mut case = Case::from_file(&dir.join("case.json")).expect("valid case");
    case.solver.method = Method::QuasiStatic;
    case.propagation.max_increments = 1;
    adjust(&mut case);
    let out = tempfile::tempdir().unwrap();
    let run_dir = out.path().join("run");
    run(&case, &run_dir, &RunOptions::default()).expect("the run finishes");
    let path = read_json(&run_dir.join("path.json"));
    let inc = path["increments"][0].clone();
    let rings = |key: &str| -> Vec<f64> {
        inc[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().expect("an extremum on every ring"))
            .collect()
    };
    let (norm, sed_rings) = (rings("theta_norm_deg"), rings("theta_sed_deg"));
    let mesh =
        tearpath::mesh::iteration::mesh_iteration(&case, &case.geometry, &out.path().join("m"))
            .expect("meshes")
            .mesh;
    let field = StaticField::solve(&mesh, &case, case.solver.end_time.unwrap()).expect("solve");
    let (lambda, mu) = (case.material.lambda(), case.material.mu());
    let sif =
        tearpath::tip::sif::tip_sifs(&mesh, &field.u_ref, Lame { lambda, mu }, 0.01).expect("K")[0];
    FirstKink {
        case,
        inc,
        norm,
        sed_rings,
        mesh,
        field,
        sif,
    }
}

#[test]
fn first_kink_of_the_beam_approaches_the_closed_forms_of_its_stress_intensity_factors() {
    let FirstKink {
        case,
        inc,
        norm,
        sed_rings,
        mesh,
        field,
        sif,
    } = beam_first_kink(|_| {});
    let (mesh, inc, sif) = (&mesh, &inc, &sif);
    let (lambda, mu) = (case.material.lambda(), case.material.mu());
    assert!(
        (sif.j - sif.j_from_k).abs() < 0.02 * sif.j,
        "J {} vs (K_I^2 + K_II^2)/E' {}",
        sif.j,
        sif.j_from_k
    );
    let mts = sif.mts_angle_deg();
    let sed = sif.min_sed_angle_deg();
    eprintln!(
        "beam first kink: K_I {:.4e}, K_II {:.4e} Pa m^0.5; MTS {mts:.2} deg, sigma_norm rings {norm:.2?} deg; \
         min SED {sed:.2} deg, SED rings {sed_rings:.2?} deg; theta_P {:.2} deg",
        sif.k1,
        sif.k2,
        inc["theta_p_deg"].as_f64().unwrap()
    );
    // The closed forms hold for the singular field alone; the beam's rings (8, 12, 16 tip
    // sizes = 5.6-11.2 mm from a 19 mm notch) also see the non-singular terms (T-stress),
    // which grow with r. So: the ring angles approach the closed forms as r decreases, and
    // the innermost ring is within the ring method's own accuracy at 4-8 h on a pure
    // Williams field, 4.6 deg (tests/direction_williams_field.rs). (Measured: sigma_norm
    // -13.8, -16.1, -18.4 deg against MTS -10.8 deg; SED -11.7, -12.5, -13.4 deg against
    // min SED -10.7 deg.)
    for (set, closed, name) in [
        (&norm, mts, "sigma_norm / MTS"),
        (&sed_rings, sed, "SED / min SED"),
    ] {
        let off: Vec<f64> = set.iter().map(|a| (a - closed).abs()).collect();
        assert!(
            off.windows(2).all(|w| w[0] <= w[1]),
            "{name}: the rings do not approach the closed form inwards: {off:.2?} deg off"
        );
        assert!(off[0] < 4.6, "{name}: innermost ring {:.2} deg off", off[0]);
    }
    // K_II > 0 kinks to negative angles (method notes' convention).
    assert!(sif.k2 > 0.0 && mts < 0.0 && inc["theta_p_deg"].as_f64().unwrap() < 0.0);

    // The K + T closed forms at the rings' radii, on this static state, which is also the
    // explicit run's equilibrium state at its first trigger up to the load factor (the
    // initial notch is free, no cohesive element yet; the angles do not depend on the load,
    // and the explicit run's first kink equals this one to 0.01 deg, tests/static_start.rs).
    // The beam's T is negative (a shallow notch in bending), so GMTS turns the kink towards
    // the crack line, by more on larger rings, while the ring angles turn away from it as r
    // grows: at these radii (r / a = 0.29-0.59 of the 19 mm notch) the O(sqrt(r)) stress
    // terms beyond K and T dominate, and the K + T closed forms are further from the rings
    // than the K-only ones. Measured, at the reference load (end of the programme): K_I
    // 6.915e6, K_II 6.645e5 Pa m^0.5, T -6.768e6 Pa, B = T sqrt(pi a) / K_I = -0.239, the
    // domains 5, 10, 15 mm within 0.34% in T; at the first trigger (load factor 0.04948)
    // K_I 3.421e5, K_II 3.288e4 Pa m^0.5, T -3.349e5 Pa. GMTS -7.34, -6.84, -6.47 deg on
    // the rings 5.6, 8.4, 11.2 mm against sigma_norm -13.75, -16.06, -18.40 deg (MTS
    // -10.80); K + T SED minima -7.79, -7.45, -7.21 deg against SED -11.73, -12.62, -13.40
    // deg (min SED -10.72). On smaller rings, resolved by a finer mesh, the ring angles
    // converge on the closed forms: the next test.
    let ts: Vec<f64> = [0.005, 0.01, 0.015]
        .iter()
        .map(|&rad| {
            tearpath::tip::sif::tip_sifs(mesh, &field.u_ref, Lame { lambda, mu }, rad).expect("T")
                [0]
            .t_stress
        })
        .collect();
    let t_spread = (ts.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - ts.iter().copied().fold(f64::INFINITY, f64::min))
        / sif.t_stress.abs();
    let a_notch = 0.019;
    eprintln!(
        "beam T {:.4e} Pa (domains 5, 10, 15 mm: {ts:.4?}, spread {:.2} %), \
         B = T sqrt(pi a) / K_I = {:.3}",
        sif.t_stress,
        100.0 * t_spread,
        sif.biaxiality(a_notch)
    );
    assert!(
        sif.t_stress < 0.0 && t_spread < 0.01,
        "T {:.4e} Pa, spread {t_spread}",
        sif.t_stress
    );
    let radii = &case.propagation.ring_radii;
    let gmts: Vec<f64> = radii
        .iter()
        .map(|&r| sif.gmts_angle_deg(r).expect("GMTS angle"))
        .collect();
    let kt_sed: Vec<f64> = radii
        .iter()
        .map(|&r| sif.kt_min_sed_angle_deg(r).expect("a K + T SED minimum"))
        .collect();
    eprintln!(
        "beam rings {radii:?} m: GMTS {gmts:.2?} deg against sigma_norm {norm:.2?} (MTS {mts:.2}); \
         K + T SED minimum {kt_sed:.2?} deg against SED {sed_rings:.2?} (min SED {sed:.2})"
    );
    for k in 0..radii.len() {
        // Negative T: GMTS between MTS and the crack line, more so on larger rings.
        assert!(
            gmts[k] > mts && (k == 0 || gmts[k] > gmts[k - 1]),
            "GMTS {gmts:.2?}"
        );
        assert!(
            kt_sed[k] > sed && (k == 0 || kt_sed[k] > kt_sed[k - 1]),
            "{kt_sed:.2?}"
        );
        // The ring angles are further from the K + T closed forms than from the K-only ones.
        assert!(
            (norm[k] - gmts[k]).abs() > (norm[k] - mts).abs(),
            "ring {k}"
        );
        assert!(
            (sed_rings[k] - kt_sed[k]).abs() > (sed_rings[k] - sed).abs(),
            "ring {k}"
        );
    }

    // Linearity: the trigger state is lambda times the reference one.
    let s_trig = trigger_stress(&case);
    let reached = field.reach(s_trig).expect("the tip is in tension");
    eprintln!(
        "beam at the first trigger (load factor {:.5}): K_I {:.4e}, K_II {:.4e} Pa m^0.5, \
         T {:.4e} Pa",
        reached.load_factor,
        reached.load_factor * sif.k1,
        reached.load_factor * sif.k2,
        reached.load_factor * sif.t_stress
    );
    let lf = inc["load_factor"].as_f64().unwrap();
    assert!(
        (lf - reached.load_factor).abs() < 1e-12 * lf,
        "{lf} vs {}",
        reached.load_factor
    );
    assert!((inc["trigger_value"].as_f64().unwrap() - s_trig).abs() < 1e-9 * s_trig);
}

/// The beam's first kink sampled on rings of 2.8-16.8 mm (4-24 of the case's tip sizes), on
/// the case's mesh with the tip and crack sizes halved (0.35 mm: the rings at 8-48 local
/// tip sizes), each ring's sigma_norm maximum and SED minimum set against the closed forms
/// from K_I, K_II, T of the same static field (interaction integral on a 10 mm disk).
///
/// ```text
///   theta_ring(r) - theta_GMTS(r)  [deg]
///      0 +  o <- the line's value at r = 0: the ring method converges on the K + T field
///        |     `o.
///        |         `o.     slope about -1 deg/mm: the terms beyond K and T
///        |             `o.
///        +-----+---------`o--> r
///             2.8 mm      16.8 mm
/// ```
///
/// References: MTS (Erdogan and Sih 1963), min SED (Sih 1974), GMTS (Smith, Ayatollahi and
/// Pavier 2001). Measured (first written down here): sigma_norm -11.43 deg on the 2.8 mm
/// ring against MTS -10.59 deg (0.84 deg), SED -9.71 against min SED -10.52 (0.81 deg);
/// sigma_norm - GMTS on a line (worst residual 0.07 deg) of -0.99 deg/mm through -0.61 deg
/// at r = 0; SED - K + T SED through -0.84 deg (worst residual 0.62 deg). With the tip
/// size 0.35 x instead of 0.5 x: 0.83 and 0.03 deg on the 2.8 mm ring, intercepts -0.63 and
/// -1.25 deg. On the case's own mesh (0.7 mm) the 2.8 mm ring is 4 tip sizes, too few:
/// sigma_norm -13.18 deg (2.44 deg off MTS), SED -9.35 (1.31 off); the case's rings
/// (5.6-11.2 mm) are 2.95-7.60 deg off MTS by the terms beyond K and T (previous test).
#[test]
fn beam_ring_directions_converge_on_the_closed_forms_as_the_ring_shrinks() {
    let FirstKink {
        case,
        norm,
        sed_rings,
        sif,
        ..
    } = beam_first_kink(|case| {
        let h = case.mesh.size_tip;
        case.propagation.ring_radii = [4.0, 6.0, 8.0, 12.0, 16.0, 20.0, 24.0]
            .iter()
            .map(|f| f * h)
            .collect();
        case.mesh.size_tip *= 0.5;
        case.mesh.size_crack *= 0.5;
    });
    let (mts, sed) = (sif.mts_angle_deg(), sif.min_sed_angle_deg());
    let radii = &case.propagation.ring_radii;
    let gmts: Vec<f64> = radii
        .iter()
        .map(|&r| sif.gmts_angle_deg(r).unwrap())
        .collect();
    let kt_sed: Vec<f64> = radii
        .iter()
        .map(|&r| sif.kt_min_sed_angle_deg(r).unwrap())
        .collect();
    eprintln!(
        "beam rings {radii:?} m: sigma_norm {norm:.2?} deg, GMTS {gmts:.2?} (MTS {mts:.2}); \
         SED {sed_rings:.2?}, K + T SED {kt_sed:.2?} (min SED {sed:.2})"
    );
    // The innermost ring against the K-only closed forms (issue 5: within 2 deg).
    let (off_norm, off_sed) = ((norm[0] - mts).abs(), (sed_rings[0] - sed).abs());
    eprintln!(
        "2.8 mm ring: sigma_norm {off_norm:.2} deg off MTS, SED {off_sed:.2} deg off min SED"
    );
    assert!(
        off_norm < 2.0,
        "sigma_norm {:.2} against MTS {mts:.2} deg",
        norm[0]
    );
    assert!(
        off_sed < 2.0,
        "SED {:.2} against min SED {sed:.2} deg",
        sed_rings[0]
    );

    // Least-squares line through (r, ring angle - K + T closed form at r): (value at r = 0
    // [deg], slope [deg/m], worst residual [deg]).
    let line = |d: &[f64]| -> (f64, f64, f64) {
        let n = d.len() as f64;
        let (mr, md) = (radii.iter().sum::<f64>() / n, d.iter().sum::<f64>() / n);
        let sxy: f64 = radii.iter().zip(d).map(|(r, y)| (r - mr) * (y - md)).sum();
        let sxx: f64 = radii.iter().map(|r| (r - mr).powi(2)).sum();
        let slope = sxy / sxx;
        let c = md - slope * mr;
        let worst = radii
            .iter()
            .zip(d)
            .map(|(r, y)| (y - c - slope * r).abs())
            .fold(0.0, f64::max);
        (c, slope, worst)
    };
    let d_norm: Vec<f64> = norm.iter().zip(&gmts).map(|(a, b)| a - b).collect();
    let d_sed: Vec<f64> = sed_rings.iter().zip(&kt_sed).map(|(a, b)| a - b).collect();
    let (c_norm, s_norm, w_norm) = line(&d_norm);
    let (c_sed, s_sed, w_sed) = line(&d_sed);
    eprintln!(
        "sigma_norm - GMTS: {c_norm:.2} deg at r = 0, {:.3} deg/mm, worst residual {w_norm:.2} deg; \
         SED - K + T SED: {c_sed:.2} deg at r = 0, {:.3} deg/mm, worst residual {w_sed:.2} deg",
        s_norm * 1e-3,
        s_sed * 1e-3
    );
    // The difference grows with r, linearly for sigma_norm, and vanishes at the tip to
    // within the target.
    assert!(
        s_norm < 0.0 && s_sed < 0.0,
        "slopes {s_norm}, {s_sed} deg/m"
    );
    assert!(
        w_norm < 0.3,
        "sigma_norm - GMTS is not a line in r: residual {w_norm:.2} deg"
    );
    assert!(
        c_norm.abs() < 2.0,
        "sigma_norm - GMTS at r = 0: {c_norm:.2} deg"
    );
    assert!(
        c_sed.abs() < 2.0,
        "SED - K + T SED at r = 0: {c_sed:.2} deg"
    );
}
