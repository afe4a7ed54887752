//! The resource guard: a scene's peak memory, estimated from its settings
//! before anything is allocated, against a fixed budget.

use std::path::Path;

use super::super::load::scene_error;
use super::super::schema::{Scene, Stage};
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

/// Estimated peak memory of the scene \[bytes\], and the JSON path of the
/// setting that needs it. Stages run one after another, so the peak is the
/// largest single need, over every stage that allocates more than a few
/// kilobytes: series, claims, fd, stability, pareto and extremes (the beam
/// works on 1D data).
pub fn memory_estimate(s: &Scene) -> (f64, String) {
    let mut worst = (0.0, String::new());
    let mut consider = |bytes: f64, key: String| {
        if bytes > worst.0 {
            worst = (bytes, key);
        }
    };
    let has = |st: Stage| s.stages.contains(&st);
    let model_n = s.params.harmonics as f64;
    if has(Stage::Series) {
        let n = s.series.reference_harmonics.max(s.params.harmonics) as f64;
        let g = s.series.grid.map(|c| c as f64);
        // The reference, the truncation, its source and the odd part of Ψ.
        consider(
            series_bytes(n, g) + 3.0 * 8.0 * g.iter().product::<f64>(),
            "series".into(),
        );
    }
    if has(Stage::Claims) {
        // The ledger's Eq (27) source check: Gauss quadrature with 16 points
        // on max(N/4, 2) panels per axis (claims/series.rs).
        let g = 16.0 * (s.params.harmonics / 4).max(2) as f64;
        consider(series_bytes(model_n, [g; 3]), "params.harmonics".into());
    }
    if has(Stage::Extremes) {
        // Each case builds the model with its own (patched) harmonics; above
        // MAX_HARMONICS the model refuses before allocating (a typed outcome).
        for (i, c) in s.extremes.cases.iter().enumerate() {
            if let Some(n) = c.params.get("harmonics").and_then(|v| v.as_u64()) {
                let n = (n as f64).min(ipmc3d::params::MAX_HARMONICS as f64);
                consider(
                    series_bytes(n, [8.0; 3]),
                    format!("extremes.cases[{i}].params.harmonics"),
                );
            }
        }
    }
    if has(Stage::Fd) {
        let outputs = s.fd.output_times.len().max(s.probes.len()) + 1;
        let pcg = matches!(s.fd.solver, ipmc3d::fd::SolverChoice::Pcg { .. });
        for (i, g) in s.fd.grids.iter().enumerate() {
            let model = series_bytes(model_n, g.map(|c| c as f64 + 1.0));
            consider(fd_bytes(*g, outputs, pcg) + model, format!("fd.grids[{i}]"));
        }
    }
    if has(Stage::Stability) {
        consider(
            fd_bytes([s.stability.cells, 4, 4], 1, false),
            "stability.cells".into(),
        );
    }
    if has(Stage::Pareto) {
        let pa = &s.pareto;
        for (i, &c) in pa.fd_cells.iter().enumerate() {
            consider(fd_bytes([c; 3], 1, false), format!("pareto.fd_cells[{i}]"));
        }
        let n_ref = 2.0 * pa.harmonics.iter().copied().max().unwrap_or(8) as f64;
        consider(series_bytes(n_ref, [32.0; 3]), "pareto.harmonics".into());
    }
    worst
}

/// Refuses a scene whose [`memory_estimate`] exceeds [`MEMORY_BUDGET`],
/// before anything (even a grid's node list) is allocated.
pub(super) fn check_memory(file: &Path, s: &Scene) -> Result<()> {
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
