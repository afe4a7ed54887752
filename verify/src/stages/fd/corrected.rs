//! The corrected model's like-for-like checks at the FD's order
//! (`fd.series_gap.corrected_checks`, scene `corrected-vs-fd`; the
//! derivation is in [`ipmc3d::model::face_limit`], "What a truncation
//! solves"): U1 alone converges at order 2 (`corrected_u1_fd_*`), φ_N with
//! its own Eq (16) defect as forcing converges at order 2
//! (`corrected_u2_fd_*`), and the limit-data FD field is one field for every
//! N that converges under refinement (`corrected_u2_fd_limit_*`).

use ndarray::Array3;
use serde::Serialize;

use super::common::{h_max, last_order};
use super::config::SeriesGapConfig;
use super::node_table::{max_rel, NodeTable};
use super::plan::FdLevel;
use crate::error::Result;
use crate::stages::Ctx;
use ipmc3d::convergence::RateFormula;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions};
use ipmc3d::mesh::Grid;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::Model;

/// φ_FD at t_end with limit face data: (level index, N, field).
pub(super) type LimitField = (usize, usize, Array3<f64>);

#[derive(Serialize)]
struct CorrectedRow {
    /// `u1` (Ψ = 0) or `u2` (the scene's Ψ, with the model's Eq 16 defect as forcing).
    part: &'static str,
    harmonics: usize,
    cells: [usize; 3],
    h_max: f64,
    error: f64,
}

fn cells_name(c: [usize; 3]) -> String {
    format!("{}x{}x{}", c[0], c[1], c[2])
}

/// The observed spatial order ln(e_coarse/e_fine)/ln(h_coarse/h_fine).
fn spatial_order(h: [f64; 2], e: [f64; 2]) -> f64 {
    last_order(RateFormula::SpacingRatio, &h, &e)
}

