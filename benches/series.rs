//! U2 series evaluation [paper Eq (22)]: cost vs harmonics N and grid G,
//! separable vs naive, and truncation error vs a converged series.
//!
//! Run: `cargo bench --bench series` (a few minutes on 2 cores). It first
//! prints a table (one timed run per row, `Instant`), then the criterion
//! measurements. Geometry h, W, L and K̂ = a² are Table 1's; Υ, γ are the
//! test problem of `tests/series_common` (Table 2 gives no values).
//!
//! Measured 2026-12-13 on the shared 2-core machine (criterion medians):
//! N = 64 on a 128³ grid 28.2 ms (best-of-3 wall 25.9 ms); N = 16, G = 32:
//! separable 0.30 ms vs naive 532 ms (≈ 1750×; best-of-3 ratio 1103×).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::Params;

fn params(n: usize) -> Params {
    let mut p = Params {
        harmonics: n,
        ..Params::default()
    };
    p.upsilon = [0.7e3, 0.3e3, -0.2e3, 1.1e6, -0.9e6, 0.4e6, 2.0e8, 0.5];
    p.gamma = [3.0e5, -1.5e5, 4.0e8];
    p
}

fn series(n: usize, reading: CoefficientReading) -> U2Series {
    let p = params(n);
    let d = p.derived().expect("Table 1 parameters are valid");
    U2Series::new(Coefficients::new(&p, &d, reading, PsiReading::Printed).expect("coefficients"))
}

/// G points per axis, uniform, open (cell centres) so no sample sits on a node of every sine.
fn axes(g: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let p = Params::default();
    let lin = |lo: f64, hi: f64| {
        (0..g)
            .map(|i| lo + (hi - lo) * (i as f64 + 0.5) / g as f64)
            .collect::<Vec<_>>()
    };
    (lin(-p.h, p.h), lin(0.0, p.w), lin(0.0, p.l))
}

/// Best of 3 wall-clock runs [s] (the machine is shared; the minimum is the
/// least disturbed).
fn time<T>(f: impl Fn() -> T) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn table() {
    println!("\n== U2 value on G^3 grids (separable, best of 3 runs; Gram reading)");
    println!(
        "{:>4} {:>5} {:>12} {:>14}",
        "N", "G", "time [s]", "points/s"
    );
    for g in [32usize, 64, 128] {
        let (xs, ys, zs) = axes(g);
        for n in [4usize, 8, 16, 32, 64] {
            let s = series(n, CoefficientReading::GramProjection);
            let _ = s.grid(&xs, &ys, &zs, SeriesQuantity::Value); // warm
            let t = time(|| s.grid(&xs, &ys, &zs, SeriesQuantity::Value));
            println!("{n:>4} {g:>5} {t:>12.4e} {:>14.3e}", (g * g * g) as f64 / t);
        }
    }
    let (xs, ys, zs) = axes(32);
    let s = series(16, CoefficientReading::GramProjection);
    let tn = time(|| s.grid_naive(&xs, &ys, &zs, SeriesQuantity::Value));
    let ts = time(|| s.grid(&xs, &ys, &zs, SeriesQuantity::Value));
    println!("\n== naive vs separable, N = 16, G = 32");
    println!(
        "naive {tn:.4e} s, separable {ts:.4e} s, ratio {:.0}x",
        tn / ts
    );

    // Table 1: K̂ = a² ≫ k², so U2 ≈ S_N, a sine series of polynomials that do
    // not vanish on the faces: Gibbs layers keep the max-norm error from
    // converging; the RMS over the grid (≈ L² norm) does, slowly.
    let g = 64;
    println!("\n== truncation error of U2_N vs U2_128 on a {g}^3 grid (relative to max|U_128|, RMS|U_128|)");
    let (xs, ys, zs) = axes(g);
    println!(
        "{:>16} {:>4} {:>5} {:>12} {:>12} {:>12}",
        "reading", "N", "G", "time [s]", "max err", "rms err"
    );
    for reading in CoefficientReading::ALL {
        let reference = series(128, reading)
            .grid(&xs, &ys, &zs, SeriesQuantity::Value)
            .expect("grid");
        let max = |a: &ndarray::Array3<f64>| a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let rms = |a: &ndarray::Array3<f64>| {
            (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt()
        };
        for n in [4usize, 8, 16, 32, 64] {
            let s = series(n, reading);
            let t = time(|| s.grid(&xs, &ys, &zs, SeriesQuantity::Value));
            let d = s.grid(&xs, &ys, &zs, SeriesQuantity::Value).expect("grid") - &reference;
            let (em, er) = (max(&d) / max(&reference), rms(&d) / rms(&reference));
            println!(
                "{:>16} {n:>4} {g:>5} {t:>12.4e} {em:>12.3e} {er:>12.3e}",
                reading.name()
            );
        }
    }
    println!();
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("u2_grid_value");
    for g in [32usize, 64, 128] {
        let (xs, ys, zs) = axes(g);
        for n in [4usize, 8, 16, 32, 64] {
            let s = series(n, CoefficientReading::GramProjection);
            group.bench_with_input(BenchmarkId::new(format!("N{n}"), g), &g, |b, _| {
                b.iter(|| s.grid(&xs, &ys, &zs, SeriesQuantity::Value))
            });
        }
    }
    group.finish();
    let mut group = c.benchmark_group("u2_naive_vs_separable_N16_G32");
    let (xs, ys, zs) = axes(32);
    let s = series(16, CoefficientReading::GramProjection);
    group.bench_function("separable", |b| {
        b.iter(|| s.grid(&xs, &ys, &zs, SeriesQuantity::Value))
    });
    group.bench_function("naive", |b| {
        b.iter(|| s.grid_naive(&xs, &ys, &zs, SeriesQuantity::Value))
    });
    group.finish();
}

fn main() {
    table();
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    benches(&mut c);
    c.final_summary();
}
