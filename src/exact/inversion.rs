//! Numerical inverse Laplace transforms: fixed Talbot \[AbateValko2004\] and
//! de Hoog–Knight–Stokes \[deHoog1982\].
//!
//! ```text
//! fixed Talbot, M nodes [AbateValko2004 Eqs (2.14)–(2.16)]:
//!   r = 2M/(5t),  θ_k = kπ/M,  s_0 = r,  s_k = rθ_k(cot θ_k + i),
//!   σ_k = θ_k + (θ_k cot θ_k − 1) cot θ_k,
//!   f(t) ≈ (r/M)[½ F(r) e^{rt} + Σ_{k=1}^{M−1} Re(e^{t s_k} F(s_k)(1 + iσ_k))]
//! de Hoog, 2M + 1 terms on the Bromwich line s_k = γ + ikπ/T, T = 2t,
//!   γ = α − ln(tol)/(2T): the Fourier series Σ' F(s_k) z^k, z = e^{iπt/T},
//!   accelerated by its continued fraction from the quotient–difference
//!   algorithm, with the improved remainder of [deHoog1982 Eq (2.9)].
//! ```
//!
//! Talbot needs F analytic off the negative real axis (true of every
//! transfer function here: the spectrum is real and negative); it is linear
//! in F, so it is written as weights on nodes and reused across all modes
//! and grid points. de Hoog only needs F analytic right of Re s = α
//! (α = 0 here, also for a sine input); it is nonlinear in F and used per
//! scalar, as the independent check.

use serde::{Deserialize, Serialize};

use super::ratios::C64;
use crate::error::{Error, Result};

/// A numerical inverse Laplace transform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Inversion {
    /// Fixed Talbot with `nodes` = M contour nodes \[AbateValko2004\].
    Talbot {
        /// M (≥ 4; ~0.6M significant digits until round-off, best near 24 in f64).
        nodes: usize,
    },
    /// de Hoog–Knight–Stokes with 2·`terms` + 1 Fourier terms \[deHoog1982\].
    DeHoog {
        /// M of the diagonal Padé approximant (≥ 2).
        terms: usize,
        /// Target discretisation error (sets γ), in (1e-16, 1e-2).
        tol: f64,
    },
}

impl Inversion {
    /// The two methods at the settings the tests verify.
    pub const ALL: [Inversion; 2] = [
        Inversion::Talbot { nodes: 24 },
        Inversion::DeHoog {
            terms: 24,
            tol: 1e-15,
        },
    ];

    /// Stable name.
    pub fn name(&self) -> &'static str {
        match self {
            Inversion::Talbot { .. } => "talbot",
            Inversion::DeHoog { .. } => "de_hoog",
        }
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Inversion::Talbot { nodes } if !(4..=200).contains(&nodes) => {
                Err(Error::invalid("inversion.nodes", nodes, "4 ..= 200"))
            }
            Inversion::DeHoog { terms, .. } if !(2..=200).contains(&terms) => {
                Err(Error::invalid("inversion.terms", terms, "2 ..= 200"))
            }
            Inversion::DeHoog { tol, .. } if !(tol > 1e-16 && tol < 1e-2) => {
                Err(Error::invalid("inversion.tol", tol, "(1e-16, 1e-2)"))
            }
            _ => Ok(()),
        }
    }
}

/// Fixed-Talbot nodes and weights for time `t` > 0: f(t) ≈ Σ Re(w_k F(s_k)).
pub(crate) fn talbot_nodes(t: f64, m: usize) -> Vec<(C64, C64)> {
    use std::f64::consts::PI;
    let r = 2.0 * m as f64 / (5.0 * t);
    let mut out = Vec::with_capacity(m);
    out.push((
        C64::new(r, 0.0),
        C64::new(0.5 * (r * t).exp() * r / m as f64, 0.0),
    ));
    for k in 1..m {
        let th = k as f64 * PI / m as f64;
        let cot = 1.0 / th.tan();
        let s = C64::new(r * th * cot, r * th);
        let sigma = th + (th * cot - 1.0) * cot;
        let w = (s * t).exp() * C64::new(1.0, sigma) * (r / m as f64);
        out.push((s, w));
    }
    out
}

