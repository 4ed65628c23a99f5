//! Stopping is normal, with real signals (issue 12, item 2): Ctrl-C (SIGINT) or SIGTERM sent
//! to a running `tearpath run` end it at the next safe point, in the solver or in gmsh, with
//! complete files, a summary that says "interrupted", exit 128 + signo, no gmsh left
//! running and no temporary file left; `--resume` then gives the uninterrupted path; and a
//! closed stdout/stderr never stops a run.
//!
//! ```text
//!   tearpath run (child) ──stderr──► "increment 2 ..."  ──► kill -TERM ──► exit 143
//!        │ TMPDIR = a fresh folder (must be empty afterwards: gmsh server's folder, GMSH_HOME)
//!        └─ gmsh (its pid recorded by a wrapper) ──► must be gone afterwards
//! ```
//!
//! References: POSIX exit status of a process ended by a signal, 128 + signo (130 for
//! SIGINT, 143 for SIGTERM); the uninterrupted run of the same case for the resumed path.

use std::io::{BufRead, BufReader};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::support;

/// The beam case, cut to `max_increments` (the stops need a few increments, not the path).
fn short_beam(dir: &Path, max_increments: usize) -> PathBuf {
    let mut v = support::cases::json("beam_mixed_mode");
    v["propagation"]["max_increments"] = max_increments.into();
    let p = dir.join("beam_short.json");
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p
}

/// `tearpath run CASE --out OUT` with TMPDIR = `tmp`, stderr piped; extra environment.
fn spawn_run(case: &Path, out: &Path, tmp: &Path, env: &[(&str, &str)]) -> Child {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tearpath"));
    cmd.args([
        "run".as_ref(),
        case.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ])
    .env("TMPDIR", tmp)
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.spawn().expect("tearpath runs")
}

/// Read the child's stderr until a line starts with `prefix`; then signal it with `signo`
/// and wait: its exit code. The rest of stderr is drained in the background.
fn signal_at_line(mut child: Child, prefix: &str, signo: i32) -> i32 {
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let mut seen = Vec::new();
    loop {
        match lines.next() {
            Some(Ok(l)) => {
                let hit = l.starts_with(prefix);
                seen.push(l);
                if hit {
                    break;
                }
            }
            _ => panic!("the run ended before `{prefix}`: {seen:#?}"),
        }
    }
    std::thread::spawn(move || for _ in lines {});
    // SAFETY: kill(2) on the pid of our own child, which has not been waited for.
    unsafe {
        libc::kill(child.id() as i32, signo);
    }
    let status = child.wait().unwrap();
    status.code().unwrap_or(-1)
}

