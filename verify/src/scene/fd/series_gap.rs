//! The series-limit study of the verification family (`fd.series_gap`,
//! scene `series-limit`): the paper's claim that Eq (20) with the series U2
//! solves Eq (16) is about N → ∞, so the FD runs with the model truncated at
//! each N and with each kind of face data for ψ
//! ([`ipmc3d::model::face_limit`]: the termwise series, or the one-sided
//! limit of the function it represents), on every grid level. The gap is
//! max |φ_FD − φ_N| / max |φ_N| over the nodes at t_end, read also one step
//! earlier to show the FD has relaxed to its steady state.
//!
//! Three causes come apart: the truncation (the gap with limit face data
//! against N), the face data (termwise against limit at the same N) and the
//! formula (the limit gap → 0 as N → ∞ iff the limit solves Eq 16).
//!
//! With `corrected_checks` (scene `corrected-vs-fd`, the corrected model) it
//! adds the like-for-like checks of the corrected model at the FD's order
//! (derivation in [`ipmc3d::model::face_limit`], "What a truncation
//! solves"): U1 alone (Ψ = 0) solves Eq (16) exactly, so the FD converges
//! to it at order 2 (`corrected_u1_fd_*`); no truncation of U2 solves
//! Eq (16) (its terms share the time factor e^{−λt}), but φ_N is the exact
//! solution of Eq (16) forced by its own defect d·K̂·k1e^{−λt}·∇²S_N, with
//! its own face traces, so the FD run with that forcing converges to φ_N
//! at order 2 (`corrected_u2_fd_error_<grid>`, `corrected_u2_fd_order`, at
//! the smallest N). On the corrected basis the limit face data are
//! N-independent, so the FD field with them is one field for every N
//! (`corrected_u2_fd_limit_n_spread`) that converges at order 2 under
//! refinement (`corrected_u2_fd_limit_order`, node by node on the coarse
//! grid's nodes), while its gap to φ_N falls with N (`fd_series_gap_limit_*`).

use ndarray::Array3;
use serde::Serialize;

use super::common::{fd_probes, h_max};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::scene::ctx::Ctx;
use crate::scene::schema::SeriesGapConfig;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::Model;

/// A static model field tabulated on a grid's nodes (φ, and ψ with the
/// chosen face data), scaled by the model's k1·e^{−λt}. The verification
/// family asks for values only at nodes.
struct NodeTable<'a> {
    grid: &'a Grid,
    model: &'a Model,
    phi: Array3<f64>,
    psi: Array3<f64>,
    /// The model's own Eq (16) defect as forcing (`corrected_checks`), or none.
    forcing: Option<Array3<f64>>,
}

impl NodeTable<'_> {
    fn index(&self, p: Point) -> ipmc3d::Result<[usize; 3]> {
        let mut idx = [0; 3];
        for (a, (v, axis)) in [p.x, p.y, p.z]
            .into_iter()
            .zip(self.grid.axes())
            .enumerate()
        {
            idx[a] = axis
                .nodes()
                .binary_search_by(|n| n.total_cmp(&v))
                .map_err(|_| {
                    ipmc3d::Error::invalid(["x", "y", "z"][a], v, "a node of the tabulated grid")
                })?;
        }
        Ok(idx)
    }

    fn scale(&self, t: f64) -> f64 {
        self.model.time_factor(t) / self.model.time_factor(0.0)
    }
}

impl Field for NodeTable<'_> {
    fn phi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.phi[self.index(p)?] * self.scale(p.t))
    }

    fn psi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.psi[self.index(p)?] * self.scale(p.t))
    }

    fn forcing(&self, p: Point) -> ipmc3d::Result<f64> {
        match &self.forcing {
            Some(f) => Ok(f[self.index(p)?] * self.scale(p.t)),
            None => Ok(0.0),
        }
    }
}

#[derive(Serialize)]
struct Row {
    harmonics: usize,
    face_data: &'static str,
    cells: [usize; 3],
    h_max: f64,
    dt: f64,
    gap: f64,
    gap_one_step_earlier: f64,
    seconds: f64,
}

fn max_rel(fd: &Array3<f64>, model: &Array3<f64>, scale: f64) -> f64 {
    let scale_model = model.iter().fold(0.0f64, |m, v| m.max(v.abs())) * scale;
    let err = fd
        .iter()
        .zip(model.iter())
        .fold(0.0f64, |m, (a, b)| m.max((a - scale * b).abs()));
    err / scale_model.max(f64::MIN_POSITIVE)
}

/// ln(e0/e1)/ln(x1/x0): the observed rate at which e falls as x grows from
/// x0 to x1 (for a grid order pass x0 = the finer spacing).
fn rate(e0: f64, e1: f64, x0: f64, x1: f64) -> f64 {
    (e0 / e1).ln() / (x1 / x0).ln()
}

