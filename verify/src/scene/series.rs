//! The `series` stage: truncation against accuracy of U2 \[paper Eq (22)\].
//!
//! For each truncation N the series is evaluated on a tensor grid and
//! compared with the reference truncation (relative L2 and max norms), and
//! the truncated source S_N with the odd part of Ψ it should converge to
//! (Eq 27), for both coefficient readings; each evaluation is timed.

use std::time::Instant;

use serde::Serialize;

use super::ctx::Ctx;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["series_separable_vs_naive", "series_error_*"];

#[derive(Serialize)]
struct Row {
    reading: &'static str,
    harmonics: usize,
    rel_l2: f64,
    rel_max: f64,
    source_rel_l2: f64,
    seconds: f64,
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * (i as f64 + 0.5) / n as f64)
        .collect()
}

fn rel(a: &ndarray::Array3<f64>, b: &ndarray::Array3<f64>) -> (f64, f64) {
    let (mut num, mut den, mut mx, mut scale) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b.iter()) {
        num += (x - y) * (x - y);
        den += y * y;
        mx = mx.max((x - y).abs());
        scale = scale.max(y.abs());
    }
    let safe = |n: f64, d: f64| if d > 0.0 { n / d } else { n };
    (safe(num.sqrt(), den.sqrt()), safe(mx, scale))
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let d = p.derived()?;
    let cfg = &s.series;
    if !s.probes.is_empty() {
        let model = ipmc3d::model::potential::Model::new(p, s.input, s.model)?;
        super::probes::model_probes(ctx, &model)?;
    }
    let (xs, ys, zs) = (
        linspace(-p.h, p.h, cfg.grid[0]),
        linspace(0.0, p.w, cfg.grid[1]),
        linspace(0.0, p.l, cfg.grid[2]),
    );
    let psi = Psi::from_constants(&p.upsilon, &p.gamma, s.model.psi);
    let odd = psi.odd_in_x();
    let odd_grid = ndarray::Array3::from_shape_fn((xs.len(), ys.len(), zs.len()), |(i, j, k)| {
        odd.value(xs[i], ys[j], zs[k])
    });

    // Harness self-check: the separable contraction equals the naive triple loop.
    let small = U2Series::new(Coefficients::from_psi(
        p.h,
        p.w,
        p.l,
        6,
        d.k_hat,
        &psi,
        s.model.coefficients,
    )?);
    let (sx, sy, sz) = (
        &xs[..xs.len().min(10)],
        &ys[..ys.len().min(10)],
        &zs[..zs.len().min(10)],
    );
    let fast = small.grid(sx, sy, sz, SeriesQuantity::Value)?;
    let naive = small.grid_naive(sx, sy, sz, SeriesQuantity::Value)?;
    let (_, dmax) = rel(&fast, &naive);
    ctx.check(
        "series_separable_vs_naive",
        dmax,
        "max |separable − naive| / max |naive|, N = 6 on ≤ 10³ points",
    );

    let mut rows = Vec::new();
    for reading in CoefficientReading::ODD_X_BASIS {
        let reference = U2Series::new(Coefficients::from_psi(
            p.h,
            p.w,
            p.l,
            cfg.reference_harmonics,
            d.k_hat,
            &psi,
            reading,
        )?)
        .grid(&xs, &ys, &zs, SeriesQuantity::Value)?;
        for &n in &cfg.harmonics {
            let t0 = Instant::now();
            let series = U2Series::new(Coefficients::from_psi(
                p.h, p.w, p.l, n, d.k_hat, &psi, reading,
            )?);
            let u = series.grid(&xs, &ys, &zs, SeriesQuantity::Value)?;
            let seconds = t0.elapsed().as_secs_f64();
            let src = series.grid(&xs, &ys, &zs, SeriesQuantity::Source)?;
            let (rel_l2, rel_max) = rel(&u, &reference);
            let (source_rel_l2, _) = rel(&src, &odd_grid);
            rows.push(Row {
                reading: reading.name(),
                harmonics: n,
                rel_l2,
                rel_max,
                source_rel_l2,
                seconds,
            });
            ctx.check(
                &format!("series_error_{}_n{n}", reading.name()),
                rel_l2,
                format!(
                    "‖U2_N − U2_{}‖₂/‖U2_{}‖₂ on the {}×{}×{} grid",
                    cfg.reference_harmonics,
                    cfg.reference_harmonics,
                    xs.len(),
                    ys.len(),
                    zs.len()
                ),
            );
        }
    }
    let mut series = Vec::new();
    for reading in CoefficientReading::ODD_X_BASIS {
        let r: Vec<&Row> = rows
            .iter()
            .filter(|r| r.reading == reading.name())
            .collect();
        let n: Vec<f64> = r.iter().map(|r| r.harmonics as f64).collect();
        series.push(LineSeries::new(
            format!(
                "{}: rel L2 vs N={}",
                reading.name(),
                cfg.reference_harmonics
            ),
            n.clone(),
            r.iter().map(|r| r.rel_l2).collect(),
        ));
        series.push(LineSeries::new(
            format!(
                "{}: rel max vs N={}",
                reading.name(),
                cfg.reference_harmonics
            ),
            n.clone(),
            r.iter().map(|r| r.rel_max).collect(),
        ));
        let mut src = LineSeries::new(
            format!("{}: ‖S_N − Ψ_odd‖/‖Ψ_odd‖", reading.name()),
            n,
            r.iter().map(|r| r.source_rel_l2).collect(),
        );
        src.dashed = true;
        series.push(src);
    }
    let spec = LinesSpec {
        title: "U2 truncation vs accuracy (Eq 22)".into(),
        x_label: "harmonics per axis N".into(),
        y_label: "relative error".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot("truncation.png");
    lines(&path, &spec)?;
    ctx.series("series", "truncation", &rows)
}
