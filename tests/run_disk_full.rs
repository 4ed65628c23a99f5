//! A full disk is reported, not disguised (issue 12, item 5: it once came out as "gmsh
//! failed ... mesh_unsplit.msh is empty" with no `summary.json`).
//!
//! ```text
//!   unshare -rm: a private mount namespace
//!     tmpfs of SIZE at M/  ──  tearpath run beam --out M/out  ──►  fills M/ at some point
//!     (gmsh's mesh, a mesh.msh, a vtu: wherever it runs out)
//!   then M/out is copied out and read:
//!     summary.json  status "failed", the reason names the disk ("No space left on device"
//!                   with the file, or gmsh's cut-short mesh with "0 bytes free")
//!     every iteration before the failing one complete; no temporary file left
//! ```
//!
//! Reference: the OS's ENOSPC ("No space left on device", os error 28). Skipped, with the
//! reason printed, where unprivileged mount namespaces are not available.

use std::path::Path;
use std::process::Command;

use crate::support;

/// Run the beam (quasi-static: a remesh per increment, seconds) into a tmpfs of `size`,
/// then copy what it wrote to `keep`; tearpath's exit code, stderr. None if the platform
/// cannot make the tmpfs.
fn run_on_tmpfs(size: &str, scratch: &Path, keep: &Path) -> Option<(i32, String)> {
    let mount = scratch.join("m");
    std::fs::create_dir_all(&mount).unwrap();
    let script = r#"mount -t tmpfs -o size="$1" tmpfs "$2" || exit 99
"$3" run "$4" --method quasi-static --out "$2/out"; code=$?
cp -a "$2/out" "$5"; exit $code"#;
    let out = Command::new("unshare")
        .args(["-rm", "sh", "-c", script, "sh", size])
        .arg(&mount)
        .arg(env!("CARGO_BIN_EXE_tearpath"))
        .arg(support::cases::case_path("beam_mixed_mode"))
        .arg(keep)
        .env("TMPDIR", scratch)
        .output()
        .ok()?;
    let code = out.status.code().unwrap_or(-1);
    if code == 99 || (code != 0 && !keep.exists()) {
        eprintln!(
            "SKIPPED: cannot mount a private tmpfs here (unshare -rm: {})",
            String::from_utf8_lossy(&out.stderr).trim()
        );
        return None;
    }
    Some((code, String::from_utf8_lossy(&out.stderr).into_owned()))
}

#[test]
fn a_full_disk_is_named_and_the_summary_still_says_so() {
    let t = tempfile::tempdir().unwrap();
    // from "before the first mesh fits" to "a few increments": the disk runs out in gmsh,
    // in the writer, in the history
    for (i, size) in ["300k", "600k", "1200k", "3m"].iter().enumerate() {
        let scratch = t.path().join(format!("s{i}"));
        let keep = t.path().join(format!("out{i}"));
        let Some((code, stderr)) = run_on_tmpfs(size, &scratch, &keep) else {
            return;
        };
        // 1: a write failed (io); 3: gmsh left a cut-short mesh
        assert!([1, 3].contains(&code), "size {size}: exit {code}: {stderr}");
        assert!(!stderr.contains("panicked"), "size {size}: {stderr}");
        let summary = support::read_json(&keep.join("summary.json"));
        assert_eq!(summary["status"], "failed", "size {size}");
        let reason = summary["reason"].as_str().unwrap();
        assert!(
            reason.contains("No space left on device") || reason.contains("0 bytes free"),
            "size {size}: the reason does not name the full disk: {reason}"
        );
        assert!(
            !reason.contains(".tearpath-"),
            "names a temporary file: {reason}"
        );
        // path.json parses; iterations before the last one are complete
        support::read_json(&keep.join("path.json"));
        let mut iters: Vec<_> = std::fs::read_dir(&keep)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                p.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with("iter_")
            })
            .collect();
        iters.sort();
        iters.pop();
        for dir in &iters {
            let msh = dir.join("mesh.msh");
            tearpath::mesh::msh::read_msh(&msh)
                .unwrap_or_else(|e| panic!("size {size}: {} incomplete: {e}", msh.display()));
        }
        for e in walk(&keep) {
            let name = e.file_name().unwrap().to_string_lossy().into_owned();
            assert!(
                !name.starts_with(".tearpath-"),
                "left behind: {}",
                e.display()
            );
        }
    }
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut all = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            all.extend(walk(&p));
        }
        all.push(p);
    }
    all
}
