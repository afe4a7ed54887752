//! The keys of a scene file that belong to no one stage: check limits, probe
//! points, the declared regime, and the `model` section's preset reader.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::model::coefficients::CoefficientReading;
use ipmc3d::model::corrected::ModelPreset;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::model::printed_moment::Eq53Reading;
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::reading::{StressReading, ZFactorReading};

/// The `model` section as written: a preset and per-reading overrides.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    preset: Option<ModelPreset>,
    z_factor: Option<ZFactorReading>,
    coefficients: Option<CoefficientReading>,
    psi: Option<PsiReading>,
    stress: Option<StressReading>,
    eq53: Option<Eq53Reading>,
}

/// `model`: the readings of `preset` (default `printed`, every formula as
/// printed; `corrected`: [`ModelOptions::corrected`]), each key given beside
/// it overriding that one reading. An unknown preset is refused at
/// `model.preset` with the allowed values.
pub fn model_section<'de, D: serde::Deserializer<'de>>(d: D) -> Result<ModelOptions, D::Error> {
    let m = ModelSection::deserialize(d)?;
    let base = m.preset.unwrap_or_default().options();
    Ok(ModelOptions {
        z_factor: m.z_factor.unwrap_or(base.z_factor),
        coefficients: m.coefficients.unwrap_or(base.coefficients),
        psi: m.psi.unwrap_or(base.psi),
        stress: m.stress.unwrap_or(base.stress),
        eq53: m.eq53.unwrap_or(base.eq53),
    })
}

/// A tolerance on a named check: `{"max": 1e-8}` or `{"min": 1.9}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// The value must be ≤ max.
    pub max: Option<f64>,
    /// The value must be ≥ min.
    pub min: Option<f64>,
}

/// A named probe point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Name (a report key).
    pub name: String,
    /// x \[m\] in \[−h, h\].
    pub x: f64,
    /// y \[m\] in \[0, W\].
    pub y: f64,
    /// z \[m\] in \[0, L\].
    pub z: f64,
    /// t \[s\] ≥ 0.
    pub t: f64,
}

/// `validity`: a scene that runs the linear theory outside its validity on
/// purpose declares it, so that the negative concentration is the expected
/// outcome of `linear_validity` (and a scene that does not declare it fails);
/// likewise a scene whose tips bend the strip beyond the small-strain
/// elastica (surface strain h·κ > 2 %) declares it for `mechanical_validity`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ValidityExpectation {
    /// The scene's linear fields are expected to have a negative C⁺.
    #[serde(default)]
    pub expect_invalid: bool,
    /// Why (required when `expect_invalid`; printed in the check's note).
    #[serde(default)]
    pub reason: String,
    /// Some tip of the scene is expected beyond the small-strain elastica
    /// (surface strain h·κ > 2 %).
    #[serde(default)]
    pub expect_mechanically_invalid: bool,
    /// Why (required when `expect_mechanically_invalid`; printed in the
    /// check's note).
    #[serde(default)]
    pub mechanical_reason: String,
}

/// The paper's operating voltage \[V\] (Figs 4–6).
pub const PAPER_VOLTS: f64 = 2.3;
