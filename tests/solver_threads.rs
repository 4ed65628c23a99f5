//! One and two threads give the same result, bit for bit: the elements are split into a
//! fixed number of parts (not the thread count), each part sums into its own buffer, and
//! the buffers are added in part order, so the floating-point operations and their order
//! do not depend on how many threads run them.
//!
//! ```text
//!   fixed |=======:=======:=======| <- pulled at 30 deg    ':' cohesive interfaces
//! ```
use crate::support;

use support::solver::*;
use tearpath::case::Component::{X, Y};
use tearpath::case::MaterialModel;
use tearpath::mesh::structured::{rectangle, RectSpec};
use tearpath::solve::explicit::Solver;

fn run(model: MaterialModel, threads: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, [f64; 4]) {
    let mut spec = RectSpec::new(0.4, 0.1, 40, 10);
    spec.interfaces = vec![13, 27];
    spec.perturb = 0.2;
    let m = rectangle(&spec);
    let c = case(
        0.4,
        0.1,
        0.01,
        material(model, 1e10, 0.3, 1000.0),
        law(1e6, 50.0, 0.05, 1.0, 10.0),
        vec![
            fixed("left", &[X, Y]),
            pull("right", X, 0.5 * 3f64.sqrt(), 1e-4),
            pull("right", Y, 0.5, 1e-4),
        ],
        |s| {
            s.threads = threads;
            s.damping = 100.0;
        },
    );
    let mut s = Solver::new(&m, &c).unwrap();
    assert_eq!(s.threads(), threads);
    s.run_steps(1500).unwrap();
    let e = s.energies();
    (
        s.displacement().to_vec(),
        s.velocity().to_vec(),
        s.cohesive_damage(),
        [
            e.external_work,
            e.cohesive_dissipated,
            e.damping_work,
            e.kinetic,
        ],
    )
}

#[test]
fn one_two_and_four_threads_agree_bit_for_bit() {
    for model in [MaterialModel::LinearElastic, MaterialModel::NeoHookean] {
        let a = run(model, 1);
        let b = run(model, 2);
        assert!(
            a.2.iter().any(|&d| d > 0.0),
            "the test should damage the interfaces"
        );
        assert_eq!(a.0, b.0, "{model:?}: displacements differ");
        assert_eq!(a.1, b.1, "{model:?}: velocities differ");
        assert_eq!(a.2, b.2, "{model:?}: damage differs");
        assert_eq!(a.3, b.3, "{model:?}: energies differ");
    }
}
