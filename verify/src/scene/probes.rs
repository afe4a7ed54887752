//! Probe values every stage can fill: the closed-form model at each probe
//! point (keys `<quantity>_model`).

use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;

use super::ctx::Ctx;
use crate::error::Result;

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
    }
    Ok(())
}
