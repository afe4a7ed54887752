//! The `stability` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The `stability` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct StabilityConfig {
    /// K·dt values (log-spaced from 1e-2 to 1e6 by default).
    pub k_dt: Vec<f64>,
    /// Cells of the 1D problem used for the measured amplification.
    pub cells: usize,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        StabilityConfig {
            k_dt: (0..=32)
                .map(|i| 10f64.powf(-2.0 + 0.25 * i as f64))
                .collect(),
            cells: 32,
        }
    }
}
