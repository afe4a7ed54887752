//! The discrete steady state for a constant voltage, by direct Newton.
//!
//! A zero Scharfetter–Gummel flux means c_{i+1}/cᵢ = e^{−(ϕ_{i+1} − ϕᵢ)}, and
//! with blocking electrodes every face flux vanishes at steady state, so the
//! discrete steady state is exactly cᵢ = e^{μ − ϕᵢ}. The unknowns are ϕ and
//! the constant μ:
//!
//! ```text
//! −(Lϕ)ᵢ − Vᵢ(e^{μ−ϕᵢ} − 1) = 0 (interior),  ϕ₀ = −v/2,  ϕₙ = v/2
//! Σ Vᵢ e^{μ−ϕᵢ} = Σ Vᵢ                       (conserved cation number)
//! ```
//!
//! Newton on the bordered system (tridiagonal block + one row and column),
//! solved by two Thomas sweeps; each update is scaled so that no component
//! moves by more than one thermal voltage (the exponential nonlinearity).
//!
//! With the options of [`super::DoubleLayer`]: a steric limit replaces
//! e^{μ−ϕᵢ} by the Bikerman cᵢ = c_ν(ϕᵢ − μ), the exact zero-flux state of the
//! modified Scharfetter–Gummel flux (dcᵢ/dμ = cᵢ(1 − νcᵢ) replaces cᵢ in the
//! Jacobian); a Stern layer replaces the electrode rows by the Robin rows
//! ϕₙ + δ q̃₊ = v/2, ϕ₀ + δ q̃₋ = −v/2, q̃± the half-cell Poisson balances;
//! without a guess it continues from the state at v/2 (recursively, down to
//! |v| ≤ 4).
//!
//! With a Faradaic leak the steady state carries a uniform current and is no
//! longer a Boltzmann (zero-flux) state: it is the root of the stage residual
//! of `operator.rs` with zero mass, R(c, ϕ) = 0 (flux divergence with the
//! leak faces, Poisson with the electrode rows), by the damped Newton of the
//! time stages ([`super::newton`]), started from the blocking steady state at
//! the same voltage; the result is accepted only if it carries one current
//! (i₊ = −i₋ to 1e-8). Otherwise (Newton stalls at high bias, e.g. 2.3 V
//! without a Stern layer) the state comes from time stepping to steady state
//! ([`Pnp1d::run_to_steady`], tol 1e-9), polished by the same Newton. Zero
//! mass is admissible: the leak fixes the cation number, so the Jacobian is
//! regular.

use super::double_layer::{bikerman_c, DoubleLayer};
use super::driver::{Field, Pnp1d};
use super::newton::{self, NewtonOptions};
use super::operator::Stage;
use crate::error::{Error, Result};
use crate::linalg::thomas;

const MAX_ITER: usize = 400;

