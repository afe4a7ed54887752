//! The steady sweep over the electrode voltage: nonlinear and linear states
//! at each voltage, the moment columns of the scene's coupling, and the
//! ratio plot.

use serde::Serialize;

use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::{Ctx, Scene};
use ipmc3d::pnp::{linearisation_sweep_cancellable, sweep_axis, LinearisationRow, Pnp1d};

/// The extra per-voltage columns (series `linearisation_extra`).
#[derive(Serialize)]
pub(super) struct Extra {
    #[serde(rename = "V")]
    pub v: f64,
    v_over_rt_f: f64,
    pub c_plus_min_linear: f64,
    c_plus_max_linear: f64,
    pub q_equilibrium: f64,
    pub q_linear_same_grid: f64,
    layer_upper_m: f64,
    layer_lower_m: f64,
    pub moment_eq39_nonlinear: f64,
    moment_coupling: &'static str,
}

/// The steady sweep: one report row and one extra row per voltage.
pub(super) struct Sweep {
    /// The 1D PNP on the sweep's axis (the time runs reuse it).
    pub pnp: Pnp1d,
    /// The thermal voltage RT/F \[V\].
    pub vt: f64,
    /// The report's `linearisation` rows.
    pub rows: Vec<LinearisationRow>,
    /// The extra columns, one per row.
    pub extra: Vec<Extra>,
}

/// Steady nonlinear and linear states at each of the scene's voltages.
pub(super) fn compute(scene: &Scene) -> Result<Sweep> {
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
    Ok(Sweep {
        pnp,
        vt,
        rows,
        extra,
    })
}

/// The voltage \[V\] above which the linear min C⁺ is negative, with the
/// index of the first negative sweep point; `None` if it stays positive.
/// The linear min C⁺ is linear in V: the zero crossing is interpolated
/// between the sweep points (the first point itself if it is negative).
pub(super) fn linear_c_plus_zero(extra: &[Extra]) -> Option<(usize, f64)> {
    let k = extra.iter().position(|x| x.c_plus_min_linear < 0.0)?;
    if k == 0 {
        return Some((0, extra[0].v));
    }
    let (a, b) = (&extra[k - 1], &extra[k]);
    let v = a.v + (b.v - a.v) * a.c_plus_min_linear / (a.c_plus_min_linear - b.c_plus_min_linear);
    Some((k, v))
}

/// The steady ratios nonlinear / linear against V/(RT/F).
pub(super) fn ratio_plot(ctx: &mut Ctx, rows: &[LinearisationRow], vt: f64) -> Result<()> {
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
