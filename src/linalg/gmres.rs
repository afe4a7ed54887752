//! Restarted GMRES(m) with right preconditioning \[Saad2003, Alg. 9.5\].
//!
//! Solves A x = b for an operator and a preconditioner given as closures on
//! flat slices. With right preconditioning the minimised residual is the
//! true one, ‖b − A x‖₂, so the stopping test ‖b − A x‖ ≤ tol·‖b‖ is a
//! statement about the system itself, not about the preconditioned one.
//! Arnoldi with modified Gram–Schmidt; Givens rotations on the Hessenberg
//! matrix.
//!
//! Work per cycle of k iterations: k operator and k preconditioner
//! applications in the Arnoldi loop, one operator application for the true
//! residual at its end, and no more: the preconditioned directions
//! zᵢ = M⁻¹vᵢ are kept, so the update is x += Σ yᵢzᵢ (= M⁻¹Σ yᵢvᵢ for the
//! fixed linear M, the flexible form \[Saad2003, Alg. 9.6\]) instead of one
//! more M⁻¹ application, and a zero start x = 0 (every Newton correction)
//! takes r = b without applying A (A·0 = 0). A Newton–Krylov step of one to
//! three iterations per correction (the 3D PNP) saves a quarter of its
//! preconditioner applications.
//!
//! Deterministic: every inner product is summed in chunks of fixed length
//! ([`super::dot`], as [`super::Pcg`]) and the chunk sums in chunk order, so
//! the iterates are bitwise the same for any number of threads.
//!
//! # References
//! - `[Saad2003]` Y. Saad, *Iterative Methods for Sparse Linear Systems*,
//!   2nd ed., SIAM (2003), §9.3.2.

use rayon::prelude::*;

use super::reduce::{dot, DOT_CHUNK};
use crate::error::{Error, Result};

/// GMRES settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresParams {
    /// Krylov dimension before a restart m (≥ 1).
    pub restart: usize,
    /// Relative residual target ‖b − A x‖/‖b‖ (> 0).
    pub tol: f64,
    /// Total iteration cap (≥ 1).
    pub max_iter: usize,
}

impl Default for GmresParams {
    /// GMRES(30), 1e-10, 300 iterations.
    fn default() -> Self {
        GmresParams {
            restart: 30,
            tol: 1e-10,
            max_iter: 300,
        }
    }
}

impl GmresParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if self.restart == 0 {
            return Err(Error::invalid("gmres.restart", self.restart, ">= 1"));
        }
        if self.max_iter == 0 {
            return Err(Error::invalid("gmres.max_iter", self.max_iter, ">= 1"));
        }
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(Error::invalid("gmres.tol", self.tol, "finite and > 0"));
        }
        Ok(())
    }
}

/// What a GMRES solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GmresInfo {
    /// Iterations (operator applications after the first residual).
    pub iterations: usize,
    /// Final relative residual ‖b − A x‖/‖b‖ (true residual, recomputed).
    pub residual: f64,
    /// Whether `residual ≤ tol`.
    pub converged: bool,
}

/// y += αx, in tasks of at least [`DOT_CHUNK`] entries (a short vector on one
/// thread: rayon's split and join would cost more than the loop).
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.par_iter_mut()
        .zip(x.par_iter())
        .with_min_len(DOT_CHUNK)
        .for_each(|(y, x)| *y += alpha * x);
}

