//! Time-domain responses to every [`VoltageInput`] by numerical inversion.
//!
//! ```text
//! y(t) = L⁻¹[H(s) V̂(s)](t),  g(u) = L⁻¹[H(s)/s](u)  (unit step response)
//! constant V / step at t0:  y = V g(t − t0)
//! PRBS (piecewise constant, jumps ΔV_n at t_n):  y = Σ_{t_n < t} ΔV_n g(t − t_n)   (exact)
//! chirp (Duhamel):  y = V(0) g(t) + ∫₀ᵗ g(u) V′(t − u) du   (Gauss–Legendre, panels graded
//!                   geometrically toward u = 0 down to 1e-4/K, ≤ 1/(8 f_max) wide)
//! sine A sin(ωt + ϕ):  de Hoog inverts H V̂ directly (poles ±iω are on Re s = 0);
//!   Talbot splits y = Im(A e^{i(ωt+ϕ)} H(iω)) + L⁻¹[R](t),
//!   R(s) = H V̂ − (1/2i)[A e^{iϕ}H(iω)/(s − iω) − A e^{−iϕ}H(−iω)/(s + iω)],
//!   whose singularities are H's only (real, negative).
//! ```

use std::f64::consts::PI;

use super::inversion::{de_hoog, talbot_nodes, Inversion};
use super::ratios::C64;
use super::solution::{Coupling, ExactSolution};
use crate::beam::Beam;
use crate::error::{Error, Result};
use crate::signal::VoltageInput;

/// A scalar output of the exact solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// φ(x, y, z) \[V\].
    Phi {
        /// \[m\]
        x: f64,
        /// \[m\]
        y: f64,
        /// \[m\]
        z: f64,
    },
    /// ρ(x, y, z) = −κe ψ \[C/m³\].
    Rho {
        /// \[m\]
        x: f64,
        /// \[m\]
        y: f64,
        /// \[m\]
        z: f64,
    },
    /// Electrode charge per area q_e = κe ∂xφ(h, y, z) \[C/m²\].
    ElectrodeCharge {
        /// \[m\]
        y: f64,
        /// \[m\]
        z: f64,
    },
    /// Total charge of the x = +h electrode \[C\].
    TotalCharge,
    /// The regular part I_reg of the x = +h electrode's current \[A\]:
    /// I(t) = C_geo·dV_I/dt + I_reg(t), with C_geo =
    /// [`ExactSolution::geometric_capacitance`]. The first term is the
    /// displacement current that charges the dielectric at once: for a step
    /// of ΔV it is a δ of weight C_geo·ΔV (the charge C_geo·ΔV appears at
    /// t = 0⁺), which no numerical inversion can return; it is split off
    /// analytically, Î_reg = s(Q̂ − C_geo)V̂, and only I_reg is inverted.
    /// I_reg(0⁺) = E_00·ΔV/R_bulk after a step (the bulk conducts at once).
    CurrentRegular,
    /// Bending moment M_zy(z) \[paper Eq (51)\] \[N·m\].
    Moment {
        /// \[m\]
        z: f64,
        /// Stress coupling.
        coupling: Coupling,
    },
    /// Small-deflection tip \[m\] \[paper Eq (59)\].
    Tip {
        /// Stress coupling.
        coupling: Coupling,
        /// Bending stiffness and length.
        beam: Beam,
    },
}

/// Gauss–Legendre nodes and weights on \[0, 1\], 8 points.
fn gl8() -> ([f64; 8], [f64; 8]) {
    let x = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    let w = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let mut n = [0.0; 8];
    let mut ww = [0.0; 8];
    for i in 0..4 {
        n[i] = 0.5 * (1.0 - x[3 - i]);
        ww[i] = 0.5 * w[3 - i];
        n[7 - i] = 0.5 * (1.0 + x[3 - i]);
        ww[7 - i] = 0.5 * w[3 - i];
    }
    (n, ww)
}

impl ExactSolution {
    /// H(s) = quantity/V̂ at `s`.
    pub fn transfer(&self, q: &Quantity, s: C64) -> Result<C64> {
        match *q {
            Quantity::Phi { x, y, z } => Ok(self.field_hat(x, y, z, s)?.phi),
            Quantity::Rho { x, y, z } => Ok(self.field_hat(x, y, z, s)?.rho),
            Quantity::ElectrodeCharge { y, z } => self.electrode_charge_hat(y, z, s),
            Quantity::TotalCharge => Ok(self.total_charge_hat(s)),
            Quantity::CurrentRegular => {
                Ok((self.total_charge_hat(s) - self.geometric_capacitance()) * s)
            }
            Quantity::Moment { z, coupling } => self.moment_hat(z, s, coupling),
            Quantity::Tip { coupling, beam } => self.tip_hat(s, coupling, &beam),
        }
    }

