//! Sample figures for eyeballing (not part of the default run):
//! `cargo run --release -p ipmc3d-verify --example plot_samples`, then open
//! `/tmp/ipmc3d-plots/*.png`.

use std::path::PathBuf;

use ipmc3d_verify::plot::*;

fn out(name: &str) -> PathBuf {
    let d = PathBuf::from("/tmp/ipmc3d-plots");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn samples_lines() {
    let n: Vec<f64> = (1..=40).map(f64::from).collect();
    let l2: Vec<f64> = n.iter().map(|k| 3e-2 * k.powf(-2.0) + 1e-15).collect();
    let linf: Vec<f64> = n.iter().map(|k| 1e-1 * k.powf(-1.0)).collect();
    let h1: Vec<f64> = n
        .iter()
        .map(|k| {
            if *k > 30.0 {
                0.0
            } else {
                2e-1 * (-k / 2.0f64).exp()
            }
        })
        .collect();
    let spec = LinesSpec {
        title: "Truncation vs accuracy: series-vs-fd".into(),
        x_label: "harmonics per axis N".into(),
        y_label: "|φ_N − φ_ref| [V]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![
            LineSeries::new("L2", n.clone(), l2),
            LineSeries::new("L∞", n.clone(), linf),
            LineSeries::new("H1 (exp)", n.clone(), h1),
        ],
        ..Default::default()
    };
    lines(&out("truncation.png"), &spec).unwrap();

    let h = vec![4e-6, 2e-6, 1e-6, 5e-7];
    let e2: Vec<f64> = h.iter().map(|h: &f64| 3e8 * h * h).collect();
    let e1: Vec<f64> = h.iter().map(|h: &f64| 2e2 * h).collect();
    let spec = LinesSpec {
        title: "Observed order: FD vs manufactured solution".into(),
        x_label: "grid spacing h [m]".into(),
        y_label: "max error [V]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![
            LineSeries::new("BDF2, L∞", h.clone(), e2.clone()),
            LineSeries::new("BE, L∞", h.clone(), e1.clone()),
        ],
        reference_slopes: vec![
            ReferenceSlope {
                order: 2.0,
                anchor_x: h[0],
                anchor_y: e2[0] * 1.5,
            },
            ReferenceSlope {
                order: 1.0,
                anchor_x: h[0],
                anchor_y: e1[0] * 1.5,
            },
        ],
        ..Default::default()
    };
    lines(&out("order.png"), &spec).unwrap();

    let t: Vec<f64> = (0..=2000).map(|i| f64::from(i) * 0.01).collect();
    let a: Vec<f64> = t
        .iter()
        .map(|t| 1.2e-3 * (2.0 * std::f64::consts::PI * 0.16 * t).sin())
        .collect();
    let b: Vec<f64> = t
        .iter()
        .map(|t| 1.15e-3 * (2.0 * std::f64::consts::PI * 0.16 * t - 0.1).sin())
        .collect();
    let mut s1 = LineSeries::new("closed form (Eqs 64–72)", t.clone(), a);
    s1.markers = false;
    let mut s2 = LineSeries::new("shooting (model moment)", t.clone(), b);
    s2.markers = false;
    s2.dashed = true;
    let spec = LinesSpec {
        title: "Tip trajectory: sine 2.3 V, 0.16 Hz".into(),
        x_label: "time t [s]".into(),
        y_label: "tip deflection x_tip [m]".into(),
        series: vec![s1, s2],
        ..Default::default()
    };
    lines(&out("trajectory.png"), &spec).unwrap();
}

/// Graded points on [a, b], clustered at both ends (tanh stretching).
fn graded(a: f64, b: f64, n: usize, beta: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let s = 2.0 * i as f64 / (n - 1) as f64 - 1.0;
            let g = (beta * s).tanh() / beta.tanh();
            a + 0.5 * (b - a) * (g + 1.0)
        })
        .collect()
}

