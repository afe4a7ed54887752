//! The `validity` block and the `linear_validity` check: a
//! negative linear concentration fails unless the scene declares it; a
//! declaration that does not come true fails too.

use std::path::Path;

use ipmc3d_verify::report::Report;
use ipmc3d_verify::scene::{load_scene, run_scene};

use super::reliability_common::{fresh_dir, root, run};

/// A series-only scene at Table 1 values (cheap: one harmonic, 4³ grid).
fn scene_json(input: &str, validity: &str) -> String {
    format!(
        r#"{{"name": "validity-probe", "stages": ["series"], "params": {{"harmonics": 1}},
            "input": {input},
            "series": {{"harmonics": [1, 2], "reference_harmonics": 4, "grid": [4, 4, 4]}}
            {validity}}}"#
    )
}

fn run_json(json: &str) -> Report {
    let dir = fresh_dir("validity");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scene.json");
    std::fs::write(&file, json).unwrap();
    let scene = load_scene(&file, false).unwrap();
    let outcome = run_scene(&scene, &dir.join("out"), &|_| {}).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    outcome.report
}

fn linear_validity(r: &Report) -> Option<&ipmc3d_verify::report::Check> {
    r.checks.iter().find(|c| c.name == "linear_validity")
}

const SINE_2V3: &str = r#"{"kind": "sine", "amplitude": 2.3, "frequency": 0.16}"#;
const DECLARED: &str = r#", "validity": {"expect_invalid": true, "reason": "test"}"#;

#[test]
fn validity_negative_concentration_fails_when_undeclared() {
    let r = run_json(&scene_json(SINE_2V3, ""));
    let v = &r.validity;
    // 2.3 V / (RT/F) with RT/F = 8.314·298.15/96485 ≈ 25.26 mV (Table 1).
    approx::assert_relative_eq!(v.v_over_vt, 2.3 / v.thermal_voltage, max_relative = 1e-15);
    assert!((v.v_over_vt - 91.07).abs() < 0.01, "{}", v.v_over_vt);
    assert!(!v.linear_valid);
    let c = v.c_plus_min.unwrap();
    // The linear Debye layer at 2.3 V has C⁺ ≈ C⁻(1 − V/(2 V_T)·a h coth …):
    // tens of thousands of mol/m³ below zero (the committed table1-physical
    // probe alone is −7.5e3).
    assert!(c < -1e4, "{c}");
    let at = v.c_plus_min_at.as_ref().unwrap();
    assert_eq!(
        (at.scene.as_str(), at.stage.as_str(), at.source.as_str()),
        ("validity-probe", "series", "model")
    );
    // The extreme of the layer is on an electrode face, at the sine's peak.
    assert!((at.x.abs() - 88.9e-6).abs() < 1e-12, "{}", at.x);
    assert!(!v.reasons.is_empty() && v.reasons[0].contains("negative concentration"));
    let check = linear_validity(&r).unwrap();
    assert!(!check.pass);
    assert_eq!(check.value, v.c_plus_min);
    assert!(check.note.contains("outside validity"), "{}", check.note);
    assert!(!r.all_pass());
}

#[test]
fn validity_declared_invalid_passes() {
    let r = run_json(&scene_json(SINE_2V3, DECLARED));
    assert!(r.validity.expect_invalid && !r.validity.linear_valid);
    let check = linear_validity(&r).unwrap();
    assert!(check.pass, "{}", check.note);
    assert!(check.note.contains("as the scene declares (test)"));
}

#[test]
fn validity_small_voltage_valid_and_stale_declaration_fails() {
    // 1 mV ≈ 0.04 RT/F: the linear C⁺ stays positive (it turns negative above
    // 2RT/F ≈ 50 mV, the `linearisation` scene's crossing).
    let input = r#"{"kind": "constant", "value": 0.001}"#;
    let r = run_json(&scene_json(input, ""));
    let v = &r.validity;
    assert!(v.linear_valid && v.reasons.is_empty());
    assert!((v.v_over_vt - 0.0396).abs() < 1e-4, "{}", v.v_over_vt);
    let c = v.c_plus_min.unwrap();
    assert!(c > 0.0 && c < 1200.0, "{c}");
    assert!(linear_validity(&r).unwrap().pass);
    let stale = run_json(&scene_json(input, DECLARED));
    let check = linear_validity(&stale).unwrap();
    assert!(
        !check.pass && check.note.contains("stale"),
        "{}",
        check.note
    );
}

#[test]
fn validity_beam_only_scene_has_regime_but_no_check() {
    let json = r#"{"name": "validity-beam", "stages": ["beam"],
        "input": {"kind": "sine", "amplitude": 2.3, "frequency": 0.16},
        "beam": {"cases": [{"kind": "uniform_moment", "kappa_l": [0.5]}]}}"#;
    let r = run_json(json);
    assert!(linear_validity(&r).is_none());
    assert!(r.validity.c_plus_min.is_none() && r.validity.linear_valid);
    assert!(r.validity.warnings.is_empty());
}

#[test]
fn validity_summary_prints_one_line_per_invalid_scene() {
    let dir = fresh_dir("validity-cli");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.json");
    std::fs::write(&file, scene_json(SINE_2V3, "")).unwrap();
    let out = run(&[
        "--scene".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        dir.join("out").as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("validity-probe: linear theory outside validity"))
        .collect();
    assert_eq!(lines.len(), 1, "{text}");
    assert!(lines[0].contains("|V|/(RT/F) = 91.0") && lines[0].contains("C⁺ min = -"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = root();
}

#[test]
fn validity_every_shipped_linear_scene_declares_or_is_valid() {
    // Every default report states the regime; the committed ones carry it.
    for e in std::fs::read_dir(root().join("results")).unwrap() {
        let report = e.unwrap().path().join("report.json");
        if !Path::new(&report).exists() {
            continue;
        }
        let r: Report = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        assert!(r.validity.thermal_voltage > 0.0, "{}", report.display());
        if let Some(c) = linear_validity(&r) {
            assert!(c.pass, "{}: {}", report.display(), c.note);
        }
    }
}
