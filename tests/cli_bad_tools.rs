//! Bad input through the CLI for every field of `tools` (issue 14): each mistake gives a
//! non-zero exit, never a panic, and a message naming the case file, the field (with its
//! index: `tools[0].shape.bevel_angle`) and what was expected.
//!
//! ```text
//!   case.json with one tool ──► one field spoiled ──► tearpath check ──► exit 2,
//!                                                      stderr: file, field, expected
//! ```
//!
//! The good case is a bevel needle touching the top of a 10 mm block (README-like
//! numbers, none of them physics: only the validator is exercised).

use crate::support;

use std::path::Path;

use support::cli;

const GOOD: &str = r#"{
  "name": "block",
  "geometry": {
    "outer": [[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]],
    "cracks": [{"points": [[0.005, 0.01], [0.005, 0.009]], "start": "mouth", "end": "tip"}]
  },
  "boundaries": {"bottom": {"edge": 0}},
  "thickness": 0.001,
  "material": {"model": "neo_hookean", "young_modulus": 1e5, "poisson_ratio": 0.45, "density": 1000},
  "cohesive": {"strength": 1e4, "fracture_energy": 1},
  "loads": [{"type": "fixed", "boundary": "bottom", "components": ["x", "y"]}],
  "mesh": {"size_tip": 0.0002, "size_crack": 0.0005, "size_far": 0.002},
  "solver": {"end_time": 0.1},
  "tools": [
    {
      "name": "needle",
      "shape": {"type": "bevel_needle", "tip": [0.005, 0.01], "axis": [0, -1],
                "diameter": 0.0009, "bevel_angle": 30, "bevel_side": "right", "length": 0.004},
      "motion": {"type": "velocity", "velocity": [0, -0.01], "ramp_time": 0.01},
      "friction": 0.2,
      "contact": {"penalty": 1e9}
    }
  ]
}"#;

/// The tool of `GOOD` as written, to splice other tools from.
const TOOL: &str = r#"{
      "name": "needle",
      "shape": {"type": "bevel_needle", "tip": [0.005, 0.01], "axis": [0, -1],
                "diameter": 0.0009, "bevel_angle": 30, "bevel_side": "right", "length": 0.004},
      "motion": {"type": "velocity", "velocity": [0, -0.01], "ramp_time": 0.01},
      "friction": 0.2,
      "contact": {"penalty": 1e9}
    }"#;

const SHAPE: &str = r#"{"type": "bevel_needle", "tip": [0.005, 0.01], "axis": [0, -1],
                "diameter": 0.0009, "bevel_angle": 30, "bevel_side": "right", "length": 0.004}"#;

const MOTION: &str = r#"{"type": "velocity", "velocity": [0, -0.01], "ramp_time": 0.01}"#;

/// `tearpath check` on `text`: (exit code, stderr).
fn check(text: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.json");
    std::fs::write(&p, text).unwrap();
    let mut cmd = cli::command();
    cmd.arg("check").arg(&p);
    cli::exit_and_stderr(&mut cmd)
}

/// `GOOD` with `from` replaced by `to` (which must occur).
fn spoil(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "`{from}` is not in the good case");
    GOOD.replacen(from, to, 1)
}

/// A spoiled case and the words its message must hold (the field first).
struct Bad {
    what: &'static str,
    text: String,
    needles: &'static [&'static str],
}

