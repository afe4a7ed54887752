//! Overflow-safe complex hyperbolic ratios for Re β ≥ 0.
//!
//! ```text
//! sinh(βx)/sinh(βh) = e^{β(|x|−h)} · expm1(−2β|x|)/expm1(−2βh) · sgn x     (|x| ≤ h)
//! β coth(βh)        = β (1 + e^{−2βh}) / (−expm1(−2βh))
//! tanh(z)           = −expm1(−2z) / (1 + e^{−2z})
//! ```
//!
//! With Re β ≥ 0 every exponential has modulus ≤ 1, so nothing overflows at
//! a·h ≈ 5.2e3 (Table 1); expm1 keeps relative precision for small |βx|.

use nalgebra::Complex;

/// Complex f64.
pub type C64 = Complex<f64>;

/// Below this |βh| the ratios use their Taylor series.
const SMALL: f64 = 1e-4;

/// e^z − 1 with full relative precision near 0:
/// expm1(a)·cos b − 2 sin²(b/2) + i·e^a sin b.
pub(crate) fn expm1c(z: C64) -> C64 {
    let s = (0.5 * z.im).sin();
    C64::new(
        z.re.exp_m1() * z.im.cos() - 2.0 * s * s,
        z.re.exp() * z.im.sin(),
    )
}

/// sinh(βx)/sinh(βh) for |x| ≤ h, Re β ≥ 0.
pub(crate) fn sinh_ratio(beta: C64, x: f64, h: f64) -> C64 {
    let bh = beta * h;
    if bh.norm() < SMALL {
        let b2 = beta * beta;
        return (b2 * ((x * x - h * h) / 6.0) + 1.0) * (x / h);
    }
    let ax = x.abs();
    if beta.re * (ax - h) < -746.0 {
        // e^{β(|x|−h)} underflows: the ratio is 0 in f64 (the Debye layers at Table 1).
        return C64::default();
    }
    let r = (beta * (ax - h)).exp() * expm1c(beta * (-2.0 * ax)) / expm1c(bh * -2.0);
    if x < 0.0 {
        -r
    } else {
        r
    }
}

/// T(β) = β coth(βh) (→ 1/h + β²h/3 as β → 0), Re β ≥ 0.
pub(crate) fn beta_coth(beta: C64, h: f64) -> C64 {
    let bh = beta * h;
    if bh.norm() < SMALL {
        return beta * beta * (h / 3.0) + 1.0 / h;
    }
    let e = (bh * -2.0).exp();
    beta * (e + 1.0) / (-expm1c(bh * -2.0))
}

/// (h·β coth(βh) − 1)/β² (→ h²/3 as β → 0): ∫₀ʰ x sinh(βx) dx / (h... ) helper
/// of the first x-moment ∫_{−h}^{h} x·sinh(βx)/sinh(βh) dx = 2·this.
pub(crate) fn moment_factor(beta: C64, h: f64) -> C64 {
    let z = beta * h;
    if z.norm() < 1e-2 {
        let z2 = z * z;
        let series =
            C64::new(1.0 / 3.0, 0.0) - z2 / 45.0 + z2 * z2 * (2.0 / 945.0) - z2 * z2 * z2 / 4725.0;
        return series * (h * h);
    }
    (beta_coth(beta, h) * h - 1.0) / (beta * beta)
}

/// tanh(z) for Re z ≥ 0.
pub(crate) fn tanhc(z: C64) -> C64 {
    if z.norm() < SMALL {
        return z - z * z * z / 3.0;
    }
    -expm1c(z * -2.0) / ((z * -2.0).exp() + 1.0)
}

/// cosh(γ(L − z))/cosh(γL) for 0 ≤ z ≤ L, Re γ ≥ 0.
pub(crate) fn cosh_ratio(gamma: C64, z: f64, l: f64) -> C64 {
    (gamma * -z).exp() * ((gamma * (-2.0 * (l - z))).exp() + 1.0)
        / ((gamma * (-2.0 * l)).exp() + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// The ratio forms agree with the naive formulas where those do not overflow.
    #[test]
    fn ratios_match_naive_moderate_arguments() {
        let h = 1.3;
        for beta in [
            C64::new(0.7, 0.2),
            C64::new(3.0, -5.0),
            C64::new(1e-6, 2e-6),
            C64::new(0.0, 1.1),
        ] {
            for x in [-1.3, -0.4, 0.0, 0.9, 1.3] {
                let naive = (beta * x).sinh() / (beta * h).sinh();
                assert!(
                    (sinh_ratio(beta, x, h) - naive).norm()
                        <= 1e-12 * naive.norm().max(1e-300) + 1e-15,
                    "{beta} {x}"
                );
            }
            let naive = beta / (beta * h).tanh();
            assert!((beta_coth(beta, h) - naive).norm() <= 1e-10 * naive.norm());
            // The naive form cancels for small βh; there the series must give h²/3.
            if (beta * h).norm() > 0.1 {
                let naive_m = (naive * h - 1.0) / (beta * beta);
                assert!((moment_factor(beta, h) - naive_m).norm() <= 1e-12 * naive_m.norm());
            } else {
                assert!((moment_factor(beta, h) - h * h / 3.0).norm() <= 1e-10 * h * h);
            }
            let naive_t = (beta * h).tanh();
            assert!((tanhc(beta * h) - naive_t).norm() <= 1e-12 * naive_t.norm());
            let naive_c = (beta * (h - 0.5)).cosh() / (beta * h).cosh();
            assert!((cosh_ratio(beta, 0.5, h) - naive_c).norm() <= 1e-12 * naive_c.norm());
        }
    }

    /// a·h ≈ 5.2e3 (Table 1) and beyond: finite, and the layer decay e^{−1} one Debye length in.
    #[test]
    fn ratios_finite_at_table1_scale() {
        let (a, h) = (5.85e7, 88.9e-6);
        let beta = C64::new(a, 0.0) * C64::new(1.0, 0.3).sqrt();
        let r = sinh_ratio(C64::new(a, 0.0), h - 1.0 / a, h);
        assert_abs_diff_eq!(r.re, (-1.0f64).exp(), epsilon = 1e-12);
        for x in [-h, -0.5 * h, 0.0, h] {
            assert!(sinh_ratio(beta * 1e3, x, h).norm().is_finite());
        }
        assert!(beta_coth(beta * 1e3, h).norm().is_finite());
        assert!(moment_factor(beta, h).norm().is_finite());
    }
}
