//! The bending moment from the stress, \[paper Eq (51)\], by two independent routes.
//!
//! ```text
//! M_zy(z, t) = ∫_0^W ∫_{−h}^{+h} x·σ_zz(x, y, z, t) dx dy      (51)
//! ```
//!
//! 1. [`Model::moment_quadrature`]: composite Gauss–Legendre over the cross
//!    section, panels graded toward x = ±h on the Debye scale 1/α̂1, σ from the
//!    point evaluator.
//! 2. [`Model::moment_separable`]: σ is a sum of separable products, so Eq (51)
//!    is a sum of products of exact 1D integrals. Of the r_M, r_ew, r_el terms only
//!    r_el survives: ∫x·∂xX dx = 0 for odd X, and ∫∂yY dy = Y(W) − Y(0) = 0 for
//!    the U1 and U2 y-factors alike.
//!
//! The two agree to quadrature accuracy (tested); route 2 is what the beam uses.

use super::basis::SineBasis;
use super::potential::Model;
use super::reading::StressReading;
use crate::error::{finite, Result};
use crate::field::Point;
use crate::quadrature::Rule;

impl Model {
    /// The prefactor of σ: −κeσ0/(F r̂), times k1e^{−λt} for the Eq-39 reading.
    fn sigma_prefactor(&self, t: f64) -> f64 {
        let p = self.params();
        let pre = -p.kappa_e * p.sigma_0 / (p.faraday * self.derived().r_hat);
        match self.options().stress {
            StressReading::Printed => pre,
            StressReading::FromEq39 => pre * self.time_factor(t),
        }
    }

    /// Eq (51) by composite Gauss–Legendre quadrature with `per_panel` points
    /// per panel (16 gives ≲ 1e-12 relative on the Debye layer).
    pub fn moment_quadrature(&self, z: f64, t: f64, per_panel: usize) -> Result<f64> {
        let p = self.params();
        let a1_sq = self.u1(t)?.wavenumbers().alpha1_sq.abs();
        let scale = (1.0 / a1_sq.sqrt()).min(p.h);
        let rx = Rule::graded_both_ends(-p.h, p.h, scale, per_panel);
        let panels_y = (p.harmonics / 4).max(2);
        let ry = Rule::composite(0.0, p.w, panels_y, per_panel);
        let mut total = 0.0;
        for (&y, &wy) in ry.nodes.iter().zip(&ry.weights) {
            for (&x, &wx) in rx.nodes.iter().zip(&rx.weights) {
                total += wx * wy * x * self.sigma(Point::new(x, y, z, t))?; // Eq (51)
            }
        }
        finite("model.moment", "M_zy (Eq 51, quadrature)", total)
    }

    /// Eq (51) exactly, from separable 1D integrals.
    ///
    /// ```
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let m = Model::new(&p, VoltageInput::Constant { value: 2.3 }, ModelOptions::default()).unwrap();
    /// let exact = m.moment_separable(0.01, 0.0).unwrap();
    /// let quad = m.moment_quadrature(0.01, 0.0, 16).unwrap();
    /// assert!((exact - quad).abs() < 1e-10 * exact.abs());
    /// ```
    pub fn moment_separable(&self, z: f64, t: f64) -> Result<f64> {
        let m = self.moment_u1(z, t)? + self.moment_u2(z, t)?;
        finite("model.moment", "M_zy (Eq 51, separable)", m)
    }

    /// The U1 part of Eq (51), exactly.
    pub fn moment_u1(&self, z: f64, t: f64) -> Result<f64> {
        let p = self.params();
        let u1 = self.u1(t)?;
        let k_u1 = match self.options().stress {
            StressReading::Printed => self.derived().k_hat,
            StressReading::FromEq39 => u1.laplacian_eigenvalue(),
        };
        let dz = u1.z_factor(z)?.1;
        let u1_part =
            k_u1 * 0.5 * self.input().at(t) * u1.x_moment_integral()? * u1.y_integral() * dz;
        let m = self.sigma_prefactor(t) * p.r_el * u1_part;
        finite("model.moment", "M_zy of U1 (Eq 51, separable)", m)
    }

    /// The bending moment of the charge-eigenstress coupling σ = α0·ρ
    /// (Nemat-Nasser & Li 2000; Chen & Tan 2008), M = α0 ∬ x ρ dA over the
    /// section, ρ = −κe∇²φ of Eq (15), exactly: ∇²U1 = K̂U1 and ∇²Ξ = −|k|²Ξ
    /// make it a sum of products of 1D integrals,
    /// M = −α0κe·k1e^{−λt}·\[K̂(V_I/2)∫xX∫Y·Z(z) − Σ|k|²a_mnp∫xX_m∫Y_n·Z_p(z)\].
    ///
    /// `alpha0` \[Pa·m³/C\] has no default: the caller must give it (finite).
    pub fn moment_charge_eigenstress(&self, z: f64, t: f64, alpha0: f64) -> Result<f64> {
        if !alpha0.is_finite() {
            return Err(crate::error::Error::invalid(
                "alpha0",
                alpha0,
                "finite Pa·m³/C (required: no default value is taken from the literature)",
            ));
        }
        let u1 = self.u1(t)?;
        let zf = u1.z_factor(z)?.0;
        let u1_part = u1.laplacian_eigenvalue()
            * 0.5
            * self.input().at(t)
            * u1.x_moment_integral()?
            * u1.y_integral()
            * zf;
        let coef = self.series().coefficients();
        let [bx, by, bz] = coef.bases();
        let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
        let (mx, iy) = cross_section_moments(bx, by);
        let zv: Vec<f64> = (0..bz.len()).map(|q| bz.derivative(q, z, 0)).collect();
        let mut u2_part = 0.0;
        for ((m, n, q), a) in coef.a().indexed_iter() {
            let k2 = kx[m] * kx[m] + ky[n] * ky[n] + kz[q] * kz[q];
            u2_part -= k2 * a * mx[m] * iy[n] * zv[q];
        }
        let m = -alpha0 * self.params().kappa_e * self.time_factor(t) * (u1_part + u2_part);
        finite("model.moment", "M_zy (charge eigenstress)", m)
    }