fn samples_heatmap() {
    let h = 88.9e-6;
    let x = graded(-h, h, 61, 2.5);
    let z: Vec<f64> = (0..41).map(|j| 0.01 * f64::from(j) / 40.0).collect();
    let mut v = Vec::new();
    for (j, zz) in z.iter().enumerate() {
        for (i, xx) in x.iter().enumerate() {
            let e = if i == 0 || i == x.len() - 1 || j == 0 {
                0.0
            } else {
                1e-3 * (-(h - xx.abs()) / 5e-6).exp() * (1.0 + zz / 0.01)
                    + 1e-12 * (1.0 + (xx / h).powi(2))
            };
            v.push(if i == 30 && j == 20 { f64::NAN } else { e });
        }
    }
    let spec = HeatmapSpec {
        title: "|φ_model − φ_FD| on the x–z slice y = W/2, t = 1 s".into(),
        x_label: "x [µm]".into(),
        y_label: "z [mm]".into(),
        value_label: "|φ_model − φ_FD| [V]".into(),
        x_unit: 1e6,
        y_unit: 1e3,
        x,
        y: z,
        values: v,
        ..Default::default()
    };
    heatmap(&out("heatmap.png"), &spec).unwrap();
}

fn samples_pareto_stability() {
    let mut points = Vec::new();
    for (k, n) in [2, 4, 8, 16, 32, 64].iter().enumerate() {
        let n = f64::from(*n);
        points.push(ParetoPoint {
            method: "closed form".into(),
            setting: format!("N={n}"),
            seconds: 1e-4 * n.powi(3),
            error: 0.3 / (n * n),
        });
        points.push(ParetoPoint {
            method: "FD BDF2".into(),
            setting: format!("{}³", 8 << k),
            seconds: 2e-3 * 8f64.powi(k as i32),
            error: 1e-2 / 4f64.powi(k as i32) * (1.0 + 0.3 * (k % 2) as f64),
        });
        points.push(ParetoPoint {
            method: "FD backward Euler".into(),
            setting: format!("{}³", 8 << k),
            seconds: 1.5e-3 * 8f64.powi(k as i32),
            error: 3e-2 / 2f64.powi(k as i32),
        });
    }
    points.push(ParetoPoint {
        method: "FD CN".into(),
        setting: "bad".into(),
        seconds: 0.0,
        error: f64::NAN,
    });
    // Dominated: slower than 32³ and less accurate.
    points.push(ParetoPoint {
        method: "FD BDF2".into(),
        setting: "16³, dt/4".into(),
        seconds: 0.3,
        error: 1.5e-3,
    });
    let spec = ParetoSpec {
        title: "Error vs wall time (series-vs-fd)".into(),
        y_label: "max |φ − φ_ref| [V]".into(),
        points,
        ..Default::default()
    };
    pareto(&out("pareto.png"), &spec).unwrap();

    let kdt: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-2.0 + 8.0 * f64::from(i) / 80.0))
        .collect();
    let be: Vec<f64> = kdt.iter().map(|z| 1.0 / (1.0 + z)).collect();
    let cn: Vec<f64> = kdt
        .iter()
        .map(|z| (1.0 - z / 2.0) / (1.0 + z / 2.0))
        .collect();
    let fe: Vec<f64> = kdt.iter().map(|z| 1.0 - z).collect();
    let bdf2: Vec<f64> = kdt
        .iter()
        .map(|z| {
            // roots of (3/2 + z) g² − 2 g + 1/2 = 0; the larger modulus
            let a = 1.5 + z;
            let d = 4.0 - 2.0 * a;
            if d >= 0.0 {
                (2.0 + d.sqrt()) / (2.0 * a)
            } else {
                (0.5 / a).sqrt()
            }
        })
        .collect();
    let spec = StabilitySpec {
        title: "Stability map: ψ′ = −Kψ".into(),
        curves: vec![
            StabilityCurve {
                scheme: "backward Euler".into(),
                k_dt: kdt.clone(),
                g: be,
            },
            StabilityCurve {
                scheme: "Crank–Nicolson".into(),
                k_dt: kdt.clone(),
                g: cn,
            },
            StabilityCurve {
                scheme: "BDF2 (dominant root)".into(),
                k_dt: kdt.clone(),
                g: bdf2,
            },
            StabilityCurve {
                scheme: "forward Euler".into(),
                k_dt: kdt.clone(),
                g: fe,
            },
        ],
        show_sign: true,
        ..Default::default()
    };
    stability(&out("stability.png"), &spec).unwrap();
}

