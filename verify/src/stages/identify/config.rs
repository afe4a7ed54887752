//! The `identify` section of a scene file.

use std::collections::BTreeMap;

use ipmc3d::identify::{DataKind, Dataset};
use ipmc3d::mesh::{Side, Spacing, Stretch};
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

/// The forward model of the `current` and `tip` data (impedance rows always
/// use the exact engine).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum IdentifyForward {
    /// The exact engine: Talbot-inverted step and ramp responses.
    #[default]
    Exact,
    /// The 3D FD physical family on the grid of `identify.fd` (one
    /// unit-step run per evaluation, superposed over the data's V(t)).
    Fd,
}

impl IdentifyForward {
    /// The JSON spelling.
    pub fn name(self) -> &'static str {
        match self {
            IdentifyForward::Exact => "exact",
            IdentifyForward::Fd => "fd",
        }
    }
}

/// The x spacing of the FD forward by default: tanh toward both electrodes
/// with the fixed stretch δ = 5 (on Table 1, 64 cells put the first node
/// 0.5 nm from the electrode, inside the 17 nm Debye layer).
pub fn default_fd_x_spacing() -> Spacing {
    Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::Factor(5.0),
    }
}

/// The grid and step of `forward: "fd"` (TR-BDF2; y and z uniform).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IdentifyFd {
    /// Cells \[nx, ny, nz\], each in \[3, 512\], at most 2e5 nodes.
    pub cells: [usize; 3],
    /// Node distribution along x (default: tanh toward both, stretch factor 5).
    #[serde(default = "default_fd_x_spacing")]
    pub x_spacing: Spacing,
    /// TR-BDF2 step \[s\]: every lag t_i − t_0 of the trace data a multiple
    /// of it; at most 20 000 steps.
    pub dt: f64,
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
    /// Electrode of the forward model (default uniform).
    #[serde(default)]
    pub electrode: IdentifyElectrode,
    /// Forward model of the `current` and `tip` data: `exact` (default) or
    /// `fd` (the 3D FD on the grid of `fd`).
    #[serde(default)]
    pub forward: IdentifyForward,
    /// The FD grid and step; required with `forward: "fd"`, refused otherwise.
    #[serde(default)]
    pub fd: Option<IdentifyFd>,
    /// Known true values (synthetic data only): check
    /// `identify_truth_sigma_max` = max |p̂ − p|/σ.
    #[serde(default)]
    pub truth: BTreeMap<String, f64>,
    /// The data, read and checked at load (not a key).
    #[serde(skip)]
    #[schemars(skip)]
    pub loaded: Vec<Dataset>,
}
