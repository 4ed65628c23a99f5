//! One gmsh process kept up between meshes.
//!
//! Starting gmsh 4.8.4 costs more than meshing a small 2D scene: of the 832 M instructions
//! (callgrind) of one beam remesh (5,150 triangles), 318 M are spent before the first line
//! of the `.geo` is read (`gmsh -version`, mostly the dynamic linker's relocations). On the
//! beam's quasi-static run, meshing took a median 0.141 s per mesh with one gmsh process
//! per mesh and 0.053 s with this server (`scripts/bench_gmsh_server.sh`, three
//! interleaved rounds). A propagation run remeshes 30-70 times, so the pipeline keeps one
//! gmsh per run ([`super::Mesher`]).
//!
//! # Protocol
//! gmsh has no request loop of its own in batch mode, so a small driver script gives it
//! one: it includes a named pipe per request, and opening a pipe for reading blocks until
//! a writer comes. Each request names the pipe of the next one, so a request is written
//! only into a pipe gmsh has opened for it (a writer's non-blocking open fails with ENXIO
//! until then): nothing can be written too early or read twice.
//!
//! ```text
//!   tearpath                                     gmsh driver.geo -parse_and_exit -nt 1
//!   -------------------------------------------  -------------------------------------------
//!   mkfifo <tmp>/request_1, start gmsh           tearpath_next = "<tmp>/request_1";
//!                                                For (1:1e6)
//!   request n:                                     Include Str(tearpath_next); <- blocks
//!     mkfifo <tmp>/request_<n+1>                 EndFor                        until a writer
//!     open(request_<n>, O_WRONLY | O_NONBLOCK)
//!       (ENXIO until gmsh has it open: retry)
//!     write  Delete All;
//!            Include "<abs path>/mesh.geo";      (parses to EOF: meshes and saves)
//!            tearpath_next = "<tmp>/request_<n+1>";
//!            Printf("tearpath-done <n>");     -> stdout: "tearpath-done <n>"
//!            Error("tearpath-done <n>");      -> stderr: "Error   : tearpath-done <n>"
//!     close (EOF ends gmsh's read)
//!     read both pipes up to the marker <n>: what gmsh printed for this mesh
//!     remove request_<n>
//! ```
//!
//! The markers close each request on both streams, so every line printed for mesh n is
//! read before mesh n is judged, exactly as a one-shot run's whole output is
//! ([`super::process::MeshJob::judge`]; the marker lines themselves are dropped). `Delete All` clears
//! the models, the fields and the parser's variables, as a fresh process starts; the loop
//! has no variable for it to clear, and the next pipe's name is set after it.
//! (`Delete Model; Delete Physicals;` is not enough: the physical *names* of the previous
//! scene stayed in the next scene's `$PhysicalNames`.) Every `.geo` of
//! [`super::write_geo`] sets all the options it uses, and the meshes come out
//! byte-identical to one-shot runs (`tests/gmsh_server.rs`).
//!
//! Failure handling: a request that times out, a gmsh that exits (a crash, or the driver's
//! loop running out), or a mesh judged failed all end this server; [`super::Mesher`] starts
//! a fresh one for the next mesh, so no state of a failed mesh leaks into the next.

use std::ffi::OsStr;
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use super::process::{spawn_error, GmshLog, MeshJob};
use super::GeoText;
use crate::error::{Error, Result};

/// Iterations of the driver's loop: more meshes than any run makes; when it runs out, gmsh
/// exits and the next mesh starts a new server.
const DRIVER_REQUESTS: u64 = 1_000_000;

/// A running gmsh serving mesh requests through named pipes.
pub struct GmshServer {
    bin: PathBuf,
    version: String,
    child: Child,
    /// Holds the driver script, the request pipes and an empty `GMSH_HOME`.
    dir: tempfile::TempDir,
    stdout: Receiver<String>,
    stderr: Receiver<String>,
    /// Number of the next request (markers carry it).
    next: u64,
}

