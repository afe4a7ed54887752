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

use super::cost::SECONDS_PER_SMALL_UNIT;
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

    /// ~40 Newton iterations per steady state (models × voltages, the biases
    /// of four models, the leak), ~100 block solves per charging time, ~40
    /// per impedance sweep; each an O(n) sweep, counted in cell-steps. At
    /// [`SECONDS_PER_SMALL_UNIT`] this over-predicts ≈ 13× (default scene:
    /// 12 s predicted, 0.9 s measured on 2 cores idle; a node of a tridiagonal
    /// sweep costs far less than an ODE step): a safe bound.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.double_layer;
        let n = c.cells as f64 + 1.0;
        let steady = models(s) * c.voltages.len() as f64 + 4.0 * c.bias.len() as f64 + 4.0;
        let units = n * (40.0 * steady + 100.0 * 4.0 * c.bias.len() as f64 + 3.0 * 40.0);
        Work {
            units,
            unit: "1D cell-steps",
            seconds: units * SECONDS_PER_SMALL_UNIT,
        }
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
