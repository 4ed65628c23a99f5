//! Fuzz-style tests of the two readers of outside files (issue 12, "tests it must have"):
//! the case parser and validator, and the MSH reader. Whatever the input, never a panic,
//! and a refusal always says where: the case's error names a field (or serde's line and
//! column), the MSH reader's a line.
//!
//! ```text
//!   real case JSON ──► every leaf (and every object) replaced, one at a time, by each of
//!                      ~25 hostile values (NaN-like strings, 1e308, -0, huge arrays, nesting)
//!                  ──► plus 2,000 random multi-field mutations (seeded, reproducible)
//!   real .msh text ──► 3,000 random line deletions, duplications, token edits, truncations
//! ```
//!
//! A deterministic generator (xorshift64*, fixed seeds) instead of a fuzzing crate: the
//! suite stays reproducible and needs no extra dependency; a failure prints the seed and
//! the input.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use serde_json::{json, Value};
use tearpath::case::Case;
use tearpath::Error;

use crate::support;

/// xorshift64* (Vigna 2016): a small, fast, seeded generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Values a hostile or careless case file may hold anywhere.
fn hostile_values() -> Vec<Value> {
    vec![
        Value::Null,
        json!(true),
        json!(0),
        json!(-1),
        json!(-0.0),
        json!(1e308),
        json!(-1e308),
        json!(5e-324),
        json!(u64::MAX),
        json!(i64::MIN),
        json!(""),
        json!("NaN"),
        json!("inf"),
        json!("x\n\"SystemCall \"id\";"),
        json!("\u{0}"),
        json!([]),
        json!([[]]),
        json!([1e308, 1e308]),
        json!([[0, 0], [0, 0], [0, 0]]),
        json!({}),
        json!({"type": "fixed"}),
        json!([[[[[[[[[[1]]]]]]]]]]),
        json!(vec![0.5; 10_000]),
        json!((0..2000)
            .map(|i| json!([i as f64, (i * i) as f64]))
            .collect::<Vec<_>>()),
    ]
}

