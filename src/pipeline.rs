//! One meshing iteration: validated geometry -> `.geo` -> gmsh -> MSH -> split -> check ->
//! files on disk. Also the `check` and `mesh` commands.

use std::path::Path;

use crate::error::{Error, Result};

/// `tearpath check CASE.json`: validate and print what the case describes.
pub fn check_command(_case: &Path) -> Result<()> {
    Err(Error::Usage("`check` is not built yet".into()))
}

/// `tearpath mesh CASE.json --out DIR`: mesh the initial scene into DIR/iter_000/.
pub fn mesh_command(_case: &Path, _out: &Path) -> Result<()> {
    Err(Error::Usage("`mesh` is not built yet".into()))
}
