//! The `stability` stage: the per-step amplification factor of every scheme
//! on a discrete eigenmode (exact in space, so the factor is the scheme's
//! stability function at z = σ·dt), measured from runs over K·dt.

use serde::Serialize;

use super::ctx::Ctx;
use crate::error::Result;
use crate::plot::{stability, StabilityCurve, StabilitySpec};
use ipmc3d::fd::manufactured::{Mms, SineMode};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["stability_*"];

/// Steps BDF2 (two-step) is averaged over.
const BDF2_STEPS: usize = 20;

#[derive(Serialize)]
struct Curve {
    scheme: &'static str,
    l_stable: bool,
    k_dt: Vec<f64>,
    g: Vec<f64>,
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let cfg = &ctx.scene.stability;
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
            let o = RunOptions {
                scheme,
                dt: kdt,
                output_times: vec![kdt * steps as f64],
                probes: vec![],
                solver: Default::default(),
            };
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
        let max_abs = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let last = g.last().copied().unwrap_or(f64::NAN);
        ctx.check(
            &format!("stability_{}_max_abs_g", scheme.name()),
            max_abs,
            format!(
                "max |g| over K·dt ∈ [{:e}, {:e}] (A-stable: ≤ 1)",
                cfg.k_dt[0],
                cfg.k_dt[cfg.k_dt.len() - 1]
            ),
        );
        ctx.check(
            &format!("stability_{}_g_stiff", scheme.name()),
            last,
            format!(
                "g at K·dt = {:e}: {} (L-stable → 0, Crank–Nicolson → −1: ringing)",
                cfg.k_dt[cfg.k_dt.len() - 1],
                if scheme.l_stable() {
                    "L-stable"
                } else {
                    "not L-stable"
                }
            ),
        );
        curves.push(Curve {
            scheme: scheme.name(),
            l_stable: scheme.l_stable(),
            k_dt: cfg.k_dt.clone(),
            g,
        });
    }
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
    stability(&path, &spec)?;
    ctx.series("stability", "stability", &curves)
}
