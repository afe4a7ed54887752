//! The plots of the fit: data against fit (Bode magnitude and phase for
//! impedance, the trace for current and tip), the normalised residuals, and
//! the 1σ/2σ confidence ellipses of each parameter pair; and their series.

use std::f64::consts::PI;

use ipmc3d::identify::{predict, DataKind, Dataset, FitResult, FitSetup};
use serde_json::json;

use crate::error::Result;
use crate::plot::{lines, panels, LineSeries, LinesSpec, Panel, PanelsSpec, Scale};
use crate::stages::{Ctx, Scene};

/// The PNGs the stage writes for `s`.
pub(super) fn files(s: &Scene) -> Vec<String> {
    let c = &s.identify;
    let mut out = vec![];
    for (i, d) in c.data.iter().enumerate() {
        match d.kind {
            DataKind::Impedance => {
                out.push(format!("identify_bode_abs_{i}.png"));
                out.push(format!("identify_bode_phase_{i}.png"));
            }
            DataKind::Current | DataKind::Tip => out.push(format!("identify_trace_{i}.png")),
        }
    }
    out.push("identify_residuals.png".into());
    if c.free.len() >= 2 {
        out.push("identify_ellipses.png".into());
    }
    out
}

fn dots(name: &str, x: Vec<f64>, y: Vec<f64>) -> LineSeries {
    let mut s = LineSeries::new(name, x, y);
    s.markers = true;
    s
}

