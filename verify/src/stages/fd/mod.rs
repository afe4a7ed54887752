//! The `fd` stage: the finite-difference ground truth of Eq (16) against the model.
//!
//! *Verification family* ([`verification`]): boundary and initial data from
//! the closed-form model, so the FD converges to the model iff the model
//! solves Eq (16). *Physical family* ([`physical`]): blocking electrodes; the
//! field is compared with the model, and its moment (Eqs 39–41, 51 on the FD
//! field) feeds the beam; with `fd.exact` it is compared with the exact 3D
//! solution instead ([`vs_exact`]). [`run`] dispatches on the scene's boundary family;
//! what both share is in [`common`].

mod common;
pub mod config;
mod corrected;
mod gap;
mod node_table;
mod physical;
pub mod plan;
mod series_gap;
mod steps;
pub mod validate;
mod validate_studies;
mod verification;
mod vs_exact;

use std::path::Path;

use super::cost::{
    fd_bytes, series_bytes, SECONDS_PER_BOUNDARY_TERM, SECONDS_PER_CELL_STEP,
    SECONDS_PER_EXACT_MODE_NODE, SECONDS_PER_MODEL_POINT,
};
use super::probes::{model_probes, FD_KEYS, MODEL_KEYS};
use super::{Ctx, Memory, ProbeSpec, Scene, Stage, Work};
use crate::error::Result;
use config::FdBoundary;
use ipmc3d::model::potential::Model;

/// Check names this stage produces.
/// Cost of a node-step of the traced family (`fd.side_faces = "model"`)
/// over the insulating one: per stage the Schur-complement CG applies the
/// initial residual and, in each of its ~2 iterations, S and the x-line –
/// separable – x-line preconditioner (about 5 screened separable solves
/// against 1), and the model's trace is evaluated on all six faces at every
/// stage time. Measured: `traced-faces` (96×4×8 cells, 100 steps) took
/// 1.83 s at load 4 against 0.11 s estimated as insulating; rounded.
const TRACED_STEP_FACTOR: f64 = 16.0;

pub const CHECKS: &[&str] = &[
    "fd_mms_order_*",
    "fd_mms_error_*",
    "fd_model_order_*",
    "fd_model_error_*",
    "fd_charge_drift",
    "fd_traced_cg_iterations_per_stage",
    "fd_tip_gap_*",
    "fd_tip_amplitude_ratio_*",
    "fd_tip_phase_lag_deg_*",
    "fd_rc_time_*",
    "fd_gap_*",
    "fd_series_gap_*",
    "corrected_u1_fd_*",
    "corrected_u2_fd_*",
    "fd_exact_order_max",
    "fd_exact_order_max_interior",
    "fd_exact_order_l2",
    "fd_exact_order_time",
    "fd_exact_error_max",
    "fd_exact_error_l2",
    "fd_exact_max_at_corner",
    "fd_exact_current_initial_rel",
];

/// The `fd` stage.
pub struct FdStage;

/// Steps of FD level `i` (dt halves with the cells when `refine_dt`).
fn fd_steps(s: &Scene, i: usize) -> f64 {
    let fd = &s.fd;
    let refine = if fd.refine_dt {
        (fd.grids[i][0] as f64 / fd.grids[0][0] as f64).max(1.0)
    } else {
        1.0
    };
    (fd.t_end / fd.dt * refine).ceil()
}