fn samples_stiff_and_small() {
    // Table-1-like: Debye layer 1/a ≈ 17 nm on h = 88.9 µm, graded grid.
    let h = 88.9e-6;
    let x = graded(-h, h, 201, 6.0);
    let y: Vec<f64> = (0..=30).map(|j| 3e-3 * f64::from(j) / 30.0).collect();
    let mut v = Vec::new();
    for _ in &y {
        for xx in &x {
            let d = h - xx.abs();
            v.push(1e-2 * (-d / 1.7e-8).exp() + 1e-9 * (1.0 + xx / h));
        }
    }
    let spec = HeatmapSpec {
        title: "|φ_model − φ_FD|, x–y slice z = L/2 (graded toward the electrodes)".into(),
        x_label: "x [µm]".into(),
        y_label: "y [mm]".into(),
        value_label: "|φ_model − φ_FD| [V]".into(),
        x_unit: 1e6,
        y_unit: 1e3,
        x,
        y,
        values: v,
        ..Default::default()
    };
    heatmap(&out("heatmap_stiff.png"), &spec).unwrap();
    let mut zoom = spec.clone();
    zoom.title = "Zoom: the Debye layer at the electrode x = h".into();
    zoom.x_label = "x [nm]".into();
    zoom.x_unit = 1e9;
    zoom.x_window = Some((h - 2e-7, h));
    heatmap(&out("heatmap_zoom.png"), &zoom).unwrap();
    let mut small = spec.clone();
    small.size = Some((640, 480));
    heatmap(&out("heatmap_small.png"), &small).unwrap();

    let n: Vec<f64> = (1..=12).map(f64::from).collect();
    let e: Vec<f64> = n.iter().map(|k| 0.1 * k.powi(-3)).collect();
    let spec = LinesSpec {
        title: "Truncation vs accuracy (640×480)".into(),
        x_label: "harmonics N".into(),
        y_label: "L2 error [V]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![
            LineSeries::new("L2", n.clone(), e.clone()),
            LineSeries::new(
                "L∞ (very long legend name)",
                n,
                e.iter().map(|v| v * 3.0).collect(),
            ),
        ],
        size: Some((640, 480)),
        ..Default::default()
    };
    lines(&out("lines_small.png"), &spec).unwrap();
}

fn samples_large_heatmap_timing() {
    let x: Vec<f64> = (0..500).map(|i| f64::from(i) * 1e-6).collect();
    let y: Vec<f64> = (0..500).map(|j| f64::from(j) * 1e-5).collect();
    let v: Vec<f64> = (0..250_000)
        .map(|k| 1e-9 * (1.0 + f64::from(k % 977)))
        .collect();
    let spec = HeatmapSpec {
        x,
        y,
        values: v,
        x_unit: 1e6,
        y_unit: 1e3,
        ..Default::default()
    };
    let t = std::time::Instant::now();
    heatmap(&out("heatmap_large.png"), &spec).unwrap();
    println!("500×500 heatmap: {:.3} s", t.elapsed().as_secs_f64());
}

fn main() {
    samples_lines();
    samples_heatmap();
    samples_pareto_stability();
    samples_stiff_and_small();
    samples_large_heatmap_timing();
    println!("samples written to {}", out("").display());
}
