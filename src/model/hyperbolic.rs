//! Separable 1D modes sinh/cosh — and their continuation sin/cos — in
//! overflow-safe ratio form.
//!
//! U1 of \[paper Eq (21)\] is a product of 1D factors s(αx)/s(αh), built from
//! sinh and cosh. For Table 1, α̂1·h ≈ 5.2e3: sinh(α̂1 h) overflows f64 (limit
//! ≈ 710), so every factor is evaluated as a *ratio*
//!
//! ```text
//! sinh(u)/sinh(v) = sgn(u)·e^{|u|−v}·expm1(−2|u|)/expm1(−2v)
//! cosh(u)/sinh(v) =        e^{|u|−v}·(1 + e^{−2|u|})/(−expm1(−2v))     (|u| ≤ v)
//! ```
//!
//! which is exact in exact arithmetic, has no overflow for any v, and keeps
//! full relative precision for small arguments (expm1). When the separation
//! constant is negative (α̂3² < 0 of \[paper Eq (25)\] for a_L > 4W/L) the
//! mode continues to sin/cos; at zero it is linear.

use crate::error::{Error, Result};

/// A 1D separable mode with second-derivative eigenvalue `sq`:
/// s″ = sq·s, c″ = sq·c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// sq = α² > 0: s = sinh(αu), c = cosh(αu). α may be negative.
    Hyperbolic(f64),
    /// sq = −β² < 0: s = sin(βu), c = cos(βu).
    Trigonometric(f64),
    /// sq = 0: s = u, c = 1.
    Linear,
}

impl Mode {
    /// The mode for separation constant `sq` = α² (may be negative or zero),
    /// keeping the sign convention of `alpha_sign` for the hyperbolic case.
    pub(crate) fn from_square(sq: f64, alpha_sign: f64) -> Mode {
        if sq > 0.0 {
            Mode::Hyperbolic(sq.sqrt().copysign(alpha_sign))
        } else if sq < 0.0 {
            Mode::Trigonometric((-sq).sqrt())
        } else {
            Mode::Linear
        }
    }

    /// The second-derivative eigenvalue: α², −β² or 0.
    pub fn square(&self) -> f64 {
        match *self {
            Mode::Hyperbolic(a) => a * a,
            Mode::Trigonometric(b) => -b * b,
            Mode::Linear => 0.0,
        }
    }

    /// s(u)/s(v) and c(u)/s(v) with their u-derivatives, for |u| ≤ |v|, v ≠ 0.
    ///
    /// Returns `(s(u)/s(v), c(u)/s(v))`; the derivatives follow from
    /// s′ = k·c, c′ = k′·s with [`Mode::slope`].
    ///
    /// Fails with a [`Error::Domain`] when s(v) = 0 (a trigonometric mode at
    /// a node, or v = 0), naming `equation`.
    ///
    /// ```
    /// use ipmc3d::model::hyperbolic::Mode;
    /// // Table 1: α̂1·h ≈ 5.2e3 — sinh overflows, the ratio does not.
    /// let m = Mode::Hyperbolic(5.85e7);
    /// let h = 88.9e-6;
    /// let (s, _c) = m.ratios(h - 1.0 / 5.85e7, h, "21").unwrap();
    /// assert!((s - (-1.0f64).exp()).abs() < 1e-12);
    /// ```
    pub fn ratios(&self, u: f64, v: f64, equation: &str) -> Result<(f64, f64)> {
        match *self {
            Mode::Hyperbolic(a) => {
                let (ua, va) = (a.abs() * u, a.abs() * v);
                if va == 0.0 {
                    return Err(Error::domain(equation, "sinh(α·v) = 0", va));
                }
                let (au, vv) = (ua.abs(), va.abs());
                let scale = (au - vv).exp() / (-(-2.0 * vv).exp_m1());
                let s = (-(-2.0 * au).exp_m1()) * scale * ua.signum() * va.signum();
                let c = (1.0 + (-2.0 * au).exp()) * scale * va.signum();
                // sinh(αu)/sinh(αv) is even in the sign of α; cosh/sinh is odd.
                Ok((s, c * a.signum()))
            }
            Mode::Trigonometric(b) => {
                let sv = (b * v).sin();
                if sv.abs() <= 1e-12 * (b * v).abs().max(1.0) {
                    return Err(Error::domain(
                        equation,
                        format!("continued mode sin(β·v) = 0 at β = {b:e} 1/m, v = {v:e} m"),
                        sv,
                    ));
                }
                Ok(((b * u).sin() / sv, (b * u).cos() / sv))
            }
            Mode::Linear => {
                if v == 0.0 {
                    return Err(Error::domain(equation, "linear mode with v = 0", v));
                }
                Ok((u / v, 1.0 / v))
            }
        }
    }

