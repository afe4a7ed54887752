//! The `linearisation` stage: the nonlinear PNP ground truth
//! ([`ipmc3d::pnp`]) against the linearised transport of \[paper Eq (12)\]
//! over the electrode voltage, steady and in time.
//!
//! - **Sweep.** Steady nonlinear and linear states at each voltage
//!   ([`ipmc3d::pnp::linearisation_sweep`]); the rows go to the report's top-level
//!   `linearisation` key, the extra columns to the series
//!   `linearisation_extra`.
//! - **Moment columns.** With `alpha0` given: the charge-eigenstress
//!   coupling σ = α0·ρ, M = α0 W ∫xρ dx, on both sides. Without it: the
//!   paper's coupling σ = σ0∇_A C⁺ \[paper Eq (39), (51)\] via
//!   [`Pnp1d::moment_eq39`], which vanishes identically for the linear
//!   solution (C⁺ − C⁻ odd in x), so `moment_linear` and `tip_linear_m` are
//!   exactly 0 there and the moment ratio is not plotted.
//! - **Step.** The voltage step in time: the nonlinear electrode charge from
//!   [`Pnp1d::run`], the linear one from the exact 1D blocking-electrode
//!   solution ([`ExactSolution`], uniform electrodes, one mode, Talbot
//!   inversion with 24 nodes); and the scene's input (the paper's 2.3 V,
//!   0.16 Hz sine by default) over `sine_periods` periods.

pub mod config;
mod validate;

use serde::Serialize;

use std::path::Path;

use super::cost::SECONDS_PER_SMALL_UNIT;
use super::{Ctx, Memory, Scene, Stage, Work, PAPER_VOLTS};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use ipmc3d::exact::{ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity};
use ipmc3d::pnp::{
    linearisation_sweep_cancellable, sweep_axis, LinearisationRow, Pnp1d, StepOptions,
};
use ipmc3d::signal::VoltageInput;
use validate::index_of;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "linearisation_q_ratio_at_2_3v",
    "linearisation_small_v_rate",
    "linearisation_c_plus_min_positive",
    "linearisation_equilibrium_rel",
    "linearisation_linear_c_plus_negative_above_v",
];

/// The `linearisation` stage.
pub struct LinearisationStage;

impl Stage for LinearisationStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// ~60 vectors of the nodes (fields kept at every output, the
    /// block-tridiagonal Newton system).
    fn memory(&self, s: &Scene) -> Memory {
        let c = &s.linearisation;
        let outputs = c.step.outputs as f64 + 60.0 * c.step.sine_periods;
        let mut m = Memory::default();
        m.consider(
            8.0 * (c.cells as f64 + 1.0) * (60.0 + 2.0 * outputs),
            "linearisation.cells",
        );
        m.with_plots(true)
    }

    /// ~30 Newton iterations per steady solve, ~2000 cell-steps per output
    /// of a run.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.linearisation;
        let n = c.cells as f64 + 1.0;
        let runs = c.step.outputs as f64 + 60.0 * c.step.sine_periods;
        let units = n * (30.0 * c.voltages.len() as f64 + 2000.0 + 20.0 * runs);
        Work {
            units,
            unit: "1D cell-steps",
            seconds: units * SECONDS_PER_SMALL_UNIT,
        }
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec![
            "linearisation_ratio.png".into(),
            "linearisation_step.png".into(),
        ]
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// The extra per-voltage columns (series `linearisation_extra`).
#[derive(Serialize)]
struct Extra {
    #[serde(rename = "V")]
    v: f64,
    v_over_rt_f: f64,
    c_plus_min_linear: f64,
    c_plus_max_linear: f64,
    q_equilibrium: f64,
    q_linear_same_grid: f64,
    layer_upper_m: f64,
    layer_lower_m: f64,
    moment_eq39_nonlinear: f64,
    moment_coupling: &'static str,
}

/// A time series of the electrode charge \[C/m²\].
#[derive(Serialize)]
struct TimeSeries {
    input: VoltageInput,
    t_s: Vec<f64>,
    voltage: Vec<f64>,
    q_nonlinear: Vec<f64>,
    q_linear: Vec<f64>,
    linear_source: &'static str,
}

