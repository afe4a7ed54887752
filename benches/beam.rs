//! Beam solve cost against tolerance (error vs time), for the arc-length and
//! z forms, and a shooting solve with a tip load.
//!
//! Run: `cargo bench --bench beam` (a few minutes on 2 cores). The tip error
//! of each tolerance against the exact reference is printed first, so the
//! timings can be paired with it (error vs time).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use ipmc3d::beam::reference::{circular_arc_tip, tip_load_elastica};
use ipmc3d::beam::{
    shoot_tip_load, solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform,
};

const TOLS: [f64; 5] = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12];
/// κL = 1.2: below vertical, so both forms apply.
const KL: f64 = 1.2;
/// Tip-load parameter PL²/(YI) of the shooting bench.
const ALPHA: f64 = 5.0;

fn bench_tip(c: &mut Criterion) {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let u = Uniform::new(KL).unwrap();
    let (x_exact, _, _) = circular_arc_tip(KL, 1.0);
    let tip_exact = tip_load_elastica(ALPHA).unwrap().x_over_l;
    for rel in TOLS {
        let tol = Tolerance::new(rel).unwrap();
        let a = solve_arc_length(&beam, &u, MomentCoordinate::DeformedZ, &tol).unwrap();
        let z = solve_z_form(&beam, &u, MomentCoordinate::DeformedZ, &tol).unwrap();
        let s = shoot_tip_load(&beam, None, ALPHA, &tol).unwrap();
        eprintln!(
            "tol {rel:.0e}: arc err {:.2e} ({} steps), z err {:.2e} ({} steps), shooting err {:.2e} ({} iterations, {} steps)",
            (a.tip_x - x_exact).abs(),
            a.stats.steps,
            (z.tip_x - x_exact).abs(),
            z.stats.steps,
            (s.shape.tip_x - tip_exact).abs(),
            s.iterations,
            s.total.steps
        );
    }
    let mut g = c.benchmark_group("beam_tip_vs_tolerance");
    g.sample_size(20);
    for rel in TOLS {
        let tol = Tolerance::new(rel).unwrap();
        g.bench_with_input(BenchmarkId::new("arc_length", rel), &tol, |b, tol| {
            b.iter(|| {
                solve_arc_length(&beam, &u, MomentCoordinate::DeformedZ, black_box(tol))
                    .unwrap()
                    .tip_x
            })
        });
        g.bench_with_input(BenchmarkId::new("z_form", rel), &tol, |b, tol| {
            b.iter(|| {
                solve_z_form(&beam, &u, MomentCoordinate::DeformedZ, black_box(tol))
                    .unwrap()
                    .tip_x
            })
        });
        g.bench_with_input(
            BenchmarkId::new("shooting_tip_load", rel),
            &tol,
            |b, tol| {
                b.iter(|| {
                    shoot_tip_load(&beam, None, ALPHA, black_box(tol))
                        .unwrap()
                        .shape
                        .tip_x
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench_tip);
criterion_main!(benches);
