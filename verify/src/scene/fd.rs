//! The `fd` stage: the finite-difference ground truth of Eq (16) against the model.
//!
//! *Verification family*: boundary and initial data from the closed-form
//! model; the FD solution converges to the model under refinement if and
//! only if the model solves Eq (16). A manufactured solution on the same
//! grids checks the FD itself (observed order).
//! *Physical family*: blocking electrodes; the field is compared with the
//! model, and its moment (Eqs 39–41, 51 on the FD field) feeds the beam.

use ndarray::Array3;
use serde::Serialize;

use super::ctx::Ctx;
use super::schema::FdBoundary;
use crate::error::Result;
use crate::plot::{heatmap, lines, HeatmapSpec, LineSeries, LinesSpec, ReferenceSlope, Scale};
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::manufactured::{l2_error, max_error, Mms};
use ipmc3d::fd::{integrate, interpolate, BoundaryFamily, Grid, RunOptions, Solution};
use ipmc3d::field::{Field, Point};
use ipmc3d::model::potential::Model;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "fd_mms_order_*",
    "fd_mms_error_*",
    "fd_model_order_*",
    "fd_model_error_*",
    "fd_charge_drift",
];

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

fn h_max(g: &Grid) -> f64 {
    g.axes()
        .iter()
        .map(|a| {
            a.nodes()
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Observed order from the last pair of levels.
fn order(e: &[f64], h: &[f64]) -> f64 {
    ConvergenceTable::from_column("h", "error", RateFormula::SpacingRatio, h, e)
        .ok()
        .and_then(|t| t.last_order(0))
        .unwrap_or(f64::NAN)
}

fn run_options(ctx: &Ctx, level: usize, t_out: Vec<f64>) -> RunOptions {
    let fd = &ctx.scene.fd;
    let refine = if fd.refine_dt {
        (fd.grids[level][0] as f64 / fd.grids[0][0] as f64).max(1.0)
    } else {
        1.0
    };
    RunOptions {
        scheme: fd.scheme,
        dt: fd.dt / refine,
        output_times: t_out,
        probes: vec![],
        solver: fd.solver,
    }
}

/// |a − b| on the x–z slice through the node nearest y, and the y–z slice nearest x.
pub(super) fn error_maps(
    ctx: &mut Ctx,
    grid: &Grid,
    fd: &Array3<f64>,
    model: &Array3<f64>,
    tag: &str,
) -> Result<()> {
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let jy = ys.len() / 2;
    let ix = xs
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - 0.5 * xs[xs.len() - 1])
                .abs()
                .total_cmp(&(b.1 - 0.5 * xs[xs.len() - 1]).abs())
        })
        .map_or(0, |v| v.0);
    let mut xz = Vec::with_capacity(xs.len() * zs.len());
    for k in 0..zs.len() {
        for i in 0..xs.len() {
            xz.push((fd[[i, jy, k]] - model[[i, jy, k]]).abs());
        }
    }
    let mut yz = Vec::with_capacity(ys.len() * zs.len());
    for k in 0..zs.len() {
        for j in 0..ys.len() {
            yz.push((fd[[ix, j, k]] - model[[ix, j, k]]).abs());
        }
    }
    let xz_spec = HeatmapSpec {
        title: format!(
            "|φ_model − φ_FD| on the x–z slice y = {:.3} mm ({tag})",
            ys[jy] * 1e3
        ),
        x_label: "x [µm]".into(),
        y_label: "z [mm]".into(),
        value_label: "|φ_model − φ_FD| [V]".into(),
        x_unit: 1e6,
        y_unit: 1e3,
        x: xs.to_vec(),
        y: zs.to_vec(),
        values: xz,
        ..HeatmapSpec::default()
    };
    let yz_spec = HeatmapSpec {
        title: format!(
            "|φ_model − φ_FD| on the y–z slice x = {:.2} µm ({tag})",
            xs[ix] * 1e6
        ),
        x_label: "y [mm]".into(),
        y_label: "z [mm]".into(),
        value_label: "|φ_model − φ_FD| [V]".into(),
        x_unit: 1e3,
        y_unit: 1e3,
        x: ys.to_vec(),
        y: zs.to_vec(),
        values: yz,
        ..HeatmapSpec::default()
    };
    let p1 = ctx.plot(&format!("error_map_xz_{tag}.png"));
    heatmap(&p1, &xz_spec)?;
    let p2 = ctx.plot(&format!("error_map_yz_{tag}.png"));
    heatmap(&p2, &yz_spec)?;
    ctx.series("fd", &format!("error_map_xz_{tag}"), &xz_spec)?;
    ctx.series("fd", &format!("error_map_yz_{tag}"), &yz_spec)
}

