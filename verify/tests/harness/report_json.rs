//! Report JSON: round trip, non-finite numbers refused with the quantity
//! named, and the check verdict logic.

use std::collections::BTreeMap;

use ipmc3d_verify::report::{Check, Comparison, ProbeResult, Report};
use ipmc3d_verify::Error;
use serde::Serialize;

fn sample() -> Report {
    let mut r = Report::new("series-vs-fd", "closed form vs FD on a resolvable box");
    r.push_check(Check::at_most("eq16_residual", 3.2e-11, 1e-9));
    r.push_check(Check::at_least("observed_order", 1.97, 1.9));
    r.push_check(Check::info("cn_ringing", -0.999));
    r.set_seconds("model", 0.125).unwrap();
    r.set_seconds("fd", 2.5).unwrap();
    r.add_plot("error_xz.png");
    r.add_series(
        "fd",
        "order",
        &serde_json::json!({"h": [1e-6, 5e-7], "err": [4e-4, 1e-4]}),
    )
    .unwrap();
    let mut values = BTreeMap::new();
    values.insert("phi_model".to_string(), 0.575);
    values.insert("phi_fd".to_string(), 0.57499);
    r.add_probe(
        "fd",
        ProbeResult {
            name: "mid".into(),
            x: 0.0,
            y: 1e-3,
            z: 5e-3,
            t: 1.0,
            values,
        },
    )
    .unwrap();
    r.set_params(&serde_json::json!({"d": 3.38e-11, "h": 88.9e-6}))
        .unwrap();
    r
}

