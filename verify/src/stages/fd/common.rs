//! What both boundary families of the `fd` stage share (their run options
//! come from the plan built at load, `Scene::fd_levels`): grid spacing,
//! the observed order (one [`ConvergenceTable`] path for every order of the
//! stage), relative-error scale, FD probes and the error maps.

use ndarray::{Array2, Array3};

use crate::error::Result;
use crate::plot::{heatmap, heatmap_zoomed, ElectrodeZoom, HeatmapSpec};
use crate::stages::Ctx;
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::{diagnostics, interpolate, Solution};
use ipmc3d::mesh::{Grid, Side};
use ipmc3d::model::potential::Model;

pub(super) fn h_max(g: &Grid) -> f64 {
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

/// The observed order from the last pair of rows of the one-column
/// [`ConvergenceTable`] of `keys` (spacings or counts, as `formula` reads
/// them) and `errors`; NaN with fewer than two rows or unequal lengths.
pub(super) fn last_order(formula: RateFormula, keys: &[f64], errors: &[f64]) -> f64 {
    ConvergenceTable::from_column("key", "error", formula, keys, errors)
        .ok()
        .and_then(|t| t.last_order(0))
        .unwrap_or(f64::NAN)
}

/// Observed order in the spacing h from the last pair of levels.
pub(super) fn order(e: &[f64], h: &[f64]) -> f64 {
    last_order(RateFormula::SpacingRatio, h, e)
}

/// max |φ_model| over a coarse sample, the scale of relative errors.
pub(super) fn model_scale(model: &Model, t: f64) -> Result<f64> {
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

pub(super) fn fd_probes(ctx: &mut Ctx, grid: &Grid, sol: &Solution, model: &Model) -> Result<()> {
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
            ctx.probe_value(&pr.name, "lap_phi_fd", psi);
            ctx.probe_value(&pr.name, "rho_fd", -p.kappa_e * psi);
            ctx.probe_value(
                &pr.name,
                "c_plus_fd",
                p.c_minus - p.kappa_e / p.faraday * psi,
            );
            // The electrode on the probe's side (see `scene::probes`).
            let side = if pr.x >= 0.0 { Side::High } else { Side::Low };
            let q = diagnostics::electrode_charge_density(
                grid,
                &sol.phi[n],
                &sol.psi[n],
                p.kappa_e,
                side,
            )?;
            let (ys, zs) = (grid.y.nodes(), grid.z.nodes());
            ctx.probe_value(&pr.name, "q_electrode_fd", bilinear(ys, zs, &q, pr.y, pr.z));
            let m = diagnostics::fd_moment(p, grid, &sol.psi[n])?;
            ctx.probe_value(&pr.name, "moment_fd", linear(zs, &m, pr.z));
        }
    }
    Ok(())
}

/// Index i and weight w with c\[i\] ≤ v ≤ c\[i+1\] (clamped to the ends).
fn locate(c: &[f64], v: f64) -> (usize, f64) {
    let i = c.partition_point(|&x| x <= v).clamp(1, c.len() - 1) - 1;
    let w = (v - c[i]) / (c[i + 1] - c[i]);
    (i, w.clamp(0.0, 1.0))
}

/// Piecewise-linear interpolation of node values `u` on nodes `c` at v.
pub(super) fn linear(c: &[f64], u: &[f64], v: f64) -> f64 {
    let (i, w) = locate(c, v);
    (1.0 - w) * u[i] + w * u[i + 1]
}

/// Bilinear interpolation of node values q\[j, k\] on nodes ys × zs at (y, z).
pub(super) fn bilinear(ys: &[f64], zs: &[f64], q: &Array2<f64>, y: f64, z: f64) -> f64 {
    let ((j, wy), (k, wz)) = (locate(ys, y), locate(zs, z));
    (1.0 - wy) * ((1.0 - wz) * q[[j, k]] + wz * q[[j, k + 1]])
        + wy * ((1.0 - wz) * q[[j + 1, k]] + wz * q[[j + 1, k + 1]])
}

