//! The paper's closed form (Eqs 64–72) against the elastica of Eq (63)
//! under a uniform moment.

use crate::error::Result;
use crate::stages::Ctx;
use ipmc3d::beam::closed_form::PaperOmega;
use ipmc3d::beam::{Beam, Uniform};

/// The Eq (63) residual of the closed form at each time (or its typed refusal).
pub(super) fn run(ctx: &mut Ctx, beam: &Beam, times: &[f64], moment: f64) -> Result<()> {
    let s = ctx.scene;
    let m = Uniform::new(moment)?;
    ctx.record_tip("closed_form", moment, beam, Some(s.params.h));
    let mut rows = Vec::new();
    for &t in times {
        match PaperOmega::new(&s.params, beam.yi, &m, s.beam.m_reading, t)
            .and_then(|w| w.check(beam.length, 32))
        {
            Ok(c) => {
                let rel = c.max_residual / c.curvature_scale.max(f64::MIN_POSITIVE);
                rows.push(serde_json::json!({"t": t, "eq63_relative_residual": rel, "omega0": c.omega0, "slope0": c.slope0}));
                ctx.check(&format!("beam_closed_form_eq63_t{t}"), rel, format!("max |ω″ − (M/YI)(1 + ω′²)^{{3/2}}|/(M/YI) of Eq (64) ({} reading of m); clamp ω(0) = {:.3e}, ω′(0) = {:.3e}", s.beam.m_reading.name(), c.omega0, c.slope0));
            }
            Err(e) => {
                rows.push(serde_json::json!({"t": t, "refused": e.to_string()}));
                ctx.check_holds(
                    &format!("beam_closed_form_refused_t{t}"),
                    true,
                    format!("typed refusal: {e}"),
                );
            }
        }
    }
    ctx.series("beam", "closed_form", &rows)
}
