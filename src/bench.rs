//! Benchmark commands. Speed is measured here, never in tests.

use std::path::PathBuf;

use crate::error::{Error, Result};

/// Arguments of `tearpath bench solver`.
#[derive(Debug, Clone, clap::Args)]
pub struct SolverBenchArgs {
    /// gmsh mesh (MSH 2.2 ASCII) with a physical curve `bottom`.
    #[arg(long)]
    pub mesh: PathBuf,
    /// Number of explicit steps.
    #[arg(long, default_value_t = 1000)]
    pub steps: u64,
    /// Threads for the time-step loop.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

/// `tearpath bench solver`.
pub fn solver_command(_args: &SolverBenchArgs) -> Result<()> {
    Err(Error::Usage("`bench solver` is not built yet".into()))
}
