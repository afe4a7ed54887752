//! Low-frequency circuit constants and the charging time (slowest pole).
//!
//! ```text
//! Z(s) = (2/(κe W L)) [h/(s + K) + K/(s (s + K) T_β(s))]      (E = 1, q = 0, K = d a²)
//!      = 1/(sC) + R0 + O(s),
//! C  = κe W L T_β(0)/2 = κe W L · a coth(ah)/2      (two Debye layers κe a in series)
//! R0 = (2/(κe W L)) [h/K − 1/(K T_β(0)) − T_β′(0)/T_β(0)²]
//!    = R_bulk (1 − 3/(2ah) + O((ah)^−2)),   R_bulk = 2h/(σ W L), σ = κe K
//! T_β′(0) = [coth(ah) − ah csch²(ah)]/(2 a d)
//! poles: D(s) = d a² T_q + s T_β(s) = 0, real and negative; the slowest,
//! s₁ ≈ −K/(h a coth ah) = −1/(R_bulk C), sets the charging time τ = −1/s₁.
//! ```

use serde::{Deserialize, Serialize};

use super::kernel::Physics;
use super::ratios::{beta_coth, C64};
use super::solution::ExactSolution;
use crate::error::{Error, Result};

/// The low-frequency equivalent circuit of the W×L strip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LowFrequency {
    /// R_bulk = 2h/(κe K W L) \[Ω\]: the membrane's ionic resistance.
    pub r_bulk: f64,
    /// R0 = lim_{s→0} (Z − 1/(sC)) \[Ω\] (exact; below R_bulk by ≈ 3/(2ah)).
    pub r0: f64,
    /// C = κe W L a coth(ah)/2 \[F\]: the two double layers in series.
    pub c: f64,
    /// R_bulk·C \[s\].
    pub tau_rc: f64,
}

/// The charging time from the exact dispersion relation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChargingTime {
    /// The slowest pole s₁ \[1/s\] (negative).
    pub pole: f64,
    /// τ = −1/s₁ \[s\].
    pub tau: f64,
    /// Bisection steps taken.
    pub iterations: usize,
}

/// D(s)/(d a²) for real s > −K − d q² (β real): T_q + s T_β/(d a²).
fn dispersion(ph: &Physics, q2: f64, s: f64) -> f64 {
    let beta = ((s + ph.k) / ph.d + q2).max(0.0).sqrt();
    let tb = beta_coth(C64::new(beta, 0.0), ph.h).re;
    let tq = beta_coth(C64::new(q2.sqrt(), 0.0), ph.h).re;
    let kd = ph.d * ph.a2;
    tq + (s + ph.k - kd) * tb / kd
}

impl ExactSolution {
    /// R_bulk, R0, C of the 1D (E = 1) problem.
    ///
    /// ```
    /// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts};
    /// use ipmc3d::params::Params;
    /// let ex = ExactSolution::new(&Params::default(), ElectrodeProfile::Uniform,
    ///     ModeCounts { ny: 1, nz: 1 }).unwrap();
    /// let lf = ex.low_frequency();
    /// assert!((lf.tau_rc - 0.1477).abs() < 1e-3); // h·a/K
    /// ```
    pub fn low_frequency(&self) -> LowFrequency {
        let ph = &self.ph;
        let a = ph.a();
        let area = ph.w * ph.l;
        let tb0 = beta_coth(C64::new(a, 0.0), ph.h).re;
        let ah = a * ph.h;
        let e = (-2.0 * ah).exp();
        let csch2 = 4.0 * e / ((1.0 - e) * (1.0 - e));
        let coth = (1.0 + e) / (1.0 - e);
        let dtb = (coth - ah * csch2) / (2.0 * a * ph.d);
        let r_bulk = 2.0 * ph.h / (ph.conductivity() * area);
        let pre = 2.0 / (ph.kappa_e * area);
        let r0 = pre * (ph.h / ph.k - 1.0 / (ph.k * tb0) - dtb / (tb0 * tb0));
        let c = ph.kappa_e * area * tb0 / 2.0;
        LowFrequency {
            r_bulk,
            r0,
            c,
            tau_rc: r_bulk * c,
        }
    }

    /// The slowest pole of the mode with wavenumber² `q2` (0: the 1D problem),
    /// by bisection of the exact dispersion relation D(s) = 0 on (−K − d q², 0).
    pub fn charging_time(&self, q2: f64) -> Result<ChargingTime> {
        let ph = &self.ph;
        if !(q2.is_finite() && q2 >= 0.0) {
            return Err(Error::invalid("q2", q2, "finite and ≥ 0 1/m²"));
        }
        let edge = -(ph.k + ph.d * q2);
        let tb0 = beta_coth(C64::new((ph.a2 + q2).sqrt(), 0.0), ph.h).re;
        let tq = beta_coth(C64::new(q2.sqrt(), 0.0), ph.h).re;
        let guess = -ph.d * ph.a2 * tq / tb0;
        let (mut hi, mut lo) = (0.0f64, (4.0 * guess).max(edge * (1.0 - 1e-12)));
        let (f_hi, f_lo) = (dispersion(ph, q2, hi), dispersion(ph, q2, lo));
        if !(f_hi > 0.0 && f_lo < 0.0) {
            return Err(Error::NoConvergence {
                solver: format!("exact.charging_time: no sign change of D(s) on [{lo:e}, 0] (D = {f_lo:e}, {f_hi:e})"),
                iterations: 0,
                residual: f_lo,
                tolerance: 0.0,
            });
        }
        let mut it = 0;
        while it < 200 && (hi - lo) > 1e-15 * lo.abs() {
            let mid = 0.5 * (hi + lo);
            if dispersion(ph, q2, mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            it += 1;
        }
        let pole = 0.5 * (hi + lo);
        Ok(ChargingTime {
            pole,
            tau: -1.0 / pole,
            iterations: it,
        })
    }
}
