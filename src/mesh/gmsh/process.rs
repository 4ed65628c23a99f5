//! The one-shot gmsh subprocess: locating the binary, checking its version, running it on
//! a `.geo` and judging what it did.
//!
//! [`run_gmsh`] runs `gmsh FILE.geo -parse_and_exit -nt 1` in the file's folder with
//! `GMSH_HOME` an empty temporary directory (gmsh silently reads `~/.gmsh-options`), a time
//! limit, both pipes drained by threads. gmsh exits 1 on an `Error` but may still write a
//! mesh, and some failures print nothing: a run is a failure on a non-zero exit, on any line
//! containing `Error`, or when the saved `.msh` is missing, empty or has no `$Elements`; the
//! partial mesh is then renamed `<msh>.failed` ([`MeshJob`], shared with the
//! [`super::server`]).

use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};

/// What a gmsh run printed and how long it took.
#[derive(Debug, Clone, PartialEq)]
pub struct GmshLog {
    pub stdout: String,
    pub stderr: String,
    /// Lines containing `Warning`, from both streams.
    pub warnings: Vec<String>,
    /// Wall time of the meshing run \[s\].
    pub wall_s: f64,
    /// `gmsh --version`, e.g. `4.8.4`.
    pub version: String,
}

/// Env variable: explicit path of the gmsh binary.
pub const ENV_GMSH: &str = "TEARPATH_GMSH";
/// Env variable: set to `1` to accept a gmsh version other than 4.8.x.
pub const ENV_ANY_VERSION: &str = "TEARPATH_GMSH_ANY_VERSION";

/// Time limit of `gmsh --version` \[s\].
const VERSION_TIMEOUT_S: f64 = 30.0;

/// Resolve the gmsh binary: `explicit` (the value of `TEARPATH_GMSH`) if given, else the
/// first executable `gmsh` in the `path` list (the value of `PATH`).
pub fn locate_gmsh(explicit: Option<&OsStr>, path: Option<&OsStr>) -> Result<PathBuf> {
    if let Some(e) = explicit.filter(|e| !e.is_empty()) {
        let p = PathBuf::from(e);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(Error::GmshMissing(format!(
                "{ENV_GMSH}={} is not a file",
                p.display()
            )))
        };
    }
    let dirs: Vec<PathBuf> = path
        .map(|p| std::env::split_paths(p).collect())
        .unwrap_or_default();
    for d in &dirs {
        let cand = d.join("gmsh");
        if is_executable(&cand) {
            return Ok(cand);
        }
    }
    Err(Error::GmshMissing(format!(
        "searched {} PATH entries; or set {ENV_GMSH} to the binary",
        dirs.len()
    )))
}

fn is_executable(p: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        p.metadata()
            .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        p.is_file()
    }
}

/// The gmsh binary named by the environment (`TEARPATH_GMSH`, else `gmsh` on `PATH`).
pub fn find_gmsh() -> Result<PathBuf> {
    locate_gmsh(
        std::env::var_os(ENV_GMSH).as_deref(),
        std::env::var_os("PATH").as_deref(),
    )
}

/// Version of the gmsh found by [`find_gmsh`], checked: 4.8.x, or anything when
/// `TEARPATH_GMSH_ANY_VERSION=1`.
pub fn gmsh_version() -> Result<String> {
    gmsh_version_of(&find_gmsh()?)
}

/// Versions already asked, by binary path and modification time.
static VERSIONS: Mutex<BTreeMap<(PathBuf, Option<std::time::SystemTime>), String>> =
    Mutex::new(BTreeMap::new());

/// Version of the gmsh binary `bin` (`gmsh --version`, stdout or stderr), checked as in
/// [`gmsh_version`]. Answers are cached per binary.
pub fn gmsh_version_of(bin: &Path) -> Result<String> {
    let key = (
        bin.to_path_buf(),
        bin.metadata().and_then(|m| m.modified()).ok(),
    );
    let cached = VERSIONS.lock().ok().and_then(|m| m.get(&key).cloned());
    let found = match cached {
        Some(v) => v,
        None => {
            let out = run_captured(
                bin,
                &[OsStr::new("--version")],
                None,
                VERSION_TIMEOUT_S,
                bin,
            )?;
            let text = format!("{}\n{}", out.stdout, out.stderr);
            let v = parse_version(&text).unwrap_or_else(|| {
                let t = text.trim();
                t.chars().take(200).collect::<String>()
            });
            if let Ok(mut m) = VERSIONS.lock() {
                m.insert(key, v.clone());
            }
            v
        }
    };
    check_version(
        &found,
        std::env::var(ENV_ANY_VERSION).is_ok_and(|v| v == "1"),
    )?;
    Ok(found)
}

