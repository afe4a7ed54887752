//! The separation constants α̂1, α̂2, α̂3 \[paper Eqs (23)–(26)\].
//!
//! ```text
//! α̂2   = (μ/W)·ln(1 − 1/μ²)                                   (24)
//! α̂3²  = (2θ/L)·ln(4/(a_L·L·θ)),  θ = 1/W                      (25)
//! α̂1²  = K̂ − { (μ²/W²)·ln²(1 − 1/μ²) + (2θ/L)·ln(4/(a_L L θ)) } (23)
//! α̂1² + α̂2² + α̂3² = K̂                                           (26)
//! ```
//!
//! α̂3² < 0 when a_L > 4W/L (≈ 0.857 for Table 1): the z-mode continues to
//! sin/cos ([`Mode::Trigonometric`]). α̂1² < 0 (K̂ small) continues the same way.
//! Eq (26) then holds by construction; the check `eq26_identity` measures it.

use super::hyperbolic::Mode;
use crate::params::{Derived, Params};

/// The three modes of U1 at one value of a_L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wavenumbers {
    /// α̂1² \[1/m²\] (Eq 23).
    pub alpha1_sq: f64,
    /// α̂2 \[1/m\] (Eq 24); negative for every μ > 1.
    pub alpha2: f64,
    /// α̂3² \[1/m²\] (Eq 25).
    pub alpha3_sq: f64,
    /// The x-mode: sinh(α̂1 x) or its continuation.
    pub x: Mode,
    /// The y-mode: sinh/cosh(α̂2 y).
    pub y: Mode,
    /// The z-mode: sinh/cosh(α̂3 z) or sin/cos.
    pub z: Mode,
}

impl Wavenumbers {
    /// α̂'s for attenuation `a_l` ∈ (0, 1].
    ///
    /// ```
    /// use ipmc3d::model::wavenumbers::Wavenumbers;
    /// use ipmc3d::params::Params;
    /// let p = Params::default();
    /// let w = Wavenumbers::new(&p, &p.derived().unwrap(), 0.5);
    /// assert!((w.alpha2 - (-76.276)).abs() < 1e-3); // (2.4/6 mm)·ln(1 − 1/2.4²)
    /// assert!(w.alpha3_sq > 0.0);
    /// ```
    pub fn new(p: &Params, d: &Derived, a_l: f64) -> Self {
        let ln_mu = (1.0 - 1.0 / (p.mu * p.mu)).ln();
        let alpha2 = p.mu / p.w * ln_mu; // Eq (24)
        let alpha3_sq = 2.0 * d.theta / p.l * (4.0 / (a_l * p.l * d.theta)).ln(); // Eq (25)
        let alpha1_sq = d.k_hat - (p.mu * p.mu / (p.w * p.w) * ln_mu * ln_mu + alpha3_sq); // Eq (23)
        Wavenumbers {
            alpha1_sq,
            alpha2,
            alpha3_sq,
            x: Mode::from_square(alpha1_sq, 1.0),
            y: Mode::Hyperbolic(alpha2),
            z: Mode::from_square(alpha3_sq, 1.0),
        }
    }

    /// Relative residual of Eq (26): |α̂1² + α̂2² + α̂3² − K̂| / K̂.
    pub fn eq26_residual(&self, k_hat: f64) -> f64 {
        (self.alpha1_sq + self.alpha2 * self.alpha2 + self.alpha3_sq - k_hat).abs() / k_hat
    }

    /// a_L above which α̂3² < 0: 4W/L (from Eq 25: ln(4W/(a_L L)) < 0).
    pub fn a_l_threshold(p: &Params) -> f64 {
        4.0 * p.w / p.l
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn wavenumbers_eq26_holds_by_construction() {
        let p = Params::default();
        let d = p.derived().unwrap();
        for a_l in [0.1, 0.5, 0.857, 0.95, 1.0] {
            let w = Wavenumbers::new(&p, &d, a_l);
            assert!(w.eq26_residual(d.k_hat) < 1e-15, "a_L = {a_l}");
        }
    }

    #[test]
    fn wavenumbers_alpha3_sign_changes_at_4w_over_l() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let thr = Wavenumbers::a_l_threshold(&p);
        assert_abs_diff_eq!(thr, 24.0 / 28.0, epsilon = 1e-15);
        let below = Wavenumbers::new(&p, &d, thr * 0.99);
        let above = Wavenumbers::new(&p, &d, (thr * 1.01).min(1.0));
        assert!(below.alpha3_sq > 0.0 && matches!(below.z, Mode::Hyperbolic(_)));
        assert!(above.alpha3_sq < 0.0 && matches!(above.z, Mode::Trigonometric(_)));
    }

    #[test]
    fn wavenumbers_table1_alpha1_is_debye() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let w = Wavenumbers::new(&p, &d, 0.5);
        // α̂2² + α̂3² ~ 1e4 1/m² ≪ K̂ = a² ~ 3.4e15: α̂1 = a to 1e-11.
        assert_abs_diff_eq!(w.alpha1_sq.sqrt() / d.a, 1.0, epsilon = 1e-11);
        assert_abs_diff_eq!(w.alpha1_sq.sqrt() * p.h, 5.2e3, epsilon = 50.0);
    }
}
