//! Fuzzing the scene parser: arbitrary bytes, and structurally
//! valid scenes with random mutations (a node replaced by a value of another
//! type or an extreme number, a key deleted, an unknown key added), written to
//! a temp file and fed to `ipmc3d_verify::scene::load_scene`. No input may panic;
//! each must give `Ok` or an `Error::Scene` naming the file.
//!
//! Fixed seeds, bounded case counts (the default test run); a longer run:
//! `PROPTEST_CASES=100000 cargo test --release --test reliability_fuzz -- --nocapture`.

use crate::reliability_common;

use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use ipmc3d_verify::scene::load_scene;
use ipmc3d_verify::Error;
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use serde_json::{json, Value};

/// Cases per property unless `PROPTEST_CASES` says otherwise.
const DEFAULT_CASES: u32 = 2000;

fn runner(seed: u8) -> TestRunner {
    reliability_common::runner(seed, DEFAULT_CASES)
}

fn temp_file(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ipmc3d-fuzz-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(format!("{tag}.json"))
}

/// Loads `bytes` as a scene; `Err` on a panic or an error of the wrong kind.
/// Returns whether the scene was accepted.
fn load(file: &Path, bytes: &[u8], quick: bool) -> Result<bool, TestCaseError> {
    std::fs::write(file, bytes).unwrap();
    match catch_unwind(AssertUnwindSafe(|| load_scene(file, quick))) {
        Err(_) => Err(TestCaseError::fail(format!(
            "load_scene panicked on {:?}",
            String::from_utf8_lossy(bytes)
        ))),
        Ok(Ok(_)) => Ok(true),
        Ok(Err(Error::Scene { file: f, .. })) if f == file => Ok(false),
        Ok(Err(e)) => Err(TestCaseError::fail(format!(
            "not a scene error: {e} on {:?}",
            String::from_utf8_lossy(bytes)
        ))),
    }
}

/// The default scenes plus a few small valid ones: the corpus to mutate.
fn corpus() -> Vec<Value> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut v: Vec<Value> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| ipmc3d_verify::scene::json_schema::is_scene_file(p))
        .map(|p| serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap())
        .collect();
    // The scenes are loaded from a temporary file: data files named relative
    // to the scene file (`identify.data[].file`) are made absolute.
    for s in &mut v {
        if let Some(Value::Array(data)) = s.pointer_mut("/identify/data") {
            for d in data {
                if let Some(f) = d["file"].as_str() {
                    d["file"] = Value::String(dir.join(f).display().to_string());
                }
            }
        }
    }
    v.sort_by_key(|s| s["name"].to_string());
    v.push(json!({"name": "s", "stages": ["stability", "pareto"],
        "stability": {"k_dt": [1.0], "cells": 8},
        "pareto": {"harmonics": [2], "fd_cells": [4], "beam_tolerances": [1e-6]}}));
    v
}

/// JSON paths of every node of `v` (as pointer strings), root first.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, c)| {
            pointers(
                c,
                format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")),
                out,
            )
        }),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| pointers(c, format!("{at}/{i}"), out)),
        _ => {}
    }
}

/// A replacement value chosen by `k`: extreme numbers, other types, names.
fn replacement(k: u64) -> Value {
    let numbers = [
        json!(0),
        json!(-1),
        json!(1),
        json!(2),
        json!(3),
        json!(-0.0),
        json!(1e-300),
        json!(1e300),
        json!(-1e300),
        json!(f64::MAX),
        json!(f64::MIN_POSITIVE),
        json!(u64::MAX),
        json!(i64::MIN),
        json!(1_000_000_000u64),
        json!(4294967296u64),
        json!(0.5),
        json!(1.000000001),
    ];
    let others = [
        Value::Null,
        json!(true),
        json!(""),
        json!("tr_bdf2"),
        json!("beam"),
        json!("\u{0}"),
        json!([]),
        json!([0, 0, 0]),
        json!([[1, 1, 1]]),
        json!({}),
        json!({"kind": "constant"}),
        json!({"max": 1e-3}),
        json!({"geometric": {"toward": "low", "stretch": {"first_cell": 1e-9}}}),
        json!({"tanh": {"toward": "both", "stretch": {"factor": 300.0}}}),
    ];
    let i = (k as usize) % (numbers.len() + others.len());
    if i < numbers.len() {
        numbers[i].clone()
    } else {
        others[i - numbers.len()].clone()
    }
}