    /// `(k_s, k_c)` with s′ = k_s·c and c′ = k_c·s:
    /// (α, α) hyperbolic, (β, −β) trigonometric, (1, 0) linear.
    pub fn slope(&self) -> (f64, f64) {
        match *self {
            Mode::Hyperbolic(a) => (a, a),
            Mode::Trigonometric(b) => (b, -b),
            Mode::Linear => (1.0, 0.0),
        }
    }

    /// s(u) evaluated directly: sinh(αu), sin(βu) or u. Overflows (to ±inf)
    /// only for |αu| > 710; callers check finiteness.
    pub fn s(&self, u: f64) -> f64 {
        match *self {
            Mode::Hyperbolic(a) => (a * u).sinh(),
            Mode::Trigonometric(b) => (b * u).sin(),
            Mode::Linear => u,
        }
    }

    /// c(u) evaluated directly: cosh(αu), cos(βu) or 1.
    pub fn c(&self, u: f64) -> f64 {
        match *self {
            Mode::Hyperbolic(a) => (a * u).cosh(),
            Mode::Trigonometric(b) => (b * u).cos(),
            Mode::Linear => 1.0,
        }
    }

    /// 1/s(v): csch(αv) = 2e^{−|αv|}/(1 − e^{−2|αv|})·sgn, 1/sin(βv) or 1/v — overflow-safe.
    pub(crate) fn inv_s(&self, v: f64, equation: &str) -> Result<f64> {
        Ok(self.ratios(0.0, v, equation)?.1) // c(0) = 1
    }

    /// c(v)/s(v): coth(αv), cot(βv) or 1/v — overflow-safe for any v ≠ 0.
    pub(crate) fn c_over_s(&self, v: f64, equation: &str) -> Result<f64> {
        Ok(self.ratios(v, v, equation)?.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn ratios_match_direct_where_f64_works() {
        for &a in &[1e-3, 0.7, 3.0, -2.0, 40.0] {
            let m = Mode::Hyperbolic(a);
            for &v in &[0.5, 1.0, 10.0] {
                for &f in &[-1.0, -0.3, 0.0, 1e-9, 0.5, 1.0] {
                    let u = f * v;
                    let (s, c) = m.ratios(u, v, "t").unwrap();
                    let s_ref = (a * u).sinh() / (a * v).sinh();
                    let c_ref = (a * u).cosh() / (a * v).sinh();
                    assert!(
                        (s - s_ref).abs() <= 1e-13 * s_ref.abs().max(1e-300),
                        "{a} {v} {u}"
                    );
                    assert!((c - c_ref).abs() <= 1e-13 * c_ref.abs(), "{a} {v} {u}");
                }
            }
        }
    }

    /// At α·v = 5.2e3 (Table 1) direct evaluation overflows; compare with the
    /// log-space form ln(sinh u/sinh v) = (u − v) + ln(1 − e^{−2u}) − ln(1 − e^{−2v}).
    #[test]
    fn ratios_finite_and_exact_at_table1_stiffness() {
        let a = 5.85e7;
        let h = 88.9e-6;
        let m = Mode::Hyperbolic(a);
        for &depth in &[0.0, 0.5, 1.0, 10.0, 100.0, 700.0, 5000.0] {
            let u = h - depth / a;
            let (s, c) = m.ratios(u, h, "t").unwrap();
            let (au, av) = (a * u, a * h);
            let ln_s = (au - av) + (-(-2.0 * au).exp_m1()).ln() - (-(-2.0 * av).exp_m1()).ln();
            let ln_c = (au - av) + (1.0 + (-2.0 * au).exp()).ln() - (-(-2.0 * av).exp_m1()).ln();
            assert!(s.is_finite() && c.is_finite());
            if ln_s > -700.0 {
                assert!((s.ln() - ln_s).abs() < 1e-12, "depth {depth}");
                assert!((c.ln() - ln_c).abs() < 1e-12, "depth {depth}");
            }
        }
        // Centre of the strip: e^{−5200} underflows to 0, never NaN.
        let (s0, c0) = m.ratios(0.0, h, "t").unwrap();
        assert_eq!(s0, 0.0);
        assert!(c0 >= 0.0 && c0.is_finite());
    }

    #[test]
    fn trigonometric_and_linear_modes() {
        let m = Mode::from_square(-4.0, 1.0);
        assert_eq!(m, Mode::Trigonometric(2.0));
        let (s, c) = m.ratios(0.3, 0.7, "25").unwrap();
        assert_abs_diff_eq!(s, 0.6f64.sin() / 1.4f64.sin(), epsilon = 1e-15);
        assert_abs_diff_eq!(c, 0.6f64.cos() / 1.4f64.sin(), epsilon = 1e-15);
        let err = Mode::Trigonometric(std::f64::consts::PI)
            .ratios(0.2, 1.0, "25")
            .unwrap_err();
        assert!(err.to_string().contains("Eq (25)"), "{err}");
        assert_eq!(
            Mode::from_square(0.0, 1.0).ratios(0.25, 0.5, "t").unwrap(),
            (0.5, 2.0)
        );
    }
}
