//! The `fd.gap_nonlinear` key: the gap decomposition's nonlinear rows.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::pnp3d::Nonlinear3d;
use crate::stages::Scene;
use ipmc3d::pnp::DoubleLayer;

/// The rows `nonlinear` (dilute) and `nonlinear_double_layer` (the
/// `double_layer` named here) of the gap decomposition: the 3D nonlinear PNP
/// with the `linear` row's electrode data, input and x spacing, beside the
/// linear FD on the same grid and steps (`stages/pnp3d.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GapNonlinear {
    /// Cells \[nx, ny, nz\]: nx 8 ..= 512, ny and nz 3 ..= 64 (x spaced as `fd.spacing.x`).
    pub cells: [usize; 3],
    /// Fixed TR-BDF2 step \[s\] in (0, 1\].
    pub dt: f64,
    /// End time \[s\], a multiple of `dt` (at most 400 steps): where the
    /// moments and tips are taken (put it at the tip's peak).
    pub t_end: f64,
    /// Charge-eigenstress α0 \[Pa·m³/C\] of the rows' tips (illustrative:
    /// every ratio is independent of it), finite and ≠ 0.
    pub alpha0: f64,
    /// The row `nonlinear_double_layer`'s options: `{"stern": {"delta": δ}}`
    /// and/or `{"steric": {"nu": ν}}` (a Faradaic leak is refused).
    pub double_layer: DoubleLayer,
}

impl GapNonlinear {
    /// The run's grid and steps as the shared 3D section.
    pub(super) fn run(&self) -> Nonlinear3d {
        Nonlinear3d {
            cells: self.cells,
            dt: self.dt,
            t_end: self.t_end,
        }
    }
}

/// Seconds per 3D PNP node-step (`stages/pnp3d.rs`).
pub(in crate::stages::fd) const SECONDS_PER_PNP3D_NODE_STEP: f64 =
    crate::stages::pnp3d::SECONDS_PER_NODE_STEP;

/// Node-steps of the two nonlinear rows (0 without `fd.gap_nonlinear`).
pub(in crate::stages::fd) fn pnp3d_node_steps(s: &Scene) -> f64 {
    s.fd.gap_nonlinear
        .as_ref()
        .map_or(0.0, |g| 2.0 * crate::stages::pnp3d::node_steps(&g.run()))
}

/// Range checks of `fd.gap_nonlinear` (with `fd.gap_decomposition` only).
pub(in crate::stages::fd) fn validate(file: &Path, s: &Scene) -> Result<()> {
    let Some(g) = &s.fd.gap_nonlinear else {
        return Ok(());
    };
    let err = |key: &str, msg: String| Err(scene_error(file, key, msg));
    if !s.fd.gap_decomposition {
        return err(
            "fd.gap_nonlinear",
            "given without fd.gap_decomposition: allowed only with fd.gap_decomposition = true"
                .into(),
        );
    }
    g.run()
        .check("fd.gap_nonlinear")
        .or_else(|(k, m)| err(&k, m))?;
    if !(g.alpha0.is_finite() && g.alpha0 != 0.0) {
        return err(
            "fd.gap_nonlinear.alpha0",
            format!(
                "{} is out of range: allowed finite and ≠ 0 Pa·m³/C",
                g.alpha0
            ),
        );
    }
    let dl = g.double_layer;
    if dl == DoubleLayer::default() {
        return err(
            "fd.gap_nonlinear.double_layer",
            "{} names no option: allowed {\"stern\": {\"delta\": δ}} and/or {\"steric\": {\"nu\": ν}} (the dilute row runs anyway)".into(),
        );
    }
    if dl.faradaic.is_some() {
        return err(
            "fd.gap_nonlinear.double_layer.faradaic",
            "is not solved by the 3D PNP: allowed stern and steric".into(),
        );
    }
    dl.validate()
        .or_else(|e| err("fd.gap_nonlinear.double_layer", e.to_string()))?;
    Ok(())
}
