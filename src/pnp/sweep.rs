//! The linearisation sweep: nonlinear vs linear steady state over V.

use serde::Serialize;

use super::coupling::tip_small_deflection;
use super::driver::{Field, Pnp1d};
use super::equilibrium::equilibrium;
use super::linear::{linear_c_plus_extremes, linear_charge, linear_dipole};
use crate::error::{Error, Result};
use crate::mesh::{Axis, Side, Spacing, Stretch};
use crate::params::Params;

/// One row of the report's `linearisation` table (keys as DESIGN.md fixes them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearisationRow {
    /// Voltage \[V\].
    #[serde(rename = "V")]
    pub v: f64,
    /// Nonlinear steady charge per area on the electrode x = +h \[C/m²\].
    pub q_nonlinear: f64,
    /// Linear steady charge \[C/m²\].
    pub q_linear: f64,
    /// Nonlinear min C⁺ \[mol/m³\].
    pub c_plus_min: f64,
    /// Nonlinear max C⁺ \[mol/m³\].
    pub c_plus_max: f64,
    /// Charge-eigenstress moment α0 W ∫xρ dx, nonlinear \[N·m\].
    pub moment_nonlinear: f64,
    /// The same, linear \[N·m\].
    pub moment_linear: f64,
    /// Small-deflection tip, nonlinear \[m\].
    pub tip_nonlinear_m: f64,
    /// Small-deflection tip, linear \[m\].
    pub tip_linear_m: f64,
}

/// A sweep point: the row plus what else the comparison needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The report row.
    pub row: LinearisationRow,
    /// Linear min C⁺ \[mol/m³\] (negative for V > 2RT/F).
    pub c_plus_min_linear: f64,
    /// Linear max C⁺ \[mol/m³\].
    pub c_plus_max_linear: f64,
    /// The paper's Eq (39) moment, nonlinear \[N·m\] (0 for the linear solution).
    pub moment_eq39_nonlinear: f64,
    /// Layer thickness at x = +h \[m\] (charge centroid).
    pub layer_upper_m: f64,
    /// Layer thickness at x = −h \[m\].
    pub layer_lower_m: f64,
    /// The independent equilibrium charge \[C/m²\] ([`super::equilibrium()`]).
    pub q_equilibrium: f64,
}

/// 1 mV … 3 V: six points per decade plus 0.01, 0.025, 0.05, 0.1, 0.25, 0.5,
/// 1, 2, 2.3, 3 V, ascending.
pub fn sweep_voltages() -> Vec<f64> {
    let mut v: Vec<f64> = (0..=21)
        .map(|k| 1e-3 * 10f64.powf(k as f64 / 6.0))
        .filter(|&v| v < 3.0)
        .collect();
    v.extend([0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 2.3, 3.0]);
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a / *b - 1.0).abs() < 1e-9);
    v
}

/// The graded axis of the sweep: tanh toward both electrodes, first cell
/// 0.05 nm (the 3 V accumulation layer is ≈ 2 nm thick).
pub fn sweep_axis(p: &Params, cells: usize) -> Result<Axis> {
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(0.05e-9),
    };
    Axis::new("pnp.x", -p.h, p.h, cells, sp)
}

/// Steady nonlinear and linear states at each voltage (ascending, > 0) by
/// [`Pnp1d::steady`] with continuation; `alpha_0` \[Pa·m³/C\] is the caller's
/// charge-eigenstress coefficient.
pub fn linearisation_sweep(
    p: &Params,
    axis: &Axis,
    volts: &[f64],
    alpha_0: f64,
) -> Result<Vec<SweepPoint>> {
    linearisation_sweep_cancellable(p, axis, volts, alpha_0, &|| false)
}

/// [`linearisation_sweep`] with a cancellation hook, called before each
/// voltage: when it returns `true` the sweep stops with
/// [`Error::Interrupted`] (no partial rows).
pub fn linearisation_sweep_cancellable(
    p: &Params,
    axis: &Axis,
    volts: &[f64],
    alpha_0: f64,
    cancel: &dyn Fn() -> bool,
) -> Result<Vec<SweepPoint>> {
    if !alpha_0.is_finite() {
        return Err(Error::invalid("alpha_0", alpha_0, "finite"));
    }
    let pnp = Pnp1d::new(p, axis)?;
    let s = *pnp.scales();
    let mut prev: Option<Field> = None;
    let mut out = Vec::with_capacity(volts.len());
    for (i, &v) in volts.iter().enumerate() {
        if cancel() {
            return Err(Error::Interrupted {
                during: format!("the linearisation sweep (V = {v:e} V)"),
                step: i,
            });
        }
        let f = pnp.steady(v, prev.as_ref())?;
        let smp = pnp.sample(&f);
        let m_nl = pnp.moment_eigenstress(&f, alpha_0)?;
        let m_lin = alpha_0 * s.w * linear_dipole(&s, v);
        let (lmin, lmax) = linear_c_plus_extremes(&s, v);
        let (lu, ll) = pnp.layer_thickness(&f);
        out.push(SweepPoint {
            row: LinearisationRow {
                v,
                q_nonlinear: smp.q_upper,
                q_linear: linear_charge(&s, v),
                c_plus_min: smp.c_plus_min,
                c_plus_max: smp.c_plus_max,
                moment_nonlinear: m_nl,
                moment_linear: m_lin,
                tip_nonlinear_m: tip_small_deflection(p, m_nl)?,
                tip_linear_m: tip_small_deflection(p, m_lin)?,
            },
            c_plus_min_linear: lmin,
            c_plus_max_linear: lmax,
            moment_eq39_nonlinear: pnp.moment_eq39(&f, p)?,
            layer_upper_m: lu,
            layer_lower_m: ll,
            q_equilibrium: equilibrium(&s, v)?.q,
        });
        prev = Some(f);
    }
    Ok(out)
}
