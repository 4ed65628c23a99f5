//! Path comparison: Hausdorff and mean distances between two crack paths.

use std::path::Path;

use crate::error::{Error, Result};

/// `tearpath compare A.json B.json --tol METRES`.
pub fn compare_command(_a: &Path, _b: &Path, _tol: f64) -> Result<()> {
    Err(Error::Usage("`compare` is not built yet".into()))
}