fn fd_probes(ctx: &mut Ctx, grid: &Grid, sol: &Solution, model: &Model) -> Result<()> {
    for pr in ctx.scene.probes.clone() {
        if let Some(n) = sol
            .times
            .iter()
            .position(|t| (t - pr.t).abs() <= 1e-12 * (1.0 + pr.t))
        {
            let phi = interpolate::trilinear(grid, &sol.phi[n], pr.x, pr.y, pr.z)?;
            let psi = interpolate::trilinear(grid, &sol.psi[n], pr.x, pr.y, pr.z)?;
            let p = model.params();
            ctx.probe_value(&pr.name, "phi_fd", phi);
            ctx.probe_value(&pr.name, "psi_fd", psi);
            ctx.probe_value(&pr.name, "rho_fd", -p.kappa_e * psi);
            ctx.probe_value(
                &pr.name,
                "c_plus_fd",
                p.c_minus - p.kappa_e / p.faraday * psi,
            );
        }
    }
    Ok(())
}

/// The model's values at every probe (keys `<quantity>_model`).
pub fn model_probes(ctx: &mut Ctx, model: &Model) -> Result<()> {
    for pr in ctx.scene.probes.clone() {
        let v = model.eval(Point::new(pr.x, pr.y, pr.z, pr.t))?;
        ctx.probe_value(&pr.name, "phi_model", v.phi);
        ctx.probe_value(&pr.name, "psi_model", v.psi);
        ctx.probe_value(&pr.name, "rho_model", v.rho);
        ctx.probe_value(&pr.name, "c_plus_model", v.c_plus);
        ctx.probe_value(
            &pr.name,
            "sigma_model",
            model.sigma(Point::new(pr.x, pr.y, pr.z, pr.t))?,
        );
    }
    Ok(())
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let model = Model::new(&s.params, s.input, s.model)?;
    model_probes(ctx, &model)?;
    match s.fd.boundary {
        FdBoundary::Verification => verification(ctx, &model),
        FdBoundary::Physical => super::fd_physical::run(ctx, &model),
    }
}

fn output_times(ctx: &Ctx) -> Vec<f64> {
    let t_end = ctx.scene.fd.t_end;
    let mut t: Vec<f64> = ctx
        .scene
        .probes
        .iter()
        .map(|p| p.t)
        .filter(|&t| t <= t_end)
        .collect();
    t.push(t_end);
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

fn verification(ctx: &mut Ctx, model: &Model) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    let t_end = fd.t_end;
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
    for (i, cells) in fd.grids.iter().enumerate() {
        let grid = Grid::new(p, *cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
        let (mms_max, mms_l2) = if fd.manufactured {
            let o = run_options(ctx, i, vec![t_end]);
            let sol = integrate(&grid, p, BoundaryFamily::Verification { field: &mms }, &o)?;
            let f = |q: Point| mms.phi(q);
            (
                Some(max_error(&grid, &sol.phi[0], t_end, &f)),
                Some(l2_error(&grid, &sol.phi[0], t_end, &f)),
            )
        } else {
            (None, None)
        };
        let o = run_options(ctx, i, output_times(ctx));
        let sol = integrate(&grid, p, BoundaryFamily::Verification { field: model }, &o)?;
        let last = sol.phi.len() - 1;
        let reference = model.grid(grid.x.nodes(), grid.y.nodes(), grid.z.nodes(), t_end, false)?;
        let f = |q: Point| model.phi(q);
        levels.push(Level {
            cells: *cells,
            h_max: h_max(&grid),
            dt: o.dt,
            mms_max,
            mms_l2,
            model_max: max_error(&grid, &sol.phi[last], t_end, &f),
            model_l2: l2_error(&grid, &sol.phi[last], t_end, &f),
            seconds: sol.stats.seconds_setup + sol.stats.seconds_steps,
            linear_iterations: sol.stats.linear_iterations,
        });
        if i + 1 == fd.grids.len() {
            fd_probes(ctx, &grid, &sol, model)?;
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
        error_maps(ctx, &grid, &phi, &reference, "verification")?;
    }
    Ok(())
}

/// max |φ_model| over a coarse sample, the scale of relative errors.
pub fn model_scale(model: &Model, t: f64) -> Result<f64> {
    let p = model.params();
    let xs: Vec<f64> = (0..=16)
        .map(|i| -p.h + 2.0 * p.h * i as f64 / 16.0)
        .collect();
    let ys: Vec<f64> = (0..=8).map(|i| p.w * i as f64 / 8.0).collect();
    let zs: Vec<f64> = (0..=8).map(|i| p.l * i as f64 / 8.0).collect();
    let g = model.grid(&xs, &ys, &zs, t, false)?;
    Ok(g.iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE))
}
