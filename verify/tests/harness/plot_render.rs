//! Every plot kind renders a valid PNG of the requested size, and
//! degenerate inputs give a rendered "no data" page or a clear error —
//! never a panic, never a partial file.

use std::path::{Path, PathBuf};

use ipmc3d_verify::plot::*;
use ipmc3d_verify::Error;

/// A fresh directory, removed when dropped unless `IPMC3D_KEEP_PLOTS` is
/// set (then the PNGs stay in the system temp dir for viewing).
struct TestDir(PathBuf);

impl std::ops::Deref for TestDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        if std::env::var_os("IPMC3D_KEEP_PLOTS").is_none() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn dir(name: &str) -> TestDir {
    let d = std::env::temp_dir().join(format!("ipmc3d-plot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    TestDir(d)
}

/// Asserts `p` is a PNG (signature, IHDR size) of at least `min_bytes`,
/// and that no temporary file is left beside it.
fn assert_png(p: &Path, size: (u32, u32), min_bytes: usize) {
    assert_png_file(p, size, min_bytes);
    assert_no_temps(p.parent().unwrap());
}

/// Asserts `p` is a PNG (signature, IHDR size) of at least `min_bytes`.
fn assert_png_file(p: &Path, size: (u32, u32), min_bytes: usize) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        p.display()
    );
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    assert_eq!((w, h), size);
    // A white 1000×700 page compresses to ~3 KB; text and data make it
    // tens of KB (samples measured 50–105 KB), a "no data" page ~10 KB.
    assert!(
        b.len() >= min_bytes,
        "{}: only {} bytes",
        p.display(),
        b.len()
    );
}

/// Asserts no hidden (temporary) file is in `dir`.
fn assert_no_temps(dir: &Path) {
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temp files left: {leftovers:?}");
}

fn plot_message(e: Error) -> String {
    match e {
        Error::Plot { message, .. } => message,
        e => panic!("expected Error::Plot, got {e:?}"),
    }
}

fn log_lines(series: Vec<LineSeries>) -> LinesSpec {
    LinesSpec {
        title: "t".into(),
        x_label: "N".into(),
        y_label: "error [V]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        ..Default::default()
    }
}

#[test]
fn lines_render_png_with_reference_slopes() {
    let d = dir("lines");
    let h = vec![4e-6, 2e-6, 1e-6];
    let e: Vec<f64> = h.iter().map(|h| 3e8 * h * h).collect();
    let mut spec = log_lines(vec![LineSeries::new("L∞", h.clone(), e.clone())]);
    spec.reference_slopes = vec![ReferenceSlope {
        order: 2.0,
        anchor_x: h[0],
        anchor_y: e[0],
    }];
    let p = d.join("order.png");
    lines(&p, &spec).unwrap();
    assert_png(&p, DEFAULT_SIZE, 20_000);
    spec.size = Some((640, 480));
    lines(&p, &spec).unwrap();
    assert_png(&p, (640, 480), 10_000);
}

#[test]
fn lines_degenerate_inputs_render_without_panic() {
    let d = dir("lines-degenerate");
    let cases: Vec<(&str, Vec<LineSeries>)> = vec![
        ("empty", vec![]),
        ("empty_series", vec![LineSeries::new("a", vec![], vec![])]),
        (
            "single_point",
            vec![LineSeries::new("a", vec![3.0], vec![1e-5])],
        ),
        (
            "all_nan",
            vec![LineSeries::new(
                "a",
                vec![1.0, 2.0],
                vec![f64::NAN, f64::NAN],
            )],
        ),
        (
            "zero_negative_on_log",
            vec![LineSeries::new(
                "a",
                vec![1.0, 2.0, 3.0, 4.0],
                vec![0.0, -1.0, 1e-3, 1e-4],
            )],
        ),
        (
            "huge_range",
            vec![LineSeries::new(
                "a",
                vec![1.0, 2.0, 3.0],
                vec![1e-16, 1e-7, 1e3],
            )],
        ),
        (
            "constant",
            vec![LineSeries::new("a", vec![1.0, 2.0, 3.0], vec![5e-3; 3])],
        ),
        (
            "inf_x",
            vec![LineSeries::new(
                "a",
                vec![f64::INFINITY, 1.0, 2.0],
                vec![1.0, 2.0, 3.0],
            )],
        ),
        (
            "extreme_linear",
            vec![LineSeries::new(
                "a",
                vec![-1e308, 1e308],
                vec![1e308, -1e308],
            )],
        ),
        (
            "tiny_values",
            vec![LineSeries::new(
                "a",
                vec![1e-300, 2e-300],
                vec![1e-300, 1e-290],
            )],
        ),
    ];
    for (name, series) in cases {
        let p = d.join(format!("{name}_log.png"));
        lines(&p, &log_lines(series.clone())).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_png(&p, DEFAULT_SIZE, 5_000);
        let mut lin = log_lines(series);
        lin.x_scale = Scale::Linear;
        lin.y_scale = Scale::Linear;
        let p = d.join(format!("{name}_lin.png"));
        lines(&p, &lin).unwrap_or_else(|e| panic!("{name} (linear): {e}"));
        assert_png(&p, DEFAULT_SIZE, 5_000);
    }
}

