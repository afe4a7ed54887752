//! The `validity` block and its checks `linear_validity` and
//! `mechanical_validity`: a negative linear concentration, or a tip beyond
//! 2 % surface strain, fails unless the scene declares it; a declaration
//! that does not come true fails too; a scene that computed nothing to judge
//! says `null`, not `true`.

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
    assert_eq!(v.linear_valid, Some(false));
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
    assert!(r.validity.expect_invalid && r.validity.linear_valid == Some(false));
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
    assert!(v.linear_valid == Some(true) && v.reasons.is_empty());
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

fn mechanical_validity(r: &Report) -> Option<&ipmc3d_verify::report::Check> {
    r.checks.iter().find(|c| c.name == "mechanical_validity")
}

/// A beam-only scene bending the Table 1 strip (h = 88.9 µm, L = 28 mm)
/// by uniform moments of the given κL.
fn beam_json(kappa_l: &str, validity: &str) -> String {
    format!(
        r#"{{"name": "validity-beam", "stages": ["beam"],
        "input": {{"kind": "sine", "amplitude": 2.3, "frequency": 0.16}},
        "beam": {{"cases": [{{"kind": "uniform_moment", "kappa_l": {kappa_l}}}]}}
        {validity}}}"#
    )
}

const MECH_DECLARED: &str =
    r#", "validity": {"expect_mechanically_invalid": true, "mechanical_reason": "test"}"#;

#[test]
fn validity_beam_only_scene_linear_null_no_linear_check() {
    let r = run_json(&beam_json("[0.5]", ""));
    assert!(linear_validity(&r).is_none());
    // Nothing computed a concentration: not computed, not "valid".
    assert!(r.validity.c_plus_min.is_none() && r.validity.linear_valid.is_none());
    assert!(r.validity.warnings.is_empty());
    // κL = 0.5 on the 28 mm strip: h·κ = 88.9e-6 · 0.5/0.028 = 1.5875e-3 ≤ 2 %.
    let m = &r.validity.mechanics;
    assert_eq!(m.mechanically_valid, Some(true));
    approx::assert_relative_eq!(
        m.max_surface_strain.unwrap(),
        88.9e-6 * 0.5 / 0.028,
        max_relative = 1e-12
    );
    approx::assert_relative_eq!(m.max_kappa_l.unwrap(), 0.5, max_relative = 1e-12);
    let c = mechanical_validity(&r).unwrap();
    assert!(c.pass, "{}", c.note);
    assert!(r
        .validity
        .regime
        .statement
        .contains("no Stern layer, no steric limit, no electrolysis"));
    assert!(r.validity.regime.stern.is_none() && r.validity.regime.steric.is_none());
}

#[test]
fn validity_tip_beyond_two_percent_fails_unless_declared() {
    // κL = 10: h·κ = 88.9e-6 · 10/0.028 = 3.175e-2 > 2 %.
    let r = run_json(&beam_json("[0.5, 10]", ""));
    let m = &r.validity.mechanics;
    assert_eq!(m.mechanically_valid, Some(false));
    approx::assert_relative_eq!(
        m.max_surface_strain.unwrap(),
        3.175e-2,
        max_relative = 1e-12
    );
    let at = m.at.as_ref().unwrap();
    assert_eq!(
        (at.stage.as_str(), at.source.as_str()),
        ("beam", "uniform_moment")
    );
    assert!(
        m.reasons[0].contains("κL = 1.0000e1 rad"),
        "{}",
        m.reasons[0]
    );
    let c = mechanical_validity(&r).unwrap();
    assert!(
        !c.pass && c.note.contains("expect_mechanically_invalid"),
        "{}",
        c.note
    );
    assert_eq!(c.value, m.max_surface_strain);
    assert!(!r.all_pass());
    let declared = run_json(&beam_json("[0.5, 10]", MECH_DECLARED));
    let c = mechanical_validity(&declared).unwrap();
    assert!(
        c.pass && c.note.contains("as the scene declares (test)"),
        "{}",
        c.note
    );
    // A declaration that does not come true is stale.
    let stale = run_json(&beam_json("[0.5]", MECH_DECLARED));
    let c = mechanical_validity(&stale).unwrap();
    assert!(!c.pass && c.note.contains("stale"), "{}", c.note);
}

#[test]
fn validity_paper_claims_samples_the_model_not_the_probes() {
    // Its probes sit where C⁺ = C⁻ = 1200 mol/m³; the model it evaluates at
    // 2.3 V has C⁺ far below zero on the electrode faces.
    let r: Report = serde_json::from_str(
        &std::fs::read_to_string(root().join("results/paper-claims/report.json")).unwrap(),
    )
    .unwrap();
    let v = &r.validity;
    assert_eq!(v.linear_valid, Some(false));
    assert!(v.c_plus_min.unwrap() < -1e4, "{:?}", v.c_plus_min);
    let at = v.c_plus_min_at.as_ref().unwrap();
    assert_eq!((at.stage.as_str(), at.source.as_str()), ("claims", "model"));
    assert!((at.x.abs() - 88.9e-6).abs() < 1e-12, "{}", at.x);
    assert!(linear_validity(&r).unwrap().pass);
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
        if let Some(c) = mechanical_validity(&r) {
            assert!(c.pass, "{}: {}", report.display(), c.note);
        }
        // No `true` without a sampled field; no verdict without a tip.
        assert_eq!(
            r.validity.linear_valid.is_some(),
            !r.validity.fields.is_empty(),
            "{}",
            report.display()
        );
        assert_eq!(
            r.validity.mechanics.mechanically_valid.is_some(),
            r.validity.mechanics.max_surface_strain.is_some(),
            "{}",
            report.display()
        );
    }
}
