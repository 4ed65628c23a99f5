//! Why a write may have failed without saying so: a full file system or a file-size limit.
//!
//! gmsh reports a full disk by writing an empty or cut-short `.msh` (and exiting 0), so the
//! mesh checks only see "empty"; [`shortage`] says what the storage under that file has left,
//! for the message. `statvfs(3)` gives the blocks available to unprivileged users
//! (`f_bavail * f_frsize`, bytes); `getrlimit(RLIMIT_FSIZE)` the largest file this process
//! and its children may write (`ulimit -f`).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Below this many bytes free, a failed mesh write is put down to a full disk [B]. A mesh
/// file of the cases here is 0.1-10 MB.
const LOW_SPACE_B: u64 = 16 * 1024 * 1024;

/// A sentence naming the storage shortage under `dir`, if there is one: free bytes under
/// [`LOW_SPACE_B`], or a file-size limit (`ulimit -f`) in force.
pub fn shortage(dir: &Path) -> Option<String> {
    let mut notes = Vec::new();
    if let Some(free) = free_bytes(dir) {
        if free < LOW_SPACE_B {
            notes.push(format!(
                "the file system holding {} has {free} bytes free (disk full?)",
                dir.display()
            ));
        }
    }
    if let Some(limit) = file_size_limit() {
        notes.push(format!(
            "files are limited to {limit} bytes (ulimit -f / RLIMIT_FSIZE)"
        ));
    }
    (!notes.is_empty()).then(|| notes.join("; "))
}

/// Bytes available to unprivileged writers on the file system holding `dir`.
fn free_bytes(dir: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    // SAFETY: `c` is a NUL-terminated path; `st` is plain data statvfs fills in.
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::statvfs(c.as_ptr(), &mut st) };
    (rc == 0).then(|| st.f_bavail as u64 * st.f_frsize as u64)
}

/// The soft RLIMIT_FSIZE in bytes, when one is set.
fn file_size_limit() -> Option<u64> {
    // SAFETY: getrlimit fills a plain struct.
    let mut r: libc::rlimit = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::getrlimit(libc::RLIMIT_FSIZE, &mut r) };
    (rc == 0 && r.rlim_cur != libc::RLIM_INFINITY).then_some(r.rlim_cur as u64)
}

/// Bytes a run keeps in hand for its final files (`path.json`, `summary.json`, the rest of
/// `history.csv`) [B].
pub const RESERVE_B: usize = 256 * 1024;

/// Space held in a run's folder for its last words: a hidden file of [`RESERVE_B`] bytes,
/// deleted ([`Reserve::release`]) just before the final files are written, so that a run
/// that fills the disk can still write the summary that says so. Dropped, it deletes itself.
#[derive(Debug)]
pub struct Reserve {
    path: Option<PathBuf>,
}

impl Reserve {
    /// The file name of the reserve in a run's folder.
    pub const NAME: &'static str = ".tearpath-reserve";

    /// Write the reserve into `dir` (a disk that cannot hold it fails here, before any work).
    pub fn claim(dir: &Path) -> Result<Reserve> {
        let path = dir.join(Self::NAME);
        let mut f = std::fs::File::create(&path)
            .map_err(|e| Error::io(&path, "cannot create the space reserve", e))?;
        let r = Reserve {
            path: Some(path.clone()),
        };
        f.write_all(&vec![0u8; RESERVE_B])
            .and_then(|()| f.sync_all())
            .map_err(|e| Error::io(&path, "cannot write the space reserve", e))?;
        Ok(r)
    }

    /// Give the space back (idempotent).
    pub fn release(&mut self) {
        if let Some(p) = self.path.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

impl Drop for Reserve {
    fn drop(&mut self) {
        self.release();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_space_is_read_from_the_file_system() {
        let t = tempfile::tempdir().unwrap();
        assert!(free_bytes(t.path()).is_some());
        assert!(free_bytes(Path::new("/no/such/dir")).is_none());
    }

    #[test]
    fn a_reserve_holds_its_bytes_until_released_or_dropped() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join(Reserve::NAME);
        let mut r = Reserve::claim(t.path()).unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().len(), RESERVE_B as u64);
        r.release();
        assert!(!p.exists());
        r.release();
        drop(Reserve::claim(t.path()).unwrap());
        assert!(!p.exists(), "dropped, it deletes itself");
    }
}
