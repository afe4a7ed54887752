//! Probes everywhere: every key a stage fills is the one declared at load
//! (`scene::probe_keys::probe_keys`), and the electrode-charge and
//! moment probes agree with known values.

use ipmc3d_verify::scene::probe_keys::probe_keys;
use ipmc3d_verify::scene::{load_scene, run_scene};
use serde_json::Value;

fn run(json: &str) -> (ipmc3d_verify::scene::Scene, Value) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.json");
    std::fs::write(&file, json).unwrap();
    let scene = load_scene(&file, false).unwrap();
    let out = run_scene(&scene, dir.path(), &|_| {}).unwrap();
    // These probe scenes drive the linear equations at 1 V (≈ 40 RT/F) to
    // test the probe arithmetic, not the physics: `linear_validity` is
    // allowed to say so; every other check must pass.
    assert!(out.report.errors.is_empty(), "{:?}", out.report.errors);
    let failed: Vec<_> = out
        .report
        .checks
        .iter()
        .filter(|c| !c.pass && c.name != "linear_validity")
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
    (scene, serde_json::to_value(&out.report).unwrap())
}

fn probe(j: &Value, i: usize, key: &str) -> f64 {
    j["probes"][i]["values"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("probe {i} has no {key}: {}", j["probes"][i]))
}

/// The keys of the report are exactly the declared ones, probe by probe.
fn keys_as_declared(scene: &ipmc3d_verify::scene::Scene, j: &Value) {
    for (i, pr) in scene.probes.iter().enumerate() {
        let mut want: Vec<&str> = probe_keys(scene, pr);
        want.sort();
        let got: Vec<&str> = j["probes"][i]["values"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(got, want, "probe {}", pr.name);
    }
}

/// Physical family, 1D-like (3 cells in y and z), a·h = 10, uniform
/// electrodes, constant 1 V, run to the steady state: the FD electrode charge
/// against the exact Debye state q = κe·a·(V/2)·coth(a h).
#[test]
fn probes_physical_q_electrode_fd_matches_exact_debye_state() {
    // a² = F²C⁻/(RTκe) = 1e10 /m² with the default F, R, T, κe.
    let (f, r, t, ke) = (96458.0f64, 8.3143, 293.0, 1.34e-6);
    let c_minus = 1e10 * r * t * ke / (f * f);
    let json = format!(
        r#"{{"name": "p", "stages": ["fd"],
            "params": {{"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": {c_minus}}},
            "input": {{"kind": "constant", "value": 1.0}},
            "fd": {{"boundary": "physical", "grids": [[128, 3, 3]], "scheme": "backward_euler",
                    "dt": 250000.0, "t_end": 1000000.0, "manufactured": false}},
            "probes": [{{"name": "anode", "x": 5e-5, "y": 1e-4, "z": 2e-4, "t": 1000000.0}},
                       {{"name": "cathode", "x": -5e-5, "y": 1e-4, "z": 2e-4, "t": 1000000.0}},
                       {{"name": "late", "x": 0.0, "y": 1e-4, "z": 2e-4, "t": 2000000.0}}]}}"#
    );
    let (scene, j) = run(&json);
    keys_as_declared(&scene, &j);
    let a = 1e5f64;
    let exact = ke * a * 0.5 * (1.0 / (a * 1e-4).tanh());
    let q_hi = probe(&j, 0, "q_electrode_fd");
    let q_lo = probe(&j, 1, "q_electrode_fd");
    // measured: 3.1e-3 relative (a·Δx = 0.16; (a·Δx)²/8 = 3.0e-3, second order)
    assert!((q_hi / exact - 1.0).abs() < 5e-3, "{q_hi} vs {exact}");
    // The electrode at −V/2 carries the opposite charge.
    assert!((q_lo / -exact - 1.0).abs() < 5e-3, "{q_lo} vs {}", -exact);
    // Uniform electrodes, Eq (39) coupling: the FD moment vanishes by symmetry.
    assert!(probe(&j, 0, "moment_fd").abs() < 1e-12 * exact.abs());
    // A probe after t_end has the model's keys only (checked above).
    assert!(j["probes"][2]["values"].get("phi_fd").is_none());
}

/// Verification family with U1 alone (Ψ = 0), which solves Eq (16): the FD's
/// electrode charge and moment converge to the model's.
#[test]
fn probes_verification_q_electrode_and_moment_fd_match_model() {
    let json = r#"{"name": "v", "stages": ["fd"],
        "params": {"h": 1e-4, "W": 2e-4, "L": 4e-4, "C_minus": 1e-3},
        "input": {"kind": "constant", "value": 1.0},
        "model": {"z_factor": "corner_consistent"},
        "fd": {"boundary": "verification", "grids": [[32, 16, 32]], "scheme": "backward_euler",
               "dt": 1000000.0, "t_end": 3000000.0, "manufactured": false},
        "probes": [{"name": "c", "x": 5e-5, "y": 1e-4, "z": 2e-4, "t": 3000000.0}]}"#;
    let (scene, j) = run(json);
    keys_as_declared(&scene, &j);
    let (qf, qm) = (
        probe(&j, 0, "q_electrode_fd"),
        probe(&j, 0, "q_electrode_model"),
    );
    let (mf, mm) = (probe(&j, 0, "moment_fd"), probe(&j, 0, "moment_model"));
    // measured on 32×16×32 cells (a·Δx = 0.33): q 1.4e-2, moment 1.7e-2 relative
    assert!((qf / qm - 1.0).abs() < 3e-2, "q: {qf} vs {qm}");
    assert!((mf / mm - 1.0).abs() < 3e-2, "moment: {mf} vs {mm}");
}

/// The series stage fills the model's keys; the declared list matches.
#[test]
fn probes_model_keys_as_declared_for_series_stage() {
    let json = r#"{"name": "s", "stages": ["series"],
        "series": {"harmonics": [1, 2], "reference_harmonics": 4, "grid": [4, 4, 4]},
        "probes": [{"name": "c", "x": 0.0, "y": 1e-3, "z": 1e-2, "t": 0.5}]}"#;
    let (scene, j) = run(json);
    keys_as_declared(&scene, &j);
}