impl Pnp1d {
    /// The discrete steady state at `volts` \[V\]; `guess` (e.g. the previous
    /// point of a sweep) is rescaled to the new voltage.
    pub fn steady(&self, volts: f64, guess: Option<&Field>) -> Result<Field> {
        let vt = self.scales().thermal_voltage;
        let v = volts / vt;
        if !(v.is_finite() && v.abs() <= 400.0) {
            return Err(Error::invalid(
                "pnp.voltage",
                volts,
                &format!("|V| <= 400 RT/F = {:.3} V", 400.0 * vt),
            ));
        }
        if guess.is_none()
            && self.double_layer().faradaic.is_none()
            && self.double_layer().delta() > 0.0
            && v.abs() > 4.0
        {
            // Continuation in v: from the Dirichlet start the Robin rows see
            // C⁺ ~ e^{|v|/2} at the electrode, where ∂(mass)/∂μ cancels to
            // rounding; from the half-voltage state the start is mild.
            let half = self.steady(0.5 * volts, None)?;
            return self.steady(volts, Some(&half));
        }
        let m = self.mesh();
        let n = m.len() - 1;
        let (mut phi, mut mu) = match guess {
            Some(g) if g.voltage != 0.0 && g.phi.len() == n + 1 => {
                let r = volts / g.voltage;
                let j = n / 2;
                // μ = ϕⱼ − u(cⱼ), u = ln c⁻¹ dilute, ln((1/c − ν)/(1 − ν)) steric.
                let u = match self.double_layer().steric {
                    None => -g.c[j].ln(),
                    Some(st) => ((1.0 / g.c[j] - st.nu) / (1.0 - st.nu)).ln(),
                };
                let mu = (g.phi[j] - u) * r;
                (g.phi.iter().map(|p| p * r).collect::<Vec<f64>>(), mu)
            }
            _ => {
                let mut p = vec![0.0; n + 1];
                p[n] = 0.5 * v;
                p[0] = -0.5 * v;
                (p, 0.0)
            }
        };
        let dl = *self.double_layer();
        if dl.faradaic.is_some() {
            return self.steady_with_leak(volts);
        }
        let (delta, nu) = (dl.delta(), dl.nu());
        // c(ϕ, μ) and dc/dμ; the dilute branch is the historical expression.
        let conc = |p: f64, mu: f64| match dl.steric {
            None => (mu - p).exp(),
            Some(_) => bikerman_c(p - mu, nu),
        };
        let dcdmu = |c: f64| match dl.steric {
            None => c,
            Some(_) => c * (1.0 - nu * c),
        };
        let total: f64 = m.vol.iter().sum();
        let (mut sub, mut diag, mut sup) = (vec![0.0; n + 1], vec![1.0; n + 1], vec![0.0; n + 1]);
        let mut last = f64::INFINITY;
        for _ in 0..MAX_ITER {
            let c: Vec<f64> = phi.iter().map(|&p| conc(p, mu)).collect();
            let w: Vec<f64> = c.iter().map(|&c| dcdmu(c)).collect();
            let mut g = vec![0.0; n + 1];
            let mut bcol = vec![0.0; n + 1];
            g[0] = phi[0] + 0.5 * v;
            g[n] = phi[n] - 0.5 * v;
            if dl.stern.is_some() {
                // Robin rows: ϕ₀ + δ q̃₋ + v/2 = 0, ϕₙ + δ q̃₊ − v/2 = 0.
                let (i0, i1) = (1.0 / m.dx[0], 1.0 / m.dx[n - 1]);
                g[0] += delta * (-(phi[1] - phi[0]) * i0 - m.vol[0] * (c[0] - 1.0));
                g[n] += delta * ((phi[n] - phi[n - 1]) * i1 - m.vol[n] * (c[n] - 1.0));
                diag[0] = 1.0 + delta * (i0 + m.vol[0] * w[0]);
                sup[0] = -delta * i0;
                bcol[0] = -delta * m.vol[0] * w[0];
                diag[n] = 1.0 + delta * (i1 + m.vol[n] * w[n]);
                sub[n] = -delta * i1;
                bcol[n] = -delta * m.vol[n] * w[n];
            }
            for i in 1..n {
                g[i] = -(phi[i + 1] - phi[i]) / m.dx[i] + (phi[i] - phi[i - 1]) / m.dx[i - 1]
                    - m.vol[i] * (c[i] - 1.0);
                sub[i] = -1.0 / m.dx[i - 1];
                sup[i] = -1.0 / m.dx[i];
                diag[i] = 1.0 / m.dx[i] + 1.0 / m.dx[i - 1] + m.vol[i] * w[i];
                bcol[i] = -m.vol[i] * w[i];
            }
            let nres = (m.integral(&c) - total) / total;
            let mut y: Vec<f64> = g.iter().map(|x| -x).collect();
            thomas(&sub, &diag, &sup, &mut y);
            let mut z = bcol;
            thomas(&sub, &diag, &sup, &mut z);
            // Constraint row: ∂/∂ϕᵢ = −Vᵢwᵢ/ΣV, ∂/∂μ = ΣVw/ΣV (w = dc/dμ).
            let e_dot = |y: &[f64]| -> f64 {
                (0..=n).map(|i| -m.vol[i] * w[i] * y[i]).sum::<f64>() / total
            };
            let dd = m.integral(&w) / total;
            let dmu = (-nres - e_dot(&y)) / (dd - e_dot(&z));
            let dphi: Vec<f64> = y.iter().zip(&z).map(|(y, z)| y - z * dmu).collect();
            let big = dphi.iter().fold(dmu.abs(), |a, d| a.max(d.abs()));
            if !big.is_finite() {
                return Err(Error::NonFinite {
                    stage: "pnp steady".into(),
                    quantity: "Newton update".into(),
                    value: big,
                });
            }
            let lam = if big > 1.0 { 1.0 / big } else { 1.0 };
            for (p, d) in phi.iter_mut().zip(&dphi) {
                *p += lam * d;
            }
            mu += lam * dmu;
            last = big;
            if lam == 1.0 && big <= 1e-11 * (1.0 + 0.5 * v.abs()) {
                let c = phi.iter().map(|&p| conc(p, mu)).collect();
                return Ok(Field {
                    t: f64::INFINITY,
                    voltage: volts,
                    c,
                    phi,
                });
            }
        }
        Err(Error::NoConvergence {
            solver: "pnp steady Newton".into(),
            iterations: MAX_ITER,
            residual: last,
            tolerance: 1e-11 * (1.0 + 0.5 * v.abs()),
        })
    }
}