    /// The U2 part of Eq (51), exactly, for any x-basis: with
    /// ∇²Ξ = −|k|²Ξ, the r_el term is Σ −|k|² a_mnp ∫xX_m ∫Y_n Z′_p(z) and the
    /// r_M term Σ −|k|² a_mnp ∫xX′_m ∫Y_n Z_p(z), where
    /// ∫xX′ dx = h(X(h) + X(−h)) − ∫X dx: zero for the paper's odd X_m, −∫X_m dx
    /// for the complete basis (its cosines are even). The r_ew term vanishes,
    /// ∫Y′_n dy = Y_n(W) − Y_n(0) = 0.
    pub fn moment_u2(&self, z: f64, t: f64) -> Result<f64> {
        let p = self.params();
        let h = p.h;
        let coef = self.series().coefficients();
        let [bx, by, bz] = coef.bases();
        let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
        let (mx, iy) = cross_section_moments(bx, by);
        let mdx: Vec<f64> = (0..bx.len())
            .map(|m| {
                h * (bx.derivative(m, h, 0) + bx.derivative(m, -h, 0))
                    - bx.moment(m, 0).unwrap_or(0.0)
            })
            .collect();
        let zp: Vec<f64> = (0..bz.len()).map(|q| bz.derivative(q, z, 1)).collect();
        let zv: Vec<f64> = (0..bz.len()).map(|q| bz.derivative(q, z, 0)).collect();
        let (mut el, mut rm) = (0.0, 0.0);
        for ((m, n, q), a) in coef.a().indexed_iter() {
            let k2 = kx[m] * kx[m] + ky[n] * ky[n] + kz[q] * kz[q];
            el -= k2 * a * mx[m] * iy[n] * zp[q];
            rm -= k2 * a * mdx[m] * iy[n] * zv[q];
        }
        let m = self.sigma_prefactor(t) * (p.r_el * el + p.r_m * rm);
        finite("model.moment", "M_zy of U2 (Eq 51, separable)", m)
    }
}

/// ∫x·X_m dx over [−h, h] and ∫Y_n dy over [0, W] of the series bases (0
/// where a basis has no closed-form moment): the cross-section integrals
/// every U2 term of Eq (51) needs.
fn cross_section_moments(bx: &SineBasis, by: &SineBasis) -> (Vec<f64>, Vec<f64>) {
    let mx = (0..bx.len())
        .map(|m| bx.moment(m, 1).unwrap_or(0.0))
        .collect();
    let iy = (0..by.len())
        .map(|n| by.moment(n, 0).unwrap_or(0.0))
        .collect();
    (mx, iy)
}

#[cfg(test)]
mod tests {
    use crate::model::potential::{Model, ModelOptions};
    use crate::model::reading::ZFactorReading;
    use crate::params::Params;
    use crate::signal::VoltageInput;

    /// The quadrature and the exact separable route agree with a non-zero U2.
    #[test]
    fn moment_routes_agree_with_series() {
        let mut p = Params {
            harmonics: 6,
            ..Params::default()
        };
        p.upsilon[0] = 50.0; // Ψ = 50 V/m · x
        p.upsilon[4] = 1e3; // + 1e3 V/m² · xz
        p.upsilon[7] = 0.5; // + 0.5 V: even in x, seen only by the complete x-basis
        let corrected = ModelOptions::corrected();
        for (z_factor, coefficients) in [
            (
                ZFactorReading::Printed,
                ModelOptions::default().coefficients,
            ),
            (
                ZFactorReading::CornerConsistent,
                ModelOptions::default().coefficients,
            ),
            // the complete x-basis: even cosines bring the r_M term
            (ZFactorReading::CornerConsistent, corrected.coefficients),
        ] {
            let opts = ModelOptions {
                z_factor,
                coefficients,
                ..ModelOptions::default()
            };
            let m = Model::new(&p, VoltageInput::Constant { value: 2.3 }, opts).unwrap();
            for z in [0.002, 0.014, 0.027] {
                let exact = m.moment_separable(z, 0.0).unwrap();
                let quad = m.moment_quadrature(z, 0.0, 16).unwrap();
                assert!(
                    (exact - quad).abs() < 1e-9 * exact.abs(),
                    "z = {z}: {exact} vs {quad}"
                );
            }
        }
    }
}
