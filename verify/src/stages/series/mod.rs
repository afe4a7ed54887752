//! The `series` stage: truncation against accuracy of U2 \[paper Eq (22)\].
//!
//! For each truncation N the series is evaluated on a tensor grid and
//! compared with the reference truncation (relative L2 and max norms), and
//! the truncated source S_N with the odd part of Ψ it should converge to
//! (Eq 27), for both coefficient readings; each evaluation is timed.

pub mod config;

use std::time::Instant;

use serde::Serialize;

use std::path::Path;

use super::cost::{contraction, series_bytes, SECONDS_PER_SERIES_TERM};
use super::probes::MODEL_KEYS;
use super::{Ctx, Memory, ProbeSpec, Scene, Stage, StageId, Work};
use crate::error::{scene_error, Result};
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::MAX_HARMONICS;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["series_separable_vs_naive", "series_error_*"];

/// The `series` stage.
pub struct SeriesStage;

impl Stage for SeriesStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// Harmonics and grid are checked in every scene (the model's default
    /// section); the reference must exceed every level when the stage runs.
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        let err = |key: &str, msg: String| Err(scene_error(file, key, msg));
        let sc = &s.series;
        for (i, &n) in sc.harmonics.iter().enumerate() {
            if n == 0 || n > MAX_HARMONICS {
                return err(
                    &format!("series.harmonics[{i}]"),
                    format!("{n} is out of range: allowed 1 ..= {MAX_HARMONICS}"),
                );
            }
        }
        if sc.reference_harmonics == 0 || sc.reference_harmonics > MAX_HARMONICS {
            return err(
                "series.reference_harmonics",
                format!(
                    "{} is out of range: allowed 1 ..= {MAX_HARMONICS}",
                    sc.reference_harmonics
                ),
            );
        }
        if let Some(&m) = sc.harmonics.iter().max() {
            if s.stages.contains(&StageId::Series) && m >= sc.reference_harmonics {
                return err(
                    "series.reference_harmonics",
                    format!(
                        "{} must exceed every entry of series.harmonics (max {m})",
                        sc.reference_harmonics
                    ),
                );
            }
        }
        for (i, &g) in sc.grid.iter().enumerate() {
            if !(2..=1024).contains(&g) {
                return err(
                    &format!("series.grid[{i}]"),
                    format!("{g} is out of range: allowed 2 ..= 1024"),
                );
            }
        }
        Ok(())
    }

    /// The reference, the truncation, its source and the odd part of Ψ.
    fn memory(&self, s: &Scene) -> Memory {
        let n = s.series.reference_harmonics.max(s.params.harmonics) as f64;
        let g = s.series.grid.map(|c| c as f64);
        Memory::new(
            series_bytes(n, g) + 3.0 * 8.0 * g.iter().product::<f64>(),
            "series",
        )
        .with_plots(true)
    }

    fn work(&self, s: &Scene) -> Work {
        let g = s.series.grid.map(|c| c as f64);
        let units: f64 = s
            .series
            .harmonics
            .iter()
            .chain([&s.series.reference_harmonics])
            .map(|&k| 3.0 * contraction(k as f64, g))
            .sum();
        Work {
            units,
            unit: "harmonic-point products",
            seconds: units * SECONDS_PER_SERIES_TERM,
        }
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec!["truncation.png".into()]
    }

    fn probe_keys(&self, _s: &Scene, _probe: &ProbeSpec) -> Vec<&'static str> {
        MODEL_KEYS.to_vec()
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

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

/// The tensor grid of the evaluations (cell centres).
struct SeriesGrid {
    xs: Vec<f64>,
    ys: Vec<f64>,
    zs: Vec<f64>,
}

impl SeriesGrid {
    fn new(s: &Scene) -> SeriesGrid {
        let (p, g) = (&s.params, s.series.grid);
        SeriesGrid {
            xs: linspace(-p.h, p.h, g[0]),
            ys: linspace(0.0, p.w, g[1]),
            zs: linspace(0.0, p.l, g[2]),
        }
    }
}

/// Runs the stage: the model probes, the harness self-check, the
/// truncation rows and their checks, the plot and the series.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    if !s.probes.is_empty() {
        let model = ipmc3d::model::potential::Model::new(&s.params, s.input, s.model)?;
        super::probes::model_probes(ctx, &model)?;
    }
    let grid = SeriesGrid::new(s);
    let psi = Psi::from_constants(&s.params.upsilon, &s.params.gamma, s.model.psi);
    let dmax = separable_vs_naive(s, &grid, &psi)?;
    ctx.check(
        "series_separable_vs_naive",
        dmax,
        "max |separable − naive| / max |naive|, N = 6 on ≤ 10³ points",
    );
    let rows = truncation_rows(s, &grid, &psi)?;
    emit_error_checks(ctx, &grid, &rows);
    plot(ctx, &rows)?;
    ctx.series("series", "truncation", &rows)
}