    /// The input as a sum of weighted unit-step responses w·g(u) (all inputs but sine).
    fn step_pieces(&self, input: &VoltageInput, t: f64) -> Vec<(f64, f64)> {
        match *input {
            VoltageInput::Constant { value } => vec![(value, t)],
            VoltageInput::Step { value, t0 } => {
                if t > t0 {
                    vec![(value, t - t0)]
                } else {
                    vec![]
                }
            }
            VoltageInput::Prbs { bit_time, .. } => {
                let mut out = vec![];
                let mut prev = 0.0;
                let mut n = 0u64;
                while (n as f64) * bit_time < t {
                    let tn = n as f64 * bit_time;
                    let v = input.at(tn + 0.5 * bit_time);
                    if v != prev {
                        out.push((v - prev, t - tn));
                        prev = v;
                    }
                    n += 1;
                }
                out
            }
            VoltageInput::Chirp { f0, f1, .. } => {
                let mut out = vec![];
                let v0 = input.at(0.0);
                if v0 != 0.0 {
                    out.push((v0, t));
                }
                let fmax = f0.abs().max(f1.abs()).max(1.0 / t);
                let mut cuts = vec![0.0, t];
                let mut u = t;
                let umin = (1e-4 / self.ph.k).min(1e-3 * t);
                while u > umin {
                    u *= 0.5;
                    cuts.push(u);
                }
                let n_uni = (8.0 * fmax * t).ceil() as usize;
                cuts.extend((1..n_uni).map(|i| t * i as f64 / n_uni as f64));
                cuts.sort_by(f64::total_cmp);
                cuts.dedup();
                let (gx, gw) = gl8();
                for w in cuts.windows(2) {
                    let len = w[1] - w[0];
                    for (x, wt) in gx.iter().zip(&gw) {
                        let uq = w[0] + len * x;
                        out.push((len * wt * input.derivative(t - uq), uq));
                    }
                }
                out
            }
            VoltageInput::Sine { .. } => vec![],
        }
    }

    /// The linear functional y(t) = Σ Re(c_n H(s_n)) of the fixed-Talbot route.
    pub(crate) fn talbot_functional(
        &self,
        input: &VoltageInput,
        t: f64,
        nodes: usize,
    ) -> Result<Vec<(C64, C64)>> {
        input.validate()?;
        Inversion::Talbot { nodes }.validate()?;
        if !(t.is_finite() && t >= 0.0) {
            return Err(Error::invalid("t", t, "finite and ≥ 0 s"));
        }
        if t == 0.0 {
            return Ok(vec![]);
        }
        let mut out = vec![];
        if let VoltageInput::Sine {
            amplitude,
            frequency,
            phase,
        } = *input
        {
            let om = 2.0 * PI * frequency;
            let iw = C64::new(0.0, om);
            let ae = C64::from_polar(amplitude, phase);
            let vhat =
                |s: C64| (s * phase.sin() + om * phase.cos()) * amplitude / (s * s + om * om);
            let mut c_iw = C64::new(0.0, -1.0) * C64::from_polar(amplitude, om * t + phase);
            let two_i = C64::new(0.0, 2.0);
            for (s, w) in talbot_nodes(t, nodes) {
                out.push((s, w * vhat(s)));
                c_iw -= w * ae / (two_i * (s - iw));
                c_iw += (w * ae.conj() / (two_i * (s + iw))).conj();
            }
            out.push((iw, c_iw));
            return Ok(out);
        }
        for (wt, u) in self.step_pieces(input, t) {
            if u > 0.0 {
                out.extend(
                    talbot_nodes(u, nodes)
                        .into_iter()
                        .map(|(s, w)| (s, w * wt / s)),
                );
            }
        }
        Ok(out)
    }

    /// `quantity` at time `t` \[s\] for input `input`, by `method`.
    ///
    /// ```
    /// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let ex = ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    /// let q = Quantity::Phi { x: 0.5 * p.h, y: 0.0, z: 0.0 };
    /// let v = VoltageInput::Constant { value: 1.0 };
    /// // At t = 1 µs ≪ 1/K the membrane is still a dielectric: φ = V x/(2h).
    /// let phi = ex.response(&q, &v, 1e-6, Inversion::Talbot { nodes: 24 }).unwrap();
    /// assert!((phi - 0.25).abs() < 1e-6);
    /// ```
    pub fn response(
        &self,
        quantity: &Quantity,
        input: &VoltageInput,
        t: f64,
        method: Inversion,
    ) -> Result<f64> {
        method.validate()?;
        let v = match method {
            Inversion::Talbot { nodes } => {
                let mut acc = 0.0;
                for (s, c) in self.talbot_functional(input, t, nodes)? {
                    acc += (c * self.transfer(quantity, s)?).re;
                }
                acc
            }
            Inversion::DeHoog { terms, tol } => {
                input.validate()?;
                if !(t.is_finite() && t >= 0.0) {
                    return Err(Error::invalid("t", t, "finite and ≥ 0 s"));
                }
                if t == 0.0 {
                    return Ok(0.0);
                }
                if let VoltageInput::Sine {
                    amplitude,
                    frequency,
                    phase,
                } = *input
                {
                    let om = 2.0 * PI * frequency;
                    let f = |s: C64| -> Result<C64> {
                        let vh =
                            (s * phase.sin() + om * phase.cos()) * amplitude / (s * s + om * om);
                        Ok(self.transfer(quantity, s)? * vh)
                    };
                    de_hoog(&f, t, terms, tol)?
                } else {
                    let f = |s: C64| -> Result<C64> { Ok(self.transfer(quantity, s)? / s) };
                    let mut acc = 0.0;
                    for (wt, u) in self.step_pieces(input, t) {
                        if u > 0.0 {
                            acc += wt * de_hoog(&f, u, terms, tol)?;
                        }
                    }
                    acc
                }
            }
        };
        crate::error::finite("exact.response", "time-domain value", v)
    }
}
