//! Exact references for the beam solvers: the circular arc of a uniform
//! moment, and the tip-loaded elastica \[Bisshopp1945\] by elliptic integrals
//! computed with Carlson's symmetric forms \[Carlson1995\].
//!
//! Tip load P ⊥ the clamp axis, load parameter α = PL²/(YI). With the tip
//! slope θ₀ and k² = (1 + sin θ₀)/2, sin φ₁ = 1/(k√2):
//!
//! ```text
//! √α = K(k) − F(φ₁, k)                        (fixes θ₀)
//! x_tip/L = 1 − 2 (E(k) − E(φ₁, k)) / √α
//! z_tip/L = √(2 sin θ₀ / α)
//! ```
//!
//! (from θ″ = −(P/YI) cos θ, θ(0) = 0, θ′(L) = 0; first integral
//! θ′² = 2(P/YI)(sin θ₀ − sin θ), substitution 1 + sin θ = 2k² sin²φ).

use crate::error::{Error, Result};

/// Relative accuracy target of the Carlson iterations.
const CARLSON_R: f64 = 1e-16;

/// Carlson's R_F(x, y, z) for x, y, z ≥ 0, at most one zero \[Carlson1995\] §2.
///
/// ```
/// use ipmc3d::beam::reference::carlson_rf;
/// assert!((carlson_rf(1.0, 2.0, 0.0) - 1.3110287771461).abs() < 1e-13);
/// ```
pub fn carlson_rf(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    let a0 = (x + y + z) / 3.0;
    let q =
        (3.0 * CARLSON_R).powf(-1.0 / 6.0) * (a0 - x).abs().max((a0 - y).abs()).max((a0 - z).abs());
    let (x0, y0) = (x, y);
    let mut a = a0;
    let mut pow4 = 1.0; // 4^n
    while pow4 * a.abs() <= q {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        a = (a + lam) / 4.0;
        x = (x + lam) / 4.0;
        y = (y + lam) / 4.0;
        z = (z + lam) / 4.0;
        pow4 *= 4.0;
    }
    let xx = (a0 - x0) / (pow4 * a);
    let yy = (a0 - y0) / (pow4 * a);
    let zz = -xx - yy;
    let e2 = xx * yy - zz * zz;
    let e3 = xx * yy * zz;
    (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / a.sqrt()
}

/// Carlson's R_D(x, y, z) for x, y ≥ 0 (not both 0), z > 0 \[Carlson1995\] §2.
///
/// ```
/// use ipmc3d::beam::reference::carlson_rd;
/// assert!((carlson_rd(0.0, 2.0, 1.0) - 1.7972103521034).abs() < 1e-13);
/// ```
pub fn carlson_rd(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    let a0 = (x + y + 3.0 * z) / 5.0;
    let q =
        (CARLSON_R / 4.0).powf(-1.0 / 6.0) * (a0 - x).abs().max((a0 - y).abs()).max((a0 - z).abs());
    let (x0, y0) = (x, y);
    let mut a = a0;
    let mut pow4 = 1.0;
    let mut sum = 0.0;
    while pow4 * a.abs() <= q {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * sy + sx * sz + sy * sz;
        sum += 1.0 / (pow4 * sz * (z + lam));
        a = (a + lam) / 4.0;
        x = (x + lam) / 4.0;
        y = (y + lam) / 4.0;
        z = (z + lam) / 4.0;
        pow4 *= 4.0;
    }
    let xx = (a0 - x0) / (pow4 * a);
    let yy = (a0 - y0) / (pow4 * a);
    let zz = -(xx + yy) / 3.0;
    let xy = xx * yy;
    let e2 = xy - 6.0 * zz * zz;
    let e3 = (3.0 * xy - 8.0 * zz * zz) * zz;
    let e4 = 3.0 * (xy - zz * zz) * zz * zz;
    let e5 = xy * zz.powi(3);
    let series = 1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0
        - 3.0 * e4 / 22.0
        - 9.0 * e2 * e3 / 52.0
        + 3.0 * e5 / 26.0;
    series / (pow4 * a * a.sqrt()) + 3.0 * sum
}

/// Incomplete elliptic integrals F(φ, k) and E(φ, k) for φ ∈ \[0, π/2\], k ∈ [0, 1)
/// (Legendre form), from sin φ, cos²φ and 1 − k² sin²φ given separately so
/// callers can pass them without cancellation.
fn legendre_fe(sin_phi: f64, cos2: f64, delta2: f64, k2: f64) -> (f64, f64) {
    let rf = carlson_rf(cos2, delta2, 1.0);
    let rd = carlson_rd(cos2, delta2, 1.0);
    let f = sin_phi * rf;
    (f, f - k2 / 3.0 * sin_phi.powi(3) * rd)
}

/// F(φ, k) and E(φ, k) for φ ∈ \[0, π/2\], 0 ≤ k < 1.
///
/// ```
/// use ipmc3d::beam::reference::elliptic_fe;
/// let (k, e) = elliptic_fe(std::f64::consts::FRAC_PI_2, 0.5f64.sqrt());
/// assert!((k - 1.854074677301372).abs() < 1e-14);
/// assert!((e - 1.350643881047675).abs() < 1e-14);
/// ```
pub fn elliptic_fe(phi: f64, k: f64) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    legendre_fe(s, c * c, 1.0 - k * k * s * s, k * k)
}

