//! The closed-form transfer functions of the distributed RC electrode (the
//! control-oriented model of \[ChenTan2008\]), against which the exact
//! sheet-resistance engine ([`super::ElectrodeProfile::SheetResistance`]) is
//! checked.
//!
//! # Derivation
//!
//! 1. The membrane, locally 1D (no field along the strip): per area of
//!    electrode it admits, with β² = (s + K)/d \[paper Eq (16)\] and
//!    blocking electrodes,
//!    ```text
//!    Y(s) = s κe β (s + K) / (2 (s h β + K tanh βh))          [ChenTan2008 Eq (22)]
//!    ```
//!    (Chen–Tan write 2h for the thickness and θ(s) for β.)
//! 2. The electrodes: each of sheet resistance R_s \[Ω/□\], driven at z = 0,
//!    open at z = L. Per unit length the loop (both electrodes) has series
//!    resistance r = 2R_s/W and the membrane a shunt admittance g = W·Y(s):
//!    the telegrapher's equations V′ = −r I, I′ = −g V give
//!    ```text
//!    V(z) = V₀ cosh(γ(L − z))/cosh(γL),   γ² = r g = 2 R_s Y(s)
//!    Z(s) = V₀/I(0) = √(r/g) coth(γL) = γ coth(γL)/(W Y(s))
//!    ```
//!    As R_s → 0: Z → 1/(W L Y), the uniform strip; at low s, coth x =
//!    1/x + x/3, so Z = 1/(W L Y) + 2R_s L/(3W), the third of the line
//!    resistance the `frequency-sheet` scene checks.
//! 3. The bending (Chen–Tan: stress proportional to the charge,
//!    σ = α0ρ, the `charge_eigenstress` coupling): the moment per length at
//!    z is M(z) = −α0 κe W X1(s) V(z), X1 the first x-moment of ψ̂ of the 1D
//!    membrane per volt,
//!    ```text
//!    X1(s) = a² (s + K)(h β coth βh − 1) / (β² (K + s h β coth βh))
//!    tip = ∫₀ᴸ (L − z) M(z) dz/(YI) = −α0 κe W X1(s) I(s)/(YI)   [paper Eq (59)]
//!    I(s) = ∫₀ᴸ (L − z) cosh(γ(L − z))/cosh(γL) dz = L tanh(γL)/γ − (1 − sech γL)/γ²
//!    ```
//!    (I → L²/2 − γ²L⁴/8 as γL → 0). With the paper's Eq (39) coupling only
//!    the r_el ∂z term survives for E = E(z): tip = (κe σ0/(F r̂)) r_el W L
//!    X1(s)(1 − tanh(γL)/(γL))/(YI).
//!
//! # Where the assumptions coincide
//!
//! The exact engine solves the 3D problem with the line's E(z; s) on the
//! faces: mode (0, 0) carries all of the current, so its impedance *is*
//! step 2 (tested to 1e-12). Its moment keeps, per cosine mode k of E, the
//! in-plane wavenumber q = kπ/L that the line model drops; and it truncates
//! the cosine series of E at `nz` modes. Both vanish as q h → 0 and nz → ∞:
//! the tests show the tip converging to step 3 as nz grows.
//!
//! # References
//!
//! - `[ChenTan2008]` Z. Chen, X. Tan, *A control-oriented and physics-based
//!   model for ionic polymer–metal composite actuators*, IEEE/ASME Trans.
//!   Mechatronics 13 (2008) 519–529.

use super::kernel::Physics;
use super::ratios::{beta_coth, tanhc, C64};
use crate::beam::Beam;
use crate::error::{Error, Result};
use crate::params::Params;

/// The closed-form distributed-RC strip of \[ChenTan2008\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistributedRc {
    ph: Physics,
    r_s: f64,
    kappa_sigma: f64,
    r_el: f64,
}

impl DistributedRc {
    /// The strip of `p` with sheet resistance `ohm_per_square` \[Ω/□\] per electrode.
    pub fn new(p: &Params, ohm_per_square: f64) -> Result<Self> {
        if !(ohm_per_square.is_finite() && ohm_per_square > 0.0) {
            return Err(Error::invalid(
                "ohm_per_square",
                ohm_per_square,
                "finite and > 0 Ω/□",
            ));
        }
        let dv = p.derived()?;
        Ok(DistributedRc {
            ph: Physics::new(p)?,
            r_s: ohm_per_square,
            kappa_sigma: p.kappa_e * p.sigma_0 / (p.faraday * dv.r_hat),
            r_el: p.r_el,
        })
    }

    fn beta(&self, s: C64) -> C64 {
        ((s + self.ph.k) / self.ph.d).sqrt()
    }

    /// Y(s): the 1D membrane's admittance per area \[S/m²\] (step 1).
    pub fn membrane_admittance(&self, s: C64) -> C64 {
        let (h, k) = (self.ph.h, self.ph.k);
        let b = self.beta(s);
        s * b * (s + k) * self.ph.kappa_e / ((s * b * h + tanhc(b * h) * k) * 2.0)
    }

    /// γ(s) = √(2 R_s Y(s)) \[1/m\].
    pub fn gamma(&self, s: C64) -> C64 {
        (self.membrane_admittance(s) * (2.0 * self.r_s)).sqrt()
    }