pub(super) fn run(ctx: &mut Ctx, cfg: &SeriesGapConfig) -> Result<()> {
    let s = ctx.scene;
    let fd = &s.fd;
    let t_end = fd.t_end;
    let mut rows: Vec<Row> = Vec::new();
    // φ_FD at t_end with limit face data, per (level, N) (`corrected_checks`).
    let mut limit_fields: Vec<(usize, usize, Array3<f64>)> = Vec::new();
    let levels = s.fd_levels.clone();
    for (li, level) in levels.iter().enumerate() {
        let finest = li + 1 == levels.len();
        for &n in &cfg.harmonics {
            let p = ipmc3d::params::Params {
                harmonics: n,
                ..s.params.clone()
            };
            let model = Model::new(&p, s.input, s.model)?;
            let grid = Grid::new(&p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
            let dt = level.options.dt;
            let mut times = level.options.output_times.clone();
            times.push(t_end - dt);
            times.sort_by(f64::total_cmp);
            times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(dt));
            let o = RunOptions {
                output_times: times,
                ..level.options.clone()
            };
            for (fi, &kind) in cfg.face_data.iter().enumerate() {
                let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
                let (phi, psi) = model.grid_face_data(xs, ys, zs, 0.0, kind)?;
                let table = NodeTable {
                    grid: &grid,
                    model: &model,
                    phi,
                    psi,
                    forcing: None,
                };
                let sol = integrate(
                    &grid,
                    &p,
                    BoundaryFamily::Verification { field: &table },
                    &o,
                )?;
                let last = sol.times.len() - 1;
                let at = |k: usize| max_rel(&sol.phi[k], &table.phi, table.scale(sol.times[k]));
                if cfg.corrected_checks && kind == FaceData::OneSidedLimit {
                    limit_fields.push((li, n, sol.phi[last].clone()));
                }
                rows.push(Row {
                    harmonics: n,
                    face_data: kind.name(),
                    cells: level.cells,
                    h_max: h_max(&grid),
                    dt,
                    gap: at(last),
                    gap_one_step_earlier: at(last - 1),
                    seconds: sol.stats.seconds_setup + sol.stats.seconds_steps,
                });
                // FD probes: the finest grid, the largest N, the first kind listed.
                if finest && fi == 0 && Some(&n) == cfg.harmonics.last() {
                    fd_probes(ctx, &grid, &sol, &model)?;
                }
            }
        }
    }
    emit_checks(ctx, cfg, &rows, levels.len());
    plot(ctx, cfg, &rows)?;
    ctx.series("fd", "series_gap", &rows)?;
    if cfg.corrected_checks {
        corrected(ctx, cfg, &limit_fields)?;
    }
    Ok(())
}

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

/// The steady FD field with the model as data, the model's own Eq (16)
/// defect as forcing and termwise face data (the exact traces of φ_N), and
/// max |φ_FD − φ_N| / max |φ_N| at t_end.
fn forced_error(
    ctx: &Ctx,
    p: &ipmc3d::params::Params,
    level: &crate::scene::plan::FdLevel,
) -> Result<(f64, f64)> {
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

fn corrected(
    ctx: &mut Ctx,
    cfg: &SeriesGapConfig,
    limit_fields: &[(usize, usize, Array3<f64>)],
) -> Result<()> {
    let s = ctx.scene;
    let levels = s.fd_levels.clone();
    let n0 = cfg.harmonics[0];
    let mut rows = Vec::new();
    for level in &levels {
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
                rate(a.error, b.error, b.h_max, a.h_max),
                format!("observed spatial order of the FD against the model, last two grids ({:?} → {:?}): {what}; declared 2", a.cells, b.cells),
            );
        }
    }
    // The limit-data FD field: one field for every N on the corrected basis.
    let finest = levels.len() - 1;
    let at = |li: usize, n: usize| {
        limit_fields
            .iter()
            .find(|f| f.0 == li && f.1 == n)
            .map(|f| &f.2)
    };
    if let Some(base) = at(finest, n0) {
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
        if levels.len() >= 3 {
            let f = |li: usize| at(li, n0);
            if let (Some(a), Some(b), Some(c)) = (f(finest - 2), f(finest - 1), f(finest)) {
                let nested = at_coarse_nodes(b, a.dim()).zip(at_coarse_nodes(c, a.dim()));
                if let Some((b0, c0)) = nested {
                    let h = |li: usize| {
                        let l = &levels[li];
                        let sp = &s.fd.spacing;
                        Grid::new(&s.params, l.cells, [sp.x, sp.y, sp.z]).map(|g| h_max(&g))
                    };
                    let (h1, h2) = (h(finest - 1)?, h(finest)?);
                    ctx.check(
                        "corrected_u2_fd_limit_order",
                        rate(max_abs_diff(a, &b0, false), max_abs_diff(&b0, &c0, false), h2, h1),
                        "observed order of the limit-data FD field's own convergence, ln(max|φ_0 − φ_1| / max|φ_1 − φ_2|)/ln(h1/h2) over the coarsest grid's nodes (shared by the last three grids): it converges to the one field φ_∞ the limit face data define (its distance to φ_N is the truncation of U2, fd_series_gap_limit_n<N>); below 2 in the max norm because φ_∞ has r²·log r edge singularities (the limit face data of ψ, k1e^{−λt}K̂(U1 − Ψ), are not ∇² of the data of φ, k1e^{−λt}U1, where two faces meet)",
                    );
                    ctx.check(
                        "corrected_u2_fd_limit_order_interior",
                        rate(max_abs_diff(a, &b0, true), max_abs_diff(&b0, &c0, true), h2, h1),
                        "the same order over the coarse nodes at least 1/8 of each axis from its faces (a fixed region clear of the edges): ≈ 2",
                    );
                }
            }
        }
    }
    ctx.series("fd", "corrected", &rows)
}

