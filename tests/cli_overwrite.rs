//! No command overwrites a file it did not create in this invocation unless `--force` is
//! given, and none ever writes over its own input (issue 12, item 4: `tearpath plot --out`
//! once overwrote its own case file with SVG; `tearpath mesh --out` replaced `iter_000` of a
//! finished run).
//!
//! ```text
//!   DIR/  (holds a file)   run --out DIR     -> refused, exit 2, DIR untouched
//!                          sweep --out DIR   -> refused, exit 2, DIR untouched
//!   DIR/iter_000/mesh.msh  mesh --out DIR    -> refused; with --force replaced
//!   case.json              plot case.json P --out case.json (--force or not) -> refused
//!   fig.svg (exists)       plot ... --out fig.svg -> refused; with --force replaced
//! ```

use std::path::Path;

use crate::support;

use support::cli::{command, exit_and_stderr};

fn tearpath(args: &[&str]) -> (i32, String) {
    exit_and_stderr(command().args(args))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A copy of the gelatin case's reference path (a path file `plot` reads).
fn path_file(dir: &Path) -> std::path::PathBuf {
    let p = dir.join("path.json");
    std::fs::copy(
        support::cases::case_dir("gelatin_tension").join("reference_path.json"),
        &p,
    )
    .unwrap();
    p
}

#[test]
fn run_and_sweep_refuse_a_directory_that_holds_anything() {
    let t = tempfile::tempdir().unwrap();
    let case = support::cases::case_path("gelatin_tension");
    let out = t.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    for cmd in [
        vec!["run", s(&case), "--out", s(&out)],
        vec!["sweep", s(&case), "--out", s(&out)],
    ] {
        let (code, err) = tearpath(&cmd);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(err.contains("not empty"), "{cmd:?}: {err}");
        let names: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
        assert_eq!(names.len(), 1, "{cmd:?} wrote into the directory");
        assert_eq!(
            std::fs::read_to_string(out.join("notes.txt")).unwrap(),
            "mine"
        );
    }
}

#[test]
fn mesh_refuses_an_existing_iteration_unless_forced() {
    let t = tempfile::tempdir().unwrap();
    let case = support::cases::case_path("gelatin_tension");
    let iter0 = t.path().join("iter_000");
    std::fs::create_dir(&iter0).unwrap();
    std::fs::write(iter0.join("mesh.msh"), "a finished run's mesh").unwrap();
    let (code, err) = tearpath(&["mesh", s(&case), "--out", s(t.path())]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--force") && err.contains("iter_000"), "{err}");
    assert_eq!(
        std::fs::read_to_string(iter0.join("mesh.msh")).unwrap(),
        "a finished run's mesh"
    );
    let (code, err) = tearpath(&["mesh", s(&case), "--out", s(t.path()), "--force"]);
    assert_eq!(code, 0, "{err}");
    let msh = std::fs::read_to_string(iter0.join("mesh.msh")).unwrap();
    assert!(msh.starts_with("$MeshFormat"), "replaced by a real mesh");
}

#[test]
fn plot_never_writes_over_its_inputs_and_replaces_a_figure_only_with_force() {
    let t = tempfile::tempdir().unwrap();
    let case = t.path().join("case.json");
    std::fs::copy(support::cases::case_path("gelatin_tension"), &case).unwrap();
    let before = std::fs::read(&case).unwrap();
    let path = path_file(t.path());
    for target in [&case, &path] {
        for force in [false, true] {
            let mut args = vec!["plot", s(&case), s(&path), "--out", s(target)];
            if force {
                args.push("--force");
            }
            let (code, err) = tearpath(&args);
            assert_eq!(code, 2, "{args:?}: {err}");
            assert!(err.contains("never writes over its own input"), "{err}");
        }
    }
    assert_eq!(std::fs::read(&case).unwrap(), before, "case file untouched");
    let fig = t.path().join("fig.svg");
    std::fs::write(&fig, "mine").unwrap();
    let (code, err) = tearpath(&["plot", s(&case), s(&path), "--out", s(&fig)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&fig).unwrap(), "mine");
    let (code, err) = tearpath(&["plot", s(&case), s(&path), "--out", s(&fig), "--force"]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&fig).unwrap().contains("<svg"));
}