/// Solves A x = b from the initial guess in `x` (overwritten).
///
/// `apply(v, out)` sets out = A v; `precond(v, out)` sets out ≈ A⁻¹ v. A
/// non-finite residual is an error; running out of iterations is not (the
/// caller reads `converged`).
///
/// ```
/// use ipmc3d::linalg::{gmres, GmresParams};
/// // A = [[4, 1], [1, 3]], b = [1, 2]: x = [1/11, 7/11].
/// let a = |v: &[f64], o: &mut [f64]| { o[0] = 4.0 * v[0] + v[1]; o[1] = v[0] + 3.0 * v[1]; };
/// let id = |v: &[f64], o: &mut [f64]| o.copy_from_slice(v);
/// let mut x = vec![0.0; 2];
/// let info = gmres(&a, &id, &[1.0, 2.0], &mut x, &GmresParams::default()).unwrap();
/// assert!(info.converged && info.iterations == 2);
/// assert!((x[0] - 1.0 / 11.0).abs() < 1e-14 && (x[1] - 7.0 / 11.0).abs() < 1e-14);
/// ```
pub fn gmres(
    apply: &(dyn Fn(&[f64], &mut [f64]) + Sync),
    precond: &(dyn Fn(&[f64], &mut [f64]) + Sync),
    b: &[f64],
    x: &mut [f64],
    p: &GmresParams,
) -> Result<GmresInfo> {
    p.validate()?;
    let n = b.len();
    let bnorm = dot(b, b).sqrt();
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return Ok(GmresInfo {
            iterations: 0,
            residual: 0.0,
            converged: true,
        });
    }
    let m = p.restart;
    let mut r = vec![0.0; n];
    let mut w = vec![0.0; n];
    let mut iterations = 0;
    let residual_of = |x: &[f64], r: &mut Vec<f64>, w: &mut Vec<f64>| {
        apply(x, w);
        r.par_iter_mut()
            .zip(b.par_iter().zip(w.par_iter()))
            .with_min_len(DOT_CHUNK)
            .for_each(|(r, (b, w))| *r = b - w);
        dot(r, r).sqrt()
    };
    let mut beta = if x.iter().all(|v| *v == 0.0) {
        r.copy_from_slice(b);
        bnorm
    } else {
        residual_of(x, &mut r, &mut w)
    };
    loop {
        let rel = beta / bnorm;
        if !rel.is_finite() {
            return Err(Error::NonFinite {
                stage: "gmres".into(),
                quantity: "residual".into(),
                value: rel,
            });
        }
        if rel <= p.tol || iterations >= p.max_iter {
            return Ok(GmresInfo {
                iterations,
                residual: rel,
                converged: rel <= p.tol,
            });
        }
        // One cycle: basis V (unpreconditioned), Hessenberg H, rotations.
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(m + 1);
        basis.push(r.iter().map(|v| v / beta).collect());
        let mut h = vec![vec![0.0; m]; m + 1];
        let (mut cs, mut sn) = (vec![0.0; m], vec![0.0; m]);
        let mut g = vec![0.0; m + 1];
        g[0] = beta;
        let mut k_used = 0;
        let mut zs: Vec<Vec<f64>> = Vec::with_capacity(m);
        for k in 0..m {
            if iterations >= p.max_iter {
                break;
            }
            let mut z = vec![0.0; n];
            precond(&basis[k], &mut z);
            apply(&z, &mut w);
            zs.push(z);
            iterations += 1;
            for (i, v) in basis.iter().enumerate() {
                h[i][k] = dot(&w, v);
                axpy(-h[i][k], v, &mut w);
            }
            h[k + 1][k] = dot(&w, &w).sqrt();
            for i in 0..k {
                let t = cs[i] * h[i][k] + sn[i] * h[i + 1][k];
                h[i + 1][k] = -sn[i] * h[i][k] + cs[i] * h[i + 1][k];
                h[i][k] = t;
            }
            let den = h[k][k].hypot(h[k + 1][k]);
            if den == 0.0 || !den.is_finite() {
                k_used = k;
                break;
            }
            cs[k] = h[k][k] / den;
            sn[k] = h[k + 1][k] / den;
            h[k][k] = den;
            let hk1 = h[k + 1][k];
            h[k + 1][k] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            k_used = k + 1;
            if (g[k + 1].abs() / bnorm) <= p.tol || hk1 == 0.0 {
                break;
            }
            basis.push(w.iter().map(|v| v / hk1).collect());
        }
        // y = H⁻¹ g (upper triangular), x += M⁻¹ (V y).
        let mut y = vec![0.0; k_used];
        for i in (0..k_used).rev() {
            let s: f64 = (i + 1..k_used).map(|j| h[i][j] * y[j]).sum();
            y[i] = (g[i] - s) / h[i][i];
        }
        for (yi, z) in y.iter().zip(&zs) {
            axpy(*yi, z, x);
        }
        beta = residual_of(x, &mut r, &mut w);
        if k_used == 0 {
            return Ok(GmresInfo {
                iterations,
                residual: beta / bnorm,
                converged: beta / bnorm <= p.tol,
            });
        }
    }
}
