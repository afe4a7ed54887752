//! Electrode profiles E(y, z) and their cosine coefficients.
//!
//! ```text
//! E(y, z) = Σ_{j,k} E_jk cos(jπy/W) cos(kπz/L)
//! Uniform:          E = 1                        E_00 = 1
//! Linear{a_l}:      E = 1 + (a_l − 1) z/L        E_00 = (1 + a_l)/2,
//!                                                E_0k = 2(a_l − 1)((−1)^k − 1)/(kπ)²
//! Model:            E = Y(y)·Z(z) of U1 [paper Eq (21)], coefficients by Gauss–Legendre
//! SheetResistance:  E(z; s) = cosh(γ(L − z))/cosh(γL),  γ² = 2 R_s Y_a(s)
//!                   E_00 = tanh(γL)/(γL),  E_0k = (2/L) γ tanh(γL)/((kπ/L)² + γ²)
//! ```
//!
//! The sheet-resistance profile is the open-ended RC transmission line
//! driven at z = 0: per unit length the two electrodes have series resistance
//! 2R_s/W and the membrane has the shunt admittance W·Y_a(s), where Y_a is
//! the exact 1D (q = 0) admittance per area of [`super::ExactSolution::admittance_per_area`].

use super::kernel::{Kernel, Physics};
use super::ratios::{tanhc, C64};
use crate::error::{Error, Result};
use crate::model::u1::U1;
use crate::params::Params;
use crate::quadrature::Rule;

pub use crate::electrode::ElectrodeProfile;

/// Coefficients prepared for evaluation.
#[derive(Debug, Clone)]
pub(crate) enum Coefficients {
    /// E_jk fixed, listed per retained mode.
    Static(Vec<f64>),
    /// Sheet-resistance line: computed per s.
    Line { r_s: f64 },
}

/// Modes (j, k) retained, with q².
#[derive(Debug, Clone)]
pub(crate) struct ModeSet {
    pub j: Vec<usize>,
    pub k: Vec<usize>,
    pub q2: Vec<f64>,
    pub coef: Coefficients,
}

/// Cosine coefficients of f on \[0, len\] by composite Gauss–Legendre:
/// c_0 = (1/len)∫f, c_n = (2/len)∫f cos(nπu/len). The rule resolves
/// cos(nπu/len) for n < count with ≥ 16 points per half wave.
pub(crate) fn cosine_coefficients(
    f: impl Fn(f64) -> Result<f64>,
    len: f64,
    count: usize,
) -> Result<Vec<f64>> {
    let panels = (count + 8).max(16);
    let rule = Rule::composite(0.0, len, panels, 16);
    let vals: Vec<f64> = rule.nodes.iter().map(|&u| f(u)).collect::<Result<_>>()?;
    Ok((0..count)
        .map(|n| {
            let kn = n as f64 * std::f64::consts::PI / len;
            let s: f64 = rule
                .nodes
                .iter()
                .zip(&rule.weights)
                .zip(&vals)
                .map(|((&u, &w), &v)| w * v * (kn * u).cos())
                .sum();
            s * if n == 0 { 1.0 } else { 2.0 } / len
        })
        .collect())
}

impl ModeSet {
    pub fn new(
        p: &Params,
        ph: &Physics,
        profile: ElectrodeProfile,
        ny: usize,
        nz: usize,
    ) -> Result<ModeSet> {
        use std::f64::consts::PI;
        let q2 =
            |j: usize, k: usize| (j as f64 * PI / ph.w).powi(2) + (k as f64 * PI / ph.l).powi(2);
        let (mut js, mut ks, mut cs) = (vec![], vec![], vec![]);
        let coef = match profile {
            ElectrodeProfile::Uniform => {
                js.push(0);
                ks.push(0);
                Coefficients::Static(vec![1.0])
            }
            ElectrodeProfile::Linear { a_l } => {
                if !(a_l.is_finite() && a_l > 0.0) {
                    return Err(Error::invalid("profile.a_l", a_l, "finite and > 0"));
                }
                for k in (0..nz).filter(|k| *k == 0 || k % 2 == 1) {
                    js.push(0);
                    ks.push(k);
                    cs.push(if k == 0 {
                        0.5 * (1.0 + a_l)
                    } else {
                        -4.0 * (a_l - 1.0) / (k as f64 * PI).powi(2)
                    });
                }
                Coefficients::Static(cs)
            }
            ElectrodeProfile::Model { reading, volts } => {
                if !volts.is_finite() {
                    return Err(Error::invalid("profile.volts", volts, "a finite number"));
                }
                let u1 = U1::new(p, &p.derived()?, reading, volts)?;
                let cy = cosine_coefficients(|y| Ok(u1.y_factor(y)?.0), ph.w, ny)?;
                let cz = cosine_coefficients(|z| Ok(u1.z_factor(z)?.0), ph.l, nz)?;
                let scale = cy.iter().chain(&cz).fold(0.0f64, |m, v| m.max(v.abs()));
                for (j, &a) in cy.iter().enumerate() {
                    for (k, &b) in cz.iter().enumerate() {
                        // Odd j vanish by the y-symmetry of Y(y); drop exact-zero round-off.
                        if (a * b).abs() > 1e-15 * scale * scale {
                            js.push(j);
                            ks.push(k);
                            cs.push(a * b);
                        }
                    }
                }
                Coefficients::Static(cs)
            }
            ElectrodeProfile::SheetResistance { ohm_per_square } => {
                if !(ohm_per_square.is_finite() && ohm_per_square > 0.0) {
                    return Err(Error::invalid(
                        "profile.ohm_per_square",
                        ohm_per_square,
                        "finite and > 0 Ω/□",
                    ));
                }
                for k in 0..nz {
                    js.push(0);
                    ks.push(k);
                }
                Coefficients::Line {
                    r_s: ohm_per_square,
                }
            }
        };
        let q2v = js.iter().zip(&ks).map(|(&j, &k)| q2(j, k)).collect();
        Ok(ModeSet {
            j: js,
            k: ks,
            q2: q2v,
            coef,
        })
    }

    /// γ(s) of the sheet-resistance line (None for static profiles).
    pub(crate) fn line_gamma(&self, ph: &Physics, s: C64) -> Option<C64> {
        match self.coef {
            Coefficients::Static(_) => None,
            Coefficients::Line { r_s } => Some((admittance_per_area(ph, s) * (2.0 * r_s)).sqrt()),
        }
    }

    /// E_m(s) for every retained mode.
    pub fn coefficients(&self, ph: &Physics, s: C64) -> Vec<C64> {
        match &self.coef {
            Coefficients::Static(c) => c.iter().map(|&v| C64::new(v, 0.0)).collect(),
            Coefficients::Line { .. } => {
                let g = self.line_gamma(ph, s).unwrap_or_default();
                let gl = g * ph.l;
                let th = tanhc(gl);
                self.k
                    .iter()
                    .map(|&k| {
                        if k == 0 {
                            if gl.norm() < 1e-8 {
                                C64::new(1.0, 0.0)
                            } else {
                                th / gl
                            }
                        } else {
                            let kp = k as f64 * std::f64::consts::PI / ph.l;
                            g * th * (2.0 / ph.l) / (g * g + kp * kp)
                        }
                    })
                    .collect()
            }
        }
    }
}

/// Y_a(s) = Î/V̂ per electrode area of the 1D (q = 0) problem with E = 1 \[S/m²\].
pub(crate) fn admittance_per_area(ph: &Physics, s: C64) -> C64 {
    let kr = Kernel::new(ph, 0.0, s);
    s * kr.slope_h * (0.5 * ph.kappa_e)
}
