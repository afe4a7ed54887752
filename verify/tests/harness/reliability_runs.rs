//! Whole runs of the `verify` binary: a failing stage is reported,
//! not hidden; the numbers do not depend on the thread count; an interrupted
//! run loses nothing that was finished and leaves no partial result.

use crate::reliability_common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use reliability_common::{check, files_under, fresh_dir, report, root, run, verify};
use serde_json::Value;

/// A resolvable parameter set (a·h ≈ 5) shared by the FD scenes below.
const PARAMS: &str = r#""params": {"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": 1e-3,
    "harmonics": 4, "Upsilon": [2000.0, 0, 0, 0, 5e6, 0, 0, 0]},
  "input": {"kind": "constant", "value": 1.0}, "model": {"z_factor": "corner_consistent"},
  "validity": {"expect_invalid": true, "reason": "1 V = 40 RT/F with C⁻ = 1e-3 mol/m³"}"#;

/// An FD stage whose PCG is capped at 2 iterations (it cannot reach 1e-14),
/// then a beam stage that must still run and pass.
fn failing_scene() -> String {
    format!(
        r#"{{"name": "a-fd-pcg-fails", "stages": ["fd", "beam"], {PARAMS},
  "fd": {{"grids": [[8, 4, 4], [16, 8, 8]], "dt": 1.0, "t_end": 2.0, "manufactured": false,
         "solver": {{"pcg": {{"preconditioner": "jacobi", "tol": 1e-14, "max_iter": 2}}}}}},
  "beam": {{"cases": [{{"kind": "uniform_moment", "kappa_l": [1.0, 2.0]}}]}},
  "checks": {{"fd_model_order_max": {{"min": 1.9}}, "beam_arc_error": {{"max": 1e-9}}}}}}"#
    )
}

/// A small verification-family FD scene (three levels, MMS, a probe).
fn small_fd_scene(name: &str) -> String {
    format!(
        r#"{{"name": "{name}", "stages": ["fd"], {PARAMS},
  "fd": {{"grids": [[8, 4, 4], [16, 8, 8], [32, 16, 16]], "dt": 1.0, "t_end": 4.0}},
  "probes": [{{"name": "centre", "x": 5e-5, "y": 1e-4, "z": 2e-4, "t": 4.0}}],
  "checks": {{"fd_mms_order_max": {{"min": 1.9}}}}}}"#
    )
}

fn beam_scene(name: &str, description: &str) -> String {
    format!(
        r#"{{"name": "{name}", "description": "{description}", "stages": ["beam"],
  "beam": {{"cases": [{{"kind": "uniform_moment", "kappa_l": [0.5, 1.0, 3.0]}},
                      {{"kind": "tolerance_sweep", "tolerances": [1e-4, 1e-8]}}]}},
  "checks": {{"beam_arc_error": {{"max": 1e-9}}}}}}"#
    )
}

/// Runs 25 s without `--quick` (≈ 0.03 s with it).
const SLOW_SCENE: &str = r#"{"name": "c-slow", "stages": ["fd"],
  "params": {"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": 1e-3, "harmonics": 1},
  "input": {"kind": "constant", "value": 1.0}, "model": {"z_factor": "corner_consistent"},
  "fd": {"grids": [[64, 32, 32]], "dt": 1.0, "t_end": 400.0},
  "validity": {"expect_invalid": true, "reason": "1 V = 40 RT/F with C⁻ = 1e-3 mol/m³"},
  "quick": {"fd": {"grids": [[8, 4, 4], [16, 8, 8]], "t_end": 2.0}}}"#;

fn write_scenes(dir: &Path, scenes: &[(&str, String)]) {
    std::fs::create_dir_all(dir).unwrap();
    for (file, text) in scenes {
        std::fs::write(dir.join(file), text).unwrap();
    }
}

