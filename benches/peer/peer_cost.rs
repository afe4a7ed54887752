//! Cost growth and thread scaling of ipmc3d's kernels, for `benches/peer/run.sh`.
//!
//! ```text
//! cargo run --release --example peer_cost -- scaling [--max-cells 384] [--mem-gib 6]
//! cargo run --release --example peer_cost -- kernels [--rounds 3]
//! ```
//!
//! `scaling` prints one JSON document: the separable factor and solve times
//! (best of 3, 1 above 10⁷ unknowns; 2 rayon threads) of one TR-BDF2 stage
//! (αI − βL)u = r against the number of unknowns, for three families —
//! uniform unit cubes n³ (the stage of `peer_export`), graded cubes n³ (the
//! Table 1 box, tanh toward x = ±h with a 5 nm first cell) and the physical
//! 256 × 64 × n_z grid with n_z around 181 — with, per axis, whether the
//! in-plane transform took the DST/DCT fast path (`Eigen1d::is_fast`). Grids
//! whose estimated footprint exceeds `--mem-gib` are skipped and listed.
//!
//! `kernels` times four kernels on 1 and 2 rayon threads, the two pools
//! alternating within each of `--rounds` rounds so both see the same machine
//! load: the Laplacian apply (`fd::laplacian::apply`, 128³ cells), the
//! separable solve (graded 256 × 64 × 181), Jacobi-PCG (uniform 64³ stage,
//! tolerance 10⁻¹⁰) and the U2 series on a 128³ tensor grid (N = 32, paper
//! Eq (22), `model::series::U2Series::grid`).

use std::hint::black_box;
use std::time::Instant;

use clap::{Parser, Subcommand};
use ipmc3d::fd::laplacian;
use ipmc3d::fd::manufactured::Mms;
use ipmc3d::linalg::{AxisBc, Eigen1d, LinearSolver, Pcg, PcgParams, Preconditioner, Separable};
use ipmc3d::mesh::Grid;
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::Params;
use ndarray::Array3;
use serde_json::{json, Value};

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

#[derive(Parser)]
#[command(about = "Cost growth and thread scaling of ipmc3d's kernels")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Separable stage time against unknowns.
    Scaling {
        /// Largest cube edge in cells.
        #[arg(long, default_value_t = 384)]
        max_cells: usize,
        /// Skip grids whose estimated footprint exceeds this [GiB].
        #[arg(long, default_value_t = 6.0)]
        mem_gib: f64,
    },
    /// 1- vs 2-thread times of four kernels.
    Kernels {
        /// Alternating 1/2-thread rounds.
        #[arg(long, default_value_t = 3)]
        rounds: usize,
    },
}

const BC: [AxisBc; 3] = [AxisBc::Dirichlet; 3];

/// Best of `reps` wall times [s].
fn best(reps: usize, mut f: impl FnMut() -> Res<()>) -> Res<f64> {
    let mut t_best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        f()?;
        t_best = t_best.min(t.elapsed().as_secs_f64());
    }
    Ok(t_best)
}

fn pool(n: usize) -> Res<rayon::ThreadPool> {
    Ok(rayon::ThreadPoolBuilder::new().num_threads(n).build()?)
}

