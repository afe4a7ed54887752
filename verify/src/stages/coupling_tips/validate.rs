//! The `coupling_tips` section: range checks, only when the stage is listed
//! (which needs the charge-eigenstress α0: there is no default value for
//! it). The `coupling` option itself is checked with the scene's common keys.

use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::ranges::under;
use crate::stages::{Scene, StageId};
use ipmc3d::exact::Coupling;
use ipmc3d::params::Attenuation;
use ipmc3d::signal::VoltageInput;

/// Most samples per trajectory (t_end/dt).
pub const MAX_SAMPLES: f64 = 1e5;

/// Range checks of the `coupling_tips` stage (if listed).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| Err(scene_error(file, key, msg));
    if !s.stages.contains(&StageId::CouplingTips) {
        return Ok(());
    }
    if s.coupling == Coupling::PaperEq39 {
        return err(
            "coupling",
            "paper_eq39 is not allowed with the coupling_tips stage: it runs both couplings and needs the charge eigenstress's α0, give {\"kind\": \"charge_eigenstress\", \"alpha0\": …} (no default value exists)".into(),
        );
    }
    if !matches!(s.params.a_l, Attenuation::Constant(_)) {
        return err(
            "params.a_L",
            "a voltage-dependent a_L is not allowed with the coupling_tips stage: allowed a constant in (0, 1] (the exact engine's electrode profile is fixed)".into(),
        );
    }
    let c = &s.coupling_tips;
    let key = |k: &str| format!("coupling_tips.{k}");
    if !(c.t_end.is_finite() && c.t_end > 0.0 && c.t_end <= 100.0) {
        return err(
            &key("t_end"),
            format!("{} is out of range: allowed (0, 100] s", c.t_end),
        );
    }
    let n = c.t_end / c.dt;
    if !(c.dt.is_finite() && c.dt > 0.0 && n <= MAX_SAMPLES) {
        return err(
            &key("dt"),
            format!(
                "{} is out of range: allowed (0, t_end] s with t_end/dt <= {MAX_SAMPLES:e}",
                c.dt
            ),
        );
    }
    if (n - n.round()).abs() > 1e-9 * n.max(1.0) || n.round() < 1.0 {
        return err(
            &key("t_end"),
            format!(
                "{} is not a multiple of dt = {}: allowed k·dt, k >= 1",
                c.t_end, c.dt
            ),
        );
    }
    // The defaults too: the paper's PRBS (0.5 s bits) needs dt ≤ 0.025 s.
    for (i, input) in c.inputs_or_paper().iter().enumerate() {
        input
            .validate()
            .map_err(|e| under(file, &format!("coupling_tips.inputs[{i}]."), e))?;
        if let VoltageInput::Prbs { bit_time, .. } = *input {
            if c.dt > bit_time / 20.0 {
                return err(
                    &key("dt"),
                    format!("{} is out of range for the PRBS of inputs[{i}] (bit {bit_time} s; the paper's when `inputs` is empty): allowed <= bit/20 = {} s (20 samples per bit)", c.dt, bit_time / 20.0),
                );
            }
        }
    }
    let [nx, ny, nz] = c.fd_cells;
    for (k, v, lo, hi) in [
        ("fd_cells[0]", nx, 8, 4096),
        ("fd_cells[1]", ny, 3, 256),
        ("fd_cells[2]", nz, 3, 1024),
        ("exact_modes_z", c.exact_modes_z, 1, 4096),
        ("talbot_nodes", c.talbot_nodes, 8, 64),
        ("chirp_exact_stride", c.chirp_exact_stride, 1, 100),
        ("pnp_cells", c.pnp_cells, 50, 20_000),
    ] {
        if !(lo..=hi).contains(&v) {
            return err(
                &key(k),
                format!("{v} is out of range: allowed {lo} ..= {hi}"),
            );
        }
    }
    if let Some(n3) = &c.pnp_3d {
        n3.check("coupling_tips.pnp_3d")
            .or_else(|(k, m)| err(&k, m))?;
    }
    let uniform = 2.0 * s.params.h / nx as f64;
    if !(c.fd_first_cell_m.is_finite() && c.fd_first_cell_m > 0.0 && c.fd_first_cell_m < uniform) {
        return err(
            &key("fd_first_cell_m"),
            format!(
                "{:e} is out of range: allowed (0, {uniform:e}) m (below the uniform cell 2h/nx)",
                c.fd_first_cell_m
            ),
        );
    }
    Ok(())
}