impl Pnp1d {
    /// The discrete linear (Eq 12) steady state on the same mesh: c − 1 = −ϕ,
    /// −Lϕ + Vϕ = 0, ϕ(±a h) = ±v/2 — the grid-matched counterpart of
    /// [`super::linear::linear_charge`] (c may be negative; it is reported).
    /// With a Stern layer the electrode rows are the same Robin rows as in
    /// [`Pnp1d::steady`] (the linear counterpart with the same Stern layer,
    /// charge → q_lin/(1 + δ)); a steric limit is not linearised (the
    /// counterpart stays the dilute Eq 12 state).
    pub fn steady_linear(&self, volts: f64) -> Field {
        let v = volts / self.scales().thermal_voltage;
        let m = self.mesh();
        let n = m.len() - 1;
        let (mut sub, mut diag, mut sup) = (vec![0.0; n + 1], vec![1.0; n + 1], vec![0.0; n + 1]);
        let mut r = vec![0.0; n + 1];
        r[0] = -0.5 * v;
        r[n] = 0.5 * v;
        for i in 1..n {
            sub[i] = -1.0 / m.dx[i - 1];
            sup[i] = -1.0 / m.dx[i];
            diag[i] = 1.0 / m.dx[i] + 1.0 / m.dx[i - 1] + m.vol[i];
        }
        if let Some(st) = self.double_layer().stern {
            // ϕ₀ + δ q̃₋ = −v/2 and ϕₙ + δ q̃₊ = v/2 with c − 1 = −ϕ.
            let (d, i0, i1) = (st.delta, 1.0 / m.dx[0], 1.0 / m.dx[n - 1]);
            diag[0] = 1.0 + d * (i0 + m.vol[0]);
            sup[0] = -d * i0;
            diag[n] = 1.0 + d * (i1 + m.vol[n]);
            sub[n] = -d * i1;
        }
        thomas(&sub, &diag, &sup, &mut r);
        let c = r.iter().map(|p| 1.0 - p).collect();
        Field {
            t: f64::INFINITY,
            voltage: volts,
            c,
            phi: r,
        }
    }
}

/// Newton settings of the leaky steady state: updates below 1e-10 relative
/// (1e-12 absolute), well above the rounding floor of the Debye-layer updates.
const LEAK_NEWTON: NewtonOptions = NewtonOptions {
    max_iter: 60,
    tol: 1.0,
    atol_c: 1e-12,
    atol_phi: 1e-12,
    rtol: 1e-10,
};

impl Pnp1d {
    /// The steady state with a Faradaic leak at `volts` (see the module doc).
    fn steady_with_leak(&self, volts: f64) -> Result<Field> {
        let vt = self.scales().thermal_voltage;
        let blocking = self.clone().with_double_layer(DoubleLayer {
            faradaic: None,
            ..*self.double_layer()
        })?;
        let guess = blocking.steady(volts, None)?;
        let solve = |c: &mut Vec<f64>, phi: &mut Vec<f64>| {
            let zero = vec![0.0; c.len()];
            let st = Stage {
                mesh: self.mesh(),
                mass: 0.0,
                theta_k: 1.0,
                rhs: &zero,
                v: volts / vt,
                source: None,
                layer: *self.double_layer(),
                leak: self.leak(),
            };
            newton::solve(&st, c, phi, &LEAK_NEWTON).is_ok()
        };
        // A steady state carries one current: i₊ = −i₋ (to 1e-8). Newton from
        // the blocking state can stall on a state that is not one at high
        // bias (seen at 2.3 V without a Stern layer: i₋ = 0); the check
        // catches it.
        let steady = |c: &[f64], phi: &[f64]| {
            let f = Field {
                t: f64::INFINITY,
                voltage: volts,
                c: c.to_vec(),
                phi: phi.to_vec(),
            };
            let (ip, im) = self.faradaic_current(&f);
            (ip.is_finite() && (ip + im).abs() <= 1e-8 * ip.abs().max(im.abs())).then_some(f)
        };
        let (mut c, mut phi) = (guess.c, guess.phi);
        if solve(&mut c, &mut phi) {
            if let Some(f) = steady(&c, &phi) {
                return Ok(f);
            }
        }
        // Otherwise: time stepping to steady state (adaptive TR-BDF2 from
        // C⁺ = C⁻), polished by the same Newton.
        let (f, _) = self.run_to_steady(volts, 1e-9, &super::StepOptions::default())?;
        let (mut c, mut phi) = (f.c.clone(), f.phi.clone());
        if solve(&mut c, &mut phi) {
            if let Some(p) = steady(&c, &phi) {
                return Ok(p);
            }
        }
        steady(&f.c, &f.phi).ok_or_else(|| Error::NoConvergence {
            solver: "pnp steady with a Faradaic leak (i₊ = −i₋ after time stepping)".into(),
            iterations: 0,
            residual: volts,
            tolerance: 1e-8,
        })
    }
}
