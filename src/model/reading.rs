//! Named readings of the paper's ambiguous or internally inconsistent
//! formulas. Each is a closed enum with `ALL`, so checks and plots iterate
//! every reading; the ledger shows which one satisfies the paper's own claims.

use serde::{Deserialize, Serialize};

/// The z-factor of U1 \[paper Eq (21)\], with c3 = (a_L − cosh α̂3L)/sinh α̂3L.
///
/// Printed reading: `c3·(sinh α̂3z + cosh α̂3z)`. Alternative:
/// `c3·sinh α̂3z + cosh α̂3z` — check `eq19_corners` shows which one meets
/// Eq (19). A third reading, `c3·sinh α̂3z`, is the one Eq (53) integrates
/// (its M1zy carries `c3·cosh α̂3z` = d/dz(c3 sinh α̂3z)/α̂3) — check
/// `eq53_vs_eq51` shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ZFactorReading {
    /// c3·(sinh α̂3z + cosh α̂3z) = c3·e^{α̂3 z}, as printed.
    #[default]
    Printed,
    /// c3·sinh α̂3z + cosh α̂3z = \[a_L sinh α̂3z + sinh α̂3(L − z)\]/sinh α̂3L.
    CornerConsistent,
    /// c3·sinh α̂3z, the reading behind Eq (53).
    Eq53Consistent,
}

impl ZFactorReading {
    /// Every reading.
    pub const ALL: [ZFactorReading; 3] = [
        ZFactorReading::Printed,
        ZFactorReading::CornerConsistent,
        ZFactorReading::Eq53Consistent,
    ];

    /// Stable name for reports.
    pub fn name(self) -> &'static str {
        match self {
            ZFactorReading::Printed => "printed",
            ZFactorReading::CornerConsistent => "corner_consistent",
            ZFactorReading::Eq53Consistent => "eq53_consistent",
        }
    }
}

/// The factor k1·e^{−λt} in the stress \[paper Eq (41)\].
///
/// Printed reading: Eq (41) writes A1 = K̂(r·∇)U1 and A2..A4 = (r·∇)∇²U2
/// without the k1·e^{−λt} of Eq (20). Alternative: σ = σ0·∇_A C⁺ from
/// Eqs (39)–(40) with φ of Eq (20), which carries it — check `eq41_vs_eq39`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum StressReading {
    /// Eq (41)–(45) as printed.
    #[default]
    Printed,
    /// σ0·∇_A C⁺ of Eqs (37), (39), (40) applied to φ of Eq (20).
    FromEq39,
}

impl StressReading {
    /// Every reading.
    pub const ALL: [StressReading; 2] = [StressReading::Printed, StressReading::FromEq39];

    /// Stable name for reports.
    pub fn name(self) -> &'static str {
        match self {
            StressReading::Printed => "printed",
            StressReading::FromEq39 => "from_eq39",
        }
    }
}