#[test]
fn lines_length_mismatch_is_error_naming_series_and_writes_nothing() {
    let d = dir("lines-mismatch");
    let p = d.join("bad.png");
    let spec = log_lines(vec![LineSeries::new("L2", vec![1.0; 5], vec![1.0; 4])]);
    let m = plot_message(lines(&p, &spec).unwrap_err());
    assert_eq!(m, "series `L2`: x has 5 values, y has 4");
    assert_eq!(std::fs::read_dir(&*d).unwrap().count(), 0);
}

#[test]
fn plot_size_out_of_range_is_error() {
    let d = dir("size");
    let mut spec = log_lines(vec![]);
    spec.size = Some((10, 10));
    let m = plot_message(lines(&d.join("s.png"), &spec).unwrap_err());
    assert!(m.contains("10×10"), "{m}");
}

fn heat(x: Vec<f64>, y: Vec<f64>, values: Vec<f64>) -> HeatmapSpec {
    HeatmapSpec {
        title: "error map".into(),
        x_label: "x [µm]".into(),
        y_label: "z [mm]".into(),
        value_label: "|Δφ| [V]".into(),
        x_unit: 1e6,
        y_unit: 1e3,
        x,
        y,
        values,
        ..Default::default()
    }
}

#[test]
fn heatmap_renders_graded_grid_png() {
    let d = dir("heat");
    let x: Vec<f64> = (0..20)
        .map(|i| 1e-4 * (f64::from(i) / 19.0).powi(2))
        .collect();
    let y: Vec<f64> = (0..10).map(|j| 1e-3 * f64::from(j)).collect();
    let v: Vec<f64> = (0..200)
        .map(|k| 10f64.powf(-16.0 + 19.0 * f64::from(k) / 199.0))
        .collect();
    let p = d.join("map.png");
    heatmap(&p, &heat(x, y, v)).unwrap();
    assert_png(&p, DEFAULT_SIZE, 20_000);
}

#[test]
fn heatmap_degenerate_inputs_render_without_panic() {
    let d = dir("heat-degenerate");
    let nan_zero = vec![0.0, f64::NAN, -1.0, f64::INFINITY];
    let cases = vec![
        ("empty", heat(vec![], vec![], vec![])),
        ("single_cell", heat(vec![1e-5], vec![2e-3], vec![1e-7])),
        (
            "all_zero",
            heat(vec![0.0, 1e-5], vec![0.0, 1e-3], vec![0.0; 4]),
        ),
        (
            "nan_zero_negative",
            heat(vec![0.0, 1e-5], vec![0.0, 1e-3], nan_zero),
        ),
        (
            "constant",
            heat(vec![0.0, 1e-5], vec![0.0, 1e-3], vec![3e-4; 4]),
        ),
        (
            "huge_range",
            heat(
                vec![0.0, 1e-5],
                vec![0.0, 1e-3],
                vec![1e-300, 1e-16, 1.0, 1e3],
            ),
        ),
    ];
    for (name, spec) in cases {
        let p = d.join(format!("{name}.png"));
        heatmap(&p, &spec).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_png(&p, DEFAULT_SIZE, 5_000);
    }
}

#[test]
fn heatmap_window_zooms_or_says_no_data() {
    let d = dir("heat-window");
    let x: Vec<f64> = (0..50)
        .map(|i| 1e-4 * (f64::from(i) / 49.0).powi(3))
        .collect();
    let y = vec![0.0, 1e-3];
    let v: Vec<f64> = (0..100).map(|k| 1e-9 * f64::from(k + 1)).collect();
    let mut s = heat(x, y, v);
    s.x_window = Some((0.0, 1e-6));
    let p = d.join("zoom.png");
    heatmap(&p, &s).unwrap();
    assert_png(&p, DEFAULT_SIZE, 15_000);
    s.x_window = Some((1.0, 2.0)); // beyond the grid
    let p = d.join("outside.png");
    heatmap(&p, &s).unwrap();
    assert_png(&p, DEFAULT_SIZE, 5_000);
    s.x_window = Some((2.0, 1.0));
    let m = plot_message(heatmap(&d.join("bad.png"), &s).unwrap_err());
    assert!(m.contains("x_window (2, 1)"), "{m}");
}

