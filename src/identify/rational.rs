//! Reduced-order transfer function: a rational model with a few real poles
//! fitted to a sampled frequency response.
//!
//! ```text
//! H(s) ≈ d + r₀/s · [pole_at_zero] + Σ_{i=1}^{n} r_i/(s + λ_i),   λ_i = λ_min + e^{θ_i} > 0
//! min_θ Σ_k |H_fit(iω_k) − H(iω_k)|²/|H(iω_k)|²
//! ```
//!
//! The method is variable projection \[GolubPereyra1973\]: for fixed poles
//! the residues and d are a linear least-squares problem (real unknowns,
//! real and imaginary parts stacked, SVD solve), so Levenberg–Marquardt
//! ([`super::lm`]) moves only the n log-poles. It is the equivalent of
//! vector fitting for real poles; the exact engine's poles are real and
//! negative (the zeros of D(s), [`crate::exact`] step 8, and of cosh γL
//! for the sheet-resistance line), so the parametrisation is stable by
//! construction (λ > 0). Several log-spaced starts are tried; the best
//! relative fit wins.
//!
//! # References
//!
//! - `[GolubPereyra1973]` G. H. Golub, V. Pereyra, *The differentiation of
//!   pseudo-inverses and nonlinear least squares problems whose variables
//!   separate*, SIAM J. Numer. Anal. 10 (1973) 413–432.
//! - `[Gustavsen1999]` B. Gustavsen, A. Semlyen, *Rational approximation of
//!   frequency domain responses by vector fitting*, IEEE Trans. Power
//!   Delivery 14 (1999) 1052–1061.

use nalgebra::{DMatrix, DVector};

use super::lm::{minimise, LmOptions};
use crate::error::{Error, Result};
use crate::exact::C64;

/// A fitted rational model.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalModel {
    /// Poles \[1/s\], real, ascending in |p| (0 first when `pole_at_zero`).
    pub poles: Vec<f64>,
    /// Residue of each pole (units of H·s⁻¹).
    pub residues: Vec<f64>,
    /// Direct term d (units of H).
    pub direct: f64,
}

impl RationalModel {
    /// H(s).
    pub fn eval(&self, s: C64) -> C64 {
        self.poles
            .iter()
            .zip(&self.residues)
            .fold(C64::new(self.direct, 0.0), |acc, (&p, &r)| {
                acc + r / (s - p)
            })
    }

    /// max_k |H_fit(s_k) − h_k|/|h_k|.
    pub fn max_relative_error(&self, s: &[C64], h: &[C64]) -> f64 {
        s.iter()
            .zip(h)
            .map(|(&sk, &hk)| (self.eval(sk) - hk).norm() / hk.norm())
            .fold(0.0, f64::max)
    }
}

/// The columns of the linear problem at poles `lam` (λ > 0, pole −λ).
fn basis(s: &[C64], h: &[C64], lam: &[f64], pole_at_zero: bool) -> DMatrix<f64> {
    let ncol = 1 + usize::from(pole_at_zero) + lam.len();
    let m = s.len();
    let mut a = DMatrix::zeros(2 * m, ncol);
    for (k, (&sk, &hk)) in s.iter().zip(h).enumerate() {
        let w = 1.0 / hk.norm();
        let mut cols = vec![C64::new(1.0, 0.0)];
        if pole_at_zero {
            cols.push(1.0 / sk);
        }
        cols.extend(lam.iter().map(|&l| 1.0 / (sk + l)));
        for (c, v) in cols.iter().enumerate() {
            a[(k, c)] = v.re * w;
            a[(m + k, c)] = v.im * w;
        }
    }
    a
}

fn target(h: &[C64]) -> DVector<f64> {
    let m = h.len();
    let mut b = DVector::zeros(2 * m);
    for (k, hk) in h.iter().enumerate() {
        let w = 1.0 / hk.norm();
        b[k] = hk.re * w;
        b[m + k] = hk.im * w;
    }
    b
}