impl Stage for FdStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// Builds the plan the stage runs ([`Scene::fd_levels`]; empty without
    /// an `fd` stage).
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        s.fd_levels = validate::fd_plan(file, s)?;
        Ok(())
    }

    /// Each level's run with its stored outputs, beside the model's series
    /// on the level's nodes; the stage plots.
    fn memory(&self, s: &Scene) -> Memory {
        let outputs = s.fd.output_times.len().max(s.probes.len()) + 1;
        let pcg = matches!(s.fd.solver, ipmc3d::fd::SolverChoice::Pcg { .. });
        let mut m = Memory::default();
        for (i, g) in s.fd.grids.iter().enumerate() {
            let model = series_bytes(s.params.harmonics as f64, g.map(|c| c as f64 + 1.0));
            m.consider(fd_bytes(*g, outputs, pcg) + model, format!("fd.grids[{i}]"));
        }
        m.with_plots(true)
    }

    fn work(&self, s: &Scene) -> Work {
        let n = s.params.harmonics as f64;
        let fd = &s.fd;
        let runs = match fd.boundary {
            FdBoundary::Verification => 1.0 + f64::from(u8::from(fd.manufactured)),
            FdBoundary::Physical => fd.inputs.len().max(1) as f64,
        };
        let w: f64 = (0..fd.grids.len())
            .map(|i| {
                let nodes: f64 = fd.grids[i].iter().map(|&c| c as f64 + 1.0).product();
                // + 1: the set-up and the model's boundary data count as a step.
                nodes * (fd_steps(s, i) + 1.0) * runs
            })
            .sum::<f64>()
            * if fd.side_faces == config::FdSideFaces::Model {
                TRACED_STEP_FACTOR
            } else {
                1.0
            };
        // fd.exact.time: one grid, one run per dt.
        let w = w + fd
            .exact
            .as_ref()
            .and_then(|e| e.time.as_ref())
            .map_or(0.0, |tm| {
                let nodes: f64 = tm.cells.iter().map(|&c| c as f64 + 1.0).product();
                let t = tm.times.iter().copied().fold(0.0, f64::max);
                tm.dts
                    .iter()
                    .map(|dt| nodes * ((t / dt).ceil() + 1.0))
                    .sum()
            });
        // fd.exact: the exact field on every level's grid at t_end and on the
        // time study's grid at each of its times, per z mode and Talbot node
        // a closed-form x profile at every x node.
        let exact_terms = fd.exact.as_ref().map_or(0.0, |e| {
            let modes = if fd.electrode == config::FdElectrode::Linear {
                e.modes_z as f64
            } else {
                1.0
            };
            let x_nodes: f64 = fd.grids.iter().map(|g| g[0] as f64 + 1.0).sum::<f64>()
                + e.time
                    .as_ref()
                    .map_or(0.0, |tm| tm.times.len() as f64 * (tm.cells[0] as f64 + 1.0));
            modes * e.talbot_nodes as f64 * x_nodes
        });
        // The verification family's model run evaluates the series at the
        // boundary nodes at every stage time (two a step for TR-BDF2, one for
        // the one-stage schemes; the manufactured run is closed form).
        let stage_times = if fd.scheme == ipmc3d::fd::Scheme::TrBdf2 {
            2.0
        } else {
            1.0
        };
        let boundary: f64 = match fd.boundary {
            FdBoundary::Verification => (0..fd.grids.len())
                .map(|i| {
                    let g = fd.grids[i].map(|c| c as f64 + 1.0);
                    let inner: f64 = g.iter().map(|&c| (c - 2.0).max(0.0)).product();
                    (g.iter().product::<f64>() - inner)
                        * n.powi(3)
                        * (stage_times * fd_steps(s, i) + 1.0)
                })
                .sum(),
            FdBoundary::Physical => 0.0,
        };
        // The verification family's error norms (max and L2) of each level
        // evaluate the model (and the manufactured solution) point-wise at
        // every node; the series-limit study replaces the levels.
        let norm_points: f64 = match fd.boundary {
            FdBoundary::Verification if fd.series_gap.is_none() && fd.t_end > 0.0 => fd
                .grids
                .iter()
                .map(|g| 2.0 * g.iter().map(|&c| c as f64 + 1.0).product::<f64>())
                .sum(),
            _ => 0.0,
        };
        let norms = norm_points
            * ((1.0 + f64::from(u8::from(fd.manufactured))) * SECONDS_PER_MODEL_POINT
                + n.powi(3) * SECONDS_PER_BOUNDARY_TERM);
        // The gap decomposition's two nonlinear rows (3D PNP node-steps).
        let pnp3 = gap::config::pnp3d_node_steps(s);
        Work {
            units: w + boundary + pnp3 + exact_terms + norm_points,
            unit: "cell-steps + boundary point-harmonic terms + 3D PNP node-steps + exact mode-node terms + norm points",
            seconds: w * SECONDS_PER_CELL_STEP
                + boundary * SECONDS_PER_BOUNDARY_TERM
                + pnp3 * gap::config::SECONDS_PER_PNP3D_NODE_STEP
                + exact_terms * SECONDS_PER_EXACT_MODE_NODE
                + norms,
        }
    }

    /// The studies (`fd.exact`, the gap decomposition, the series gap)
    /// replace the per-level comparison plots.
    fn files(&self, s: &Scene) -> Vec<String> {
        let v = |names: &[&str]| names.iter().map(|n| n.to_string()).collect::<Vec<_>>();
        let fd = &s.fd;
        match fd.boundary {
            FdBoundary::Physical if fd.exact.is_some() => v(&[
                "fd_vs_exact_orders.png",
                "error_map_xz_exact.png",
                "error_map_yz_exact.png",
            ]),
            FdBoundary::Physical if fd.gap_decomposition => v(&["gap_decomposition_tips.png"]),
            FdBoundary::Verification if fd.series_gap.is_some() => v(&["series_gap.png"]),
            FdBoundary::Verification if !fd.grids.is_empty() => v(&[
                "error_map_xz_verification.png",
                "error_map_yz_verification.png",
                "order.png",
            ]),
            FdBoundary::Physical if !fd.grids.is_empty() && fd.t_end > 0.0 => v(&[
                "error_map_xz_physical.png",
                "error_map_yz_physical.png",
                "tip_fd_vs_model.png",
            ]),
            _ => Vec::new(),
        }
    }

    /// The model's keys at any time; the FD's at probes with t ≤ t_end
    /// (the probe times are output times), when t_end > 0.
    fn probe_keys(&self, s: &Scene, probe: &ProbeSpec) -> Vec<&'static str> {
        if s.fd.t_end > 0.0 && probe.t <= s.fd.t_end {
            [MODEL_KEYS, FD_KEYS].concat()
        } else {
            MODEL_KEYS.to_vec()
        }
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Runs the stage.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    if let (FdBoundary::Physical, Some(cfg)) = (s.fd.boundary, &s.fd.exact) {
        return vs_exact::run(ctx, cfg);
    }
    let model = Model::new(&s.params, s.input, s.model)?;
    model_probes(ctx, &model)?;
    match s.fd.boundary {
        FdBoundary::Verification => verification::run(ctx, &model),
        FdBoundary::Physical if s.fd.gap_decomposition => gap::run(ctx, &model),
        FdBoundary::Physical => physical::run(ctx, &model),
    }
}
