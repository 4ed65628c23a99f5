//! Claiming output targets: the one place that decides whether a command may write where it
//! was told to (issue 12, item 4). No command overwrites a file it did not create in this
//! invocation unless the user says `--force`, and nothing ever writes over one of the
//! command's own inputs (a `plot --out` aimed at its case file, say), `--force` or not.
//!
//! - [`new_dir`]: a run's or a sweep's folder: absent (created) or empty;
//! - [`dir_for`]: a folder the command fills with files of fixed names (`tearpath mesh`'s
//!   `iter_000/`): absent or empty, or anything with `--force`;
//! - [`file_for`]: a single output file (`tearpath plot --out FIG.svg`).
//!
//! `tearpath run --resume DIR`, `tearpath sweep --replot` and `tearpath report DIR` write
//! into folders an earlier invocation made, by definition (the files they replace, the
//! history's tail, the charts, `report.html`, are tearpath's own derived files); they do not
//! come through here.

use std::path::Path;

use crate::{Error, Result};

/// Whether a target that exists may be replaced (`--force`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Refuse a target that exists (the default).
    Refuse,
    /// Replace it (`--force`); inputs are still refused.
    Force,
}

impl Overwrite {
    /// `--force` given or not.
    pub fn from_flag(force: bool) -> Self {
        if force {
            Overwrite::Force
        } else {
            Overwrite::Refuse
        }
    }
}

/// Claim `dir` for a new run or sweep (`what`, e.g. "run"): create it if absent; refuse it
/// if it holds anything, or if it is a file.
pub fn new_dir(dir: &Path, what: &str) -> Result<()> {
    if holds_anything(dir)? {
        return Err(Error::Usage(format!(
            "output directory {} is not empty; give a new directory (tearpath never \
             overwrites a {what})",
            dir.display()
        )));
    }
    create(dir)
}

/// Claim `dir` for files of fixed names written by `command` (e.g. "mesh"): create it if
/// absent; an existing one that holds anything only with [`Overwrite::Force`].
pub fn dir_for(dir: &Path, command: &str, overwrite: Overwrite) -> Result<()> {
    if overwrite == Overwrite::Refuse && holds_anything(dir)? {
        return Err(Error::Usage(format!(
            "{} already holds files (an earlier run or mesh?); `tearpath {command}` would \
             replace them: give a new --out, or --force to replace them",
            dir.display()
        )));
    }
    create(dir)
}

/// Claim the output file `path`: refused if it is one of `inputs` (the same file, whatever
/// the spelling of the path), or if it is a directory; an existing file only with
/// [`Overwrite::Force`].
pub fn file_for(path: &Path, inputs: &[&Path], overwrite: Overwrite) -> Result<()> {
    if path.is_dir() {
        return Err(Error::Usage(format!(
            "--out {} is a directory; expected a file name",
            path.display()
        )));
    }
    if let Some(input) = inputs.iter().find(|i| same_file(path, i)) {
        return Err(Error::Usage(format!(
            "--out {} is the input {}; tearpath never writes over its own input \
             (not even with --force)",
            path.display(),
            input.display()
        )));
    }
    if overwrite == Overwrite::Refuse && path.symlink_metadata().is_ok() {
        return Err(Error::Usage(format!(
            "--out {} exists; give a new file name, or --force to replace it",
            path.display()
        )));
    }
    Ok(())
}

/// Whether `dir` exists and holds at least one entry (a file there is refused as "holds
/// something": it is not a directory to write into).
fn holds_anything(dir: &Path) -> Result<bool> {
    match std::fs::symlink_metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(Error::io(dir, "cannot inspect the output directory", e)),
        Ok(m) if !m.is_dir() && !std::fs::metadata(dir).is_ok_and(|m| m.is_dir()) => {
            Err(Error::Usage(format!(
                "output directory {} is a file; expected a directory",
                dir.display()
            )))
        }
        Ok(_) => {
            let mut entries = std::fs::read_dir(dir)
                .map_err(|e| Error::io(dir, "cannot read the output directory", e))?;
            Ok(entries.next().is_some())
        }
    }
}

fn create(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "cannot create directory", e))
}

/// `a` and `b` name the same existing file (device and inode), or the same path text.
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_dir_is_created_an_empty_one_taken_a_full_one_refused() {
        let t = tempfile::tempdir().unwrap();
        let fresh = t.path().join("a/b");
        new_dir(&fresh, "run").unwrap();
        assert!(fresh.is_dir());
        new_dir(&fresh, "run").unwrap(); // empty: fine
        std::fs::write(fresh.join("x"), "keep").unwrap();
        let e = new_dir(&fresh, "run").unwrap_err().to_string();
        assert!(e.contains("not empty") && e.contains("a/b"), "{e}");
        assert_eq!(std::fs::read_to_string(fresh.join("x")).unwrap(), "keep");
        let file = t.path().join("f");
        std::fs::write(&file, "").unwrap();
        let e = new_dir(&file, "run").unwrap_err().to_string();
        assert!(e.contains("is a file"), "{e}");
    }

    #[test]
    fn a_full_dir_for_fixed_names_needs_force() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path().join("iter_000");
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("mesh.msh"), "old").unwrap();
        let e = dir_for(&d, "mesh", Overwrite::Refuse)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--force") && e.contains("iter_000"), "{e}");
        dir_for(&d, "mesh", Overwrite::Force).unwrap();
    }

    #[test]
    fn an_output_file_never_replaces_an_input_and_an_existing_one_needs_force() {
        let t = tempfile::tempdir().unwrap();
        let case = t.path().join("case.json");
        std::fs::write(&case, "{}").unwrap();
        // the same file through another spelling
        let alias = t.path().join(".").join("case.json");
        for o in [Overwrite::Refuse, Overwrite::Force] {
            let e = file_for(&alias, &[&case], o).unwrap_err().to_string();
            assert!(e.contains("never writes over its own input"), "{e}");
        }
        let fig = t.path().join("fig.svg");
        file_for(&fig, &[&case], Overwrite::Refuse).unwrap();
        std::fs::write(&fig, "<svg/>").unwrap();
        let e = file_for(&fig, &[&case], Overwrite::Refuse)
            .unwrap_err()
            .to_string();
        assert!(e.contains("exists") && e.contains("--force"), "{e}");
        file_for(&fig, &[&case], Overwrite::Force).unwrap();
        let e = file_for(t.path(), &[], Overwrite::Force)
            .unwrap_err()
            .to_string();
        assert!(e.contains("is a directory"), "{e}");
    }
}