/// The run in `out` stopped cleanly: summary "interrupted", its increments those of the
/// path, every history row complete.
fn assert_stopped_cleanly(out: &Path) {
    let summary = support::read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted", "{summary:#}");
    let path = support::read_json(&out.join("path.json"));
    assert_eq!(
        summary["increments"].as_u64().unwrap() as usize,
        path["increments"].as_array().unwrap().len()
    );
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    for row in history.lines().skip(1) {
        let n = row.split(',').filter(|f| f.parse::<f64>().is_ok()).count();
        assert_eq!(n, 10, "a complete history row: {row}");
    }
}

/// Nothing left in the child's TMPDIR (the gmsh server's folder and pipes, GMSH_HOME).
fn assert_no_temp_files(tmp: &Path) {
    let left: Vec<_> = std::fs::read_dir(tmp)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// Is process `pid` still there (a zombie counts as gone)?
fn alive(pid: i32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => !stat.contains(") Z "),
        Err(_) => false,
    }
}

/// Wait up to 5 s for `pid` to be gone; false if it is still running.
fn gone(pid: i32) -> bool {
    let t = Instant::now();
    while alive(pid) {
        if t.elapsed() > Duration::from_secs(5) {
            return false;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    true
}

#[test]
fn sigterm_between_increments_stops_cleanly_and_resume_gives_the_uninterrupted_path() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let case = short_beam(dir.path(), 6);
    let whole = dir.path().join("whole");
    let code = spawn_run(&case, &whole, &tmp, &[]).wait().unwrap().code();
    assert_eq!(code, Some(0));

    let out = dir.path().join("stopped");
    let code = signal_at_line(
        spawn_run(&case, &out, &tmp, &[]),
        "increment   2",
        libc::SIGTERM,
    );
    assert_eq!(code, 143, "128 + SIGTERM");
    assert_stopped_cleanly(&out);
    assert_no_temp_files(&tmp);

    let resumed = Command::new(env!("CARGO_BIN_EXE_tearpath"))
        .args(["run".as_ref(), "--resume".as_ref(), out.as_os_str()])
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(
        std::fs::read(out.join("path.json")).unwrap(),
        std::fs::read(whole.join("path.json")).unwrap(),
        "the resumed run follows the uninterrupted path"
    );
    assert_no_temp_files(&tmp);
}

#[test]
fn ctrl_c_in_the_explicit_solve_of_the_first_iteration_stops_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let case = short_beam(dir.path(), 6);
    // "iteration 0: ..." is printed once the first mesh is written and the solve starts
    let out = dir.path().join("stopped_solve");
    let code = signal_at_line(
        spawn_run(&case, &out, &tmp, &[]),
        "iteration 0:",
        libc::SIGINT,
    );
    assert_eq!(code, 130, "128 + SIGINT");
    assert_stopped_cleanly(&out);
    assert!(
        out.join("iter_000/mesh.msh").is_file(),
        "the first mesh is on disk"
    );
    assert_no_temp_files(&tmp);
}

/// A `gmsh` wrapper in `dir`: `--version` passes through; a mesh run records its pid in
/// `dir/gmsh.pid` and then runs `body` (`{real}` is the real binary).
fn gmsh_wrapper(dir: &Path, body: &str) -> PathBuf {
    let real = tearpath::mesh::gmsh::find_gmsh().expect("gmsh installed for the test suite");
    let fake = dir.join("gmsh");
    let pid = dir.join("gmsh.pid");
    std::fs::write(
        &fake,
        format!(
            "#!/bin/sh\nif [ \"$1\" = \"--version\" ]; then exec {real} --version; fi\n\
             echo $$ > {pid}\n{}",
            body.replace("{real}", &real.display().to_string()),
            real = real.display(),
            pid = pid.display()
        ),
    )
    .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    fake
}

#[test]
fn a_stop_while_gmsh_meshes_kills_and_reaps_gmsh_in_both_gmsh_modes() {
    for server in [false, true] {
        let dir = tempfile::tempdir().unwrap();
        let tmp = dir.path().join("tmp");
        std::fs::create_dir(&tmp).unwrap();
        // a gmsh that takes a minute before it starts: one-shot mode sleeps, then meshes;
        // the server's driver sleeps before its request loop
        let fake = if server {
            gmsh_wrapper(
                dir.path(),
                "d=\"${1%.geo}_slow.geo\"\nsed 's/^For (1:/Sleep 60;\\nFor (1:/' \"$1\" > \"$d\"\n\
                 shift\nexec {real} \"$d\" \"$@\"\n",
            )
        } else {
            gmsh_wrapper(dir.path(), "sleep 60\nexec {real} \"$@\"\n")
        };
        let case = dir.path().join("gelatin.json");
        std::fs::write(
            &case,
            serde_json::to_string(&support::cases::json("gelatin_tension")).unwrap(),
        )
        .unwrap();
        let out = dir.path().join("stopped");
        let child = spawn_run(
            &case,
            &out,
            &tmp,
            &[
                ("TEARPATH_GMSH", fake.to_str().unwrap()),
                ("TEARPATH_GMSH_SERVER", if server { "1" } else { "0" }),
            ],
        );
        let pid_file = dir.path().join("gmsh.pid");
        let t = Instant::now();
        while !pid_file.exists() {
            assert!(t.elapsed() < Duration::from_secs(30), "gmsh was started");
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        let mut child = child;
        // SAFETY: kill(2) on our own child.
        unsafe {
            libc::kill(child.id() as i32, libc::SIGINT);
        }
        let started = Instant::now();
        let code = child.wait().unwrap().code();
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "the stop did not wait for gmsh's minute (server {server})"
        );
        assert_eq!(code, Some(130), "server {server}");
        let gmsh_pid: i32 = std::fs::read_to_string(&pid_file)
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        assert!(
            gone(gmsh_pid),
            "gmsh {gmsh_pid} still runs (server {server})"
        );
        let summary = support::read_json(&out.join("summary.json"));
        assert_eq!(
            summary["status"], "interrupted",
            "server {server}: {summary:#}"
        );
        assert_no_temp_files(&tmp);
    }
}

#[test]
fn a_closed_stdout_and_stderr_never_stop_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("gelatin.json");
    std::fs::write(
        &case,
        serde_json::to_string(&support::cases::json("gelatin_tension")).unwrap(),
    )
    .unwrap();
    let out = dir.path().join("run");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tearpath"))
        .args([
            "run".as_ref(),
            case.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // as `tearpath run ... 2>&1 | head -1` does once it has its line
    drop(child.stdout.take());
    drop(child.stderr.take());
    let code = child.wait().unwrap().code();
    assert_eq!(code, Some(0));
    let summary = support::read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "finished", "{summary:#}");
}
