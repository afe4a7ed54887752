//! Nondimensional scales and the vertex-centred finite-volume mesh.
//!
//! ```text
//! ξ = a·x,   c = C⁺/C⁻,   ϕ = φ/(RT/F),   τ = K·t,   q = q₀·q̃,  q₀ = κe·a·RT/F
//! ```
//!
//! With a² = F²C⁻/(RTκe) \[paper Eq (18), ΔV = 0\] and K = d·a² \[paper Eq (14)\]
//! the problem reads ∂τc = ∂ξ(∂ξc + c∂ξϕ), −∂ξ²ϕ = c − 1 on ξ ∈ \[−a·h, a·h\].

use crate::error::{Error, Result};
use crate::mesh::Axis;
use crate::params::Params;

/// Physical scales of the cation-only PNP problem (Table 1 by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Inverse Debye length a \[1/m\] \[paper Eq (18)\].
    pub a: f64,
    /// K = d·a² \[1/s\] \[paper Eq (14)\].
    pub k: f64,
    /// Thermal voltage RT/F \[V\].
    pub thermal_voltage: f64,
    /// Anion (fixed) concentration C⁻ \[mol/m³\].
    pub c_minus: f64,
    /// Charge-per-area scale q₀ = κe·a·RT/F \[C/m²\].
    pub q0: f64,
    /// Charge-density scale F·C⁻ \[C/m³\].
    pub rho0: f64,
    /// Half-thickness h \[m\].
    pub h: f64,
    /// Width W \[m\].
    pub w: f64,
    /// Length L \[m\].
    pub l: f64,
    /// Permittivity κe \[F/m\].
    pub kappa_e: f64,
}

impl Scales {
    /// The scales of `p`. Refused unless ΔV = 0 (the cation-only problem: cations mobile, anions fixed).
    pub fn new(p: &Params) -> Result<Scales> {
        p.validate()?;
        if p.delta_v != 0.0 {
            return Err(Error::invalid(
                "delta_v",
                p.delta_v,
                "0 for the PNP model (no volume term)",
            ));
        }
        let dv = p.derived()?;
        let thermal_voltage = p.gas_constant * p.temperature / p.faraday;
        Ok(Scales {
            a: dv.a,
            k: dv.k,
            thermal_voltage,
            c_minus: p.c_minus,
            q0: p.kappa_e * dv.a * thermal_voltage,
            rho0: p.faraday * p.c_minus,
            h: p.h,
            w: p.w,
            l: p.l,
            kappa_e: p.kappa_e,
        })
    }

    /// Half-width a·h of the nondimensional domain.
    pub(crate) fn half_width(&self) -> f64 {
        self.a * self.h
    }
}

/// The nondimensional mesh: nodes ξᵢ, cell widths Δᵢ = ξᵢ₊₁ − ξᵢ and
/// dual-cell (vertex) volumes Vᵢ = (Δᵢ₋₁ + Δᵢ)/2 (half cells at the electrodes).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    pub(crate) xi: Vec<f64>,
    pub(crate) dx: Vec<f64>,
    pub(crate) vol: Vec<f64>,
}

impl Mesh {
    /// From nondimensional nodes (strictly increasing, ≥ 4).
    pub(crate) fn from_nodes(xi: Vec<f64>) -> Mesh {
        let n = xi.len() - 1;
        let dx: Vec<f64> = xi.windows(2).map(|w| w[1] - w[0]).collect();
        let vol = (0..=n)
            .map(|i| 0.5 * (if i > 0 { dx[i - 1] } else { 0.0 } + if i < n { dx[i] } else { 0.0 }))
            .collect();
        Mesh { xi, dx, vol }
    }

    /// The mesh of an x-axis spanning \[−h, h\] (relative 1e-12), scaled by a.
    pub fn from_axis(axis: &Axis, s: &Scales) -> Result<Mesh> {
        let n = axis.nodes();
        let tol = 1e-12 * s.h;
        if (n[0] + s.h).abs() > tol || (n[n.len() - 1] - s.h).abs() > tol {
            return Err(Error::invalid(
                "pnp.axis",
                format!("[{:e}, {:e}]", n[0], n[n.len() - 1]),
                &format!("the thickness [−h, h] = [{:e}, {:e}]", -s.h, s.h),
            ));
        }
        Ok(Mesh::from_nodes(n.iter().map(|x| x * s.a).collect()))
    }

    /// Number of nodes n + 1.
    pub fn len(&self) -> usize {
        self.xi.len()
    }

    /// Always false (a mesh has ≥ 4 nodes).
    pub fn is_empty(&self) -> bool {
        self.xi.is_empty()
    }

    /// Nondimensional nodes ξᵢ.
    pub fn nodes(&self) -> &[f64] {
        &self.xi
    }

    /// Dual-cell volumes Vᵢ (trapezoid weights).
    pub fn volumes(&self) -> &[f64] {
        &self.vol
    }

    /// Σ Vᵢ uᵢ: the trapezoid integral of the nodal values `u`.
    pub fn integral(&self, u: &[f64]) -> f64 {
        self.vol.iter().zip(u).map(|(v, u)| v * u).sum()
    }
}
