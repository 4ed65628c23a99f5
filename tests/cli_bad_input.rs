//! Bad input through the CLI (issue 2): every mistake a user can make in a case file, and a
//! machine without gmsh, gives a non-zero exit and a message that names the problem.
//!
//! ```text
//!   case.json ──► tearpath check / mesh ──► exit code != 0, stderr names file + field
//! ```

use crate::support;

use std::path::{Path, PathBuf};

use support::cli;

const GOOD: &str = r#"{
  "name": "block",
  "geometry": {
    "outer": [[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]],
    "cracks": [{"points": [[0, 0.005], [0.002, 0.005]], "start": "mouth", "end": "tip"}]
  },
  "boundaries": {"bottom": {"edge": 0}, "top": {"edge": 2}},
  "thickness": 0.001,
  "material": {"model": "linear_elastic", "young_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000},
  "cohesive": {"strength": 1e4, "fracture_energy": 1},
  "loads": [
    {"type": "fixed", "boundary": "bottom", "components": ["x", "y"]},
    {"type": "displacement", "boundary": "top", "component": "y", "velocity": 0.01, "ramp_time": 0.01}
  ],
  "mesh": {"size_tip": 0.0002, "size_crack": 0.0005, "size_far": 0.002},
  "solver": {"end_time": 0.1}
}"#;

fn write_case(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("case.json");
    std::fs::write(&p, text).unwrap();
    p
}

/// Run the binary; return (exit code, stderr).
fn tearpath(args: &[&str], path_env: Option<&str>) -> (i32, String) {
    let mut cmd = cli::command();
    cmd.args(args);
    if let Some(p) = path_env {
        cmd.env("PATH", p).env_remove("TEARPATH_GMSH");
    }
    cli::exit_and_stderr(&mut cmd)
}

fn check_fails(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), text);
    let (code, err) = tearpath(&["check", case.to_str().unwrap()], None);
    assert_ne!(code, 0, "expected failure, stderr: {err}");
    assert!(
        err.contains("case.json"),
        "message must name the file: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "message must mention `{n}`: {err}");
    }
}

#[test]
fn good_case_passes_check() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), GOOD);
    let (code, err) = tearpath(&["check", case.to_str().unwrap()], None);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn malformed_json_names_line_and_column() {
    check_fails(
        &GOOD.replace("\"thickness\": 0.001,", "\"thickness\": 0.001"),
        &["line", "column"],
    );
}

#[test]
fn unknown_field_is_named() {
    check_fails(
        &GOOD.replace("\"thickness\"", "\"thicknes\": 1, \"thickness\""),
        &["unknown field", "thicknes"],
    );
}

#[test]
fn missing_field_is_named() {
    check_fails(
        &GOOD.replace("\"thickness\": 0.001,", ""),
        &["missing field", "thickness"],
    );
}

#[test]
fn crack_outside_the_body_is_rejected() {
    check_fails(
        &GOOD.replace(
            "[[0, 0.005], [0.002, 0.005]]",
            "[[0, 0.005], [0.02, 0.005]]",
        ),
        &["crack 0"],
    );
}

#[test]
fn self_crossing_crack_is_rejected() {
    let crossing = "[[0, 0.005], [0.004, 0.005], [0.004, 0.007], [0.002, 0.007], [0.002, 0.004]]";
    check_fails(
        &GOOD.replace("[[0, 0.005], [0.002, 0.005]]", crossing),
        &["crack 0", "segment"],
    );
}

#[test]
fn gmsh_missing_from_path_says_how_to_install() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), GOOD);
    let empty = dir.path().join("empty-bin");
    std::fs::create_dir(&empty).unwrap();
    let out = dir.path().join("out");
    let (code, err) = tearpath(
        &[
            "mesh",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        Some(empty.to_str().unwrap()),
    );
    assert_ne!(code, 0, "{err}");
    assert!(
        err.contains("gmsh") && err.contains("apt-get install"),
        "{err}"
    );
    assert!(
        !out.join("iter_000").join("mesh.msh").exists(),
        "no half-written output"
    );
}
