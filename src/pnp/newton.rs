//! Damped Newton ([`crate::ode::newton`]) for one implicit stage with the
//! exact block-tridiagonal Jacobian (block Thomas, [`crate::linalg::solve_block2`]).
//!
//! Admissible step: no cᵢ may fall below a tenth of its value (positivity of
//! every iterate), nor, with a steric limit ν, the free fraction 1 − νcᵢ. Convergence is declared only after a
//! full (undamped) step whose update is below `tol` in the weighted max norm
//! |δcᵢ|/(atol + rtol|cᵢ|), |δϕᵢ|/(atol_phi + rtol|ϕᵢ|): the last iterate then
//! satisfies the linearised mass balance Σ Vᵢ δcᵢ = −Σ Rᶜᵢ/m exactly, so the
//! total cation number is conserved to rounding even before full convergence.

use super::operator::{Block, Stage};
use crate::error::{Error, Result};
use crate::linalg::solve_block2;
use crate::ode::newton::{damped_newton, NewtonSystem};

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

/// The 1D stage as a [`NewtonSystem`]: the iterate (c, ϕ) in place, the
/// block-tridiagonal Jacobian of the last linearisation.
struct Stage1d<'s, 'a> {
    stage: &'s Stage<'a>,
    o: &'s NewtonOptions,
    c: &'s mut [f64],
    phi: &'s mut [f64],
    trial_c: Vec<f64>,
    trial_p: Vec<f64>,
    /// Residual at the last evaluated iterate.
    r: Vec<[f64; 2]>,
    /// Jacobian blocks (sub-, main, super-diagonal).
    jac: (Vec<Block>, Vec<Block>, Vec<Block>),
}

impl Stage1d<'_, '_> {
    /// −J⁻¹ R with the kept residual and Jacobian.
    fn solve_kept(&self) -> Vec<[f64; 2]> {
        let mut d: Vec<[f64; 2]> = self.r.iter().map(|x| [-x[0], -x[1]]).collect();
        solve_block2(&self.jac.0, &self.jac.1, &self.jac.2, &mut d);
        d
    }

    /// Weighted max norm of a correction at (c, ϕ).
    fn wnorm(&self, d: &[[f64; 2]], c: &[f64], phi: &[f64]) -> f64 {
        let o = self.o;
        d.iter().enumerate().fold(0.0f64, |m, (i, d)| {
            m.max(d[0].abs() / (o.atol_c + o.rtol * c[i].abs()))
                .max(d[1].abs() / (o.atol_phi + o.rtol * phi[i].abs()))
        })
    }
}

impl NewtonSystem for Stage1d<'_, '_> {
    type Correction = Vec<[f64; 2]>;

    fn residual(&mut self) -> f64 {
        self.stage.residual(self.c, self.phi, &mut self.r);
        norm2(&self.r)
    }

    fn correction(&mut self) -> Option<Self::Correction> {
        let (a, b, cc) = &mut self.jac;
        self.stage.jacobian(self.c, self.phi, a, b, cc);
        let dx = self.solve_kept();
        dx.iter()
            .all(|d| d[0].is_finite() && d[1].is_finite())
            .then_some(dx)
    }

    fn max_damping(&self, dx: &Self::Correction) -> f64 {
        let c = &*self.c;
        let mut lambda: f64 = 1.0;
        for i in 0..c.len() {
            if dx[i][0] < 0.0 && c[i] + dx[i][0] < 0.1 * c[i] {
                lambda = lambda.min(0.9 * c[i] / -dx[i][0]);
            }
        }
        if let Some(st) = self.stage.layer.steric {
            // The free fraction s = 1 − νc may not fall below a tenth either.
            for i in 0..c.len() {
                let free = 1.0 - st.nu * c[i];
                if dx[i][0] > 0.0 && st.nu * dx[i][0] > 0.9 * free {
                    lambda = lambda.min(0.9 * free / (st.nu * dx[i][0]));
                }
            }
        }
        lambda
    }

    fn correction_norm(&self, dx: &Self::Correction) -> f64 {
        self.wnorm(dx, self.c, self.phi)
    }

    fn try_step(&mut self, dx: &Self::Correction, lambda: f64) -> f64 {
        for (i, d) in dx.iter().enumerate() {
            self.trial_c[i] = self.c[i] + lambda * d[0];
            self.trial_p[i] = self.phi[i] + lambda * d[1];
        }
        self.stage
            .residual(&self.trial_c, &self.trial_p, &mut self.r);
        norm2(&self.r)
    }

    fn simplified_norm(&mut self) -> f64 {
        self.wnorm(&self.solve_kept(), &self.trial_c, &self.trial_p)
    }

    fn update_norm(&self, dx: &Self::Correction, lambda: f64) -> f64 {
        let o = self.o;
        let mut upd: f64 = 0.0;
        for (i, d) in dx.iter().enumerate() {
            let wc = o.atol_c + o.rtol * self.c[i].abs().max(self.trial_c[i].abs());
            let wp = o.atol_phi + o.rtol * self.phi[i].abs().max(self.trial_p[i].abs());
            upd = upd
                .max((lambda * d[0]).abs() / wc)
                .max((lambda * d[1]).abs() / wp);
        }
        upd
    }

    fn accept(&mut self) {
        self.c.copy_from_slice(&self.trial_c);
        self.phi.copy_from_slice(&self.trial_p);
    }
}

/// Solves the stage in place from the guess (c, ϕ) by [`damped_newton`].
/// Ok(iterations) or Err(residual history) — the caller wraps the history in
/// a typed error.
pub(crate) fn solve(
    stage: &Stage,
    c: &mut [f64],
    phi: &mut [f64],
    o: &NewtonOptions,
) -> std::result::Result<usize, Vec<f64>> {
    let n = c.len();
    let mut sys = Stage1d {
        stage,
        o,
        c,
        phi,
        trial_c: vec![0.0; n],
        trial_p: vec![0.0; n],
        r: Vec::with_capacity(n),
        jac: (vec![], vec![], vec![]),
    };
    damped_newton(&mut sys, o.max_iter, o.tol)
}