#[test]
fn heatmap_bad_inputs_are_clear_errors() {
    let d = dir("heat-bad");
    let p = d.join("bad.png");
    let m =
        plot_message(heatmap(&p, &heat(vec![0.0, 1.0, 1.0], vec![0.0], vec![1.0; 3])).unwrap_err());
    assert!(
        m.contains("x[2] = 1 ≤ x[1] = 1") && m.contains("increase strictly"),
        "{m}"
    );
    let m =
        plot_message(heatmap(&p, &heat(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0; 3])).unwrap_err());
    assert_eq!(m, "3 values for a 2×2 grid: need x.len()·y.len()");
    let m =
        plot_message(heatmap(&p, &heat(vec![0.0, f64::NAN], vec![0.0], vec![1.0; 2])).unwrap_err());
    assert!(m.contains("x[1] = NaN"), "{m}");
    let mut s = heat(vec![0.0, 1.0], vec![0.0], vec![1.0; 2]);
    s.log_range = Some((1.0, 0.1));
    assert!(plot_message(heatmap(&p, &s).unwrap_err()).contains("log_range"));
    s.log_range = None;
    s.x_unit = 0.0;
    assert!(plot_message(heatmap(&p, &s).unwrap_err()).contains("x_unit = 0"));
    assert_eq!(
        std::fs::read_dir(&*d).unwrap().count(),
        0,
        "nothing written on error"
    );
}

#[test]
fn pareto_renders_and_front_is_non_dominated() {
    let d = dir("pareto");
    let pts: Vec<ParetoPoint> = [
        ("A", "1", 1e-3, 1e-2),
        ("A", "2", 1e-2, 1e-4),
        ("A", "3", 2e-2, 1e-3),
        ("B", "x", 5e-3, 3e-3),
    ]
    .iter()
    .map(|(m, s, t, e)| ParetoPoint {
        method: m.to_string(),
        setting: s.to_string(),
        seconds: *t,
        error: *e,
    })
    .collect();
    let p = d.join("p.png");
    pareto(
        &p,
        &ParetoSpec {
            title: "t".into(),
            y_label: "e".into(),
            points: pts,
            ..Default::default()
        },
    )
    .unwrap();
    assert_png(&p, DEFAULT_SIZE, 20_000);
    // (2e-2, 1e-3) is slower and less accurate than (1e-2, 1e-4): dominated.
    assert_eq!(
        pareto_front(&[(1e-3, 1e-2), (1e-2, 1e-4), (2e-2, 1e-3)]),
        vec![0, 1]
    );
    assert_eq!(pareto_front(&[]), Vec::<usize>::new());
    // Ties in time: only the more accurate one.
    assert_eq!(pareto_front(&[(1.0, 2.0), (1.0, 1.0)]), vec![1]);
}

