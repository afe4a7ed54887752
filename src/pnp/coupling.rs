//! Moment, tip and layer thickness from a 1D field.
//!
//! **The paper's coupling** σ = σ0∇_A C⁺ \[paper Eq (39)\] with M = W∫xσ dx
//! [paper Eq (51)]: for a field uniform in y and z only the r_M ∂x term is
//! left, and integrating by parts (exact for the piecewise-linear nodal
//! interpolant, trapezoid = Σ Vᵢ cᵢ):
//!
//! ```text
//! M₃₉ = (σ0 r_M W/r̂) ∫x ∂xC⁺ dx = (σ0 r_M W/r̂)·[h(C⁺(h) + C⁺(−h)) − ∫C⁺dx]
//!     = (σ0 r_M W/r̂)·h·(C⁺(h) + C⁺(−h) − 2C⁻)      (conserved ∫C⁺ = 2hC⁻)
//! ```
//!
//! It vanishes identically for the linear solution (C⁺ − C⁻ odd), but not
//! for the nonlinear one (the accumulation layer exceeds the depletion).
//!
//! **Charge eigenstress** σ = α0ρ (Nemat-Nasser's coupling, the paper's
//! Eq (31)): M = α0 W ∫xρ dx, α0 given by the caller (no default).
//!
//! **Tip** of a cantilever under a uniform moment, small deflection:
//! tip = M L²/(2 Y I), I = W(2h)³/12 ([`crate::params::InertiaReading::Standard`]).

use super::driver::{Field, Pnp1d};
use crate::error::{finite, Result};
use crate::params::{InertiaReading, Params};

/// Small-deflection tip \[m\] of a uniform moment `m` \[N·m\] over the length of `p`.
pub fn tip_small_deflection(p: &Params, m: f64) -> Result<f64> {
    let i = InertiaReading::Standard.inertia(p.h, p.w, p.l);
    finite("pnp.tip", "tip", m * p.l * p.l / (2.0 * p.young * i))
}

impl Pnp1d {
    /// ∫ x ρ dx \[C/m\] (trapezoid on the nodes).
    pub(crate) fn dipole(&self, f: &Field) -> f64 {
        let s = self.scales();
        let m = self.mesh();
        let sum: f64 = (0..m.len())
            .map(|i| m.vol[i] * m.xi[i] * (f.c[i] - 1.0))
            .sum();
        s.rho0 * sum / (s.a * s.a)
    }

    /// Charge-eigenstress moment M = α0 W ∫xρ dx \[N·m\] (α0 \[Pa·m³/C\]).
    pub fn moment_eigenstress(&self, f: &Field, alpha_0: f64) -> Result<f64> {
        finite(
            "pnp.moment",
            "moment (sigma = alpha0 rho)",
            alpha_0 * self.scales().w * self.dipole(f),
        )
    }

    /// The paper's Eq (39)/(51) moment of a 1D field \[N·m\] (see the module doc).
    pub fn moment_eq39(&self, f: &Field, p: &Params) -> Result<f64> {
        let s = self.scales();
        let m = self.mesh();
        let n = m.len() - 1;
        let r_hat = (p.r_m * p.r_m + p.r_ew * p.r_ew + p.r_el * p.r_el).sqrt();
        let by_parts = s.h * (f.c[n] + f.c[0]) - m.integral(&f.c) / s.a; // [m]·(C⁺/C⁻)
        finite(
            "pnp.moment",
            "moment (Eq 39)",
            p.sigma_0 * p.r_m / r_hat * s.w * s.c_minus * by_parts,
        )
    }

    /// Ionic charge per area in the upper half x > 0 \[C/m²\]; at steady state
    /// (no bulk field) it is −q of the electrode x = +h.
    pub fn ionic_charge_upper(&self, f: &Field) -> f64 {
        let m = self.mesh();
        let sum: f64 = (0..m.len())
            .filter(|&i| m.xi[i] > 0.0)
            .map(|i| m.vol[i] * (f.c[i] - 1.0))
            .sum();
        self.scales().q0 * sum
    }

    /// Double-layer thickness at (x = +h, x = −h) \[m\]: the distance of the
    /// charge centroid of that half from its electrode, ∫(h − |x|)|ρ| / ∫|ρ|
    /// (1/a for the linear layer, [`super::linear::linear_layer_thickness`]).
    pub(crate) fn layer_thickness(&self, f: &Field) -> (f64, f64) {
        let s = self.scales();
        let m = self.mesh();
        let half = |upper: bool| {
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..m.len() {
                if (upper && m.xi[i] > 0.0) || (!upper && m.xi[i] < 0.0) {
                    let w = m.vol[i] * (f.c[i] - 1.0).abs();
                    num += w * (s.half_width() - m.xi[i].abs());
                    den += w;
                }
            }
            num / den / s.a
        };
        (half(true), half(false))
    }
}
