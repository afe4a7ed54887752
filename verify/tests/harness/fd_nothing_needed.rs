//! A stage computes only what the scene needs: an `fd` stage with t_end = 0
//! integrates nothing and evaluates no model field on the FD grid — at
//! 128 harmonics on 64³ cells that grid evaluation alone would take seconds.

use ipmc3d_verify::scene::{load_scene, run_scene};

#[test]
fn fd_stage_t_end_zero_evaluates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("zero.json");
    std::fs::write(
        &file,
        r#"{"name": "zero", "stages": ["fd"],
            "params": {"harmonics": 128, "Upsilon": [1, 1, 1, 1, 1, 1, 1, 1], "gamma": [1, 1, 1]},
            "fd": {"grids": [[64, 64, 64]], "dt": 0.1, "t_end": 0.0, "manufactured": false},
            "probes": [{"name": "c", "x": 0.0, "y": 1e-3, "z": 1e-2, "t": 0.0}]}"#,
    )
    .unwrap();
    let scene = load_scene(&file, false).unwrap();
    let out = run_scene(&scene, dir.path(), &|_| {}).unwrap();
    assert!(out.report.all_pass());
    // The model probes are there; no FD level was run (no `levels` series).
    let j = serde_json::to_value(&out.report).unwrap();
    assert!(j["probes"].to_string().contains("phi_model"));
    assert!(!j["series"].to_string().contains("\"levels\""));
    assert!(out.report.plots.is_empty(), "{:?}", out.report.plots);
}
