//! Double-layer options of the PNP model: a Stern (compact) layer, a Bikerman
//! steric limit for the mobile cation, and a linear Faradaic leak. Each is off
//! by default; with all off the dilute blocking model is unchanged, bit for bit.
//!
//! # Stern layer
//!
//! A compact layer of capacitance C_S per area in series with the diffuse
//! layer at each electrode. With Q the electrode charge per area and φ_s the
//! potential at the outer edge of the compact layer (the first node of the
//! diffuse problem), Q = C_S(φ_e − φ_s) at either electrode. Scaled
//! (ϕ = φF/RT, q = q₀q̃, q₀ = κe·a·RT/F = C_D·RT/F with C_D = κe·a):
//!
//! ```text
//! ϕ_s = ϕ_e − δ·q̃,   δ = C_D/C_S                   (each electrode)
//! ξ = +a h:  ϕ + δ ∂ξϕ = +v/2      (q̃₊ = +∂ξϕ)
//! ξ = −a h:  ϕ − δ ∂ξϕ = −v/2      (q̃₋ = −∂ξϕ)
//! ```
//!
//! a Robin condition on Poisson. Discretely q̃± is the half-cell Poisson
//! balance of [`crate::pnp`] (`charge_upper`, `charge_lower`), so the
//! electrode row stays linear in (c, ϕ). Linear counterpart: with ϕ =
//! A sinh ξ, q̃ = A cosh(a h) and A(sinh + δ cosh) = v/2, so
//! q̃_lin = (v/2)/(tanh(a h) + δ) = q̃_lin,dilute · tanh/(tanh + δ) →
//! q_lin/(1 + δ): the series capacitance C_D/(1 + δ) per electrode.
//!
//! # Bikerman steric limit
//!
//! The cation on a lattice of maximum concentration C_max, ν = C⁻/C_max
//! \[Bikerman1942\]. Its electrochemical potential (thermal units) and flux:
//!
//! ```text
//! μ_c = ln c − ln(1 − νc) + ϕ,      J = −c ∂μ_c = −(∂c + c ∂ψ),   ψ = ϕ − ln(1 − νc)
//! J = 0  ⇔  c/(1 − νc) = e^{−u}/(1 − ν),  u = ϕ − μ
//!        ⇔  c_ν(u) = e^{−u}/(1 − ν + ν e^{−u}) = 1/(ν + (1 − ν) e^{u})
//! dc_ν/du = −c(1 − νc)
//! ```
//!
//! **Flux.** J has the drift–diffusion form with the effective potential ψ,
//! so the Scharfetter–Gummel flux with δᵢ = ψ_{i+1} − ψᵢ (the "modified SG"
//! of degenerate semiconductors, \[Cances2021\]),
//! F_{i+½} = −[B(−δᵢ)c_{i+1} − B(δᵢ)cᵢ]/Δᵢ, is consistent (it is the exact
//! flux of a cell with linear ψ and constant J), and F = 0 ⇔
//! c_{i+1}/cᵢ = e^{−δᵢ} ⇔ ln(c/(1 − νc)) + ϕ equal at both nodes: every
//! zero-flux discrete state is exactly the Bikerman profile cᵢ = c_ν(ϕᵢ − μ).
//! ν = 0 gives back the dilute SG flux.
//!
//! **First integral.** With −ϕ″ = c_ν(ϕ − μ) − 1 and a bulk where ϕ → μ:
//!
//! ```text
//! ½ϕ′² = G_ν(u) = ∫₀ᵘ (1 − c_ν(w)) dw = u + (1/ν) ln(1 − ν + ν e^{−u})
//! ```
//!
//! since d/dw[−(1/ν) ln(1 − ν + νe^{−w})] = c_ν(w); G_ν → G = u + e^{−u} − 1
//! as ν → 0, and G_ν ≈ (1 − ν)u²/2 near 0: the steric lattice lowers the
//! small-signal susceptibility dc/dμ = 1 − ν at c = 1, so the small-V diffuse
//! charge is √(1 − ν) times the dilute one.
//!
//! # Faradaic leak
//!
//! `faradaic: {"r_f_ohm_m2": R_F}`: a linear charge-transfer reaction at each
//! electrode that produces (anode) or consumes (cathode) the mobile cation,
//! with current density i = η/R_F \[A/m²\], R_F \[Ω·m²\] the area
//! charge-transfer resistance. The overpotential η is the electrode potential
//! φ_e over the electrochemical potential of the reacting cation at the
//! reaction plane (the outer edge of the compact layer, the first node of the
//! diffuse problem, where φ = φ_s):
//!
//! ```text
//! η = φ_e − μ̃_s/F,   μ̃_s/F = φ_s + (RT/F)[ln c_s − ln(1 − νc_s) + ln(1 − ν)]
//! ```
//!
//! (μ̃ is normalised to 0 in the bulk, c = 1, φ = 0, so η = 0 at zero bias.)
//! This is the compact-layer drop φ_e − φ_s of a Frumkin-corrected linear
//! Butler–Volmer law plus the concentration term that makes it vanish at
//! equilibrium. Where the diffuse layer is in quasi-equilibrium (μ̃ constant
//! across it) η is the whole double-layer drop, electrode to the bulk edge
//! of the layer: the charge-transfer resistor sits in parallel with the full
//! double-layer capacitance (a Randles interface). The bare drop φ_e − φ_s
//! alone would give no leak at all without a Stern layer (φ_s = φ_e), and it
//! would make a diffuse layer at equilibrium leak; both are unphysical.
//!
//! **Boundary conditions.** The electrode faces stop being blocking; the
//! cation flux J (mol/m²/s, +x) through them is the reaction rate:
//!
//! ```text
//! x = +h (anode for V > 0):  F·J = −i₊ = −η₊/R_F,   η₊ = +V/2 − μ̃_s₊/F
//! x = −h:                    F·J = +i₋ = +η₋/R_F,   η₋ = −V/2 − μ̃_s₋/F
//! ```
//!
//! i± are the oxidation currents (cations produced into the electrolyte).
//! Poisson's electrode rows are unchanged (Dirichlet, or the Stern Robin rows):
//! the reaction moves charge across the interface, it does not change how
//! the electrode charge Q₊ = κe∂xφ(h) (= C_S(φ_e − φ_s) with a Stern layer)
//! relates to the field.
//!
//! **Charge balance.** The total current density F·J − ∂t(κe∂xφ) (conduction
//! plus displacement, +x) is uniform in x (continuity plus Poisson); at the
//! electrode x = +h it gives the external current into that electrode,
//!
//! ```text
//! I₊ = dQ₊/dt + i₊        [A/m²]
//! ```
//!
//! so the electrode charge now relaxes through the leak. The cation number
//! changes, d/dt ∫C⁺dx = J(−h) − J(h) = (i₊ + i₋)/F — it is constant only
//! where i₊ = −i₋, as at steady state (J uniform, i₊ the cell current) — and the two
//! electrode charges need no longer be opposite (Q₊ + Q₋ = −∫ρ dx).
//!
//! **Scaling.** With i₀ = F d C⁻ a = K q₀ (the current scale; κe a² RT/F =
//! F C⁻), J̃ = J/(d C⁻ a) and η̃ = η/(RT/F):
//!
//! ```text
//! J̃(+a h) = −g η̃₊,   J̃(−a h) = g η̃₋,   g = 1/r̃,   r̃ = σ a R_F = κe K a R_F
//! ```
//!
//! r̃ is R_F over the resistance 1/(σa) of one Debye length of bulk (σ = κe K
//! = F²C⁻d/RT). Discretely these are the fluxes of the electrode faces of the
//! finite volumes (`operator.rs`); the Jacobian gains θk g(∂μ/∂c, 1) on the
//! two electrode diagonal blocks (∂μ/∂c = 1/(c(1 − νc))), still
//! block-tridiagonal. The steady state is found directly (`steady.rs`).
//!
//! **Linear limit (the independent reference).** Linearising at c = 1, ϕ = 0
//! with ρ̃ = c − 1 and ψ = ρ̃ + ϕ (the linearised μ): J̃ = −∂ξψ,
//! ∂τρ̃ = −∂ξJ̃, −∂ξ²ϕ = ρ̃. *Steady state:* J̃ uniform ⇒ ψ = −J̃ξ, and the
//! leak rows give J̃(r̃ + L) = −v/2 (L = a h), i.e.
//!
//! ```text
//! i = V/(2R_F + R_bulk),   R_bulk = 2h/σ          (exact for any δ)
//! ```
//!
//! exactly on the grid as well (the linearised Scharfetter–Gummel flux is
//! −Δψ/Δξ, so ψ is discretely linear); the nonlinear steady current differs
//! at O(v²) (it is odd in v). *Time scale:* for a response e^{s̃τ}, ρ̃ =
//! α sinh βξ, β = √(1 + s̃), ϕ = −α sinh(βξ)/β² + bξ, J̃ = −(α s̃ cosh(βξ)/β + b),
//! q̃₊ = ϕ′(L); the Stern row ϕ + δϕ′ = v/2 and the leak row at ξ = L give,
//! divided by cosh βL (T = tanh βL), the dispersion relation
//!
//! ```text
//! D(s̃) = (T/β² + δ/β)(r̃ + L) + (L + δ) s̃ (r̃/β + T/β²) = 0
//! ```
//!
//! whose root nearest 0 is the charging pole ([`linear_leak_pole`]). For
//! r̃ → ∞ and δ = 0 it is the exact engine's 1/L + s̃β coth βL = 0
//! ([`crate::exact::ExactSolution::charging_time`]); for β ≈ T ≈ 1 it is the
//! circuit R_bulk in series with two (C ∥ R_F): τ = R_bulk C R_F/(2R_F + R_bulk)
//! per unit C, i.e. τ(R_F)/τ(∞) ≈ 2R_F/(2R_F + R_bulk)·(1 + δ)-corrections.
//!
//! The 3D driver refuses the leak ([`crate::error::Error::Unsupported`]).
//!
//! # References
//!
//! - `[Bikerman1942]` J. J. Bikerman, *Structure and capacitance of electrical
//!   double layer*, Phil. Mag. 33 (1942) 384–397.
//! - `[Cances2021]` C. Cancès, C. Chainais-Hillairet, J. Fuhrmann, B. Gaudeul,
//!   *A numerical-analysis-focused comparison of several finite volume schemes
//!   for a unipolar degenerate drift-diffusion model*, IMA J. Numer. Anal. 41
//!   (2021) 271–314.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::quadrature::Rule;