/// Applies mutation `(node, kind, value)` to `scene`.
fn mutate(scene: &mut Value, node: usize, kind: u8, value: u64) {
    let mut ptrs = Vec::new();
    pointers(scene, String::new(), &mut ptrs);
    let ptr = ptrs[node % ptrs.len()].clone();
    let (parent, last) = match ptr.rfind('/') {
        Some(i) => (ptr[..i].to_string(), ptr[i + 1..].to_string()),
        None => (String::new(), String::new()),
    };
    match kind % 4 {
        0 => {
            if let Some(n) = scene.pointer_mut(&ptr) {
                *n = replacement(value);
            }
        }
        1 => match scene.pointer_mut(&parent) {
            Some(Value::Object(m)) => {
                m.remove(&last.replace("~1", "/").replace("~0", "~"));
            }
            Some(Value::Array(a)) if !a.is_empty() => {
                a.remove(last.parse::<usize>().unwrap_or(0) % a.len());
            }
            _ => {}
        },
        2 => {
            if let Some(Value::Object(m)) = scene.pointer_mut(&ptr) {
                m.insert(format!("unknown_{}", value % 7), replacement(value / 7));
            }
        }
        _ => {
            // Numbers scaled by a power of ten (out of range, overflowing).
            if let Some(Value::Number(x)) = scene.pointer_mut(&ptr) {
                let f = x.as_f64().unwrap_or(1.0) * 10f64.powi((value % 40) as i32 - 20);
                if let Some(n) = serde_json::Number::from_f64(f) {
                    *x = n;
                }
            }
        }
    }
}

#[test]
fn scene_parser_no_panic_on_arbitrary_bytes() {
    let file = temp_file("bytes");
    let cases = Cell::new(0u32);
    let strategy = (
        prop_oneof![
            prop::collection::vec(any::<u8>(), 0..256),
            // Printable JSON-ish text: braces, quotes, digits, keys.
            prop::collection::vec(
                prop::sample::select(
                    b"{}[]\":,. 0123456789-+eEtruefalsn\\namestagesbeam\xff".to_vec()
                ),
                0..256
            ),
        ],
        any::<bool>(),
    );
    runner(3)
        .run(&strategy, |(bytes, quick)| {
            cases.set(cases.get() + 1);
            load(&file, &bytes, quick).map(|_| ())
        })
        .unwrap();
    eprintln!("arbitrary bytes: {} cases, no panic", cases.get());
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
    assert_eq!(cases.get(), runner(3).config().cases);
}

#[test]
fn scene_parser_no_panic_on_mutated_scenes() {
    let file = temp_file("mutated");
    let corpus = corpus();
    let (cases, accepted) = (Cell::new(0u32), Cell::new(0u32));
    let strategy = (
        0..corpus.len(),
        prop::collection::vec((any::<usize>(), any::<u8>(), any::<u64>()), 1..4),
        any::<bool>(),
    );
    runner(5)
        .run(&strategy, |(which, muts, quick)| {
            cases.set(cases.get() + 1);
            let mut scene = corpus[which].clone();
            for (node, kind, value) in muts {
                mutate(&mut scene, node, kind, value);
            }
            let bytes = serde_json::to_vec(&scene).unwrap();
            if load(&file, &bytes, quick)? {
                accepted.set(accepted.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "mutated scenes: {} cases, {} accepted, the rest refused with a scene error; no panic",
        cases.get(),
        accepted.get()
    );
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
    // Mutations must reach the validator, not only the parser: some survive.
    assert!(accepted.get() > 0 && accepted.get() < cases.get());
}

#[test]
fn scene_corpus_loads_unmutated() {
    // The mutation corpus itself is valid, so a refusal above is the mutation's.
    let file = temp_file("corpus");
    for s in corpus() {
        assert!(
            load(&file, &serde_json::to_vec(&s).unwrap(), false).unwrap(),
            "{s}"
        );
    }
}
