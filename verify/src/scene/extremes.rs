//! The `extremes` stage: inputs at and past the edges of every formula's
//! domain. Each case must end in finite, verified numbers or a typed
//! refusal — a NaN, an infinity or a panic fails the case.

use std::panic::{catch_unwind, AssertUnwindSafe};

use serde::Serialize;

use super::ctx::Ctx;
use super::load::merge_patch;
use super::schema::ExtremeCase;
use crate::error::{finite, Error, Result};
use ipmc3d::beam::closed_form::{MReading, PaperOmega};
use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;
use ipmc3d::params::Params;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["extremes_*"];

#[derive(Serialize)]
struct Outcome {
    case: String,
    step: &'static str,
    value: Option<f64>,
    refusal: Option<String>,
}

/// One step: `Ok(v)` must be finite; `Err` must be a typed refusal.
fn step(
    out: &mut Vec<Outcome>,
    case: &str,
    name: &'static str,
    f: impl FnOnce() -> Result<f64>,
) -> bool {
    let r = catch_unwind(AssertUnwindSafe(f));
    let (ok, value, refusal) = match r {
        Ok(Ok(v)) if v.is_finite() => (true, Some(v), None),
        Ok(Ok(v)) => (false, None, Some(format!("non-finite value {v}"))),
        // A refusal must be about the domain, not an overflow caught late.
        Ok(Err(e)) => (
            !matches!(e, Error::Lib(ipmc3d::Error::NonFinite { .. })),
            None,
            Some(e.to_string()),
        ),
        Err(_) => (false, None, Some("panicked".to_string())),
    };
    out.push(Outcome {
        case: case.to_string(),
        step: name,
        value,
        refusal,
    });
    ok
}

/// The scene's parameters with the case's overrides (a JSON merge patch), validated.
fn case_params(base: &Params, case: &ExtremeCase) -> Result<Params> {
    if case.params.is_null() {
        return Ok(base.clone());
    }
    let key = format!("extremes.cases.{}.params", case.name);
    let mut v = serde_json::to_value(base)
        .map_err(|e| Error::invalid(&key, e, "serializable parameters"))?;
    merge_patch(&mut v, &case.params);
    let p: Params = serde_json::from_value(v)
        .map_err(|e| Error::invalid(&key, e, "the keys and types of `params`"))?;
    p.validate()?;
    Ok(p)
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let mut out = Vec::new();
    for case in &s.extremes.cases {
        let name = case.name.as_str();
        let before = out.len();
        let params = case_params(&s.params, case);
        let input = case.input.unwrap_or(s.input);
        let opts = case.model.unwrap_or(s.model);
        let mut ok = true;
        out.push(Outcome {
            case: name.to_string(),
            step: "params",
            value: None,
            refusal: params.as_ref().err().map(|e| e.to_string()),
        });
        if let Ok(p) = &params {
            ok &= step(&mut out, name, "model_phi", || {
                let m = Model::new(p, input, opts)?;
                let d = m.derived();
                let mut worst: f64 = 0.0;
                for x in [-p.h, -p.h + 1.0 / d.a, 0.0, p.h - 1.0 / d.a, p.h] {
                    let v = m.eval(Point::new(x, 0.3 * p.w, 0.6 * p.l, 0.7))?;
                    worst = worst.max(finite("extremes", "phi", v.phi)?.abs());
                    finite("extremes", "rho", v.rho)?;
                }
                Ok(worst)
            });
            ok &= step(&mut out, name, "model_moment_eq51", || {
                Ok(Model::new(p, input, s.model)?.moment_separable(0.5 * p.l, 0.7)?)
            });
            let m = case.moment;
            ok &= step(&mut out, name, "beam_arc_length_tip", || {
                let beam = Beam::from_params(p, s.beam.inertia)?;
                let moment = m.unwrap_or(1e-9);
                Ok(solve_arc_length(
                    &beam,
                    &Uniform::new(moment)?,
                    MomentCoordinate::MaterialArcLength,
                    &Tolerance::new(1e-10)?,
                )?
                .tip_x)
            });
            ok &= step(&mut out, name, "beam_z_form_tip", || {
                let beam = Beam::from_params(p, s.beam.inertia)?;
                Ok(solve_z_form(
                    &beam,
                    &Uniform::new(m.unwrap_or(1e-9))?,
                    MomentCoordinate::DeformedZ,
                    &Tolerance::new(1e-10)?,
                )?
                .tip_x)
            });
            for (label, reading) in [
                ("closed_form_eq71_tip_m_printed", MReading::Printed),
                ("closed_form_eq71_tip_m_integrated", MReading::Integrated),
            ] {
                ok &= step(&mut out, name, label, || {
                    let beam = Beam::from_params(p, s.beam.inertia)?;
                    let u = Uniform::new(m.unwrap_or(1e-9))?;
                    Ok(PaperOmega::new(p, beam.yi, &u, reading, 600.0)?
                        .tip_eq71(beam.length)?
                        .1)
                });
            }
        }
        let summary: Vec<String> = out[before..]
            .iter()
            .map(|o| match (&o.value, &o.refusal) {
                (Some(v), _) => format!("{}: {v:.3e}", o.step),
                (None, Some(r)) => format!("{}: refused ({r})", o.step),
                _ => o.step.to_string(),
            })
            .collect();
        ctx.check_holds(&format!("extremes_{name}"), ok, summary.join("; "));
    }
    ctx.series("extremes", "extremes", &out)
}
