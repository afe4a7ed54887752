//! The verification family of the `fd` stage: boundary and initial data
//! from the closed-form model; the FD solution converges to the model under
//! refinement if and only if the model solves Eq (16). A manufactured
//! solution on the same grids checks the FD itself (observed order).

use ndarray::Array3;
use serde::Serialize;

use super::common::{error_maps, fd_probes, h_max, model_scale, order, record_c_plus};
use super::plan::FdLevel;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, ReferenceSlope, Scale};
use crate::stages::{Ctx, Scene};
use ipmc3d::fd::manufactured::{l2_error, max_error, Mms};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions, Solution};
use ipmc3d::mesh::Grid;

use crate::interrupt;
use ipmc3d::field::{Field, Point};
use ipmc3d::model::potential::Model;
use ipmc3d::params::Params;

#[derive(Serialize)]
struct Level {
    cells: [usize; 3],
    h_max: f64,
    dt: f64,
    mms_max: Option<f64>,
    mms_l2: Option<f64>,
    model_max: f64,
    model_l2: f64,
    seconds: f64,
    linear_iterations: usize,
}

/// The finest level's grid with the FD and the model field at t_end (the error maps).
struct Finest {
    grid: Grid,
    phi: Array3<f64>,
    reference: Array3<f64>,
}

/// Runs the verification family on every level of the plan (or the
/// series-limit study in its place): compute, checks, plots.
pub(super) fn run(ctx: &mut Ctx, model: &Model) -> Result<()> {
    let s = ctx.scene;
    let fd = &s.fd;
    if fd.t_end == 0.0 {
        // At t = 0 the FD field *is* the model's initial data: there is
        // nothing to integrate or compare, so nothing is evaluated (the model
        // probes were filled by the caller).
        return Ok(());
    }
    if let Some(cfg) = &fd.series_gap {
        // The series-limit study replaces the single model comparison.
        return super::series_gap::run(ctx, cfg);
    }
    let mms = manufactured(&s.params, model);
    let mut levels = Vec::with_capacity(s.fd_levels.len());
    let mut finest = None;
    for (i, level) in s.fd_levels.iter().enumerate() {
        let (row, grid, sol) = run_level(s, level, model, &mms)?;
        levels.push(row);
        if i + 1 == fd.grids.len() {
            fd_probes(ctx, &grid, &sol, model)?;
            record_c_plus(ctx, &grid, &sol, model.params(), "fd");
            let phi = sol.phi[sol.phi.len() - 1].clone();
            let reference = model.grid(
                grid.x.nodes(),
                grid.y.nodes(),
                grid.z.nodes(),
                fd.t_end,
                false,
            )?;
            finest = Some(Finest {
                grid,
                phi,
                reference,
            });
        }
    }
    let rel = model_scale(model, fd.t_end)?;
    emit_checks(ctx, &levels, rel);
    plot(ctx, &levels)?;
    ctx.series("fd", "levels", &levels)?;
    if let Some(f) = finest {
        error_maps(ctx, &f.grid, &f.phi, &f.reference, "verification", "model")?;
    }
    Ok(())
}

/// A manufactured field with one to two wavelengths per axis, decaying on 1/K.
fn manufactured(p: &Params, model: &Model) -> Mms {
    let k = model.derived().k;
    Mms::new(
        p,
        [
            1.3 * std::f64::consts::PI / (2.0 * p.h),
            1.1 * std::f64::consts::PI / p.w,
            0.9 * std::f64::consts::PI / p.l,
        ],
        [0.3, 0.5, 0.7],
        0.5 * k,
    )
}

