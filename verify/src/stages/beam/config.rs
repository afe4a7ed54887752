//! The `beam` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::beam::closed_form::MReading;
use ipmc3d::beam::MomentCoordinate;
use ipmc3d::params::InertiaReading;
use ipmc3d::signal::VoltageInput;

/// One beam case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BeamCase {
    /// Uniform moments M = κ·YI against the exact circular arc.
    UniformMoment {
        /// κL values.
        kappa_l: Vec<f64>,
    },
    /// Tip point loads against the elliptic-integral elastica.
    TipLoad {
        /// Load parameters α = PL²/(YI).
        alpha: Vec<f64>,
    },
    /// Integrator error against requested tolerance (uniform moment κL = 2).
    ToleranceSweep {
        /// Relative tolerances.
        tolerances: Vec<f64>,
    },
    /// The model's moment (Eq 51) driving the elastica over time, beside the
    /// printed moment (Eq 52) and the paper's tip formula (Eqs 64–72).
    Trajectory {
        /// Sample times \[s\].
        times: Vec<f64>,
        /// Inputs to drive (empty = the scene's input).
        #[serde(default)]
        inputs: Vec<VoltageInput>,
        /// Sample step \[s\]: when given, t = 0, dt, 2dt, … up to the largest
        /// of `times` are sampled too (a PRBS needs ≥ 20 samples per bit to
        /// look like steps); (0, ∞), at most 1e5 samples.
        #[serde(default)]
        dt: Option<f64>,
    },
    /// The paper's closed form against Eq (63) at given times.
    ClosedForm {
        /// Times \[s\].
        times: Vec<f64>,
        /// Uniform moment \[N·m\] used as M in Eq (67).
        moment: f64,
    },
}

/// The `beam` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct BeamConfig {
    /// Moment of inertia reading (Eq 60).
    pub inertia: InertiaReading,
    /// Where M is read along the deformed strip.
    pub coordinate: MomentCoordinate,
    /// Reading of m in Eq (67).
    pub m_reading: MReading,
    /// Relative tolerance of the integrator.
    pub tolerance: f64,
    /// The cases to run.
    pub cases: Vec<BeamCase>,
}

impl Default for BeamConfig {
    fn default() -> Self {
        BeamConfig {
            inertia: InertiaReading::Standard,
            coordinate: MomentCoordinate::MaterialArcLength,
            m_reading: MReading::Integrated,
            tolerance: 1e-11,
            cases: Vec::new(),
        }
    }
}
