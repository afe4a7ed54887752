//! The `linearisation` stage on its default scene: the report's top-level
//! `linearisation` rows carry exactly the interface keys, and the checks hold
//! (nonlinear PNP vs Eq 12 at Table 1 values).
//!
//! Seen (3200 cells): q ratio at 2.3 V 0.28728, small-V rate 1.9999,
//! min C⁺ 3.7e-47 mol/m³, equilibrium rel 5.8e-6, linear C⁺ < 0 above 50.5 mV.

use crate::reliability_common::{check_value, fresh_dir, root};
use approx::assert_abs_diff_eq;
use approx::assert_relative_eq;

use ipmc3d_verify::scene::{load_scene, run_scene};

const ROW_KEYS: [&str; 9] = [
    "V",
    "q_nonlinear",
    "q_linear",
    "c_plus_min",
    "c_plus_max",
    "moment_nonlinear",
    "moment_linear",
    "tip_nonlinear_m",
    "tip_linear_m",
];

#[test]
fn linearisation_default_scene_rows_keys_ratio_rate_positivity() {
    let file = root().join("verify/scenes/linearisation.json");
    let scene = load_scene(&file, false).unwrap();
    let out = fresh_dir("linz");
    let o = run_scene(&scene, &out, &|_| {}).unwrap();
    assert!(o.report.all_pass(), "{:?}", o.report.checks);
    let text = std::fs::read_to_string(&o.report_file).unwrap();
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = r["linearisation"].as_array().unwrap();
    assert_eq!(rows.len(), ipmc3d::pnp::sweep_voltages().len());
    for row in rows {
        let mut keys: Vec<&str> = row
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        keys.sort_unstable();
        let mut want = ROW_KEYS.to_vec();
        want.sort_unstable();
        assert_eq!(keys, want);
        assert!(row["c_plus_min"].as_f64().unwrap() > 0.0, "{row}");
    }
    let ratio = check_value(&r, "linearisation_q_ratio_at_2_3v");
    assert!((ratio / 0.287 - 1.0).abs() <= 0.01, "ratio {ratio}");
    let row = rows
        .iter()
        .find(|row| (row["V"].as_f64().unwrap() - 2.3).abs() < 1e-12)
        .unwrap();
    let q = row["q_nonlinear"].as_f64().unwrap() / row["q_linear"].as_f64().unwrap();
    assert_abs_diff_eq!(q / ratio, 1.0, epsilon = 1e-12);
    let rate = check_value(&r, "linearisation_small_v_rate");
    // README quotes 2.00 (observed 1.99990): pinned to 1 %.
    assert_relative_eq!(rate, 2.0, max_relative = 0.01);
    assert!(check_value(&r, "linearisation_c_plus_min_positive") > 0.0);
    // README quotes 5.8e-6 (observed 5.789e-6): pinned to 1 %.
    assert_relative_eq!(
        check_value(&r, "linearisation_equilibrium_rel"),
        5.8e-6,
        max_relative = 0.01
    );
    let cross = check_value(&r, "linearisation_linear_c_plus_negative_above_v");
    let p = &scene.params;
    let vt = p.gas_constant * p.temperature / p.faraday;
    assert!((cross / (2.0 * vt) - 1.0).abs() < 0.01, "crossing {cross}");
    for plot in ["linearisation_ratio.png", "linearisation_step.png"] {
        assert!(o.dir.join(plot).exists(), "{plot}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
