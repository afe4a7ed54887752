//! The `identify` stage: fit the scene's `free` parameters to measured data
//! of a strip with the exact engine as forward model
//! ([`ipmc3d::identify`]), and say which combinations the data fix.
//!
//! Section `identify` (see `config.rs`): `data` (files relative to the
//! scene file, read and checked at load), `free`, `start`, `noise`, and the
//! optional `electrode`, `truth` and `forward` (`exact`, default, or `fd`:
//! the `current` and `tip` traces from the 3D FD on the grid of `fd`,
//! [`ipmc3d::identify::fd_forward`]). The report's section `identify` holds
//! `forward` (and with `fd` the grid `fd`),
//! `estimates: {key: {value, std}}`, `correlation` (free order),
//! `weakest_direction: {exponents: {key: e}, relative_std: r}`,
//! `chi2_per_dof`, `iterations`, `converged`, and `identifiable` with a
//! sentence naming the weakest combination. A fit that does not converge
//! writes `converged: false` with its cost history and no estimates, and
//! fails the check `identify_converged`.

pub mod config;
mod plot;
mod validate;

use std::collections::BTreeMap;
use std::path::Path;

use ipmc3d::exact::{ElectrodeProfile, ModeCounts};
use ipmc3d::fd::Scheme;
use ipmc3d::identify::{
    fit, keys, DataKind, FdForward, FitResult, FitSetup, ForwardOptions, LmOptions, TraceEngine,
};
use ipmc3d::mesh::Spacing;
use serde_json::json;

use super::cost::{fd_bytes, SECONDS_PER_EXACT_EVAL, SECONDS_PER_PLOT};
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use config::{IdentifyElectrode, IdentifyForward};

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "identify_converged",
    "identify_chi2_per_dof",
    "identify_weakest_relative_std",
    "identify_truth_sigma_max",
    "identify_iterations",
];

/// Cosine modes along z for the non-uniform electrodes (as the `frequency` stage).
const NZ_MODES: usize = 64;

/// Levenberg–Marquardt iterations of the estimate: the committed
/// `identify-synthetic` fit of three parameters from a start 2× off took 7.
const LM_ITERATIONS: f64 = 8.0;

/// Seconds per node-step of one FD-forward evaluation (a TR-BDF2 step, the
/// output Poisson solve and the tip or charge functional at every step; on
/// small grids the per-step overhead dominates the separable solves, so this
/// is ~4× the fd stage's `SECONDS_PER_CELL_STEP`). Measured: the heavy scene
/// `identify-tip-fd` (128 × 3 × 3 cells, 40 steps, 8 iterations of 2 free
/// keys, ≈ 3.8e6 node-steps) took 2.6 s of CPU (10.4 s wall on the 2 shared,
/// loaded cores), 6.8e-7 s; rounded up.
const SECONDS_PER_FD_FORWARD_NODE_STEP: f64 = 1e-6;

/// Steps of one FD-forward evaluation: the longest lag of the trace data
/// over dt, +1 for the current's central difference.
fn fd_steps(c: &config::IdentifyConfig, dt: f64) -> f64 {
    c.loaded
        .iter()
        .filter(|d| d.kind != DataKind::Impedance)
        .map(|d| (d.x[d.len() - 1] - d.x[0]) / dt + 1.0)
        .fold(0.0, f64::max)
        .round()
}

/// The `identify` stage.
pub struct IdentifyStage;

