//! Shared helpers of the `reliability_*` tests: the `verify` binary, fresh
//! temporary directories, and reading reports back.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The `verify` binary Cargo built for these tests.
pub fn verify() -> Command {
    Command::new(env!("CARGO_BIN_EXE_verify"))
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

static N: AtomicUsize = AtomicUsize::new(0);

/// A fresh, empty directory path under the system temp dir (not created).
pub fn fresh_dir(tag: &str) -> PathBuf {
    let n = N.fetch_add(1, Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("ipmc3d-rel-{tag}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A pid that is not alive: a child that has exited and been reaped.
pub fn dead_pid() -> u32 {
    let mut c = Command::new("true").spawn().unwrap();
    let pid = c.id();
    c.wait().unwrap();
    pid
}

/// Runs `verify` with `args`, returning the output (never panics on a non-zero exit).
pub fn run(args: &[&std::ffi::OsStr]) -> Output {
    verify().args(args).output().unwrap()
}

/// Reads and parses `dir/<scene>/report.json`.
pub fn report(out: &Path, scene: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join(scene).join("report.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Every file below `dir` (recursively).
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_under(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// A proptest runner with a fixed ChaCha seed; `PROPTEST_CASES` overrides
/// `default_cases`.
pub fn runner(seed: u8, default_cases: u32) -> proptest::test_runner::TestRunner {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_cases);
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// The check called `name` of report `r` (panics naming it if absent).
pub fn check<'a>(r: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    r["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no check {name}"))
}

/// The value of check `name` of report `r`.
pub fn check_value(r: &serde_json::Value, name: &str) -> f64 {
    check(r, name)["value"].as_f64().unwrap()
}
