//! The closed-form model assembled: φ, ψ = ∇²φ, ρ, C⁺ \[paper Eqs (15), (20), (40)\].
//!
//! ```text
//! φ  = k1·e^{−λt}·[U1(x,y,z,t) + U2(x,y,z)]        (20)
//! ρ  = −κe ∇²φ                                     (15)
//! C⁺ = C⁻ − (κe/F) ∇²φ                              (40)
//! ```
//!
//! U1 depends on t through V_I(t) and a_L(V_I(t)); U2 does not. ∇²U1 = K̂U1
//! (Eq 26) and ∇²U2 come from analytic derivatives.

use ndarray::Array3;
use serde::{Deserialize, Serialize};

use super::coefficients::{CoefficientReading, Coefficients};
use super::printed_moment::Eq53Reading;
use super::psi::PsiReading;
use super::reading::{StressReading, ZFactorReading};
use super::series::{SeriesQuantity, U2Series};
use super::u1::U1;
use crate::error::{finite, Result};
use crate::field::{Field, Point};
use crate::params::{Derived, Params};
use crate::signal::VoltageInput;

/// Which reading of each ambiguous formula the model uses. Defaults: as printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(default, deny_unknown_fields)]
pub struct ModelOptions {
    /// The z-factor of Eq (21).
    pub z_factor: ZFactorReading,
    /// The coefficients a_mnp of Eq (27).
    pub coefficients: CoefficientReading,
    /// The γ3 term of Ψ, Eq (29).
    pub psi: PsiReading,
    /// The k1·e^{−λt} factor of Eq (41).
    pub stress: StressReading,
    /// The x-factor of Eq (53).
    pub eq53: Eq53Reading,
}

/// The model's fields at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelValue {
    /// φ \[V\] (Eq 20).
    pub phi: f64,
    /// ∇φ \[V/m\].
    pub grad_phi: [f64; 3],
    /// ψ = ∇²φ \[V/m²\].
    pub psi: f64,
    /// ∇ψ \[V/m³\].
    pub grad_psi: [f64; 3],
    /// ρ = −κe ψ \[C/m³\] (Eq 15).
    pub rho: f64,
    /// C⁺ = C⁻ − (κe/F)ψ \[mol/m³\] (Eq 40).
    pub c_plus: f64,
}

/// The residual of Eq (16) at a point, with the size of its terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq16Residual {
    /// ∂tψ − d∇²ψ + Kψ \[V/(m²·s)\].
    pub residual: f64,
    /// |∂tψ| + d|∇²ψ| + K|ψ|: the residual is small when ≪ this.
    pub scale: f64,
}

/// The closed-form model at given parameters, input and readings.
#[derive(Debug, Clone)]
pub struct Model {
    p: Params,
    d: Derived,
    input: VoltageInput,
    opts: ModelOptions,
    u2: U2Series,
}