/// Harness self-check: the separable contraction against the naive triple
/// loop, N = 6 on at most 10 points per axis (relative max difference).
fn separable_vs_naive(s: &Scene, grid: &SeriesGrid, psi: &Psi) -> Result<f64> {
    let p = &s.params;
    let d = p.derived()?;
    let small = U2Series::new(Coefficients::from_psi(
        p.h,
        p.w,
        p.l,
        6,
        d.k_hat,
        psi,
        s.model.coefficients,
    )?);
    let (xs, ys, zs) = (&grid.xs, &grid.ys, &grid.zs);
    let (sx, sy, sz) = (
        &xs[..xs.len().min(10)],
        &ys[..ys.len().min(10)],
        &zs[..zs.len().min(10)],
    );
    let fast = small.grid(sx, sy, sz, SeriesQuantity::Value)?;
    let naive = small.grid_naive(sx, sy, sz, SeriesQuantity::Value)?;
    let (_, dmax) = rel(&fast, &naive);
    Ok(dmax)
}

/// For each coefficient reading and truncation N: the errors against the
/// reference truncation and of the source against the odd part of Ψ, and
/// the evaluation's wall time.
fn truncation_rows(s: &Scene, grid: &SeriesGrid, psi: &Psi) -> Result<Vec<Row>> {
    let p = &s.params;
    let d = p.derived()?;
    let cfg = &s.series;
    let (xs, ys, zs) = (&grid.xs, &grid.ys, &grid.zs);
    let odd = psi.odd_in_x();
    let odd_grid = ndarray::Array3::from_shape_fn((xs.len(), ys.len(), zs.len()), |(i, j, k)| {
        odd.value(xs[i], ys[j], zs[k])
    });
    let mut rows = Vec::new();
    for reading in CoefficientReading::ODD_X_BASIS {
        let reference = U2Series::new(Coefficients::from_psi(
            p.h,
            p.w,
            p.l,
            cfg.reference_harmonics,
            d.k_hat,
            psi,
            reading,
        )?)
        .grid(xs, ys, zs, SeriesQuantity::Value)?;
        for &n in &cfg.harmonics {
            let t0 = Instant::now();
            let series = U2Series::new(Coefficients::from_psi(
                p.h, p.w, p.l, n, d.k_hat, psi, reading,
            )?);
            let u = series.grid(xs, ys, zs, SeriesQuantity::Value)?;
            let seconds = t0.elapsed().as_secs_f64();
            let src = series.grid(xs, ys, zs, SeriesQuantity::Source)?;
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
        }
    }
    Ok(rows)
}

/// One check per row: its relative L2 error against the reference.
fn emit_error_checks(ctx: &mut Ctx, grid: &SeriesGrid, rows: &[Row]) {
    let n_ref = ctx.scene.series.reference_harmonics;
    for r in rows {
        ctx.check(
            &format!("series_error_{}_n{}", r.reading, r.harmonics),
            r.rel_l2,
            format!(
                "‖U2_N − U2_{n_ref}‖₂/‖U2_{n_ref}‖₂ on the {}×{}×{} grid",
                grid.xs.len(),
                grid.ys.len(),
                grid.zs.len()
            ),
        );
    }
}

/// Relative L2 and max errors and the source error against N, per reading.
fn plot(ctx: &mut Ctx, rows: &[Row]) -> Result<()> {
    let n_ref = ctx.scene.series.reference_harmonics;
    let mut series = Vec::new();
    for reading in CoefficientReading::ODD_X_BASIS {
        let r: Vec<&Row> = rows
            .iter()
            .filter(|r| r.reading == reading.name())
            .collect();
        let n: Vec<f64> = r.iter().map(|r| r.harmonics as f64).collect();
        series.push(LineSeries::new(
            format!("{}: rel L2 vs N={n_ref}", reading.name()),
            n.clone(),
            r.iter().map(|r| r.rel_l2).collect(),
        ));
        series.push(LineSeries::new(
            format!("{}: rel max vs N={n_ref}", reading.name()),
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
    lines(&path, &spec)
}
