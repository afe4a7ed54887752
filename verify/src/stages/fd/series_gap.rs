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
//! adds (in `corrected.rs`) the like-for-like checks of the corrected model at the FD's order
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

use super::common::{fd_probes, h_max, last_order};
use super::config::SeriesGapConfig;
use super::node_table::{max_rel, NodeTable};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::Ctx;
use ipmc3d::convergence::RateFormula;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions};

use ipmc3d::mesh::Grid;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::Model;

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
        super::corrected::run(ctx, cfg, &limit_fields)?;
    }
    Ok(())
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
                    last_order(
                        RateFormula::SpacingRatio,
                        &[b.h_max, c.h_max],
                        &[(a.gap - b.gap).abs(), (b.gap - c.gap).abs()],
                    ),
                    "observed order of the gap's grid convergence from the last three levels, ln(|g0 − g1|/|g1 − g2|)/ln(h1/h2) (emitted only when the three gaps are monotone and their differences contract): ≈ 2 in the asymptotic range",
                );
            }
        }
        if finest.len() >= 2 {
            let ((n0, g0), (n1, g1)) = (finest[finest.len() - 2], finest[finest.len() - 1]);
            ctx.check(
                &format!("fd_series_gap_{name}_rate"),
                last_order(RateFormula::CountRatio, &[n0 as f64, n1 as f64], &[g0, g1]),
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
