//! Inexact Newton–Krylov for one implicit 3D stage: GMRES on the exact
//! Jacobian–vector product, right-preconditioned by the separable
//! linearised operator (`precond3d.rs`).
//!
//! The globalisation is the 1D one ([`super::newton`]): the step is
//! shortened so that no cᵢ falls below a tenth of its value, then halved
//! until the natural monotonicity test \[Deuflhard2004\] holds, the
//! simplified correction J⁻¹R(u + λδ) being a second (looser) GMRES solve
//! with the same Jacobian (to 1e-2 relative: only its norm is used). Convergence: a full step whose update is below
//! `tol` in the weighted max norm of [`NewtonOptions`].
//!
//! **Conservation.** The exact Jacobian's c-rows sum (with weights
//! V^y V^z) to the mass term, so an exact Newton update would conserve
//! Σ V c as in 1D; a Krylov solve to relative residual η leaves an error of
//! order η in that sum. Every update is therefore followed by the rescaling
//! c ← c·N₀/Σ V c to the conserved total N₀ (a change of order η, below the
//! Newton tolerance; it keeps c > 0). The total is then exact to rounding.

use super::grid3d::{Faces, Mesh3};
use super::newton::NewtonOptions;
use super::precond3d::{Modes, Precond};
use crate::linalg::{gmres, GmresParams};
use rayon::prelude::*;

/// One implicit stage m·V(c − r) = θk·(rate) with Poisson at the electrode
/// potentials `phi_e` (x = +h; −phi_e at x = −h), per in-plane mode node order.
pub(crate) struct Stage3<'a> {
    pub mesh: &'a Mesh3,
    pub mass: f64,
    pub theta_k: f64,
    pub rhs: &'a [f64],
    /// ϕ on the upper electrode plane (ny·nz); the lower one holds −ϕ.
    pub phi_e: &'a [f64],
}

/// Work counters of the Newton–Krylov solves.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KrylovStats {
    /// Newton iterations.
    pub newton_iterations: usize,
    /// GMRES iterations of the Newton corrections.
    pub krylov_iterations: usize,
    /// GMRES iterations of the simplified corrections (monotonicity test).
    pub krylov_iterations_simplified: usize,
    /// Largest GMRES count of one Newton correction.
    pub max_krylov_per_newton: usize,
    /// Steps split in two after a Newton failure.
    pub step_splits: usize,
}

impl Stage3<'_> {
    /// R = \[Rᶜ; Rᵠ\] (2N), rows per in-plane area (see [`super::grid3d`]).
    pub fn residual(&self, u: &[f64], out: &mut [f64]) {
        let m = self.mesh;
        let n = m.nodes();
        let (nx, ny, nz) = m.shape();
        let plane = ny * nz;
        let (c, phi) = u.split_at(n);
        let (oc, op) = out.split_at_mut(n);
        m.divergence(c, phi, oc);
        m.neg_laplacian(phi, op);
        let (mass, tk) = (self.mass, self.theta_k);
        oc.par_iter_mut()
            .zip(op.par_iter_mut())
            .enumerate()
            .for_each(|(p, (rc, rp))| {
                let i = p / plane;
                let v = m.x.vol[i];
                *rc = mass * v * (c[p] - self.rhs[p]) + tk * *rc;
                *rp = if i == 0 {
                    phi[p] + self.phi_e[p]
                } else if i == nx - 1 {
                    phi[p] - self.phi_e[p - i * plane]
                } else {
                    *rp - v * (c[p] - 1.0)
                };
            });
    }

    /// out = J·d at the state whose face derivatives are `f`.
    pub fn jvp(&self, f: &Faces, d: &[f64], out: &mut [f64]) {
        let m = self.mesh;
        let n = m.nodes();
        let (nx, ny, nz) = m.shape();
        let plane = ny * nz;
        let (dc, dphi) = d.split_at(n);
        let (oc, op) = out.split_at_mut(n);
        m.divergence_jvp(f, dc, dphi, oc);
        m.neg_laplacian(dphi, op);
        let (mass, tk) = (self.mass, self.theta_k);
        oc.par_iter_mut()
            .zip(op.par_iter_mut())
            .enumerate()
            .for_each(|(p, (jc, jp))| {
                let i = p / plane;
                let v = m.x.vol[i];
                *jc = mass * v * dc[p] + tk * *jc;
                *jp = if i == 0 || i == nx - 1 {
                    dphi[p]
                } else {
                    *jp - v * dc[p]
                };
            });
    }
}

fn norm2(r: &[f64]) -> f64 {
    crate::linalg::dot(r, r).sqrt()
}

