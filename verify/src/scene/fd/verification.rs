//! The verification family of the `fd` stage: boundary and initial data
//! from the closed-form model; the FD solution converges to the model under
//! refinement if and only if the model solves Eq (16). A manufactured
//! solution on the same grids checks the FD itself (observed order).

use serde::Serialize;

use super::common::{error_maps, fd_probes, h_max, model_scale, order, record_c_plus};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, ReferenceSlope, Scale};
use crate::scene::ctx::Ctx;
use ipmc3d::fd::manufactured::{l2_error, max_error, Mms};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions};
use ipmc3d::mesh::Grid;

use crate::interrupt;
use ipmc3d::field::{Field, Point};
use ipmc3d::model::potential::Model;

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

pub(super) fn run(ctx: &mut Ctx, model: &Model) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    let t_end = fd.t_end;
    if t_end == 0.0 {
        // At t = 0 the FD field *is* the model's initial data: there is
        // nothing to integrate or compare, so nothing is evaluated (the model
        // probes were filled by the caller).
        return Ok(());
    }
    if let Some(cfg) = &fd.series_gap {
        // The series-limit study replaces the single model comparison.
        return super::series_gap::run(ctx, cfg);
    }
    // A manufactured field with one to two wavelengths per axis, decaying on 1/K.
    let k = model.derived().k;
    let mms = Mms::new(
        p,
        [
            1.3 * std::f64::consts::PI / (2.0 * p.h),
            1.1 * std::f64::consts::PI / p.w,
            0.9 * std::f64::consts::PI / p.l,
        ],
        [0.3, 0.5, 0.7],
        0.5 * k,
    );
    let mut levels = Vec::new();
    let mut finest = None;
    for (i, level) in s.fd_levels.iter().enumerate() {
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
                BoundaryFamily::Verification { field: &mms },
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
        let reference = model.grid(grid.x.nodes(), grid.y.nodes(), grid.z.nodes(), t_end, false)?;
        let f = |q: Point| model.phi(q);
        levels.push(Level {
            cells: *cells,
            h_max: h_max(&grid),
            dt: o.dt,
            mms_max,
            mms_l2,
            model_max: max_error(&grid, &sol.phi[last], t_end, &f)?,
            model_l2: l2_error(&grid, &sol.phi[last], t_end, &f)?,
            seconds: sol.stats.seconds_setup + sol.stats.seconds_steps,
            linear_iterations: sol.stats.linear_iterations,
        });
        if i + 1 == fd.grids.len() {
            fd_probes(ctx, &grid, &sol, model)?;
            record_c_plus(ctx, &grid, &sol, model.params(), "fd");
            finest = Some((grid, sol.phi[last].clone(), reference));
        }
    }
    let hs: Vec<f64> = levels.iter().map(|l| l.h_max).collect();
    let col = |f: fn(&Level) -> f64| levels.iter().map(f).collect::<Vec<f64>>();
    let refined = levels.len() >= 2;
    if fd.manufactured && refined {
        ctx.check("fd_mms_order_max", order(&col(|l| l.mms_max.unwrap_or(f64::NAN)), &hs), "observed order of the FD on a manufactured solution (max norm), last pair of grids; declared 2");
        ctx.check(
            "fd_mms_order_l2",
            order(&col(|l| l.mms_l2.unwrap_or(f64::NAN)), &hs),
            "observed order, volume-weighted L2 norm; declared 2",
        );
    }
    if fd.manufactured {
        ctx.check(
            "fd_mms_error_max",
            col(|l| l.mms_max.unwrap_or(f64::NAN))[levels.len() - 1],
            "max |φ_FD − φ_MMS| on the finest grid [V]",
        );
    }
    let rel = model_scale(model, t_end)?;
    if refined {
        ctx.check("fd_model_order_max", order(&col(|l| l.model_max), &hs), "observed order of |φ_FD − φ_model| (max); ≈ 2 iff the model solves Eq (16), ≈ 0 when its defect dominates");
    }
    ctx.check(
        "fd_model_error_max",
        col(|l| l.model_max)[levels.len() - 1] / rel,
        "max |φ_FD − φ_model| / max |φ_model| on the finest grid",
    );
    let mut series = vec![
        LineSeries::new("|φ_FD − φ_model| max", hs.clone(), col(|l| l.model_max)),
        LineSeries::new("|φ_FD − φ_model| L2", hs.clone(), col(|l| l.model_l2)),
    ];
    if fd.manufactured {
        series.push(LineSeries::new(
            "MMS max",
            hs.clone(),
            col(|l| l.mms_max.unwrap_or(f64::NAN)),
        ));
        series.push(LineSeries::new(
            "MMS L2",
            hs.clone(),
            col(|l| l.mms_l2.unwrap_or(f64::NAN)),
        ));
    }
    let anchor = if fd.manufactured {
        col(|l| l.mms_max.unwrap_or(f64::NAN))[0]
    } else {
        col(|l| l.model_max)[0]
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
    lines(&path, &spec)?;
    ctx.series("fd", "levels", &levels)?;
    if let Some((grid, phi, reference)) = finest {
        error_maps(ctx, &grid, &phi, &reference, "verification", "model")?;
    }
    Ok(())
}