impl Stage for IdentifyStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// The Jacobian (rows × free) and the data, a few times over; with the
    /// FD forward, one run storing φ and ψ at every step.
    fn memory(&self, s: &Scene) -> Memory {
        let c = &s.identify;
        let rows: usize = c.loaded.iter().map(|d| d.residual_count()).sum();
        let fd = match (c.forward, &c.fd) {
            (IdentifyForward::Fd, Some(fd)) => {
                fd_bytes(fd.cells, fd_steps(c, fd.dt) as usize + 1, false)
            }
            _ => 0.0,
        };
        Memory::new(
            8.0 * 8.0 * rows as f64 * (c.free.len() as f64 + 4.0) + fd,
            "identify.data",
        )
        .with_plots(true)
    }

    /// Forward evaluations × the Laplace-domain points of one: the
    /// Levenberg–Marquardt run takes [`LM_ITERATIONS`] iterations of a
    /// central-difference Jacobian (2 evaluations per free parameter) and a
    /// trial step, and the covariance one more Jacobian; an impedance row is
    /// one point, a trace row one per fixed-Talbot node, each point once per
    /// z mode of the electrode ([`forward_options`]); plus the plots
    /// ([`plot::files`]). With the FD forward the traces cost one FD run of
    /// nodes × steps per evaluation instead.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.identify;
        let jacobian = 2.0 * c.free.len() as f64;
        let evaluations = LM_ITERATIONS * (jacobian + 1.0) + jacobian;
        if let (IdentifyForward::Fd, Some(fd)) = (c.forward, &c.fd) {
            let nodes: f64 = fd.cells.iter().map(|&n| n as f64 + 1.0).product();
            let units = evaluations * nodes * fd_steps(c, fd.dt);
            return Work {
                units,
                unit: "FD-forward node-steps",
                seconds: units * SECONDS_PER_FD_FORWARD_NODE_STEP,
            };
        }
        let fo = forward_options(s);
        let per_eval: f64 = c
            .loaded
            .iter()
            .map(|d| match d.kind {
                DataKind::Impedance => d.len() as f64,
                _ => fo.talbot_nodes as f64 * d.len() as f64,
            })
            .sum::<f64>()
            * fo.modes.nz as f64;
        let units = evaluations * per_eval;
        Work {
            units,
            unit: "exact-engine point evaluations",
            seconds: units * SECONDS_PER_EXACT_EVAL
                + plot::files(s).len() as f64 * SECONDS_PER_PLOT,
        }
    }

    fn files(&self, s: &Scene) -> Vec<String> {
        plot::files(s)
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// The forward-model options of the scene.
pub(crate) fn forward_options(s: &Scene) -> ForwardOptions {
    let (electrode, nz) = match s.identify.electrode {
        IdentifyElectrode::Uniform => (ElectrodeProfile::Uniform, 1),
        IdentifyElectrode::Linear { a_l } => (ElectrodeProfile::Linear { a_l }, NZ_MODES),
        IdentifyElectrode::SheetResistance { ohm_per_square } => (
            ElectrodeProfile::SheetResistance { ohm_per_square },
            NZ_MODES,
        ),
    };
    ForwardOptions {
        electrode,
        modes: ModeCounts { ny: 1, nz },
        coupling: s.coupling,
        inertia: s.beam.inertia,
        talbot_nodes: 24,
        traces: match (s.identify.forward, &s.identify.fd) {
            (IdentifyForward::Fd, Some(fd)) => TraceEngine::Fd(FdForward {
                cells: fd.cells,
                spacing: [fd.x_spacing, Spacing::Uniform, Spacing::Uniform],
                scheme: Scheme::TrBdf2,
                dt: fd.dt,
            }),
            _ => TraceEngine::Exact,
        },
    }
}

/// Runs the stage: the fit, its checks and report section, then the plots.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let c = &s.identify;
    let setup = FitSetup {
        base: s.params.clone(),
        free: c.free.clone(),
        start: c.start.iter().map(|(k, v)| (k.clone(), *v)).collect(),
        noise: c.noise.as_ref().map(|n| n.relative),
        forward: forward_options(s),
        lm: LmOptions::default(),
    };
    let r = match fit(&setup, &c.loaded) {
        Ok(r) => r,
        Err(ipmc3d::Error::FitFailed {
            solver,
            reason,
            iterations,
            history,
        }) => {
            ctx.check_holds(
                "identify_converged",
                false,
                format!("{solver}: {reason} after {iterations} iterations (history in the report's identify section)"),
            );
            return ctx.report.set_identify(&json!({
                "converged": false,
                "iterations": iterations,
                "reason": reason,
                "history": history,
            }));
        }
        Err(e) => return Err(e.into()),
    };
    emit_checks(ctx, &r);
    ctx.report.set_identify(&section(ctx.scene, &r))?;
    plot::plot(ctx, &setup, &r)
}

