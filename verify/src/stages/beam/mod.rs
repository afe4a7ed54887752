//! The `beam` stage: the elastica against exact references, the tolerance
//! sweep, the paper's closed form against Eq (63), and tip trajectories
//! driven by the model's moment.

pub mod config;

use std::time::Instant;

use serde::Serialize;

use std::path::Path;

use super::cost::SECONDS_PER_SMALL_UNIT;
use super::moments::model_moments;
use super::ranges::{positive_list, tolerance_list, under};
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::{scene_error, Result};
use crate::plot::{lines, panels, LineSeries, LinesSpec, Panel, PanelsSpec, Scale};
use config::BeamCase;
use ipmc3d::beam::closed_form::PaperOmega;
use ipmc3d::beam::reference::{circular_arc_tip, tip_load_elastica};
use ipmc3d::beam::{
    shoot_tip_load, solve_arc_length, solve_z_form, Beam, Interpolation, MomentCoordinate,
    Tabulated, Tolerance, Uniform,
};
use ipmc3d::model::potential::Model;
use ipmc3d::model::printed_moment::PrintedMoment;
use ipmc3d::signal::VoltageInput;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "beam_arc_*",
    "beam_tip_load_*",
    "beam_tolerance_*",
    "beam_closed_form_*",
    "beam_trajectory_*",
    "beam_yi_*",
];

/// The `beam` stage.
pub struct BeamStage;