/// The Debye-length zoom of a graded x-axis (node spacings differing by
/// more than 1 %), `None` on a uniform one: distances from the first
/// quarter of the first cell to min(h, 100 λ_D).
fn electrode_zoom(ctx: &Ctx, xs: &[f64]) -> Option<ElectrodeZoom> {
    let dx: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    let (lo, hi) = dx
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &d| (a.min(d), b.max(d)));
    if xs.len() < 3 || hi <= 1.01 * lo {
        return None;
    }
    let p = &ctx.scene.params;
    let debye = 1.0 / ipmc3d::params::Derived::new(p).a;
    if !(debye.is_finite() && debye > 0.0) {
        return None;
    }
    // A quarter of the first cell: the electrode node's half cell shows as a band.
    let first = 0.25 * dx[0].min(dx[dx.len() - 1]) / debye;
    let far = (p.h / debye).min(100.0);
    (far > first).then(|| ElectrodeZoom {
        length: debye,
        length_name: "λ_D".into(),
        electrodes: ["x = −h".into(), "x = +h".into()],
        range: (first, far),
    })
}

/// Records the smallest C⁺ = C⁻ − κe ψ/F (Eq 40) of the FD field over every
/// node and output time of `sol` as the linear field `source`.
pub(super) fn record_c_plus(
    ctx: &mut Ctx,
    grid: &Grid,
    sol: &Solution,
    p: &ipmc3d::params::Params,
    source: &str,
) {
    let mut best: Option<(f64, [f64; 4])> = None;
    for (n, psi) in sol.psi.iter().enumerate() {
        for ((i, j, k), &v) in psi.indexed_iter() {
            let c = p.c_minus - p.kappa_e / p.faraday * v;
            if c.is_finite() && !matches!(best, Some(b) if b.0 <= c) {
                let at = [
                    grid.x.nodes()[i],
                    grid.y.nodes()[j],
                    grid.z.nodes()[k],
                    sol.times[n],
                ];
                best = Some((c, at));
            }
        }
    }
    if let Some((c, at)) = best {
        let [nx, ny, nz] = [
            grid.x.nodes().len(),
            grid.y.nodes().len(),
            grid.z.nodes().len(),
        ];
        ctx.c_plus_min(
            source,
            c,
            at,
            &format!("every node of the {nx}×{ny}×{nz}-node grid at every output time"),
        );
    }
}

/// |a − b| on the x–z slice through the node nearest y, and the y–z slice nearest x.
pub(super) fn error_maps(
    ctx: &mut Ctx,
    grid: &Grid,
    fd: &Array3<f64>,
    model: &Array3<f64>,
    tag: &str,
    reference: &str,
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
    // µm for the paper's membrane; mm for a thick (dimensionless) one.
    let (x_label, x_unit) = if ctx.scene.params.h > 1e-3 {
        ("x [mm]", 1e3)
    } else {
        ("x [µm]", 1e6)
    };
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
            "|φ_{reference} − φ_FD| on the x–z slice y = {:.3} mm ({tag})",
            ys[jy] * 1e3
        ),
        x_label: x_label.into(),
        y_label: "z [mm]".into(),
        value_label: format!("|φ_{reference} − φ_FD| [V]"),
        x_unit,
        y_unit: 1e3,
        x: xs.to_vec(),
        y: zs.to_vec(),
        values: xz,
        ..HeatmapSpec::default()
    };
    let yz_spec = HeatmapSpec {
        title: format!(
            "|φ_{reference} − φ_FD| on the y–z slice x = {:.2} µm ({tag})",
            xs[ix] * 1e6
        ),
        x_label: "y [mm]".into(),
        y_label: "z [mm]".into(),
        value_label: format!("|φ_{reference} − φ_FD| [V]"),
        x_unit: 1e3,
        y_unit: 1e3,
        x: ys.to_vec(),
        y: zs.to_vec(),
        values: yz,
        ..HeatmapSpec::default()
    };
    let p1 = ctx.plot(&format!("error_map_xz_{tag}.png"));
    match electrode_zoom(ctx, xs) {
        Some(zoom) => heatmap_zoomed(&p1, &xz_spec, &zoom)?,
        None => heatmap(&p1, &xz_spec)?,
    }
    let p2 = ctx.plot(&format!("error_map_yz_{tag}.png"));
    heatmap(&p2, &yz_spec)?;
    ctx.series("fd", &format!("error_map_xz_{tag}"), &xz_spec)?;
    ctx.series("fd", &format!("error_map_yz_{tag}"), &yz_spec)
}