impl GmshServer {
    /// Start gmsh on the driver script; it waits for the first request. `version` is the
    /// already checked `gmsh --version` of `bin`.
    pub fn start(bin: &Path, version: String) -> Result<GmshServer> {
        let dir = tempfile::tempdir().map_err(|e| {
            Error::io(
                std::env::temp_dir(),
                "cannot create a folder for the gmsh server",
                e,
            )
        })?;
        let home = dir.path().join("home");
        std::fs::create_dir(&home)
            .map_err(|e| Error::io(&home, "cannot create an empty GMSH_HOME", e))?;
        let first = request_pipe(dir.path(), 1);
        make_fifo(&first)?;
        let driver = dir.path().join("driver.geo");
        let text = format!(
            "// tearpath's gmsh server: one request per pass, each from its own named pipe\n\
             tearpath_next = \"{}\";\nFor (1:{DRIVER_REQUESTS})\n  Include Str(tearpath_next);\nEndFor\n",
            GeoText::path(&first, "the gmsh server's request pipe")?
        );
        std::fs::write(&driver, text)
            .map_err(|e| Error::io(&driver, "cannot write the gmsh driver script", e))?;
        let mut child = Command::new(bin)
            .args([
                driver.as_os_str(),
                OsStr::new("-parse_and_exit"),
                OsStr::new("-nt"),
                OsStr::new("1"),
            ])
            .current_dir(dir.path())
            .env("GMSH_HOME", &home)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| spawn_error(bin, &driver, e))?;
        let stdout = lines_of(child.stdout.take());
        let stderr = lines_of(child.stderr.take());
        Ok(GmshServer {
            bin: bin.to_path_buf(),
            version,
            child,
            dir,
            stdout,
            stderr,
            next: 1,
        })
    }

    /// The binary this server runs.
    pub fn bin(&self) -> &Path {
        &self.bin
    }

    /// Mesh `geo` (a `.geo` that meshes and saves itself, like those of
    /// [`super::write_geo`]) within `timeout_s`, judged as a one-shot run is. On `Err` the
    /// server is no longer usable: drop it.
    pub fn mesh(&mut self, geo: &Path, timeout_s: f64) -> Result<GmshLog> {
        let job = MeshJob::prepare(geo)?;
        let start = Instant::now();
        let limit = Duration::from_secs_f64(if timeout_s.is_nan() {
            0.0
        } else {
            timeout_s.clamp(0.0, 1e9)
        });
        let deadline = start + limit;
        let abs = std::path::absolute(geo).map_err(|e| Error::io(geo, "cannot resolve", e))?;
        let n = self.next;
        self.next += 1;
        // The script is included through a link in the server's own folder, so the output
        // folder's path (any characters at all) never goes into gmsh's text; the .geo's
        // relative `Save` resolves against the link, which is the output folder.
        let link = self.dir.path().join(format!("job_{n}"));
        let (folder, name) = match (abs.parent(), abs.file_name()) {
            (Some(d), Some(f)) => (d, f),
            _ => {
                return Err(fail(
                    &abs,
                    "expected a path to a .geo file in a folder".into(),
                ))
            }
        };
        std::os::unix::fs::symlink(folder, &link)
            .map_err(|e| Error::io(&link, "cannot link the output folder for gmsh", e))?;
        let include = GeoText::path(&link.join(name), "the .geo path given to the gmsh server");
        let marker = format!("tearpath-done {n}");
        let (this, next) = (
            request_pipe(self.dir.path(), n),
            request_pipe(self.dir.path(), n + 1),
        );
        let request = include.and_then(|include| {
            make_fifo(&next)?;
            Ok(format!(
                "Delete All;\nInclude \"{include}\";\ntearpath_next = \"{}\";\nPrintf(\"{marker}\");\nError(\"{marker}\");\n",
                GeoText::path(&next, "the gmsh server's request pipe")?
            ))
        });
        let request = match request {
            Ok(r) => r,
            Err(e) => {
                let _ = std::fs::remove_file(&link);
                return Err(e);
            }
        };
        let sent = self.send(&this, &request, deadline, timeout_s);
        let logs = sent.and_then(|()| {
            let err = self.read_to(&marker, true, deadline, timeout_s)?;
            let out = self.read_to(&marker, false, deadline, timeout_s)?;
            Ok((out, err))
        });
        let _ = std::fs::remove_file(&this);
        let _ = std::fs::remove_file(&link);
        let (stdout, stderr) = match logs {
            Ok(l) => l,
            Err(message) => return Err(job.set_aside(message)),
        };
        job.judge(
            stdout,
            stderr,
            None,
            start.elapsed().as_secs_f64(),
            self.version.clone(),
        )
    }

    /// Write one request into its pipe `path` once gmsh has opened it for reading.
    fn send(
        &mut self,
        path: &Path,
        request: &str,
        deadline: Instant,
        timeout_s: f64,
    ) -> std::result::Result<(), String> {
        let mut pipe = loop {
            match std::fs::OpenOptions::new()
                .write(true)
                .custom_flags(libc::O_NONBLOCK)
                .open(path)
            {
                Ok(f) => break f,
                // no reader yet: gmsh is still starting or finishing the previous request
                Err(e) if e.raw_os_error() == Some(libc::ENXIO) => {
                    if let Some(gone) = self.exited() {
                        return Err(format!("{gone}{}", self.last_words()));
                    }
                    if Instant::now() >= deadline {
                        return Err(timed_out(timeout_s));
                    }
                    if let Some(stop) = stopped() {
                        return Err(stop);
                    }
                    std::thread::sleep(Duration::from_micros(200));
                }
                Err(e) => return Err(format!("cannot open the request pipe: {e}")),
            }
        };
        // back to blocking writes: gmsh is reading
        use std::os::fd::AsRawFd;
        let fd = pipe.as_raw_fd();
        // SAFETY: `fd` is the open descriptor of `pipe`, which lives through both calls.
        unsafe {
            let flags = libc::fcntl(fd, libc::F_GETFL);
            libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK);
        }
        pipe.write_all(request.as_bytes())
            .map_err(|e| format!("cannot write the request to gmsh: {e}"))
    }

    /// Lines of one stream up to (without) the line ending in `marker`.
    fn read_to(
        &mut self,
        marker: &str,
        stderr: bool,
        deadline: Instant,
        timeout_s: f64,
    ) -> std::result::Result<String, String> {
        let mut text = String::new();
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let rx = if stderr { &self.stderr } else { &self.stdout };
            // wake up now and then to honour a stop request (a mesh can take minutes)
            match rx.recv_timeout(left.min(STOP_POLL)) {
                Ok(line) if line.trim_end().ends_with(marker) => return Ok(text),
                Ok(line) => {
                    text.push_str(&line);
                    text.push('\n');
                }
                Err(RecvTimeoutError::Timeout) if left > STOP_POLL => {
                    if let Some(stop) = stopped() {
                        return Err(stop);
                    }
                }
                Err(RecvTimeoutError::Timeout) => return Err(timed_out(timeout_s)),
                Err(RecvTimeoutError::Disconnected) => {
                    // the stream closed: gmsh is gone; give it a moment to be reaped
                    let t = Instant::now();
                    let gone = loop {
                        if let Some(g) = self.exited() {
                            break g;
                        }
                        if t.elapsed() > Duration::from_secs(2) {
                            break "gmsh closed its output but is still running".to_string();
                        }
                        std::thread::sleep(Duration::from_millis(1));
                    };
                    let tail: Vec<&str> = text.lines().rev().take(5).collect();
                    let tail: Vec<&str> = tail.into_iter().rev().collect();
                    return Err(if tail.is_empty() {
                        gone
                    } else {
                        format!("{gone}; it printed last: {}", tail.join(" | "))
                    });
                }
            }
        }
    }

    /// "; it printed last: ..." with the last stderr lines of a gmsh that has exited (read
    /// until its stream closes, at most 1 s), or nothing.
    fn last_words(&self) -> String {
        let mut tail: Vec<String> = Vec::new();
        let until = Instant::now() + Duration::from_secs(1);
        while let Ok(l) = self
            .stderr
            .recv_timeout(until.saturating_duration_since(Instant::now()))
        {
            tail.push(l);
        }
        let start = tail.len().saturating_sub(5);
        if tail.is_empty() {
            String::new()
        } else {
            format!("; it printed last: {}", tail[start..].join(" | "))
        }
    }

    /// `Some(description)` if gmsh has exited.
    fn exited(&mut self) -> Option<String> {
        match self.child.try_wait() {
            Ok(Some(st)) => Some(match st.code() {
                Some(c) => format!("gmsh exited while meshing (exit status {c})"),
                None => format!("gmsh died while meshing (killed by a signal: {st})"),
            }),
            Ok(None) => None,
            Err(e) => Some(format!("cannot wait for gmsh: {e}")),
        }
    }
}