/// Uniform [−1, 1) from the LCG of `peer_export`.
fn random(shape: (usize, usize, usize), seed: u64) -> Res<Array3<f64>> {
    let mut s = seed;
    let n = shape.0 * shape.1 * shape.2;
    let v = (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((s >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect();
    Ok(Array3::from_shape_vec(shape, v)?)
}

/// The stage of `peer_export`: grid and (α, β).
fn stage(graded: bool, cells: [usize; 3]) -> Res<(Grid, f64, f64)> {
    let (grid, p, dt) = if graded {
        let p = Params::default();
        (Grid::electrode_graded(&p, cells, 5e-9)?, p, 1e-3)
    } else {
        let p = Mms::unit_params(1.0, 1.0);
        (Grid::uniform(&p, cells)?, p, 0.05)
    };
    let theta = ipmc3d::ode::trbdf2::TR_THETA * dt;
    let k = p.derived()?.k;
    Ok((grid, 1.0 + theta * k, theta * p.d))
}

fn unknowns(g: &Grid) -> (usize, usize, usize) {
    let (nx, ny, nz) = g.shape();
    (nx - 2, ny - 2, nz - 2)
}

/// Bytes the separable solve holds at its peak: r, the transformed copy, the
/// Thomas work array and the result (4 N), the factor c′ and 1/pivot (2 N),
/// and the dense in-plane matrices.
fn footprint(cells: [usize; 3]) -> f64 {
    let n = (cells[0] - 1) * (cells[1] - 1) * (cells[2] - 1);
    8.0 * (6 * n + 4 * (cells[1] * cells[1] + cells[2] * cells[2])) as f64
}

fn scaling(max_cells: usize, mem_gib: f64) -> Res<Value> {
    let mut families: Vec<(&str, bool, Vec<[usize; 3]>)> = Vec::new();
    let cubes: Vec<usize> = [32usize, 48, 64, 96, 128, 160, 192, 256, 320, 384, 448, 512]
        .into_iter()
        .filter(|n| *n <= max_cells)
        .collect();
    families.push(("uniform", false, cubes.iter().map(|&n| [n; 3]).collect()));
    // Prime edges: no fast transform length anywhere (2n = 2·prime).
    let primes: Vec<usize> = [31usize, 61, 127, 181, 251, 331]
        .into_iter()
        .filter(|n| *n <= max_cells)
        .collect();
    families.push((
        "uniform_prime",
        false,
        primes.iter().map(|&n| [n; 3]).collect(),
    ));
    families.push(("graded", true, cubes.iter().map(|&n| [n; 3]).collect()));
    families.push((
        "graded_physical_nz",
        true,
        [160usize, 175, 180, 181, 189, 192, 200, 210]
            .into_iter()
            .map(|nz| [256, 64, nz])
            .collect(),
    ));
    let tp = pool(2)?;
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for (family, graded, grids) in families {
        for cells in grids {
            let bytes = footprint(cells);
            if bytes > mem_gib * (1u64 << 30) as f64 {
                skipped.push(json!({"family": family, "cells": cells, "estimated_bytes": bytes}));
                continue;
            }
            let (grid, alpha, beta) = stage(graded, cells)?;
            let shape = unknowns(&grid);
            let n = shape.0 * shape.1 * shape.2;
            let reps = if n > 10_000_000 { 1 } else { 3 };
            let r = random(shape, 20_261_213)?;
            let fast = [
                Eigen1d::new(&grid.y, BC[1]).is_fast(),
                Eigen1d::new(&grid.z, BC[2]).is_fast(),
            ];
            let row: Res<Value> = tp.install(|| {
                let t = Instant::now();
                let sep = Separable::new(&grid, BC, alpha, beta)?;
                let mut t_fac = t.elapsed().as_secs_f64();
                if reps > 1 {
                    t_fac = t_fac.min(best(reps - 1, || {
                        black_box(Separable::new(&grid, BC, alpha, beta)?);
                        Ok(())
                    })?);
                }
                let t_sol = best(reps, || {
                    black_box(sep.solve(&r)?);
                    Ok(())
                })?;
                Ok(json!({
                    "family": family, "cells": cells, "unknowns": n,
                    "fast_y": fast[0], "fast_z": fast[1],
                    "factor_s": t_fac, "solve_s": t_sol, "reps": reps,
                    "estimated_bytes": bytes,
                }))
            });
            let row = row?;
            eprintln!("  {row}");
            rows.push(row);
        }
    }
    Ok(json!({
        "threads": 2,
        "what": "separable factor and solve of one TR-BDF2 stage (alpha I - beta L) u = r, Dirichlet on every face",
        "timing": "best of 3 (1 above 1e7 unknowns), wall clock, 2 rayon threads",
        "memory_limit_gib": mem_gib,
        "rows": rows,
        "skipped_memory": skipped,
    }))
}

/// One kernel on the current pool: best of 5 [s].
type Kernel<'a> = Box<dyn Fn() -> Res<()> + Sync + 'a>;

fn kernels(rounds: usize) -> Res<Value> {
    // Laplacian apply, 128³ cells, uniform unit box.
    let (g_lap, _, _) = stage(false, [128; 3])?;
    let u_lap = random(g_lap.shape(), 1)?;
    // Separable solve on the graded physical grid.
    let (g_sep, a_sep, b_sep) = stage(true, [256, 64, 181])?;
    let sep = Separable::new(&g_sep, BC, a_sep, b_sep)?;
    let r_sep = random(unknowns(&g_sep), 20_261_213)?;
    // Jacobi-PCG on the uniform 64³ stage.
    let (g_pcg, a_pcg, b_pcg) = stage(false, [64; 3])?;
    let params = PcgParams {
        preconditioner: Preconditioner::Jacobi,
        tol: 1e-10,
        max_iter: 100_000,
    };
    let pcg = Pcg::new(&g_pcg, BC, a_pcg, b_pcg, params)?;
    let r_pcg = random(unknowns(&g_pcg), 20_261_213)?;
    // U2 series, N = 32, on a 128³ tensor grid (the test problem of benches/series.rs).
    let mut p = Params {
        harmonics: 32,
        ..Params::default()
    };
    p.upsilon = [0.7e3, 0.3e3, -0.2e3, 1.1e6, -0.9e6, 0.4e6, 2.0e8, 0.5];
    p.gamma = [3.0e5, -1.5e5, 4.0e8];
    let d = p.derived()?;
    let series = U2Series::new(Coefficients::new(
        &p,
        &d,
        CoefficientReading::GramProjection,
        PsiReading::Printed,
    )?);
    let lin = |lo: f64, hi: f64| -> Vec<f64> {
        (0..128)
            .map(|i| lo + (hi - lo) * (i as f64 + 0.5) / 128.0)
            .collect()
    };
    let (xs, ys, zs) = (lin(-p.h, p.h), lin(0.0, p.w), lin(0.0, p.l));

    let ks: Vec<(&str, String, Kernel)> = vec![
        (
            "laplacian_apply",
            "fd::laplacian::apply, uniform 128^3 cells (129^3 nodes)".into(),
            Box::new(|| {
                let mut out = Array3::zeros(g_lap.shape());
                laplacian::apply(&g_lap, &u_lap, &mut out);
                black_box(out);
                Ok(())
            }),
        ),
        (
            "separable_solve",
            "Separable::solve, graded 256x64x181 stage (2 891 700 unknowns)".into(),
            Box::new(|| {
                black_box(sep.solve(&r_sep)?);
                Ok(())
            }),
        ),
        (
            "pcg_jacobi",
            "Pcg::solve (Jacobi, tol 1e-10), uniform 64^3 stage (250 047 unknowns)".into(),
            Box::new(|| {
                black_box(pcg.solve(&r_pcg)?);
                Ok(())
            }),
        ),
        (
            "model_series",
            "U2Series::grid, N = 32 harmonics, 128^3 tensor grid (paper Eq (22))".into(),
            Box::new(|| {
                black_box(series.grid(&xs, &ys, &zs, SeriesQuantity::Value)?);
                Ok(())
            }),
        ),
    ];
    let pools = [pool(1)?, pool(2)?];
    let mut best_t = vec![[f64::INFINITY; 2]; ks.len()];
    let mut per_round = vec![Vec::new(); ks.len()];
    for _ in 0..rounds {
        for (i, (_, _, k)) in ks.iter().enumerate() {
            let mut t = [0.0; 2];
            for (j, tp) in pools.iter().enumerate() {
                t[j] = tp.install(|| best(3, k))?;
                best_t[i][j] = best_t[i][j].min(t[j]);
            }
            per_round[i].push(t[0] / t[1]);
        }
    }
    let rows: Vec<Value> = ks
        .iter()
        .enumerate()
        .map(|(i, (name, what, _))| {
            let [t1, t2] = best_t[i];
            json!({
                "kernel": name, "what": what,
                "threads_1_s": t1, "threads_2_s": t2,
                "speedup": t1 / t2, "efficiency": t1 / t2 / 2.0,
                "speedup_per_round": per_round[i],
            })
        })
        .collect();
    Ok(json!({
        "timing": "best of 3 per pool and round; pools of 1 and 2 rayon threads alternate within each round",
        "rounds": rounds,
        "rows": rows,
    }))
}

fn main() -> Res<()> {
    let cli = Cli::parse();
    let out = match cli.cmd {
        Cmd::Scaling { max_cells, mem_gib } => scaling(max_cells, mem_gib)?,
        Cmd::Kernels { rounds } => kernels(rounds)?,
    };
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
