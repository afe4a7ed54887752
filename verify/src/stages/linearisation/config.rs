//! The `linearisation` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::stages::PAPER_VOLTS;

/// The voltage step in time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct LinearisationStep {
    /// Step height \[V\] in (0, 5\].
    pub volts: f64,
    /// End time \[s\] in (0, 100\] (the linear charging time h/(a d) is ≈ 0.15 s).
    pub t_end: f64,
    /// Output times, log-spaced from t_end·1e-6 to t_end: 2 ..= 1000.
    pub outputs: usize,
    /// Periods of the scene's input (if a sine) to run as well: \[0, 4\]; 0 = none.
    pub sine_periods: f64,
}

impl Default for LinearisationStep {
    fn default() -> Self {
        LinearisationStep {
            volts: PAPER_VOLTS,
            t_end: 1.0,
            outputs: 40,
            sine_periods: 1.0,
        }
    }
}

/// The `linearisation` section of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct LinearisationConfig {
    /// Cells of the graded axis ([`ipmc3d::pnp::sweep_axis`]): 50 ..= 20000.
    pub cells: usize,
    /// Voltages \[V\]: ascending, in (0, 5\], ≥ 3 entries, including 2.3 V.
    pub voltages: Vec<f64>,
    /// Charge-eigenstress coefficient α0 \[Pa·m³/C\]; absent = the paper's
    /// Eq (39) coupling (see the module docs).
    pub alpha0: Option<f64>,
    /// The step in time.
    pub step: LinearisationStep,
}

impl Default for LinearisationConfig {
    fn default() -> Self {
        LinearisationConfig {
            cells: 3200,
            voltages: ipmc3d::pnp::sweep_voltages(),
            alpha0: None,
            step: LinearisationStep::default(),
        }
    }
}
