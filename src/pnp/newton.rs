//! Damped Newton for one implicit stage with the exact block-tridiagonal
//! Jacobian (block Thomas, [`crate::linalg::solve_block2`]).
//!
//! Globalisation: the step is shortened so that no cᵢ falls below a tenth of
//! its value (positivity of every iterate), then halved (at most 6 times)
//! until the natural monotonicity test holds. Convergence is declared only after a
//! full (undamped) step whose update is below `tol` in the weighted max norm
//! |δcᵢ|/(atol + rtol|cᵢ|), |δϕᵢ|/(atol_phi + rtol|ϕᵢ|): the last iterate then
//! satisfies the linearised mass balance Σ Vᵢ δcᵢ = −Σ Rᶜᵢ/m exactly, so the
//! total cation number is conserved to rounding even before full convergence.

use super::operator::{Block, Stage};
use crate::error::{Error, Result};
use crate::linalg::solve_block2;

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Maximum iterations per stage (≥ 1).
    pub max_iter: usize,
    /// Update tolerance in the weighted max norm (units of the weights).
    pub tol: f64,
    /// Absolute weight of c = C⁺/C⁻ updates.
    pub atol_c: f64,
    /// Absolute weight of ϕ = φ/(RT/F) updates.
    pub atol_phi: f64,
    /// Relative weight of both.
    pub rtol: f64,
}

impl Default for NewtonOptions {
    /// 12 iterations, updates below 1e-2 of (1e-6 + 1e-4·|u|): a hundredth of
    /// the default step tolerances, and well above the rounding floor of the
    /// updates (~1e-12 in the Debye layers).
    fn default() -> Self {
        NewtonOptions {
            max_iter: 12,
            tol: 1e-2,
            atol_c: 1e-6,
            atol_phi: 1e-6,
            rtol: 1e-4,
        }
    }
}

impl NewtonOptions {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if self.max_iter == 0 {
            return Err(Error::invalid("newton.max_iter", self.max_iter, ">= 1"));
        }
        for (k, v) in [
            ("newton.tol", self.tol),
            ("newton.atol_c", self.atol_c),
            ("newton.atol_phi", self.atol_phi),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(k, v, "finite and > 0"));
            }
        }
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return Err(Error::invalid("newton.rtol", self.rtol, "finite and >= 0"));
        }
        Ok(())
    }
}

fn norm2(r: &[[f64; 2]]) -> f64 {
    r.iter()
        .map(|x| x[0] * x[0] + x[1] * x[1])
        .sum::<f64>()
        .sqrt()
}

/// Solves the stage in place from the guess (c, ϕ). Ok(iterations) or
/// Err(residual history) — the caller wraps the history in a typed error.
pub(crate) fn solve(
    stage: &Stage,
    c: &mut [f64],
    phi: &mut [f64],
    o: &NewtonOptions,
) -> std::result::Result<usize, Vec<f64>> {
    let n = c.len();
    let mut r = Vec::with_capacity(n);
    let (mut a, mut b, mut cc): (Vec<Block>, Vec<Block>, Vec<Block>) = (vec![], vec![], vec![]);
    let mut trial_c = vec![0.0; n];
    let mut trial_p = vec![0.0; n];
    stage.residual(c, phi, &mut r);
    let mut res = norm2(&r);
    let mut history = vec![res];
    for it in 1..=o.max_iter {
        stage.jacobian(c, phi, &mut a, &mut b, &mut cc);
        let mut dx: Vec<[f64; 2]> = r.iter().map(|x| [-x[0], -x[1]]).collect();
        solve_block2(&a, &b, &cc, &mut dx);
        if !dx.iter().all(|d| d[0].is_finite() && d[1].is_finite()) {
            history.push(f64::INFINITY);
            return Err(history);
        }
        let mut lambda: f64 = 1.0;
        for i in 0..n {
            if dx[i][0] < 0.0 && c[i] + dx[i][0] < 0.1 * c[i] {
                lambda = lambda.min(0.9 * c[i] / -dx[i][0]);
            }
        }
        // Natural monotonicity test [Deuflhard2004]: the simplified correction
        // J⁻¹R(u + λδ) (same J) must shrink in the weighted norm; scale
        // invariant, unlike a residual norm over c- and ϕ-rows.
        let wnorm = |d: &[[f64; 2]], c: &[f64], phi: &[f64]| {
            d.iter().enumerate().fold(0.0f64, |m, (i, d)| {
                m.max(d[0].abs() / (o.atol_c + o.rtol * c[i].abs()))
                    .max(d[1].abs() / (o.atol_phi + o.rtol * phi[i].abs()))
            })
        };
        let full = wnorm(&dx, c, phi);
        let mut new_res = f64::INFINITY;
        for _ in 0..7 {
            for i in 0..n {
                trial_c[i] = c[i] + lambda * dx[i][0];
                trial_p[i] = phi[i] + lambda * dx[i][1];
            }
            stage.residual(&trial_c, &trial_p, &mut r);
            new_res = norm2(&r);
            if !new_res.is_finite() {
                lambda *= 0.5;
                continue;
            }
            let mut simp: Vec<[f64; 2]> = r.iter().map(|x| [-x[0], -x[1]]).collect();
            solve_block2(&a, &b, &cc, &mut simp);
            let s_norm = wnorm(&simp, &trial_c, &trial_p);
            if s_norm <= (1.0 - 0.25 * lambda) * full || full <= o.tol {
                break;
            }
            lambda *= 0.5;
        }
        if !new_res.is_finite() {
            history.push(new_res);
            return Err(history);
        }
        let mut upd: f64 = 0.0;
        for i in 0..n {
            let wc = o.atol_c + o.rtol * c[i].abs().max(trial_c[i].abs());
            let wp = o.atol_phi + o.rtol * phi[i].abs().max(trial_p[i].abs());
            upd = upd
                .max((lambda * dx[i][0]).abs() / wc)
                .max((lambda * dx[i][1]).abs() / wp);
        }
        c.copy_from_slice(&trial_c);
        phi.copy_from_slice(&trial_p);
        res = new_res;
        history.push(res);
        if lambda == 1.0 && upd <= o.tol {
            return Ok(it);
        }
    }
    Err(history)
}
