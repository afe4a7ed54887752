//! FD step throughput: Laplacian apply vs a STREAM-like triad (roofline),
//! implicit stage solves with the separable direct solver and PCG, one
//! physical step, threads 1 vs 2.
//!
//! `cargo bench --bench fd_step` (prints the roofline fraction and wall times;
//! criterion keeps its own statistics).
//!
//! Seen 2026-12-13 on the shared 2-core AMD EPYC VM (load average 3–5 from
//! other builds, so most two-thread numbers are not a scaling measurement):
//! before the perf branch: triad 14–15 GB/s with 1 or 2 threads; Laplacian
//! 370–516 Mcell-updates/s, 41–58 % of the triad; stage solve 128×64×64
//! separable 0.035 s, PCG-line 1.75 s (69 iterations, tol 1e-10); graded
//! 256×64×181 separable 0.33–0.49 s, PCG-line 0.35–0.42 s (2 iterations at
//! dt = 1 ms); physical TR-BDF2 step 256×64×181 1.8–2.7 s (load 4–8); re-run
//! at load ~3 just before the changes: Laplacian 57 % / 64 % (1 / 2 threads),
//! graded separable 0.164 s / 0.172 s, physical step 1.12 s / 0.99 s.
//! After it (GEMM in-plane transforms, blocked Thomas, AVX2 stencil), load 3–4,
//! 1 / 2 threads: triad 14.4 / 21.1 GB/s; Laplacian 546 / 869 Mcell-updates/s,
//! 61 / 66 % of the triad (criterion medians 5.72 / 3.55 ms against the
//! triad's 5.14 / 3.64 ms: 60 / 68 %); graded 256×64×181 separable 0.143 /
//! 0.084 s, PCG-line 0.175 / 0.110 s; 128×64×64 separable 0.015 / 0.008 s,
//! PCG-line 0.83 / 0.51 s; physical step 0.90 / 0.52 s. At load ~4 the two
//! threads often get one core: then every two-thread number equals the
//! one-thread one.

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use ipmc3d::fd::manufactured::Mms;
use ipmc3d::fd::{integrate, laplacian, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::linalg::{
    AxisBc, Line, LineParams, LinearSolver, Pcg, PcgParams, Preconditioner, Separable,
    SolverDecision,
};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;
use ndarray::Array3;
use rayon::prelude::*;

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

/// Best of `reps` wall times [s].
fn best(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The graded physical grid: Table 1 box, 256×64×181 cells, 5 nm first cell at both electrodes.
fn physical_grid() -> (Params, Grid) {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [256, 64, 181], 5e-9).unwrap();
    (p, g)
}

fn triad(a: &mut [f64], b: &[f64], c: &[f64]) {
    a.par_iter_mut()
        .zip(b.par_iter().zip(c))
        .for_each(|(a, (b, c))| *a = b + 3.0 * c);
}

/// The best of 10 triads a = b + 3c [s]: the bandwidth reference of the
/// roofline and of the line solve's streaming floor.
fn triad_seconds(a: &mut [f64], b: &[f64], c: &[f64]) -> f64 {
    best(10, || {
        triad(a, b, c);
        black_box(&*a);
    })
}

fn roofline(c: &mut Criterion) {
    let (_, g) = physical_grid();
    let n = g.shape().0 * g.shape().1 * g.shape().2;
    let u = Array3::from_elem(g.shape(), 1.0);
    let mut out = Array3::zeros(g.shape());
    let b = vec![1.0f64; n];
    let cc = vec![2.0f64; n];
    let mut a = vec![0.0f64; n];
    for threads in [1, 2] {
        let tp = pool(threads);
        tp.install(|| {
            let t_triad = triad_seconds(&mut a, &b, &cc);
            let t_lap = best(10, || {
                laplacian::apply(&g, &u, &mut out);
                black_box(&out);
            });
            // STREAM convention: triad moves 3 arrays; the stencil at least 2 (u in, out).
            let triad_bw = 24.0 * n as f64 / t_triad;
            let lap_bw = 16.0 * n as f64 / t_lap;
            println!(
                "threads {threads}: triad {:.2} GB/s; laplacian {:.1} Mcell-updates/s, {:.2} GB/s = {:.0} % of triad",
                triad_bw / 1e9,
                n as f64 / t_lap / 1e6,
                lap_bw / 1e9,
                100.0 * lap_bw / triad_bw
            );
        });
        let mut grp = c.benchmark_group(format!("roofline_t{threads}"));
        grp.sample_size(10);
        grp.bench_function("triad", |bch| {
            bch.iter(|| tp.install(|| triad(&mut a, &b, &cc)))
        });
        grp.bench_function("laplacian_256x64x181", |bch| {
            bch.iter(|| tp.install(|| laplacian::apply(&g, &u, &mut out)))
        });
        grp.finish();
    }
}

fn stage_solves(c: &mut Criterion) {
    let (p, g) = physical_grid();
    let k = p.derived().unwrap().k;
    let bc = [AxisBc::Dirichlet; 3];
    let th = 1e-3 * ipmc3d::ode::trbdf2::TR_THETA;
    let (alpha, beta) = (1.0 + th * k, th * p.d);
    let pu = Mms::unit_params(1.0, 1.0);
    let gu = Grid::uniform(&pu, [128, 64, 64]).unwrap();
    let cases = [
        ("uniform_128x64x64", &gu, 1.01, 0.01),
        ("graded_256x64x181", &g, alpha, beta),
    ];
    for threads in [1, 2] {
        let tp = pool(threads);
        for (name, grid, a, b) in cases {
            let sep = tp.install(|| {
                let sep = Separable::new(grid, bc, a, b).unwrap();
                let (nx, ny, nz) = grid.shape();
                let r = Array3::from_shape_fn((nx - 2, ny - 2, nz - 2), |(i, j, k)| {
                    ((i * 7 + j * 3 + k) % 11) as f64 - 5.0
                });
                let t_sep = best(3, || {
                    black_box(sep.solve(&r).unwrap());
                });
                let pcg = Pcg::new(grid, bc, a, b, PcgParams { preconditioner: Preconditioner::Line, tol: 1e-10, max_iter: 10_000 }).unwrap();
                let mut iters = 0;
                let t_pcg = best(2, || {
                    let (u, info) = pcg.solve(&r).unwrap();
                    iters = info.iterations;
                    black_box(u);
                });
                println!(
                    "threads {threads} {name} stage solve: separable {t_sep:.3} s, pcg-line {t_pcg:.3} s ({iters} iterations, tol 1e-10)"
                );
                (sep, r)
            });
            let mut grp = c.benchmark_group(format!("stage_t{threads}"));
            grp.sample_size(10);
            grp.bench_function(format!("separable_{name}"), |bch| {
                bch.iter(|| tp.install(|| sep.0.solve(&sep.1).unwrap()))
            });
            grp.finish();
        }
        tp.install(|| {
            // One full physical step (coupled 2×2-block separable solves, setup included).
            let o = RunOptions::new(Scheme::TrBdf2, 1e-3, vec![1e-3]);
            let fam = BoundaryFamily::Physical {
                input: VoltageInput::Constant { value: 1.0 },
                electrodes: ElectrodeProfile::Linear {
                    a_l: p.a_l.at(1.0),
                },
        electrode_field: None,
            };
            let t_phys = best(2, || {
                black_box(integrate(&g, &p, fam, &o).unwrap());
            });
            println!(
                "threads {threads} physical TR-BDF2 step 256x64x181 (setup + 2 coupled solves): {t_phys:.3} s"
            );
        });
    }
}

/// Arrays of 8·N bytes the line solver must move in `passes` passes. One or
/// two passes (the a priori bound q^p ≤ tol) run fused in one sweep: r is
/// read and u written once, the increments stay in cache (the halo slabs
/// re-read at the ends of each task's range, 2 of 62 rows per task, are not
/// counted). More passes: pass 0 reads r and writes δ_0; a middle pass
/// reads δ and writes δ′ and u (plus reading u from the third pass on); the
/// last pass (predicted one pass ahead) reads δ and writes u (plus reading u
/// from the third pass on). Write-allocate is not counted (the STREAM
/// convention of the triad).
fn line_arrays(passes: usize) -> usize {
    match passes {
        0 => 0,
        1 | 2 => 2,
        p => {
            2 + (1..p - 1)
                .map(|k| if k == 1 { 3 } else { 4 })
                .sum::<usize>()
                + 3
        }
    }
}

/// CPU seconds of this process (user + system, all threads) from
/// `/proc/self/stat` (10 ms ticks; 0 where it cannot be read). Unlike wall
/// time it does not count the time slices other processes take.
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let f: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// CPU seconds per call of `f` over `reps` calls.
fn cpu_per_call(reps: usize, mut f: impl FnMut()) -> f64 {
    let c0 = cpu_seconds();
    for _ in 0..reps {
        f();
    }
    (cpu_seconds() - c0) / reps as f64
}

/// The graded 256×64×181 TR stage: separable vs the x-line solver in one run,
/// and the line solver against its streaming floor (bytes it must move over
/// the triad bandwidth measured here), in wall time (best of 10) and, on one
/// thread, in CPU time (the load's time slices excluded). With
/// `PEER_LINE_JSON=path` the one-thread figures are also written there as
/// JSON (the `graded_line` entry of `results/peer/results.json`).
fn line_vs_separable(c: &mut Criterion) {
    let (p, g) = physical_grid();
    let k = p.derived().unwrap().k;
    let bc = [AxisBc::Dirichlet; 3];
    let th = 1e-3 * ipmc3d::ode::trbdf2::TR_THETA;
    let (alpha, beta) = (1.0 + th * k, th * p.d);
    let (nx, ny, nz) = g.shape();
    let shape = (nx - 2, ny - 2, nz - 2);
    let n = shape.0 * shape.1 * shape.2;
    let r = Array3::from_shape_fn(shape, |(i, j, k)| ((i * 7 + j * 3 + k) % 11) as f64 - 5.0);
    let sep = Separable::new(&g, bc, alpha, beta).unwrap();
    let line = Line::new(&g, bc, alpha, beta, LineParams::default()).unwrap();
    let d = SolverDecision::decide(&g, bc, alpha, beta).unwrap();
    println!(
        "graded 256x64x181 auto: {} ({}); {} line factorisation(s), a priori passes {:?}",
        d.solver,
        d.reason,
        line.factorisations(),
        line.passes_bound()
    );
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load0 = load();
    let b = vec![1.0f64; n];
    let cc = vec![2.0f64; n];
    let mut a = vec![0.0f64; n];
    for threads in [1, 2] {
        let tp = pool(threads);
        tp.install(|| {
            let t_triad = triad_seconds(&mut a, &b, &cc);
            let bw = 24.0 * n as f64 / t_triad;
            let (us, _) = sep.solve(&r).unwrap();
            let (ul, info) = line.solve(&r).unwrap();
            let diff = ul.iter().zip(&us).fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()))
                / us.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let t_sep = best(5, || {
                black_box(sep.solve(&r).unwrap());
            });
            let t_line = best(10, || {
                black_box(line.solve(&r).unwrap());
            });
            let bytes = 8.0 * (n * line_arrays(info.iterations)) as f64;
            let floor = bytes / bw;
            println!(
                "threads {threads} graded 256x64x181 TR stage: separable {t_sep:.4} s, line {t_line:.4} s \
                 ({} passes, residual bound {:.1e}, rel. diff to separable {diff:.1e}); separable/line {:.1}x; \
                 triad {:.2} GB/s, line moves {:.1} MB, floor {:.4} s, line/floor {:.2}",
                info.iterations,
                info.residual,
                t_sep / t_line,
                bw / 1e9,
                bytes / 1e6,
                floor,
                t_line / floor
            );
            if threads == 1 {
                // One pool thread; the caller sleeps in `install`: the process's
                // CPU time is the solve's (and the triad's).
                let c_triad = cpu_per_call(100, || {
                    triad(&mut a, &b, &cc);
                    black_box(&a);
                });
                let c_line = cpu_per_call(40, || {
                    black_box(line.solve(&r).unwrap());
                });
                let c_floor = bytes / (24.0 * n as f64 / c_triad);
                println!(
                    "threads 1 CPU time: triad {c_triad:.4} s ({:.2} GB/s), line {c_line:.4} s, floor {c_floor:.4} s, line/floor {:.2}",
                    24.0 * n as f64 / c_triad / 1e9,
                    c_line / c_floor
                );
                if let Ok(path) = std::env::var("PEER_LINE_JSON") {
                    let j = serde_json::json!({
                        "grid": "graded_256x64x181",
                        "solver": "linalg::Line (fused two-pass x-line Jacobi), 1 rayon thread",
                        "passes": info.iterations,
                        "residual_bound": info.residual,
                        "max_rel_diff_vs_separable": diff,
                        "separable_s": t_sep,
                        "ipmc3d_s": t_line,
                        "triad_gb_s": bw / 1e9,
                        "floor_bytes": bytes,
                        "floor_s": floor,
                        "ratio_floor": t_line / floor,
                        "cpu_ipmc3d_s": c_line,
                        "cpu_triad_gb_s": 24.0 * n as f64 / c_triad / 1e9,
                        "cpu_floor_s": c_floor,
                        "cpu_ratio_floor": c_line / c_floor,
                        "load_start": load0.trim(),
                        "load_end": load().trim(),
                    });
                    std::fs::write(&path, j.to_string()).unwrap();
                }
            }
        });
        let mut grp = c.benchmark_group(format!("line_t{threads}"));
        grp.sample_size(10);
        grp.bench_function("separable_graded_256x64x181", |bch| {
            bch.iter(|| tp.install(|| sep.solve(&r).unwrap()))
        });
        grp.bench_function("line_graded_256x64x181", |bch| {
            bch.iter(|| tp.install(|| line.solve(&r).unwrap()))
        });
        grp.bench_function("triad", |bch| {
            bch.iter(|| tp.install(|| triad(&mut a, &b, &cc)))
        });
        grp.finish();
    }
}

criterion_group!(benches, line_vs_separable, roofline, stage_solves);
criterion_main!(benches);