/// First token of the form `<int>.<int>.<int>...` in `text`.
pub fn parse_version(text: &str) -> Option<String> {
    text.split_whitespace().find_map(|tok| {
        let parts: Vec<&str> = tok.split('.').collect();
        let digits = |p: &&str| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit());
        (parts.len() >= 3
            && parts[..2].iter().all(digits)
            && parts[2].starts_with(|c: char| c.is_ascii_digit()))
        .then(|| tok.to_string())
    })
}

/// Accept 4.8.x, or anything when `any` is set.
pub fn check_version(found: &str, any: bool) -> Result<()> {
    if any || found.starts_with("4.8.") {
        return Ok(());
    }
    Err(Error::GmshVersion {
        found: found.to_string(),
        hint: format!(
            "install Debian's gmsh (`sudo apt-get install -y gmsh`), point {ENV_GMSH} at a 4.8.x binary, \
             or set {ENV_ANY_VERSION}=1 to try this one anyway (meshes may differ; gmsh >= 4.9 renamed \
             NumPointsPerCurve to Sampling)"
        ),
    })
}

/// The error for a gmsh that could not be started to work on `what`.
pub(super) fn spawn_error(bin: &Path, what: &Path, e: std::io::Error) -> Error {
    match e.kind() {
        std::io::ErrorKind::NotFound | std::io::ErrorKind::PermissionDenied => {
            Error::GmshMissing(format!("cannot run {}: {e}", bin.display()))
        }
        _ => Error::GmshFailed {
            geo: what.to_path_buf(),
            message: format!("cannot start {}: {e}", bin.display()),
        },
    }
}

/// Output of a finished child.
struct Captured {
    status: std::process::ExitStatus,
    stdout: String,
    stderr: String,
    wall_s: f64,
}

/// Run `bin args` with cwd `cwd`, `GMSH_HOME` an empty temporary directory, stdin closed,
/// both pipes drained by threads, killed after `timeout_s`. `what` names the job in errors.
fn run_captured(
    bin: &Path,
    args: &[&OsStr],
    cwd: Option<&Path>,
    timeout_s: f64,
    what: &Path,
) -> Result<Captured> {
    let home = tempfile::tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), "cannot create an empty GMSH_HOME", e))?;
    let mut cmd = Command::new(bin);
    cmd.args(args)
        .env("GMSH_HOME", home.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    let start = Instant::now();
    let mut child = cmd.spawn().map_err(|e| spawn_error(bin, what, e))?;
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        let (tx, rx) = std::sync::mpsc::channel();
        if let Some(mut p) = pipe {
            std::thread::spawn(move || {
                let mut buf = Vec::new();
                let _ = p.read_to_end(&mut buf);
                let _ = tx.send(buf);
            });
        }
        rx
    };
    let out_rx = drain(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err_rx = drain(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let limit = Duration::from_secs_f64(if timeout_s.is_nan() {
        0.0
    } else {
        timeout_s.clamp(0.0, 1e9)
    });
    let mut nap = Duration::from_millis(1);
    let status = loop {
        match child.try_wait() {
            Ok(Some(st)) => break st,
            Ok(None) => {}
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Error::GmshFailed {
                    geo: what.to_path_buf(),
                    message: format!("cannot wait for {}: {e}", bin.display()),
                });
            }
        }
        if start.elapsed() >= limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(Error::GmshFailed {
                geo: what.to_path_buf(),
                message: format!(
                    "timed out after {timeout_s} s (killed); raise mesh.gmsh_timeout or coarsen the mesh"
                ),
            });
        }
        if let Some(signo) = crate::interrupt::requested() {
            let _ = child.kill();
            let _ = child.wait();
            return Err(Error::GmshFailed {
                geo: what.to_path_buf(),
                message: format!(
                    "stopped by {} (gmsh killed and reaped)",
                    crate::interrupt::signal_name(signo)
                ),
            });
        }
        // Polls back off to 2 ms: a mesh takes 0.1-0.3 s, and a 20 ms cap cost 10 ms per
        // remesh on average (a quasi-static run remeshes 30-40 times in a few seconds).
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(2));
    };
    let wall_s = start.elapsed().as_secs_f64();
    // a grandchild holding the pipes open must not hang us: give the readers a moment
    let grab = |rx: std::sync::mpsc::Receiver<Vec<u8>>| {
        String::from_utf8_lossy(&rx.recv_timeout(Duration::from_secs(5)).unwrap_or_default())
            .into_owned()
    };
    Ok(Captured {
        status,
        stdout: grab(out_rx),
        stderr: grab(err_rx),
        wall_s,
    })
}

