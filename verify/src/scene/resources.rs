//! What a scene will cost, before it runs, and what each stage cost.
//!
//! **Estimates.** For every stage, peak memory ([`stage_memory`], above the
//! process baseline [`BASELINE_BYTES`]) and work, in the stage's own unit
//! ([`stage_work`]: FD cell-steps, series harmonic-point products, ledger
//! point-harmonic terms, …), each converted to predicted seconds by a
//! constant measured on this machine (2 cores; the constants below say
//! where they come from).
//!
//! **Budgets.** [`MEMORY_BUDGET`] is always enforced (at load, in
//! [`crate::scene::validate`]); the work budget [`WORK_BUDGET_SECONDS`] is
//! enforced by [`check_work`], which the `verify` binary calls for every
//! scene before running any, unless `--allow-long` is given.
//!
//! **Measurement.** [`PeakRss`] resets the kernel's resident high-water mark
//! of the process by writing `5` to `/proc/self/clear_refs` (Linux ≥ 4.0,
//! `Documentation/filesystems/proc.rst`), and reads `VmHWM` from
//! `/proc/self/status` after the stage: the peak resident set of the whole
//! process during the stage, baseline included. Elsewhere (or if either
//! file is unavailable) the peak is reported as 0.

use std::path::Path;

use super::load::scene_error;
use super::schema::{FdBoundary, Scene, Stage};
pub use super::validate::{
    memory_estimate, stage_memory, BASELINE_BYTES, MEMORY_BUDGET, PLOT_BYTES,
};
use crate::error::Result;
pub use crate::report::StageResources;

/// Work the run may plan for without `--allow-long` \[s of predicted wall
/// time\]: one hour.
pub const WORK_BUDGET_SECONDS: f64 = 3600.0;

/// Seconds per FD cell-step (one node advanced one time step, TR-BDF2 with
/// the separable solver): issue 15 measured ≈ 0.6 s per step on
/// 256×64×180 cells (2.99e6 nodes), 2.0e-7 s; rounded up.
pub const SECONDS_PER_CELL_STEP: f64 = 2.5e-7;

/// Seconds per boundary point-harmonic term of the verification family: every
/// step re-evaluates the model's φ, ψ and forcing (with their derivatives) at
/// each boundary node, point-wise over the N³ harmonics. Issue 15 measured
/// ≈ 20 ms a step on 8³ cells at N = 16 (386 boundary nodes × 4096 terms):
/// 1.3e-8 s.
pub const SECONDS_PER_BOUNDARY_TERM: f64 = 1.3e-8;

/// Seconds per ledger point-harmonic term (one (m, n, p) term of one point
/// evaluation of U2): fitted to the `claims` stage with a full Ψ, 4.8 s at
/// N = 64 and 31 s at N = 128 (after the issue-15 fix), T ≈ 1 s + 1.43e-5·N³;
/// with the ledger's ~1.4e4 point-evaluation equivalents per N³, 1.1e-9;
/// rounded up.
pub const SECONDS_PER_LEDGER_TERM: f64 = 1.2e-9;

/// Point-evaluation equivalents of the ledger per N³ (see
/// [`SECONDS_PER_LEDGER_TERM`]).
const LEDGER_POINTS: f64 = 1.3e4;

/// Seconds per multiply-add of a series contraction (matrixmultiply on one
/// core reaches ~2 GFLOP/s here; 1e-9 is conservative).
pub const SECONDS_PER_SERIES_TERM: f64 = 1e-9;

/// Seconds per 1D-work unit of the beam, stability and extremes stages (an
/// ODE step or a 1D cell-step): their default scenes take under 1 s.
pub const SECONDS_PER_SMALL_UNIT: f64 = 1e-6;

/// Predicted cost of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageEstimate {
    /// The stage.
    pub stage: Stage,
    /// Peak resident memory of the process during the stage, baseline
    /// included \[bytes\].
    pub memory_bytes: f64,
    /// The setting that needs the memory (JSON path; empty if none).
    pub memory_key: String,
    /// Work in the stage's unit ([`Self::work_unit`]).
    pub work: f64,
    /// What one unit of work is.
    pub work_unit: &'static str,
    /// Predicted wall time \[s\].
    pub seconds: f64,
}

/// Multiply-adds of one separable contraction of N harmonics on a G grid.
fn contraction(n: f64, g: [f64; 3]) -> f64 {
    n.powi(3) * g[2] + n * n * g[1] * g[2] + n * g[0] * g[1] * g[2]
}

