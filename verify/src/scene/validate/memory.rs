//! The resource guard: a scene's peak memory, estimated from its settings
//! before anything is allocated, against a fixed budget.

use std::path::Path;

use super::super::load::scene_error;
use super::super::schema::{BeamCase, Scene, Stage};
use crate::error::Result;

/// Memory the run may plan for \[bytes\]: 16 GiB of the machine's 24.
pub const MEMORY_BUDGET: f64 = 16.0 * 1024.0 * 1024.0 * 1024.0;

/// Bytes of one series evaluation with `n` harmonics per axis on a
/// `g[0]×g[1]×g[2]` tensor grid: the a, c and weight tensors (n³ each), the
/// contraction temporaries n²·g_z and n·g_y·g_z, the result, and the 1D tables.
fn series_bytes(n: f64, g: [f64; 3]) -> f64 {
    8.0 * (4.0 * n.powi(3)
        + n * n * g[2]
        + n * g[1] * g[2]
        + g[0] * g[1] * g[2]
        + 6.0 * n * (g[0] + g[1] + g[2]))
}

/// Bytes of one FD run on `cells` with `outputs` stored snapshots (φ and ψ
/// each): ~24 work arrays (φ, ψ, stage vectors, right-hand sides,
/// transforms), 3 more for the model's reference field and the kept finest
/// level, and for PCG the assembled 7-point matrix (value + index per
/// nonzero) and its preconditioner. Cells are counted in f64, so an absurd
/// count cannot wrap.
fn fd_bytes(cells: [usize; 3], outputs: usize, pcg: bool) -> f64 {
    let nodes: f64 = cells.iter().map(|&c| c as f64 + 1.0).product();
    let arrays = 27.0 + 2.0 * outputs as f64 + if pcg { 7.0 * 2.0 + 4.0 } else { 0.0 };
    8.0 * nodes * arrays
}

/// Resident memory of the `verify` process before any stage allocates
/// \[bytes\]: code, the bundled font, the rayon pool, the scene. Measured
/// as VmHWM of stages that allocate almost nothing and plot nothing (a beam
/// stage without cases 5.45 MiB, extremes without cases 5.37 MiB, the
/// claims stage at N = 16 6.48 MiB); 7 MiB.
pub const BASELINE_BYTES: f64 = 7.0 * 1024.0 * 1024.0;

/// Extra resident memory of a stage that renders plots \[bytes\]: the
/// 1000×700 RGB bitmap (2.1 MB), the PNG encoder's buffers and the glyph
/// cache. Measured: stability 9.07 MiB and frequency 10.66 MiB peak with
/// ≤ 0.7 MiB of data; 5 MiB.
pub const PLOT_BYTES: f64 = 5.0 * 1024.0 * 1024.0;

/// Does Ψ of these parameters have a part odd (`true`) or even (`false`) in x?
fn psi_parts(s: &Scene) -> (bool, bool) {
    let psi =
        ipmc3d::model::psi::Psi::from_constants(&s.params.upsilon, &s.params.gamma, s.model.psi);
    let nonzero = |q: &ipmc3d::model::psi::Psi| q.terms().iter().any(|t| t.coef != 0.0);
    (nonzero(&psi.odd_in_x()), nonzero(&psi.even_in_x()))
}

