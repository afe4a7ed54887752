//! Probe values every stage can fill: the closed-form model at each probe
//! point (keys `<quantity>_model`). Which stages fill which keys each stage
//! declares ([`super::Stage::probe_keys`], from the lists here); a probe no
//! listed stage fills is refused at load.
//!
//! `q_electrode_<source>` is the charge per unit area \[C/m²\] of the
//! electrode on the probe's side of the mid-plane (x ≥ 0: x = +h, else
//! x = −h) at the probe's y, z and t: q_e = −κe ∂nφ with n the normal into
//! the polymer, i.e. +κe ∂xφ(+h) or −κe ∂xφ(−h) (for the model from its
//! analytic gradient; for the FD from the discrete half-cell flux,
//! `ipmc3d::fd::diagnostics::electrode_charge_density`). `moment_<source>` is
//! M_zy \[N·m\] (Eq 51) at the probe's z and t.

use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;

use super::Ctx;
use crate::error::Result;

/// The closed-form model's keys: filled by every stage that builds the
/// scene's model (`claims`, `series`, `fd`), at any probe time.
pub const MODEL_KEYS: &[&str] = &[
    "phi_model",
    "lap_phi_model",
    "rho_model",
    "c_plus_model",
    "sigma_model",
    "q_electrode_model",
    "moment_model",
];

/// The FD's keys: filled by the `fd` stage (either family) for a probe at
/// t ≤ t_end (the probe times are output times), when t_end > 0.
pub const FD_KEYS: &[&str] = &[
    "phi_fd",
    "lap_phi_fd",
    "rho_fd",
    "c_plus_fd",
    "q_electrode_fd",
    "moment_fd",
];

/// The model's values at every probe (keys `<quantity>_model`).
pub fn model_probes(ctx: &mut Ctx, model: &Model) -> Result<()> {
    for pr in ctx.scene.probes.clone() {
        let v = model.eval(Point::new(pr.x, pr.y, pr.z, pr.t))?;
        ctx.probe_value(&pr.name, "phi_model", v.phi);
        ctx.probe_value(&pr.name, "lap_phi_model", v.psi);
        ctx.probe_value(&pr.name, "rho_model", v.rho);
        ctx.probe_value(&pr.name, "c_plus_model", v.c_plus);
        ctx.probe_value(
            &pr.name,
            "sigma_model",
            model.sigma(Point::new(pr.x, pr.y, pr.z, pr.t))?,
        );
        let h = model.params().h;
        let (xe, sign) = if pr.x >= 0.0 { (h, 1.0) } else { (-h, -1.0) };
        let e = model.eval(Point::new(xe, pr.y, pr.z, pr.t))?;
        ctx.probe_value(
            &pr.name,
            "q_electrode_model",
            sign * model.params().kappa_e * e.grad_phi[0],
        );
        ctx.probe_value(
            &pr.name,
            "moment_model",
            model.moment_separable(pr.z, pr.t)?,
        );
    }
    Ok(())
}
