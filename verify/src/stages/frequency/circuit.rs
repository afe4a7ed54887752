//! The strip's equivalent circuit from the exact solution: the
//! low-frequency R + 1/(iωC), the charging corner and the slowest pole.

use std::f64::consts::PI;

use serde::Serialize;

use super::config::FrequencyElectrode;
use super::sweep::Sweep;
use crate::error::Result;
use crate::stages::Scene;

/// The equivalent circuit (series `frequency_circuit`).
#[derive(Serialize)]
pub(super) struct Circuit {
    pub r_bulk_ohm: f64,
    r0_ohm: f64,
    /// R0 plus the sheet line's share.
    pub r_series_ohm: f64,
    pub c_farad: f64,
    pub corner_hz: f64,
    pub tau_pole_s: f64,
    pub tau_rc_s: f64,
    coupling: &'static str,
    notes: Vec<String>,
    /// The sheet line's share of the series resistance \[Ω\] (0 otherwise).
    #[serde(skip)]
    pub r_line_ohm: f64,
    /// Bisections of the slowest-pole search.
    #[serde(skip)]
    pub pole_iterations: usize,
}

/// The circuit of the sweep's exact solution, with the sweep's notes.
pub(super) fn compute(scene: &Scene, sweep: &Sweep) -> Result<Circuit> {
    let cfg = &scene.frequency;
    let p = &scene.params;
    let lf = sweep.exact.low_frequency();
    // The sheet line adds a third of its series resistance 2R_sL/W at low f.
    let r_line = match cfg.electrode {
        FrequencyElectrode::SheetResistance => 2.0 * cfg.sheet_ohm_per_square * p.l / p.w / 3.0,
        _ => 0.0,
    };
    let corner = 1.0 / (2.0 * PI * lf.r_bulk * lf.c);
    let tau = sweep.exact.charging_time(0.0)?;
    Ok(Circuit {
        r_bulk_ohm: lf.r_bulk,
        r0_ohm: lf.r0,
        r_series_ohm: lf.r0 + r_line,
        c_farad: lf.c,
        corner_hz: corner,
        tau_pole_s: tau.tau,
        tau_rc_s: lf.tau_rc,
        coupling: sweep.coupling.name(),
        notes: sweep.notes.clone(),
        r_line_ohm: r_line,
        pole_iterations: tau.iterations,
    })
}
