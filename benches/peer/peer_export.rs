//! Exports one implicit TR-BDF2 stage of the FD engine for a side-by-side
//! peer comparison (SciPy, FiPy), with ipmc3d's own solutions and timings.
//!
//! ```text
//! cargo run --release --example peer_export -- --out DIR [--grid NX NY NZ] [--graded]
//! cargo run --release --example peer_export -- --out DIR --sweep1d
//! ```
//!
//! Stage mode writes into `DIR/<case>/`:
//! - `A.mtx`: A = M(αI − βL) [`ipmc3d::linalg::assemble::assemble`], Matrix Market
//!   coordinate, real symmetric (lower triangle), every unknown node Dirichlet-closed;
//! - `b.f64`: b = M r, r uniform in [−1, 1) from a fixed seed (raw little-endian f64);
//! - `x_separable.f64`, `x_pcg_line.f64`, `x_pcg_jacobi.f64`: ipmc3d's solutions of A x = b;
//! - `meta.json`: shape, α, β, tolerance, iteration counts and best-of-5 wall
//!   times on 1 and 2 rayon threads, measured in this process;
//! - `A.petsc`, `b.petsc`: the same A (full, not a triangle) and b in PETSc's
//!   binary format (big-endian; `MatLoad`/`VecLoad` distribute them over ranks);
//! - `axes.json`: per axis the dual-cell lengths V and face coefficients c of
//!   the grid, from which `benches/peer/petsc_dmda.py` assembles the same
//!   operator itself on a DMDA.
//!
//! `--time-only` writes nothing and prints one JSON line: the separable factor
//! and solve times (best of 5, 2 rayon threads), so that `run.sh` can
//! interleave ipmc3d and PETSc timings in one run.
//!
//! Sweep mode writes `DIR/sweep1d.json`: the 1D eigenmode problem
//! ψ_t = d ψ_xx − K ψ on [−h, h], ψ(±h) = 0, ψ(x, 0) = sin(π(x + h)/2h), exact
//! ψ = e^{−(dπ²/4h² + K)t} sin(π(x + h)/2h), run through [`ipmc3d::fd::integrate`]
//! (TR-BDF2, separable solver) on an nx × 3 × 3 grid whose y, z extents are so
//! wide (10³ m) that the in-plane coupling is ~10⁻⁹ of the x coupling: the 1D limit.

use std::f64::consts::PI;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::linalg::{assemble, AxisBc, LinearSolver, Pcg, PcgParams, Preconditioner, Separable};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ndarray::Array3;
use serde_json::{json, Value};

/// Relative residual ‖b − Ax‖/‖b‖ that every iterative solve (ours and the peer's) reaches.
const TOL: f64 = 1e-10;

#[derive(Parser)]
#[command(about = "Export an ipmc3d implicit stage (or the 1D sweep) for the peer benchmark")]
struct Cli {
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Cells per axis (default 64 64 64 uniform, 256 64 181 graded).
    #[arg(long, num_args = 3, value_names = ["NX", "NY", "NZ"])]
    grid: Option<Vec<usize>>,
    /// The graded physical grid (Table 1 box, tanh toward x = ±h, 5 nm first cell).
    #[arg(long)]
    graded: bool,
    /// Run the 1D eigenmode sweep instead of exporting a stage.
    #[arg(long)]
    sweep1d: bool,
    /// Only time the separable factor and solve (2 threads); print one JSON line.
    #[arg(long)]
    time_only: bool,
    /// Repetitions per timing (best of).
    #[arg(long, default_value_t = 5)]
    reps: usize,
}

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// The stage problem: grid, parameters, TR-BDF2 step.
struct Case {
    name: String,
    grid: Grid,
    params: Params,
    dt: f64,
}

fn case(cli: &Cli) -> Res<Case> {
    if cli.graded {
        let c = cli.grid.clone().unwrap_or_else(|| vec![256, 64, 181]);
        let p = Params::default();
        let grid = Grid::electrode_graded(&p, [c[0], c[1], c[2]], 5e-9)?;
        Ok(Case {
            name: format!("graded_{}x{}x{}", c[0], c[1], c[2]),
            grid,
            params: p,
            dt: 1e-3,
        })
    } else {
        let c = cli.grid.clone().unwrap_or_else(|| vec![64, 64, 64]);
        // Unit box, d = 1 m²/s, K = 1 1/s: a stage where diffusion matters (β/Δx² ≈ 60 α).
        let p = Mms::unit_params(1.0, 1.0);
        let grid = Grid::uniform(&p, [c[0], c[1], c[2]])?;
        Ok(Case {
            name: format!("uniform_{}x{}x{}", c[0], c[1], c[2]),
            grid,
            params: p,
            dt: 0.05,
        })
    }
}

