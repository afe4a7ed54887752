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
mod gap;
mod physical;
mod series_gap;
mod verification;
mod vs_exact;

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

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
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