impl Model {
    /// Validates `p` and `input` and builds the series coefficients.
    ///
    /// Fails early when a reading has no real value for the signal's
    /// voltages (U1 is built at V = 0 and at ±peak).
    ///
    /// ```
    /// use ipmc3d::field::Point;
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let m = Model::new(&p, VoltageInput::Constant { value: 2.0 }, ModelOptions::default()).unwrap();
    /// // Electrode at the clamp, printed z-factor: φ(h, W/2, 0) = V/2·Y(W/2)·c3.
    /// let v = m.eval(Point::new(p.h, 0.5 * p.w, 0.0, 0.0)).unwrap();
    /// assert!(v.phi.is_finite() && v.rho.is_finite());
    /// ```
    pub fn new(p: &Params, input: VoltageInput, opts: ModelOptions) -> Result<Self> {
        let d = p.derived()?;
        input.validate()?;
        for v in [0.0, input.peak(), -input.peak()] {
            U1::new(p, &d, opts.z_factor, v)?;
        }
        let coef = Coefficients::new(p, &d, opts.coefficients, opts.psi)?;
        Ok(Model {
            p: p.clone(),
            d,
            input,
            opts,
            u2: U2Series::new(coef),
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &Params {
        &self.p
    }

    /// Derived constants in use.
    pub fn derived(&self) -> &Derived {
        &self.d
    }

    /// Readings in use.
    pub fn options(&self) -> &ModelOptions {
        &self.opts
    }

    /// The input signal.
    pub fn input(&self) -> &VoltageInput {
        &self.input
    }

    /// The U2 series.
    pub fn series(&self) -> &U2Series {
        &self.u2
    }

    /// k1·e^{−λt} of Eq (20).
    pub fn time_factor(&self, t: f64) -> f64 {
        self.p.k1 * (-self.d.lambda * t).exp()
    }

    /// U1 at time t (V_I(t), a_L(V_I(t))).
    pub fn u1(&self, t: f64) -> Result<U1> {
        U1::new(&self.p, &self.d, self.opts.z_factor, self.input.at(t))
    }

    /// φ, ψ, ρ, C⁺ at a point.
    pub fn eval(&self, pt: Point) -> Result<ModelValue> {
        let a = self.u1(pt.t)?.eval(pt.x, pt.y, pt.z)?;
        let b = self.u2.point(pt.x, pt.y, pt.z)?;
        let s = self.time_factor(pt.t);
        let psi = s * (a.laplacian + b.laplacian);
        let add =
            |u: [f64; 3], v: [f64; 3]| [s * (u[0] + v[0]), s * (u[1] + v[1]), s * (u[2] + v[2])];
        Ok(ModelValue {
            phi: finite("model", "phi", s * (a.value + b.value))?, // Eq (20)
            grad_phi: add(a.grad, b.grad),
            psi: finite("model", "psi", psi)?,
            grad_psi: add(a.grad_laplacian, b.grad_laplacian),
            rho: -self.p.kappa_e * psi, // Eq (15)
            c_plus: self.p.c_minus - self.p.kappa_e / self.p.faraday * psi, // Eq (40)
        })
    }

    /// φ (or ψ) on the tensor grid xs × ys × zs at time t.
    pub fn grid(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        t: f64,
        laplacian: bool,
    ) -> Result<Array3<f64>> {
        let u1 = self.u1(t)?;
        let [fx, fy, fz] = u1.factor_tables(xs, ys, zs)?;
        let q = if laplacian {
            SeriesQuantity::Laplacian
        } else {
            SeriesQuantity::Value
        };
        let mut out = self.u2.grid(xs, ys, zs, q)?;
        let s = self.time_factor(t);
        let k1 = if laplacian {
            u1.laplacian_eigenvalue()
        } else {
            1.0
        };
        let half_v = 0.5 * self.input.at(t);
        for ((i, j, k), v) in out.indexed_iter_mut() {
            *v = s * (*v + k1 * half_v * fx[i] * fy[j] * fz[k]);
        }
        if let Some(bad) = out.iter().find(|v| !v.is_finite()) {
            finite("model.grid", if laplacian { "psi" } else { "phi" }, *bad)?;
        }
        Ok(out)
    }

    /// ∇⁴U2 = Σ a_mnp |k|⁴ Ξ at a point (O(N³)).
    fn bilaplacian_u2(&self, x: f64, y: f64, z: f64) -> f64 {
        let coef = self.u2.coefficients();
        let [bx, by, bz] = coef.bases();
        let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
        let xv: Vec<f64> = (0..bx.len()).map(|m| bx.derivative(m, x, 0)).collect();
        let yv: Vec<f64> = (0..by.len()).map(|n| by.derivative(n, y, 0)).collect();
        let zv: Vec<f64> = (0..bz.len()).map(|p| bz.derivative(p, z, 0)).collect();
        let mut sum = 0.0;
        for ((m, n, p), a) in coef.a().indexed_iter() {
            let k2 = kx[m] * kx[m] + ky[n] * ky[n] + kz[p] * kz[p];
            sum += a * k2 * k2 * xv[m] * yv[n] * zv[p];
        }
        sum
    }

    /// The residual of Eq (16) for φ of Eq (20) at a point.
    ///
    /// ∂tψ = −λψ + k1e^{−λt}·K̂·∂tU1 with ∂tU1 = V̇·∂U1/∂V (central
    /// difference in V, exact when a_L is constant since U1 ∝ V then);
    /// ∇²ψ = k1e^{−λt}(K̂²U1 + ∇⁴U2).
    pub fn eq16_residual(&self, pt: Point) -> Result<Eq16Residual> {
        let v = self.input.at(pt.t);
        let u1 = self.u1(pt.t)?;
        let k_eff = u1.laplacian_eigenvalue();
        let a = u1.eval(pt.x, pt.y, pt.z)?;
        let b = self.u2.point(pt.x, pt.y, pt.z)?;
        let dv = 1e-6 * (1.0 + v.abs());
        let up = U1::new(&self.p, &self.d, self.opts.z_factor, v + dv)?.eval(pt.x, pt.y, pt.z)?;
        let dn = U1::new(&self.p, &self.d, self.opts.z_factor, v - dv)?.eval(pt.x, pt.y, pt.z)?;
        let du1_dt = self.input.derivative(pt.t) * (up.value - dn.value) / (2.0 * dv);
        let s = self.time_factor(pt.t);
        let psi = s * (a.laplacian + b.laplacian);
        let psi_t = -self.d.lambda * psi + s * k_eff * du1_dt;
        let lap_psi = s * (k_eff * a.laplacian + self.bilaplacian_u2(pt.x, pt.y, pt.z));
        let (d, k) = (self.p.d, self.d.k);
        let residual = psi_t - d * lap_psi + k * psi; // Eq (16)
        Ok(Eq16Residual {
            residual: finite("model.eq16", "residual", residual)?,
            scale: psi_t.abs() + d * lap_psi.abs() + k * psi.abs(),
        })
    }
}

/// The model as boundary and initial data for the FD verification family.
/// A domain error cannot occur after [`Model::new`] succeeded for a constant
/// a_L; for a voltage-dependent a_L it is returned as the typed error of
/// [`Model::eval`].
impl Field for Model {
    fn phi(&self, p: Point) -> Result<f64> {
        self.eval(p).map(|v| v.phi)
    }

    fn psi(&self, p: Point) -> Result<f64> {
        self.eval(p).map(|v| v.psi)
    }
}