fn args<'a>(a: &'a [&'a str], out: &'a Path) -> Vec<&'a std::ffi::OsStr> {
    let mut v: Vec<&std::ffi::OsStr> = a.iter().map(|s| s.as_ref()).collect();
    v.push("--out".as_ref());
    v.push(out.as_os_str());
    v
}

#[test]
fn stage_failure_reported_exit_1_other_stages_and_scenes_run() {
    let scenes = fresh_dir("fail-scenes");
    let out = fresh_dir("fail-out");
    write_scenes(
        &scenes,
        &[
            ("a.json", failing_scene()),
            ("b.json", beam_scene("b-beam", "runs after a failing scene")),
        ],
    );
    let o = run(&args(&["--scenes", scenes.to_str().unwrap()], &out));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "a-fd-pcg-fails: stage fd failed: pcg (jacobi) did not converge: 2 iterations"
        ),
        "{stderr}"
    );
    let a = report(&out, "a-fd-pcg-fails");
    // The typed error is carried into the report with iterations and residual.
    let errors = a["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0]["stage"], "fd");
    let msg = errors[0]["message"].as_str().unwrap();
    assert!(
        msg.contains("2 iterations, residual") && msg.contains("> tolerance 1e-14"),
        "{msg}"
    );
    let fd = check(&a, "fd_completed");
    assert_eq!(fd["pass"], false);
    assert_eq!(fd["note"].as_str().unwrap(), msg);
    // Its tolerance cannot silently pass: not computed = failing.
    assert_eq!(check(&a, "fd_model_order_max")["pass"], false);
    // The beam stage after it ran and passed.
    assert_eq!(check(&a, "beam_completed")["pass"], true);
    assert_eq!(check(&a, "beam_arc_error")["pass"], true);
    assert!(a["seconds"]["fd"].is_number() && a["seconds"]["beam"].is_number());
    // The next scene ran and wrote its report.
    let b = report(&out, "b-beam");
    assert!(b["errors"].as_array().unwrap().is_empty());
    assert!(b["checks"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["pass"] == true));
}

/// The report with every `seconds*` key and the measured `resources`
/// removed (wall times and peak RSS differ by run).
fn without_seconds(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !k.starts_with("seconds") && *k != "resources")
                .map(|(k, x)| (k.clone(), without_seconds(x)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(without_seconds).collect()),
        x => x.clone(),
    }
}

