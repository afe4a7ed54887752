//! The electrode charge in time: the voltage step and the scene's sine,
//! nonlinear PNP against the exact 1D linear solution, and their plot.

use serde::Serialize;

use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::{Ctx, Scene};
use ipmc3d::exact::{ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity};
use ipmc3d::pnp::{Pnp1d, StepOptions};
use ipmc3d::signal::VoltageInput;

/// Talbot nodes of the linear time responses.
const TALBOT_NODES: usize = 24;

/// Samples of the scene's sine over its periods.
const SINE_SAMPLES: usize = 60;

/// A time series of the electrode charge \[C/m²\].
#[derive(Serialize)]
pub(super) struct TimeSeries {
    input: VoltageInput,
    t_s: Vec<f64>,
    voltage: Vec<f64>,
    q_nonlinear: Vec<f64>,
    q_linear: Vec<f64>,
    linear_source: &'static str,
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

/// The step run (log-spaced times over six decades up to `t_end`) and, when
/// the scene's input is a sine and `sine_periods` > 0, the sine run.
pub(super) fn compute(scene: &Scene, pnp: &Pnp1d) -> Result<Vec<TimeSeries>> {
    let st = &scene.linearisation.step;
    let exact = ExactSolution::new(
        &scene.params,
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
    let mut all = vec![step];
    if let (VoltageInput::Sine { frequency, .. }, true) = (scene.input, st.sine_periods > 0.0) {
        let m = SINE_SAMPLES;
        let t_end = st.sine_periods / frequency;
        let ts: Vec<f64> = (1..=m).map(|i| t_end * i as f64 / m as f64).collect();
        all.push(time_series(pnp, &exact, scene.input, &ts)?);
    }
    Ok(all)
}

/// The step run's charges with markers, the sine run's as lines.
pub(super) fn plot(ctx: &mut Ctx, runs: &[TimeSeries]) -> Result<()> {
    let st = &ctx.scene.linearisation.step;
    let mut series = Vec::new();
    if let Some(step) = runs.first() {
        series.push(LineSeries::new(
            format!("nonlinear PNP, {} V step", st.volts),
            step.t_s.clone(),
            step.q_nonlinear.clone(),
        ));
        let mut linear = LineSeries::new(
            "linear (exact 1D), step",
            step.t_s.clone(),
            step.q_linear.clone(),
        );
        linear.dashed = true;
        series.push(linear);
    }
    if let Some(sine) = runs.get(1) {
        for (name, y, dashed) in [
            (
                "nonlinear PNP, scene's sine",
                sine.q_nonlinear.clone(),
                false,
            ),
            ("linear (exact 1D), sine", sine.q_linear.clone(), true),
        ] {
            let mut s = LineSeries::new(name, sine.t_s.clone(), y);
            s.markers = false;
            s.dashed = dashed;
            series.push(s);
        }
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
    lines(&path, &spec)
}
