//! Inexact Newton–Krylov for one implicit 3D stage: GMRES on the exact
//! Jacobian–vector product, right-preconditioned by the separable
//! linearised operator (`precond3d.rs`).
//!
//! The globalisation is the 1D one ([`crate::ode::newton::damped_newton`]): the step is
//! shortened so that no cᵢ falls below a tenth of its value, then halved
//! until the natural monotonicity test \[Deuflhard2004\] holds, the
//! simplified correction J⁻¹R(u + λδ) being approximated by one application
//! of the kept preconditioner, P⁻¹R(u + λδ) (only its norm is used). Convergence: a full step whose update is below
//! `tol` in the weighted max norm of [`NewtonOptions`].
//!
//! **Work per correction.** GMRES keeps its preconditioned directions
//! ([`crate::linalg::gmres()`]), so a correction of k iterations costs k + 1
//! Jacobian products and k applications of the preconditioner, which is
//! factored once per linearisation (`precond3d.rs`); the simplified
//! corrections reuse one buffer. Both drivers run their stages inside the
//! rayon pool ([`super::grid3d`]'s `in_pool`), so the per-node loops of a
//! small grid run inline instead of being handed to a worker one by one.
//!
//! **Conservation.** The exact Jacobian's c-rows sum (with weights
//! V^y V^z) to the mass term, so an exact Newton update would conserve
//! Σ V c as in 1D; a Krylov solve to relative residual η leaves an error of
//! order η in that sum. Every update is therefore followed by the rescaling
//! c ← c·N₀/Σ V c to the conserved total N₀ (a change of order η, below the
//! Newton tolerance; it keeps c > 0). The total is then exact to rounding.

use super::grid3d::{Faces, Mesh3, PAR_MIN_NODES};
use super::newton::NewtonOptions;
use super::precond3d::{Modes, Precond};
use crate::linalg::{gmres, GmresParams};
use crate::ode::newton::{damped_newton_with, NewtonSystem};
use rayon::prelude::*;

/// Largest relative GMRES residual ‖J d + R‖/‖R‖ of an unconverged Krylov
/// solve still taken as a Newton correction (an inexact-Newton forcing
/// term \[Deuflhard2004\]: the iteration then contracts at least linearly,
/// the damped step and the monotonicity test as for a converged solve).
const INEXACT_FORCING: f64 = 1e-3;

/// One implicit stage m·V(c − r) = θk·(rate) with Poisson at the electrode
/// potentials `phi_e` (x = +h; −phi_e at x = −h), per in-plane mode node order.
pub(crate) struct Stage3<'a> {
    pub mesh: &'a Mesh3,
    pub mass: f64,
    pub theta_k: f64,
    pub rhs: &'a [f64],
    /// ϕ on the upper electrode plane (ny·nz); the lower one holds −ϕ.
    pub phi_e: &'a [f64],
    /// Optional sources per in-plane area (c rows, ϕ rows: V^x_i·S at the
    /// nodes), added to the rate and to Poisson's right-hand side (the
    /// manufactured-solution forcing of `mms3d.rs`); `None` in every run.
    pub src: Option<(&'a [f64], &'a [f64])>,
}

