//! The `double_layer` stage: the 1D nonlinear PNP with the double-layer
//! options of [`ipmc3d::pnp::DoubleLayer`] (Stern layer δ, Bikerman steric
//! limit ν, Faradaic leak R_F) against their independent references, at and
//! around the paper's 2.3 V ≈ 91 RT/F.
//!
//! - **Rows** (report `double_layer.rows`): per model (`dilute`, `stern`,
//!   `steric`, `stern_steric`) and voltage, the steady electrode charge
//!   `q_nonlinear` ([`Pnp1d::steady`](ipmc3d::pnp::Pnp1d::steady)) and
//!   `q_linear`, the linear counterpart with the same Stern layer on the same
//!   grid ([`Pnp1d::steady_linear`](ipmc3d::pnp::Pnp1d::steady_linear),
//!   C_D/(1 + δ) per electrode; the steric limit is not linearised), plus the
//!   independent layer equilibrium `q_equilibrium`
//!   ([`ipmc3d::pnp::equilibrium_double_layer`]) and the regime.
//! - **Small signal** (`double_layer.small_signal`): the charging time
//!   τ(V_bias) of the linearised steady state ([`ipmc3d::pnp::SmallSignal`],
//!   the slowest pole) and τ(V)/τ(0), per model; τ(0) of the dilute model
//!   against the exact engine's pole
//!   ([`ExactSolution::charging_time`](ipmc3d::exact::ExactSolution::charging_time)),
//!   and Z(iω) at V_bias = 0 against the exact impedance.
//! - **Faradaic leak** (`double_layer.faradaic`): the small-V steady current
//!   against V/(2R_F + R_bulk) and the charging pole against the closed-form
//!   linear dispersion relation ([`ipmc3d::pnp::linear_leak_pole`]), and the
//!   2.3 V steady current.

pub mod config;
mod run;
mod validate;

use std::path::Path;

use super::cost::pnp1d;
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "double_layer_dilute_ratio_at_2_3v",
    "double_layer_stern_linear_identity",
    "double_layer_equilibrium_rel",
    "double_layer_stern_ratio_increasing",
    "double_layer_steric_ratio_decreasing",
    "double_layer_q_increasing_in_v",
    "double_layer_tau0_vs_exact_pole",
    "double_layer_impedance_vs_exact_rel",
    "double_layer_tau_ratio_at_2_3v",
    "double_layer_tau_decreasing",
    "double_layer_faradaic_small_v_current_rel",
    "double_layer_faradaic_pole_rel",
];

/// The `double_layer` stage.
pub struct DoubleLayerStage;

/// The number of models (rows per voltage) of a section.
fn models(s: &Scene) -> f64 {
    let c = &s.double_layer;
    (1 + c.delta.len() + c.nu.len() + c.stern_steric.len()) as f64
}

impl Stage for DoubleLayerStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// ~30 vectors of the nodes at a time (one steady state, its linear
    /// counterpart, the block-tridiagonal Newton or small-signal system).
    fn memory(&self, s: &Scene) -> Memory {
        let n = s.double_layer.cells as f64 + 1.0;
        let mut m = Memory::default();
        m.consider(8.0 * n * 30.0, "double_layer.cells");
        m.with_plots(true)
    }

    /// What [`run::run`] solves, in Newton iterations of the 1D PNP per
    /// node ([`pnp1d`]): every model's continued sweep over the voltages
    /// (each steady state beside its one linear solve, negligible), the
    /// small-signal analysis at every bias of the dilute model and of one
    /// model of each other kind present, the 26 impedances of the dilute
    /// model at zero bias, and the leak (its 1 mV steady state, its pole, and
    /// its 2.3 V steady state, which time-steps to steady state); plus the
    /// two plots.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.double_layer;
        let n = c.cells as f64 + 1.0;
        let kinds = [
            !c.delta.is_empty(),
            !c.nu.is_empty(),
            !c.stern_steric.is_empty(),
        ];
        let small_signal_models = 1.0 + kinds.iter().filter(|&&k| k).count() as f64;
        let sweep = models(s) * c.voltages.len() as f64 * pnp1d::STEADY;
        let small_signal = small_signal_models * c.bias.len() as f64 * pnp1d::SMALL_SIGNAL
            + 26.0 * pnp1d::IMPEDANCE;
        let leak = pnp1d::STEADY + pnp1d::SMALL_SIGNAL + pnp1d::LEAK_AT_PAPER_VOLTS;
        pnp1d::work(n * (sweep + small_signal + leak), self.files(s).len())
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec![
            "double_layer_charge.png".into(),
            "double_layer_tau.png".into(),
        ]
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run::run(ctx)
    }
}
