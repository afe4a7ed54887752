//! The scene option `coupling`: absent = the paper's Eq (39)
//! coupling (today's numbers); `charge_eigenstress` drives the beam's
//! trajectory with M = α0∬xρ dA, linear in α0. (Its refusals are bad scenes:
//! `coupling_*.json` in `verify/tests/bad_scenes/`.)

use crate::reliability_common::{check_value, fresh_dir};

use ipmc3d_verify::scene::{load_scene, run_scene};

/// The peak tip of a beam-trajectory scene with `coupling` (JSON or none).
fn peak_tip(tag: &str, coupling: Option<serde_json::Value>) -> f64 {
    let mut scene = serde_json::json!({
        "name": format!("coupling-{tag}"),
        "stages": ["beam"],
        "params": {"harmonics": 1},
        "model": {"preset": "corrected"},
        "input": {"kind": "sine", "amplitude": 2.3, "frequency": 0.16},
        "beam": {"cases": [{"kind": "trajectory", "times": [0.5, 1.0, 1.5, 2.0]}]}
    });
    if let Some(c) = coupling {
        scene["coupling"] = c;
    }
    let dir = fresh_dir(&format!("coupling-{tag}"));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scene.json");
    std::fs::write(&file, scene.to_string()).unwrap();
    let s = load_scene(&file, false).unwrap();
    let o = run_scene(&s, &dir.join("out"), &|_| {}).unwrap();
    let text = std::fs::read_to_string(&o.report_file).unwrap();
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    check_value(&r, "beam_trajectory_sine_peak_tip_eq51")
}

/// Seen: paper 3.3764e-7 m (the corrected model, sampled at 4 times);
/// charge eigenstress 1.42239e-6 m at α0 = 1e-4 Pa·m³/C, 2.84478e-6 m at 2e-4.
#[test]
fn coupling_option_default_is_paper_and_eigenstress_tip_linear_in_alpha0() {
    let default = peak_tip("default", None);
    let paper = peak_tip("paper", Some(serde_json::json!({"kind": "paper_eq39"})));
    assert_eq!(default, paper);
    assert!(paper > 3.2e-7 && paper < 3.5e-7, "{paper}");
    let eig = |a0: f64| {
        peak_tip(
            &format!("eig{}", (a0 * 1e4).round()),
            Some(serde_json::json!({"kind": "charge_eigenstress", "alpha0": a0})),
        )
    };
    let (a, b) = (eig(1e-4), eig(2e-4));
    println!("paper {paper:.5e} m; eigenstress {a:.5e} m (α0 = 1e-4), {b:.5e} m (2e-4)");
    // κL ≈ 1e-4 here: the elastica is linear to ~(κL)² ≪ 1e-6.
    assert!((b / a - 2.0).abs() < 1e-6, "{a} {b}");
    assert!(a > 3.0 * paper, "{a} vs {paper}");
}
