//! The corrected model: the readings the ledger favours and the fixes it
//! shows are needed, as one preset ([`ModelPreset::Corrected`],
//! [`ModelOptions::corrected`], [`ModelReadings::corrected`]).
//!
//! | formula | printed | corrected | why (ledger claim) |
//! |---|---|---|---|
//! | Eq (21) z-factor | c3·(sinh α̂3z + cosh α̂3z) | c3·sinh α̂3z + cosh α̂3z = \[a_L sinh α̂3z + sinh α̂3(L − z)\]/sinh α̂3L | meets Eq (19) at all 8 corners (`eq19_corners_corner_consistent`) |
//! | Eq (22) x-basis | sin((m+1)πx/(2h)) (odd only, not orthogonal) | sin((m+1)π(x + h)/(2h)) (complete, orthogonal, norm h) | S_N → Ψ (`corrected_series_converges_to_psi`) |
//! | Eq (41) | no k1e^{−λt} | σ = σ0∇_A C⁺ with φ of Eq (20) (Eqs 39–40) | `eq41_vs_eq39` |
//! | Eq (53) | (1 − α̂1 coth α̂1h)·c3 cosh α̂3z | (1 − α̂1h coth α̂1h)·\[c3 cosh α̂3z + sinh α̂3z\] | exact Eq (51) (`corrected_eq53_vs_eq51*`) |
//! | Eq (60) | (2/3)h³WL (m⁵) | W(2h)³/12 | `units_i_standard` |
//! | Eqs (64)–(69) | closed form (does not solve Eq 63) | Eq (63) integrated in arc length ([`crate::beam::solve_arc_length`]) | `eq64_solves_eq63_*` |
//!
//! # The exact U1 moment of Eq (51)
//!
//! With σ from Eqs (39)–(40) and φ of Eq (20),
//!
//! ```text
//! σ = −(κeσ0/(F r̂))·k1e^{−λt}·(r_M ∂x + r_ew ∂y + r_el ∂z)∇²(U1 + U2),   ∇²U1 = K̂U1 (Eq 26)
//! U1 = (V_I/2)·X(x)·Y(y)·Z(z),  X = sinh α̂1x/sinh α̂1h,  Y(0) = Y(W) = 1,
//! Z = c3 sinh α̂3z + cosh α̂3z,   c3 = a_L csch α̂3L − coth α̂3L   (corner-consistent Eq 21)
//! ```
//!
//! Eq (51), M_zy = ∫_0^W ∫_{−h}^{h} x σ dx dy, splits term by term:
//!
//! - r_M: ∫ x X′ dx = \[xX\]_{−h}^{h} − ∫X dx = (h − h) − 0 = 0 (X odd);
//! - r_ew: ∫ Y′ dy = Y(W) − Y(0) = 0;
//! - r_el: ∫ x X dx · ∫ Y dy · Z′(z), with
//!
//! ```text
//! ∫_{−h}^{h} x sinh α̂1x dx / sinh α̂1h = (2/α̂1²)(α̂1h coth α̂1h − 1)
//! ∫_0^W Y dy = (2/α̂2) tanh(α̂2W/2)
//! Z′(z) = α̂3 (c3 cosh α̂3z + sinh α̂3z) = α̂3 [a_L cosh α̂3z − cosh α̂3(L − z)]/sinh α̂3L
//! ```
//!
//! so that, exactly,
//!
//! ```text
//! M_zy = −(κeσ0/(F r̂))·k1e^{−λt}·M1zy,
//! M1zy = −(2K̂α̂3 r_el/(α̂1²α̂2))·(1 − α̂1h coth α̂1h)·tanh(α̂2W/2)·[c3 cosh α̂3z + sinh α̂3z]·V_I
//! ```
//!
//! Against the printed Eq (53) this restores the h in (1 − α̂1h coth α̂1h)
//! (the printed bracket adds a number to a length⁻¹), the term sinh α̂3z that
//! the derivative of the corner-consistent z-factor carries (Eq 53 integrates
//! the z-factor c3 sinh α̂3z, which does not meet Eq 19), and the factor
//! k1e^{−λt} of Eq (20). It is [`Eq53Reading::Corrected`] through
//! [`PrintedMoment::with_time_factor`]; the library test
//! `tests/library/corrected.rs` checks it against the Gauss quadrature of
//! Eq (51) ([`Model::moment_quadrature`]). For a continued mode (α̂² < 0)
//! the same formula holds with the ratio forms of
//! [`crate::model::hyperbolic::Mode`].
//!
//! The U2 part (Ψ ≠ 0) has no such closed form in Eq (54)'s shape; it is the
//! exact series sum of [`Model::moment_separable`].
//!
//! # What the corrected U2 claims about Eq (16)
//!
//! Every term of U2 carries the common time factor k1e^{−λt} of Eq (20),
//! λ = K − dK̂, so no term and no truncation solves Eq (16): a term T·Ξ with
//! ∇²Ξ = −k²Ξ would need λ = K + dk² (its own e^{−(dk²+K)t}). Exactly, for a
//! constant input, φ_N leaves the defect d·K̂·k1e^{−λt}·∇²S_N
//! ([`Model::eq16_defect_grid`]; derivation in [`crate::model::face_limit`]),
//! and the claim is the limit: with S_N → Ψ on the complete basis,
//! ∇²(∇² − K̂)U2_∞ = −K̂∇²Ψ = 0 for a harmonic Ψ. Its like-for-like FD
//! comparison: the FD with the defect as forcing converges to φ_N at order 2
//! (the truncation is exactly that), and with the limit's face data — on this
//! basis U2_N = S_N = 0 on every face, so ψ = k1e^{−λt}K̂(U1 − Ψ) there, for
//! every N — the FD field is one field whose gap to φ_N falls with N (scene
//! `corrected-vs-fd`, checks `corrected_u2_fd_*`, `fd_series_gap_limit_*`).
//!
//! # The corrected U2 is not blocking
//!
//! The linearised cation flux (Eq 6 with v = 0 and Eq 12's C⁺∇φ ≈ C⁻∇φ) is
//! J = −d(∇c + (FC⁻/RT)∇φ) with c = −(κe/F)∇²φ, so
//!
//! ```text
//! J = (dκe/F)·∇(∇²φ − a²φ),   a² = F²C⁻/(RTκe) (Eq 18).
//! ```
//!
//! With K̂ = a² (the default, λ = 0), U1 has ∇²U1 = a²U1 and carries no
//! flux; U2 has ∇²U2 − a²U2 = −a²Ψ in the limit, so it carries the steady
//! ion current
//!
//! ```text
//! J = −(σ/F)·∇Ψ,   σ = F²dC⁻/(RT)   (4.7e-2 S/m for Table 1),
//! ```
//!
//! through the electrodes x = ±h wherever ∂ₙΨ = ∂xΨ ≠ 0 (Υ1 = 1000 V/m
//! drives 47 A/m² through each face). The exact, FD and PNP engines impose
//! J·n = 0 there (blocking electrodes); the corrected U2 meets that only for
//! a Ψ with ∂xΨ = 0 at x = ±h (ledger claim `corrected_u2_blocking`,
//! `holds_if` that condition). A Ψ with an x-gradient is a source the
//! physical problem does not have.