/// Every path (object keys and array indices) to a value in `v`.
fn paths(v: &Value, here: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                here.push(k.clone());
                paths(x, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate().take(8) {
                here.push(i.to_string());
                paths(x, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

fn get_mut<'a>(v: &'a mut Value, path: &[String]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match v {
        Value::Object(m) => m.get_mut(k).unwrap(),
        Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
        _ => unreachable!(),
    })
}

/// Parse `text` as a case: no panic; an error names a field or a line. Returns whether it
/// was accepted.
fn check_case_text(text: &str, what: &str) -> bool {
    let r = catch_unwind(AssertUnwindSafe(|| {
        Case::from_json(text, Path::new("fuzz.json"))
    }));
    match r {
        Err(_) => panic!("the case reader panicked on {what}: {text:.600}"),
        Ok(Ok(case)) => {
            // the geometry checks `check` and `run` apply next
            let g = catch_unwind(AssertUnwindSafe(|| {
                tearpath::geometry::validate(&case, &case.geometry)
            }));
            match g {
                Err(_) => panic!("the geometry checks panicked on {what}: {text:.600}"),
                Ok(r) => r.is_ok(),
            }
        }
        Ok(Err(e)) => {
            let m = e.to_string();
            let located = match &e {
                Error::CaseSyntax { .. } => m.contains("line") || m.contains("field"),
                Error::CaseValue { .. } => m.contains("field `"),
                Error::Geometry(_) | Error::ScriptText { .. } => m.contains("fuzz.json"),
                _ => false,
            };
            assert!(located, "{what}: the error names no field or line: {m}");
            assert!(
                m.starts_with("fuzz.json"),
                "{what}: the file is not named: {m}"
            );
            false
        }
    }
}

#[test]
fn every_field_of_both_cases_replaced_by_hostile_values_is_refused_with_its_name() {
    for name in ["gelatin_tension", "beam_mixed_mode"] {
        let base = support::cases::json(name);
        let mut all = Vec::new();
        paths(&base, &mut Vec::new(), &mut all);
        let (mut accepted, mut refused) = (0, 0);
        for p in all.iter().filter(|p| !p.is_empty()) {
            for h in hostile_values() {
                let mut v = base.clone();
                let slot = get_mut(&mut v, p);
                // a value of another JSON type than the case's (a string for a number, an
                // array for a string, ...) must be refused; null may mean "the default"
                let retyped = !h.is_null()
                    && std::mem::discriminant(slot) != std::mem::discriminant(&h)
                    && !(slot.is_number() && h.is_number())
                    // serde's derive reads a struct from an array of its fields in order
                    // (`"cohesive": [strength, fracture_energy]`); the values are then
                    // validated as usual
                    && !(slot.is_object() && h.is_array());
                *slot = h.clone();
                let what = format!("{name}: {} = {h:.80}", p.join("."));
                let accepted_it = check_case_text(&v.to_string(), &what);
                assert!(
                    !(retyped && accepted_it),
                    "{what}: a value of the wrong type was accepted"
                );
                if accepted_it {
                    if std::env::var_os("FUZZ_SHOW").is_some() {
                        eprintln!("accepted: {what}");
                    }
                    accepted += 1;
                } else {
                    refused += 1;
                }
            }
        }
        eprintln!("{name}: {accepted} accepted, {refused} refused");
        assert!(refused > accepted, "{name}: most hostile input accepted");
    }
}

#[test]
fn random_mutations_of_the_cases_never_panic() {
    let hostile = hostile_values();
    for (seed, name) in [
        (0x9e37_79b9_7f4a_7c15u64, "gelatin_tension"),
        (0xd1b5_4a32_d192_ed03, "beam_mixed_mode"),
    ] {
        let base = support::cases::json(name);
        let mut all = Vec::new();
        paths(&base, &mut Vec::new(), &mut all);
        let mut rng = Rng(seed);
        for round in 0..1000 {
            let mut v = base.clone();
            for _ in 0..1 + rng.below(4) {
                let p = &all[1 + rng.below(all.len() - 1)];
                // the path may be gone after an earlier edit of this round
                let ok = p.iter().try_fold(&mut v, |v, k| match v {
                    Value::Object(m) => m.get_mut(k).ok_or(()),
                    Value::Array(a) => k.parse::<usize>().ok().and_then(|i| a.get_mut(i)).ok_or(()),
                    _ => Err(()),
                });
                if let Ok(slot) = ok {
                    *slot = match rng.below(3) {
                        0 => hostile[rng.below(hostile.len())].clone(),
                        1 => json!(
                            (rng.next() as f64 / u64::MAX as f64 - 0.5)
                                * 10f64.powi(rng.below(40) as i32 - 20)
                        ),
                        _ => Value::String(format!("{}", rng.next())),
                    };
                }
            }
            let mut text = v.to_string();
            if rng.below(10) == 0 {
                text.truncate(rng.below(text.len()));
            }
            check_case_text(&text, &format!("{name} seed {seed:#x} round {round}"));
        }
    }
}

/// A real mesh of the gelatin case, as gmsh writes it.
fn gelatin_msh(dir: &Path) -> String {
    let case = support::cases::load("gelatin_tension");
    let m = tearpath::mesh::iteration::mesh_iteration(&case, &case.geometry, dir)
        .expect("gmsh meshes the gelatin");
    std::fs::read_to_string(m.dir.join("mesh_unsplit.msh")).unwrap()
}

#[test]
fn random_damage_to_a_real_msh_is_refused_with_its_line_never_a_panic() {
    let t = tempfile::tempdir().unwrap();
    let text = gelatin_msh(t.path());
    let lines: Vec<&str> = text.lines().collect();
    let path = Path::new("fuzz.msh");
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let tokens = [
        "",
        "-1",
        "0",
        "1e308",
        "nan",
        "18446744073709551616",
        "$EndNodes",
        "$Elements",
        "x",
        "4.1 0 8",
    ];
    let mut refused = 0;
    for round in 0..3000 {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        for _ in 0..1 + rng.below(3) {
            let i = rng.below(l.len());
            match rng.below(5) {
                0 => {
                    l.remove(i);
                }
                1 => {
                    let d = l[i].clone();
                    l.insert(i, d);
                }
                2 => {
                    let mut words: Vec<String> = l[i].split(' ').map(String::from).collect();
                    let w = rng.below(words.len());
                    words[w] = tokens[rng.below(tokens.len())].to_string();
                    l[i] = words.join(" ");
                }
                3 => l.truncate(i.max(1)),
                _ => l[i] = tokens[rng.below(tokens.len())].to_string(),
            }
        }
        let damaged = l.join("\n");
        let r = catch_unwind(AssertUnwindSafe(|| {
            tearpath::mesh::msh::parse_msh(&damaged, path)
        }));
        match r {
            Err(_) => panic!("the MSH reader panicked, round {round}: {damaged:.2000}"),
            Ok(Ok(_)) => {}
            Ok(Err(e)) => {
                refused += 1;
                let located = matches!(&e, Error::Msh { line, .. } if *line >= 1);
                assert!(located, "round {round}: no line named: {e}");
                assert!(e.to_string().starts_with("fuzz.msh:"), "round {round}: {e}");
            }
        }
    }
    eprintln!("{refused} of 3000 damaged meshes refused");
    assert!(
        refused > 1500,
        "only {refused} of 3000 damaged meshes refused"
    );
}
