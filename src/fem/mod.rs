//! The finite elements: triangle kinematics, constitutive laws (with the [`material::Lame`]
//! parameters), element values of a displacement field, the cohesive law, the contact law
//! of a rigid tool ([`contact`]), and the loads of a case mapped to the dofs of a mesh.

pub mod cohesive;
pub mod contact;
pub mod element;
pub mod loads;
pub mod material;
pub mod values;