/// The steady FD field with the model as data, the model's own Eq (16)
/// defect as forcing and termwise face data (the exact traces of φ_N), and
/// max |φ_FD − φ_N| / max |φ_N| at t_end.
fn forced_error(ctx: &Ctx, p: &ipmc3d::params::Params, level: &FdLevel) -> Result<(f64, f64)> {
    let s = ctx.scene;
    let fd = &s.fd;
    let model = Model::new(p, s.input, s.model)?;
    let grid = Grid::new(p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let (phi, psi) = model.grid_face_data(xs, ys, zs, 0.0, FaceData::Termwise)?;
    let forcing = Some(model.eq16_defect_grid(xs, ys, zs, 0.0)?);
    let table = NodeTable {
        grid: &grid,
        model: &model,
        phi,
        psi,
        forcing,
    };
    let o = RunOptions {
        output_times: vec![fd.t_end],
        ..level.options.clone()
    };
    let sol = integrate(&grid, p, BoundaryFamily::Verification { field: &table }, &o)?;
    Ok((
        max_rel(&sol.phi[0], &table.phi, table.scale(fd.t_end)),
        h_max(&grid),
    ))
}

/// `fine` at the nodes of a coarser grid of shape `coarse` (nested uniform
/// refinement: every coarse node is a fine node), or none if not nested.
fn at_coarse_nodes(fine: &Array3<f64>, coarse: (usize, usize, usize)) -> Option<Array3<f64>> {
    let f = fine.dim();
    let ratio = |u: usize, v: usize| (u > 1 && (v - 1) % (u - 1) == 0).then(|| (v - 1) / (u - 1));
    let (rx, ry, rz) = (
        ratio(coarse.0, f.0)?,
        ratio(coarse.1, f.1)?,
        ratio(coarse.2, f.2)?,
    );
    Some(Array3::from_shape_fn(coarse, |(i, j, k)| {
        fine[[i * rx, j * ry, k * rz]]
    }))
}

/// max |a − b| over the nodes, or (`interior`) over the nodes at least 1/8
/// of each axis's node count away from its faces (a fixed region under
/// refinement, clear of the edges).
fn max_abs_diff(a: &Array3<f64>, b: &Array3<f64>, interior: bool) -> f64 {
    let (nx, ny, nz) = a.dim();
    let inside = |i: usize, n: usize| !interior || (8 * i >= n - 1 && 8 * i <= 7 * (n - 1));
    a.indexed_iter()
        .filter(|((i, j, k), _)| inside(*i, nx) && inside(*j, ny) && inside(*k, nz))
        .fold(0.0f64, |m, (idx, u)| m.max((u - b[idx]).abs()))
}

/// Runs the corrected checks after the series-limit study, from its
/// limit-data fields.
pub(super) fn run(ctx: &mut Ctx, cfg: &SeriesGapConfig, limit_fields: &[LimitField]) -> Result<()> {
    let rows = forced_rows(ctx, cfg)?;
    emit_forced_checks(ctx, cfg, &rows);
    limit_field_checks(ctx, cfg, limit_fields)?;
    ctx.series("fd", "corrected", &rows)
}

/// The forced FD error of U1 alone and of φ_N (smallest N) on every level.
fn forced_rows(ctx: &Ctx, cfg: &SeriesGapConfig) -> Result<Vec<CorrectedRow>> {
    let s = ctx.scene;
    let n0 = cfg.harmonics[0];
    let mut rows = Vec::new();
    for level in &s.fd_levels {
        // U1 alone: Ψ = 0 (every Υ and γ zero), one harmonic (U2 ≡ 0).
        let mut p1 = ipmc3d::params::Params {
            harmonics: 1,
            ..s.params.clone()
        };
        p1.upsilon = [0.0; 8];
        p1.gamma = [0.0; 3];
        let p2 = ipmc3d::params::Params {
            harmonics: n0,
            ..s.params.clone()
        };
        for (part, p) in [("u1", p1), ("u2", p2)] {
            let (error, h) = forced_error(ctx, &p, level)?;
            rows.push(CorrectedRow {
                part,
                harmonics: p.harmonics,
                cells: level.cells,
                h_max: h,
                error,
            });
        }
    }
    Ok(rows)
}

/// `corrected_<part>_fd_error_<grid>` per level and `corrected_<part>_fd_order`.
fn emit_forced_checks(ctx: &mut Ctx, cfg: &SeriesGapConfig, rows: &[CorrectedRow]) {
    let n0 = cfg.harmonics[0];
    for part in ["u1", "u2"] {
        let r: Vec<&CorrectedRow> = rows.iter().filter(|r| r.part == part).collect();
        let what = if part == "u1" {
            "U1 alone (Ψ = 0), corrected z-factor of Eq 21".to_string()
        } else {
            format!("φ_N with the corrected U2 at N = {n0}, the model's own Eq (16) defect d·K̂·k1e^{{−λt}}·∇²S_N as forcing, termwise (exact) face traces")
        };
        for row in &r {
            ctx.check(
                &format!("corrected_{part}_fd_error_{}", cells_name(row.cells)),
                row.error,
                format!(
                    "max |φ_FD − φ_model| / max |φ_model| at t_end on {:?} cells: {what}",
                    row.cells
                ),
            );
        }
        if r.len() >= 2 {
            let (a, b) = (r[r.len() - 2], r[r.len() - 1]);
            ctx.check(
                &format!("corrected_{part}_fd_order"),
                spatial_order([a.h_max, b.h_max], [a.error, b.error]),
                format!("observed spatial order of the FD against the model, last two grids ({:?} → {:?}): {what}; declared 2", a.cells, b.cells),
            );
        }
    }
}

/// The limit-data FD field: one field for every N on the corrected basis
/// (`corrected_u2_fd_limit_n_spread`), and its own order under refinement
/// over the coarsest grid's nodes (`corrected_u2_fd_limit_order*`).
fn limit_field_checks(
    ctx: &mut Ctx,
    cfg: &SeriesGapConfig,
    limit_fields: &[LimitField],
) -> Result<()> {
    let s = ctx.scene;
    let levels = &s.fd_levels;
    let n0 = cfg.harmonics[0];
    let finest = levels.len() - 1;
    let at = |li: usize, n: usize| {
        limit_fields
            .iter()
            .find(|f| f.0 == li && f.1 == n)
            .map(|f| &f.2)
    };
    let Some(base) = at(finest, n0) else {
        return Ok(());
    };
    let scale = base
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let spread = cfg
        .harmonics
        .iter()
        .filter_map(|&n| at(finest, n))
        .map(|f| (f - base).iter().fold(0.0f64, |m, v| m.max(v.abs())))
        .fold(0.0f64, f64::max);
    ctx.check(
        "corrected_u2_fd_limit_n_spread",
        spread / scale,
        format!("max over N ∈ {:?} of max |φ_FD,lim(N) − φ_FD,lim(N = {n0})| / max |φ_FD,lim| on the finest grid: on the corrected basis U2_N = S_N = 0 on every face, so the limit face data ψ = k1e^{{−λt}}K̂(U1 − Ψ) do not depend on N (rounding only)", cfg.harmonics),
    );
    if levels.len() < 3 {
        return Ok(());
    }
    let f = |li: usize| at(li, n0);
    let (Some(a), Some(b), Some(c)) = (f(finest - 2), f(finest - 1), f(finest)) else {
        return Ok(());
    };
    let Some((b0, c0)) = at_coarse_nodes(b, a.dim()).zip(at_coarse_nodes(c, a.dim())) else {
        return Ok(());
    };
    let h = |li: usize| {
        let l = &levels[li];
        let sp = &s.fd.spacing;
        Grid::new(&s.params, l.cells, [sp.x, sp.y, sp.z]).map(|g| h_max(&g))
    };
    let hs = [h(finest - 1)?, h(finest)?];
    let diffs = |interior: bool| {
        [
            max_abs_diff(a, &b0, interior),
            max_abs_diff(&b0, &c0, interior),
        ]
    };
    ctx.check(
        "corrected_u2_fd_limit_order",
        spatial_order(hs, diffs(false)),
        "observed order of the limit-data FD field's own convergence, ln(max|φ_0 − φ_1| / max|φ_1 − φ_2|)/ln(h1/h2) over the coarsest grid's nodes (shared by the last three grids): it converges to the one field φ_∞ the limit face data define (its distance to φ_N is the truncation of U2, fd_series_gap_limit_n<N>); below 2 in the max norm because φ_∞ has r²·log r edge singularities (the limit face data of ψ, k1e^{−λt}K̂(U1 − Ψ), are not ∇² of the data of φ, k1e^{−λt}U1, where two faces meet)",
    );
    ctx.check(
        "corrected_u2_fd_limit_order_interior",
        spatial_order(hs, diffs(true)),
        "the same order over the coarse nodes at least 1/8 of each axis from its faces (a fixed region clear of the edges): ≈ 2",
    );
    Ok(())
}