/// Steps of FD level `i` (dt halves with the cells when `refine_dt`).
fn fd_steps(s: &Scene, i: usize) -> f64 {
    let fd = &s.fd;
    let refine = if fd.refine_dt {
        (fd.grids[i][0] as f64 / fd.grids[0][0] as f64).max(1.0)
    } else {
        1.0
    };
    (fd.t_end / fd.dt * refine).ceil()
}

/// Work of one stage, its unit and its predicted seconds.
pub fn stage_work(s: &Scene, stage: Stage) -> (f64, &'static str, f64) {
    let n = s.params.harmonics as f64;
    match stage {
        Stage::Fd => {
            let fd = &s.fd;
            let runs = match fd.boundary {
                FdBoundary::Verification => 1.0 + f64::from(u8::from(fd.manufactured)),
                FdBoundary::Physical => fd.inputs.len().max(1) as f64,
            };
            let w: f64 = (0..fd.grids.len())
                .map(|i| {
                    let nodes: f64 = fd.grids[i].iter().map(|&c| c as f64 + 1.0).product();
                    // + 1: the set-up and the model's boundary data count as a step.
                    nodes * (fd_steps(s, i) + 1.0) * runs
                })
                .sum();
            // fd.exact.time: one grid, one run per dt.
            let w = w + fd
                .exact
                .as_ref()
                .and_then(|e| e.time.as_ref())
                .map_or(0.0, |tm| {
                    let nodes: f64 = tm.cells.iter().map(|&c| c as f64 + 1.0).product();
                    let t = tm.times.iter().copied().fold(0.0, f64::max);
                    tm.dts
                        .iter()
                        .map(|dt| nodes * ((t / dt).ceil() + 1.0))
                        .sum()
                });
            // The verification family's model run evaluates the series at the
            // boundary nodes every step (the manufactured run is closed form).
            let boundary: f64 = match fd.boundary {
                FdBoundary::Verification => (0..fd.grids.len())
                    .map(|i| {
                        let g = fd.grids[i].map(|c| c as f64 + 1.0);
                        let inner: f64 = g.iter().map(|&c| (c - 2.0).max(0.0)).product();
                        (g.iter().product::<f64>() - inner) * n.powi(3) * (fd_steps(s, i) + 1.0)
                    })
                    .sum(),
                FdBoundary::Physical => 0.0,
            };
            (
                w + boundary,
                "cell-steps + boundary point-harmonic terms",
                w * SECONDS_PER_CELL_STEP + boundary * SECONDS_PER_BOUNDARY_TERM,
            )
        }
        Stage::Series => {
            let g = s.series.grid.map(|c| c as f64);
            let w: f64 = s
                .series
                .harmonics
                .iter()
                .chain([&s.series.reference_harmonics])
                .map(|&k| 3.0 * contraction(k as f64, g))
                .sum();
            (w, "harmonic-point products", w * SECONDS_PER_SERIES_TERM)
        }
        Stage::Claims => {
            let w = LEDGER_POINTS * n.powi(3);
            (w, "point-harmonic terms", 1.0 + w * SECONDS_PER_LEDGER_TERM)
        }
        Stage::Pareto => {
            let pa = &s.pareto;
            let fd: f64 = pa
                .fd_cells
                .iter()
                .map(|&c| 2.0 * (c as f64 + 1.0).powi(3) * (2.5 * c as f64 + 1.0))
                .sum::<f64>()
                // the physical FD against the exact solution: n×3×n, 30 steps
                + pa
                    .physical_cells
                    .iter()
                    .map(|&c| 4.0 * (c as f64 + 1.0).powi(2) * 31.0)
                    .sum::<f64>();
            let n_ref = 2.0 * pa.harmonics.iter().copied().max().unwrap_or(8) as f64;
            let series: f64 = pa
                .harmonics
                .iter()
                .map(|&k| 3.0 * contraction(k as f64, [32.0; 3]))
                .sum::<f64>()
                + contraction(n_ref, [32.0; 3]);
            (
                fd + series,
                "cell-steps + harmonic-point products",
                fd * SECONDS_PER_CELL_STEP + series * SECONDS_PER_SERIES_TERM,
            )
        }
        Stage::Stability => {
            let w = (s.stability.k_dt.len() * 4 * 2 * (s.stability.cells + 1) * 25) as f64;
            (w, "1D cell-steps", w * SECONDS_PER_SMALL_UNIT)
        }
        Stage::Beam => {
            let w = 1e4 * s.beam.cases.len().max(1) as f64;
            (w, "ODE steps", w * SECONDS_PER_SMALL_UNIT)
        }
        Stage::Linearisation => linearisation_work(s),
        Stage::Frequency => {
            let f = &s.frequency;
            let w = (f.points * (f.fd_cells_x + 1)) as f64;
            // Measured 0.28 s for 61 × 2001 node-solves on a loaded machine
            // (2.3e-6 s each); 1e-6 s each idle.
            (w, "1D node-solves", w * SECONDS_PER_SMALL_UNIT)
        }
        Stage::CouplingTips => {
            let c = &s.coupling_tips;
            let inputs = c.inputs.len().max(3) as f64;
            let nodes: f64 = c.fd_cells.iter().map(|&n| n as f64 + 1.0).product();
            let steps = (c.t_end / c.dt).round() + 1.0;
            // FD cell-steps; exact: modes × Talbot nodes per sample (a
            // chirp's Duhamel sum ~640 pieces per strided sample); PNP and
            // model: a fixed cost per sample.
            let fd = nodes * steps * inputs;
            let exact = c.exact_modes_z as f64
                * c.talbot_nodes as f64
                * steps
                * (2.0 + 640.0 / c.chirp_exact_stride as f64);
            let other = steps * inputs * (c.pnp_cells as f64 * 40.0 + 2e3);
            (
                fd + exact + other,
                "cell-steps + mode-inversions + 1D node-steps",
                fd * SECONDS_PER_CELL_STEP + (exact + other) * SECONDS_PER_SMALL_UNIT * 0.2,
            )
        }
        Stage::Extremes => {
            let w: f64 = s
                .extremes
                .cases
                .iter()
                .map(|c| {
                    let k = c
                        .params
                        .get("harmonics")
                        .and_then(|v| v.as_u64())
                        .map_or(n, |k| k as f64);
                    1e4 + 100.0 * k.powi(3)
                })
                .sum();
            (w, "point-harmonic terms", w * SECONDS_PER_SMALL_UNIT * 1e-2)
        }
    }
}