/// One level: the manufactured run (with `fd.manufactured`) and the model's
/// run, their errors at t_end; the grid and the model run's solution.
fn run_level(
    s: &Scene,
    level: &FdLevel,
    model: &Model,
    mms: &Mms,
) -> Result<(Level, Grid, Solution)> {
    let p = &s.params;
    let fd = &s.fd;
    let t_end = fd.t_end;
    let cells = &level.cells;
    let grid = Grid::new(p, *cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let (mms_max, mms_l2) = if fd.manufactured {
        let o = RunOptions {
            output_times: vec![t_end],
            ..level.options.clone()
        };
        let sol = integrate_cancellable(
            &grid,
            p,
            BoundaryFamily::Verification { field: mms },
            &o,
            &interrupt::requested,
        )?;
        let f = |q: Point| mms.phi(q);
        (
            Some(max_error(&grid, &sol.phi[0], t_end, &f)?),
            Some(l2_error(&grid, &sol.phi[0], t_end, &f)?),
        )
    } else {
        (None, None)
    };
    let o = &level.options;
    let sol = integrate_cancellable(
        &grid,
        p,
        BoundaryFamily::Verification { field: model },
        o,
        &interrupt::requested,
    )?;
    let last = sol.phi.len() - 1;
    let f = |q: Point| model.phi(q);
    let row = Level {
        cells: *cells,
        h_max: h_max(&grid),
        dt: o.dt,
        mms_max,
        mms_l2,
        model_max: max_error(&grid, &sol.phi[last], t_end, &f)?,
        model_l2: l2_error(&grid, &sol.phi[last], t_end, &f)?,
        seconds: sol.stats.seconds_setup + sol.stats.seconds_steps,
        linear_iterations: sol.stats.linear_iterations,
    };
    Ok((row, grid, sol))
}

/// One column of the levels.
fn column(levels: &[Level], f: fn(&Level) -> f64) -> Vec<f64> {
    levels.iter().map(f).collect()
}

fn mms_max(l: &Level) -> f64 {
    l.mms_max.unwrap_or(f64::NAN)
}

fn mms_l2(l: &Level) -> f64 {
    l.mms_l2.unwrap_or(f64::NAN)
}

/// The observed orders (last pair of levels) and the finest level's errors;
/// `rel` is the scale of relative model errors.
fn emit_checks(ctx: &mut Ctx, levels: &[Level], rel: f64) {
    let fd = &ctx.scene.fd;
    let manufactured = fd.manufactured;
    let hs = column(levels, |l| l.h_max);
    let refined = levels.len() >= 2;
    if manufactured && refined {
        ctx.check("fd_mms_order_max", order(&column(levels, mms_max), &hs), "observed order of the FD on a manufactured solution (max norm), last pair of grids; declared 2");
        ctx.check(
            "fd_mms_order_l2",
            order(&column(levels, mms_l2), &hs),
            "observed order, volume-weighted L2 norm; declared 2",
        );
    }
    if manufactured {
        ctx.check(
            "fd_mms_error_max",
            column(levels, mms_max)[levels.len() - 1],
            "max |φ_FD − φ_MMS| on the finest grid [V]",
        );
    }
    let model_max = column(levels, |l| l.model_max);
    if refined {
        ctx.check("fd_model_order_max", order(&model_max, &hs), "observed order of |φ_FD − φ_model| (max); ≈ 2 iff the model solves Eq (16), ≈ 0 when its defect dominates");
    }
    ctx.check(
        "fd_model_error_max",
        model_max[levels.len() - 1] / rel,
        "max |φ_FD − φ_model| / max |φ_model| on the finest grid",
    );
}

/// `order.png`: every error against the largest cell, with a slope-2 reference.
fn plot(ctx: &mut Ctx, levels: &[Level]) -> Result<()> {
    let fd = &ctx.scene.fd;
    let hs = column(levels, |l| l.h_max);
    let mut series = vec![
        LineSeries::new(
            "|φ_FD − φ_model| max",
            hs.clone(),
            column(levels, |l| l.model_max),
        ),
        LineSeries::new(
            "|φ_FD − φ_model| L2",
            hs.clone(),
            column(levels, |l| l.model_l2),
        ),
    ];
    if fd.manufactured {
        series.push(LineSeries::new(
            "MMS max",
            hs.clone(),
            column(levels, mms_max),
        ));
        series.push(LineSeries::new(
            "MMS L2",
            hs.clone(),
            column(levels, mms_l2),
        ));
    }
    let anchor = if fd.manufactured {
        column(levels, mms_max)[0]
    } else {
        column(levels, |l| l.model_max)[0]
    };
    let spec = LinesSpec {
        title: format!(
            "FD observed order ({}, verification family)",
            fd.scheme.name()
        ),
        x_label: "largest cell h [m]".into(),
        y_label: "error [V]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        reference_slopes: vec![ReferenceSlope {
            order: 2.0,
            anchor_x: hs[0],
            anchor_y: anchor,
        }],
        size: None,
    };
    let path = ctx.plot("order.png");
    lines(&path, &spec)
}
