//! The bending moment as printed \[paper Eqs (52)–(58)\].
//!
//! ```text
//! M_zy(z,t) = −(κe σ0 / (F r̂)) · (M1zy(z,t) + M2zy(z))                      (52)
//! M1zy = −(2K̂ α̂3 r_el / (α̂1² α̂2)) (1 − α̂1 coth α̂1h) tanh(α̂2W/2)
//!        · (a_L csch α̂3L − coth α̂3L) cosh(α̂3 z) · V_I                        (53)
//! M2zy = −(2h³W b_mnp / 3) (Υ̂2 + Υ̂5 W/2 + Υ̂6 W z)                            (54)
//! M_zy = Ῡ1(t) + Ῡ2(t) z + Ῡ3(t) cosh(α̂3 z)                                   (55)
//! Ῡ1 = (κe σ0 t/(F r̂)) (2h³W/3)(Υ̂2 + Υ̂5 W/2) b_mnp                           (56)
//! Ῡ2 = (κe σ0 t/(F r̂)) (2h³W/3)(Υ̂6 W) b_mnp                                  (57)
//! Ῡ3 = (κe σ0 t/(F r̂)) (2K̂ α̂3 r_el/(α̂1² α̂2)) (1 − α̂1 coth α̂1h)
//!        · tanh(α̂2W/2)(a_L csch α̂3L − coth α̂3L) V_I                          (58)
//! ```
//!
//! Two inconsistencies are measurable: (i) Eqs (56)–(58) carry a factor t
//! that Eq (52) does not — check `eq55_vs_eq52` (the ratio is exactly t);
//! (ii) Eq (53)'s `(1 − α̂1 coth α̂1h)` adds a number to a length⁻¹. The
//! cross-section integral of Eq (51) gives `(1 − α̂1 h coth α̂1h)` instead
//! ([`Eq53Reading::WithH`]) — check `eq53_vs_eq51`.
//!
//! For the continued modes (α̂² < 0) every product above stays real and is
//! evaluated through [`crate::model::hyperbolic::Mode`]: α̂·coth(α̂u) → k_s·c(u)/s(u), etc.

use serde::{Deserialize, Serialize};

use super::wavenumbers::Wavenumbers;
use crate::error::{finite, Result};
use crate::params::{Derived, Params};

/// The x-factor of Eq (53).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Eq53Reading {
    /// (1 − α̂1 coth α̂1h), as printed (dimensionally inconsistent).
    #[default]
    Printed,
    /// (1 − α̂1 h coth α̂1h), what ∫x·σ dx of Eq (51) gives.
    WithH,
    /// The exact U1 moment of Eq (51) for the corner-consistent z-factor of
    /// Eq (21): (1 − α̂1 h coth α̂1h) and `[c3 cosh α̂3z + sinh α̂3z]` in place
    /// of `c3 cosh α̂3z` (the term Eq 53 drops). Derivation:
    /// [`crate::model::corrected`].
    Corrected,
}

impl Eq53Reading {
    /// Every reading.
    pub const ALL: [Eq53Reading; 3] = [
        Eq53Reading::Printed,
        Eq53Reading::WithH,
        Eq53Reading::Corrected,
    ];

    /// Stable name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Eq53Reading::Printed => "printed",
            Eq53Reading::WithH => "with_h",
            Eq53Reading::Corrected => "corrected",
        }
    }
}

/// Eqs (52)–(58) at given parameters.
#[derive(Debug, Clone)]
pub struct PrintedMoment {
    p: Params,
    d: Derived,
    reading: Eq53Reading,
}

impl PrintedMoment {
    /// The printed moment; `p` validated.
    pub fn new(p: &Params, d: &Derived, reading: Eq53Reading) -> Self {
        PrintedMoment {
            p: p.clone(),
            d: *d,
            reading,
        }
    }

    /// κe σ0 / (F r̂), the prefactor of Eqs (52), (56)–(58).
    pub fn prefactor(&self) -> f64 {
        self.p.kappa_e * self.p.sigma_0 / (self.p.faraday * self.d.r_hat)
    }

    /// Everything of Eq (53) but the leading minus, cosh(α̂3z) and V_I:
    /// (2K̂ α̂3 r_el/(α̂1² α̂2)) (1 − α̂1\[h\] coth α̂1h) tanh(α̂2W/2)(a_L csch α̂3L − coth α̂3L).
    fn m1_amplitude(&self, w: &Wavenumbers, a_l: f64) -> Result<f64> {
        let p = &self.p;
        let (mx, mz) = (w.x, w.z);
        let alpha1_coth = mx.slope().0 * mx.c_over_s(p.h, "53")?; // α̂1·coth(α̂1h)
        let x_term = match self.reading {
            Eq53Reading::Printed => 1.0 - alpha1_coth, // Eq (53)
            Eq53Reading::WithH | Eq53Reading::Corrected => 1.0 - p.h * alpha1_coth,
        };
        let c3 = match self.reading {
            // The corrected z-shape carries a_L and c3 itself (see `m1`).
            Eq53Reading::Corrected => 1.0,
            _ => a_l * mz.inv_s(p.l, "53")? - mz.c_over_s(p.l, "53")?,
        };
        let tanh = (0.5 * w.alpha2 * p.w).tanh();
        // α̂3 of the prefactor pairs with cosh(α̂3z): d/dz of the z-mode, k_s.
        Ok(
            2.0 * self.d.k_hat * mz.slope().0 * p.r_el / (mx.square() * w.alpha2)
                * x_term
                * tanh
                * c3,
        )
    }

    fn waves(&self, v: f64) -> Wavenumbers {
        Wavenumbers::new(&self.p, &self.d, self.p.a_l.at(v))
    }

