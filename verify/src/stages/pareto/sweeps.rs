//! The timed sweeps of the series, the FD on a manufactured solution and
//! the elastica, each against its exact reference.

use std::time::Instant;

use super::config::ParetoConfig;
use crate::error::Result;
use crate::plot::ParetoPoint;
use crate::stages::Scene;
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::{solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::coefficients::Coefficients;
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};

/// The series' method name.
pub(super) const SERIES: &str = "series U2 (32³ grid)";
/// The elastica's method name.
pub(super) const ELASTICA: &str = "elastica DOPRI5";

/// The result of `f` and its best wall time over `n` runs; every run is a
/// safe point for an interrupt.
pub(super) fn best_of<T>(n: usize, mut f: impl FnMut() -> ipmc3d::Result<T>) -> Result<(T, f64)> {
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

/// Series: U2 on a 32³ grid against N_ref = 2·max N.
pub(super) fn series_points(s: &Scene) -> Result<Vec<ParetoPoint>> {
    let cfg = &s.pareto;
    let p = &s.params;
    let mut pts = Vec::new();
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
            method: SERIES.into(),
            setting: format!("N={n}"),
            seconds: secs,
            error: err,
        });
    }
    Ok(pts)
}

/// FD: a manufactured solution on the unit box, TR-BDF2 and BDF2, dt ∝ h.
pub(super) fn fd_points(cfg: &ParetoConfig) -> Result<Vec<ParetoPoint>> {
    let mut pts = Vec::new();
    let pu = Mms::unit_params(1.0, 1.0);
    let mms = Mms::new(&pu, [3.0, 2.0, 1.0], [0.3, 0.5, 0.7], 0.5);
    let t_end = 0.1;
    for scheme in [Scheme::TrBdf2, Scheme::Bdf2] {
        for &c in &cfg.fd_cells {
            let grid = Grid::uniform(&pu, [c, c, c])?;
            let o = RunOptions::new(scheme, 0.4 / c as f64 * t_end, vec![t_end]);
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
    Ok(pts)
}

/// Beam: uniform moment κL = 2 against the exact arc.
pub(super) fn beam_points(cfg: &ParetoConfig) -> Result<Vec<ParetoPoint>> {
    let mut pts = Vec::new();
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
            method: ELASTICA.into(),
            setting: format!("tol={tol:e}"),
            seconds: secs,
            error: ((shape.tip_x - x).abs() / x).max(1e-17),
        });
    }
    Ok(pts)
}
