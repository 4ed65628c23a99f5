//! What a report reads from a run folder, each file on its own and none required: a run
//! that failed at its first mesh has a `summary.json` and little else, and a file written
//! by a newer or older tearpath may carry fields this one does not know. Every reader here
//! keeps what it can read and notes what it could not ([`RunFiles::problems`]).
//!
//! ```text
//!  DIR/summary.json ─► summary (typed RunSummary, and the raw JSON for fields added later)
//!  DIR/path.json    ─► path (typed PathFile) + increments as raw JSON (K_I, T, ... if recorded)
//!  DIR/history.csv  ─► history: column name -> values, any columns
//!  DIR/case.json    ─► case (typed, for the drawing) + raw JSON (the settings table);
//!                      else the case inside DIR/checkpoint.json
//!  DIR/iter_kkk/    ─► iterations: mesh.json (raw), which files exist
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::case::Case;
use crate::propagate::{PathFile, RunSummary};

/// The columns of `history.csv`: header name -> one value per row (NaN where a cell does not
/// parse).
#[derive(Debug, Clone, Default)]
pub struct History {
    pub columns: Vec<String>,
    pub values: Vec<Vec<f64>>,
}

impl History {
    /// The values of column `name`, if the file has it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.values[i].as_slice())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    /// Parse the CSV text: a header line, then rows of numbers.
    pub fn parse(text: &str) -> History {
        let mut lines = text.lines();
        let columns: Vec<String> = match lines.next() {
            Some(h) => h.split(',').map(|c| c.trim().to_string()).collect(),
            None => return History::default(),
        };
        let mut values = vec![Vec::new(); columns.len()];
        for line in lines.filter(|l| !l.trim().is_empty()) {
            let cells: Vec<&str> = line.split(',').collect();
            for (i, col) in values.iter_mut().enumerate() {
                col.push(
                    cells
                        .get(i)
                        .and_then(|c| c.trim().parse::<f64>().ok())
                        .unwrap_or(f64::NAN),
                );
            }
        }
        History { columns, values }
    }
}

/// One `iter_kkk/` folder.
#[derive(Debug, Clone)]
pub struct Iteration {
    pub index: usize,
    /// The folder's name relative to the run folder (`iter_003`).
    pub name: String,
    /// `mesh.json`, as written.
    pub stats: Option<Value>,
    /// The files of the folder that exist, by name.
    pub files: Vec<String>,
}

impl Iteration {
    /// A number of `mesh.json`, by key.
    pub fn stat(&self, key: &str) -> Option<f64> {
        self.stats.as_ref()?.get(key)?.as_f64()
    }

    /// Does the folder hold `file`?
    pub fn has(&self, file: &str) -> bool {
        self.files.iter().any(|f| f == file)
    }
}

/// Everything a run report reads.
#[derive(Debug, Clone, Default)]
pub struct RunFiles {
    pub dir: PathBuf,
    pub summary: Option<RunSummary>,
    /// `summary.json` as written (fields this version does not type are still shown).
    pub summary_raw: Option<Value>,
    pub path: Option<PathFile>,
    /// `path.json`'s `increments`, as written (optional fields such as K_I, K_II, T).
    pub increments_raw: Vec<Value>,
    pub history: History,
    pub case: Option<Case>,
    /// The case as written in `case.json` (or the checkpoint).
    pub case_raw: Option<Value>,
    pub iterations: Vec<Iteration>,
    /// The run folder's top-level files that exist, by name.
    pub files: Vec<String>,
    /// Files that exist but could not be read, with why.
    pub problems: Vec<String>,
}

fn read_value(p: &Path, problems: &mut Vec<String>) -> Option<Value> {
    let text = std::fs::read_to_string(p).ok()?;
    match serde_json::from_str(&text) {
        Ok(v) => Some(v),
        Err(e) => {
            problems.push(format!("{}: not JSON ({e})", file_name(p)));
            None
        }
    }
}

/// `v` as `T`, or the reason into `problems`.
fn typed<T: serde::de::DeserializeOwned>(
    v: &Value,
    what: &str,
    problems: &mut Vec<String>,
) -> Option<T> {
    match serde_json::from_value(v.clone()) {
        Ok(t) => Some(t),
        Err(e) => {
            problems.push(format!("{what}: {e}"));
            None
        }
    }
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The names of the files (not folders) in `dir`, sorted.
fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The `iter_kkk` folders of `dir`, in order.
fn iterations(dir: &Path) -> Vec<Iteration> {
    let mut v: Vec<Iteration> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_type().map(|t| t.is_dir()).unwrap_or(false))
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let index = name.strip_prefix("iter_")?.parse::<usize>().ok()?;
            let path = e.path();
            let stats = std::fs::read_to_string(path.join("mesh.json"))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
            Some(Iteration {
                index,
                name,
                stats,
                files: files_in(&path),
            })
        })
        .collect();
    v.sort_by_key(|i| i.index);
    v
}

