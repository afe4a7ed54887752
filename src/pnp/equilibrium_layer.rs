//! The equilibrium with a Stern layer and/or a Bikerman steric limit
//! ([`super::DoubleLayer`]) by a separate, semi-analytic method (no mesh):
//! the generalisation of [`super::equilibrium()`].
//!
//! At J = 0, c = c_ν(ϕ − μ) and the first integral ½ϕ′² = G_ν(u) holds in
//! each semi-infinite layer (derivations in [`super::double_layer`]). At each
//! electrode the diffuse charge has the sign of the surface potential u_s =
//! ϕ_s − μ relative to the bulk, q̃ = sgn(u_s)√(2G_ν(u_s)) (q̃₊ = ∂ξϕ at
//! ξ = +a h, q̃₋ = −∂ξϕ at ξ = −a h), and the Stern drop ϕ_e − ϕ_s = δq̃:
//!
//! ```text
//! f(u_s) = u_s + δ·sgn(u_s)·√(2G_ν(u_s)) = ϕ_e − μ      (strictly increasing; root between 0 and ϕ_e − μ)
//! q̃₊(μ) + q̃₋(μ) = 0    ⇔  ∫(c − 1)dξ = 0                (Gauss; decreasing in μ)
//! ```
//!
//! Both are solved by bisection: u_s for each electrode inside the bisection
//! on μ ∈ (−|v|/2, |v|/2). Exact to O(e^{−a h}); refused unless
//! a h ≥ √(2|v|/(1 − ν)) + 60 (the crowded layer is √(1/(1 − ν)) wider).

use super::double_layer::{bikerman_c, g_first_integral_steric, DoubleLayer};
use super::scales::Scales;
use crate::error::{Error, Result};

/// The semi-infinite-layer equilibrium with double-layer options at one voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerEquilibrium {
    /// Voltage \[V\].
    pub volts: f64,
    /// Nondimensional voltage v = V/(RT/F).
    pub v: f64,
    /// Bulk potential μ (thermal units).
    pub mu: f64,
    /// Surface potentials ϕ_s − μ at x = +h and x = −h (thermal units).
    pub u_surface: [f64; 2],
    /// Charge per area on the electrode x = +h \[C/m²\].
    pub q: f64,
    /// C⁺ at x = +h \[mol/m³\].
    pub c_plus_upper: f64,
    /// C⁺ at x = −h \[mol/m³\].
    pub c_plus_lower: f64,
}

/// Bisection for the root of an increasing `f` on \[lo, hi\] (f(lo) ≤ 0 ≤ f(hi)).
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..300 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * (1e-300 + mid.abs()) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Diffuse charge q̃ = sgn(u)√(2G_ν(u)) of a layer with surface potential u.
fn layer_charge(u: f64, nu: f64) -> f64 {
    u.signum() * (2.0 * g_first_integral_steric(u, nu)).sqrt()
}

/// Surface potential u_s with u_s + δ q̃(u_s) = `target`.
fn surface_potential(target: f64, delta: f64, nu: f64) -> f64 {
    if target == 0.0 || delta == 0.0 {
        return target;
    }
    let (lo, hi) = if target > 0.0 {
        (0.0, target)
    } else {
        (target, 0.0)
    };
    bisect(lo, hi, |u| u + delta * layer_charge(u, nu) - target)
}

/// Solves the equilibrium at `volts` \[V\] with the options `dl` (Stern, steric).
///
/// ```
/// use ipmc3d::{params::Params, pnp::{equilibrium_double_layer, linear_charge, DoubleLayer, Scales, Stern}};
/// let s = Scales::new(&Params::default()).unwrap();
/// let dl = DoubleLayer { stern: Some(Stern { delta: 1.0 }), ..DoubleLayer::default() };
/// let e = equilibrium_double_layer(&s, 1e-4, &dl).unwrap();
/// // Small V: the series capacitance C_D/(1 + δ).
/// assert!((e.q / (linear_charge(&s, 1e-4) / 2.0) - 1.0).abs() < 1e-4);
/// ```
pub fn equilibrium_double_layer(
    s: &Scales,
    volts: f64,
    dl: &DoubleLayer,
) -> Result<LayerEquilibrium> {
    dl.validate()?;
    dl.require_solvable("pnp layer equilibrium")?;
    let (delta, nu) = (dl.delta(), dl.nu());
    let v = volts / s.thermal_voltage;
    if !(v.is_finite() && v.abs() <= 400.0) {
        return Err(Error::invalid("pnp.voltage", volts, "|V| <= 400 RT/F"));
    }
    let need = (2.0 * v.abs() / (1.0 - nu)).sqrt() + 60.0;
    if s.half_width() < need {
        return Err(Error::Unsupported {
            what: "semi-infinite equilibrium layers: a·h".into(),
            value: s.half_width(),
            allowed: format!(">= sqrt(2|v|/(1 - nu)) + 60 = {need:.1}"),
        });
    }
    let surfaces = |mu: f64| {
        [
            surface_potential(0.5 * v - mu, delta, nu),
            surface_potential(-0.5 * v - mu, delta, nu),
        ]
    };
    // −(q̃₊ + q̃₋) is increasing in μ.
    let mu = if v == 0.0 {
        0.0
    } else {
        let a = 0.5 * v.abs();
        bisect(-a, a, |mu| {
            let u = surfaces(mu);
            -(layer_charge(u[0], nu) + layer_charge(u[1], nu))
        })
    };
    let u = surfaces(mu);
    Ok(LayerEquilibrium {
        volts,
        v,
        mu,
        u_surface: u,
        q: s.q0 * layer_charge(u[0], nu),
        c_plus_upper: s.c_minus * bikerman_c(u[0], nu),
        c_plus_lower: s.c_minus * bikerman_c(u[1], nu),
    })
}