/// Estimated peak memory of one stage of `s` above [`BASELINE_BYTES`]
/// \[bytes\] (its data, plus [`PLOT_BYTES`] when it plots), and the JSON path of the setting that needs it (empty for a
/// stage that works on 1D data: the beam).
pub fn stage_memory(s: &Scene, stage: Stage) -> (f64, String) {
    let mut worst = (0.0, String::new());
    let mut consider = |bytes: f64, key: String| {
        if bytes > worst.0 {
            worst = (bytes, key);
        }
    };
    let model_n = s.params.harmonics as f64;
    match stage {
        Stage::Series => {
            let n = s.series.reference_harmonics.max(s.params.harmonics) as f64;
            let g = s.series.grid.map(|c| c as f64);
            // The reference, the truncation, its source and the odd part of Ψ.
            consider(
                series_bytes(n, g) + 3.0 * 8.0 * g.iter().product::<f64>(),
                "series".into(),
            );
        }
        Stage::Claims => {
            // The model (a, c, −|k|²a: 3 N³ arrays, plus one from_psi
            // temporary); the Eq (27) source check at 2N when Ψ has an odd
            // part (claims/series.rs: c, a, and two contraction temporaries
            // of (2N)³, plus one in flight), at N for the even part only.
            let (odd, even) = psi_parts(s);
            let n_src = if odd {
                2.0 * model_n
            } else if even {
                model_n
            } else {
                0.0
            };
            // Measured at N = 32 (x-odd Ψ): 17.3 MiB peak against 5 such
            // arrays' 17.0 MiB estimate, so 6 (a sixth array is in flight
            // while the contraction temporaries are alive).
            let bytes = (4.0 * model_n.powi(3)).max(6.0 * n_src.powi(3));
            consider(8.0 * bytes, "params.harmonics".into());
        }
        Stage::Extremes => {
            // Each case builds the model with its own (patched) harmonics (its
            // a, c and −|k|²a: 3 N³ arrays) beside a case's fixed working set
            // (point evaluations, the elastica, the error strings: 1.7 MiB
            // measured on the default extremes scene, 3 MiB allowed); above
            // MAX_HARMONICS the model refuses before allocating (a typed outcome).
            const CASE_BYTES: f64 = 3.0 * 1024.0 * 1024.0;
            for (i, c) in s.extremes.cases.iter().enumerate() {
                let n = c
                    .params
                    .get("harmonics")
                    .and_then(|v| v.as_u64())
                    .map_or(model_n, |n| n as f64)
                    .min(ipmc3d::params::MAX_HARMONICS as f64);
                consider(
                    CASE_BYTES + 8.0 * 3.0 * n.powi(3),
                    format!("extremes.cases[{i}].params.harmonics"),
                );
            }
        }
        Stage::Fd => {
            let outputs = s.fd.output_times.len().max(s.probes.len()) + 1;
            let pcg = matches!(s.fd.solver, ipmc3d::fd::SolverChoice::Pcg { .. });
            for (i, g) in s.fd.grids.iter().enumerate() {
                let model = series_bytes(model_n, g.map(|c| c as f64 + 1.0));
                consider(fd_bytes(*g, outputs, pcg) + model, format!("fd.grids[{i}]"));
            }
        }
        Stage::Stability => consider(
            fd_bytes([s.stability.cells, 4, 4], 1, false),
            "stability.cells".into(),
        ),
        Stage::Pareto => {
            let pa = &s.pareto;
            for (i, &c) in pa.fd_cells.iter().enumerate() {
                consider(fd_bytes([c; 3], 1, false), format!("pareto.fd_cells[{i}]"));
            }
            let n_ref = 2.0 * pa.harmonics.iter().copied().max().unwrap_or(8) as f64;
            consider(series_bytes(n_ref, [32.0; 3]), "pareto.harmonics".into());
        }
        Stage::Linearisation => consider(linearisation_bytes(s), "linearisation.cells".into()),
        Stage::Frequency => consider(
            // 8 complex 2×2 blocks and vectors per node (16 B per entry).
            16.0 * 24.0 * (s.frequency.fd_cells_x as f64 + 1.0),
            "frequency.fd_cells_x".into(),
        ),
        Stage::CouplingTips => {
            // The FD fields at every sample time (ψ, φ), the PNP fields, and
            // the 1600×900 page of panels (twice the default bitmap).
            let c = &s.coupling_tips;
            let samples = ((c.t_end / c.dt).round() as usize).saturating_add(1);
            let pnp = 16.0 * (c.pnp_cells as f64 + 1.0) * samples as f64;
            consider(
                fd_bytes(c.fd_cells, samples, false) + pnp + PLOT_BYTES,
                "coupling_tips.fd_cells".into(),
            );
        }
        Stage::Beam => {}
    }
    let plots = match stage {
        Stage::Claims | Stage::Extremes => false,
        // Only the tolerance sweep and the trajectories plot.
        Stage::Beam => s.beam.cases.iter().any(|c| {
            matches!(
                c,
                BeamCase::ToleranceSweep { .. } | BeamCase::Trajectory { .. }
            )
        }),
        _ => true,
    };
    if plots {
        worst.0 += PLOT_BYTES;
    }
    worst
}

/// Estimated peak memory of the scene \[bytes\], and the JSON path of the
/// setting that needs it. Stages run one after another, so the peak is the
/// baseline plus the largest single need over the listed stages.
pub fn memory_estimate(s: &Scene) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for &st in &s.stages {
        let (b, k) = stage_memory(s, st);
        if b > worst.0 || worst.1.is_empty() && !k.is_empty() {
            worst = (b, k);
        }
    }
    (BASELINE_BYTES + worst.0, worst.1)
}

/// Refuses a scene whose [`memory_estimate`] exceeds [`MEMORY_BUDGET`],
/// before anything (even a grid's node list) is allocated.
/// Also refuses a `claims` scene whose Ψ has an odd part at more than
/// MAX_HARMONICS / 2 harmonics: the Eq (27) convergence claim evaluates the
/// source at 2N, which the model refuses above MAX_HARMONICS.
pub(super) fn check_memory(file: &Path, s: &Scene) -> Result<()> {
    let max_n = ipmc3d::params::MAX_HARMONICS / 2;
    if s.stages.contains(&Stage::Claims) && psi_parts(s).0 && s.params.harmonics > max_n {
        return Err(scene_error(
            file,
            "params.harmonics",
            format!(
                "{} is out of range for the claims stage with an x-odd Ψ: allowed 1 ..= {max_n} (the Eq (27) convergence claim doubles N)",
                s.params.harmonics
            ),
        ));
    }
    let (bytes, key) = memory_estimate(s);
    if bytes > MEMORY_BUDGET {
        let gib = 1024f64.powi(3);
        return Err(scene_error(
            file,
            key,
            format!(
                "needs about {:.1} GiB, more than the {:.0} GiB budget: use fewer harmonics or cells",
                bytes / gib,
                MEMORY_BUDGET / gib
            ),
        ));
    }
    Ok(())
}

/// Peak memory above the baseline \[bytes\]: ~60 vectors of the nodes
/// (fields kept at every output, the block-tridiagonal Newton system).
fn linearisation_bytes(s: &Scene) -> f64 {
    let c = &s.linearisation;
    let outputs = c.step.outputs as f64 + 60.0 * c.step.sine_periods;
    8.0 * (c.cells as f64 + 1.0) * (60.0 + 2.0 * outputs)
}
