//! Resuming from a saved state continues the run exactly: the propagation loop stops the
//! solver, remeshes, maps the state and resumes; on the same mesh the mapping is the
//! identity, so the resumed run must reproduce the uninterrupted one bit for bit
//! (velocity Verlet needs only u, v, t, the cohesive history and the load programme).
//!
//! ```text
//!   fixed |=========:=========| <- pulled (x and y), cohesive interface ':' softening
//!   run A: 0 ............................ 2N steps
//!   run B: 0 ........ N | state -> new solver -> N more steps      A == B
//! ```
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::{RunEnd, Solver};
use tearpath::Error;

fn setup() -> (tearpath::mesh::Mesh, tearpath::case::Case) {
    let mut spec = RectSpec::new(0.2, 0.05, 12, 4);
    spec.interfaces = vec![6];
    let m = rectangle(&spec);
    let c = case(
        0.2,
        0.05,
        0.01,
        linear(1e10, 0.25, 1000.0),
        law(1e6, 100.0, 0.05, 1.0, 10.0),
        vec![
            fixed("left", &[X, Y]),
            pull("right", X, 0.1, 1e-4),
            pull("right", Y, 0.05, 1e-4),
        ],
        |_| {},
    );
    (m, c)
}

#[test]
fn resumed_run_reproduces_the_uninterrupted_run() {
    let (m, c) = setup();
    let n = 600;
    let mut a = Solver::new(&m, &c).unwrap();
    for _ in 0..2 * n {
        a.step().unwrap();
    }
    let mut b = Solver::new(&m, &c).unwrap();
    for _ in 0..n {
        b.step().unwrap();
    }
    let saved = b.state().unwrap();
    assert!(saved.cohesive_delta_max.iter().any(|d| d[0] > 0.0));
    let mut b2 = Solver::new(&m, &c).unwrap();
    b2.set_state(&saved).unwrap();
    let t_end = a.time();
    let end = b2.run_until(t_end, 50, &mut |_s: &Solver| false).unwrap();
    assert_eq!(end, RunEnd::EndTime);
    assert_eq!(b2.steps(), a.steps());
    assert_eq!(b2.displacement(), a.displacement());
    assert_eq!(b2.velocity(), a.velocity());
    assert_eq!(b2.cohesive_damage(), a.cohesive_damage());
    let (ea, eb) = (a.energies(), b2.energies());
    assert_eq!(ea.external_work, eb.external_work);
    assert_eq!(ea.cohesive_dissipated, eb.cohesive_dissipated);
    assert!(ea.cohesive_dissipated > 0.0);
}

#[test]
fn run_until_stops_when_the_callback_says_so() {
    let (m, c) = setup();
    let mut s = Solver::new(&m, &c).unwrap();
    let end = s
        .run_until(1.0, 10, &mut |s: &Solver| {
            s.cohesive_damage().iter().any(|&d| d > 0.5)
        })
        .unwrap();
    assert_eq!(end, RunEnd::Stopped);
    assert_eq!(s.steps() % 10, 0);
    assert!(s.cohesive_damage().iter().any(|&d| d > 0.5));
}

#[test]
fn a_state_of_the_wrong_size_is_refused() {
    let (m, c) = setup();
    let mut s = Solver::new(&m, &c).unwrap();
    let mut st = s.state().unwrap();
    st.u.pop();
    match s.set_state(&st) {
        Err(Error::Mapping(msg)) => assert!(msg.contains("`u`"), "{msg}"),
        other => panic!("expected a mapping error, got {other:?}"),
    }
    let mut st = s.state().unwrap();
    st.v[3] = f64::NAN;
    assert!(matches!(s.set_state(&st), Err(Error::Mapping(_))));
}
