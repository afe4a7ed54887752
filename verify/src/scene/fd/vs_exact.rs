//! The physical family against the exact 3D solution (`fd.exact`, issue 11):
//! the same linear blocking-electrode problem solved by the FD on every
//! refinement level and by `ipmc3d::exact` (cosine modes × the closed-form
//! Laplace-domain solution in x), so FD − exact is the FD's own error.
//!
//! Norms are taken over the nodes off the electrode planes (the FD holds the
//! electrode data there; the exact cosine series of a sloped profile is
//! truncated there), relative to V/2 with V the largest |V_I| seen:
//!
//! - `max`: the whole box. With attenuated electrodes the data slope
//!   ∂zE = (a_L − 1)/L meets the insulating faces z = 0, L (∂zφ = 0) at the
//!   four edges x = ±h, z ∈ {0, L}. There the solution has an r·log r corner
//!   singularity (the Dirichlet–Neumann corner with non-compatible data:
//!   φ_z ≠ 0 on the Dirichlet side, φ_z = 0 on the Neumann side), its second
//!   derivatives are unbounded like log r, and the node nearest the edge
//!   sees an O(h) error: the whole-box max norm converges at order 1.
//! - `max_interior`: z ∈ (L/4, 3L/4), away from those edges: order 2.
//! - `l2`: volume-weighted over the box; the corner error lives on O(h²) of
//!   the area, so the L2 norm converges at order 2.
//!
//! The temporal check runs one grid at several dt with a transient input and
//! measures the volume-weighted L2 error against the exact transient (max
//! over the comparison times): order = the scheme's declared order while the
//! time error dominates the grid's spatial floor.

use serde::Serialize;

use super::common::error_maps;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, ReferenceSlope, Scale};
use crate::scene::ctx::Ctx;
use crate::scene::schema::{FdElectrode, FdExactConfig};
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::exact::{ElectrodeProfile as ExactElectrodes, ExactSolution, ModeCounts};
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions};
use ipmc3d::mesh::Grid;
use ipmc3d::signal::VoltageInput;
use ndarray::Array3;

/// One level of the spatial sequence.
#[derive(Serialize)]
struct SpaceRow {
    cells: [usize; 3],
    t: f64,
    max: f64,
    max_interior: f64,
    l2: f64,
    /// Where the whole-box max sits \[m\].
    max_at_x: f64,
    max_at_z: f64,
    seconds_fd: f64,
    seconds_exact: f64,
}

/// One step of the temporal sequence.
#[derive(Serialize)]
struct TimeRow {
    dt: f64,
    l2: f64,
    max: f64,
    seconds_fd: f64,
}

/// Error norms off the electrode planes relative to `scale`.
struct Norms {
    max: f64,
    max_interior: f64,
    l2: f64,
    at: (usize, usize, usize),
}

fn norms(g: &Grid, fd: &Array3<f64>, ex: &Array3<f64>, l: f64, scale: f64) -> Norms {
    let nx = fd.dim().0;
    let (xv, yv, zv) = (g.x.volumes(), g.y.volumes(), g.z.volumes());
    let zs = g.z.nodes();
    let mut n = Norms {
        max: 0.0,
        max_interior: 0.0,
        l2: 0.0,
        at: (0, 0, 0),
    };
    let mut vol = 0.0;
    for ((i, j, k), v) in fd.indexed_iter() {
        if i == 0 || i + 1 == nx {
            continue;
        }
        let e = (v - ex[[i, j, k]]).abs() / scale;
        if e > n.max {
            n.max = e;
            n.at = (i, j, k);
        }
        if zs[k] > 0.25 * l && zs[k] < 0.75 * l {
            n.max_interior = n.max_interior.max(e);
        }
        let w = xv[i] * yv[j] * zv[k];
        n.l2 += w * e * e;
        vol += w;
    }
    n.l2 = (n.l2 / vol.max(f64::MIN_POSITIVE)).sqrt();
    n
}

