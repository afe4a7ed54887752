//! The `series` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The `series` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct SeriesConfig {
    /// Harmonics per axis to evaluate (truncation levels).
    pub harmonics: Vec<usize>,
    /// The converged reference truncation.
    pub reference_harmonics: usize,
    /// Evaluation grid points per axis.
    pub grid: [usize; 3],
}

impl Default for SeriesConfig {
    fn default() -> Self {
        SeriesConfig {
            harmonics: vec![1, 2, 4, 8, 16, 32],
            reference_harmonics: 64,
            grid: [48, 24, 24],
        }
    }
}
