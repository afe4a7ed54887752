//! The default run reproduces the committed `results/` number for number.
//!
//! Runs every default scene (full, not `--quick`) into a temporary directory
//! and compares each `report.json` with the committed one: the same keys, the
//! same strings and booleans, and every number within a relative 1e-9 (plus
//! an absolute 1e-300 floor for zeros). Wall-clock and resource fields
//! (`seconds`, `resources`, anything measured in seconds) are skipped: they
//! are measurements of the machine, not of the model. The run is bitwise
//! deterministic across thread counts (`reliability_runs`), so 1e-9 leaves
//! room only for a different libm; a change of any result beyond that fails
//! here and names the JSON path — regenerate `results/` (`cargo run --release
//! --bin verify`) in the same commit as a change that moves a number.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

const REL: f64 = 1e-9;

/// Wall-clock and resource fields: measurements of the machine (the rule
/// the docs' number markers use too).
fn skipped(key: &str) -> bool {
    ipmc3d_verify::docs_numbers::varies_per_run(key)
}

fn compare(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                if skipped(k) {
                    continue;
                }
                match y.get(k) {
                    Some(w) => compare(v, w, &format!("{path}/{k}"), out),
                    None => out.push(format!("{path}/{k}: missing in the new run")),
                }
            }
            for k in y.keys() {
                if !skipped(k) && !x.contains_key(k) {
                    out.push(format!("{path}/{k}: new in this run"));
                }
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                out.push(format!("{path}: length {} vs {}", x.len(), y.len()));
                return;
            }
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                compare(v, w, &format!("{path}[{i}]"), out);
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let close = (x - y).abs() <= REL * x.abs().max(y.abs()) + 1e-300;
            if !close {
                out.push(format!("{path}: committed {x:e}, now {y:e}"));
            }
        }
        // Notes carry formatted numbers (some of them timings): skipped.
        (x, y) if x != y && !(path.ends_with("/note") || path.contains("/plots")) => {
            out.push(format!("{path}: committed {x}, now {y}"));
        }
        _ => {}
    }
}

#[test]
fn regression_default_run_matches_committed_results() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let out = tempfile::tempdir().unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_verify"))
        .current_dir(root)
        .args(["--out".as_ref(), out.path().as_os_str()])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stdout)
    );
    let mut diffs = Vec::new();
    let mut scenes = 0;
    for e in std::fs::read_dir(root.join("results")).unwrap().flatten() {
        let committed = e.path().join("report.json");
        if !committed.exists() {
            continue;
        }
        let name = e.file_name().to_string_lossy().to_string();
        let a: Value = serde_json::from_slice(&std::fs::read(&committed).unwrap()).unwrap();
        let fresh = out.path().join(&name).join("report.json");
        let Ok(bytes) = std::fs::read(&fresh) else {
            diffs.push(format!("{name}: no report in the new run"));
            continue;
        };
        let b: Value = serde_json::from_slice(&bytes).unwrap();
        compare(&a, &b, &name, &mut diffs);
        scenes += 1;
    }
    assert_eq!(scenes, 19, "committed scenes");
    assert!(
        diffs.is_empty(),
        "{} differences from the committed results/ (first 20):\n{}",
        diffs.len(),
        diffs[..diffs.len().min(20)].join("\n")
    );
}

#[test]
fn regression_compare_flags_a_moved_number_and_skips_timings() {
    let a = serde_json::json!({"checks": [{"name": "x", "value": 1.0}], "seconds": {"fd": 1.0}});
    let same = serde_json::json!({"checks": [{"name": "x", "value": 1.0 + 1e-12}], "seconds": {"fd": 9.0}});
    let moved =
        serde_json::json!({"checks": [{"name": "x", "value": 1.0 + 1e-6}], "seconds": {"fd": 1.0}});
    let mut out = Vec::new();
    compare(&a, &same, "s", &mut out);
    assert!(out.is_empty(), "{out:?}");
    compare(&a, &moved, "s", &mut out);
    assert_eq!(out.len(), 1);
    assert!(out[0].starts_with("s/checks[0]/value"), "{out:?}");
}
