//! The `frequency` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Electrode of the `frequency` stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyElectrode {
    /// E = 1: ideal electrodes (every source applies).
    #[default]
    Uniform,
    /// E = 1 + (a_l − 1) z/L (exact only).
    Linear,
    /// Finite sheet resistance, driven at z = 0 (exact only).
    SheetResistance,
}

/// A source of the frequency response.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum FrequencySource {
    /// `ipmc3d::exact` (any electrode).
    Exact,
    /// The discrete 1D physical FD operator at s = iω (uniform electrodes).
    Fd,
    /// The paper's closed form (no charging dynamics; uniform electrodes).
    Model,
}

impl FrequencySource {
    /// The report spelling.
    pub fn name(self) -> &'static str {
        match self {
            FrequencySource::Exact => "exact",
            FrequencySource::Fd => "fd",
            FrequencySource::Model => "model",
        }
    }
}

/// The reduced-order rational fits of the `frequency` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ReducedOrderConfig {
    /// Poles of each model, 2 ..= 8: the impedance gets a pole at 0 and
    /// `poles − 1` real ones, the tip `poles` real ones.
    pub poles: usize,
    /// Lowest frequency of the band \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency of the band \[Hz\].
    pub f_max_hz: f64,
    /// Log-spaced fit frequencies, 8 ..= 2000.
    pub fit_points: usize,
    /// Log-spaced check frequencies (between the fit ones), 8 ..= 20000.
    pub check_points: usize,
}

impl Default for ReducedOrderConfig {
    fn default() -> Self {
        ReducedOrderConfig {
            poles: 4,
            f_min_hz: 1e-3,
            f_max_hz: 10.0,
            fit_points: 41,
            check_points: 400,
        }
    }
}

/// The `frequency` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FrequencyConfig {
    /// Lowest frequency \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency \[Hz\].
    pub f_max_hz: f64,
    /// Log-spaced frequencies, ends included (decades land exactly on 10^k).
    pub points: usize,
    /// Electrode profile.
    pub electrode: FrequencyElectrode,
    /// Sheet resistance of each electrode \[Ω/□\] (`sheet_resistance` only).
    pub sheet_ohm_per_square: f64,
    /// a_L of the `linear` electrode (fraction of the clamp voltage at z = L).
    pub a_l: f64,
    /// Cells across the thickness of the FD axis.
    pub fd_cells_x: usize,
    /// First cell of the tanh-graded FD axis at each electrode \[m\].
    pub fd_first_cell_m: f64,
    /// Sources to compute.
    pub sources: Vec<FrequencySource>,
    /// Charge-eigenstress coefficient α0 \[Pa·m³/C\] for the tip (σ = α0ρ);
    /// absent: the paper's Eq (39) coupling.
    pub alpha0: Option<f64>,
    /// Reduced-order rational fits of the exact impedance and tip (and, with
    /// the sheet electrode, the closed-form line against the exact engine);
    /// absent: none (needs the `exact` source).
    pub reduced_order: Option<ReducedOrderConfig>,
}

impl Default for FrequencyConfig {
    fn default() -> Self {
        FrequencyConfig {
            f_min_hz: 1e-3,
            f_max_hz: 1e3,
            points: 61,
            electrode: FrequencyElectrode::Uniform,
            sheet_ohm_per_square: 1.0,
            a_l: 0.5,
            fd_cells_x: 2000,
            fd_first_cell_m: 1e-9,
            sources: vec![
                FrequencySource::Exact,
                FrequencySource::Fd,
                FrequencySource::Model,
            ],
            alpha0: None,
            reduced_order: None,
        }
    }
}