/// Every plot, then the series `identify_fit` behind them.
pub(super) fn plot(ctx: &mut Ctx, setup: &FitSetup, r: &FitResult) -> Result<()> {
    let data = ctx.scene.identify.loaded.clone();
    let mut series = vec![];
    for (i, d) in data.iter().enumerate() {
        let fitted = &r.fitted[i];
        match d.kind {
            DataKind::Impedance => {
                let n = d.len();
                let (lo, hi) =
                    d.x.iter()
                        .fold((f64::INFINITY, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
                let dense: Vec<f64> = ipmc3d::identify::log_frequencies(lo, hi, 200);
                let probe = Dataset {
                    kind: DataKind::Impedance,
                    file: d.file.clone(),
                    x: dense.clone(),
                    a: vec![1.0; dense.len()],
                    b: vec![0.0; dense.len()],
                    lines: vec![0; dense.len()],
                };
                let y = predict(&r.params, &probe, &setup.forward)?;
                let m = dense.len();
                let z_fit: Vec<f64> = y[..m].iter().map(|v| v.exp()).collect();
                let ph_fit: Vec<f64> = y[m..].iter().map(|v| v.to_degrees()).collect();
                let path = ctx.plot(&format!("identify_bode_abs_{i}.png"));
                lines(
                    &path,
                    &LinesSpec {
                        title: format!("|Z|: data {} against the fit", d.file_name()),
                        x_label: "frequency f [Hz]".into(),
                        y_label: "|Z| [Ω]".into(),
                        x_scale: Scale::Log,
                        y_scale: Scale::Log,
                        series: vec![
                            dots("data", d.x.clone(), d.a.clone()),
                            LineSeries::new("fit (exact engine)", dense.clone(), z_fit),
                        ],
                        ..Default::default()
                    },
                )?;
                let path = ctx.plot(&format!("identify_bode_phase_{i}.png"));
                lines(
                    &path,
                    &LinesSpec {
                        title: format!("arg Z: data {} against the fit", d.file_name()),
                        x_label: "frequency f [Hz]".into(),
                        y_label: "arg Z [deg]".into(),
                        x_scale: Scale::Log,
                        y_scale: Scale::Linear,
                        series: vec![
                            dots("data", d.x.clone(), d.b.clone()),
                            LineSeries::new("fit (exact engine)", dense, ph_fit),
                        ],
                        ..Default::default()
                    },
                )?;
                series.push(json!({
                    "file": d.file, "kind": "impedance", "f_hz": d.x,
                    "z_abs_ohm": d.a, "z_phase_deg": d.b,
                    "fit_z_abs_ohm": fitted[..n].iter().map(|v| v.exp()).collect::<Vec<_>>(),
                    "fit_z_phase_deg": fitted[n..].iter().map(|v| v.to_degrees()).collect::<Vec<_>>(),
                    "residual_ln_abs": r.normalised_residuals[i][..n],
                    "residual_phase": r.normalised_residuals[i][n..],
                }));
            }
            DataKind::Current | DataKind::Tip => {
                let (label, unit) = if d.kind == DataKind::Current {
                    ("current i", "A")
                } else {
                    ("tip", "m")
                };
                let path = ctx.plot(&format!("identify_trace_{i}.png"));
                lines(
                    &path,
                    &LinesSpec {
                        title: format!("{label}: data {} against the fit", d.file_name()),
                        x_label: "time t [s]".into(),
                        y_label: format!("{label} [{unit}]"),
                        series: vec![
                            dots("data", d.x.clone(), d.b.clone()),
                            LineSeries::new("fit (exact engine)", d.x.clone(), fitted.clone()),
                        ],
                        ..Default::default()
                    },
                )?;
                series.push(json!({
                    "file": d.file, "kind": d.kind.name(), "t_s": d.x, "v_volt": d.a,
                    "data": d.b, "fit": fitted, "residual": r.normalised_residuals[i],
                }));
            }
        }
    }
    residual_plot(ctx, &data, r)?;
    if r.keys.len() >= 2 {
        ellipse_plot(ctx, r)?;
    }
    ctx.series("identify", "identify_fit", &series)
}

/// Normalised residuals (model − data)/σ against the row, one series per
/// file and component, with the ±2 band.
fn residual_plot(ctx: &mut Ctx, data: &[Dataset], r: &FitResult) -> Result<()> {
    let mut ss = vec![];
    let mut count = 0usize;
    for (i, d) in data.iter().enumerate() {
        let res = &r.normalised_residuals[i];
        let parts: Vec<(&str, &[f64])> = match d.kind {
            DataKind::Impedance => vec![("ln|Z|", &res[..d.len()]), ("arg Z", &res[d.len()..])],
            _ => vec![(d.kind.name(), &res[..])],
        };
        for (name, v) in parts {
            let x: Vec<f64> = (0..v.len()).map(|k| (k + 1) as f64).collect();
            count = count.max(v.len());
            ss.push(dots(&format!("{} {name}", d.file_name()), x, v.to_vec()));
        }
    }
    for sgn in [-2.0, 2.0] {
        let mut band = LineSeries::new(
            if sgn > 0.0 { "+2" } else { "−2" },
            vec![1.0, count as f64],
            vec![sgn, sgn],
        );
        band.dashed = true;
        ss.push(band);
    }
    let path = ctx.plot("identify_residuals.png");
    lines(
        &path,
        &LinesSpec {
            title: format!(
                "normalised residuals (model − data)/σ, χ²/dof = {:.3} ({})",
                r.chi2_per_dof,
                if r.noise_given {
                    "σ from noise.relative"
                } else {
                    "unit σ: no noise given"
                }
            ),
            x_label: "row of the data file (impedance: by frequency)".into(),
            y_label: "(model − data)/σ".into(),
            series: ss,
            ..Default::default()
        },
    )
}

/// The 1σ and 2σ ellipses (Mahalanobis distance 1 and 2 of the Gauss–Newton
/// covariance of ln p) of every pair, in percent of each estimate.
fn ellipse_plot(ctx: &mut Ctx, r: &FitResult) -> Result<()> {
    let truth = &ctx.scene.identify.truth;
    let n = r.keys.len();
    let mut ps = vec![];
    for i in 0..n {
        for j in i + 1..n {
            let (a, b, c) = (r.cov_log[i][i], r.cov_log[i][j], r.cov_log[j][j]);
            // Cholesky of [[a, b], [b, c]]: L = [[l11, 0], [l21, l22]].
            let l11 = a.sqrt();
            let l21 = b / l11;
            let l22 = (c - l21 * l21).max(0.0).sqrt();
            let mut series = vec![];
            for k in [1.0, 2.0] {
                let (x, y): (Vec<f64>, Vec<f64>) = (0..=100)
                    .map(|t| {
                        let th = 2.0 * PI * t as f64 / 100.0;
                        let (u, v) = (k * th.cos(), k * th.sin());
                        (100.0 * l11 * u, 100.0 * (l21 * u + l22 * v))
                    })
                    .unzip();
                let mut s = LineSeries::new(format!("{k:.0}σ"), x, y);
                s.dashed = k > 1.5;
                series.push(s);
            }
            series.push(dots("estimate", vec![0.0], vec![0.0]));
            if let (Some(ti), Some(tj)) = (truth.get(&r.keys[i]), truth.get(&r.keys[j])) {
                series.push(dots(
                    "truth",
                    vec![100.0 * (ti / r.values[i]).ln()],
                    vec![100.0 * (tj / r.values[j]).ln()],
                ));
            }
            ps.push(Panel {
                title: format!(
                    "{} – {} (ρ = {:.3})",
                    r.keys[i], r.keys[j], r.correlation[i][j]
                ),
                y_label: format!("Δ ln {} [%]", r.keys[j]),
                series,
            });
        }
    }
    let path = ctx.plot("identify_ellipses.png");
    panels(
        &path,
        &PanelsSpec {
            title: "1σ/2σ confidence ellipses of each pair (Gauss–Newton covariance of ln p, Mahalanobis 1 and 2)".into(),
            x_label: "Δ ln p_first [%] (first key of the panel title)".into(),
            columns: ps.len().min(3),
            panels: ps,
            notes: vec![r.weakest.sentence.clone()],
            size: None,
        },
    )
}