#[test]
fn pareto_degenerate_inputs_render_without_panic() {
    let d = dir("pareto-degenerate");
    let bad = |t: f64, e: f64| ParetoPoint {
        method: "m".into(),
        setting: "s".into(),
        seconds: t,
        error: e,
    };
    for (name, points) in [
        ("empty", vec![]),
        (
            "all_invalid",
            vec![bad(0.0, 1.0), bad(1.0, f64::NAN), bad(-1.0, 1.0)],
        ),
        ("single", vec![bad(1.0, 1e-3)]),
        ("huge_range", vec![bad(1e-9, 1e-16), bad(1e4, 1e3)]),
    ] {
        let p = d.join(format!("{name}.png"));
        pareto(
            &p,
            &ParetoSpec {
                points,
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_png(&p, DEFAULT_SIZE, 5_000);
    }
}

#[test]
fn stability_renders_with_and_without_sign_panel() {
    let d = dir("stab");
    let kdt: Vec<f64> = (0..=40)
        .map(|i| 10f64.powf(-2.0 + 0.2 * f64::from(i)))
        .collect();
    let cn: Vec<f64> = kdt
        .iter()
        .map(|z| (1.0 - z / 2.0) / (1.0 + z / 2.0))
        .collect();
    let be: Vec<f64> = kdt.iter().map(|z| 1.0 / (1.0 + z)).collect();
    for show_sign in [false, true] {
        let spec = StabilitySpec {
            title: "s".into(),
            curves: vec![
                StabilityCurve {
                    scheme: "CN".into(),
                    k_dt: kdt.clone(),
                    g: cn.clone(),
                },
                StabilityCurve {
                    scheme: "BE".into(),
                    k_dt: kdt.clone(),
                    g: be.clone(),
                },
            ],
            show_sign,
            ..Default::default()
        };
        let p = d.join(format!("s{show_sign}.png"));
        stability(&p, &spec).unwrap();
        assert_png(&p, DEFAULT_SIZE, 20_000);
    }
}

#[test]
fn stability_degenerate_inputs_render_or_error_clearly() {
    let d = dir("stab-degenerate");
    let c = |k: Vec<f64>, g: Vec<f64>| StabilitySpec {
        curves: vec![StabilityCurve {
            scheme: "X".into(),
            k_dt: k,
            g,
        }],
        show_sign: true,
        ..Default::default()
    };
    for (name, spec) in [
        ("empty", StabilitySpec::default()),
        ("all_zero_g", c(vec![1.0, 2.0], vec![0.0, 0.0])),
        ("nan", c(vec![1.0, f64::NAN, 0.0], vec![f64::NAN, 1.0, 0.5])),
        ("explosive", c(vec![1e-2, 1e6], vec![1.0, -1e300])),
    ] {
        let p = d.join(format!("{name}.png"));
        stability(&p, &spec).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_png(&p, DEFAULT_SIZE, 5_000);
    }
    let m = plot_message(stability(&d.join("bad.png"), &c(vec![1.0], vec![])).unwrap_err());
    assert_eq!(m, "scheme `X`: k_dt has 1 values, g has 0");
}

#[test]
fn plot_encoder_failure_leaves_no_partial_file() {
    // Drawing succeeds, then encoding fails (no encoder for `.xyz`): the
    // error must surface and neither the target nor the temp may remain.
    let d = dir("encode-fail");
    let spec = log_lines(vec![LineSeries::new("a", vec![1.0, 2.0], vec![1.0, 0.5])]);
    let e = lines(&d.join("plot.xyz"), &spec).unwrap_err();
    assert!(matches!(e, Error::Plot { .. }), "{e:?}");
    assert_eq!(std::fs::read_dir(&*d).unwrap().count(), 0);
}

#[test]
fn plots_render_concurrently_from_threads() {
    // The font is registered once (OnceLock) however many threads plot.
    let d = dir("threads");
    std::thread::scope(|s| {
        for k in 0..4 {
            let d = &d;
            s.spawn(move || {
                let x: Vec<f64> = (1..=10).map(f64::from).collect();
                let y: Vec<f64> = x.iter().map(|n| n.powi(-(k + 1))).collect();
                let p = d.join(format!("t{k}.png"));
                lines(&p, &log_lines(vec![LineSeries::new("e", x, y)])).unwrap();
                // Other threads' temps may exist right now; checked after the scope.
                assert_png_file(&p, DEFAULT_SIZE, 20_000);
            });
        }
    });
    assert_eq!(std::fs::read_dir(&*d).unwrap().count(), 4);
    assert_no_temps(&d);
}

/// The zoomed error map of a graded grid: full map plus two Debye-length
/// panels at 1800×700, a bad zoom is a clear error, the max cell is named.
#[test]
fn heatmap_zoomed_renders_graded_grid_and_refuses_bad_zoom() {
    let d = dir("zoomed");
    // tanh-like grading toward both faces of [−1, 1], values peaked at the faces.
    let n = 41;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.5 * (2.0 * i as f64 / (n - 1) as f64 - 1.0)).tanh() / 2.5f64.tanh())
        .collect();
    let y: Vec<f64> = (0..9).map(|j| j as f64 / 8.0).collect();
    let values: Vec<f64> = y
        .iter()
        .flat_map(|_| x.iter().map(|&x| (-(1.0 - x.abs()) / 0.02).exp() + 1e-6))
        .collect();
    let spec = HeatmapSpec {
        title: "zoomed".into(),
        x_label: "x [m]".into(),
        y_label: "z [m]".into(),
        value_label: "|Δφ| [V]".into(),
        x: x.clone(),
        y,
        values,
        ..Default::default()
    };
    let zoom = ElectrodeZoom {
        length: 0.02,
        length_name: "λ_D".into(),
        electrodes: ["x = −h".into(), "x = +h".into()],
        range: (0.05, 50.0),
    };
    let p = d.join("zoomed.png");
    heatmap_zoomed(&p, &spec, &zoom).unwrap();
    assert_png(&p, (1800, 700), 10_000);
    let bad = ElectrodeZoom {
        range: (0.0, 1.0),
        ..zoom
    };
    let e = heatmap_zoomed(&d.join("bad.png"), &spec, &bad).unwrap_err();
    assert!(plot_message(e).contains("0 < lo < hi"));
    assert!(!d.join("bad.png").exists());
}
