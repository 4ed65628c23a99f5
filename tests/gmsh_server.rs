//! The gmsh kept up between meshes (`tearpath::mesh::gmsh::server`) gives the same meshes as one
//! gmsh process per mesh, and reports every failure a one-shot run reports.
//!
//! Reference: one-shot runs of the same `.geo` (`run_gmsh`: byte-identical meshes for the
//! same `.geo`, `docs/gmsh.md`, "Running it"), and the failure contract of
//! `tests/gmsh_failures.rs`: an `Error` line, a crash or a hang is a failure and the partial
//! mesh is set aside.
//!
//! ```text
//!   Mesher (server)                          one-shot runs
//!   two-tip block -> beam -> two-tip block   each .geo alone
//!   (a scene with more fields first: nothing of it may leak into the next)
//!        \_______________ same bytes ______________/
//!
//!   syntax error | Mesh.Algorithm = 8 (segfaults in 4.8.4) | 2 M triangles, 0.3 s limit
//!     -> GmshFailed (what gmsh said | killed by a signal | timed out), then a good mesh
//!        still comes out of the same Mesher (a fresh gmsh)
//! ```

use crate::support;

use std::path::{Path, PathBuf};

use support::cases;
use support::gmsh::failed_message;
use tearpath::case::{Case, CrackEnd};
use tearpath::mesh::gmsh::{run_gmsh_with, write_geo_file, Mesher};
use tearpath::Error;

/// The gelatin block with a centred crack of two tips (two tip fields in the .geo).
fn two_tip_block() -> Case {
    let mut c = cases::load("gelatin_tension");
    let k = &mut c.geometry.cracks[0];
    k.points = vec![[0.003, 0.01], [0.004, 0.0101], [0.005, 0.01]];
    k.start = CrackEnd::Tip;
    k.end = CrackEnd::Tip;
    k.cohesive = vec![false, false];
    c
}

fn write(case: &Case, dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let geo = dir.join("mesh.geo");
    write_geo_file(case, &case.geometry, &geo, "mesh.msh").unwrap();
    geo
}

fn gmsh() -> PathBuf {
    tearpath::mesh::gmsh::find_gmsh().expect("gmsh installed")
}

#[test]
fn server_meshes_are_byte_identical_to_one_shot_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = [
        ("a", two_tip_block()),
        ("b", cases::load("beam_mixed_mode")),
        ("c", two_tip_block()),
    ];
    let mut mesher = Mesher::new();
    for (name, c) in &scenes {
        let geo = write(c, &dir.path().join(name));
        let log = mesher.mesh(&geo, 60.0).unwrap_or_else(|e| panic!("{e}"));
        assert!(log.version.starts_with("4.8."), "{}", log.version);
        // gmsh's Info lines of this mesh only, and no marker line
        assert!(log.stdout.contains("Done meshing 2D"), "{}", log.stdout);
        assert_eq!(log.stdout.matches("Done meshing 2D").count(), 1);
        assert!(!log.stdout.contains("tearpath-done"), "{}", log.stdout);
        assert!(!log.stderr.contains("tearpath-done"), "{}", log.stderr);
        let served = std::fs::read(dir.path().join(name).join("mesh.msh")).unwrap();
        run_gmsh_with(&gmsh(), &geo, 60.0).unwrap();
        let alone = std::fs::read(dir.path().join(name).join("mesh.msh")).unwrap();
        assert!(
            served == alone,
            "scene {name}: the server's mesh differs from a one-shot run's"
        );
    }
    // the first and the last scene are the same .geo
    let a = std::fs::read(dir.path().join("a/mesh.msh")).unwrap();
    let c = std::fs::read(dir.path().join("c/mesh.msh")).unwrap();
    assert!(a == c, "the same scene meshed twice by one server differs");
}

#[test]
fn server_failures_are_reported_and_the_next_mesh_gets_a_fresh_gmsh() {
    let dir = tempfile::tempdir().unwrap();
    let good = write(&cases::load("gelatin_tension"), &dir.path().join("good"));
    let mut mesher = Mesher::new();
    mesher.mesh(&good, 60.0).unwrap();

    // a syntax error: gmsh's own line is quoted, the empty mesh it writes is set aside
    let bad = dir.path().join("syntax");
    std::fs::create_dir_all(&bad).unwrap();
    let g = bad.join("mesh.geo");
    std::fs::write(&g, "Point(1) = {0, 0, 0;\nMesh 2;\nSave \"mesh.msh\";\n").unwrap();
    let m = failed_message(mesher.mesh(&g, 30.0));
    assert!(m.contains("line 1: syntax error"), "{m}");
    assert!(!bad.join("mesh.msh").exists(), "{m}");
    mesher.mesh(&good, 60.0).unwrap();

    // a crash: Frontal-Delaunay for quads segfaults in 4.8.4 (notes)
    let crash = dir.path().join("crash");
    std::fs::create_dir_all(&crash).unwrap();
    let g = crash.join("mesh.geo");
    std::fs::write(
        &g,
        "Mesh.Algorithm = 8;\nPoint(1) = {0,0,0,0.1}; Point(2) = {1,0,0,0.1};\n\
         Point(3) = {1,1,0,0.1}; Point(4) = {0,1,0,0.1};\n\
         Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n\
         Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\nMesh 2;\nSave \"mesh.msh\";\n",
    )
    .unwrap();
    let m = failed_message(mesher.mesh(&g, 30.0));
    assert!(
        m.contains("killed by a signal") || m.contains("exited while meshing"),
        "{m}"
    );
    mesher.mesh(&good, 60.0).unwrap();

    // a hang: two million triangles cannot be meshed in 0.3 s
    let slow = dir.path().join("slow");
    std::fs::create_dir_all(&slow).unwrap();
    let g = slow.join("mesh.geo");
    std::fs::write(
        &g,
        "Point(1) = {0,0,0,0.001}; Point(2) = {1,0,0,0.001};\n\
         Point(3) = {1,1,0,0.001}; Point(4) = {0,1,0,0.001};\n\
         Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n\
         Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\nMesh 2;\nSave \"mesh.msh\";\n",
    )
    .unwrap();
    let m = failed_message(mesher.mesh(&g, 0.3));
    assert!(m.contains("timed out after 0.3 s"), "{m}");
    assert!(!slow.join("mesh.msh").exists());
    let log = mesher.mesh(&good, 60.0).unwrap();
    assert!(log.stdout.contains("Done meshing 2D"));
}

#[test]
fn server_start_without_gmsh_says_how_to_install_it() {
    let dir = tempfile::tempdir().unwrap();
    let r = tearpath::mesh::gmsh::server::GmshServer::start(
        &dir.path().join("no-gmsh"),
        "4.8.4".into(),
    );
    match r {
        Err(e @ Error::GmshMissing(_)) => {
            assert!(
                e.to_string().contains("sudo apt-get install -y gmsh"),
                "{e}"
            )
        }
        Err(other) => panic!("expected GmshMissing, got {other:?}"),
        Ok(_) => panic!("a server started without a binary"),
    }
}