fn solve_linear(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>> {
    let fail = |what: String| Error::NonFinite {
        stage: "identify.rational".into(),
        quantity: format!("linear residue solve: {what}"),
        value: f64::NAN,
    };
    if a.iter().any(|v| !v.is_finite()) {
        return Err(fail("non-finite basis".into()));
    }
    // Bounded iterations: an SVD that does not converge is an error, not a hang.
    nalgebra::linalg::SVD::try_new(a.clone(), true, true, 5.0 * f64::EPSILON, 10_000)
        .ok_or_else(|| fail("SVD did not converge".into()))?
        .solve(b, 1e-13)
        .map_err(|e| fail(e.to_string()))
}

/// Fits up to `n_poles` real poles (plus a pole at 0 when `pole_at_zero`)
/// to samples `h` of a response at `s` (|h| > 0). `n_poles` ≥ 1, samples ≥
/// 2 × unknowns. A pole the data do not need (it ends at the floor λ_min,
/// a second pole at s ≈ 0) is dropped and the fit repeated with one fewer,
/// so the model may hold fewer than `n_poles`.
pub fn fit_rational(
    s: &[C64],
    h: &[C64],
    n_poles: usize,
    pole_at_zero: bool,
) -> Result<RationalModel> {
    let mut n = n_poles;
    loop {
        let (m, at_floor) = fit_exactly(s, h, n, pole_at_zero)?;
        if !at_floor || n == 1 {
            return Ok(m);
        }
        n -= 1;
    }
}

/// The fit with exactly `n_poles` real poles; and whether one of them ended
/// at the floor (within 10 λ_min).
fn fit_exactly(
    s: &[C64],
    h: &[C64],
    n_poles: usize,
    pole_at_zero: bool,
) -> Result<(RationalModel, bool)> {
    let unknowns = 1 + usize::from(pole_at_zero) + 2 * n_poles;
    if n_poles == 0 || s.len() != h.len() || 2 * s.len() < unknowns {
        return Err(Error::invalid(
            "rational.n_poles",
            n_poles,
            &format!(
                "≥ 1 with at least {unknowns} real data (samples {})",
                s.len()
            ),
        ));
    }
    if h.iter().any(|v| !(v.norm().is_finite() && v.norm() > 0.0)) {
        return Err(Error::invalid(
            "rational.h",
            "a zero or non-finite sample",
            "finite, ≠ 0",
        ));
    }
    let b = target(h);
    let w: Vec<f64> = s.iter().map(|v| v.norm()).collect();
    let (wlo, whi) = (
        w.iter().cloned().fold(f64::INFINITY, f64::min).max(1e-300),
        w.iter().cloned().fold(0.0, f64::max),
    );
    // λ = λ_min + e^θ: a pole the data do not need stops at −λ_min (1e-6 of
    // the lowest ω) with a negligible residue instead of merging with s = 0.
    let lam_min = 1e-6 * wlo;
    let poles_of =
        |theta: &DVector<f64>| -> Vec<f64> { theta.iter().map(|t| lam_min + t.exp()).collect() };
    let residual = |theta: &DVector<f64>| -> Result<DVector<f64>> {
        let lam = poles_of(theta);
        // A pole driven off to |λ| ≫ every ω (or a NaN step) is a rejected trial.
        if lam.iter().any(|l| !(l.is_finite() && *l < 1e250)) {
            return Err(Error::NonFinite {
                stage: "identify.rational".into(),
                quantity: "trial pole".into(),
                value: lam.iter().cloned().fold(0.0, f64::max),
            });
        }
        let a = basis(s, h, &lam, pole_at_zero);
        let x = solve_linear(&a, &b)?;
        let r = a * x - &b;
        if r.iter().all(|v| v.is_finite()) {
            Ok(r)
        } else {
            Err(Error::NonFinite {
                stage: "identify.rational".into(),
                quantity: "residual".into(),
                value: f64::NAN,
            })
        }
    };
    let jac = |theta: &DVector<f64>, _r: &DVector<f64>| -> Result<DMatrix<f64>> {
        let hstep = 1e-6;
        let mut j = DMatrix::zeros(b.len(), theta.len());
        for c in 0..theta.len() {
            let (mut tp, mut tm) = (theta.clone(), theta.clone());
            tp[c] += hstep;
            tm[c] -= hstep;
            j.set_column(c, &((residual(&tp)? - residual(&tm)?) / (2.0 * hstep)));
        }
        Ok(j)
    };
    let mut best: Option<(f64, DVector<f64>)> = None;
    let mut last_err = None;
    // Starts: poles log-spaced over the band, and over a band ten times wider each way.
    for widen in [1.0, 10.0, 100.0] {
        let (lo, hi) = ((wlo / widen).ln(), (whi * widen).ln());
        let theta0 = DVector::from_iterator(
            n_poles,
            (0..n_poles).map(|i| lo + (hi - lo) * (i as f64 + 0.5) / n_poles as f64),
        );
        let opts = LmOptions {
            max_iterations: 200,
            ftol: 1e-14,
            xtol: 1e-12,
        };
        match minimise(
            "rational fit (variable projection)",
            theta0,
            &residual,
            &jac,
            opts,
        ) {
            Ok(out) => {
                let c = out.residuals.norm_squared();
                if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                    best = Some((c, out.theta));
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    let Some((_, theta)) = best else {
        return Err(last_err.unwrap_or(Error::FitFailed {
            solver: "rational fit".into(),
            reason: "no start converged".into(),
            iterations: 0,
            history: vec![],
        }));
    };
    let mut lam = poles_of(&theta);
    lam.sort_by(f64::total_cmp);
    let at_floor = lam.iter().any(|&l| l < 10.0 * lam_min);
    let x = solve_linear(&basis(s, h, &lam, pole_at_zero), &b)?;
    let mut poles = vec![];
    if pole_at_zero {
        poles.push(0.0);
    }
    poles.extend(lam.iter().map(|l| -l));
    Ok((
        RationalModel {
            poles,
            residues: x.iter().skip(1).copied().collect(),
            direct: x[0],
        },
        at_floor,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A known 2-pole function plus a 1/s term is recovered to 1e-8.
    #[test]
    fn rational_fit_recovers_known_poles() {
        let truth = RationalModel {
            poles: vec![0.0, -3.0, -200.0],
            residues: vec![5.0, 2.0, 700.0],
            direct: 0.5,
        };
        let s: Vec<C64> = (0..40)
            .map(|i| C64::new(0.0, 10f64.powf(-2.0 + 5.0 * i as f64 / 39.0)))
            .collect();
        let h: Vec<C64> = s.iter().map(|&v| truth.eval(v)).collect();
        let fit = fit_rational(&s, &h, 2, true).unwrap();
        assert!(fit.max_relative_error(&s, &h) < 1e-8);
        assert!((fit.poles[1] + 3.0).abs() < 1e-6 && (fit.poles[2] + 200.0).abs() < 1e-4);
    }
}