/// Tip of a uniform-curvature arc: (x, z, θ) for curvature κ \[1/m\] and length L \[m\].
///
/// x = (1 − cos κL)/κ = 2 sin²(κL/2)/κ, z = sin κL/κ, θ = κL (κ = 0: (0, L, 0)).
///
/// ```
/// let (x, z, th) = ipmc3d::beam::reference::circular_arc_tip(std::f64::consts::PI, 1.0);
/// assert!((x - 2.0 / std::f64::consts::PI).abs() < 1e-15 && z.abs() < 1e-15);
/// assert_eq!(th, std::f64::consts::PI);
/// ```
pub fn circular_arc_tip(kappa: f64, length: f64) -> (f64, f64, f64) {
    let th = kappa * length;
    if kappa == 0.0 {
        return (0.0, length, 0.0);
    }
    let x = 2.0 * (th / 2.0).sin().powi(2) / kappa;
    let z = th.sin() / kappa;
    (x, z, th)
}

/// The tip of a cantilever under a tip point load ⊥ its clamp axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticaTip {
    /// Deflection x_tip/L along the load.
    pub x_over_l: f64,
    /// Abscissa z_tip/L along the clamp axis.
    pub z_over_l: f64,
    /// Tip slope θ₀ \[rad\].
    pub theta: f64,
}

