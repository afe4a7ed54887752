//! Tip trajectories driven by the model's moment: per input and time, the
//! elastica tip of the scene's coupling and of Eq (52) as printed, and the
//! paper's closed-form tip of Eqs 64–72; one panel per moment.

use serde::Serialize;

use crate::error::Result;
use crate::plot::{panels, LineSeries, Panel, PanelsSpec};
use crate::stages::moments::model_moments;
use crate::stages::Ctx;
use ipmc3d::beam::closed_form::PaperOmega;
use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, Tabulated, Tolerance};
use ipmc3d::exact::Coupling;
use ipmc3d::model::potential::Model;
use ipmc3d::model::printed_moment::PrintedMoment;
use ipmc3d::signal::VoltageInput;

/// Intervals of the z table of the moments.
pub(super) const Z_INTERVALS: usize = 32;

/// One input at one time.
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

/// `times` and, with `dt`, every k·dt up to the largest of them (sorted, unique).
pub(super) fn sample_times(times: &[f64], dt: Option<f64>) -> Vec<f64> {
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
fn coupling_label(c: Coupling) -> String {
    match c {
        Coupling::PaperEq39 => "M of Eq 51 (σ of Eq 39)".into(),
        Coupling::ChargeEigenstress { alpha0 } => {
            format!("M = α0∬xρ dA (α0 = {alpha0:e} Pa·m³/C)")
        }
    }
}

/// Runs every input (the scene's own when `inputs` is empty): its rows,
/// its lines, its checks; then the plot and the series.
pub(super) fn run(
    ctx: &mut Ctx,
    beam: &Beam,
    times: &[f64],
    inputs: &[VoltageInput],
) -> Result<()> {
    let s = ctx.scene;
    let inputs: Vec<VoltageInput> = if inputs.is_empty() {
        vec![s.input]
    } else {
        inputs.to_vec()
    };
    let tol = Tolerance::new(s.beam.tolerance)?;
    let zs: Vec<f64> = (0..=Z_INTERVALS)
        .map(|i| s.params.l * i as f64 / Z_INTERVALS as f64)
        .collect();
    let m_label = coupling_label(s.coupling);
    let mut rows = Vec::new();
    let mut lines = TipLines::default();
    for input in &inputs {
        let name = input.kind_name().to_string();
        rows.extend(input_rows(ctx, beam, &tol, &zs, times, input)?);
        // Every row of this input's kind so far (inputs of one kind share a name).
        let r: Vec<&TrajRow> = rows.iter().filter(|r| r.input == name).collect();
        lines.add_input(&name, &r, &m_label);
        emit_checks(ctx, &name, &r, &m_label);
    }
    plot(ctx, beam, lines, &m_label)?;
    ctx.series("beam", "tip_trajectories", &rows)
}

/// The three tips of `input` at every time (each moment recorded for the
/// mechanical gate).
fn input_rows(
    ctx: &Ctx,
    beam: &Beam,
    tol: &Tolerance,
    zs: &[f64],
    times: &[f64],
    input: &VoltageInput,
) -> Result<Vec<TrajRow>> {
    let s = ctx.scene;
    let p = &s.params;
    let name = input.kind_name().to_string();
    let model = Model::new(p, *input, s.model)?;
    let printed = PrintedMoment::new(p, model.derived(), s.model.eq53);
    let mut rows = Vec::with_capacity(times.len());
    for &t in times {
        let v = input.at(t);
        let m51 = model_moments(&model, s.coupling, zs, t);
        if let Ok(m) = &m51 {
            ctx.record_tip_table(&format!("model_{}", s.coupling.name()), m, beam, Some(p.h));
        }
        let tip51 = m51
            .and_then(|m| Tabulated::new(zs.to_vec(), m, Interpolation::CubicNatural))
            .and_then(|m| solve_arc_length(beam, &m, s.beam.coordinate, tol))
            .map(|sh| sh.tip_x)
            .ok();
        let eq52 = zs
            .iter()
            .map(|&z| printed.eq52(z, v))
            .collect::<ipmc3d::Result<Vec<f64>>>();
        if let Ok(m) = &eq52 {
            ctx.record_tip_table("eq52_printed", m, beam, Some(p.h));
        }
        let eq52_table =
            eq52.and_then(|m| Tabulated::new(zs.to_vec(), m, Interpolation::CubicNatural));
        let tip52 = eq52_table
            .as_ref()
            .ok()
            .and_then(|m| solve_arc_length(beam, m, s.beam.coordinate, tol).ok())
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
    Ok(rows)
}

/// The lines of the three panels (one per moment, one line per input) and
/// the notes on undefined samples.
#[derive(Default)]
struct TipLines {
    eq51: Vec<LineSeries>,
    eq52: Vec<LineSeries>,
    eq71: Vec<LineSeries>,
    notes: Vec<String>,
    /// Inputs undefined at every sample, grouped by the same reason.
    undefined_all: Vec<(Vec<String>, String)>,
}

impl TipLines {
    /// One line per moment for input `name` (rows `r`), or a note where it
    /// is undefined.
    fn add_input(&mut self, name: &str, r: &[&TrajRow], m_label: &str) {
        let tt: Vec<f64> = r.iter().map(|r| r.t).collect();
        let pick = |f: fn(&TrajRow) -> Option<f64>| {
            r.iter()
                .map(|x| f(x).unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        };
        for (panel, f, what) in [
            (
                &mut self.eq51,
                (|x: &TrajRow| x.tip_eq51) as fn(&TrajRow) -> Option<f64>,
                m_label,
            ),
            (
                &mut self.eq52,
                |x: &TrajRow| x.tip_eq52,
                "M of Eq 52 (printed)",
            ),
            (&mut self.eq71, |x: &TrajRow| x.tip_eq71, "Eqs 64–72"),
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
                match self.undefined_all.iter_mut().find(|(_, t)| *t == text) {
                    Some((names, _)) => names.push(name.to_string()),
                    None => self.undefined_all.push((vec![name.to_string()], text)),
                }
                continue;
            }
            if undefined > 0 {
                self.notes.push(format!(
                    "{name}, {what}: undefined at {undefined} of {} samples (gaps in the line)",
                    y.len()
                ));
            }
            let mut ls = LineSeries::new(name.to_string(), tt.clone(), y);
            ls.markers = tt.len() <= 60;
            panel.push(ls);
        }
    }
}

/// The closed form's refusals and the peak tip of input `name`.
fn emit_checks(ctx: &mut Ctx, name: &str, r: &[&TrajRow], m_label: &str) {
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

/// One panel per moment (their tips differ by orders of magnitude); the
/// closed form's only if any input has a line there.
fn plot(ctx: &mut Ctx, beam: &Beam, lines: TipLines, m_label: &str) -> Result<()> {
    let s = ctx.scene;
    let mut notes = lines.notes;
    notes.extend(
        lines
            .undefined_all
            .into_iter()
            .map(|(names, text)| format!("{}: {text}", names.join(", "))),
    );
    let mut ps = vec![
        Panel {
            title: format!("shooting (Eq 63), {m_label}"),
            y_label: "tip deflection x(L) [m]".into(),
            series: lines.eq51,
        },
        Panel {
            title: "shooting (Eq 63), M of Eq 52 as printed".into(),
            y_label: "tip deflection x(L) [m]".into(),
            series: lines.eq52,
        },
    ];
    if !lines.eq71.is_empty() {
        ps.push(Panel {
            title: "the paper's closed form, Eqs 64–72".into(),
            y_label: "tip deflection [m]".into(),
            series: lines.eq71,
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
    panels(&path, &spec)
}
