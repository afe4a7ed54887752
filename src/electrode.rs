//! The electrode voltage profile both linear engines hold on x = ±h: the
//! exact solution ([`crate::exact`]) and the physical FD family
//! ([`crate::fd`]). A leaf: it names only the model's reading of the z-factor.
//!
//! ```text
//! φ(±h, y, z, t) = ±V_I(t)/2 · E(y, z)
//! Uniform:          E = 1
//! Linear{a_l}:      E = 1 + (a_l − 1) z/L
//! Model:            E = Y(y)·Z(z) of U1 [paper Eq (21)] at V_I = volts
//! SheetResistance:  E(z; s) = cosh(γ(L − z))/cosh(γL) (frequency domain; exact engine only)
//! ```

use serde::{Deserialize, Serialize};

use crate::model::reading::ZFactorReading;

/// The electrode voltage profile: φ(±h, y, z) = ±V_I(t)/2 · E(y, z).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ElectrodeProfile {
    /// E = 1 (ideal electrodes).
    Uniform,
    /// E = 1 + (a_l − 1) z/L \[paper Eq (19)\] with a fixed a_L = a_l.
    Linear {
        /// a_L: the fraction of the clamp voltage at the tip z = L.
        a_l: f64,
    },
    /// E = Y(y)·Z(z), the y- and z-factors of the closed-form U1 \[paper Eq (21)\]
    /// at input voltage `volts` (a_L and α̂3 depend on it).
    Model {
        /// Reading of the printed z-factor.
        reading: ZFactorReading,
        /// V_I at which a_L(V_I) is taken \[V\].
        volts: f64,
    },
    /// Electrodes of finite sheet resistance driven at z = 0: distributed RC line.
    SheetResistance {
        /// Sheet resistance of each electrode R_s \[Ω/□\].
        ohm_per_square: f64,
    },
}

impl ElectrodeProfile {
    /// One of each kind with representative values, for tests and benches to iterate.
    pub const ALL: [ElectrodeProfile; 4] = [
        ElectrodeProfile::Uniform,
        ElectrodeProfile::Linear { a_l: 0.5 },
        ElectrodeProfile::Model {
            reading: ZFactorReading::CornerConsistent,
            volts: 1.0,
        },
        ElectrodeProfile::SheetResistance {
            ohm_per_square: 1.0,
        },
    ];

    /// Stable name.
    pub fn name(&self) -> &'static str {
        match self {
            ElectrodeProfile::Uniform => "uniform",
            ElectrodeProfile::Linear { .. } => "linear",
            ElectrodeProfile::Model { .. } => "model",
            ElectrodeProfile::SheetResistance { .. } => "sheet_resistance",
        }
    }
}
