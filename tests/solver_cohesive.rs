//! Cohesive interface in a bar: fracture energy, traction-separation curve, unloading and
//! reloading, contact.
//!
//! ```text
//!   fixed |==========:==========| <- pulled (u_x, and u_y for mixed mode)
//!   left  |  block   :  block   |   ':' = one vertical cohesive interface (nodal
//!         |==========:==========|         integration), area H t
//! ```
//! References: the bilinear law of `tearpath::fem::cohesive` (Camacho and Ortiz 1996 effective
//! separation); a fully failed interface has dissipated G_c H t (the area under the
//! traction-separation curve times the crack area), whatever the mode mix.
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::case::{CohesiveLaw, Load};
use tearpath::fem::cohesive::Bilinear;
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::mesh::Mesh;
use tearpath::solve::explicit::Solver;

const L: f64 = 0.2;
const H: f64 = 0.05;
const T: f64 = 0.01;

fn the_law() -> CohesiveLaw {
    law(1e6, 100.0, 0.05, 1.0, 10.0)
}

fn bar_mesh() -> Mesh {
    let mut spec = RectSpec::new(L, H, 8, 2);
    spec.interfaces = vec![4];
    rectangle(&spec)
}

fn bar(loads: Vec<Load>, damping: f64, safety: f64) -> (Mesh, Solver) {
    let m = bar_mesh();
    let c = case(L, H, T, linear(1e10, 0.25, 1000.0), the_law(), loads, |s| {
        s.damping = damping;
        s.safety_factor = safety;
    });
    let s = Solver::new(&m, &c).unwrap();
    (m, s)
}

/// Pull the right end at `velocity` in direction `angle` (deg from x) until the
/// interface has failed; returns the solver and the history of
/// (mean normal opening, left reaction_x / (H t)) at every step.
fn pull_apart(angle_deg: f64, velocity: f64, damping: f64) -> (Solver, Vec<(f64, f64)>) {
    let (cs, sn) = (angle_deg.to_radians().cos(), angle_deg.to_radians().sin());
    let ramp = 2e-4;
    let mut loads = vec![
        fixed("left", &[X, Y]),
        pull("right", X, velocity * cs, ramp),
    ];
    if sn != 0.0 {
        loads.push(pull("right", Y, velocity * sn, ramp));
    }
    let (_m, mut s) = bar(loads, damping, 0.7);
    let mut curve = Vec::new();
    let lw = Bilinear::new(&the_law());
    let t_end = 5.0 * lw.delta_f / velocity + ramp;
    while s.time() < t_end && s.n_cohesive_active() > 0 {
        s.step().unwrap();
        let dn: f64 = (0..2)
            .map(|p| {
                let pr = s.cohesive_probe(p).unwrap();
                0.5 * (pr.opening[0][0] + pr.opening[1][0])
            })
            .sum::<f64>()
            / 2.0;
        let r = reaction(&s, "left");
        curve.push((dn, -r[0] / (H * T)));
    }
    (s, curve)
}

#[test]
fn mode_one_bar_dissipates_fracture_energy_times_area() {
    let (s, _) = pull_apart(0.0, 0.05, 0.0);
    assert_eq!(s.n_cohesive_active(), 0, "the interface did not fail");
    let e = s.energies();
    let want = 100.0 * H * T;
    assert!(
        (e.cohesive_dissipated / want - 1.0).abs() < 0.01,
        "dissipated {} J, G_c A = {want} J",
        e.cohesive_dissipated
    );
    assert!(
        e.balance_error < 0.01,
        "energy balance error {}",
        e.balance_error
    );
    assert!(s.cohesive_damage().iter().all(|&d| d == 1.0));
}

#[test]
fn mixed_mode_bar_dissipates_fracture_energy_times_area() {
    // pulled at 45 degrees: the interface opens and slides
    let (s, _) = pull_apart(45.0, 0.05, 0.0);
    assert_eq!(s.n_cohesive_active(), 0, "the interface did not fail");
    // it failed in mixed mode: the faces slid about as much as they opened
    let pr = s.cohesive_probe(0).unwrap();
    let (dn, dt) = (pr.opening[0][0], pr.opening[0][1]);
    assert!(
        dt.abs() > 0.5 * dn.abs() && dn > 0.0,
        "opening ({dn:e}, {dt:e})"
    );
    let e = s.energies();
    let want = 100.0 * H * T;
    assert!(
        (e.cohesive_dissipated / want - 1.0).abs() < 0.01,
        "dissipated {} J, G_c A = {want} J",
        e.cohesive_dissipated
    );
    assert!(
        e.balance_error < 0.01,
        "energy balance error {}",
        e.balance_error
    );
}

#[test]
fn traction_separation_curve_from_the_run_matches_the_bilinear_law() {
    // slow, lightly damped: the reaction at the fixed end is the interface traction
    let (_s, curve) = pull_apart(0.0, 0.01, 2000.0);
    let lw = Bilinear::new(&the_law());
    let peak = curve.iter().map(|c| c.1).fold(f64::MIN, f64::max);
    assert!(
        (peak / lw.sigma_max - 1.0).abs() < 0.02,
        "peak traction {peak} Pa"
    );
    // softening branch: T(delta) on the envelope (within 3 % of sigma_max)
    let mut checked = 0;
    for &(d, t) in &curve {
        if d > 1.5 * lw.delta_0 && d < 0.9 * lw.delta_f {
            let want = lw.envelope(d);
            assert!(
                (t - want).abs() < 0.03 * lw.sigma_max,
                "at opening {d:e} m: traction {t} Pa, law {want} Pa"
            );
            checked += 1;
        }
    }
    assert!(
        checked > 20,
        "only {checked} points on the softening branch"
    );
}

