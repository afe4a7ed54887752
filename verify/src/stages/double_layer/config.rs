//! The `double_layer` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The `double_layer` section: the models, voltages and the leak of the
/// `double_layer` stage (see its module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct DoubleLayerConfig {
    /// Cells of the graded axis ([`ipmc3d::pnp::sweep_axis`]): 200 ..= 20000.
    pub cells: usize,
    /// Stern δ = C_D/C_S of the `stern` rows: 1 ..= 16 entries, each in (0, 1e3].
    pub delta: Vec<f64>,
    /// Bikerman ν = C⁻/C_max of the `steric` rows: 1 ..= 16 entries, each in (0, 0.9].
    pub nu: Vec<f64>,
    /// (δ, ν) of the `stern_steric` rows: 1 ..= 16 pairs, δ in (0, 1e3], ν in (0, 0.9].
    pub stern_steric: Vec<[f64; 2]>,
    /// Voltages \[V\] of every model's sweep: strictly ascending, in (0, 5\],
    /// 2 ..= 40 entries, including 2.3 V.
    pub voltages: Vec<f64>,
    /// Bias voltages \[V\] of the small-signal rows: strictly ascending, in
    /// \[0, 5\], 2 ..= 40 entries, the first 0.
    pub bias: Vec<f64>,
    /// The Faradaic leak's R_F \[Ω·m²\] (finite, in \[1e-6, 1e6\]) of the leak
    /// checks (0.01 ≈ 2.7 R_bulk at Table 1: the leak visibly shortens τ).
    pub r_f_ohm_m2: f64,
}

impl Default for DoubleLayerConfig {
    fn default() -> Self {
        DoubleLayerConfig {
            cells: 2000,
            delta: vec![0.1, 1.0, 10.0],
            nu: vec![0.05, 0.1, 0.25, 0.5],
            stern_steric: vec![[1.0, 0.25]],
            voltages: vec![0.01, 0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.3, 3.0],
            bias: vec![0.0, 0.575, 1.15, 2.3],
            r_f_ohm_m2: 0.01,
        }
    }
}