fn emit_checks(ctx: &mut Ctx, cfg: &SeriesGapConfig, rows: &[Row], n_levels: usize) {
    let pick = |kind: FaceData, n: usize| -> Vec<&Row> {
        rows.iter()
            .filter(|r| r.face_data == kind.name() && r.harmonics == n)
            .collect()
    };
    let mut relaxed: f64 = 0.0;
    for &kind in &cfg.face_data {
        let name = kind.name();
        let mut finest = Vec::new();
        for &n in &cfg.harmonics {
            let r = pick(kind, n);
            let Some(f) = r.last() else { continue };
            finest.push((n, f.gap));
            ctx.check(
                &format!("fd_series_gap_{name}_n{n}"),
                f.gap,
                format!(
                    "max |φ_FD − φ_N| / max |φ_N| at t_end, {name} face data for ψ, N = {n}, on {:?} cells (finest level)",
                    f.cells
                ),
            );
            for row in &r {
                relaxed =
                    relaxed.max((row.gap - row.gap_one_step_earlier).abs() / row.gap.max(1e-300));
            }
            if n_levels >= 2 {
                let (a, b) = (r[r.len() - 2], r[r.len() - 1]);
                ctx.check(
                    &format!("fd_series_gap_{name}_n{n}_grid_change"),
                    (b.gap - a.gap).abs() / b.gap.max(1e-300),
                    format!("|gap({:?}) − gap({:?})| / gap({:?}): how much the last refinement moved the gap", b.cells, a.cells, b.cells),
                );
            }
            // With corrected_checks the limit field's order is measured node
            // by node (corrected_u2_fd_limit_order); the scalar gap's order
            // mixes the truncation into it.
            if n_levels >= 3 && !cfg.corrected_checks {
                let (a, b, c) = (r[r.len() - 3], r[r.len() - 2], r[r.len() - 1]);
                // An order means something only for monotone, contracting
                // differences (the asymptotic range).
                let (d1, d2) = (a.gap - b.gap, b.gap - c.gap);
                if d1 * d2 <= 0.0 || d2.abs() >= d1.abs() {
                    continue;
                }
                ctx.check(
                    &format!("fd_series_gap_{name}_n{n}_grid_order"),
                    rate((a.gap - b.gap).abs(), (b.gap - c.gap).abs(), c.h_max, b.h_max),
                    "observed order of the gap's grid convergence from the last three levels, ln(|g0 − g1|/|g1 − g2|)/ln(h1/h2) (emitted only when the three gaps are monotone and their differences contract): ≈ 2 in the asymptotic range",
                );
            }
        }
        if finest.len() >= 2 {
            let ((n0, g0), (n1, g1)) = (finest[finest.len() - 2], finest[finest.len() - 1]);
            ctx.check(
                &format!("fd_series_gap_{name}_rate"),
                rate(g0, g1, n0 as f64, n1 as f64),
                format!("observed rate of the {name} gap in N, ln(g(N={n0})/g(N={n1}))/ln({n1}/{n0}), finest grid: > 0 when the gap falls with N, ≈ 0 at a plateau"),
            );
        }
    }
    ctx.check(
        "fd_series_gap_relaxed",
        relaxed,
        "max over every run of |gap(t_end) − gap(t_end − dt)| / gap(t_end): the FD has reached its steady state",
    );
}

fn plot(ctx: &mut Ctx, cfg: &SeriesGapConfig, rows: &[Row]) -> Result<()> {
    let mut series = Vec::new();
    let mut cells: Vec<[usize; 3]> = rows.iter().map(|r| r.cells).collect();
    cells.dedup();
    for &kind in &cfg.face_data {
        for c in &cells {
            let r: Vec<&Row> = rows
                .iter()
                .filter(|r| r.face_data == kind.name() && r.cells == *c)
                .collect();
            let mut l = LineSeries::new(
                format!(
                    "{} face data, {}×{}×{} cells",
                    kind.name(),
                    c[0],
                    c[1],
                    c[2]
                ),
                r.iter().map(|r| r.harmonics as f64).collect(),
                r.iter().map(|r| r.gap).collect(),
            );
            l.dashed = kind == FaceData::Termwise;
            series.push(l);
        }
    }
    let spec = LinesSpec {
        title: "FD with the model's series U2 as data: gap against N".into(),
        x_label: "harmonics per axis N".into(),
        y_label: "max |φ_FD − φ_N| / max |φ_N| at t_end".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot("series_gap.png");
    lines(&path, &spec)
}