/// The file named by the last `Save "...";` of a .geo text.
pub(crate) fn save_target(text: &str) -> Option<String> {
    text.lines().rev().find_map(|l| {
        let l = l.trim();
        let rest = l.strip_prefix("Save")?.trim_start();
        let rest = rest.strip_prefix('"')?;
        let end = rest.find('"')?;
        Some(rest[..end].to_string())
    })
}

/// Run gmsh (found by [`find_gmsh`], version checked) on a `.geo` that meshes and saves
/// itself, like those of [`super::write_geo`]. See the module doc for what counts as a failure.
pub fn run_gmsh(geo: &Path, timeout_s: f64) -> Result<GmshLog> {
    run_gmsh_with(&find_gmsh()?, geo, timeout_s)
}

/// [`run_gmsh`] with an explicit binary.
pub fn run_gmsh_with(bin: &Path, geo: &Path, timeout_s: f64) -> Result<GmshLog> {
    let version = gmsh_version_of(bin)?;
    let job = MeshJob::prepare(geo)?;
    let file = geo.file_name().unwrap_or(geo.as_os_str());
    let args = [
        file,
        OsStr::new("-parse_and_exit"),
        OsStr::new("-nt"),
        OsStr::new("1"),
    ];
    let out = match run_captured(bin, &args, Some(&job.dir), timeout_s, geo) {
        Ok(o) => o,
        Err(Error::GmshFailed { message, .. }) => return Err(job.set_aside(message)),
        Err(e) => return Err(e),
    };
    let exit = (!out.status.success()).then(|| match out.status.code() {
        Some(c) => format!("exit status {c}"),
        None => format!("killed by a signal ({})", out.status),
    });
    job.judge(out.stdout, out.stderr, exit, out.wall_s, version)
}

/// One mesh to make: the `.geo`, the mesh it saves, and where a failed mesh is set aside.
/// Shared by the one-process-per-mesh runner and the [`super::server`].
pub(super) struct MeshJob {
    geo: PathBuf,
    /// The `.geo`'s folder (gmsh resolves a relative `Save` against it).
    dir: PathBuf,
    /// The mesh the `.geo` saves.
    msh: PathBuf,
    /// `<msh>.failed`: where a partial mesh goes when the run failed.
    failed: PathBuf,
}

