//! PNP benchmarks: a 2.3 V step to steady state on 2,000 graded cells
//! (target < 1 s), and the direct steady solve and whole linearisation sweep.
//!
//! Measured (2-core shared machine): step to steady 0.565 s, direct steady
//! 14.2 ms, sweep of 28 voltages 24.1 ms.

use criterion::{criterion_group, criterion_main, Criterion};
use ipmc3d::params::Params;
use ipmc3d::pnp::{linearisation_sweep, sweep_axis, sweep_voltages, Pnp1d, StepOptions};

fn bench(c: &mut Criterion) {
    let p = Params::default();
    let ax = sweep_axis(&p, 2000).expect("axis");
    let s = Pnp1d::new(&p, &ax).expect("problem");
    let mut g = c.benchmark_group("pnp");
    g.sample_size(10);
    g.bench_function("step_2v3_to_steady_2000_cells", |b| {
        b.iter(|| {
            s.run_to_steady(2.3, 1e-8, &StepOptions::default())
                .expect("run")
        })
    });
    g.bench_function("steady_direct_2v3_2000_cells", |b| {
        b.iter(|| s.steady(2.3, None).expect("steady"))
    });
    g.bench_function("sweep_28_voltages_2000_cells", |b| {
        b.iter(|| linearisation_sweep(&p, &ax, &sweep_voltages(), 1.0).expect("sweep"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
