//! The `pareto` stage: error against wall time for every method, each at a
//! sweep of its accuracy knob — harmonics for the series, cells (and dt) for
//! the FD, tolerance for the beam — so a user can read what an accuracy costs.
//!
//! Errors are each method's own relative error against its exact reference:
//! the series against a converged truncation, the FD against a manufactured
//! solution, the elastica against the circular arc, the physical FD against
//! the exact 3D solution, and the exact engine against itself at twice the modes.

pub mod config;
mod physical;
mod sweeps;
mod validate;

use std::path::Path;

use super::cost::{
    contraction, fd_bytes, series_bytes, SECONDS_PER_CELL_STEP, SECONDS_PER_SERIES_TERM,
};
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use crate::plot::{pareto, ParetoPoint, ParetoSpec};
use physical::{EXACT, PHYSICAL};
use sweeps::{ELASTICA, SERIES};

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["pareto_*"];

/// The `pareto` stage.
pub struct ParetoStage;

impl Stage for ParetoStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    fn memory(&self, s: &Scene) -> Memory {
        let pa = &s.pareto;
        let mut m = Memory::default();
        for (i, &c) in pa.fd_cells.iter().enumerate() {
            m.consider(fd_bytes([c; 3], 1, false), format!("pareto.fd_cells[{i}]"));
        }
        let n_ref = 2.0 * pa.harmonics.iter().copied().max().unwrap_or(8) as f64;
        m.consider(series_bytes(n_ref, [32.0; 3]), "pareto.harmonics");
        m.with_plots(true)
    }

    fn work(&self, s: &Scene) -> Work {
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
        Work {
            units: fd + series,
            unit: "cell-steps + harmonic-point products",
            seconds: fd * SECONDS_PER_CELL_STEP + series * SECONDS_PER_SERIES_TERM,
        }
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec!["pareto.png".into(), "pareto.json".into()]
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Every method's points, in the order of the plot's legend.
fn compute(s: &Scene) -> Result<Vec<ParetoPoint>> {
    let cfg = &s.pareto;
    let mut pts = sweeps::series_points(s)?;
    pts.extend(sweeps::fd_points(cfg)?);
    pts.extend(sweeps::beam_points(cfg)?);
    physical::physical_and_exact(cfg, &mut pts)?;
    Ok(pts)
}

/// Runs the stage: the points, the best error of each method, the plot
/// and the points as `pareto.json` and a series.
fn run(ctx: &mut Ctx) -> Result<()> {
    let pts = compute(ctx.scene)?;
    // The elastica points: κL = 2 on a dimensionless beam (YI = L = 1, no thickness).
    ctx.record_tip(
        "elastica_kappa_l_2",
        2.0,
        &ipmc3d::beam::Beam::new(1.0, 1.0)?,
        None,
    );
    emit_checks(ctx, &pts);
    plot(ctx, &pts)?;
    crate::atomic::write_atomic(
        &ctx.dir.join("pareto.json"),
        &serde_json::to_vec_pretty(&pts)
            .map_err(|e| crate::Error::invalid("pareto", e, "serializable"))?,
    )?;
    ctx.series("pareto", "pareto", &pts)
}

/// The smallest error each method reached (methods without points skipped).
fn emit_checks(ctx: &mut Ctx, pts: &[ParetoPoint]) {
    for m in [
        SERIES,
        "FD tr_bdf2 (MMS)",
        "FD bdf2 (MMS)",
        ELASTICA,
        PHYSICAL,
        EXACT,
    ] {
        if !pts.iter().any(|q| q.method == m) {
            continue;
        }
        let best = pts
            .iter()
            .filter(|q| q.method == m)
            .map(|q| q.error)
            .fold(f64::INFINITY, f64::min);
        ctx.check(
            &format!(
                "pareto_{}_best_error",
                m.split_whitespace()
                    .take(2)
                    .collect::<Vec<_>>()
                    .join("_")
                    .to_lowercase()
            ),
            best,
            format!("smallest relative error reached by {m}"),
        );
    }
}

/// Error against run time, every method.
fn plot(ctx: &mut Ctx, pts: &[ParetoPoint]) -> Result<()> {
    let spec = ParetoSpec {
        title: "Error vs run time, every method".into(),
        x_label: String::new(),
        y_label: "relative error (each against its exact reference)".into(),
        points: pts.to_vec(),
        size: None,
    };
    let path = ctx.plot("pareto.png");
    pareto(&path, &spec)
}