fn family(input: VoltageInput, electrodes: ElectrodeProfile) -> BoundaryFamily<'static> {
    BoundaryFamily::Physical {
        input,
        electrodes,
        electrode_field: None,
    }
}

fn count_order(n: &[f64], e: &[f64]) -> f64 {
    ConvergenceTable::from_column("n", "error", RateFormula::CountRatio, n, e)
        .ok()
        .and_then(|t| t.last_order(0))
        .unwrap_or(f64::NAN)
}

/// Runs the comparison (the scene's input on every level of the plan, then
/// the temporal sequence of `cfg.time`).
pub(super) fn run(ctx: &mut Ctx, cfg: &FdExactConfig) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    // Validated at load: a constant a_L.
    let a_l = p.a_l.at(0.0);
    let attenuate = fd.electrode == FdElectrode::Linear;
    let (fd_el, ex_el, nz) = if attenuate {
        (
            ElectrodeProfile::Linear { a_l },
            ExactElectrodes::Linear { a_l },
            cfg.modes_z,
        )
    } else {
        (ElectrodeProfile::Uniform, ExactElectrodes::Uniform, 1)
    };
    let t0 = std::time::Instant::now();
    let ex = ExactSolution::new(p, ex_el, ModeCounts { ny: 1, nz })?;
    let setup = t0.elapsed().as_secs_f64();
    let spacing = [fd.spacing.x, fd.spacing.y, fd.spacing.z];
    let mut rows = Vec::new();
    let mut finest = None;
    let mut last_at = (0, 0, 0);
    for level in &s.fd_levels {
        let grid = Grid::new(p, level.cells, spacing)?;
        let t1 = std::time::Instant::now();
        let mut sol = integrate(&grid, p, family(s.input, fd_el), &level.options)?;
        let seconds_fd = t1.elapsed().as_secs_f64();
        let (Some(t), Some(phi)) = (sol.times.pop(), sol.phi.pop()) else {
            continue;
        };
        let t2 = std::time::Instant::now();
        let exact = ex.fields_on_grid(&grid, &s.input, t, cfg.talbot_nodes)?.phi;
        let seconds_exact = t2.elapsed().as_secs_f64() + setup;
        let scale = (0.5 * s.input.at(t).abs()).max(f64::MIN_POSITIVE);
        let n = norms(&grid, &phi, &exact, p.l, scale);
        rows.push(SpaceRow {
            cells: level.cells,
            t,
            max: n.max,
            max_interior: n.max_interior,
            l2: n.l2,
            max_at_x: grid.x.nodes()[n.at.0],
            max_at_z: grid.z.nodes()[n.at.2],
            seconds_fd,
            seconds_exact,
        });
        last_at = n.at;
        finest = Some((grid, phi, exact));
    }
    let nx: Vec<f64> = rows.iter().map(|r| r.cells[0] as f64).collect();
    let col = |f: fn(&SpaceRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let (emax, eint, el2) = (col(|r| r.max), col(|r| r.max_interior), col(|r| r.l2));
    let cells = |r: &SpaceRow| format!("{}×{}×{}", r.cells[0], r.cells[1], r.cells[2]);
    let seq = rows.iter().map(cells).collect::<Vec<_>>().join(", ");
    let (Some(last), Some((grid, phi, exact))) = (rows.last(), finest) else {
        return Ok(());
    };
    // Within two cells of either end of both x and z.
    let near_end = |i: usize, n: usize| i <= 2 || i + 3 >= n;
    let at_edge =
        near_end(last_at.0, grid.x.nodes().len()) && near_end(last_at.2, grid.z.nodes().len());
    ctx.check(
        "fd_exact_order_max",
        count_order(&nx, &emax),
        format!("observed order (last two levels) of max |φ_FD − φ_exact|/(V/2) over the whole box off the electrode planes, levels {seq}; ≈ 1, not 2, with attenuated electrodes: the r·log r corner singularity where the sloped electrode data meet the insulating z-faces (largest error at x = {:.4} m, z = {:.4} m on the finest level)", last.max_at_x, last.max_at_z),
    );
    ctx.check(
        "fd_exact_order_max_interior",
        count_order(&nx, &eint),
        "observed order of the max norm over z ∈ (L/4, 3L/4) (away from the corner singularity)",
    );
    ctx.check(
        "fd_exact_order_l2",
        count_order(&nx, &el2),
        "observed order of the volume-weighted L2 norm of (φ_FD − φ_exact)/(V/2) off the electrode planes",
    );
    ctx.check(
        "fd_exact_error_max",
        last.max,
        format!("whole-box max error on the finest level {}", cells(last)),
    );
    ctx.check(
        "fd_exact_error_l2",
        last.l2,
        format!("L2 error on the finest level {}", cells(last)),
    );
    ctx.check_holds(
        "fd_exact_max_at_corner",
        !attenuate || at_edge,
        format!(
            "the whole-box max sits within two cells of an edge x = ±h, z ∈ {{0, L}} (finest level: x = {:.4e} m, z = {:.4e} m)",
            last.max_at_x, last.max_at_z
        ),
    );
    let series: Vec<LineSeries> = vec![
        LineSeries::new("max, whole box", nx.clone(), emax.clone()),
        LineSeries::new("max, z ∈ (L/4, 3L/4)", nx.clone(), eint),
        LineSeries::new("L2 (volume-weighted)", nx.clone(), el2.clone()),
    ];
    let spec = LinesSpec {
        title: "Physical FD − exact 3D solution, steady state (linear attenuation)".into(),
        x_label: "cells in x (= cells in z)".into(),
        y_label: "|φ_FD − φ_exact| / (V/2)".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        reference_slopes: vec![
            ReferenceSlope {
                order: 2.0,
                anchor_x: nx[0],
                anchor_y: el2[0],
            },
            ReferenceSlope {
                order: 1.0,
                anchor_x: nx[0],
                anchor_y: emax[0],
            },
        ],
        size: None,
    };
    lines(&ctx.plot("fd_vs_exact_orders.png"), &spec)?;
    ctx.series("fd", "fd_vs_exact_space", &rows)?;
    error_maps(ctx, &grid, &phi, &exact, "exact", "exact")?;
    // The electrode current after a step, δ split off: I_reg(0⁺) = E_00/R_bulk per volt.
    let k = ipmc3d::params::Derived::new(p).k;
    let t0 = 1e-6 / k;
    let unit = VoltageInput::Constant { value: 1.0 };
    let i0 = ex.response(
        &ipmc3d::exact::Quantity::CurrentRegular,
        &unit,
        t0,
        ipmc3d::exact::Inversion::Talbot {
            nodes: cfg.talbot_nodes,
        },
    )?;
    let e00 = if fd.electrode == FdElectrode::Linear {
        0.5 * (1.0 + a_l)
    } else {
        1.0
    };
    let r_bulk = ex.low_frequency().r_bulk;
    ctx.check(
        "fd_exact_current_initial_rel",
        (i0 * r_bulk / e00 - 1.0).abs(),
        format!("exact electrode current after a 1 V step with its δ (weight C_geo = {:.6e} F) split off: |I_reg(t)·R_bulk/E_00 − 1| at t = 1e-6/K (expected (2/√π)√(d t)/h + O(K t): the diffusion layers at the blocking electrodes)", ex.geometric_capacitance()),
    );
    if let Some(tm) = &cfg.time {
        time_order(ctx, cfg, &ex, tm, fd_el)?;
    }
    Ok(())
}

fn time_order(
    ctx: &mut Ctx,
    cfg: &FdExactConfig,
    ex: &ExactSolution,
    tm: &crate::scene::schema::FdExactTime,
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
        let o = RunOptions {
            scheme: fd.scheme,
            dt,
            output_times: tm.times.clone(),
            probes: vec![],
            solver: fd.solver,
        };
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
    let order = ConvergenceTable::from_column("dt", "l2", RateFormula::SpacingRatio, &dts, &l2)
        .ok()
        .and_then(|t| t.last_order(0))
        .unwrap_or(f64::NAN);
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