impl Drop for GmshServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `<dir>/request_<n>`: the pipe of request n.
fn request_pipe(dir: &Path, n: u64) -> PathBuf {
    dir.join(format!("request_{n}"))
}

/// Create the named pipe `path` (mode 0600).
fn make_fifo(path: &Path) -> Result<()> {
    let c_path = std::ffi::CString::new(path.as_os_str().as_encoded_bytes())
        .map_err(|_| fail(path, "the request pipe's path has a NUL byte".into()))?;
    // SAFETY: `c_path` is a valid NUL-terminated path that outlives the call.
    if unsafe { libc::mkfifo(c_path.as_ptr(), 0o600) } != 0 {
        return Err(Error::io(
            path,
            "cannot create a gmsh request pipe (mkfifo)",
            std::io::Error::last_os_error(),
        ));
    }
    Ok(())
}

fn fail(p: &Path, message: String) -> Error {
    Error::GmshFailed {
        geo: p.to_path_buf(),
        message,
    }
}

/// How often a wait for gmsh checks for a stop request ([`crate::interrupt`]).
const STOP_POLL: Duration = Duration::from_millis(50);

/// The failure message of a mesh cut short by a stop request, if one came. The caller
/// drops the server, which kills and reaps gmsh.
fn stopped() -> Option<String> {
    crate::interrupt::requested().map(|signo| {
        format!(
            "stopped by {} (gmsh killed and reaped)",
            crate::interrupt::signal_name(signo)
        )
    })
}

fn timed_out(timeout_s: f64) -> String {
    format!("timed out after {timeout_s} s (killed); raise mesh.gmsh_timeout or coarsen the mesh")
}

/// A thread that sends each line of `pipe` (lossy UTF-8, without the line break).
fn lines_of<R: Read + Send + 'static>(pipe: Option<R>) -> Receiver<String> {
    let (tx, rx) = channel();
    if let Some(p) = pipe {
        std::thread::spawn(move || {
            let mut r = BufReader::new(p);
            let mut buf = Vec::new();
            loop {
                buf.clear();
                match r.read_until(b'\n', &mut buf) {
                    Ok(0) | Err(_) => break,
                    Ok(_) => {
                        let line = String::from_utf8_lossy(&buf);
                        if tx
                            .send(line.trim_end_matches(['\n', '\r']).to_string())
                            .is_err()
                        {
                            break;
                        }
                    }
                }
            }
        });
    }
    rx
}