impl MeshJob {
    /// Read the `.geo`, find its `Save` target, remove a stale mesh of an earlier run.
    pub(super) fn prepare(geo: &Path) -> Result<MeshJob> {
        let text =
            std::fs::read_to_string(geo).map_err(|e| Error::io(geo, "cannot read .geo file", e))?;
        let target = save_target(&text).ok_or_else(|| Error::GmshFailed {
            geo: geo.to_path_buf(),
            message: "the .geo has no `Save \"<file>.msh\";` line, so gmsh would write no mesh"
                .to_string(),
        })?;
        let dir = match geo.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let msh = dir.join(&target);
        let failed = PathBuf::from(format!("{}.failed", msh.display()));
        // never take a stale mesh for this run's output
        for p in [&msh, &failed] {
            match std::fs::remove_file(p) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(Error::io(p, "cannot remove the previous mesh", e)),
            }
        }
        Ok(MeshJob {
            geo: geo.to_path_buf(),
            dir,
            msh,
            failed,
        })
    }

    /// The failure `msg`, after moving a partial mesh out of the way (and saying so).
    pub(super) fn set_aside(&self, msg: String) -> Error {
        let note = if self.msh.exists() {
            match std::fs::rename(&self.msh, &self.failed) {
                Ok(()) => format!(" (the partial mesh was moved to {})", self.failed.display()),
                Err(e) => {
                    let _ = std::fs::remove_file(&self.msh);
                    format!(" (the partial mesh could not be renamed: {e}; removed)")
                }
            }
        } else {
            String::new()
        };
        Error::GmshFailed {
            geo: self.geo.clone(),
            message: format!("{msg}{note}"),
        }
    }

    /// Judge what gmsh printed for this mesh: a failure on `exit` (a non-zero exit status,
    /// described), on any line containing `Error`, or on a missing, empty or truncated mesh.
    pub(super) fn judge(
        &self,
        stdout: String,
        stderr: String,
        exit: Option<String>,
        wall_s: f64,
        version: String,
    ) -> Result<GmshLog> {
        let lines = || stderr.lines().chain(stdout.lines());
        let errors: Vec<&str> = lines()
            .filter(|l| l.contains("Error"))
            .map(str::trim)
            .collect();
        let warnings: Vec<String> = lines()
            .filter(|l| l.contains("Warning"))
            .map(|l| l.trim().to_string())
            .collect();
        let mut problems = Vec::new();
        let failed_exit = exit.is_some();
        if let Some(e) = exit {
            problems.push(e);
        }
        if !errors.is_empty() {
            let shown: Vec<&str> = errors.iter().take(10).copied().collect();
            let more = if errors.len() > 10 {
                format!(" (and {} more)", errors.len() - 10)
            } else {
                String::new()
            };
            problems.push(format!("gmsh said: {}{more}", shown.join(" | ")));
        } else if failed_exit {
            let tail: Vec<&str> = stderr
                .lines()
                .rev()
                .take(5)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect();
            if !tail.is_empty() {
                problems.push(format!("stderr ends: {}", tail.join(" | ")));
            }
        }
        if problems.is_empty() {
            let msh = &self.msh;
            match std::fs::read_to_string(msh) {
                Err(_) => problems.push(format!("no mesh was written to {}", msh.display())),
                Ok(t) if t.trim().is_empty() => {
                    problems.push(format!("the mesh {} is empty", msh.display()))
                }
                Ok(t) if !(t.contains("$Elements") && t.contains("$EndElements")) => {
                    problems.push(format!(
                        "the mesh {} has no complete $Elements section",
                        msh.display()
                    ))
                }
                Ok(_) => {}
            }
            if !problems.is_empty() {
                let dir = msh.parent().unwrap_or(Path::new("."));
                problems.extend(crate::output::storage::shortage(dir));
            }
        }
        if !problems.is_empty() {
            return Err(self.set_aside(problems.join("; ")));
        }
        Ok(GmshLog {
            stdout,
            stderr,
            warnings,
            wall_s,
            version,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_parsing_and_check() {
        assert_eq!(parse_version("4.8.4\n").as_deref(), Some("4.8.4"));
        assert_eq!(
            parse_version("gmsh 4.11.1-git-abc\n").as_deref(),
            Some("4.11.1-git-abc")
        );
        assert_eq!(parse_version("no version"), None);
        check_version("4.8.4", false).unwrap();
        let e = check_version("4.11.1", false).unwrap_err().to_string();
        assert!(e.contains("4.11.1") && e.contains(ENV_ANY_VERSION), "{e}");
        check_version("4.11.1", true).unwrap();
    }

    #[test]
    fn locate_gmsh_honours_the_explicit_path_and_path_list() {
        let e = locate_gmsh(Some(OsStr::new("/nonexistent/gmsh")), None).unwrap_err();
        assert!(matches!(e, Error::GmshMissing(_)), "{e}");
        assert!(e.to_string().contains("sudo apt-get install -y gmsh"));
        let e = locate_gmsh(None, Some(OsStr::new("/nonexistent-a:/nonexistent-b"))).unwrap_err();
        assert!(matches!(e, Error::GmshMissing(_)), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let fake = dir.path().join("gmsh");
        std::fs::write(&fake, "#!/bin/sh\necho 4.8.4\n").unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
        }
        let path = std::env::join_paths([Path::new("/nonexistent-a"), dir.path()]).unwrap();
        assert_eq!(locate_gmsh(None, Some(&path)).unwrap(), fake);
        assert_eq!(locate_gmsh(Some(fake.as_os_str()), None).unwrap(), fake);
    }
}
