//! The `extremes` stage: inputs at and past the edges of every formula's
//! domain. Each case must end in finite, verified numbers or a typed
//! refusal — a NaN, an infinity or a panic fails the case.

pub mod config;

use std::panic::{catch_unwind, AssertUnwindSafe};

use serde::Serialize;

use std::path::Path;

use super::cost::SECONDS_PER_SMALL_UNIT;
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::{finite, Error, Result};
use crate::json_patch::merge_patch;
use config::ExtremeCase;
use ipmc3d::beam::closed_form::{MReading, PaperOmega};
use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;
use ipmc3d::params::Params;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["extremes_*"];

/// The `extremes` stage.
pub struct ExtremesStage;

/// The harmonics a case runs with (its patch's, else the scene's).
fn case_harmonics(s: &Scene, c: &ExtremeCase) -> f64 {
    c.params
        .get("harmonics")
        .and_then(|v| v.as_u64())
        .map_or(s.params.harmonics as f64, |k| k as f64)
}

impl Stage for ExtremesStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// Nothing beyond the types: every case's outcome is the test.
    fn validate(&self, _file: &Path, _s: &mut Scene) -> Result<()> {
        Ok(())
    }

    /// Each case builds the model with its own (patched) harmonics (its a, c
    /// and −|k|²a: 3 N³ arrays) beside a case's fixed working set (point
    /// evaluations, the elastica, the error strings: 1.7 MiB measured on the
    /// default extremes scene, 3 MiB allowed); above MAX_HARMONICS the model
    /// refuses before allocating (a typed outcome). No plots.
    fn memory(&self, s: &Scene) -> Memory {
        const CASE_BYTES: f64 = 3.0 * 1024.0 * 1024.0;
        let mut m = Memory::default();
        for (i, c) in s.extremes.cases.iter().enumerate() {
            let n = case_harmonics(s, c).min(ipmc3d::params::MAX_HARMONICS as f64);
            m.consider(
                CASE_BYTES + 8.0 * 3.0 * n.powi(3),
                format!("extremes.cases[{i}].params.harmonics"),
            );
        }
        m
    }

    fn work(&self, s: &Scene) -> Work {
        let units: f64 = s
            .extremes
            .cases
            .iter()
            .map(|c| 1e4 + 100.0 * case_harmonics(s, c).powi(3))
            .sum();
        Work {
            units,
            unit: "point-harmonic terms",
            seconds: units * SECONDS_PER_SMALL_UNIT * 1e-2,
        }
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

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
fn run(ctx: &mut Ctx) -> Result<()> {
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
            let mut c_min: Option<(f64, [f64; 4])> = None;
            ok &= step(&mut out, name, "model_phi", || {
                let m = Model::new(p, input, opts)?;
                let d = m.derived();
                let mut worst: f64 = 0.0;
                for x in [-p.h, -p.h + 1.0 / d.a, 0.0, p.h - 1.0 / d.a, p.h] {
                    let v = m.eval(Point::new(x, 0.3 * p.w, 0.6 * p.l, 0.7))?;
                    worst = worst.max(finite("extremes", "phi", v.phi)?.abs());
                    finite("extremes", "rho", v.rho)?;
                    if v.c_plus.is_finite() && !matches!(c_min, Some(b) if b.0 <= v.c_plus) {
                        c_min = Some((v.c_plus, [x, 0.3 * p.w, 0.6 * p.l, 0.7]));
                    }
                }
                Ok(worst)
            });
            if let Some((c, at)) = c_min {
                ctx.c_plus_min(&format!("model_{name}"), c, at, &format!("the closed form at the 5 points of case `{name}` (faces, 1/a inside them, mid-plane)"));
            }
            ok &= step(&mut out, name, "model_moment_eq51", || {
                Ok(Model::new(p, input, s.model)?.moment_separable(0.5 * p.l, 0.7)?)
            });
            let m = case.moment;
            if let Ok(beam) = Beam::from_params(p, s.beam.inertia) {
                ctx.record_tip(
                    &format!("uniform_{name}"),
                    m.unwrap_or(1e-9),
                    &beam,
                    Some(p.h),
                );
            }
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
