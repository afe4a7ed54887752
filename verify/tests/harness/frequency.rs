//! The `frequency` stage on the default scene
//! `verify/scenes/frequency-response.json`: rows for every source at the six
//! decades, FD against exact within the scene's limit, the exact low-frequency
//! limit R0 + 1/(iωC), the model's −90° phase, and the report's exact keys.

use approx::assert_abs_diff_eq;
use std::collections::BTreeSet;
use std::sync::OnceLock;

use crate::reliability_common::{fresh_dir, root};
use ipmc3d_verify::scene::{load_scene, run_scene, SceneOutcome};

/// The default scene, run once for every test here.
fn outcome() -> &'static (SceneOutcome, serde_json::Value) {
    static RUN: OnceLock<(SceneOutcome, serde_json::Value)> = OnceLock::new();
    RUN.get_or_init(|| {
        let file = root().join("verify/scenes/frequency-response.json");
        let scene = load_scene(&file, false).unwrap();
        let out = run_scene(&scene, &fresh_dir("frequency"), &|_| {}).unwrap();
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&out.report_file).unwrap()).unwrap();
        (out, json)
    })
}

fn check(name: &str) -> (f64, Option<f64>, bool) {
    let c = outcome()
        .0
        .report
        .checks
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no check {name}"));
    (c.value.unwrap(), c.limit, c.pass)
}

const DECADES: [f64; 6] = [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0];

#[test]
fn frequency_rows_every_source_at_the_decades() {
    let rows = &outcome().0.report.frequency_response;
    for src in ["exact", "fd", "model"] {
        for f in DECADES {
            let n = rows
                .iter()
                .filter(|r| r.source == src && r.f_hz == f)
                .count();
            assert_eq!(n, 1, "{src} at {f} Hz");
        }
        assert_eq!(rows.iter().filter(|r| r.source == src).count(), 61);
    }
    assert!(
        outcome().0.report.all_pass(),
        "{:#?}",
        outcome().0.report.checks
    );
}

#[test]
fn frequency_fd_matches_exact_within_scene_limit() {
    let (v, limit, pass) = check("frequency_fd_vs_exact_z_rel_max");
    let limit = limit.unwrap();
    assert!(pass && v <= limit, "{v:e} > {limit:e}");
    // Independently from the rows: every frequency, |Z| and phase.
    let rows = &outcome().0.report.frequency_response;
    for e in rows.iter().filter(|r| r.source == "exact") {
        let fd = rows
            .iter()
            .find(|r| r.source == "fd" && r.f_hz == e.f_hz)
            .unwrap();
        assert!(
            (fd.z_abs_ohm / e.z_abs_ohm - 1.0).abs() <= limit,
            "{}",
            e.f_hz
        );
        assert_abs_diff_eq!(
            fd.z_phase_deg,
            e.z_phase_deg,
            epsilon = limit.to_degrees() + 1e-12
        );
    }
}

#[test]
fn frequency_exact_low_f_is_r_plus_capacitor() {
    let (v, limit, pass) = check("frequency_low_f_rc_rel");
    assert!(pass && v <= limit.unwrap(), "{v:e}");
    let rows = &outcome().0.report.frequency_response;
    let low = rows.iter().find(|r| r.source == "exact").unwrap();
    assert_eq!(low.f_hz, 1e-3);
    // Capacitive: the phase is within 0.1° of −90° at 1 mHz (ωτ ≈ 9e-4).
    assert!((low.z_phase_deg + 90.0).abs() < 0.1, "{}", low.z_phase_deg);
    let (tau, _, _) = check("frequency_rc_time_s");
    assert!((tau - 0.14757).abs() < 1e-4, "{tau}");
    let (rel, _, pass) = check("frequency_rc_time_pole_vs_rc_rel");
    assert!(pass && rel < 1e-3, "{rel:e}");
}

#[test]
fn frequency_model_phase_is_minus_90() {
    let rows = &outcome().0.report.frequency_response;
    let model: Vec<_> = rows.iter().filter(|r| r.source == "model").collect();
    assert_eq!(model.len(), 61);
    for r in model {
        assert!(
            (r.z_phase_deg + 90.0).abs() < 1e-9,
            "{} Hz: {}",
            r.f_hz,
            r.z_phase_deg
        );
        assert!(r.tip_phase_deg.abs() < 1e-9 || (r.tip_phase_deg.abs() - 180.0).abs() < 1e-9);
    }
}

#[test]
fn frequency_report_keys_exact() {
    let json = &outcome().1;
    let rows = json["frequency_response"].as_array().unwrap();
    assert_eq!(rows.len(), 3 * 61);
    let want: BTreeSet<&str> = [
        "source",
        "f_hz",
        "z_abs_ohm",
        "z_phase_deg",
        "q_abs",
        "tip_abs_m",
        "tip_phase_deg",
    ]
    .into();
    for r in rows {
        let keys: BTreeSet<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(keys, want);
    }
    for plot in [
        "bode_impedance_abs.png",
        "bode_impedance_phase.png",
        "bode_tip_abs.png",
        "bode_tip_phase.png",
    ] {
        assert!(json["plots"].as_array().unwrap().iter().any(|p| p == plot));
        assert!(outcome().0.dir.join(plot).is_file(), "{plot}");
    }
    assert!(json["resources"]["frequency"]["seconds"].is_number());
}