    /// The z-shape of M1zy: `c3·cosh α̂3z` as printed; for
    /// [`Eq53Reading::Corrected`] `c3 cosh α̂3z + sinh α̂3z` =
    /// `[a_L c(α̂3z) − c(α̂3(L − z))]/s(α̂3L)`, in the ratio form that stays finite
    /// for any α̂3L and is the exact Z′/k_s also for a continued mode.
    fn z_shape(&self, w: &Wavenumbers, a_l: f64, z: f64) -> Result<f64> {
        let mz = w.z;
        match self.reading {
            Eq53Reading::Corrected => {
                let (_, c1) = mz.ratios(z, self.p.l, "53")?;
                let (_, c2) = mz.ratios(self.p.l - z, self.p.l, "53")?;
                Ok(a_l * c1 - c2)
            }
            _ => Ok(mz.c(z)),
        }
    }

    /// M1zy(z) of Eq (53) at input voltage `v`.
    pub fn m1(&self, z: f64, v: f64) -> Result<f64> {
        let w = self.waves(v);
        let a_l = self.p.a_l.at(v);
        let amp = self.m1_amplitude(&w, a_l)?;
        let shape = self.z_shape(&w, a_l, z)?;
        finite("model.moment", "M1zy (Eq 53)", -amp * shape * v)
    }

    /// The corrected moment M_zy(z, t) = −(κeσ0/(F r̂))·k1e^{−λt}·M1zy(z, V_I(t))
    /// of the U1 part (Ψ = 0), with this reading's M1zy: for
    /// [`Eq53Reading::Corrected`] it is Eq (51) exactly, with σ from
    /// Eqs (39)–(40) and the corner-consistent z-factor (see
    /// [`crate::model::corrected`]).
    pub fn with_time_factor(&self, z: f64, t: f64, v: f64) -> Result<f64> {
        let s = self.p.k1 * (-self.d.lambda * t).exp();
        finite(
            "model.moment",
            "M_zy (corrected Eq 52)",
            -self.prefactor() * s * self.m1(z, v)?,
        )
    }

    /// M2zy(z) of Eq (54).
    pub fn m2(&self, z: f64) -> f64 {
        let p = &self.p;
        -(2.0 * p.h.powi(3) * p.w * p.b_mnp / 3.0)
            * (p.upsilon_hat_2 + p.upsilon_hat_5 * p.w / 2.0 + p.upsilon_hat_6 * p.w * z)
    }

    /// M_zy(z) of Eq (52) at input voltage `v` \[N·m\].
    ///
    /// ```
    /// use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
    /// use ipmc3d::params::Params;
    /// let p = Params::default();
    /// let m = PrintedMoment::new(&p, &p.derived().unwrap(), Eq53Reading::Printed);
    /// let (z, v) = (0.01, 2.3);
    /// let direct = -m.prefactor() * (m.m1(z, v).unwrap() + m.m2(z));
    /// assert_eq!(m.eq52(z, v).unwrap(), direct);
    /// ```
    pub fn eq52(&self, z: f64, v: f64) -> Result<f64> {
        let m = -self.prefactor() * (self.m1(z, v)? + self.m2(z)); // Eq (52)
        finite("model.moment", "M_zy (Eq 52)", m)
    }

    /// Ῡ1(t), Ῡ2(t), Ῡ3(t) of Eqs (56)–(58), as printed (with the factor t).
    pub fn upsilon_tilde(&self, t: f64, v: f64) -> Result<[f64; 3]> {
        let p = &self.p;
        let pre = self.prefactor() * t;
        let section = 2.0 * p.h.powi(3) * p.w / 3.0;
        let w = self.waves(v);
        Ok([
            pre * section * (p.upsilon_hat_2 + p.upsilon_hat_5 * p.w / 2.0) * p.b_mnp, // Eq (56)
            pre * section * (p.upsilon_hat_6 * p.w) * p.b_mnp,                         // Eq (57)
            pre * self.m1_amplitude(&w, p.a_l.at(v))? * v,                             // Eq (58)
        ])
    }

    /// M_zy(z, t) of Eq (55) with Eqs (56)–(58).
    pub fn eq55(&self, z: f64, t: f64, v: f64) -> Result<f64> {
        let [u1, u2, u3] = self.upsilon_tilde(t, v)?;
        let w = self.waves(v);
        let shape = self.z_shape(&w, self.p.a_l.at(v), z)?;
        finite("model.moment", "M_zy (Eq 55)", u1 + u2 * z + u3 * shape) // Eq (55)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Eq (55) equals Eq (52) times t, for every t: the factor t of Eqs (56)–(58).
    #[test]
    fn printed_moment_eq55_is_t_times_eq52() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let m = PrintedMoment::new(&p, &d, Eq53Reading::Printed);
        for &(z, t) in &[(0.0, 0.5), (0.014, 2.0), (0.028, 7.25)] {
            let v = 2.3;
            let r = m.eq55(z, t, v).unwrap() / m.eq52(z, v).unwrap();
            assert!((r / t - 1.0).abs() < 1e-12, "ratio {r} at t = {t}");
        }
    }

    #[test]
    fn printed_moment_readings_differ_by_about_h() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let printed = PrintedMoment::new(&p, &d, Eq53Reading::Printed)
            .m1(0.01, 2.3)
            .unwrap();
        let with_h = PrintedMoment::new(&p, &d, Eq53Reading::WithH)
            .m1(0.01, 2.3)
            .unwrap();
        // (1 − α̂1 coth)/(1 − α̂1 h coth) → 1/h for α̂1h ≫ 1.
        assert_abs_diff_eq!(printed / with_h * p.h, 1.0, epsilon = 1e-3);
    }
}
