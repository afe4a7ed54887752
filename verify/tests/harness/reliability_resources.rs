//! Estimates bound the measured cost, budgets refuse at load, and
//! SIGINT stops at a safe point keeping what finished.
//!
//! Each size runs in its own `verify --scene` child, so the peak RSS in
//! `resources.<stage>.peak_rss_bytes` (VmHWM after a clear_refs reset) is that
//! of one process. The estimate includes the process baseline
//! (`BASELINE_BYTES`), so for stages whose working set is tiny the bound is
//! dominated by the baseline.

use std::path::Path;
use std::time::{Duration, Instant};

use super::reliability_common::{files_under, report, run};
use serde_json::{json, Value};

fn write(dir: &Path, v: &Value) -> std::path::PathBuf {
    let f = dir.join(format!("{}.json", v["name"].as_str().unwrap()));
    std::fs::write(&f, serde_json::to_vec(v).unwrap()).unwrap();
    f
}

/// Runs `scene` in a child and returns `resources.<stage>` (memory estimate,
/// peak, seconds).
fn measured(scene: &Value, stage: &str) -> (f64, f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), scene);
    let out = dir.path().join("out");
    let o = run(&[
        "--scene".as_ref(),
        f.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{o:?}");
    let r = report(&out, scene["name"].as_str().unwrap());
    let res = &r["resources"][stage];
    for k in [
        "memory_estimate_bytes",
        "work_estimate",
        "seconds",
        "peak_rss_bytes",
    ] {
        assert!(
            res[k].as_f64().is_some(),
            "resources.{stage}.{k} missing: {res}"
        );
    }
    (
        res["memory_estimate_bytes"].as_f64().unwrap(),
        res["peak_rss_bytes"].as_f64().unwrap(),
        res["seconds"].as_f64().unwrap(),
    )
}

fn assert_bounds(tag: &str, est: f64, peak: f64) {
    let mib = 1024.0 * 1024.0;
    eprintln!(
        "{tag}: estimate {:.1} MiB, peak {:.1} MiB, ratio {:.2}",
        est / mib,
        peak / mib,
        est / peak
    );
    assert!(peak > 0.0, "{tag}: no peak measured");
    assert!(
        peak <= est && est <= 2.0 * peak,
        "{tag}: estimate {est} vs peak {peak}"
    );
}

fn claims_scene(n: usize) -> Value {
    json!({"name": format!("claims{n}"), "stages": ["claims"],
        "params": {"harmonics": n, "Upsilon": [1000.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 1.0],
                   "gamma": [1e4, 2e3, 3e3]}})
}

// Measured: series on 64³ points estimate 20.9 MiB, peak 14.6 MiB (1.43);
// on 96³ 40.6 / 34.4 MiB (1.18); each run 0.1 s. (The claims stage at
// N = 32, 48 — 1.37, 1.24 — takes minutes on a loaded machine: it is in the
// ignored test below.)
#[test]
fn resources_series_peak_within_estimate_and_twice_measured() {
    for g in [64, 96] {
        let scene = json!({"name": format!("series{g}"), "stages": ["series"],
            "params": {"Upsilon": [1000.0, 0, 0, 0, 0, 0, 0, 1.0]},
            "series": {"grid": [g, g, g], "harmonics": [4, 8], "reference_harmonics": 16}});
        let (est, peak, _) = measured(&scene, "series");
        assert_bounds(&format!("series on {g}³"), est, peak);
    }
}

/// Runs `scene` in a child; returns (memory estimate, peak RSS, predicted
/// seconds, measured seconds) of `stage`.
fn measured_all(scene: &Value, stage: &str) -> (f64, f64, f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), scene);
    let loaded = ipmc3d_verify::scene::load_scene(&f, false).unwrap();
    let predicted = ipmc3d_verify::scene::resources::estimates(&loaded)
        .iter()
        .find(|e| e.stage.name() == stage)
        .map(|e| e.seconds)
        .unwrap();
    let (est, peak, secs) = measured(scene, stage);
    (est, peak, predicted, secs)
}

