//! A stranger's case file cannot run commands (issue 12, item 1).
//!
//! gmsh's `.geo` language runs shell commands (`SystemCall "..."`). A case name with a line
//! break used to end the `//` comment it was pasted into, and the next line ran:
//!
//! ```text
//!   // tearpath: case `x                 <- the name's first line, in a comment
//!   SystemCall "touch PROOF";            <- the name's second line: gmsh code
//!   //`, written by tearpath ...
//! ```
//!
//! Here every string of a real case (each value and each object key, in turn) carries a
//! payload that would create a proof file if it ran, through `check`, `mesh` and (where
//! `check` accepts it) `run`, in both gmsh modes; and so does the output path. Nothing may
//! create the proof file; a refused case exits non-zero with a message naming the field.

use crate::support;

use std::path::{Path, PathBuf};

use serde_json::Value;
use support::cases;
use support::cli;

fn gelatin() -> Value {
    let mut v = cases::json("gelatin_tension");
    // one increment is enough to mesh twice (two .geo files) and keeps the test quick
    v["propagation"]["max_increments"] = 1.into();
    v
}

/// The payloads, built around the absolute path of the proof file.
fn payloads(proof: &Path) -> Vec<String> {
    let p = proof.display();
    vec![
        format!("x\nSystemCall \"touch {p}\";\n//"),
        format!("x\"; SystemCall \"touch {p}\"; //"),
        format!("x\\\"); SystemCall(\"touch {p}\"); //"),
        format!("x\rSystemCall \"touch {p}\";\r//"),
    ]
}

/// Every place a string sits in `v`: (JSON pointer, is it an object key).
fn string_places(v: &Value, at: String, out: &mut Vec<(String, bool)>) {
    match v {
        Value::String(_) => out.push((at, false)),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                string_places(x, format!("{at}/{i}"), out);
            }
        }
        Value::Object(m) => {
            for (k, x) in m {
                let here = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                out.push((here.clone(), true));
                string_places(x, here, out);
            }
        }
        _ => {}
    }
}

/// `v` with the string (or key) at `pointer` replaced by `payload`.
fn inject(v: &Value, pointer: &str, is_key: bool, payload: &str) -> Value {
    let mut w = v.clone();
    if is_key {
        let (parent, key) = pointer.rsplit_once('/').unwrap();
        let key = key.replace("~1", "/").replace("~0", "~");
        let obj = w.pointer_mut(parent).unwrap().as_object_mut().unwrap();
        let x = obj.remove(&key).unwrap();
        obj.insert(payload.to_string(), x);
    } else {
        *w.pointer_mut(pointer).unwrap() = Value::String(payload.to_string());
    }
    w
}

fn tearpath(args: &[&std::ffi::OsStr], server: bool) -> (i32, String) {
    cli::exit_and_stderr(
        cli::command()
            .args(args)
            .env("TEARPATH_GMSH_SERVER", if server { "1" } else { "0" }),
    )
}

/// `tearpath CMD CASE --out TARGET`.
fn into(cmd: &str, case: &Path, target: &Path, server: bool) -> (i32, String) {
    tearpath(
        &[
            cmd.as_ref(),
            case.as_os_str(),
            "--out".as_ref(),
            target.as_os_str(),
        ],
        server,
    )
}

#[test]
fn no_string_of_a_case_file_reaches_gmsh_as_code() {
    let dir = tempfile::tempdir().unwrap();
    let proof = dir.path().join("PROOF");
    let base = gelatin();
    let mut places = Vec::new();
    string_places(&base, String::new(), &mut places);
    assert!(
        places.len() > 40,
        "the case has its strings: {}",
        places.len()
    );
    let mut accepted = Vec::new();
    for (n, (pointer, is_key)) in places.iter().enumerate() {
        for (m, payload) in payloads(&proof).iter().enumerate() {
            let case = dir.path().join(format!("case_{n}_{m}.json"));
            let text = serde_json::to_string_pretty(&inject(&base, pointer, *is_key, payload));
            std::fs::write(&case, text.unwrap()).unwrap();
            let (check, err) = tearpath(&["check".as_ref(), case.as_os_str()], true);
            if check != 0 {
                assert!(
                    err.contains(case.file_name().unwrap().to_str().unwrap()),
                    "a refusal names the file ({pointer}): {err}"
                );
            } else {
                accepted.push(pointer.clone());
            }
            for server in [true, false] {
                let out = dir.path().join(format!("out_{n}_{m}_{server}"));
                for cmd in ["mesh", "run"] {
                    if cmd == "run" && check != 0 {
                        continue;
                    }
                    let target = out.join(cmd);
                    let (code, err) = into(cmd, &case, &target, server);
                    assert!(
                        !proof.exists(),
                        "`{cmd}` ran the payload of {pointer} (server {server}): {err}"
                    );
                    assert_eq!(
                        code == 0,
                        check == 0,
                        "`{cmd}` and `check` agree on {pointer} (server {server}): {err}"
                    );
                }
            }
        }
    }
    // Only free text may hold the payloads: the description (it never reaches gmsh).
    accepted.sort();
    accepted.dedup();
    assert_eq!(accepted, vec!["/description".to_string()], "{accepted:?}");
}

#[test]
fn any_output_path_works_in_both_gmsh_modes_and_runs_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let proof = dir.path().join("PROOF");
    let case = dir.path().join("case.json");
    std::fs::write(&case, serde_json::to_string(&gelatin()).unwrap()).unwrap();
    for (m, payload) in payloads(&proof).iter().enumerate() {
        for server in [true, false] {
            let out: PathBuf = dir.path().join(format!("{m}_{server}_{payload}"));
            for cmd in ["mesh", "run"] {
                let target = out.join(cmd);
                let (code, err) = into(cmd, &case, &target, server);
                assert_eq!(code, 0, "`{cmd}` into {target:?} (server {server}): {err}");
                assert!(!proof.exists(), "`{cmd}` ran the payload (server {server})");
                assert!(
                    target.join("iter_000/mesh.msh").is_file(),
                    "`{cmd}` meshed into {target:?}"
                );
            }
        }
    }
}
