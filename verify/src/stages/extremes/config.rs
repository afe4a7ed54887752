//! The `extremes` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::model::potential::ModelOptions;
use ipmc3d::signal::VoltageInput;

/// One extreme case: parameter and input overrides on top of the scene's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExtremeCase {
    /// Case name.
    pub name: String,
    /// Overrides of `params` (JSON merge patch).
    #[serde(default)]
    pub params: serde_json::Value,
    /// Replacement input, if any.
    pub input: Option<VoltageInput>,
    /// Replacement readings, if any.
    pub model: Option<ModelOptions>,
    /// Uniform moment \[N·m\] for the beam (large values curl the strip).
    pub moment: Option<f64>,
}

/// The `extremes` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ExtremesConfig {
    /// The cases.
    pub cases: Vec<ExtremeCase>,
}
