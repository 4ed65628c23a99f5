//! Dilatational wave in a long strip: the front travels at
//! c_d = sqrt((lambda + 2 mu) / rho) (plane strain, lateral motion suppressed), within 2 %.
//!
//! ```text
//!   v(t) ->|===================================|   top and bottom: u_y = 0 (rollers)
//!   left:  |   x1 = 0.3 L            x2 = 0.7 L |   so the strip is in 1-D strain
//!   u_x(t) = V ramp(t, T)  (smooth)   free right end
//! ```
//! The time at which v_x reaches V/2 at x1 and x2 gives c = (x2 - x1) / (t2 - t1),
//! independent of the ramp's delay (Graff, Wave Motion in Elastic Solids, sec. 2.1).
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

#[test]
fn pulse_arrives_at_the_dilatational_speed() {
    let (l, h) = (1.0, 0.02);
    let m = rectangle(&RectSpec::new(l, h, 400, 2));
    let mat = linear(1e9, 0.3, 1000.0);
    let c_d = mat.wave_speed();
    let ramp = 20.0 * (l / 400.0) / c_d;
    let v0 = 1.0;
    let c = case(
        l,
        h,
        0.01,
        mat,
        any_law(),
        vec![
            fixed("top", &[Y]),
            fixed("bottom", &[Y]),
            pull("left", X, v0, ramp),
        ],
        |_| {},
    );
    let mut s = Solver::new(&m, &c).unwrap();
    // bottom-row node nearest to x
    let node_at = |x: f64| {
        (0..m.nodes.len())
            .filter(|&i| m.nodes[i][1] == 0.0)
            .min_by(|&a, &b| {
                (m.nodes[a][0] - x)
                    .abs()
                    .total_cmp(&(m.nodes[b][0] - x).abs())
            })
            .unwrap()
    };
    let stations = [node_at(0.3 * l), node_at(0.7 * l)];
    let mut arrival = [f64::NAN; 2];
    let mut prev = [(0.0, 0.0); 2];
    while s.time() < 0.9 * l / c_d + ramp {
        s.step().unwrap();
        for k in 0..2 {
            let vx = s.velocity()[2 * stations[k]];
            if arrival[k].is_nan() && vx >= 0.5 * v0 {
                let (t0, v_prev) = prev[k];
                arrival[k] = t0 + (0.5 * v0 - v_prev) / (vx - v_prev) * (s.time() - t0);
            }
            prev[k] = (s.time(), vx);
        }
    }
    let dx = m.nodes[stations[1]][0] - m.nodes[stations[0]][0];
    let c_meas = dx / (arrival[1] - arrival[0]);
    assert!(
        (c_meas / c_d - 1.0).abs() < 0.02,
        "measured {c_meas} m/s, c_d = {c_d} m/s"
    );
}
