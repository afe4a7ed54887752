//! The `pareto` stage: error against wall time for every method, each at a
//! sweep of its accuracy knob — harmonics for the series, cells (and dt) for
//! the FD, tolerance for the beam — so a user can read what an accuracy costs.
//!
//! Errors are each method's own relative error against its exact reference:
//! the series against a converged truncation, the FD against a manufactured
//! solution, the elastica against the circular arc.

use std::time::Instant;

use super::ctx::Ctx;
use crate::error::Result;
use crate::plot::{pareto, ParetoPoint, ParetoSpec};
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::{solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, Grid, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::model::coefficients::Coefficients;
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["pareto_*"];

/// The result of `f` and its best wall time over `n` runs; every run is a
/// safe point for an interrupt.
fn best_of<T>(n: usize, mut f: impl FnMut() -> ipmc3d::Result<T>) -> Result<(T, f64)> {
    let mut best = f64::INFINITY;
    let mut out = None;
    for i in 0..n {
        crate::interrupt::check("the pareto sweep", i)?;
        let t0 = Instant::now();
        let v = f()?;
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(v);
    }
    match out {
        Some(v) => Ok((v, best)),
        None => Err(crate::Error::invalid("repeats", n, ">= 1")),
    }
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let cfg = &s.pareto;
    let p = &s.params;
    let mut pts = Vec::new();

    // Series: U2 on a 32³ grid against N_ref = 2·max N.
    let d = p.derived()?;
    let psi = Psi::from_constants(&p.upsilon, &p.gamma, s.model.psi);
    let g = 32;
    let xs: Vec<f64> = (0..g)
        .map(|i| -p.h + 2.0 * p.h * (i as f64 + 0.5) / g as f64)
        .collect();
    let ys: Vec<f64> = (0..g).map(|i| p.w * (i as f64 + 0.5) / g as f64).collect();
    let zs: Vec<f64> = (0..g).map(|i| p.l * (i as f64 + 0.5) / g as f64).collect();
    let n_ref = 2 * cfg.harmonics.iter().copied().max().unwrap_or(8);
    let reference = U2Series::new(Coefficients::from_psi(
        p.h,
        p.w,
        p.l,
        n_ref,
        d.k_hat,
        &psi,
        s.model.coefficients,
    )?)
    .grid(&xs, &ys, &zs, SeriesQuantity::Value)?;
    let ref_norm = reference
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    for &n in &cfg.harmonics {
        let (u, secs) = best_of(3, || {
            U2Series::new(Coefficients::from_psi(
                p.h,
                p.w,
                p.l,
                n,
                d.k_hat,
                &psi,
                s.model.coefficients,
            )?)
            .grid(&xs, &ys, &zs, SeriesQuantity::Value)
        })?;
        let err = u
            .iter()
            .zip(reference.iter())
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
            / ref_norm;
        pts.push(ParetoPoint {
            method: "series U2 (32³ grid)".into(),
            setting: format!("N={n}"),
            seconds: secs,
            error: err,
        });
    }

    // FD: a manufactured solution on the unit box, TR-BDF2 and BDF2, dt ∝ h.
    let pu = Mms::unit_params(1.0, 1.0);
    let mms = Mms::new(&pu, [3.0, 2.0, 1.0], [0.3, 0.5, 0.7], 0.5);
    let t_end = 0.1;
    for scheme in [Scheme::TrBdf2, Scheme::Bdf2] {
        for &c in &cfg.fd_cells {
            let grid = Grid::uniform(&pu, [c, c, c])?;
            let o = RunOptions {
                scheme,
                dt: 0.4 / c as f64 * t_end,
                output_times: vec![t_end],
                probes: vec![],
                solver: Default::default(),
            };
            let (sol, secs) = best_of(1, || {
                integrate_cancellable(
                    &grid,
                    &pu,
                    BoundaryFamily::Verification { field: &mms },
                    &o,
                    &crate::interrupt::requested,
                )
            })?;
            let scale = mms.phi(Point::new(0.0, 0.5, 0.5, t_end))?.abs().max(1e-3);
            let err = max_error(&grid, &sol.phi[0], t_end, &|q| mms.phi(q))? / scale;
            pts.push(ParetoPoint {
                method: format!("FD {} (MMS)", scheme.name()),
                setting: format!("{c}³"),
                seconds: secs,
                error: err,
            });
        }
    }

    // Beam: uniform moment κL = 2 against the exact arc.
    let beam = Beam::new(1.0, 1.0)?;
    let (x, _, _) = circular_arc_tip(2.0, 1.0);
    for &tol in &cfg.beam_tolerances {
        let t = Tolerance::new(tol)?;
        let (shape, secs) = best_of(5, || {
            solve_arc_length(
                &beam,
                &Uniform::new(2.0)?,
                MomentCoordinate::MaterialArcLength,
                &t,
            )
        })?;
        pts.push(ParetoPoint {
            method: "elastica DOPRI5".into(),
            setting: format!("tol={tol:e}"),
            seconds: secs,
            error: ((shape.tip_x - x).abs() / x).max(1e-17),
        });
    }
    for m in [
        "series U2 (32³ grid)",
        "FD tr_bdf2 (MMS)",
        "FD bdf2 (MMS)",
        "elastica DOPRI5",
    ] {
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
    let spec = ParetoSpec {
        title: "Error vs run time, every method".into(),
        x_label: String::new(),
        y_label: "relative error (each against its exact reference)".into(),
        points: pts.clone(),
        size: None,
    };
    let path = ctx.plot("pareto.png");
    pareto(&path, &spec)?;
    crate::atomic::write_atomic(
        &ctx.dir.join("pareto.json"),
        &serde_json::to_vec_pretty(&pts)
            .map_err(|e| crate::Error::invalid("pareto", e, "serializable"))?,
    )?;
    ctx.series("pareto", "pareto", &pts)
}
