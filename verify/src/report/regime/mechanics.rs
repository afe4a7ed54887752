//! The report's `validity.mechanics` block: how far the strip bends under
//! every tip the scene computed, against the small-strain elastica.
//!
//! # Why a strain limit
//!
//! The elastica of Eq (63) lets the strip's centre line turn through any
//! angle, but keeps the material linear-elastic in small strain: a fibre at
//! distance x from the neutral axis stretches by x·κ, so the surface fibre
//! (x = ±h) carries the strain
//!
//! ```text
//! ε_s = h·κ = h·|M|/(Y·I)            κL = |M|·L/(Y·I)
//! ```
//!
//! (κ the curvature of the strip under the moment M, Y·I its bending
//! stiffness). Beyond [`STRAIN_LIMIT`] = 2 % the polymer (Nafion's yield
//! strain is a few per cent) and the small-strain Bernoulli–Euler law
//! behind Eq (63) no longer hold: a tip computed there is a number, not the
//! bend of an elastic strip. The block records, per stage and source, the
//! largest |M|, κL and h·κ of the tips it computed; the check
//! `mechanical_validity` judges the largest strain.

use serde::{Deserialize, Serialize};

/// Surface strain h·κ above which the small-strain elastica does not hold.
pub const STRAIN_LIMIT: f64 = 0.02;

/// The largest bend of the tips one source of one stage computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipStrain {
    /// Scene name.
    pub scene: String,
    /// Stage that computed the tips (`beam`, `fd`, `coupling_tips`, …).
    pub stage: String,
    /// Which tips: `model`, `fd`, `pnp_paper_eq39`, `uniform_moment`, …
    pub source: String,
    /// How many tips were recorded.
    pub tips: usize,
    /// Largest |M| \[N·m\] (the moment's maximum along the strip).
    pub moment_max: f64,
    /// Largest κL = |M|·L/(Y·I) \[rad\].
    pub kappa_l_max: f64,
    /// Largest surface strain h·κ \[1\] (`None`: a dimensionless
    /// reference beam with no thickness).
    pub surface_strain_max: Option<f64>,
    /// Half thickness h \[m\] (`None` as above).
    pub h: Option<f64>,
    /// Length L \[m\].
    pub length: f64,
    /// Bending stiffness Y·I \[N·m²\].
    pub yi: f64,
}

/// Where the largest strain was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipAt {
    /// Scene name.
    pub scene: String,
    /// Stage.
    pub stage: String,
    /// Source.
    pub source: String,
}

/// `validity.mechanics` of a report.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mechanics {
    /// Largest surface strain h·κ over every tip (`None`: no tip computed,
    /// or only dimensionless references).
    pub max_surface_strain: Option<f64>,
    /// Largest κL \[rad\] over every tip (`None`: no tip computed).
    pub max_kappa_l: Option<f64>,
    /// |M| \[N·m\] of the tip with the largest strain.
    pub moment_at_max: Option<f64>,
    /// Where the largest strain (else the largest κL) was found.
    pub at: Option<TipAt>,
    /// [`STRAIN_LIMIT`].
    pub strain_limit: f64,
    /// `true`: every tip within the limit; `false`: one beyond it; `None`:
    /// no tip with a thickness was computed.
    pub mechanically_valid: Option<bool>,
    /// The scene declares the mechanical invalidity
    /// (`"validity": {"expect_mechanically_invalid": true, "mechanical_reason": …}`).
    pub expect_mechanically_invalid: bool,
    /// Every source beyond the limit, with M, κL and h·κ.
    pub reasons: Vec<String>,
    /// The largest bend of each stage and source.
    pub tips: Vec<TipStrain>,
}

/// `max h·κ = 0.18 (κL = 58 rad, M = 1.2e-4 N·m) at coupling_tips/pnp_paper_eq39`.
pub fn describe(m: &Mechanics) -> String {
    let mut s = match (m.max_surface_strain, m.max_kappa_l) {
        (Some(e), Some(kl)) => format!(
            "max h·κ = {e:.4e} (limit {}), max κL = {kl:.4e} rad",
            m.strain_limit
        ),
        (None, Some(kl)) => format!("max κL = {kl:.4e} rad (dimensionless references only)"),
        _ => "no tip computed".to_string(),
    };
    if let (Some(at), Some(mm)) = (&m.at, m.moment_at_max) {
        s += &format!(", M = {mm:.4e} N·m at {}/{}", at.stage, at.source);
    }
    s
}
