//! Exact blocking-electrode solution (`ipmc3d::exact`): one field evaluation
//! on the FD-shaped 256×64×181 node grid at one time, and a 61-frequency
//! impedance/tip sweep, at Table 1 values with the linear attenuation a_L = 0.5.
//!
//! Run: `cargo bench --bench exact`. It first prints one timed run per row
//! (`Instant`, best of 3), then the criterion measurements.
//!
//! Measured 2026-12-15 on the shared 2-core machine (load ≈ 8, criterion
//! medians): field 256×64×181 (3.0 M nodes, φ and ψ, sine input, 25 Talbot
//! nodes × 91 modes) 186 ms (best-of-3 wall 147 ms; 381 ms before hoisting
//! S_q(x) out of the s loop and skipping underflowed layer exponentials);
//! 61-frequency impedance + tip sweep 2.9 ms (best-of-3 0.93 ms).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use ipmc3d::beam::Beam;
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, ModeCounts};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;

fn axes(p: &Params) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let lin = |lo: f64, hi: f64, n: usize| {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect::<Vec<_>>()
    };
    (lin(-p.h, p.h, 256), lin(0.0, p.w, 64), lin(0.0, p.l, 181))
}

/// The problem of both benches: Table 1, linear attenuation, 181 z-modes (91 retained).
fn problem() -> (Params, ExactSolution) {
    let p = Params::default();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.5 },
        ModeCounts { ny: 1, nz: 181 },
    )
    .expect("Table 1 parameters are valid");
    (p, ex)
}

fn best_of_3(f: impl Fn()) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn table() {
    let (p, ex) = problem();
    let (xs, ys, zs) = axes(&p);
    let v = VoltageInput::default();
    let beam = Beam::from_params(&p, InertiaReading::Standard).expect("beam");
    let grid = best_of_3(|| {
        black_box(
            ex.fields_on_nodes(&xs, &ys, &zs, &v, 1.0, 24)
                .expect("grid"),
        );
    });
    let sweep = best_of_3(|| {
        black_box(
            ex.frequency_sweep(1e-3, 1e4, 61, Coupling::PaperEq39, &beam)
                .expect("sweep"),
        );
    });
    println!("exact field 256×64×181, sine input, Talbot M = 24: {grid:.3} s");
    println!(
        "exact 61-frequency impedance/tip sweep: {:.3} ms",
        sweep * 1e3
    );
}

fn benches(c: &mut Criterion) {
    let (p, ex) = problem();
    let (xs, ys, zs) = axes(&p);
    let v = VoltageInput::default();
    let beam = Beam::from_params(&p, InertiaReading::Standard).expect("beam");
    c.bench_function("exact_field_256x64x181", |b| {
        b.iter(|| ex.fields_on_nodes(&xs, &ys, &zs, &v, 1.0, 24))
    });
    c.bench_function("exact_sweep_61_frequencies", |b| {
        b.iter(|| ex.frequency_sweep(1e-3, 1e4, 61, Coupling::PaperEq39, &beam))
    });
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