fn bad(what: &'static str, text: String, needles: &'static [&'static str]) -> Bad {
    Bad {
        what,
        text,
        needles,
    }
}

fn shape(s: &str) -> String {
    spoil(SHAPE, s)
}

fn motion(m: &str) -> String {
    spoil(MOTION, m)
}

fn contact(c: &str) -> String {
    spoil(
        r#""contact": {"penalty": 1e9}"#,
        &format!(r#""contact": {c}"#),
    )
}

/// Every tool field spoiled in every way the validator refuses.
fn bad_cases() -> Vec<Bad> {
    let needle = |k: &str, v: &str| {
        shape(&SHAPE.replacen(
            &format!(
                "\"{k}\": {}",
                match k {
                    "tip" => "[0.005, 0.01]",
                    "axis" => "[0, -1]",
                    "diameter" => "0.0009",
                    "bevel_angle" => "30",
                    "bevel_side" => "\"right\"",
                    _ => "0.004",
                }
            ),
            &format!("\"{k}\": {v}"),
            1,
        ))
    };
    let five = format!("[{}]", [TOOL; 5].join(",\n"));
    let wedge = |body: &str| {
        shape(&format!(
            r#"{{"type": "wedge", "tip": [0.005, 0.01], "axis": [0, -1], {body}}}"#
        ))
    };
    let punch = |body: &str| {
        shape(&format!(
            r#"{{"type": "flat_punch", "center": [0.005, 0.0101], "axis": [0, -1], {body}}}"#
        ))
    };
    let polygon = |pts: &str| shape(&format!(r#"{{"type": "polygon", "points": {pts}}}"#));
    vec![
        // the list
        bad(
            "five tools",
            spoil(&format!("[\n    {TOOL}\n  ]"), &five),
            &["tools", "at most 4"],
        ),
        bad(
            "a static method",
            spoil(
                r#""end_time": 0.1"#,
                r#""end_time": 0.1, "method": "quasi_static""#,
            ),
            &["solver.method", "explicit"],
        ),
        bad(
            "equilibrium directions",
            spoil(
                r#""tools""#,
                r#""propagation": {"direction_state": "equilibrium"}, "tools""#,
            ),
            &["propagation.direction_state", "explicit"],
        ),
        bad(
            "an unknown field",
            spoil(r#""friction": 0.2"#, r#""friction": 0.2, "frition": 1"#),
            &["unknown field", "frition"],
        ),
        bad(
            "a missing shape",
            spoil(&format!("\"shape\": {SHAPE},"), ""),
            &["missing field", "shape"],
        ),
        bad(
            "a missing motion",
            spoil(&format!("\"motion\": {MOTION},"), ""),
            &["missing field", "motion"],
        ),
        // name
        bad(
            "an empty name",
            spoil(r#""name": "needle""#, r#""name": """#),
            &["tools[0].name", "letters"],
        ),
        bad(
            "a name with a space",
            spoil(r#""name": "needle""#, r#""name": "my needle""#),
            &["tools[0].name", "letters, digits"],
        ),
        bad(
            "a name of 33 characters",
            spoil(
                r#""name": "needle""#,
                &format!("\"name\": \"{}\"", "n".repeat(33)),
            ),
            &["tools[0].name", "1 to 32"],
        ),
        bad(
            "two tools of one name",
            spoil(&format!("[\n    {TOOL}\n  ]"), &format!("[{TOOL}, {TOOL}]")),
            &["tools[1].name", "unique"],
        ),
        // shape: the generators
        bad(
            "an unknown shape",
            shape(r#"{"type": "spoon", "tip": [0, 0]}"#),
            &["unknown variant", "spoon", "bevel_needle"],
        ),
        bad(
            "a bevel angle of 0",
            needle("bevel_angle", "0"),
            &["tools[0].shape.bevel_angle", "(0, 90)"],
        ),
        bad(
            "a bevel angle of 90",
            needle("bevel_angle", "90"),
            &["tools[0].shape.bevel_angle", "(0, 90)"],
        ),
        bad(
            "a negative bevel angle",
            needle("bevel_angle", "-15"),
            &["tools[0].shape.bevel_angle", "(0, 90)"],
        ),
        bad(
            "a bevel angle of 120",
            needle("bevel_angle", "120"),
            &["tools[0].shape.bevel_angle", "(0, 90)"],
        ),
        bad(
            "a zero diameter",
            needle("diameter", "0"),
            &["tools[0].shape.diameter", "positive"],
        ),
        bad(
            "a negative length",
            needle("length", "-0.004"),
            &["tools[0].shape.length", "positive"],
        ),
        bad(
            "a needle shorter than its bevel",
            needle("length", "0.001"),
            &["tools[0].shape.length", "longer than the bevel"],
        ),
        bad(
            "a bevel side `up`",
            needle("bevel_side", "\"up\""),
            &["unknown variant", "up", "left", "right"],
        ),
        bad(
            "a zero axis",
            needle("axis", "[0, 0]"),
            &["tools[0].shape.axis", "non-zero"],
        ),
        bad(
            "a tip of three numbers",
            needle("tip", "[0.005, 0.01, 0]"),
            &["tools[0].shape", "2 elements"],
        ),
        bad(
            "a wedge angle of 0",
            wedge(r#""angle": 0, "length": 0.004"#),
            &["tools[0].shape.angle", "(0, 180)"],
        ),
        bad(
            "a wedge angle of 180",
            wedge(r#""angle": 180, "length": 0.004"#),
            &["tools[0].shape.angle", "(0, 180)"],
        ),
        bad(
            "a zero wedge length",
            wedge(r#""angle": 30, "length": 0"#),
            &["tools[0].shape.length", "positive"],
        ),
        bad(
            "a negative blade thickness",
            wedge(r#""angle": 30, "length": 0.004, "thickness": -0.001"#),
            &["tools[0].shape.thickness", "positive"],
        ),
        bad(
            "a blade shorter than its flanks",
            wedge(r#""angle": 10, "length": 0.004, "thickness": 0.001"#),
            &["tools[0].shape.length", "longer than the flanks"],
        ),
        bad(
            "a zero punch width",
            punch(r#""width": 0, "length": 0.002"#),
            &["tools[0].shape.width", "positive"],
        ),
        bad(
            "a negative punch length",
            punch(r#""width": 0.002, "length": -1"#),
            &["tools[0].shape.length", "positive"],
        ),
        bad(
            "a zero cylinder radius",
            shape(r#"{"type": "cylinder", "center": [0.005, 0.012], "radius": 0}"#),
            &["tools[0].shape.radius", "positive"],
        ),
        bad(
            "a cylinder's axis from a path that never moves",
            spoil(
                &format!("\"shape\": {SHAPE},\n      \"motion\": {MOTION}"),
                r#""shape": {"type": "cylinder", "center": [0.005, 0.012], "radius": 0.001},
                   "motion": {"type": "path", "points": [[0, 0, 0], [1, 0, 0]]}"#,
            ),
            &["tools[0].shape.axis", "give `axis`"],
        ),
        // shape: polygons
        bad(
            "a polygon of two points",
            polygon("[[0, 0.011], [0.001, 0.011]]"),
            &["tools[0].shape.points", "3"],
        ),
        bad(
            "a polygon with a repeated point",
            polygon("[[0, 0.011], [0.001, 0.011], [0.001, 0.011], [0, 0.012]]"),
            &["tools[0].shape.points", "coincide"],
        ),
        bad(
            "a self-crossing polygon",
            polygon("[[0, 0.011], [0.001, 0.012], [0.001, 0.011], [0, 0.012]]"),
            &["tools[0].shape.points", "cross"],
        ),
        bad(
            "a degenerate (flat) polygon",
            polygon("[[0, 0.011], [0.001, 0.011], [0.002, 0.011]]"),
            &["tools[0].shape.points", "area"],
        ),
        bad(
            "a tool starting inside the body",
            needle("tip", "[0.005, 0.009]"),
            &["tools[0].shape", "inside the body", "start_tolerance"],
        ),
        // motion
        bad(
            "a zero velocity",
            motion(r#"{"type": "velocity", "velocity": [0, 0], "ramp_time": 0.01}"#),
            &["tools[0].motion.velocity", "non-zero"],
        ),
        bad(
            "a zero ramp time",
            motion(r#"{"type": "velocity", "velocity": [0, -0.01], "ramp_time": 0}"#),
            &["tools[0].motion.ramp_time", "positive"],
        ),
        bad(
            "a missing ramp time",
            motion(r#"{"type": "velocity", "velocity": [0, -0.01]}"#),
            &["missing field", "ramp_time"],
        ),
        bad(
            "an unknown motion",
            motion(r#"{"type": "spin", "rate": 1}"#),
            &["unknown variant", "spin", "velocity", "path"],
        ),
        bad(
            "a path of one point",
            motion(r#"{"type": "path", "points": [[0, 0, 0]]}"#),
            &["tools[0].motion.points", "at least 2"],
        ),
        bad(
            "a path not starting at rest",
            motion(r#"{"type": "path", "points": [[0, 0, -0.001], [1, 0, -0.002]]}"#),
            &["tools[0].motion.points[0]", "[0, 0, 0]"],
        ),
        bad(
            "a path with times going back",
            motion(r#"{"type": "path", "points": [[0, 0, 0], [1, 0, -0.001], [0.5, 0, -0.002]]}"#),
            &["tools[0].motion.points[2]", "strictly increasing"],
        ),
        bad(
            "a path point of two numbers",
            motion(r#"{"type": "path", "points": [[0, 0, 0], [1, 0]]}"#),
            &["tools[0].motion", "length 3"],
        ),
        // friction
        bad(
            "a negative friction",
            spoil(r#""friction": 0.2"#, r#""friction": -0.1"#),
            &["tools[0].friction", ">= 0"],
        ),
        bad(
            "a friction as text",
            spoil(r#""friction": 0.2"#, r#""friction": "high""#),
            &["tools[0].friction", "expected f64"],
        ),
        // contact
        bad(
            "a zero penalty",
            contact(r#"{"penalty": 0}"#),
            &["tools[0].contact.penalty", "positive"],
        ),
        bad(
            "a negative tangential penalty",
            contact(r#"{"tangential_penalty": -1}"#),
            &["tools[0].contact.tangential_penalty", "positive"],
        ),
        bad(
            "a negative start tolerance",
            contact(r#"{"start_tolerance": -1e-6}"#),
            &["tools[0].contact.start_tolerance", ">= 0"],
        ),
        bad(
            "a zero contact mesh size",
            contact(r#"{"mesh_size": 0}"#),
            &["tools[0].contact.mesh_size", "positive"],
        ),
        bad(
            "a negative contact mesh radius",
            contact(r#"{"mesh_radius": -0.001}"#),
            &["tools[0].contact.mesh_radius", "positive"],
        ),
        bad(
            "a zero lookahead",
            contact(r#"{"lookahead": 0}"#),
            &["tools[0].contact.lookahead", "positive"],
        ),
        bad(
            "an unknown contact field",
            contact(r#"{"penality": 1e9}"#),
            &["unknown field", "penality"],
        ),
    ]
}

#[test]
fn the_good_tool_case_passes_check() {
    let (code, err) = check(GOOD);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn every_bad_tool_field_is_refused_with_file_field_and_expectation() {
    let mut failures = Vec::new();
    for b in bad_cases() {
        let (code, err) = check(&b.text);
        let missing: Vec<&&str> = b.needles.iter().filter(|n| !err.contains(**n)).collect();
        let panicked = err.contains("panicked") || code == 101 || code < 0;
        if code == 0 || panicked || !err.contains("case.json") || !missing.is_empty() {
            failures.push(format!(
                "{}: exit {code}, missing {missing:?} in: {}",
                b.what,
                err.trim()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_tool_file_is_named_in_messages_about_it() {
    // the path of the file, not only its name: run from another folder
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.json");
    std::fs::write(&p, spoil(r#""bevel_angle": 30"#, r#""bevel_angle": 95"#)).unwrap();
    let mut cmd = cli::command();
    cmd.arg("check").arg(&p).current_dir(Path::new("/"));
    let (code, err) = cli::exit_and_stderr(&mut cmd);
    assert_ne!(code, 0);
    assert!(err.contains(p.to_str().unwrap()), "{err}");
}