/// The classic tip-loaded elastica \[Bisshopp1945\] for α = PL²/(YI) ∈ (0, 1e4].
///
/// ```
/// let tip = ipmc3d::beam::reference::tip_load_elastica(1.0).unwrap();
/// assert!((tip.x_over_l - 0.30172).abs() < 1e-5); // \[Bisshopp1945\]: δ/L ≈ 0.302
/// ```
pub fn tip_load_elastica(alpha: f64) -> Result<ElasticaTip> {
    if !(alpha.is_finite() && alpha > 0.0 && alpha <= 1e4) {
        return Err(Error::invalid("PL^2/(YI)", alpha, "(0, 1e4]"));
    }
    let root_alpha = alpha.sqrt();
    // Pieces as functions of the tip slope θ₀, without cancellation:
    // k² = (1 + sin θ₀)/2, k′² = sin²(π/4 − θ₀/2), cos²φ₁ = sin θ₀/(1 + sin θ₀), Δ²(φ₁) = 1/2.
    let pieces = |th0: f64| {
        let st = th0.sin();
        let k2 = (1.0 + st) / 2.0;
        let kp2 = (std::f64::consts::FRAC_PI_4 - th0 / 2.0).sin().powi(2);
        let (kk, ee) = legendre_fe(1.0, 0.0, kp2, k2);
        let sin_phi1 = (1.0 / (2.0 * k2)).sqrt();
        let (f1, e1) = legendre_fe(sin_phi1, st / (1.0 + st), 0.5, k2);
        (kk - f1, ee - e1)
    };
    // K − F(φ₁) rises monotonically from 0 (θ₀ = 0) to ∞ (θ₀ = π/2): bisect.
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if pieces(mid).0 < root_alpha {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let th0 = 0.5 * (lo + hi);
    let (_, de) = pieces(th0);
    Ok(ElasticaTip {
        x_over_l: 1.0 - 2.0 * de / root_alpha,
        z_over_l: (2.0 * th0.sin() / alpha).sqrt(),
        theta: th0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Carlson's test values \[Carlson1995\] §2 (his 14 digits, extended to 20 with
    /// the same integrals in mpmath: elliprf, elliprd); f64 reaches ~2 ulp.
    #[test]
    fn carlson_rf_rd_published_values() {
        let cases_rf = [
            ((1.0, 2.0, 0.0), 1.311_028_777_146_06),
            ((2.0, 3.0, 4.0), 0.584_082_841_677_151_7),
        ];
        for ((x, y, z), v) in cases_rf {
            assert!(
                (carlson_rf(x, y, z) - v).abs() < 4e-16 * v,
                "R_F({x},{y},{z}) = {}",
                carlson_rf(x, y, z)
            );
        }
        let cases_rd = [
            ((0.0, 2.0, 1.0), 1.797_210_352_103_388),
            ((2.0, 3.0, 4.0), 0.165_105_272_942_610_5),
        ];
        for ((x, y, z), v) in cases_rd {
            assert!(
                (carlson_rd(x, y, z) - v).abs() < 4e-16 * v,
                "R_D({x},{y},{z})"
            );
        }
        // Symmetry and homogeneity R_F(λx, λy, λz) = λ^{-1/2} R_F(x, y, z).
        assert_abs_diff_eq!(
            carlson_rf(4.0, 3.0, 2.0),
            carlson_rf(2.0, 3.0, 4.0),
            epsilon = 2e-16
        );
        assert_abs_diff_eq!(
            carlson_rf(8.0, 12.0, 16.0),
            carlson_rf(2.0, 3.0, 4.0) / 2.0,
            epsilon = 2e-16
        );
    }

    /// Legendre's relation E K′ + E′ K − K K′ = π/2 at k² = 0.3.
    #[test]
    fn elliptic_legendre_relation() {
        let k = 0.3f64.sqrt();
        let kp = 0.7f64.sqrt();
        let (kk, ee) = elliptic_fe(std::f64::consts::FRAC_PI_2, k);
        let (kkp, eep) = elliptic_fe(std::f64::consts::FRAC_PI_2, kp);
        let lhs = ee * kkp + eep * kk - kk * kkp;
        assert!((lhs - std::f64::consts::FRAC_PI_2).abs() < 1e-14, "{lhs}");
        // F(φ, 0) = E(φ, 0) = φ.
        let (f, e) = elliptic_fe(0.7, 0.0);
        assert!((f - 0.7).abs() < 1e-15 && (e - 0.7).abs() < 1e-15);
    }

    /// Small load: linear theory δ/L = α/3, θ₀ = α/2 to O(α³).
    #[test]
    fn tip_load_reference_small_load_linear_limit() {
        let a = 1e-3;
        let t = tip_load_elastica(a).unwrap();
        assert!((t.x_over_l - a / 3.0).abs() < 1e-8, "{}", t.x_over_l);
        assert_abs_diff_eq!(t.theta, a / 2.0, epsilon = 1e-8);
        assert!(tip_load_elastica(0.0).is_err());
    }
}