/// Observed rate log(e₂/e₁)/log(v₂/v₁), least squares over the points.
fn log_slope(v: &[f64], e: &[f64]) -> f64 {
    let n = v.len() as f64;
    let (x, y): (Vec<f64>, Vec<f64>) = v.iter().zip(e).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Talbot nodes of the linear time responses.
const TALBOT_NODES: usize = 24;

/// Runs the stage.
fn run(ctx: &mut Ctx) -> Result<()> {
    let scene = ctx.scene;
    let cfg = &scene.linearisation;
    let p = &scene.params;
    let axis = sweep_axis(p, cfg.cells)?;
    let pnp = Pnp1d::new(p, &axis)?;
    let vt = pnp.scales().thermal_voltage;
    let mut points = linearisation_sweep_cancellable(
        p,
        &axis,
        &cfg.voltages,
        cfg.alpha0.unwrap_or(1.0),
        &crate::interrupt::requested,
    )?;
    let coupling = if cfg.alpha0.is_some() {
        "charge eigenstress sigma = alpha0 rho (alpha0 from the scene)"
    } else {
        "paper Eq (39) sigma = sigma0 grad_A C+ (zero for the linear solution)"
    };
    if cfg.alpha0.is_none() {
        for pt in &mut points {
            pt.row.moment_nonlinear = pt.moment_eq39_nonlinear;
            pt.row.moment_linear = 0.0;
            pt.row.tip_nonlinear_m = ipmc3d::pnp::tip_small_deflection(p, pt.row.moment_nonlinear)?;
            pt.row.tip_linear_m = 0.0;
        }
    }
    let rows: Vec<LinearisationRow> = points.iter().map(|pt| pt.row).collect();
    let mut extra = Vec::with_capacity(points.len());
    for pt in &points {
        let v = pt.row.v;
        extra.push(Extra {
            v,
            v_over_rt_f: v / vt,
            c_plus_min_linear: pt.c_plus_min_linear,
            c_plus_max_linear: pt.c_plus_max_linear,
            q_equilibrium: pt.q_equilibrium,
            q_linear_same_grid: pnp.sample(&pnp.steady_linear(v)).q_upper,
            layer_upper_m: pt.layer_upper_m,
            layer_lower_m: pt.layer_lower_m,
            moment_eq39_nonlinear: pt.moment_eq39_nonlinear,
            moment_coupling: coupling,
        });
    }

    // Checks.
    if let Some(i) = index_of(&cfg.voltages, PAPER_VOLTS) {
        let r = &rows[i];
        ctx.check(
            "linearisation_q_ratio_at_2_3v",
            r.q_nonlinear / r.q_linear,
            format!(
                "q_nonlinear/q_linear at 2.3 V = {:.1} RT/F: {:.4e} / {:.4e} C/m² ({} cells)",
                PAPER_VOLTS / vt,
                r.q_nonlinear,
                r.q_linear,
                cfg.cells
            ),
        );
    }
    let small: Vec<(f64, f64)> = rows
        .iter()
        .zip(&extra)
        .take(3)
        .map(|(r, x)| (r.v, (r.q_nonlinear / x.q_linear_same_grid - 1.0).abs()))
        .collect();
    let (sv, se): (Vec<f64>, Vec<f64>) = small.iter().copied().unzip();
    ctx.check(
        "linearisation_small_v_rate",
        log_slope(&sv, &se),
        format!(
            "slope of log|q_nl/q_lin − 1| vs log V over V = {sv:?} V (errors {se:.3?}; linear on the same grid, so the grid error cancels); q odd in V ⇒ 2"
        ),
    );
    let cmin = rows
        .iter()
        .map(|r| r.c_plus_min)
        .fold(f64::INFINITY, f64::min);
    ctx.check(
        "linearisation_c_plus_min_positive",
        cmin,
        format!(
            "min over the sweep of the nonlinear min C⁺ [mol/m³] (linear min C⁺ at the top voltage: {:.3e})",
            extra.last().map_or(0.0, |x| x.c_plus_min_linear)
        ),
    );
    let eq_rel = points
        .iter()
        .map(|pt| (pt.row.q_nonlinear - pt.q_equilibrium).abs() / pt.q_equilibrium)
        .fold(0.0, f64::max);
    ctx.check(
        "linearisation_equilibrium_rel",
        eq_rel,
        format!(
            "max over V of |q_nonlinear − q_equilibrium|/q_equilibrium (independent Boltzmann equilibrium; FV grid error, order 2, {} cells)",
            cfg.cells
        ),
    );
    // Linear min C⁺ is linear in V: interpolate the zero crossing.
    let neg = extra.iter().position(|x| x.c_plus_min_linear < 0.0);
    let crossing = match neg {
        Some(0) | None => extra.get(neg.unwrap_or(0)).map_or(f64::NAN, |x| x.v),
        Some(k) => {
            let (a, b) = (&extra[k - 1], &extra[k]);
            a.v + (b.v - a.v) * a.c_plus_min_linear / (a.c_plus_min_linear - b.c_plus_min_linear)
        }
    };
    if neg.is_some() {
        ctx.check(
            "linearisation_linear_c_plus_negative_above_v",
            crossing,
            format!(
                "V [V] above which the linear min C⁺ < 0 (interpolated between sweep points; linear in V); 2RT/F = {:.4e} V; first negative sweep point {:.4e} V",
                2.0 * vt,
                neg.map_or(0.0, |k| extra[k].v)
            ),
        );
    }

    ctx.report.set_linearisation(&rows)?;
    ctx.series("linearisation", "linearisation_extra", &extra)?;
    ratio_plot(ctx, &rows, vt)?;
    time_plot(ctx, &pnp)
}

fn ratio_plot(ctx: &mut Ctx, rows: &[LinearisationRow], vt: f64) -> Result<()> {
    let x: Vec<f64> = rows.iter().map(|r| r.v / vt).collect();
    let mut series = vec![LineSeries::new(
        "q_nonlinear / q_linear",
        x.clone(),
        rows.iter().map(|r| r.q_nonlinear / r.q_linear).collect(),
    )];
    if ctx.scene.linearisation.alpha0.is_some() {
        series.push(LineSeries::new(
            "moment_nonlinear / moment_linear (σ = α0ρ)",
            x,
            rows.iter()
                .map(|r| r.moment_nonlinear / r.moment_linear)
                .collect(),
        ));
    }
    let spec = LinesSpec {
        title: "Nonlinear PNP / linearised (Eq 12), steady state".into(),
        x_label: "V/(RT/F)".into(),
        y_label: "ratio nonlinear / linear [-]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Linear,
        series,
        ..Default::default()
    };
    let path = ctx.plot("linearisation_ratio.png");
    lines(&path, &spec)
}

fn time_series(
    pnp: &Pnp1d,
    exact: &ExactSolution,
    input: VoltageInput,
    times: &[f64],
) -> Result<TimeSeries> {
    let run = pnp.run(&input, times, &StepOptions::default())?;
    let q = Quantity::ElectrodeCharge { y: 0.0, z: 0.0 };
    let inv = Inversion::Talbot {
        nodes: TALBOT_NODES,
    };
    let q_linear = times
        .iter()
        .map(|&t| Ok(exact.response(&q, &input, t, inv)?))
        .collect::<Result<Vec<f64>>>()?;
    Ok(TimeSeries {
        input,
        t_s: times.to_vec(),
        voltage: run.samples.iter().map(|s| s.voltage).collect(),
        q_nonlinear: run.samples.iter().map(|s| s.q_upper).collect(),
        q_linear,
        linear_source:
            "exact 1D linear blocking-electrode solution (uniform electrodes, Talbot 24 nodes)",
    })
}

fn time_plot(ctx: &mut Ctx, pnp: &Pnp1d) -> Result<()> {
    let st = &ctx.scene.linearisation.step;
    let exact = ExactSolution::new(
        &ctx.scene.params,
        ElectrodeProfile::Uniform,
        ModeCounts { ny: 1, nz: 1 },
    )?;
    let n = st.outputs;
    let times: Vec<f64> = (0..n)
        .map(|i| st.t_end * 10f64.powf(-6.0 * (1.0 - i as f64 / (n - 1) as f64)))
        .collect();
    let step = time_series(
        pnp,
        &exact,
        VoltageInput::Step {
            value: st.volts,
            t0: 0.0,
        },
        &times,
    )?;
    let mut series = vec![
        LineSeries::new(
            format!("nonlinear PNP, {} V step", st.volts),
            step.t_s.clone(),
            step.q_nonlinear.clone(),
        ),
        LineSeries::new(
            "linear (exact 1D), step",
            step.t_s.clone(),
            step.q_linear.clone(),
        ),
    ];
    series[1].dashed = true;
    let mut all = vec![step];
    if let (VoltageInput::Sine { frequency, .. }, true) = (ctx.scene.input, st.sine_periods > 0.0) {
        let m = 60;
        let t_end = st.sine_periods / frequency;
        let ts: Vec<f64> = (1..=m).map(|i| t_end * i as f64 / m as f64).collect();
        let sine = time_series(pnp, &exact, ctx.scene.input, &ts)?;
        for (name, y, dashed) in [
            (
                "nonlinear PNP, scene's sine",
                sine.q_nonlinear.clone(),
                false,
            ),
            ("linear (exact 1D), sine", sine.q_linear.clone(), true),
        ] {
            let mut s = LineSeries::new(name, ts.clone(), y);
            s.markers = false;
            s.dashed = dashed;
            series.push(s);
        }
        all.push(sine);
    }
    let spec = LinesSpec {
        title: format!(
            "Electrode charge in time: {} V step (and the scene's sine)",
            st.volts
        ),
        x_label: "t [s]".into(),
        y_label: "q on x = +h [C/m²]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Linear,
        series,
        ..Default::default()
    };
    let path = ctx.plot("linearisation_step.png");
    lines(&path, &spec)?;
    ctx.series("linearisation", "linearisation_step", &all)
}
