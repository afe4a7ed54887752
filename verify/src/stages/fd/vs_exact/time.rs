//! The temporal sequence of the exact comparison (`fd.exact.time`): one
//! grid at several dt with a transient input, the L2 error against the exact
//! transient and its observed order in dt.

use serde::Serialize;

use super::super::common::last_order;
use super::super::config::{FdExactConfig, FdExactTime};
use super::norms::{family, norms};
use crate::error::Result;
use crate::stages::Ctx;
use ipmc3d::convergence::RateFormula;
use ipmc3d::exact::ExactSolution;
use ipmc3d::fd::{integrate, ElectrodeProfile, RunOptions};
use ipmc3d::mesh::Grid;
use ndarray::Array3;

/// One step of the temporal sequence.
#[derive(Serialize)]
struct TimeRow {
    dt: f64,
    l2: f64,
    max: f64,
    seconds_fd: f64,
}

/// Runs the temporal sequence and checks its order (`fd_exact_order_time`).
pub(super) fn time_order(
    ctx: &mut Ctx,
    cfg: &FdExactConfig,
    ex: &ExactSolution,
    tm: &FdExactTime,
    fd_el: ElectrodeProfile,
) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    let grid = Grid::new(p, tm.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let exact: Vec<Array3<f64>> = tm
        .times
        .iter()
        .map(|&t| {
            Ok(ex
                .fields_on_grid(&grid, &tm.input, t, cfg.talbot_nodes)?
                .phi)
        })
        .collect::<Result<_>>()?;
    // One scale for all times (a sine passes through 0): V/2, V the largest |V_I| compared.
    let scale = tm
        .times
        .iter()
        .fold(0.0f64, |m, &t| m.max(0.5 * tm.input.at(t).abs()))
        .max(f64::MIN_POSITIVE);
    let mut rows = Vec::new();
    for &dt in &tm.dts {
        let o = RunOptions::new(fd.scheme, dt, tm.times.clone()).with_solver(fd.solver);
        let t1 = std::time::Instant::now();
        let sol = integrate(&grid, p, family(tm.input, fd_el), &o)?;
        let seconds_fd = t1.elapsed().as_secs_f64();
        let (mut l2, mut max) = (0.0f64, 0.0f64);
        for (phi, ex) in sol.phi.iter().zip(&exact) {
            let n = norms(&grid, phi, ex, p.l, scale);
            l2 = l2.max(n.l2);
            max = max.max(n.max);
        }
        rows.push(TimeRow {
            dt,
            l2,
            max,
            seconds_fd,
        });
    }
    let dts: Vec<f64> = rows.iter().map(|r| r.dt).collect();
    let l2: Vec<f64> = rows.iter().map(|r| r.l2).collect();
    let order = last_order(RateFormula::SpacingRatio, &dts, &l2);
    let c = tm.cells;
    ctx.check(
        "fd_exact_order_time",
        order,
        format!(
            "observed temporal order (last two dt) of the L2 error against the exact transient ({} input, max over t = {:?} s) on {}×{}×{} cells, {} (declared order {})",
            tm.input.kind_name(),
            tm.times,
            c[0],
            c[1],
            c[2],
            fd.scheme.name(),
            fd.scheme.order()
        ),
    );
    ctx.series("fd", "fd_vs_exact_time", &rows)
}