    /// Z(s) = γ coth(γL)/(W Y(s)) \[Ω\] (step 2).
    pub fn impedance(&self, s: C64) -> C64 {
        let g = self.gamma(s);
        g / (tanhc(g * self.ph.l) * self.membrane_admittance(s) * self.ph.w)
    }

    /// X1(s): ∫ x ψ̂ dx of the 1D membrane per volt \[1/m\] (step 3).
    fn x_moment(&self, s: C64) -> C64 {
        let (h, k) = (self.ph.h, self.ph.k);
        let b = self.beta(s);
        let bc = beta_coth(b, h);
        (s + k) * self.ph.a2 * (bc * h - 1.0) / (b * b * (s * bc * h + k))
    }

    /// The tip per volt with σ = α0ρ \[m/V\] (step 3).
    pub fn tip_charge_eigenstress(&self, s: C64, alpha0: f64, beam: &Beam) -> C64 {
        let l = self.ph.l;
        let gl = self.gamma(s) * l;
        let i_s = if gl.norm() < 1e-3 {
            (gl * gl * (-1.0 / 8.0) + 0.5) * (l * l)
        } else {
            let e = (gl * -1.0).exp();
            let sech = e * 2.0 / (e * e + 1.0);
            (tanhc(gl) / gl - (-sech + 1.0) / (gl * gl)) * (l * l)
        };
        self.x_moment(s) * i_s * (-alpha0 * self.ph.kappa_e * self.ph.w / beam.yi)
    }

    /// The tip per volt with the paper's Eq (39) coupling \[m/V\] (step 3).
    pub fn tip_paper_eq39(&self, s: C64, beam: &Beam) -> C64 {
        let gl = self.gamma(s) * self.ph.l;
        let line = if gl.norm() < 1e-4 {
            gl * gl / 3.0
        } else {
            -tanhc(gl) / gl + 1.0
        };
        self.x_moment(s) * line * (self.kappa_sigma * self.r_el * self.ph.w * self.ph.l / beam.yi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{Coupling, ElectrodeProfile, ExactSolution, ModeCounts, Quantity};
    use crate::params::InertiaReading;
    use std::f64::consts::PI;

    fn freqs() -> Vec<f64> {
        (0..13).map(|i| 10f64.powf(-3.0 + 0.5 * i as f64)).collect()
    }

    /// The exact engine's impedance with the sheet-resistance electrode is
    /// the closed-form line Z = γ coth(γL)/(W Y) to 1e-12, 1 mHz … 1 kHz,
    /// for 1 and 10 Ω/□ (the two share only `Physics`).
    #[test]
    fn sheet_engine_impedance_equals_closed_form_line() {
        let p = Params::default();
        for r_s in [1.0, 10.0] {
            let ex = ExactSolution::new(
                &p,
                ElectrodeProfile::SheetResistance {
                    ohm_per_square: r_s,
                },
                ModeCounts { ny: 1, nz: 4 },
            )
            .unwrap();
            let rc = DistributedRc::new(&p, r_s).unwrap();
            for f in freqs() {
                let s = C64::new(0.0, 2.0 * PI * f);
                let (a, b) = (ex.impedance(s).unwrap(), rc.impedance(s));
                assert!(
                    (a - b).norm() <= 1e-12 * b.norm(),
                    "R_s {r_s}, f {f}: {a} vs {b}"
                );
            }
        }
    }

    /// The exact tip with σ = α0ρ against the closed form, 1 mHz … 1 kHz.
    /// The cosine truncation is below 1e-6 from nz = 16 on; what remains is
    /// the in-plane wavenumber q = kπ/L of each mode that the line model
    /// drops (T_q = q coth qh instead of 1/h: relative (qh)²/3), so the gap
    /// scales as (h/L)². Observed at nz = 64: 8.3e-6 at Table 1's L, and
    /// with L × 10 (R_s/100, the same γL) 9.5e-8 (ratio 87).
    #[test]
    fn sheet_engine_tip_equals_closed_form_line_as_h_over_l_vanishes() {
        let gap = |scale: f64| {
            let p = Params {
                l: Params::default().l * scale,
                ..Params::default()
            };
            let r_s = 10.0 / (scale * scale);
            let beam = Beam::from_params(&p, InertiaReading::Standard).unwrap();
            let rc = DistributedRc::new(&p, r_s).unwrap();
            let ex = ExactSolution::new(
                &p,
                ElectrodeProfile::SheetResistance {
                    ohm_per_square: r_s,
                },
                ModeCounts { ny: 1, nz: 64 },
            )
            .unwrap();
            let q = Quantity::Tip {
                coupling: Coupling::ChargeEigenstress { alpha0: 1.0 },
                beam,
            };
            freqs()
                .iter()
                .map(|f| {
                    let s = C64::new(0.0, 2.0 * PI * f);
                    let b = rc.tip_charge_eigenstress(s, 1.0, &beam);
                    (ex.transfer(&q, s).unwrap() - b).norm() / b.norm()
                })
                .fold(0.0, f64::max)
        };
        let (g1, g10) = (gap(1.0), gap(10.0));
        eprintln!("tip closed-form gap: L {g1:e}, 10 L {g10:e}");
        assert!(g1 < 2e-5, "{g1}");
        assert!(g10 < g1 / 30.0, "{g1} → {g10}");
    }
}
