//! The spatial sequence of the exact comparison: the scene's input on every
//! level of the plan, its orders in the cell count, the finest level's
//! errors and the order plot.

use serde::Serialize;

use super::super::common::last_order;
use super::super::config::FdExactConfig;
use super::norms::{family, norms};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, ReferenceSlope, Scale};
use crate::stages::{Ctx, Scene};
use ipmc3d::convergence::RateFormula;
use ipmc3d::exact::ExactSolution;
use ipmc3d::fd::{integrate, ElectrodeProfile};
use ipmc3d::mesh::Grid;
use ndarray::Array3;

/// One level of the spatial sequence.
#[derive(Serialize)]
pub(super) struct SpaceRow {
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

/// The observed order in the cell count from the last pair of levels.
fn count_order(n: &[f64], e: &[f64]) -> f64 {
    last_order(RateFormula::CountRatio, n, e)
}

/// The spatial sequence: one row per level, and the finest level's grid
/// with its FD and exact fields and the node of its whole-box max.
pub(super) struct Space {
    pub(super) rows: Vec<SpaceRow>,
    pub(super) finest: Option<Finest>,
}

pub(super) struct Finest {
    pub(super) grid: Grid,
    pub(super) phi: Array3<f64>,
    pub(super) exact: Array3<f64>,
    /// The node of the whole-box max.
    at: (usize, usize, usize),
}

/// The FD and the exact field at the last output time of every level.
pub(super) fn space_sequence(
    s: &Scene,
    cfg: &FdExactConfig,
    ex: &ExactSolution,
    fd_el: ElectrodeProfile,
    setup: f64,
) -> Result<Space> {
    let p = &s.params;
    let fd = &s.fd;
    let spacing = [fd.spacing.x, fd.spacing.y, fd.spacing.z];
    let mut rows = Vec::new();
    let mut finest = None;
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
        finest = Some(Finest {
            grid,
            phi,
            exact,
            at: n.at,
        });
    }
    Ok(Space { rows, finest })
}

/// One column of the spatial rows.
fn column(rows: &[SpaceRow], f: fn(&SpaceRow) -> f64) -> Vec<f64> {
    rows.iter().map(f).collect()
}

/// The x cell counts of the levels (the key of the spatial orders).
fn x_cells(rows: &[SpaceRow]) -> Vec<f64> {
    rows.iter().map(|r| r.cells[0] as f64).collect()
}

fn cells_name(r: &SpaceRow) -> String {
    format!("{}×{}×{}", r.cells[0], r.cells[1], r.cells[2])
}

/// The spatial orders, the finest level's errors and where its max sits.
pub(super) fn emit_checks(
    ctx: &mut Ctx,
    rows: &[SpaceRow],
    last: &SpaceRow,
    finest: &Finest,
    attenuate: bool,
) {
    let nx = x_cells(rows);
    let seq = rows.iter().map(cells_name).collect::<Vec<_>>().join(", ");
    // Within two cells of either end of both x and z.
    let near_end = |i: usize, n: usize| i <= 2 || i + 3 >= n;
    let (at, grid) = (finest.at, &finest.grid);
    let at_edge = near_end(at.0, grid.x.nodes().len()) && near_end(at.2, grid.z.nodes().len());
    ctx.check(
        "fd_exact_order_max",
        count_order(&nx, &column(rows, |r| r.max)),
        format!("observed order (last two levels) of max |φ_FD − φ_exact|/(V/2) over the whole box off the electrode planes, levels {seq}; ≈ 1, not 2, with attenuated electrodes: the r·log r corner singularity where the sloped electrode data meet the insulating z-faces (largest error at x = {:.4} m, z = {:.4} m on the finest level)", last.max_at_x, last.max_at_z),
    );
    ctx.check(
        "fd_exact_order_max_interior",
        count_order(&nx, &column(rows, |r| r.max_interior)),
        "observed order of the max norm over z ∈ (L/4, 3L/4) (away from the corner singularity)",
    );
    ctx.check(
        "fd_exact_order_l2",
        count_order(&nx, &column(rows, |r| r.l2)),
        "observed order of the volume-weighted L2 norm of (φ_FD − φ_exact)/(V/2) off the electrode planes",
    );
    ctx.check(
        "fd_exact_error_max",
        last.max,
        format!(
            "whole-box max error on the finest level {}",
            cells_name(last)
        ),
    );
    ctx.check(
        "fd_exact_error_l2",
        last.l2,
        format!("L2 error on the finest level {}", cells_name(last)),
    );
    ctx.check_holds(
        "fd_exact_max_at_corner",
        !attenuate || at_edge,
        format!(
            "the whole-box max sits within two cells of an edge x = ±h, z ∈ {{0, L}} (finest level: x = {:.4e} m, z = {:.4e} m)",
            last.max_at_x, last.max_at_z
        ),
    );
}

/// `fd_vs_exact_orders.png`: the three norms against the cell count.
pub(super) fn plot(ctx: &mut Ctx, rows: &[SpaceRow]) -> Result<()> {
    let nx = x_cells(rows);
    let (emax, eint, el2) = (
        column(rows, |r| r.max),
        column(rows, |r| r.max_interior),
        column(rows, |r| r.l2),
    );
    let reference_slopes = vec![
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
    ];
    let series: Vec<LineSeries> = vec![
        LineSeries::new("max, whole box", nx.clone(), emax),
        LineSeries::new("max, z ∈ (L/4, 3L/4)", nx.clone(), eint),
        LineSeries::new("L2 (volume-weighted)", nx, el2),
    ];
    let spec = LinesSpec {
        title: "Physical FD − exact 3D solution, steady state (linear attenuation)".into(),
        x_label: "cells in x (= cells in z)".into(),
        y_label: "|φ_FD − φ_exact| / (V/2)".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        reference_slopes,
        size: None,
    };
    lines(&ctx.plot("fd_vs_exact_orders.png"), &spec)
}
