//! tearpath: predicts where a tear or crack goes when nobody tells it the path.
//!
//! The method (Oldfield, Dini, Rodriguez y Baena; see `../shared/notes/method.md` and the
//! README): each crack increment rewrites a gmsh `.geo` with the crack embedded, regenerates
//! a mesh refined at the tip, splits the crack faces and pairs them into cohesive elements,
//! maps the state from the old mesh, and resumes an explicit solver until the trigger is
//! met; the stress sampled on rings around the tip then gives the next direction.
//!
//! Modules, one per concept:
//! - [`case`]: case files, validated into a typed [`case::Case`];
//! - [`geometry`]: checks of the body and crack polylines, segment/polygon predicates;
//! - [`gmsh`]: `.geo` writing and the gmsh subprocess;
//! - [`mesh`]: the split mesh, MSH I/O, crack surgery, mesh checks;
//! - [`element`], [`material`]: triangle kinematics and constitutive laws;
//! - [`cohesive`]: the traction-separation law;
//! - [`solver`]: explicit time integration, energies, safety checks;
//! - [`fields`]: stress recovery and field evaluation;
//! - [`criterion`]: the direction criterion (sigma_norm / SED rings);
//! - [`sif`]: stress intensity factors (interaction integral) and J at a tip;
//! - [`mapping`]: state transfer between meshes;
//! - [`output`]: VTU, PVD, JSON and CSV writers;
//! - [`pipeline`]: one meshing iteration (geometry to checked mesh on disk);
//! - [`propagate`]: the propagation loop;
//! - [`statics`]: the static linear elastic solve (sparse Cholesky), cohesive springs;
//! - [`finite_statics`]: the static neo-Hookean equilibrium (Newton-Raphson);
//! - [`quasistatic`]: the static field scaled to the trigger (quasi-static mode, static start);
//! - [`secant`]: static equilibrium with cohesive secant springs and the load search to the
//!   trigger (quasi-static cohesive mode);
//! - [`compare`]: path comparison;
//! - [`sweep`]: a case over a grid of speed/accuracy settings, with charts;
//! - [`bench`]: the benchmark commands.

pub mod bench;
pub mod case;
pub mod cohesive;
pub mod compare;
pub mod criterion;
pub mod element;
pub mod error;
pub mod fields;
pub mod finite_statics;
pub mod geometry;
pub mod gmsh;
pub mod mapping;
pub mod material;
pub mod mesh;
pub mod output;
pub mod pipeline;
pub mod plot;
pub mod propagate;
pub mod quasistatic;
pub mod secant;
pub mod sif;
pub mod solver;
pub mod statics;
pub mod sweep;

pub use error::{Error, Result};