impl Stage for BeamStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// The tolerance and the cases are checked in every scene.
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        let err = |key: &str, msg: String| scene_error(file, key, msg);
        let b = &s.beam;
        if !(b.tolerance.is_finite() && (1e-13..=0.1).contains(&b.tolerance)) {
            return Err(err(
                "beam.tolerance",
                format!("{} is out of range: allowed [1e-13, 0.1]", b.tolerance),
            ));
        }
        for (i, c) in b.cases.iter().enumerate() {
            let key = |k: &str| format!("beam.cases[{i}].{k}");
            match c {
                BeamCase::UniformMoment { kappa_l } => {
                    positive_list(file, &key("kappa_l"), kappa_l, 1e3)?
                }
                BeamCase::TipLoad { alpha } => positive_list(file, &key("alpha"), alpha, 1e4)?,
                BeamCase::ToleranceSweep { tolerances } => {
                    tolerance_list(file, &key("tolerances"), tolerances)?
                }
                BeamCase::Trajectory { times, .. } | BeamCase::ClosedForm { times, .. } => {
                    if let Some(t) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
                        return Err(err(
                            &key("times"),
                            format!("{t} is out of range: allowed finite and >= 0 s"),
                        ));
                    }
                    if let BeamCase::Trajectory { inputs, dt, .. } = c {
                        let t_max = times.iter().copied().fold(0.0, f64::max);
                        if let Some(dt) = *dt {
                            if !(dt.is_finite() && dt > 0.0 && t_max / dt <= 1e5) {
                                return Err(err(
                                    &key("dt"),
                                    format!("{dt} is out of range: allowed finite, > 0 s and max(times)/dt <= 1e5"),
                                ));
                            }
                        }
                        for (k, inp) in inputs.iter().enumerate() {
                            inp.validate().map_err(|e| {
                                under(file, &format!("beam.cases[{i}].inputs[{k}]."), e)
                            })?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// 1D data only; the tolerance sweep and the trajectories plot.
    fn memory(&self, s: &Scene) -> Memory {
        Memory::default().with_plots(s.beam.cases.iter().any(|c| {
            matches!(
                c,
                BeamCase::ToleranceSweep { .. } | BeamCase::Trajectory { .. }
            )
        }))
    }

    fn work(&self, s: &Scene) -> Work {
        let units = 1e4 * s.beam.cases.len().max(1) as f64;
        Work {
            units,
            unit: "ODE steps",
            seconds: units * SECONDS_PER_SMALL_UNIT,
        }
    }

    fn files(&self, s: &Scene) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for c in &s.beam.cases {
            let f = match c {
                BeamCase::ToleranceSweep { .. } => "beam_tolerance.png",
                BeamCase::Trajectory { .. } => "tip_trajectories.png",
                _ => continue,
            };
            if !out.iter().any(|o| o == f) {
                out.push(f.to_string());
            }
        }
        out
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

#[derive(Serialize)]
struct TrajRow {
    input: String,
    t: f64,
    v: f64,
    tip_eq51: Option<f64>,
    tip_eq52: Option<f64>,
    tip_eq71: Option<f64>,
    refusal_eq71: Option<String>,
}

/// Runs the stage.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let beam = Beam::from_params(p, s.beam.inertia)?;
    for r in ipmc3d::params::InertiaReading::ALL {
        ctx.check(
            &format!("beam_yi_{}", r.name()),
            p.young * r.inertia(p.h, p.w, p.l),
            format!(
                "YI with I of Eq (60) read as {} [N·m² for the standard reading]",
                r.name()
            ),
        );
    }
    let tol = Tolerance::new(s.beam.tolerance)?;
    for case in &s.beam.cases {
        match case {
            BeamCase::UniformMoment { kappa_l } => uniform(ctx, &beam, kappa_l, &tol)?,
            BeamCase::TipLoad { alpha } => tip_load(ctx, alpha, &tol)?,
            BeamCase::ToleranceSweep { tolerances } => sweep(ctx, tolerances)?,
            BeamCase::ClosedForm { times, moment } => closed_form(ctx, &beam, times, *moment)?,
            BeamCase::Trajectory { times, inputs, dt } => {
                trajectory(ctx, &beam, &sample_times(times, *dt), inputs)?
            }
        }
    }
    Ok(())
}

fn uniform(ctx: &mut Ctx, beam: &Beam, kappa_l: &[f64], tol: &Tolerance) -> Result<()> {
    let mut worst: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    for &kl in kappa_l {
        let kappa = kl / beam.length;
        let m = Uniform::new(kappa * beam.yi)?;
        let shape = solve_arc_length(beam, &m, MomentCoordinate::MaterialArcLength, tol)?;
        let (x, z, _) = circular_arc_tip(kappa, beam.length);
        let scale = beam.length;
        worst = worst.max(((shape.tip_x - x).abs() + (shape.tip_z - z).abs()) / scale);
        if kl < std::f64::consts::FRAC_PI_2 * 0.99 {
            let zf = solve_z_form(beam, &m, MomentCoordinate::DeformedZ, tol)?;
            worst_z = worst_z.max((zf.tip_x - x).abs() / scale);
        }
    }
    ctx.check(
        "beam_arc_error",
        worst,
        format!(
            "max (|Δx| + |Δz|)/L of the arc-length tip against the exact arc over κL = {kappa_l:?}"
        ),
    );
    ctx.check(
        "beam_arc_z_form_error",
        worst_z,
        "max |Δx|/L of the z form (Eqs 63, 71–72) against the exact arc, κL < π/2",
    );
    Ok(())
}

fn tip_load(ctx: &mut Ctx, alpha: &[f64], tol: &Tolerance) -> Result<()> {
    let beam = Beam::new(1.0, 1.0)?;
    let mut rows = Vec::new();
    let mut worst: f64 = 0.0;
    for &a in alpha {
        let sol = shoot_tip_load(&beam, None, a, tol)?;
        let exact = tip_load_elastica(a)?;
        let e = (sol.shape.tip_x - exact.x_over_l)
            .abs()
            .max((sol.shape.tip_z - exact.z_over_l).abs());
        worst = worst.max(e);
        rows.push(serde_json::json!({"alpha": a, "x_over_l": sol.shape.tip_x, "exact_x_over_l": exact.x_over_l, "z_over_l": sol.shape.tip_z, "exact_z_over_l": exact.z_over_l, "iterations": sol.iterations, "residual": sol.residual}));
    }
    ctx.check(
        "beam_tip_load_error",
        worst,
        "max |Δ|/L of the shooting tip against the elliptic-integral elastica [Bisshopp1945]",
    );
    ctx.series("beam", "tip_load", &rows)
}

fn sweep(ctx: &mut Ctx, tolerances: &[f64]) -> Result<()> {
    let beam = Beam::new(1.0, 1.0)?;
    let m = Uniform::new(2.0)?; // κL = 2
    let (x, _, _) = circular_arc_tip(2.0, 1.0);
    let mut errs = Vec::new();
    let mut secs = Vec::new();
    for &t in tolerances {
        let tol = Tolerance::new(t)?;
        let t0 = Instant::now();
        let shape = solve_arc_length(&beam, &m, MomentCoordinate::MaterialArcLength, &tol)?;
        secs.push(t0.elapsed().as_secs_f64());
        errs.push((shape.tip_x - x).abs().max(1e-17));
    }
    let monotone = errs.windows(2).all(|w| w[1] <= w[0] * 1.5);
    ctx.check_holds(
        "beam_tolerance_monotone",
        monotone,
        format!("tip error vs requested tolerance {tolerances:?}: {errs:?}"),
    );
    ctx.series(
        "beam",
        "tolerance_sweep",
        &serde_json::json!({"tolerance": tolerances, "error": errs, "seconds": secs}),
    )?;
    let spec = LinesSpec {
        title: "Elastica tip error vs requested tolerance (κL = 2)".into(),
        x_label: "relative tolerance".into(),
        y_label: "|x_tip − exact| / L".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![LineSeries::new(
            "Dormand–Prince 5(4), arc length",
            tolerances.to_vec(),
            errs,
        )],
        ..LinesSpec::default()
    };
    let path = ctx.plot("beam_tolerance.png");
    lines(&path, &spec)
}

fn closed_form(ctx: &mut Ctx, beam: &Beam, times: &[f64], moment: f64) -> Result<()> {
    let s = ctx.scene;
    let m = Uniform::new(moment)?;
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

/// `times` and, with `dt`, every k·dt up to the largest of them (sorted, unique).
fn sample_times(times: &[f64], dt: Option<f64>) -> Vec<f64> {
    let mut ts = times.to_vec();
    if let Some(dt) = dt {
        let t_max = times.iter().copied().fold(0.0, f64::max);
        let n = (t_max / dt + 1e-9).floor() as usize;
        ts.extend((0..=n).map(|k| k as f64 * dt));
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(1.0));
    ts
}

/// The moment's name for the scene's coupling.
fn coupling_label(c: ipmc3d::exact::Coupling) -> String {
    match c {
        ipmc3d::exact::Coupling::PaperEq39 => "M of Eq 51 (σ of Eq 39)".into(),
        ipmc3d::exact::Coupling::ChargeEigenstress { alpha0 } => {
            format!("M = α0∬xρ dA (α0 = {alpha0:e} Pa·m³/C)")
        }
    }
}

fn trajectory(ctx: &mut Ctx, beam: &Beam, times: &[f64], inputs: &[VoltageInput]) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let inputs: Vec<VoltageInput> = if inputs.is_empty() {
        vec![s.input]
    } else {
        inputs.to_vec()
    };
    let tol = Tolerance::new(s.beam.tolerance)?;
    let zs: Vec<f64> = (0..=32).map(|i| p.l * i as f64 / 32.0).collect();
    let m_label = coupling_label(s.coupling);
    let mut rows = Vec::new();
    // One panel per moment (their tips differ by orders of magnitude), one line per input.
    let mut p51 = Vec::new();
    let mut p52 = Vec::new();
    let mut p71 = Vec::new();
    let mut notes = Vec::new();
    let mut undefined_all: Vec<(Vec<String>, String)> = Vec::new();
    for input in &inputs {
        let name = input.kind_name().to_string();
        let model = Model::new(p, *input, s.model)?;
        let printed = PrintedMoment::new(p, model.derived(), s.model.eq53);
        for &t in times {
            let v = input.at(t);
            let tip51 = model_moments(&model, s.coupling, &zs, t)
                .and_then(|m| Tabulated::new(zs.clone(), m, Interpolation::CubicNatural))
                .and_then(|m| solve_arc_length(beam, &m, s.beam.coordinate, &tol))
                .map(|sh| sh.tip_x)
                .ok();
            let eq52_table = zs
                .iter()
                .map(|&z| printed.eq52(z, v))
                .collect::<ipmc3d::Result<Vec<f64>>>()
                .and_then(|m| Tabulated::new(zs.clone(), m, Interpolation::CubicNatural));
            let tip52 = eq52_table
                .as_ref()
                .ok()
                .and_then(|m| solve_arc_length(beam, m, s.beam.coordinate, &tol).ok())
                .map(|sh| sh.tip_x);
            let (tip71, refusal) = match eq52_table.and_then(|m| {
                PaperOmega::new(p, beam.yi, &m, s.beam.m_reading, t)
                    .and_then(|w| w.tip_eq71(beam.length))
            }) {
                Ok((_, d)) => (Some(d), None),
                Err(e) => (None, Some(e.to_string())),
            };
            rows.push(TrajRow {
                input: name.clone(),
                t,
                v,
                tip_eq51: tip51,
                tip_eq52: tip52,
                tip_eq71: tip71,
                refusal_eq71: refusal,
            });
        }
        let r: Vec<&TrajRow> = rows.iter().filter(|r| r.input == name).collect();
        let tt: Vec<f64> = r.iter().map(|r| r.t).collect();
        let pick = |f: fn(&TrajRow) -> Option<f64>| {
            r.iter()
                .map(|x| f(x).unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        };
        for (panel, f, what) in [
            (
                &mut p51,
                (|x: &TrajRow| x.tip_eq51) as fn(&TrajRow) -> Option<f64>,
                m_label.as_str(),
            ),
            (&mut p52, |x: &TrajRow| x.tip_eq52, "M of Eq 52 (printed)"),
            (&mut p71, |x: &TrajRow| x.tip_eq71, "Eqs 64–72"),
        ] {
            let y = pick(f);
            let undefined = y.iter().filter(|v| v.is_nan()).count();
            if undefined == y.len() {
                let why = if what == "Eqs 64–72" {
                    r.iter()
                        .find_map(|x| x.refusal_eq71.clone())
                        .unwrap_or_default()
                } else {
                    "the elastica refused every sample (see the report's errors)".into()
                };
                let text = format!("{what}: undefined at all {} samples — {why}", y.len());
                // One note for every input refused for the same reason.
                match undefined_all.iter_mut().find(|(_, t)| *t == text) {
                    Some((names, _)) => names.push(name.clone()),
                    None => undefined_all.push((vec![name.clone()], text)),
                }
                continue;
            }
            if undefined > 0 {
                notes.push(format!(
                    "{name}, {what}: undefined at {undefined} of {} samples (gaps in the line)",
                    y.len()
                ));
            }
            let mut ls = LineSeries::new(name.clone(), tt.clone(), y);
            ls.markers = tt.len() <= 60;
            panel.push(ls);
        }
        let refused = r.iter().filter(|x| x.refusal_eq71.is_some()).count();
        ctx.check(
            &format!("beam_trajectory_{name}_closed_form_refused"),
            refused as f64,
            format!(
                "times (of {}) at which Eqs 64–72 have no real value; first reason: {}",
                r.len(),
                r.iter()
                    .find_map(|x| x.refusal_eq71.clone())
                    .unwrap_or_default()
            ),
        );
        let peak = r
            .iter()
            .filter_map(|x| x.tip_eq51)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        ctx.check(
            &format!("beam_trajectory_{name}_peak_tip_eq51"),
            peak,
            format!("peak |tip deflection| [m] driven by the model's moment ({m_label})"),
        );
    }
    notes.extend(
        undefined_all
            .into_iter()
            .map(|(names, text)| format!("{}: {text}", names.join(", "))),
    );
    let mut ps = vec![
        Panel {
            title: format!("shooting (Eq 63), {m_label}"),
            y_label: "tip deflection x(L) [m]".into(),
            series: p51,
        },
        Panel {
            title: "shooting (Eq 63), M of Eq 52 as printed".into(),
            y_label: "tip deflection x(L) [m]".into(),
            series: p52,
        },
    ];
    if !p71.is_empty() {
        ps.push(Panel {
            title: "the paper's closed form, Eqs 64–72".into(),
            y_label: "tip deflection [m]".into(),
            series: p71,
        });
    }
    let columns = ps.len();
    let spec = PanelsSpec {
        title: format!(
            "Tip trajectories ({}; YI = {:.3e} N·m²), one panel per moment (their tips differ by orders of magnitude)",
            s.beam.coordinate.name(),
            beam.yi
        ),
        x_label: "t [s]".into(),
        panels: ps,
        columns,
        notes,
        size: Some((800 * columns as u32, 560)),
    };
    let path = ctx.plot("tip_trajectories.png");
    panels(&path, &spec)?;
    ctx.series("beam", "tip_trajectories", &rows)
}
