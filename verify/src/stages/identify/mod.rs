//! The `identify` stage: fit the scene's `free` parameters to measured data
//! of a strip with the exact engine as forward model
//! ([`ipmc3d::identify`]), and say which combinations the data fix.
//!
//! Section `identify` (see `config.rs`): `data` (files relative to the
//! scene file, read and checked at load), `free`, `start`, `noise`, and the
//! optional `electrode` and `truth`. The report's section `identify` holds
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
use ipmc3d::identify::{fit, keys, DataKind, FitResult, FitSetup, ForwardOptions, LmOptions};
use serde_json::json;

use super::cost::SECONDS_PER_SMALL_UNIT;
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use config::IdentifyElectrode;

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

/// The `identify` stage.
pub struct IdentifyStage;

impl Stage for IdentifyStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// The Jacobian (rows × free) and the data, a few times over.
    fn memory(&self, s: &Scene) -> Memory {
        let c = &s.identify;
        let rows: usize = c.loaded.iter().map(|d| d.residual_count()).sum();
        Memory::new(
            8.0 * 8.0 * rows as f64 * (c.free.len() as f64 + 4.0),
            "identify.data",
        )
        .with_plots(true)
    }

    /// ~20 iterations of 2n + 1 forward evaluations; an impedance row is one
    /// unit, a trace row ~50 (its step and ramp inversions at 24 Talbot nodes
    /// over the distinct lags). Measured 0.3 s idle for the default scene.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.identify;
        let per_eval: f64 = c
            .loaded
            .iter()
            .map(|d| match d.kind {
                DataKind::Impedance => d.len() as f64,
                _ => 50.0 * d.len() as f64,
            })
            .sum();
        let units = 20.0 * (2.0 * c.free.len() as f64 + 1.0) * per_eval;
        Work {
            units,
            unit: "forward row evaluations",
            seconds: units * SECONDS_PER_SMALL_UNIT,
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
        traces: ipmc3d::identify::TraceEngine::Exact,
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
    json!({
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
    })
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
