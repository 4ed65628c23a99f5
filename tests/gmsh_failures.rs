//! A gmsh run that fails is reported as a failure, never taken as a mesh.
//!
//! Reference: `docs/gmsh.md`, "Running it": gmsh 4.8.4 exits 1 after an
//! `Error` line but may still write the output file (a syntax error still gives a 0-element
//! mesh); failures that print nothing exist too. The real gmsh is used for the syntax error;
//! small shell scripts stand in for a gmsh that hangs, prints an unknown version, exits
//! without a mesh, or prints an error after writing a partial mesh.
//!
//! ```text
//!   run_gmsh_with(bin, mesh.geo, limit)
//!     bin --version  ->  4.8.x ?            no -> GmshVersion
//!     bin mesh.geo -parse_and_exit -nt 1    (cwd = folder of mesh.geo, GMSH_HOME empty)
//!     rc != 0 | "Error" line | no/empty msh | timeout  -> GmshFailed, msh -> msh.failed
//! ```

use crate::support;

use std::path::{Path, PathBuf};

use support::gmsh::failed_message;
use tearpath::mesh::gmsh::{gmsh_version_of, run_gmsh_with};
use tearpath::Error;

/// An executable shell script `name` in `dir` that answers `--version` with `version` and
/// otherwise runs `body` (in the .geo's folder).
fn fake_gmsh(dir: &Path, name: &str, version: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    let text = format!(
        "#!/bin/sh\nif [ \"$1\" = \"--version\" ]; then echo {version} >&2; exit 0; fi\n{body}\n"
    );
    std::fs::write(&p, text).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    p
}

/// A .geo that saves `mesh.msh` (content irrelevant for the fakes).
fn geo(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("mesh.geo");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn syntax_error_is_quoted_and_the_partial_mesh_set_aside() {
    let dir = tempfile::tempdir().unwrap();
    let g = geo(
        dir.path(),
        "Point(1) = {0, 0, 0;\nMesh 2;\nSave \"mesh.msh\";\n",
    );
    let m = failed_message(run_gmsh_with(
        &tearpath::mesh::gmsh::find_gmsh().unwrap(),
        &g,
        30.0,
    ));
    // gmsh's own line: "Error   : 'mesh.geo', line 1: syntax error (;)"
    assert!(m.contains("exit status 1"), "{m}");
    assert!(m.contains("'mesh.geo', line 1: syntax error"), "{m}");
    // gmsh wrote an empty mesh anyway: it must not stay as mesh.msh
    assert!(!dir.path().join("mesh.msh").exists());
    assert!(dir.path().join("mesh.msh.failed").exists());
    assert!(m.contains("mesh.msh.failed"), "{m}");
}

#[test]
fn error_line_fails_even_with_exit_zero() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_gmsh(
        dir.path(),
        "gmsh-err",
        "4.8.4",
        "printf '$MeshFormat\\n$Elements\\n0\\n$EndElements\\n' > mesh.msh\necho 'Error   : Unable to recover the edge 12 (1/3) on curve 7' >&2\nexit 0",
    );
    let g = geo(dir.path(), "Mesh 2;\nSave \"mesh.msh\";\n");
    let m = failed_message(run_gmsh_with(&bin, &g, 30.0));
    assert!(m.contains("Unable to recover the edge 12"), "{m}");
    assert!(!m.contains("exit status"), "{m}");
    assert!(!dir.path().join("mesh.msh").exists());
}

#[test]
fn missing_or_empty_mesh_fails() {
    let dir = tempfile::tempdir().unwrap();
    let g = geo(dir.path(), "Mesh 2;\nSave \"mesh.msh\";\n");
    // a stale mesh from an earlier run must not be taken for this run's output
    std::fs::write(dir.path().join("mesh.msh"), "$Elements\n$EndElements\n").unwrap();
    let bin = fake_gmsh(dir.path(), "gmsh-none", "4.8.4", "exit 0");
    let m = failed_message(run_gmsh_with(&bin, &g, 30.0));
    assert!(m.contains("no mesh was written"), "{m}");
    let bin = fake_gmsh(dir.path(), "gmsh-empty", "4.8.4", ": > mesh.msh\nexit 0");
    let m = failed_message(run_gmsh_with(&bin, &g, 30.0));
    assert!(m.contains("is empty"), "{m}");
    let bin = fake_gmsh(
        dir.path(),
        "gmsh-cut",
        "4.8.4",
        "echo '$MeshFormat' > mesh.msh\nexit 0",
    );
    let m = failed_message(run_gmsh_with(&bin, &g, 30.0));
    assert!(m.contains("no complete $Elements"), "{m}");
    // a .geo that does not save anything is refused before running
    let g2 = dir.path().join("nosave.geo");
    std::fs::write(&g2, "Mesh 2;\n").unwrap();
    let m = failed_message(run_gmsh_with(&bin, &g2, 30.0));
    assert!(m.contains("no `Save"), "{m}");
}

#[test]
fn hanging_gmsh_is_killed_at_the_time_limit() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_gmsh(
        dir.path(),
        "gmsh-hang",
        "4.8.4",
        "echo '$MeshFormat' > mesh.msh\nexec sleep 30",
    );
    let g = geo(dir.path(), "Mesh 2;\nSave \"mesh.msh\";\n");
    let m = failed_message(run_gmsh_with(&bin, &g, 0.5));
    assert!(m.contains("timed out after 0.5 s"), "{m}");
    assert!(!dir.path().join("mesh.msh").exists());
    assert!(dir.path().join("mesh.msh.failed").exists());
}

#[test]
fn unknown_version_and_missing_binary() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_gmsh(dir.path(), "gmsh-new", "4.11.1", "exit 0");
    match gmsh_version_of(&bin) {
        Err(e @ Error::GmshVersion { .. }) => {
            let m = e.to_string();
            assert!(
                m.contains("4.11.1") && m.contains("TEARPATH_GMSH_ANY_VERSION=1"),
                "{m}"
            );
        }
        other => panic!("expected GmshVersion, got {other:?}"),
    }
    let bin = fake_gmsh(dir.path(), "gmsh-junk", "banana", "exit 0");
    assert!(
        matches!(gmsh_version_of(&bin), Err(Error::GmshVersion { found, .. }) if found == "banana")
    );
    let g = geo(dir.path(), "Mesh 2;\nSave \"mesh.msh\";\n");
    let r = run_gmsh_with(&dir.path().join("no-such-gmsh"), &g, 30.0);
    match r {
        Err(e @ Error::GmshMissing(_)) => {
            assert!(e.to_string().contains("sudo apt-get install -y gmsh"))
        }
        other => panic!("expected GmshMissing, got {other:?}"),
    }
}
