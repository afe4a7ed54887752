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

use super::driver::{Field, Pnp1d};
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
        let m = self.mesh();
        let n = m.len() - 1;
        let (mut phi, mut mu) = match guess {
            Some(g) if g.voltage != 0.0 && g.phi.len() == n + 1 => {
                let r = volts / g.voltage;
                let j = n / 2;
                let mu = (g.c[j].ln() + g.phi[j]) * r;
                (g.phi.iter().map(|p| p * r).collect::<Vec<f64>>(), mu)
            }
            _ => {
                let mut p = vec![0.0; n + 1];
                p[n] = 0.5 * v;
                p[0] = -0.5 * v;
                (p, 0.0)
            }
        };
        let total: f64 = m.vol.iter().sum();
        let (mut sub, mut diag, mut sup) = (vec![0.0; n + 1], vec![1.0; n + 1], vec![0.0; n + 1]);
        let mut last = f64::INFINITY;
        for _ in 0..MAX_ITER {
            let c: Vec<f64> = phi.iter().map(|p| (mu - p).exp()).collect();
            let mut g = vec![0.0; n + 1];
            let mut bcol = vec![0.0; n + 1];
            g[0] = phi[0] + 0.5 * v;
            g[n] = phi[n] - 0.5 * v;
            for i in 1..n {
                g[i] = -(phi[i + 1] - phi[i]) / m.dx[i] + (phi[i] - phi[i - 1]) / m.dx[i - 1]
                    - m.vol[i] * (c[i] - 1.0);
                sub[i] = -1.0 / m.dx[i - 1];
                sup[i] = -1.0 / m.dx[i];
                diag[i] = 1.0 / m.dx[i] + 1.0 / m.dx[i - 1] + m.vol[i] * c[i];
                bcol[i] = -m.vol[i] * c[i];
            }
            let nres = (m.integral(&c) - total) / total;
            let mut y: Vec<f64> = g.iter().map(|x| -x).collect();
            thomas(&sub, &diag, &sup, &mut y);
            let mut z = bcol;
            thomas(&sub, &diag, &sup, &mut z);
            // Constraint row: ∂/∂ϕᵢ = −Vᵢcᵢ/ΣV, ∂/∂μ = ΣVc/ΣV.
            let e_dot = |w: &[f64]| -> f64 {
                (0..=n).map(|i| -m.vol[i] * c[i] * w[i]).sum::<f64>() / total
            };
            let dd = m.integral(&c) / total;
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
                let c = phi.iter().map(|p| (mu - p).exp()).collect();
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