/// A Stern layer: δ = C_D/C_S, C_D = κe·a.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Stern {
    /// δ = C_D/C_S \[1\], in \[0, 1e3\].
    pub delta: f64,
}

/// A Bikerman steric limit of the mobile cation: ν = C⁻/C_max.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Steric {
    /// ν = C⁻/C_max \[1\], in \[0, 1).
    pub nu: f64,
}

/// A linear Faradaic leak of area resistance R_F.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Faradaic {
    /// Charge-transfer resistance R_F \[Ω·m²\], finite and > 0.
    pub r_f_ohm_m2: f64,
}

/// The double-layer options; all `None` is the dilute blocking model.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct DoubleLayer {
    /// Stern layer in series at each electrode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stern: Option<Stern>,
    /// Bikerman steric limit of the cation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steric: Option<Steric>,
    /// Linear Faradaic leak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faradaic: Option<Faradaic>,
}

impl DoubleLayer {
    /// Checks δ ∈ \[0, 1e3\], ν ∈ \[0, 1), R_F finite and > 0.
    ///
    /// ```
    /// use ipmc3d::pnp::{DoubleLayer, Steric};
    /// let bad = DoubleLayer { steric: Some(Steric { nu: 1.0 }), ..DoubleLayer::default() };
    /// assert!(bad.validate().is_err());
    /// assert!(DoubleLayer::default().validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<()> {
        if let Some(s) = self.stern {
            if !(s.delta.is_finite() && (0.0..=1e3).contains(&s.delta)) {
                return Err(Error::invalid("stern.delta", s.delta, "in [0, 1e3]"));
            }
        }
        if let Some(s) = self.steric {
            if !(s.nu.is_finite() && (0.0..1.0).contains(&s.nu)) {
                return Err(Error::invalid("steric.nu", s.nu, "in [0, 1)"));
            }
        }
        if let Some(f) = self.faradaic {
            if !(f.r_f_ohm_m2.is_finite() && f.r_f_ohm_m2 > 0.0) {
                return Err(Error::invalid(
                    "faradaic.r_f_ohm_m2",
                    f.r_f_ohm_m2,
                    "finite and > 0",
                ));
            }
        }
        Ok(())
    }

    /// δ of the Stern layer (0 without one).
    pub fn delta(&self) -> f64 {
        self.stern.map_or(0.0, |s| s.delta)
    }

    /// ν of the steric limit (0 without one).
    pub fn nu(&self) -> f64 {
        self.steric.map_or(0.0, |s| s.nu)
    }

    /// Refuses the options a solver does not implement (the Faradaic leak in
    /// the 3D driver and the layer equilibrium).
    pub(crate) fn require_solvable(&self, solver: &str) -> Result<()> {
        match self.faradaic {
            Some(f) => Err(Error::Unsupported {
                what: format!("{solver}: Faradaic leak"),
                value: f.r_f_ohm_m2,
                allowed: "none (not implemented)".into(),
            }),
            None => Ok(()),
        }
    }
}