use serde::{Deserialize, Serialize};

use super::coefficients::CoefficientReading;
use super::potential::{Model, ModelOptions};
use super::printed_moment::{Eq53Reading, PrintedMoment};
use super::psi::PsiReading;
use super::reading::{StressReading, ZFactorReading};
use crate::error::Result;
use crate::params::InertiaReading;

/// A named set of readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ModelPreset {
    /// Every formula as printed (the [`ModelOptions::default`]).
    #[default]
    Printed,
    /// The corrected model of this module.
    Corrected,
}

impl ModelPreset {
    /// Every preset.
    pub const ALL: [ModelPreset; 2] = [ModelPreset::Printed, ModelPreset::Corrected];

    /// Stable name for reports and scene files.
    pub fn name(self) -> &'static str {
        match self {
            ModelPreset::Printed => "printed",
            ModelPreset::Corrected => "corrected",
        }
    }

    /// The model readings of the preset.
    pub fn options(self) -> ModelOptions {
        match self {
            ModelPreset::Printed => ModelOptions::default(),
            ModelPreset::Corrected => ModelOptions::corrected(),
        }
    }
}

impl ModelOptions {
    /// The corrected readings: corner-consistent Eq (21), the complete
    /// orthogonal x-basis of U2 (Eq 22, 27), Ψ as printed (Eq 29), σ from
    /// Eqs (39)–(40) (k1e^{−λt} in Eq 41), Eq (53) exact.
    ///
    /// ```
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let m = Model::new(&p, VoltageInput::Constant { value: 2.3 }, ModelOptions::corrected()).unwrap();
    /// let exact = m.moment_separable(0.01, 0.0).unwrap();
    /// let closed = ipmc3d::model::corrected::moment(&m, 0.01, 0.0).unwrap();
    /// assert!((closed - exact).abs() < 1e-12 * exact.abs());
    /// ```
    pub fn corrected() -> Self {
        ModelOptions {
            z_factor: ZFactorReading::CornerConsistent,
            coefficients: CoefficientReading::CompleteSine,
            psi: PsiReading::Printed,
            stress: StressReading::FromEq39,
            eq53: Eq53Reading::Corrected,
        }
    }
}

/// Every reading a tip deflection depends on: the model's and Eq (60)'s.
/// The elastica itself is Eq (63) integrated in arc length
/// ([`crate::beam::solve_arc_length`] with a tabulated M_zy), never the
/// closed form of Eqs (64)–(69).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelReadings {
    /// The model's readings.
    pub options: ModelOptions,
    /// I of Eq (60).
    pub inertia: InertiaReading,
}

impl ModelReadings {
    /// The corrected model (see the module doc).
    ///
    /// ```
    /// use ipmc3d::model::corrected::ModelReadings;
    /// use ipmc3d::params::InertiaReading;
    /// let r = ModelReadings::corrected();
    /// assert_eq!(r.inertia, InertiaReading::Standard);
    /// ```
    pub fn corrected() -> Self {
        ModelReadings {
            options: ModelOptions::corrected(),
            inertia: InertiaReading::Standard,
        }
    }

    /// Every formula as printed.
    pub fn printed() -> Self {
        ModelReadings {
            options: ModelOptions::default(),
            inertia: InertiaReading::Eq60Printed,
        }
    }
}

/// The corrected closed-form moment of the U1 part, −(κeσ0/(F r̂))·k1e^{−λt}·M1zy
/// with M1zy of the corrected Eq (53) at V_I(t) (module doc), plus the exact
/// series sum of the U2 part. Equals Eq (51) for a model built with
/// [`ModelOptions::corrected`].
pub fn moment(model: &Model, z: f64, t: f64) -> Result<f64> {
    let pm = PrintedMoment::new(model.params(), model.derived(), Eq53Reading::Corrected);
    let u1 = pm.with_time_factor(z, t, model.input().at(t))?;
    Ok(u1 + model.moment_u2(z, t)?)
}