/// The report's `identify` section.
fn section(s: &Scene, r: &FitResult) -> serde_json::Value {
    let c = &s.identify;
    let estimates: BTreeMap<&str, serde_json::Value> = r
        .keys
        .iter()
        .zip(r.values.iter().zip(&r.std))
        .map(|(k, (v, sd))| {
            (
                k.as_str(),
                json!({"value": v, "std": sd, "unit": keys::unit(k)}),
            )
        })
        .collect();
    let exponents: BTreeMap<&str, f64> = r
        .keys
        .iter()
        .map(String::as_str)
        .zip(r.weakest.exponents.iter().copied())
        .collect();
    let weights = match &c.noise {
        Some(n) => format!("from noise.relative = {}", n.relative),
        None => format!(
            "from the residuals (no noise given): unit weights, covariance scaled by χ²/dof = {:.4e}",
            r.chi2_per_dof
        ),
    };
    let mut out = json!({
        "forward": c.forward.name(),
        "free": r.keys,
        "estimates": estimates,
        "correlation": r.correlation,
        "weakest_direction": {"exponents": exponents, "relative_std": r.weakest.relative_std},
        "identifiable": r.weakest.identifiable,
        "identifiability": r.weakest.sentence,
        "chi2_per_dof": r.chi2_per_dof,
        "iterations": r.iterations,
        "converged": true,
        "weights": weights,
        "history": r.history,
        "data": c.data.iter().zip(&c.loaded).map(|(d, l)| json!({
            "kind": d.kind.name(), "file": d.file, "rows": l.len()
        })).collect::<Vec<_>>(),
    });
    if let Some(fd) = &c.fd {
        out["fd"] = json!({
            "cells": fd.cells,
            "x_spacing": fd.x_spacing,
            "dt": fd.dt,
            "scheme": Scheme::TrBdf2.name(),
        });
    }
    out
}

/// Convergence, χ²/dof, the weakest direction, and the truth when known.
fn emit_checks(ctx: &mut Ctx, r: &FitResult) {
    let c = &ctx.scene.identify;
    ctx.check_holds(
        "identify_converged",
        true,
        format!(
            "Levenberg–Marquardt converged in {} iterations",
            r.iterations
        ),
    );
    let m: usize = c.loaded.iter().map(|d| d.residual_count()).sum();
    ctx.check(
        "identify_chi2_per_dof",
        r.chi2_per_dof,
        format!(
            "χ²/(m − n), m = {m} residuals, n = {} free; weights {}",
            r.keys.len(),
            if r.noise_given {
                "from noise.relative (≈ 1 expected)"
            } else {
                "unit (no noise given)"
            }
        ),
    );
    ctx.check(
        "identify_weakest_relative_std",
        r.weakest.relative_std,
        r.weakest.sentence.clone(),
    );
    ctx.check("identify_iterations", r.iterations as f64, "LM iterations");
    if !c.truth.is_empty() {
        let devs: Vec<(String, f64)> = r
            .keys
            .iter()
            .zip(r.values.iter().zip(&r.std))
            .filter_map(|(k, (v, sd))| c.truth.get(k).map(|t| (k.clone(), (v - t).abs() / sd)))
            .collect();
        let max = devs.iter().map(|(_, d)| *d).fold(0.0, f64::max);
        ctx.check(
            "identify_truth_sigma_max",
            max,
            format!(
                "max over the keys with a known truth of |p̂ − p|/σ: {}",
                devs.iter()
                    .map(|(k, d)| format!("{k} {d:.2}σ"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
    }
}