/// Work counters of the Newton–Krylov solves.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KrylovStats {
    /// Newton iterations.
    pub newton_iterations: usize,
    /// GMRES iterations of the Newton corrections.
    pub krylov_iterations: usize,
    /// Simplified corrections of the monotonicity test (one preconditioner
    /// application each).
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
        if let Some((sc, sp)) = self.src {
            oc.par_iter_mut()
                .zip(op.par_iter_mut())
                .with_min_len(PAR_MIN_NODES)
                .enumerate()
                .for_each(|(p, (rc, rp))| {
                    *rc -= sc[p];
                    *rp -= sp[p];
                });
        }
        oc.par_iter_mut()
            .zip(op.par_iter_mut())
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, (rc, rp))| {
                let i = p / plane;
                let v = m.x.vol[i];
                *rc = mass * v * (c[p] - self.rhs[p]) + tk * *rc;
                *rp = if i == 0 || i == nx - 1 {
                    let dirichlet = if i == 0 {
                        phi[p] + self.phi_e[p]
                    } else {
                        phi[p] - self.phi_e[p - i * plane]
                    };
                    match m.delta {
                        None => dirichlet,
                        Some(d) => dirichlet + d * (*rp - v * (c[p] - 1.0)),
                    }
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
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, (jc, jp))| {
                let i = p / plane;
                let v = m.x.vol[i];
                *jc = mass * v * dc[p] + tk * *jc;
                *jp = if i == 0 || i == nx - 1 {
                    match m.delta {
                        None => dphi[p],
                        Some(d) => dphi[p] + d * (*jp - v * dc[p]),
                    }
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

/// The 3D stage as a [`NewtonSystem`]: the iterate u = \[c; ϕ\] in place, the
/// face derivatives and the preconditioner of the last linearisation.
struct Stage3d<'s, 'a> {
    stage: &'s Stage3<'a>,
    modes: &'s Modes,
    o: &'s NewtonOptions,
    /// GMRES settings of the Newton correction.
    kp: &'s GmresParams,
    stats: &'s mut KrylovStats,
    u: &'s mut [f64],
    trial: Vec<f64>,
    /// Residual at the last evaluated iterate.
    r: Vec<f64>,
    /// The simplified correction P⁻¹R(trial) (kept: 2N, one per damping trial).
    simp: Vec<f64>,
    /// The conserved Σ V c (`None` with sources: nothing is conserved).
    total: Option<f64>,
    lin: Option<(Faces, Precond<'s>)>,
}

impl Stage3d<'_, '_> {
    /// Updates below the Newton resolution tol·atol_c, clipped per node (see [`NewtonSystem::max_damping`]).
    fn negligible(&self) -> f64 {
        self.o.tol * self.o.atol_c
    }

    /// GMRES on J d = −R with the kept residual: Ok((d, iterations,
    /// converged, final relative residual)).
    fn gmres_kept(&self, kp: &GmresParams) -> Option<(Vec<f64>, usize, bool, f64)> {
        let (faces, pc) = self.lin.as_ref()?;
        let apply = |d: &[f64], out: &mut [f64]| self.stage.jvp(faces, d, out);
        let prec = |d: &[f64], out: &mut [f64]| pc.apply(d, out);
        let b: Vec<f64> = self.r.iter().map(|v| -v).collect();
        let mut d = vec![0.0; self.r.len()];
        let info = gmres(&apply, &prec, &b, &mut d, kp).ok()?;
        Some((d, info.iterations, info.converged, info.residual))
    }
}

impl NewtonSystem for Stage3d<'_, '_> {
    type Correction = Vec<f64>;

    fn residual(&mut self) -> f64 {
        self.stage.residual(self.u, &mut self.r);
        norm2(&self.r)
    }

    fn correction(&mut self) -> Option<Self::Correction> {
        let (mesh, n) = (self.stage.mesh, self.stage.mesh.nodes());
        let faces = mesh.faces(&self.u[..n], &self.u[n..]);
        let pc = Precond::new(
            mesh,
            self.modes,
            Some(&faces),
            &self.u[..n],
            self.stage.mass,
            self.stage.theta_k,
        );
        self.lin = Some((faces, pc));
        let (dx, iterations, converged, residual) = self.gmres_kept(self.kp)?;
        self.stats.newton_iterations += 1;
        self.stats.krylov_iterations += iterations;
        self.stats.max_krylov_per_newton = self.stats.max_krylov_per_newton.max(iterations);
        // GMRES(30) stalls near the steric limit (1 − νc ~ 1e-4 makes the
        // c-rows' 1/(1 − νc) terms stiff): 300 iterations ending at a
        // relative residual 2e-10..1e-6, just above the 1e-10 target. Such a
        // correction is still an inexact-Newton direction (forcing term
        // η ≤ INEXACT_FORCING < 1); the damping and the monotonicity test
        // guard the step and the update test the result. Inactive whenever
        // GMRES converges.
        let usable = converged || residual <= INEXACT_FORCING;
        (usable && dx.iter().all(|d| d.is_finite())).then_some(dx)
    }

    /// Positivity: no c may fall below a tenth of its value. Updates below
    /// the Newton resolution tol·atol_c (where the Krylov error, absolute
    /// ~η‖R‖, can exceed a depleted c ~ 1e-40) are clipped per node
    /// ([`NewtonSystem::try_step`]) instead of shortening the whole step;
    /// the clip moves c by less than the resolution, and the rescaling
    /// restores the total.
    fn max_damping(&self, dx: &Self::Correction) -> f64 {
        let (u, negligible) = (&*self.u, self.negligible());
        let mut lambda: f64 = 1.0;
        for q in 0..self.stage.mesh.nodes() {
            if dx[q] < 0.0 && u[q] + dx[q] < 0.1 * u[q] && -dx[q] > negligible {
                lambda = lambda.min(0.9 * u[q] / -dx[q]);
            }
        }
        let nu = self.stage.mesh.nu;
        if nu > 0.0 {
            // The free fraction 1 − νc may not fall below a tenth either.
            for q in 0..self.stage.mesh.nodes() {
                let free = 1.0 - nu * u[q];
                if dx[q] > 0.0 && nu * dx[q] > 0.9 * free {
                    lambda = lambda.min(0.9 * free / (nu * dx[q]));
                }
            }
        }
        lambda
    }

    fn correction_norm(&self, dx: &Self::Correction) -> f64 {
        wnorm(dx, self.u, self.stage.mesh.nodes(), self.o)
    }

    fn try_step(&mut self, dx: &Self::Correction, lambda: f64) -> f64 {
        let (mesh, n) = (self.stage.mesh, self.stage.mesh.nodes());
        let negligible = self.negligible();
        let floor = |c: f64, d: f64| {
            if -d <= negligible {
                (c + d).max(0.1 * c)
            } else {
                c + d
            }
        };
        for (q, d) in dx.iter().enumerate() {
            self.trial[q] = if q < n {
                floor(self.u[q], lambda * d)
            } else {
                self.u[q] + lambda * d
            };
        }
        if let Some(total) = self.total {
            let s = mesh.integral(&self.trial[..n]);
            self.trial[..n].iter_mut().for_each(|c| *c *= total / s);
        }
        self.stage.residual(&self.trial, &mut self.r);
        norm2(&self.r)
    }

    /// P⁻¹R(trial) with the kept preconditioner of the current iterate in
    /// place of the loose GMRES solve J⁻¹R(trial): P is within ~1e-3 of J
    /// (GMRES converges to 1e-10 in a few iterations; exactly J for a state
    /// constant in (y, z)), closer than the 1e-2 that only the norm needs.
    fn simplified_norm(&mut self) -> f64 {
        let Some((_, pc)) = self.lin.as_ref() else {
            return f64::INFINITY;
        };
        pc.apply(&self.r, &mut self.simp);
        self.stats.krylov_iterations_simplified += 1;
        if self.simp.iter().all(|v| v.is_finite()) {
            wnorm(&self.simp, &self.trial, self.stage.mesh.nodes(), self.o)
        } else {
            f64::INFINITY
        }
    }

    fn update_norm(&self, _dx: &Self::Correction, _lambda: f64) -> f64 {
        let (o, n) = (self.o, self.stage.mesh.nodes());
        let mut upd: f64 = 0.0;
        for q in 0..2 * n {
            let a = if q < n { o.atol_c } else { o.atol_phi };
            let w = a + o.rtol * self.u[q].abs().max(self.trial[q].abs());
            upd = upd.max((self.trial[q] - self.u[q]).abs() / w);
        }
        upd
    }

    fn accept(&mut self) {
        self.u.copy_from_slice(&self.trial);
    }
}

/// Solves the stage in place from the guess u = \[c; ϕ\] by
/// [`crate::ode::newton::damped_newton`] (with `contraction_stop`, its contraction stop: [`damped_newton_with`]);
/// `total` is the conserved Σ V c (`None`: no rescaling). Ok(()) or
/// Err(residual history).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    stage: &Stage3,
    modes: &Modes,
    u: &mut [f64],
    total: Option<f64>,
    o: &NewtonOptions,
    kp: &GmresParams,
    stats: &mut KrylovStats,
    contraction_stop: bool,
) -> std::result::Result<(), Vec<f64>> {
    let n = stage.mesh.nodes();
    let mut sys = Stage3d {
        stage,
        modes,
        o,
        kp,
        stats,
        u,
        trial: vec![0.0; 2 * n],
        r: vec![0.0; 2 * n],
        simp: vec![0.0; 2 * n],
        total,
        lin: None,
    };
    damped_newton_with(&mut sys, o.max_iter, o.tol, contraction_stop).map(|_| ())
}
