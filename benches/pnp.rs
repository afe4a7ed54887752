//! PNP benchmarks: a 2.3 V step to steady state on 2,000 graded cells
//! (target < 1 s), and the direct steady solve and whole linearisation sweep.
//!
//! Measured (2-core shared machine): step to steady 0.565 s, direct steady
//! 14.2 ms, sweep of 28 voltages 24.1 ms.
//!
//! `newton_step_3d` (one-shot timings, printed; not criterion samples): one
//! 3D TR-BDF2 step (two Newton–Krylov stages) at 2.3 V with linearly
//! attenuated electrodes on the physical 256×64×180 grid from t = 0, against
//! one linear TR-BDF2 step of the physical FD on the same grid and step,
//! then the same step through the adaptive driver's stages (fixed step),
//! once from rest and once with a previous step as predictor.
//! Run alone: `cargo bench --bench pnp -- newton_step_3d`.
//!
//! Measured 2026-12-22 on the shared 2-core machine, every figure one run
//! (each phase of a run sees the same load, so the ratio is the figure; the
//! wall times are not):
//! - before (load 5–9): linear step 3.61 s, 3D step 115.1 s, ratio 31.9;
//!   6 Newton iterations, 17 GMRES (max 3), 4 simplified-correction GMRES
//!   (a second run at load ~10: ratio 25.1). Profile (perf, flat): the
//!   residual/face/Jacobian-product closures and `exp_m1` ≈ 35 %, page
//!   faults and zeroing of fresh 2N vectors ≈ 20 %, the 2×2-block x-sweeps
//!   8 %, the in-plane transforms ≈ 5 %; user + sys CPU was a third of the
//!   wall time (the machine was shared).
//! - after (load 13–18): linear step 6.00 s; `run` 104.2 s, ratio 17.4
//!   (5 Newton, 15 GMRES, 3 simplified corrections, now one preconditioner
//!   application each); adaptive-path step from rest 90.5 s, ratio 15.1
//!   (4 Newton, 8 GMRES); a step with a previous step 88.8 s, ratio 14.8.
//!   The 5× target is not reached: at one to two GMRES iterations per Newton
//!   iteration the step is bounded by its ~4 Newton iterations, each one face
//!   linearisation, two residuals and three to four applications of the
//!   separable preconditioner, each about a linear FD stage solve.
//!
//! - after the factored preconditioner (block-LU factors per mode built
//!   once per linearisation, substitutions only per application, no
//!   per-application gather buffer) and the drivers running inside the
//!   rayon pool, two runs (load 8–12, the machine shared with six other
//!   builds): linear step 4.00 s, `run` 93.2 s, ratio 23.3, adaptive-path
//!   step from rest ratio 19.5, a step with a previous step 68.3 s, ratio
//!   17.1; the second run (load ~9, under `perf record`): linear step
//!   4.46 s, `run` 61.0 s, ratio 13.7 (the same 5 Newton, 15 GMRES). The
//!   spread between two runs at one load is as large as the change: the
//!   ratio is not resolved at this load.
//! - with the GMRES flexible-form update too (one preconditioner application
//!   fewer per correction), two runs at load 4–5: linear step 1.02 s, `run`
//!   15.8 s, ratio 15.5, adaptive-path step from rest ratio 10.9, a step
//!   with a previous step ratio 13.2; then linear step 1.78 s, `run` 18.8 s,
//!   ratio 10.6, from rest ratio 7.3, a step with a previous step ratio 10.1
//!   (the same 5 Newton, 15 GMRES in `run`; 4 Newton, 8 GMRES from rest).
//!   Profile of the `run` phase (perf, flat): the per-node loops of
//!   `grid3d.rs` (residual, face derivatives, Jacobian product, Laplacian)
//!   30 %, the preconditioner 14 % (its strided gather 4 %), page faults of
//!   fresh 2N and face vectors ≈ 10 %, `exp_m1` 4 %: no single part
//!   dominates, and the 5× target stays out of reach at ~4 Newton
//!   iterations per step, each about four stage-solve equivalents.
//!
//! `adaptive_3d_gap` (printed): `Pnp3d::run_adaptive` on the gap
//! decomposition's nonlinear row (128×4×16, 2 nm tanh, linear A(z), 2.3 V
//! 0.16 Hz sine, 12.5 s, outputs every 1/32 s, `StepOptions3d::default()`).
//! Seen (load 10–14, another 3D run alongside): 621 s, 492 steps, 26
//! rejections, 0 Newton failures, 2215 Newton iterations (max 12 per stage),
//! 19 747 GMRES (about 9 per Newton iteration: the preconditioner drops the
//! lateral variation of a state with min C⁺ ~ 1e-62), q(12.5 s) = −7.67e-4 C.

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::pnp::{
    linearisation_sweep, sweep_axis, sweep_voltages, Options3d, Pnp1d, Pnp3d, StepOptions,
    StepOptions3d,
};
use ipmc3d::signal::VoltageInput;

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

