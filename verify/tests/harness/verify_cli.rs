//! The `verify` binary end to end: scene files, reports, plots, exit codes.

use approx::assert_abs_diff_eq;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::reliability_common::check_value;
use ipmc3d_verify::scene::load_scene;

fn verify() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_verify"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    c
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ipmc3d-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn scene_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| ipmc3d_verify::scene::json_schema::is_scene_file(p))
        .collect();
    v.sort();
    v
}

fn report(dir: &Path, scene: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(scene).join("report.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn scenes_every_default_file_parses_full_and_quick() {
    let files = scene_files();
    assert!(files.len() >= 6, "{files:?}");
    for f in files {
        for quick in [false, true] {
            let s = load_scene(&f, quick).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            assert!(!s.stages.is_empty());
        }
    }
}

#[test]
fn verify_list_names_every_scene() {
    let out = verify().arg("--list").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "paper-claims",
        "series-vs-fd",
        "table1-physical",
        "beam-references",
        "stiff-stability",
        "extremes",
    ] {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
}

#[test]
fn verify_beam_scene_writes_report_and_plot() {
    let out_dir = temp_dir("beam");
    let st = verify()
        .args(["--scene", "verify/scenes/beam-references.json", "--out"])
        .arg(&out_dir)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let r = report(&out_dir, "beam-references");
    assert_eq!(r["scene"], "beam-references");
    assert!(check_value(&r, "beam_arc_error") < 1e-10);
    assert!(check_value(&r, "beam_tip_load_error") < 1e-9);
    assert!(r["seconds"]["beam"].as_f64().unwrap() >= 0.0);
    let plot = out_dir.join("beam-references").join("beam_tolerance.png");
    let bytes = std::fs::read(&plot).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(r["plots"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p == "beam_tolerance.png"));
    assert!(
        r["series"]["tolerance_sweep"]["error"]
            .as_array()
            .unwrap()
            .len()
            == 5
    );
    std::fs::remove_dir_all(&out_dir).unwrap();
}

#[test]
fn verify_failing_check_exits_1_and_bad_scene_exits_2() {
    let out_dir = temp_dir("exit");
    std::fs::create_dir_all(&out_dir).unwrap();
    // A limit no elastica can meet: the check fails, the report is still written.
    let strict = out_dir.join("strict.json");
    std::fs::write(
        &strict,
        r#"{"name": "strict", "stages": ["beam"],
            "beam": {"cases": [{"kind": "uniform_moment", "kappa_l": [1.0]}]},
            "checks": {"beam_arc_error": {"max": 1e-30}}}"#,
    )
    .unwrap();
    let st = verify()
        .arg("--scene")
        .arg(&strict)
        .arg("--out")
        .arg(&out_dir)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(1));
    assert!(out_dir.join("strict/report.json").exists());
    let bad = out_dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"name": "bad", "stages": ["beam"], "params": {"h": -1}}"#,
    )
    .unwrap();
    let out = verify()
        .arg("--scene")
        .arg(&bad)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(
        msg.contains("bad.json") && msg.contains("params.h") && msg.contains("> 0"),
        "{msg}"
    );
    assert!(!out_dir.join("bad").exists());
    std::fs::remove_dir_all(&out_dir).unwrap();
}

/// The whole default set under --quick, as CI runs it: every check passes.
#[test]
fn verify_quick_default_set_passes() {
    let out_dir = temp_dir("quick");
    let out = verify()
        .arg("--quick")
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in scene_files() {
        let s = load_scene(&f, true).unwrap();
        let r = report(&out_dir, &s.name);
        assert!(
            r["checks"]
                .as_array()
                .unwrap()
                .iter()
                .all(|c| c["pass"] == true),
            "{}",
            s.name
        );
    }
    // The U1-only model solves Eq (16): the FD converges to it at second order.
    let u1 = report(&out_dir, "u1-vs-fd");
    assert_abs_diff_eq!(check_value(&u1, "fd_model_order_max"), 2.0, epsilon = 0.15);
    std::fs::remove_dir_all(&out_dir).unwrap();
}

#[test]
fn verify_refuses_duplicate_scene_names_and_runs_single_level_fd() {
    let dir = temp_dir("dup");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    let one = r#"{"name": "same", "stages": ["beam"]}"#;
    std::fs::write(scenes.join("a.json"), one).unwrap();
    std::fs::write(scenes.join("b.json"), one).unwrap();
    let out_dir = dir.join("out");
    let out = verify()
        .arg("--scenes")
        .arg(&scenes)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("already the name of"));
    assert!(!out_dir.exists());
    // One FD level, no manufactured solution: no order checks, no NaN, exit 0.
    let single = dir.join("single.json");
    std::fs::write(
        &single,
        r#"{"name": "single", "stages": ["fd"],
            "params": {"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": 1e-3, "harmonics": 1},
            "input": {"kind": "constant", "value": 1.0},
            "model": {"z_factor": "corner_consistent"},
            "fd": {"grids": [[8, 4, 4]], "dt": 1.0, "t_end": 2.0, "manufactured": false},
            "validity": {"expect_invalid": true, "reason": "Eq 16 verified at 1 V = 40 RT/F"}}"#,
    )
    .unwrap();
    let st = verify()
        .arg("--scene")
        .arg(&single)
        .arg("--out")
        .arg(&out_dir)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let r = report(&out_dir, "single");
    assert!(check_value(&r, "fd_model_error_max") < 0.1);
    std::fs::remove_dir_all(&dir).unwrap();
}
