//! What happens at a crack tip: stress recovery, the direction criterion, the closed-form
//! LEFM kink angles it is checked against, stress intensity factors, the K-based criteria
//! ([`kink`]) and the robust rule over the rings' extrema ([`rings`]).

pub mod criterion;
pub mod kink;
pub mod lefm;
pub mod recovery;
pub mod rings;
pub mod sif;
