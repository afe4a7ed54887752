//! The `identify` section of a scene file.

use std::collections::BTreeMap;

use ipmc3d::identify::{DataKind, Dataset};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One data file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DataSpec {
    /// `impedance` (`f_hz,z_abs_ohm,z_phase_deg`), `current`
    /// (`t_s,v_volt,i_amp`) or `tip` (`t_s,v_volt,tip_m`).
    pub kind: DataKind,
    /// CSV file, relative to the scene file.
    pub file: String,
}

/// The noise of the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Relative 1σ: of |Z| (as ln|Z|) and of arg Z in radians for impedance
    /// rows; of the full scale max|y| for traces. (0, 1].
    pub relative: f64,
}

/// The electrode of the forward model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum IdentifyElectrode {
    /// E = 1.
    #[default]
    Uniform,
    /// E = 1 + (a_l − 1) z/L.
    Linear {
        /// a_L ∈ (0, 1].
        a_l: f64,
    },
    /// Finite sheet resistance, driven at z = 0 (distributed RC line).
    SheetResistance {
        /// Sheet resistance per electrode \[Ω/□\], (0, 1e6].
        ohm_per_square: f64,
    },
}

/// The `identify` stage: fit `free` parameters to measured data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields)]
pub struct IdentifyConfig {
    /// The data files.
    pub data: Vec<DataSpec>,
    /// `params` keys to fit (d, kappa_e, C_minus, T, h, W, L, Y); every
    /// other parameter takes the scene's value.
    pub free: Vec<String>,
    /// Start values of freed keys (default: the scene's values).
    #[serde(default)]
    pub start: BTreeMap<String, f64>,
    /// The data's noise; absent: the weights come from the residuals
    /// (χ²/dof scales the covariance) and the report says so.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// Electrode of the exact engine (default uniform).
    #[serde(default)]
    pub electrode: IdentifyElectrode,
    /// Known true values (synthetic data only): check
    /// `identify_truth_sigma_max` = max |p̂ − p|/σ.
    #[serde(default)]
    pub truth: BTreeMap<String, f64>,
    /// The data, read and checked at load (not a key).
    #[serde(skip)]
    #[schemars(skip)]
    pub loaded: Vec<Dataset>,
}