/// One 3D Newton–Krylov TR-BDF2 step vs one linear FD step (printed).
fn newton_step_3d(c: &mut Criterion) {
    // Only when asked for by name: the step takes tens of seconds.
    if !std::env::args().any(|a| a.contains("newton_step_3d")) {
        return;
    }
    let _ = c;
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [256, 64, 180], 5e-9).expect("grid");
    let (dt, volts) = (1e-5, 2.3);
    let input = VoltageInput::Constant { value: volts };
    let t0 = Instant::now();
    let o = RunOptions::new(Scheme::TrBdf2, dt, vec![dt]);
    let fam = BoundaryFamily::Physical {
        input,
        electrodes: ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) },
        electrode_field: None,
    };
    black_box(integrate(&g, &p, fam, &o).expect("linear step"));
    let t_lin = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).expect("problem");
    let t_setup = t1.elapsed().as_secs_f64();
    let o3 = Options3d::default();
    let t2 = Instant::now();
    let run = s3
        .run(&input, dt, 1, Scheme::TrBdf2, &o3)
        .expect("newton step");
    let t_nl = t2.elapsed().as_secs_f64();
    let st = run.stats;
    println!(
        "256x64x180 graded, 2.3 V, linear A(z), dt = {dt:e} s: linear FD TR-BDF2 step {t_lin:.3} s; \
         3D Newton-Krylov TR-BDF2 step (run) {t_nl:.3} s (+ setup {t_setup:.3} s), ratio {:.1}; \
         Newton iterations {} (2 stages), GMRES {} ({:.2} per Newton, max {}), simplified corrections {}, splits {}",
        t_nl / t_lin,
        st.newton_iterations,
        st.krylov_iterations,
        st.krylov_iterations as f64 / st.newton_iterations as f64,
        st.max_krylov_per_newton,
        st.krylov_iterations_simplified,
        st.step_splits
    );
    // The same step through the adaptive driver's stages (fixed step:
    // predictors, contraction stop, GMRES to 1e-6), then a second step,
    // whose first stage has the previous step as predictor.
    let fixed = StepOptions3d {
        fixed_step: Some(dt),
        ..StepOptions3d::default()
    };
    let mut per_step = vec![];
    for steps in [1usize, 2] {
        let times: Vec<f64> = (0..=steps).map(|i| i as f64 * dt).collect();
        let t3 = Instant::now();
        let run = s3
            .run_adaptive(&input, &times, &fixed)
            .expect("adaptive-path step");
        let secs = t3.elapsed().as_secs_f64();
        let k = run.krylov;
        println!(
            "  adaptive-path, {steps} fixed step(s): {secs:.3} s; Newton {}, GMRES {}, simplified {}",
            k.newton_iterations, k.krylov_iterations, k.krylov_iterations_simplified
        );
        per_step.push(secs);
    }
    let second = per_step[1] - per_step[0];
    println!(
        "  adaptive-path step from rest: ratio {:.1}; a step with a previous step (2 steps − 1 step): {second:.3} s, ratio {:.1}",
        per_step[0] / t_lin,
        second / t_lin
    );
}

/// The adaptive 3D run of the gap-decomposition scene's nonlinear row
/// (printed): 128×4×16, x tanh toward both electrodes with a 2 nm first
/// cell, linear A(z), the paper's 2.3 V, 0.16 Hz sine over 12.5 s with
/// outputs every 1/32 s. Run alone: `cargo bench --bench pnp -- adaptive_3d_gap`.
fn adaptive_3d_gap(c: &mut Criterion) {
    if !std::env::args().any(|a| a.contains("adaptive_3d_gap")) {
        return;
    }
    let _ = c;
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [128, 4, 16], 2e-9).expect("grid");
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).expect("problem");
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 0.16,
        phase: 0.0,
    };
    let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.03125).collect();
    let t0 = Instant::now();
    let run = s3
        .run_adaptive(&input, &times, &StepOptions3d::default())
        .expect("adaptive run");
    let secs = t0.elapsed().as_secs_f64();
    let (st, kr) = (run.steps, run.krylov);
    println!(
        "adaptive 3D 128x4x16, 2.3 V sine 0.16 Hz to 12.5 s (rtol 1e-4, atol 1e-6): {secs:.2} s; \
         steps {}, rejections {}, Newton failures {}, Newton iterations {} (max {} per stage), GMRES {} (+{} simplified); \
         q(12.5 s) = {:.4e} C, min C+ {:.3e}",
        st.steps,
        st.rejections,
        st.newton_failures,
        st.newton_iterations,
        st.max_newton_per_stage,
        kr.krylov_iterations,
        kr.krylov_iterations_simplified,
        run.samples.last().expect("sample").q_upper,
        run.samples.iter().fold(f64::INFINITY, |m, s| m.min(s.c_plus_min)),
    );
}

criterion_group!(benches, bench, newton_step_3d, adaptive_3d_gap);
criterion_main!(benches);
