//! The Bernoulli function of the Scharfetter–Gummel flux \[ScharfetterGummel1969\].
//!
//! ```text
//! B(x) = x/(eˣ − 1),     B(−x) = B(x) + x,     B′(x) = B(x)(1 − B(x) − x)/x
//! ```
//!
//! Evaluated with `exp_m1` (no cancellation for small |x|), the Taylor series
//! (Bernoulli numbers) near 0 for B′, and the exact limits B → 0, B → −x for
//! large |x| (no overflow: `exp_m1(800) = inf` gives B = 0).

/// B(x) = x/(eˣ − 1), B(0) = 1.
///
/// ```
/// use ipmc3d::pnp::bernoulli;
/// assert_eq!(bernoulli(0.0), 1.0);
/// assert!((bernoulli(-800.0) - 800.0).abs() < 1e-12);
/// assert_eq!(bernoulli(800.0), 0.0);
/// ```
pub fn bernoulli(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0 - 0.5 * x
    } else {
        x / x.exp_m1()
    }
}

/// B′(x) = dB/dx; −1/2 at 0.
pub fn bernoulli_derivative(x: f64) -> f64 {
    if x.abs() < 0.1 {
        // Series from B(x) = Σ Bₙxⁿ/n!: B₁ = −1/2, B₂ = 1/6, B₄ = −1/30,
        // B₆ = 1/42, B₈ = −1/30; truncation below 1e-16 for |x| < 0.1.
        let x2 = x * x;
        -0.5 + x * (1.0 / 6.0 + x2 * (-1.0 / 180.0 + x2 * (1.0 / 5040.0 - x2 / 151_200.0)))
    } else {
        let b = bernoulli(x);
        b * (1.0 - b - x) / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn bernoulli_identities_hold_across_range() {
        for &x in &[
            -700.0, -30.0, -1.0, -0.11, -0.09, -1e-6, 1e-6, 0.09, 0.11, 1.0, 30.0, 700.0,
        ] {
            let (b, bm) = (bernoulli(x), bernoulli(-x));
            assert!((bm - b - x).abs() <= 1e-14 * bm.abs().max(1.0), "x = {x}");
            // B′ against a central difference (step scaled to x).
            let e = 1e-5 * x.abs().max(1.0);
            let fd = (bernoulli(x + e) - bernoulli(x - e)) / (2.0 * e);
            let an = bernoulli_derivative(x);
            assert!(
                (fd - an).abs() <= 1e-6 * an.abs() + 1e-300,
                "x = {x}: {fd} vs {an}"
            );
        }
        // Continuity of B′ at the series switch.
        let (a, b) = (
            bernoulli_derivative(0.1 - 1e-15),
            bernoulli_derivative(0.1 + 1e-15),
        );
        assert_abs_diff_eq!(a, b, epsilon = 1e-13);
    }
}