/// f(t) by de Hoog–Knight–Stokes from F on the Bromwich line right of Re s = 0.
pub(crate) fn de_hoog(f: &dyn Fn(C64) -> Result<C64>, t: f64, m: usize, tol: f64) -> Result<f64> {
    use std::f64::consts::PI;
    let big_t = 2.0 * t;
    let gamma = -tol.ln() / (2.0 * big_t);
    let n = 2 * m + 1;
    let a: Vec<C64> = (0..n)
        .map(|k| f(C64::new(gamma, k as f64 * PI / big_t)))
        .collect::<Result<_>>()?;
    // Quotient–difference table [deHoog1982 §2]; a_0 is halved.
    let mut a0 = a.clone();
    a0[0] *= 0.5;
    let mut e = vec![vec![C64::default(); m + 1]; n];
    let mut q = vec![vec![C64::default(); m + 1]; n];
    for i in 0..n - 1 {
        q[i][1] = a0[i + 1] / a0[i];
    }
    for r in 1..=m {
        for i in 0..(2 * (m - r) + 1) {
            e[i][r] = q[i + 1][r] - q[i][r] + e[i + 1][r - 1];
        }
        if r < m {
            for i in 0..(2 * (m - r)) {
                q[i][r + 1] = q[i + 1][r] * e[i + 1][r] / e[i][r];
            }
        }
    }
    let mut d = vec![C64::default(); n];
    d[0] = a0[0];
    for r in 1..=m {
        d[2 * r - 1] = -q[0][r];
        d[2 * r] = -e[0][r];
    }
    let z = C64::new(0.0, PI * t / big_t).exp();
    let (mut a_prev, mut a_cur) = (C64::default(), d[0]);
    let (mut b_prev, mut b_cur) = (C64::new(1.0, 0.0), C64::new(1.0, 0.0));
    for di in d.iter().take(2 * m).skip(1) {
        let an = a_cur + *di * z * a_prev;
        let bn = b_cur + *di * z * b_prev;
        (a_prev, a_cur, b_prev, b_cur) = (a_cur, an, b_cur, bn);
    }
    let hb = (C64::new(1.0, 0.0) + (d[2 * m - 1] - d[2 * m]) * z) * 0.5;
    let rem = -hb * (C64::new(1.0, 0.0) - (C64::new(1.0, 0.0) + d[2 * m] * z / (hb * hb)).sqrt());
    let an = a_cur + rem * a_prev;
    let bn = b_cur + rem * b_prev;
    let v = (gamma * t).exp() / big_t * (an / bn).re;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::NonFinite {
            stage: "exact.de_hoog".into(),
            quantity: format!("f(t = {t:e})"),
            value: v,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both methods on transforms with known inverses: 1/(s+1) → e^{−t},
    /// 1/s → 1, ω/(s²+ω²) → sin ωt (de Hoog only: poles on the imaginary axis).
    /// Seen: Talbot M = 24 max error 3e-13; de Hoog M = 24 5e-13.
    #[test]
    fn inversion_known_pairs_accurate() {
        for &t in &[0.01, 0.3, 1.0, 7.0] {
            let tal = |f: &dyn Fn(C64) -> C64| {
                talbot_nodes(t, 24)
                    .iter()
                    .map(|(s, w)| (w * f(*s)).re)
                    .sum::<f64>()
            };
            let e1 = (tal(&|s| 1.0 / (s + 1.0)) - (-t).exp()).abs();
            let e2 = (tal(&|s| 1.0 / s) - 1.0).abs();
            assert!(e1 < 1e-11 && e2 < 1e-11, "talbot t = {t}: {e1:e} {e2:e}");
            let dh = |f: &dyn Fn(C64) -> C64| de_hoog(&|s| Ok(f(s)), t, 24, 1e-15).unwrap();
            let e3 = (dh(&|s| 1.0 / (s + 1.0)) - (-t).exp()).abs();
            let e4 = (dh(&|s| 1.0 / s) - 1.0).abs();
            let e5 = (dh(&|s| 2.0 / (s * s + 4.0)) - (2.0 * t).sin()).abs();
            assert!(
                e3 < 1e-10 && e4 < 1e-10 && e5 < 1e-9,
                "de Hoog t = {t}: {e3:e} {e4:e} {e5:e}"
            );
        }
    }
}