#[test]
fn report_numbers_bitwise_equal_threads_1_and_2() {
    // Tolerance: none. The kernels reduce in a fixed order, so the checks,
    // series and probes must agree bit for bit (serde_json prints the
    // shortest round-trip decimal, so equal text is equal f64s). Observed:
    // identical for both scenes.
    let scenes = fresh_dir("det-scenes");
    write_scenes(&scenes, &[("fd.json", small_fd_scene("det-fd"))]);
    let series_vs_fd = root().join("verify/scenes/series-vs-fd.json");
    let mut reports = Vec::new();
    let mut dirs = vec![scenes.clone()];
    for threads in ["1", "2"] {
        let out = fresh_dir(&format!("det-out-{threads}"));
        dirs.push(out.clone());
        for scene in [scenes.join("fd.json"), series_vs_fd.clone()] {
            run_quick_ok(threads, "--scene", &scene, &out);
        }
        reports.push((report(&out, "det-fd"), report(&out, "series-vs-fd")));
    }
    for (one, two) in [
        (&reports[0].0, &reports[1].0),
        (&reports[0].1, &reports[1].1),
    ] {
        let (a, b) = (without_seconds(one), without_seconds(two));
        assert!(!a["checks"].as_array().unwrap().is_empty());
        assert!(!a["series"].as_object().unwrap().is_empty());
        for key in ["checks", "series", "probes", "errors", "params"] {
            assert_eq!(a[key], b[key], "{} differs in `{key}`", a["scene"]);
        }
        assert_eq!(a, b);
    }
    // The series scene exercises both the series and the FD stage.
    let s = &reports[0].1;
    assert!(s["series"]["truncation"].is_array() && s["series"]["levels"].is_array());
    for d in dirs {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Every temporary name [`ipmc3d_verify::atomic`] can leave under `dir`.
fn temps_under(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains("tmp"))
        .collect()
}

/// A PNG is complete: signature first, IEND chunk last.
fn png_complete(p: &Path) -> bool {
    let b = std::fs::read(p).unwrap();
    b.starts_with(b"\x89PNG\r\n\x1a\n") && b.len() > 20 && &b[b.len() - 8..b.len() - 4] == b"IEND"
}

#[test]
fn interrupted_run_keeps_finished_scenes_and_rerun_overwrites_cleanly() {
    let scenes = fresh_dir("kill-scenes");
    let out = fresh_dir("kill-out");
    write_scenes(
        &scenes,
        &[
            ("a.json", beam_scene("a-beam", "first run")),
            ("b.json", small_fd_scene("b-fd")),
            ("c.json", SLOW_SCENE.to_string()),
        ],
    );
    // Scenes run in file order; kill during c (25 s) once b's report exists.
    let mut child = verify()
        .args(args(&["--scenes", scenes.to_str().unwrap()], &out))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !out.join("b-fd/report.json").exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "b never finished");
        assert!(child.try_wait().unwrap().is_none(), "verify exited early");
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(200)); // well inside c
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    let status = child.wait().unwrap();
    assert!(!status.success());

    // Finished scenes are intact: reports parse and are complete, PNGs end in IEND.
    let a = report(&out, "a-beam");
    let b = report(&out, "b-fd");
    assert_eq!(a["description"], "first run");
    assert!(b["checks"].as_array().unwrap().len() >= 3);
    for r in [&a, &b] {
        for plot in r["plots"].as_array().unwrap() {
            let p = out
                .join(r["scene"].as_str().unwrap())
                .join(plot.as_str().unwrap());
            assert!(png_complete(&p), "{p:?}");
        }
    }
    // The killed scene left no report, and nothing partial under a result name.
    assert!(!out.join("c-slow/report.json").exists());
    for f in files_under(&out) {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".json") && !name.starts_with('.') {
            serde_json::from_slice::<Value>(&std::fs::read(&f).unwrap()).unwrap();
        } else if name.ends_with(".png") && !name.starts_with('.') {
            assert!(png_complete(&f), "{f:?}");
        }
    }
    let left = temps_under(&out);
    // Killed between its stages' writes, c has no temporary file; a kill
    // inside a write could leave one hidden, marked name (never a result
    // name), which the next run of that scene removes (checked below).
    assert!(left.is_empty(), "temporary files left: {left:?}");

    // A stale temporary from an earlier killed run, planted in a's directory.
    let stale = out.join(format!(
        "a-beam/.report.json.ipmc-tmp-{}.AbC123.json",
        reliability_common::dead_pid()
    ));
    std::fs::write(&stale, b"{\"half\": ").unwrap();
    // Re-run (c fast under --quick, a with a new description): everything
    // completes, overwrites, and no temporary remains anywhere.
    write_scenes(&scenes, &[("a.json", beam_scene("a-beam", "second run"))]);
    let o = run(&args(
        &["--quick", "--scenes", scenes.to_str().unwrap()],
        &out,
    ));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(report(&out, "a-beam")["description"], "second run");
    let c = report(&out, "c-slow");
    assert!(c["errors"].as_array().unwrap().is_empty());
    assert_eq!(
        without_seconds(&report(&out, "b-fd"))["checks"],
        without_seconds(&b)["checks"]
    );
    assert!(temps_under(&out).is_empty(), "{:?}", temps_under(&out));
    for d in [scenes, out] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn killed_inside_a_write_keeps_previous_report_and_rerun_removes_temp() {
    // The atomic writer's test hook (`IPMC3D_PAUSE_IN_WRITE`) pauses the
    // report write after half the bytes are in the temporary file and
    // creates a marker; the kill lands while the marker says "mid-write", so
    // this test cannot pass with a kill outside the write.
    let scenes = fresh_dir("killw-scenes");
    let out = fresh_dir("killw-out");
    write_scenes(&scenes, &[("b.json", small_fd_scene("b-fd"))]);
    let scene = scenes.join("b.json");
    let o = run(&args(&["--scene", scene.to_str().unwrap()], &out));
    assert_eq!(o.status.code(), Some(0));
    let report_file = out.join("b-fd/report.json");
    let before = std::fs::read(&report_file).unwrap();
    let marker = scenes.join("paused-mid-write");
    let mut child = verify()
        .args(args(&["--scene", scene.to_str().unwrap()], &out))
        .env(ipmc3d_verify::atomic::PAUSE_ENV, &marker)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !marker.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "never paused");
        assert!(child.try_wait().unwrap().is_none(), "verify exited early");
        std::thread::sleep(Duration::from_millis(20));
    }
    let pid = child.id();
    child.kill().unwrap(); // SIGKILL inside the write
    assert!(!child.wait().unwrap().success());
    // Proof it was mid-write: the killed run's half-written temporary exists.
    let prefix = format!(".report.json.ipmc-tmp-{pid}.");
    let temps = temps_under(&out);
    assert_eq!(temps.len(), 1, "{temps:?}");
    let name = temps[0].file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        name.starts_with(&prefix) && name.ends_with(".json"),
        "{name}"
    );
    let half = std::fs::read(&temps[0]).unwrap();
    assert!(!half.is_empty() && half.starts_with(b"{"), "{half:?}");
    assert!(
        serde_json::from_slice::<Value>(&half).is_err(),
        "temp is whole"
    );
    // The previous complete report is untouched, byte for byte.
    assert_eq!(std::fs::read(&report_file).unwrap(), before);
    // The next run removes the stale temporary (its owner is dead) and writes whole.
    let o = run(&args(&["--scene", scene.to_str().unwrap()], &out));
    assert_eq!(o.status.code(), Some(0));
    assert!(temps_under(&out).is_empty(), "{:?}", temps_under(&out));
    serde_json::from_slice::<Value>(&std::fs::read(&report_file).unwrap()).unwrap();
    for d in [scenes, out] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// Every default scene (`--quick`): the reports of `--threads 1` and