#[test]
fn report_round_trip_preserves_every_field() {
    let r = sample();
    let dir = std::env::temp_dir().join(format!("ipmc3d-report-rt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = r.write(&dir).unwrap();
    assert_eq!(path, dir.join("report.json"));
    let text = std::fs::read_to_string(&path).unwrap();
    let back: Report = serde_json::from_str(&text).unwrap();
    assert_eq!(back, r);
    // Contract keys present at the top level.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "scene",
        "description",
        "checks",
        "seconds",
        "plots",
        "series",
        "probes",
        "errors",
        "params",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["checks"][0]["comparison"], "less_eq");
    assert_eq!(v["probes"][0]["values"]["phi_fd"], 0.57499);
    // Only report.json in the directory: no temp left.
    let n = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(n, 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn non_finite(e: Error) -> (String, String, f64) {
    match e {
        Error::Lib(ipmc3d::Error::NonFinite {
            stage,
            quantity,
            value,
        }) => (stage, quantity, value),
        e => panic!("expected NonFinite, got {e:?}"),
    }
}

#[derive(Serialize)]
struct Map2d {
    x: Vec<f64>,
    values: Vec<f64>,
}

#[test]
fn report_series_nan_refused_with_json_path() {
    let mut r = Report::new("s", "");
    let data = Map2d {
        x: vec![0.0, 1.0],
        values: vec![1e-3, 2e-3, 3e-3, f64::NAN],
    };
    let (stage, quantity, value) =
        non_finite(r.add_series("compare", "error_xz", &data).unwrap_err());
    assert_eq!(stage, "compare");
    assert_eq!(quantity, "error_xz.values[3]");
    assert!(value.is_nan());
    assert!(r.series.is_empty(), "nothing inserted on refusal");
    // Nested maps and a bare infinite number.
    let mut m = BTreeMap::new();
    m.insert("linf", vec![1.0, f64::NEG_INFINITY]);
    let (_, q, v) = non_finite(r.add_series("s", "trunc", &m).unwrap_err());
    assert_eq!((q.as_str(), v), ("trunc.linf[1]", f64::NEG_INFINITY));
    let (_, q, _) = non_finite(r.add_series("s", "scalar", &f64::INFINITY).unwrap_err());
    assert_eq!(q, "scalar");
}

#[test]
fn report_seconds_probe_params_non_finite_refused() {
    let mut r = Report::new("s", "");
    let (stage, q, _) = non_finite(r.set_seconds("fd", f64::NAN).unwrap_err());
    assert_eq!((stage.as_str(), q.as_str()), ("fd", "seconds"));
    assert!(r.set_seconds("fd", -1.0).is_err());
    let mut values = BTreeMap::new();
    values.insert("phi_fd".to_string(), f64::INFINITY);
    let p = ProbeResult {
        name: "tip".into(),
        x: 0.0,
        y: 0.0,
        z: 0.0,
        t: 0.0,
        values,
    };
    let (_, q, _) = non_finite(r.add_probe("fd", p).unwrap_err());
    assert_eq!(q, "probe tip.phi_fd");
    let p = ProbeResult {
        name: "tip".into(),
        x: f64::NAN,
        y: 0.0,
        z: 0.0,
        t: 0.0,
        values: BTreeMap::new(),
    };
    let (_, q, _) = non_finite(r.add_probe("fd", p).unwrap_err());
    assert_eq!(q, "probe tip.x");
    #[derive(Serialize)]
    struct P {
        young: f64,
    }
    let (_, q, _) = non_finite(r.set_params(&P { young: f64::NAN }).unwrap_err());
    assert_eq!(q, "params.young");
    assert!(r.probes.is_empty());
}

#[test]
fn report_hand_edited_nan_refused_at_write() {
    let mut r = sample();
    r.seconds.insert("beam".into(), f64::NAN); // bypasses set_seconds
    let dir = std::env::temp_dir().join(format!("ipmc3d-report-nan-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (_, q, _) = non_finite(r.write(&dir).unwrap_err());
    assert_eq!(q, "report.seconds.beam");
    assert!(!dir.join("report.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_pass_logic_at_limits_and_non_finite() {
    // Equality passes both ways (limits are inclusive).
    assert!(Check::at_most("a", 1e-9, 1e-9).pass);
    assert!(Check::at_least("a", 2.0, 2.0).pass);
    assert!(!Check::at_most("a", 1.0000001e-9, 1e-9).pass);
    assert!(!Check::at_least("a", 1.89, 1.9).pass);
    // A non-finite value is a failing check with value None and a note.
    let c = Check::at_most("eq16", f64::NAN, 1e-9);
    assert_eq!((c.value, c.limit, c.pass), (None, Some(1e-9), false));
    assert_eq!(c.note, "value is NaN");
    let c = Check::at_least("order", f64::INFINITY, 1.9);
    assert!(!c.pass && c.note == "value is +inf");
    let c = Check::at_most("x", 1.0, f64::NAN);
    assert!(!c.pass && c.limit.is_none() && c.note == "limit is NaN");
    // Info passes unless non-finite, and has no limit.
    assert!(Check::info("i", -3.0).pass);
    assert!(Check::info("i", -3.0).limit.is_none());
    assert!(!Check::info("i", f64::NEG_INFINITY).pass);
    assert_eq!(Check::info("i", 1.0).comparison, Comparison::Info);
    // A failing check serializes value null, not a silent NaN.
    let j = serde_json::to_value(Check::at_most("eq16", f64::NAN, 1e-9)).unwrap();
    assert!(j["value"].is_null() && j["pass"] == false);
    let e = Error::Lib(ipmc3d::Error::NoConvergence {
        solver: "pcg".into(),
        iterations: 500,
        residual: 1e-3,
        tolerance: 1e-10,
    });
    let c = Check::failed("poisson", Comparison::LessEq, Some(1e-10), &e);
    assert!(!c.pass && c.note.contains("500 iterations"));
    assert!(Check::holds("refused", true, "typed error").pass);
    assert_eq!(
        Check::at_most("a", 2.0, 1.0)
            .with_note("x")
            .with_note("y")
            .note,
        "x; y"
    );
    for c in Comparison::ALL {
        assert_eq!(serde_json::to_value(c).unwrap(), c.name());
    }
}

#[test]
fn report_all_pass_requires_passing_checks_and_no_stage_error() {
    let mut r = sample();
    assert!(r.all_pass());
    r.push_error("fd", &Error::invalid("dt", -1.0, "> 0"));
    assert!(!r.all_pass());
    let mut r = sample();
    r.push_check(Check::at_most("bad", 2.0, 1.0));
    assert!(!r.all_pass());
}

#[test]
fn report_series_takes_plot_specs_and_refuses_their_nan() {
    use ipmc3d_verify::plot::{HeatmapSpec, LineSeries, LinesSpec};
    let mut r = Report::new("s", "");
    let spec = LinesSpec {
        series: vec![LineSeries::new("L2", vec![1.0, 2.0], vec![1e-3, 2.5e-4])],
        ..Default::default()
    };
    r.add_series("model", "truncation", &spec).unwrap();
    assert_eq!(r.series["truncation"]["series"][0]["y"][1], 2.5e-4);
    assert_eq!(r.series["truncation"]["x_scale"], "linear");
    let map = HeatmapSpec {
        x: vec![0.0, 1.0],
        y: vec![0.0],
        values: vec![1e-6, f64::NAN],
        ..Default::default()
    };
    let (stage, q, _) = non_finite(r.add_series("compare", "error_xz", &map).unwrap_err());
    assert_eq!(
        (stage.as_str(), q.as_str()),
        ("compare", "error_xz.values[1]")
    );
}
