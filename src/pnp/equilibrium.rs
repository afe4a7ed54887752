//! The equilibrium (J = 0) solution by a separate, semi-analytic method.
//!
//! J = 0 ⇒ c = e^{μ−ϕ} (Boltzmann); then −ϕ″ = c − 1 gives ϕ″ = 1 − e^{μ−ϕ}, which has the first
//! integral ½ϕ′² = G(ϕ − μ), G(u) = u + e^{−u} − 1, for a layer next to a
//! bulk where ϕ → μ, ϕ′ → 0. This is exact to O(e^{−a h}) — zero in f64 for
//! Table 1 (a h ≈ 5.2e3) — and refused unless a h ≥ √(2|v|) + 60.
//!
//! Conservation (∫(c − 1) = 0) ⇔ equal fields at both electrodes:
//!
//! ```text
//! G(v/2 − μ) = G(−v/2 − μ)     (monotone in μ: bisection on (−|v|/2, |v|/2))
//! q = q₀ √(2 G(v/2 − μ)),  C⁺(+h) = C⁻e^{μ − v/2},  C⁺(−h) = C⁻e^{μ + v/2}
//! ```
//!
//! The layer profiles come from du/ds = −u·√(2G(u)/u²) (s: distance from the
//! electrode in Debye lengths), integrated by Dormand–Prince
//! ([`crate::ode::dopri5`]) — no mesh, no Newton.

use super::scales::Scales;
use crate::error::{Error, Result};
use crate::ode::dopri5::{integrate, Control};
use crate::ode::Tolerance;

/// G(u) = u + e^{−u} − 1 ≥ 0, series for small |u|.
pub fn g_first_integral(u: f64) -> f64 {
    if u.abs() < 1e-2 {
        let u2 = u * u;
        u2 * (0.5 - u / 6.0 + u2 / 24.0 - u2 * u / 120.0 + u2 * u2 / 720.0)
    } else {
        u + (-u).exp_m1()
    }
}

/// The semi-infinite-layer equilibrium at one voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Voltage \[V\].
    pub volts: f64,
    /// Nondimensional voltage v = V/(RT/F).
    pub v: f64,
    /// Bulk potential μ (thermal units): c = e^{μ − ϕ}.
    pub mu: f64,
    /// Charge per area on the electrode x = +h \[C/m²\].
    pub q: f64,
    /// C⁺ at x = +h \[mol/m³\] (the minimum for V > 0).
    pub c_plus_upper: f64,
    /// C⁺ at x = −h \[mol/m³\] (the maximum for V > 0).
    pub c_plus_lower: f64,
}

/// Solves the equilibrium at `volts` \[V\] for the scales `s`.
///
/// ```
/// use ipmc3d::{params::Params, pnp::{equilibrium, Scales}};
/// let s = Scales::new(&Params::default()).unwrap();
/// let e = equilibrium(&s, 1e-4).unwrap();
/// // Small V: q → κe a V/2 (the linear Debye charge).
/// assert!((e.q / (s.q0 * 0.5e-4 / s.thermal_voltage) - 1.0).abs() < 1e-4);
/// ```
pub fn equilibrium(s: &Scales, volts: f64) -> Result<Equilibrium> {
    let v = volts / s.thermal_voltage;
    if !(v.is_finite() && v.abs() <= 400.0) {
        return Err(Error::invalid("pnp.voltage", volts, "|V| <= 400 RT/F"));
    }
    if s.half_width() < (2.0 * v.abs()).sqrt() + 60.0 {
        return Err(Error::Unsupported {
            what: "semi-infinite equilibrium layers: a·h".into(),
            value: s.half_width(),
            allowed: format!(">= sqrt(2|v|) + 60 = {:.1}", (2.0 * v.abs()).sqrt() + 60.0),
        });
    }
    let h = |mu: f64| g_first_integral(0.5 * v - mu) - g_first_integral(-0.5 * v - mu);
    // h is decreasing in μ for v > 0 (increasing for v < 0).
    let (mut lo, mut hi) = (-0.5 * v.abs(), 0.5 * v.abs());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (h(mid) > 0.0) == (v > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * (1.0 + mid.abs()) {
            break;
        }
    }
    let mu = if v == 0.0 { 0.0 } else { 0.5 * (lo + hi) };
    let q = s.q0 * v.signum() * (2.0 * g_first_integral(0.5 * v - mu)).sqrt();
    Ok(Equilibrium {
        volts,
        v,
        mu,
        q,
        c_plus_upper: s.c_minus * (mu - 0.5 * v).exp(),
        c_plus_lower: s.c_minus * (mu + 0.5 * v).exp(),
    })
}

impl Equilibrium {
    /// ϕ − μ at distances `s_debye` (ascending, in Debye lengths) from the
    /// electrode x = +h (`upper`) or x = −h, by Dormand–Prince at tolerance 1e-12.
    pub fn layer_profile(&self, upper: bool, s_debye: &[f64]) -> Result<Vec<f64>> {
        let u0 = if upper {
            0.5 * self.v - self.mu
        } else {
            -0.5 * self.v - self.mu
        };
        let end = s_debye.last().copied().unwrap_or(0.0);
        if end <= 0.0 || u0 == 0.0 {
            return Ok(s_debye
                .iter()
                .map(|_| if end <= 0.0 { u0 } else { 0.0 })
                .collect());
        }
        let rhs = |_: f64, y: &[f64; 1]| {
            let u = y[0];
            if u == 0.0 {
                [0.0]
            } else {
                [-u * (2.0 * g_first_integral(u) / (u * u)).sqrt()]
            }
        };
        let tol = Tolerance {
            rel: 1e-12,
            abs: 1e-14,
            max_steps: 1_000_000,
        };
        let tr = integrate(
            ("pnp equilibrium layer", "s"),
            rhs,
            0.0,
            [u0],
            end,
            &tol,
            |_, _| Ok(Control::Continue),
        )?;
        Ok(s_debye.iter().map(|&s| tr.at(s.max(0.0))[0]).collect())
    }
}