/// Weighted max norm of an update d at the state u (c and ϕ weights).
fn wnorm(d: &[f64], u: &[f64], n: usize, o: &NewtonOptions) -> f64 {
    d.iter().zip(u).enumerate().fold(0.0f64, |m, (q, (d, u))| {
        let a = if q < n { o.atol_c } else { o.atol_phi };
        m.max(d.abs() / (a + o.rtol * u.abs()))
    })
}

/// Solves the stage in place from the guess u = \[c; ϕ\]; `total` is the
/// conserved Σ V c. Ok(()) or Err(residual history).
pub(crate) fn solve(
    stage: &Stage3,
    modes: &Modes,
    u: &mut [f64],
    total: f64,
    o: &NewtonOptions,
    kp: &GmresParams,
    stats: &mut KrylovStats,
) -> std::result::Result<(), Vec<f64>> {
    let mesh = stage.mesh;
    let n = mesh.nodes();
    let mut r = vec![0.0; 2 * n];
    let mut trial = vec![0.0; 2 * n];
    stage.residual(u, &mut r);
    let mut history = vec![norm2(&r)];
    let loose = GmresParams {
        tol: kp.tol.max(1e-2),
        ..*kp
    };
    for _ in 1..=o.max_iter {
        let faces = mesh.faces(&u[..n], &u[n..]);
        let pc = Precond::new(
            mesh,
            modes,
            Some(&faces),
            &u[..n],
            stage.mass,
            stage.theta_k,
        );
        let apply = |d: &[f64], out: &mut [f64]| stage.jvp(&faces, d, out);
        let prec = |d: &[f64], out: &mut [f64]| pc.apply(d, out);
        let b: Vec<f64> = r.iter().map(|v| -v).collect();
        let mut dx = vec![0.0; 2 * n];
        let info = match gmres(&apply, &prec, &b, &mut dx, kp) {
            Ok(i) => i,
            Err(_) => {
                history.push(f64::INFINITY);
                return Err(history);
            }
        };
        stats.newton_iterations += 1;
        stats.krylov_iterations += info.iterations;
        stats.max_krylov_per_newton = stats.max_krylov_per_newton.max(info.iterations);
        if !info.converged || !dx.iter().all(|d| d.is_finite()) {
            history.push(f64::INFINITY);
            return Err(history);
        }
        // Positivity: no c may fall below a tenth of its value. Updates below
        // the Newton resolution tol·atol_c (where the Krylov error, absolute
        // ~η‖R‖, can exceed a depleted c ~ 1e-40) are clipped per node
        // instead of shortening the whole step; the clip moves c by less
        // than the resolution, and the rescaling restores the total.
        let negligible = o.tol * o.atol_c;
        let mut lambda: f64 = 1.0;
        for q in 0..n {
            if dx[q] < 0.0 && u[q] + dx[q] < 0.1 * u[q] && -dx[q] > negligible {
                lambda = lambda.min(0.9 * u[q] / -dx[q]);
            }
        }
        let floor = |c: f64, d: f64| {
            if -d <= negligible {
                (c + d).max(0.1 * c)
            } else {
                c + d
            }
        };
        let full = wnorm(&dx, u, n, o);
        let mut new_res = f64::INFINITY;
        for _ in 0..7 {
            for q in 0..n {
                trial[q] = floor(u[q], lambda * dx[q]);
            }
            for q in n..2 * n {
                trial[q] = u[q] + lambda * dx[q];
            }
            let s = mesh.integral(&trial[..n]);
            trial[..n].iter_mut().for_each(|c| *c *= total / s);
            stage.residual(&trial, &mut r);
            new_res = norm2(&r);
            if !new_res.is_finite() {
                lambda *= 0.5;
                continue;
            }
            if full <= o.tol {
                break;
            }
            let b: Vec<f64> = r.iter().map(|v| -v).collect();
            let mut simp = vec![0.0; 2 * n];
            let s_norm = match gmres(&apply, &prec, &b, &mut simp, &loose) {
                Ok(i) => {
                    stats.krylov_iterations_simplified += i.iterations;
                    wnorm(&simp, &trial, n, o)
                }
                Err(_) => f64::INFINITY,
            };
            if s_norm <= (1.0 - 0.25 * lambda) * full {
                break;
            }
            lambda *= 0.5;
        }
        if !new_res.is_finite() {
            history.push(new_res);
            return Err(history);
        }
        let mut upd: f64 = 0.0;
        for q in 0..2 * n {
            let a = if q < n { o.atol_c } else { o.atol_phi };
            let w = a + o.rtol * u[q].abs().max(trial[q].abs());
            upd = upd.max((trial[q] - u[q]).abs() / w);
        }
        u.copy_from_slice(&trial);
        history.push(new_res);
        if lambda == 1.0 && upd <= o.tol {
            return Ok(());
        }
    }
    Err(history)
}
