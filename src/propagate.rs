//! The propagation loop: mesh, map, solve to trigger, choose direction, advance, write.

use std::path::Path;

use crate::error::{Error, Result};

/// `tearpath run CASE.json --out DIR`.
pub fn run_command(_case: &Path, _out: &Path) -> Result<()> {
    Err(Error::Usage("`run` is not built yet".into()))
}