/// Best of `reps` wall times [s] and the last result.
fn best<T>(reps: usize, mut f: impl FnMut() -> Res<T>) -> Res<(f64, T)> {
    let mut t_best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let v = f()?;
        t_best = t_best.min(t.elapsed().as_secs_f64());
        last = Some(v);
    }
    let v = last.ok_or("best: no repetition")?;
    Ok((t_best, v))
}

/// Uniform [−1, 1) from a 64-bit LCG (Knuth MMIX constants), top 53 bits.
fn random_rhs(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((s >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect()
}

fn write_f64(path: &Path, v: &[f64]) -> Res<()> {
    let mut w = BufWriter::new(File::create(path)?);
    for x in v {
        w.write_all(&x.to_le_bytes())?;
    }
    w.flush()?;
    Ok(())
}

/// Matrix Market coordinate, real symmetric: the lower triangle, 1-based.
fn write_mtx(path: &Path, a: &sprs::CsMat<f64>) -> Res<()> {
    let mut w = BufWriter::with_capacity(1 << 22, File::create(path)?);
    let lower: usize = a
        .outer_iterator()
        .enumerate()
        .map(|(r, row)| row.iter().filter(|(c, _)| *c <= r).count())
        .sum();
    writeln!(w, "%%MatrixMarket matrix coordinate real symmetric")?;
    writeln!(w, "% ipmc3d TR-BDF2 stage A = M(alpha I - beta L)")?;
    writeln!(w, "{} {} {}", a.rows(), a.cols(), lower)?;
    for (r, row) in a.outer_iterator().enumerate() {
        for (c, v) in row.iter().filter(|(c, _)| *c <= r) {
            // `{:e}` prints the shortest representation that round-trips.
            writeln!(w, "{} {} {:e}", r + 1, c + 1, v)?;
        }
    }
    w.flush()?;
    Ok(())
}

/// PETSc binary `Mat` (MATAIJ): class id, rows, cols, nnz, row lengths,
/// column indices (0-based), values; big-endian int32 / f64.
fn write_petsc_mat(path: &Path, a: &sprs::CsMat<f64>) -> Res<()> {
    let mut w = BufWriter::with_capacity(1 << 22, File::create(path)?);
    let i32be = |v: usize| -> Res<[u8; 4]> { Ok(i32::try_from(v)?.to_be_bytes()) };
    for v in [1_211_216, a.rows(), a.cols(), a.nnz()] {
        w.write_all(&i32be(v)?)?;
    }
    for row in a.outer_iterator() {
        w.write_all(&i32be(row.nnz())?)?;
    }
    for row in a.outer_iterator() {
        for (c, _) in row.iter() {
            w.write_all(&i32be(c)?)?;
        }
    }
    for row in a.outer_iterator() {
        for (_, v) in row.iter() {
            w.write_all(&v.to_be_bytes())?;
        }
    }
    w.flush()?;
    Ok(())
}

/// PETSc binary `Vec`: class id, length, values (big-endian).
fn write_petsc_vec(path: &Path, v: &[f64]) -> Res<()> {
    let mut w = BufWriter::new(File::create(path)?);
    w.write_all(&1_211_214i32.to_be_bytes())?;
    w.write_all(&i32::try_from(v.len())?.to_be_bytes())?;
    for x in v {
        w.write_all(&x.to_be_bytes())?;
    }
    w.flush()?;
    Ok(())
}

/// Separable factor and solve, best of `reps`, on 2 rayon threads; one JSON line.
fn time_only(c: &Case, reps: usize) -> Res<()> {
    let k = c.params.derived()?.k;
    let theta = ipmc3d::ode::trbdf2::TR_THETA * c.dt;
    let (alpha, beta) = (1.0 + theta * k, theta * c.params.d);
    let bc = [AxisBc::Dirichlet; 3];
    let (nx, ny, nz) = c.grid.shape();
    let shape = (nx - 2, ny - 2, nz - 2);
    let r3 = Array3::from_shape_vec(shape, random_rhs(shape.0 * shape.1 * shape.2, 20_261_213))?;
    let row: Res<Value> = pool(2)?.install(|| {
        let (t_fac, sep) = best(reps, || Ok(Separable::new(&c.grid, bc, alpha, beta)?))?;
        let (t_sep, _) = best(reps, || Ok(sep.solve(&r3)?))?;
        Ok(json!({"case": c.name, "threads": 2, "reps": reps,
                  "separable_factor_s": t_fac, "separable_solve_s": t_sep}))
    });
    println!("{}", row?);
    Ok(())
}

/// ‖b − Ax‖/‖b‖.
fn rel_residual(a: &sprs::CsMat<f64>, x: &[f64], b: &[f64]) -> f64 {
    let mut num = 0.0;
    for (r, row) in a.outer_iterator().enumerate() {
        let ax: f64 = row.iter().map(|(c, v)| v * x[c]).sum();
        num += (b[r] - ax).powi(2);
    }
    num.sqrt() / b.iter().map(|q| q * q).sum::<f64>().sqrt()
}

fn pool(n: usize) -> Res<rayon::ThreadPool> {
    Ok(rayon::ThreadPoolBuilder::new().num_threads(n).build()?)
}

fn export(cli: &Cli) -> Res<()> {
    let c = case(cli)?;
    if cli.time_only {
        return time_only(&c, cli.reps);
    }
    let dir = cli.out.join(&c.name);
    fs::create_dir_all(&dir)?;
    let k = c.params.derived()?.k;
    // First TR-BDF2 stage: (I − θ(dL − K))u = r, θ = γΔt/2 [Hosea1996 Eq (2.1)].
    let theta = ipmc3d::ode::trbdf2::TR_THETA * c.dt;
    let (alpha, beta) = (1.0 + theta * k, theta * c.params.d);
    let bc = [AxisBc::Dirichlet; 3];
    let (nx, ny, nz) = c.grid.shape();
    let shape = (nx - 2, ny - 2, nz - 2);
    let n = shape.0 * shape.1 * shape.2;
    eprintln!("{}: {n} unknowns, alpha {alpha:e}, beta {beta:e}", c.name);
    let t = Instant::now();
    let a = assemble::assemble(&c.grid, bc, alpha, beta);
    let t_assemble = t.elapsed().as_secs_f64();
    let m = assemble::volumes(&c.grid, bc);
    let r = random_rhs(n, 20_261_213);
    let b: Vec<f64> = r.iter().zip(&m).map(|(r, m)| r * m).collect();
    let r3 = Array3::from_shape_vec(shape, r)?;
    let t = Instant::now();
    write_mtx(&dir.join("A.mtx"), &a)?;
    eprintln!("  A.mtx written in {:.1} s", t.elapsed().as_secs_f64());
    write_f64(&dir.join("b.f64"), &b)?;
    write_petsc_mat(&dir.join("A.petsc"), &a)?;
    write_petsc_vec(&dir.join("b.petsc"), &b)?;
    let axes: Vec<Value> = c
        .grid
        .axes()
        .iter()
        .map(|ax| json!({"cells": ax.cells(), "volumes": ax.volumes(), "faces": ax.faces()}))
        .collect();
    let axes = json!({"axes": axes, "alpha": alpha, "beta": beta, "bc": "dirichlet on every face"});
    fs::write(dir.join("axes.json"), serde_json::to_string(&axes)?)?;

    let mut timings = serde_json::Map::new();
    for threads in [1usize, 2] {
        let tp = pool(threads)?;
        let row: Res<Value> = tp.install(|| {
            let (t_fac, sep) = best(cli.reps, || Ok(Separable::new(&c.grid, bc, alpha, beta)?))?;
            let (t_sep, (x_sep, _)) = best(cli.reps, || Ok(sep.solve(&r3)?))?;
            let mut row = json!({
                "separable_factor_s": t_fac,
                "separable_solve_s": t_sep,
            });
            for pc in Preconditioner::ALL {
                let (t_set, pcg) = best(5, || {
                    Ok(Pcg::new(
                        &c.grid,
                        bc,
                        alpha,
                        beta,
                        PcgParams {
                            preconditioner: pc,
                            tol: TOL,
                            max_iter: 100_000,
                        },
                    )?)
                })?;
                let (t_pcg, (x, info)) = best(5, || Ok(pcg.solve(&r3)?))?;
                row[format!("pcg_{}_setup_s", pc.name())] = json!(t_set);
                row[format!("pcg_{}_solve_s", pc.name())] = json!(t_pcg);
                row[format!("pcg_{}_iterations", pc.name())] = json!(info.iterations);
                row[format!("pcg_{}_residual", pc.name())] = json!(info.residual);
                if threads == 2 {
                    let xs: Vec<f64> = x.iter().copied().collect();
                    write_f64(&dir.join(format!("x_pcg_{}.f64", pc.name())), &xs)?;
                }
            }
            if threads == 2 {
                let xs: Vec<f64> = x_sep.iter().copied().collect();
                write_f64(&dir.join("x_separable.f64"), &xs)?;
                let res = rel_residual(&a, &xs, &b);
                row["separable_residual"] = json!(res);
            }
            eprintln!("  threads {threads}: {row}");
            Ok(row)
        });
        timings.insert(format!("threads_{threads}"), row?);
    }
    let meta = json!({
        "case": c.name,
        "unknowns": n,
        "nnz": a.nnz(),
        "shape_unknowns": [shape.0, shape.1, shape.2],
        "cells": c.grid.cell_count(),
        "dt_s": c.dt,
        "theta_s": theta,
        "alpha": alpha,
        "beta": beta,
        "d_m2_per_s": c.params.d,
        "k_per_s": k,
        "min_cell_x_m": c.grid.x.min_cell(),
        "tolerance": TOL,
        "rhs_seed": 20_261_213,
        "rhs": "b = M r, r uniform in [-1, 1)",
        "assemble_s": t_assemble,
        "timings": Value::Object(timings),
        "note": "times are best of 5 in one process; solve times exclude factor/setup",
    });
    fs::write(dir.join("meta.json"), serde_json::to_string_pretty(&meta)?)?;
    Ok(())
}

/// ψ = e^{−σt} sin(k(x + h)), φ = −ψ/k², constant in y and z.
struct Mode1d {
    h: f64,
    k: f64,
    sigma: f64,
}

impl Field for Mode1d {
    fn phi(&self, p: Point) -> ipmc3d::error::Result<f64> {
        Ok(-self.psi(p)? / (self.k * self.k))
    }
    fn psi(&self, p: Point) -> ipmc3d::error::Result<f64> {
        Ok((-self.sigma * p.t).exp() * (self.k * (p.x + self.h)).sin())
    }
}

/// The 1D problem shared with `benches/peer/fipy1d.py`: d = 1, K = 1, h = ½, t_end = 0.1.
fn sweep1d(cli: &Cli) -> Res<()> {
    let p = Params {
        w: 1e3,
        l: 1e3,
        ..Mms::unit_params(1.0, 1.0)
    };
    let k = PI / (2.0 * p.h);
    let f = Mode1d {
        h: p.h,
        k,
        sigma: p.d * k * k + p.derived()?.k,
    };
    let t_end = 0.1;
    // One thread: a 1D problem of ≤ 513 × 4 × 4 nodes has no parallel work, and
    // the peer (FiPy with SciPy's SuperLU) runs on one thread too.
    let tp = pool(1)?;
    let mut rows = Vec::new();
    for nx in [16usize, 32, 64, 128, 256, 512] {
        for steps in [2usize, 4, 8, 16, 32, 64, 128, 256] {
            let grid = Grid::uniform(&p, [nx, 3, 3])?;
            let o = RunOptions::new(Scheme::TrBdf2, t_end / steps as f64, vec![t_end]);
            let fam = BoundaryFamily::Verification { field: &f };
            let (secs, sol) = tp.install(|| best(5, || Ok(integrate(&grid, &p, fam, &o)?)))?;
            let amp = (-f.sigma * t_end).exp();
            let err = max_error(&grid, &sol.psi[0], t_end, &|q| f.psi(q))? / amp;
            rows.push(json!({"nx": nx, "steps": steps, "rel_max_error": err, "seconds": secs}));
        }
    }
    let out = json!({
        "problem": "psi_t = d psi_xx - K psi on [-h, h], psi(+-h) = 0, psi0 = sin(pi (x + h) / 2h)",
        "d": p.d, "K": p.derived()?.k, "h": p.h, "t_end": t_end,
        "method": "ipmc3d fd::integrate, TR-BDF2, separable solver, nx x 3 x 3 grid (W = L = 1e3 m)",
        "error": "max over nodes |psi - exact| / exact amplitude at t_end",
        "timing": "best of 5, whole integrate call (setup, steps, output), 1 rayon thread",
        "rows": rows,
    });
    fs::create_dir_all(&cli.out)?;
    fs::write(
        cli.out.join("sweep1d.json"),
        serde_json::to_string_pretty(&out)?,
    )?;
    Ok(())
}

fn main() -> Res<()> {
    let cli = Cli::parse();
    if cli.sweep1d {
        sweep1d(&cli)
    } else {
        export(&cli)
    }
}