/// The Bikerman equilibrium c_ν(u) = 1/(ν + (1 − ν)e^u) (e^{−u} at ν = 0).
///
/// ```
/// use ipmc3d::pnp::bikerman_c;
/// assert_eq!(bikerman_c(0.0, 0.25), 1.0);
/// assert!((bikerman_c(-400.0, 0.25) - 4.0).abs() < 1e-12); // c → 1/ν
/// ```
pub fn bikerman_c(u: f64, nu: f64) -> f64 {
    if nu == 0.0 {
        (-u).exp()
    } else {
        1.0 / (nu + (1.0 - nu) * u.exp())
    }
}

/// G_ν(u) = u + (1/ν) ln(1 − ν + νe^{−u}) ≥ 0 (= [`super::g_first_integral`]
/// at ν = 0); for |u| < 0.05 by 12-point Gauss–Legendre on ∫₀ᵘ(1 − c_ν), which
/// avoids the cancellation of the closed form (G_ν ≈ (1 − ν)u²/2).
///
/// ```
/// use ipmc3d::pnp::g_first_integral_steric;
/// let (u, nu) = (3.0f64, 0.5);
/// let closed = u + (1.0 - nu + nu * (-u).exp()).ln() / nu;
/// assert!((g_first_integral_steric(u, nu) - closed).abs() < 1e-14);
/// assert!((g_first_integral_steric(1e-3, nu) / (0.5 * 0.5e-6) - 1.0).abs() < 1e-3);
/// ```
pub fn g_first_integral_steric(u: f64, nu: f64) -> f64 {
    if nu == 0.0 {
        return super::g_first_integral(u);
    }
    if u.abs() < 0.05 {
        Rule::gauss_legendre(12, 0.0, u).integrate(|w| 1.0 - bikerman_c(w, nu))
    } else {
        u + (nu * (-u).exp_m1()).ln_1p() / nu
    }
}