/// `--threads 2` are equal bit for bit, seconds and resources aside. The
/// quick patches keep each scene's stages and solver paths (separable,
/// PCG, the exact engine, PNP, the beam) and coarsen only grids and steps.
/// Tolerance: none (fixed-order reductions everywhere).
/// `verify --threads <threads> --quick <flag> <path>` into `out`, which must exit 0.
fn run_quick_ok(threads: &str, flag: &str, path: &Path, out: &Path) {
    let o = run(&args(
        &[
            "--threads",
            threads,
            "--quick",
            flag,
            path.to_str().unwrap(),
        ],
        out,
    ));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn every_default_scene_bitwise_equal_threads_1_and_2() {
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let out = fresh_dir(&format!("det-all-{threads}"));
        let scenes = root().join("verify/scenes");
        run_quick_ok(threads, "--scenes", &scenes, &out);
        outs.push(out);
    }
    let mut n = 0;
    for e in std::fs::read_dir(root().join("verify/scenes")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "json") || p.ends_with("scene.schema.json") {
            continue;
        }
        let name: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        let name = name["name"].as_str().unwrap();
        let (a, b) = (
            without_seconds(&report(&outs[0], name)),
            without_seconds(&report(&outs[1], name)),
        );
        assert_eq!(a, b, "{name}: --threads 1 and 2 differ");
        n += 1;
    }
    assert!(n >= 14, "{n} default scenes compared");
    for d in outs {
        let _ = std::fs::remove_dir_all(d);
    }
}
