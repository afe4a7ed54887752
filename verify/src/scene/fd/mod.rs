//! The `fd` stage: the finite-difference ground truth of Eq (16) against the model.
//!
//! *Verification family* ([`verification`]): boundary and initial data from
//! the closed-form model, so the FD converges to the model iff the model
//! solves Eq (16). *Physical family* ([`physical`]): blocking electrodes; the
//! field is compared with the model, and its moment (Eqs 39–41, 51 on the FD
//! field) feeds the beam. [`run`] dispatches on the scene's boundary family;
//! what both share is in [`common`].

mod common;
mod gap;
mod physical;
mod series_gap;
mod verification;

use super::ctx::Ctx;
use super::probes::model_probes;
use super::schema::FdBoundary;
use crate::error::Result;
use ipmc3d::model::potential::Model;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "fd_mms_order_*",
    "fd_mms_error_*",
    "fd_model_order_*",
    "fd_model_error_*",
    "fd_charge_drift",
    "fd_tip_gap_*",
    "fd_tip_amplitude_ratio_*",
    "fd_tip_phase_lag_deg_*",
    "fd_rc_time_*",
    "fd_gap_*",
    "fd_series_gap_*",
];

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let model = Model::new(&s.params, s.input, s.model)?;
    model_probes(ctx, &model)?;
    match s.fd.boundary {
        FdBoundary::Verification => verification::run(ctx, &model),
        FdBoundary::Physical if s.fd.gap_decomposition => gap::run(ctx, &model),
        FdBoundary::Physical => physical::run(ctx, &model),
    }
}
