//! The `stability` stage: the per-step amplification factor of every scheme
//! on a discrete eigenmode (exact in space, so the factor is the scheme's
//! stability function at z = σ·dt), measured from runs over K·dt.

pub mod config;

use serde::Serialize;

use std::path::Path;

use super::cost::{fd_bytes, SECONDS_PER_SMALL_UNIT};
use super::ranges::positive_list;
use super::{Ctx, Memory, Scene, Stage, StageId, Work};
use crate::error::{scene_error, Result};
use crate::plot::{stability, StabilityCurve, StabilitySpec};
use config::StabilityConfig;
use ipmc3d::fd::manufactured::{Mms, SineMode};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["stability_*"];

/// The `stability` stage.
pub struct StabilityStage;

impl Stage for StabilityStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// K·dt values and cells are checked in every scene; the list must be
    /// non-empty when the stage runs.
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        positive_list(file, "stability.k_dt", &s.stability.k_dt, 1e12)?;
        if s.stages.contains(&StageId::Stability) && s.stability.k_dt.is_empty() {
            return Err(scene_error(
                file,
                "stability.k_dt",
                "empty: give at least one K·dt in (0, 1e12]",
            ));
        }
        if s.stability.cells < 3 {
            return Err(scene_error(
                file,
                "stability.cells",
                format!("{} is out of range: allowed >= 3", s.stability.cells),
            ));
        }
        Ok(())
    }

    fn memory(&self, s: &Scene) -> Memory {
        let mut m = Memory::default();
        m.consider(
            fd_bytes([s.stability.cells, 4, 4], 1, false),
            "stability.cells",
        );
        m.with_plots(true)
    }

    fn work(&self, s: &Scene) -> Work {
        let units = (s.stability.k_dt.len() * 4 * 2 * (s.stability.cells + 1) * 25) as f64;
        Work {
            units,
            unit: "1D cell-steps",
            seconds: units * SECONDS_PER_SMALL_UNIT,
        }
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec!["stability.png".into()]
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Steps BDF2 (two-step) is averaged over.
const BDF2_STEPS: usize = 20;

#[derive(Serialize)]
struct Curve {
    scheme: &'static str,
    l_stable: bool,
    k_dt: Vec<f64>,
    g: Vec<f64>,
}

/// Runs the stage: the amplification curves, their checks, the plot.
fn run(ctx: &mut Ctx) -> Result<()> {
    let curves = compute(&ctx.scene.stability)?;
    emit_checks(ctx, &curves);
    plot(ctx, &curves)?;
    ctx.series("stability", "stability", &curves)
}

/// The per-step amplification g of every scheme at each K·dt, read at the
/// centre node of a discrete eigenmode.
fn compute(cfg: &StabilityConfig) -> Result<Vec<Curve>> {
    // d small so the mode's rate is ≈ −K: σ = −(d|k|² + K), K = 1 1/s.
    let p = Mms::unit_params(1e-3, 1.0);
    let grid = Grid::uniform(&p, [cfg.cells, 4, 4])?;
    let mode = SineMode::new(&grid, &p, [1, 1, 1])?;
    let (ci, cj, ck) = (cfg.cells / 2, 2, 2);
    let centre = mode.psi(Point::new(
        grid.x.nodes()[ci],
        grid.y.nodes()[cj],
        grid.z.nodes()[ck],
        0.0,
    ))?;
    let mut curves = Vec::new();
    for scheme in Scheme::ALL {
        let mut g = Vec::new();
        for &kdt in &cfg.k_dt {
            let steps = if scheme == Scheme::Bdf2 {
                BDF2_STEPS
            } else {
                1
            };
            let o = RunOptions::new(scheme, kdt, vec![kdt * steps as f64]);
            let sol = integrate_cancellable(
                &grid,
                &p,
                BoundaryFamily::Verification { field: &mode },
                &o,
                &crate::interrupt::requested,
            )?;
            let total = sol.psi[0][[ci, cj, ck]] / centre;
            g.push(if steps == 1 {
                total
            } else {
                total.signum() * total.abs().powf(1.0 / steps as f64)
            });
        }
        curves.push(Curve {
            scheme: scheme.name(),
            l_stable: scheme.l_stable(),
            k_dt: cfg.k_dt.clone(),
            g,
        });
    }
    Ok(curves)
}

/// Per scheme: the largest |g| and g at the stiffest K·dt.
fn emit_checks(ctx: &mut Ctx, curves: &[Curve]) {
    for c in curves {
        let (k_min, k_max) = (c.k_dt[0], c.k_dt[c.k_dt.len() - 1]);
        let max_abs = c.g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let last = c.g.last().copied().unwrap_or(f64::NAN);
        ctx.check(
            &format!("stability_{}_max_abs_g", c.scheme),
            max_abs,
            format!("max |g| over K·dt ∈ [{k_min:e}, {k_max:e}] (A-stable: ≤ 1)"),
        );
        ctx.check(
            &format!("stability_{}_g_stiff", c.scheme),
            last,
            format!(
                "g at K·dt = {k_max:e}: {} (L-stable → 0, Crank–Nicolson → −1: ringing)",
                if c.l_stable {
                    "L-stable"
                } else {
                    "not L-stable"
                }
            ),
        );
    }
}

/// g against K·dt, every scheme.
fn plot(ctx: &mut Ctx, curves: &[Curve]) -> Result<()> {
    let spec = StabilitySpec {
        title: "Per-step amplification on a discrete eigenmode vs K·dt".into(),
        curves: curves
            .iter()
            .map(|c| StabilityCurve {
                scheme: c.scheme.to_string(),
                k_dt: c.k_dt.clone(),
                g: c.g.clone(),
            })
            .collect(),
        show_sign: true,
        size: None,
    };
    let path = ctx.plot("stability.png");
    stability(&path, &spec)
}