/// Every listed stage's estimate, in run order.
pub fn estimates(s: &Scene) -> Vec<StageEstimate> {
    s.stages
        .iter()
        .map(|&stage| {
            let (m, key) = stage_memory(s, stage);
            let (work, work_unit, seconds) = stage_work(s, stage);
            StageEstimate {
                stage,
                memory_bytes: BASELINE_BYTES + m,
                memory_key: key,
                work,
                work_unit,
                seconds,
            }
        })
        .collect()
}

/// Refuses a scene whose predicted time exceeds [`WORK_BUDGET_SECONDS`]
/// (the message gives each stage's work and seconds); `--allow-long` skips
/// this check, never the memory one.
pub fn check_work(file: &Path, s: &Scene) -> Result<()> {
    let est = estimates(s);
    let total: f64 = est.iter().map(|e| e.seconds).sum();
    if total > WORK_BUDGET_SECONDS {
        let worst = est
            .iter()
            .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
            .map(|e| {
                format!(
                    "stage {}: {:.3e} {} ≈ {:.0} s",
                    e.stage.name(),
                    e.work,
                    e.work_unit,
                    e.seconds
                )
            })
            .unwrap_or_default();
        return Err(scene_error(
            file,
            "stages",
            format!(
                "predicted to take about {:.1} h ({worst}), more than the {:.0} h work budget: lower the cost or pass --allow-long",
                total / 3600.0,
                WORK_BUDGET_SECONDS / 3600.0
            ),
        ));
    }
    Ok(())
}

/// The peak-RSS probe of one stage (see the module docs for the method).
#[derive(Debug)]
pub struct PeakRss;

impl PeakRss {
    /// Resets the process's high-water mark to its current resident set.
    pub fn start() -> PeakRss {
        let _ = std::fs::write("/proc/self/clear_refs", "5");
        PeakRss
    }

    /// VmHWM \[bytes\] since [`PeakRss::start`] (0 if unavailable).
    pub fn peak_bytes(&self) -> f64 {
        std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("VmHWM:"))
                    .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
            })
            .map_or(0.0, |kib| kib * 1024.0)
    }
}

/// Work of the stage \[1D cell-steps\] and its predicted seconds: ~30 Newton
/// iterations per steady solve, ~2000 cell-steps per output of a run.
fn linearisation_work(s: &Scene) -> (f64, &'static str, f64) {
    let c = &s.linearisation;
    let n = c.cells as f64 + 1.0;
    let runs = c.step.outputs as f64 + 60.0 * c.step.sine_periods;
    let w = n * (30.0 * c.voltages.len() as f64 + 2000.0 + 20.0 * runs);
    (w, "1D cell-steps", w * SECONDS_PER_SMALL_UNIT)
}