/// The slowest pole s₁ \[1/s\] (negative) of the linear 1D problem with a
/// Stern layer `delta` and a Faradaic leak `r_f_ohm_m2` (∞: blocking): the
/// root nearest 0 of the dispersion relation D(s̃) of the module doc,
/// bracketed by a geometric scan from −1e-3/(a h) (ratio 1.05) and bisected
/// to 1e-15 relative; s₁ = K s̃.
///
/// ```
/// use ipmc3d::params::Params;
/// use ipmc3d::pnp::{linear_leak_pole, Scales};
/// let sc = Scales::new(&Params::default()).unwrap();
/// let blocking = linear_leak_pole(&sc, 0.0, f64::INFINITY).unwrap();
/// assert!((-1.0 / blocking - 0.1475683).abs() < 1e-6); // the exact engine's pole
/// ```
pub fn linear_leak_pole(s: &super::Scales, delta: f64, r_f_ohm_m2: f64) -> Result<f64> {
    if !(delta.is_finite() && delta >= 0.0) {
        return Err(Error::invalid("stern.delta", delta, ">= 0"));
    }
    if r_f_ohm_m2.is_nan() || r_f_ohm_m2 <= 0.0 {
        return Err(Error::invalid(
            "faradaic.r_f_ohm_m2",
            r_f_ohm_m2,
            "> 0 (or ∞)",
        ));
    }
    let l = s.a * s.h;
    let r = s.kappa_e * s.k * s.a * r_f_ohm_m2;
    // D/r̃ for a blocking electrode (r̃ = ∞), D otherwise (the same root).
    let d = |st: f64| {
        let b = (1.0 + st).sqrt();
        let t = (b * l).tanh();
        if r.is_infinite() {
            (t / (b * b) + delta / b) + (l + delta) * st / b
        } else {
            (t / (b * b) + delta / b) * (r + l) + (l + delta) * st * (r / b + t / (b * b))
        }
    };
    let mut hi = -1e-3 / l;
    if d(hi) <= 0.0 {
        return Err(Error::NoConvergence {
            solver: "linear_leak_pole: a root above −1e-3/(a h)".into(),
            iterations: 0,
            residual: d(hi),
            tolerance: 0.0,
        });
    }
    let mut lo = hi;
    while d(lo) > 0.0 {
        hi = lo;
        lo *= 1.05;
        if lo < -1.0 {
            return Err(Error::NoConvergence {
                solver: "linear_leak_pole: no root in (−1, 0)·K".into(),
                iterations: 0,
                residual: d(-1.0),
                tolerance: 0.0,
            });
        }
    }
    while (hi - lo) > 1e-15 * lo.abs() {
        let mid = 0.5 * (hi + lo);
        if d(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (hi + lo) * s.k)
}