impl RunFiles {
    /// Read what there is of the run in `dir`.
    pub fn read(dir: &Path) -> RunFiles {
        let mut problems = Vec::new();
        let summary_raw = read_value(&dir.join("summary.json"), &mut problems);
        let summary = summary_raw
            .as_ref()
            .and_then(|v| typed(v, "summary.json", &mut problems));
        let path_raw = read_value(&dir.join("path.json"), &mut problems);
        let path = path_raw
            .as_ref()
            .and_then(|v| typed(v, "path.json", &mut problems));
        let increments_raw = path_raw
            .as_ref()
            .and_then(|v| v.get("increments"))
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default();
        let history = std::fs::read_to_string(dir.join("history.csv"))
            .map(|t| History::parse(&t))
            .unwrap_or_default();
        let (case_raw, case) = read_case(dir, &mut problems);
        RunFiles {
            dir: dir.to_path_buf(),
            summary,
            summary_raw,
            path,
            increments_raw,
            history,
            case,
            case_raw,
            iterations: iterations(dir),
            files: files_in(dir),
            problems,
        }
    }

    /// Does the run folder hold `file` at its top level?
    pub fn has(&self, file: &str) -> bool {
        self.files.iter().any(|f| f == file)
    }

    /// The last iteration with a mesh on disk.
    pub fn last_meshed(&self) -> Option<&Iteration> {
        self.iterations.iter().rev().find(|i| i.has("mesh.msh"))
    }
}

/// The case the run used: `case.json`, else the checkpoint's (`case` field); raw and typed.
fn read_case(dir: &Path, problems: &mut Vec<String>) -> (Option<Value>, Option<Case>) {
    let raw = read_value(&dir.join("case.json"), problems).or_else(|| {
        let mut ignore = Vec::new();
        read_value(
            &dir.join(crate::propagate::checkpoint::CHECKPOINT),
            &mut ignore,
        )
        .and_then(|v| v.get("case").cloned())
    });
    let case = raw.as_ref().and_then(|v| typed(v, "case.json", problems));
    (raw, case)
}

/// Numeric fields of the increment records, by key, in the order first seen; `skip` are
/// keys a section already shows. A field may be absent or null on some records.
pub fn numeric_fields(increments: &[Value], skip: &[&str]) -> BTreeMap<String, Vec<Option<f64>>> {
    let mut keys: Vec<String> = Vec::new();
    for inc in increments {
        if let Some(o) = inc.as_object() {
            for (k, v) in o {
                if v.is_number() && !skip.contains(&k.as_str()) && !keys.contains(k) {
                    keys.push(k.clone());
                }
            }
        }
    }
    keys.into_iter()
        .map(|k| {
            let vals = increments
                .iter()
                .map(|inc| inc.get(&k).and_then(Value::as_f64))
                .collect();
            (k, vals)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_reads_any_columns_and_marks_bad_cells() {
        let h = History::parse("a_s,b_n\n1e0,2\n3,x\n");
        assert_eq!(h.rows(), 2);
        assert_eq!(h.column("a_s"), Some(&[1.0, 3.0][..]));
        let b = h.column("b_n").unwrap();
        assert_eq!(b[0], 2.0);
        assert!(b[1].is_nan());
        assert!(h.column("c").is_none());
        assert_eq!(History::parse("").rows(), 0);
    }

    #[test]
    fn numeric_fields_keep_optional_keys_absent_on_some_records() {
        let incs: Vec<Value> = serde_json::from_str(
            r#"[{"time": 1.0, "k_i": 2.0, "name": "x"}, {"time": 2.0, "k_i": null}, {"time": 3.0, "t_stress": -1.0}]"#,
        )
        .unwrap();
        let f = numeric_fields(&incs, &["time"]);
        assert_eq!(f.keys().collect::<Vec<_>>(), vec!["k_i", "t_stress"]);
        assert_eq!(f["k_i"], vec![Some(2.0), None, None]);
        assert_eq!(f["t_stress"], vec![None, None, Some(-1.0)]);
    }
}