/// Every stage at two or more sizes: memory estimate within [peak, 2·peak],
/// and the work estimate's predicted seconds printed against the measured
/// ones (minutes on a loaded machine): `cargo test --release -p
/// ipmc3d-verify --test harness resources_every_stage -- --ignored --nocapture`.
/// Measured ratios: see the README (Reliability, resources).
#[test]
#[ignore]
fn resources_every_stage_peak_within_estimate_and_twice_measured() {
    let root = super::reliability_common::root();
    let section = |file: &str, key: &str| -> Value {
        let t = std::fs::read_to_string(root.join("verify/scenes").join(file)).unwrap();
        serde_json::from_str::<Value>(&t).unwrap()[key].clone()
    };
    let mut cases: Vec<(Value, &str)> = Vec::new();
    for n in [16, 32] {
        cases.push((claims_scene(n), "claims"));
    }
    for g in [[8, 8, 8], [16, 16, 16]] {
        cases.push((
            json!({"name": format!("fdv{}", g[0]), "stages": ["fd"],
            "fd": {"grids": [g], "manufactured": true}}),
            "fd",
        ));
    }
    for g in [[32, 16, 32], [64, 32, 64]] {
        cases.push((
            json!({"name": format!("fdp{}", g[0]), "stages": ["fd"],
            "fd": {"boundary": "physical", "grids": [g], "dt": 1e-3, "t_end": 1e-2}}),
            "fd",
        ));
    }
    for g in [64, 128] {
        cases.push((
            json!({"name": format!("series{g}"), "stages": ["series"],
            "params": {"Upsilon": [1000.0, 0, 0, 0, 0, 0, 0, 1.0]},
            "series": {"grid": [g, g, g], "harmonics": [8, 16], "reference_harmonics": 64}}),
            "series",
        ));
    }
    cases.push((
        json!({"name": "stab", "stages": ["stability"]}),
        "stability",
    ));
    cases.push((
        json!({"name": "stab2", "stages": ["stability"], "stability": {"cells": 256}}),
        "stability",
    ));
    let beam = section("beam-references.json", "beam");
    cases.push((
        json!({"name": "beam1", "stages": ["beam"],
            "beam": {"cases": [{"kind": "uniform_moment", "kappa_l": [0.5, 1.0]}]}}),
        "beam",
    ));
    cases.push((
        json!({"name": "beam2", "stages": ["beam"], "beam": beam}),
        "beam",
    ));
    let extremes = section("extremes.json", "extremes");
    cases.push((
        json!({"name": "ext1", "stages": ["extremes"], "extremes": extremes}),
        "extremes",
    ));
    cases.push((
        json!({"name": "ext2", "stages": ["extremes"], "extremes": {"cases": [
            {"name": "many_harmonics", "params": {"harmonics": 96}}]}}),
        "extremes",
    ));
    cases.push((
        json!({"name": "par1", "stages": ["pareto"],
            "pareto": {"harmonics": [4, 8], "fd_cells": [8, 16], "beam_tolerances": [1e-6]}}),
        "pareto",
    ));
    cases.push((json!({"name": "par2", "stages": ["pareto"]}), "pareto"));
    cases.push((
        json!({"name": "lin1", "stages": ["linearisation"]}),
        "linearisation",
    ));
    cases.push((
        json!({"name": "lin2", "stages": ["linearisation"], "linearisation": {"cells": 3200}}),
        "linearisation",
    ));
    cases.push((
        json!({"name": "freq1", "stages": ["frequency"]}),
        "frequency",
    ));
    cases.push((
        json!({"name": "freq2", "stages": ["frequency"], "frequency": {"fd_cells_x": 8000}}),
        "frequency",
    ));
    let mut bad = Vec::new();
    for (scene, stage) in cases {
        let name = scene["name"].as_str().unwrap().to_string();
        let (est, peak, predicted, secs) = measured_all(&scene, stage);
        let mib = 1024.0 * 1024.0;
        eprintln!(
            "{name:>10} {stage:>14}: memory estimate {:7.1} MiB, peak {:7.1} MiB, ratio {:.2}; predicted {predicted:.3} s, measured {secs:.3} s, ratio {:.2}",
            est / mib,
            peak / mib,
            est / peak,
            predicted / secs
        );
        if !(peak > 0.0 && peak <= est && est <= 2.0 * peak) {
            bad.push(format!("{name}: estimate {est} vs peak {peak}"));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

fn refused(scene: &Value, extra: &[&str]) -> (Option<i32>, String, usize) {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), scene);
    let out = dir.path().join("out");
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "--scene".as_ref(),
        f.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    let o = run(&args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        files_under(&out).len(),
    )
}

#[test]
fn resources_work_budget_refuses_long_fd_unless_allow_long() {
    // 1e7 steps on 256×64×180: ~0.6 s per step.
    let s = json!({"name": "longfd", "stages": ["fd"], "fd": {"boundary": "physical",
        "grids": [[256, 64, 180]], "dt": 1e-3, "t_end": 1e4, "refine_dt": false}});
    let (code, err, files) = refused(&s, &[]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(files, 0);
    assert!(
        err.contains("work budget") && err.contains("cell-steps") && err.contains("--allow-long"),
        "{err}"
    );
    // --allow-long lifts the work budget: --list then accepts the scene (exit 0, nothing run).
    let (code, err, files) = refused(&s, &["--allow-long", "--list"]);
    assert_eq!((code, files), (Some(0), 0), "{err}");
}

#[test]
fn resources_memory_budget_not_lifted_by_allow_long() {
    let s = json!({"name": "bigfd", "stages": ["fd"], "fd": {"grids": [[1024, 1024, 1024]]}});
    for extra in [&[][..], &["--allow-long"][..]] {
        let (code, err, files) = refused(&s, extra);
        assert_eq!((code, files), (Some(2), 0), "{err}");
        assert!(err.contains("GiB budget"), "{err}");
    }
}

#[test]
fn resources_claims_odd_psi_over_half_max_harmonics_refused() {
    let s = json!({"name": "c256", "stages": ["claims"],
        "params": {"harmonics": 256, "Upsilon": [1000.0, 0, 0, 0, 0, 0, 0, 1.0]}});
    let (code, err, files) = refused(&s, &[]);
    assert_eq!((code, files), (Some(2), 0), "{err}");
    assert!(
        err.contains("params.harmonics") && err.contains("1 ..= 128"),
        "{err}"
    );
}

fn beam_scene(name: &str) -> Value {
    json!({"name": name, "stages": ["beam"],
        "beam": {"cases": [{"kind": "uniform_moment", "kappa_l": [0.5, 1.0]}]}})
}

#[test]
fn sigint_inside_long_fd_stage_exit_130_keeps_previous_report() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    write(&scenes, &beam_scene("a-first"));
    // 4000 verification-family steps on 8³ cells: ≳ 40 s on this machine
    // (~10 ms a step), 2 steps under --quick.
    let slow = write(
        &scenes,
        &json!({"name": "b-slow", "stages": ["fd"],
        "fd": {"grids": [[8, 8, 8]], "dt": 1e-3, "t_end": 4.0, "manufactured": false},
        "quick": {"fd": {"t_end": 2e-3}}}),
    );
    write(&scenes, &beam_scene("c-never"));
    let out = dir.path().join("out");
    // A previous, complete report of the slow scene (quick run).
    let o = run(&[
        "--quick".as_ref(),
        "--scene".as_ref(),
        slow.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let previous = std::fs::read(out.join("b-slow/report.json")).unwrap();
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_verify"))
        .args([
            "--scenes".as_ref(),
            scenes.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Sleep-polling (no busy loop) until a-first's report exists: b-slow runs.
    let t0 = Instant::now();
    while !out.join("a-first/report.json").exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "a-first never finished"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Well inside b-slow's time loop (its setup takes milliseconds).
    std::thread::sleep(Duration::from_millis(1500));
    let signalled = Instant::now();
    // SAFETY: sending a signal to our own child by its pid.
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) },
        0
    );
    let o = child.wait_with_output().unwrap();
    let waited = signalled.elapsed();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    // Stopped at the next time step, not at the end of the ≥ 40 s stage.
    assert!(
        waited < Duration::from_secs(5),
        "exit took {waited:?}: {err}"
    );
    assert!(
        err.contains("b-slow: interrupted in the fd time loop (verification family"),
        "{err}"
    );
    assert!(err.contains("interrupted (SIGINT): kept 1"), "{err}");
    // a is whole; b's previous report is untouched, byte for byte; c never started.
    assert_eq!(report(&out, "a-first")["scene"], "a-first");
    assert_eq!(
        std::fs::read(out.join("b-slow/report.json")).unwrap(),
        previous
    );
    assert!(!out.join("c-never").exists());
    assert!(files_under(&out)
        .iter()
        .all(|p| !p.to_string_lossy().contains(".ipmc-tmp-")));
}