/// Free flight, no supports: v_x = v sin(pi (X - L/2) / L), the blocks move apart for
/// v > 0, towards each other for v < 0. The velocity is continuous (zero) at the
/// interface, so the interface is loaded smoothly by the waves, not by an impulse that
/// would excite the stiffest modes. Kinetic energy rho L H t v^2 / 4.
fn flying_apart(v: f64, safety: f64) -> (Mesh, Solver) {
    let (m, mut s) = bar(vec![], 0.0, safety);
    let mut st = s.state().unwrap();
    for (i, p) in m.nodes.iter().enumerate() {
        st.v[2 * i] = v * (std::f64::consts::PI * (p[0] - 0.5 * L) / L).sin();
    }
    s.set_state(&st).unwrap();
    s.reset_energy_reference();
    (m, s)
}

#[test]
fn unloading_and_reloading_follow_the_damaged_stiffness() {
    // kinetic energy 0.4 G_c A: the interface softens, stops, closes, reopens
    let lw = Bilinear::new(&the_law());
    let g_a = 100.0 * H * T;
    let v = (0.4 * g_a / (0.25 * 1000.0 * L * H * T)).sqrt();
    // Safety factor 0.25: each closing of the interface crosses the kink between the
    // damaged stiffness and the 10x contact penalty, and central differences lose energy
    // accuracy there, O(dt) per crossing (about 2 % over 6000 steps at 0.35, 6 % at
    // 0.5); the balance is asserted within 3 %.
    let (_m, mut s) = flying_apart(v, 0.25);
    let (mut dm_peak, mut w_at_peak): (f64, f64) = (0.0, 0.0);
    let (mut closed, mut reopened, mut unloading_points) = (false, false, 0);
    let mut worst_balance: f64 = 0.0;
    for _ in 0..8000 {
        s.step().unwrap();
        let pr = s.cohesive_probe(0).unwrap();
        let (dn, tn, dm) = (pr.opening[0][0], pr.traction[0][0], pr.delta_max[0]);
        if dm > dm_peak {
            dm_peak = dm;
            w_at_peak = s.energies().cohesive_dissipated;
        } else if dn > 0.0 && dn < 0.95 * dm {
            // below the history: on the secant line through the origin, slope K_s(dm)
            let ks = lw.sigma_max * (lw.delta_f - dm) / ((lw.delta_f - lw.delta_0) * dm);
            assert!(
                (tn - ks * dn).abs() <= 1e-9 * lw.sigma_max,
                "T {tn} vs K_s d {}",
                ks * dn
            );
            unloading_points += 1;
            if closed {
                reopened |= dn > 0.3 * dm_peak;
            }
        }
        closed |= dn < 0.0 && dm_peak > lw.delta_0;
        worst_balance = worst_balance.max(s.energies().balance_error);
    }
    assert!(
        dm_peak > 2.0 * lw.delta_0 && dm_peak < 0.9 * lw.delta_f,
        "peak {dm_peak:e}"
    );
    assert!(closed && reopened, "closed {closed}, reopened {reopened}");
    assert!(unloading_points > 100);
    // the incrementally accumulated dissipation is the dissipation of the final history,
    // sum of w D(delta_max): nothing was dissipated while unloading and reloading
    let w = s.energies().cohesive_dissipated;
    let w_hist: f64 = (0..2)
        .map(|p| {
            let d = s.cohesive_probe(p).unwrap().delta_max;
            0.5 * H / 2.0 * T * (lw.dissipated(d[0]) + lw.dissipated(d[1]))
        })
        .sum();
    assert!(
        (w - w_hist).abs() <= 1e-9 * g_a,
        "dissipated {w} vs {w_hist} from the history"
    );
    assert!(w_at_peak > 0.0 && w >= w_at_peak);
    assert!(s.n_cohesive_active() == 2);
    assert!(
        worst_balance < 0.03,
        "energy balance error up to {worst_balance}"
    );
}

#[test]
fn compression_is_limited_by_the_contact_penalty() {
    // blocks thrown at each other: all kinetic energy into the penalty springs at most,
    // 1/2 K_c delta^2 A = E_kin  ->  |delta_n| <= sqrt(2 E_kin / (K_c A))
    let lw = Bilinear::new(&the_law());
    let v = 2.0;
    let (_m, mut s) = flying_apart(-v, 0.7);
    let e_kin = s.energies().kinetic;
    let bound = (2.0 * e_kin / (lw.k_contact * H * T)).sqrt();
    let mut min_dn: f64 = 0.0;
    for _ in 0..3000 {
        s.step().unwrap();
        let mut now: f64 = f64::INFINITY;
        for p in 0..2 {
            let pr = s.cohesive_probe(p).unwrap();
            now = now.min(pr.opening[0][0]).min(pr.opening[1][0]);
        }
        min_dn = min_dn.min(now);
        if min_dn < 0.0 && now >= 0.0 {
            break; // the blocks have rebounded: end of the contact phase
        }
    }
    assert!(min_dn < -0.2 * bound, "no contact: min opening {min_dn:e}");
    assert!(
        min_dn >= -1.05 * bound,
        "interpenetration {min_dn:e} m beyond {bound:e} m"
    );
    // compression does not damage the interface
    assert!(s.cohesive_damage().iter().all(|&d| d == 0.0));
    assert!(s.energies().balance_error < 0.01);
}
