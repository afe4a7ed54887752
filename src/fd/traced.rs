//! Physical family with a field's traces on every face
//! ([`super::BoundaryFamily::PhysicalTraces`]): blocking ions everywhere, φ
//! Dirichlet on all six faces (the electrodes x = ±h *and* the side faces
//! y = 0, W and z = 0, L) equal to the trace of a field, e.g. the closed-form
//! model. It is the FD of the model's own problem: the physical family of
//! [`super::physical`] holds the model's trace on the electrodes only and
//! closes the side faces with ∂nφ = 0, which the model's φ does not satisfy.
//!
//! ## Continuum problem
//!
//! ```text
//! ψ_t = d∇²ψ − Kψ,   ∇²φ = ψ                      in the box      [paper Eq (16)]
//! φ = g(t)                                         on all six faces
//! ∂n(ψ − a²φ) = 0                                  on all six faces (zero cation flux)
//! ```
//!
//! With χ = ψ − a²φ (the linearised electrochemical potential, J ∝ −∇χ) and
//! K = d a² (Eq 18) the first line is ψ_t = d∇²χ: conservative, and at a
//! steady state ∇²χ = 0 with ∂nχ = 0, so χ = c and (∇² − a²)φ = c. The
//! model's U1 obeys ∇²U1 = K̂·U1 with K̂ = a² (Eq 26 and the default K̂), so
//! ψ = a²U1, χ = 0: U1 with its own traces is a steady state of this problem
//! exactly — which the insulating side faces are not (∂yU1 ≠ 0 on y = 0, W).
//!
//! ## Discretisation
//!
//! Only φ takes Dirichlet data; ψ is an unknown on every node, as on the
//! electrodes of [`super::physical`]. At a node on a face the ψ flux through
//! its boundary faces is a² times the φ flux, and the φ flux is read off the
//! node's half-cell Poisson balance, F_φ/V = ψ − (L_Nφ) (L_N: zero-flux
//! closed operator; at an edge or corner node F_φ is the sum over its faces,
//! and the blocking condition holds face by face, so the same sum). Hence on
//! every face node
//!
//! ```text
//! f = d L_N ψ + (d a² − K) ψ − d a² L_N φ,      interior nodes: f = d L_N ψ − K ψ,  L_N φ = ψ
//! ```
//!
//! and, using the interior Poisson rows, f = d L_N χ + κ0 ψ on every node
//! (κ0 = d a² − K, zero up to round-off). Σ V f = κ0 Σ V ψ: the discrete
//! charge is conserved exactly, as in [`super::physical`].
//!
//! ## The implicit stage
//!
//! ψ − θ f = r with φ = g on the faces. The ψ rows want the cosine transform
//! (Neumann in y, z), the φ rows the sine transform (Dirichlet in y, z): the
//! coupled 2×2-block system no longer separates by in-plane modes, so the
//! monolithic solver of [`super::physical`] does not apply. Eliminate instead:
//! write ψ = χ + a²φ, split φ = Eφ_I + g (E extends the interior unknowns by
//! zero, g the face data extended by zero) and let R = (L_D − a²)⁻¹ on the
//! interior nodes (L_D: Dirichlet-closed operator), B g = (L_N g)_I the lifting.
//! The Poisson rows give φ_I = R(χ_I − Bg), and the ψ rows become one equation
//! for χ on every node,
//!
//! ```text
//! S χ = r − c1 a² (g − E R B g),     S = c1 I − θ d L_N + c1 a² E R Eᵀ,   c1 = 1 − θ κ0
//! ```
//!
//! M S is symmetric (M = diag V; M L_N and M_D R are symmetric) and positive
//! definite: on the interior the M_D-eigenvalues of I + a² R are λ/(λ − a²) > 0
//! (λ < 0 the eigenvalues of L_D), c1 > 0 on the face nodes and −θ d L_N ≥ 0.
//! So CG in the M inner product applies; each application of S costs one
//! exact separable Dirichlet solve ([`crate::linalg::Separable`] with
//! Dirichlet closure on all three axes: sine transforms in y, z, Thomas in x).
//! The preconditioner is described next. Then φ_I = R(χ_I − Bg),
//! φ = Eφ_I + g, ψ = χ + a²φ; the interior Poisson rows hold to round-off
//! whatever the CG residual.
//!
//! ## The preconditioner: x-line solve, separable solve, x-line solve
//!
//! *What makes S hard.* On a face node φ is held, so S's row there is
//! c1 − θd L_N: a zero-order term c1 ≈ 1, while on an interior node the
//! zero-order part c1(I + a²R) = c1 L_D(L_D − a²)⁻¹ is ≈ c1|λ|/a² ≪ 1 for
//! anything smoother than the Debye length. The separable Neumann solve
//! P = α − βL_N (β = θd + c1/a², the slope of S's interior symbol
//! c1 k²/(k² + a²) + θd k² at k ≪ a; α the Rayleigh quotient of S at the
//! constant) has one α for the whole box and cannot hold that jump. At
//! Table 1 values on the graded box (a TR-BDF2 stage at dt = 1/32 s:
//! θd ≈ 1e-13 m²) a side-face node's diffusion θd/Δ² is ~1e-2 across the
//! bulk x cells and ~1e-7 across the y, z cells, so P underestimates S by up
//! to ~10² on every one of the ~2(nx·nz + nx·ny) side-face nodes: a
//! perturbation of high rank — the face-charge modes are thousands, not a
//! few to deflate — and CG took 324–351 iterations per stage on 128×4×16.
//!
//! *The line solve B_L.* S with its y, z couplings dropped (their diagonal
//! kept) is, on each x-line (j, k), the χ-Schur complement of a 2×2-block
//! tridiagonal system — the χ rows and, on a line inside the y, z faces, the
//! φ rows (L_x − c_yz − a²)φ = χ — solved exactly by block Thomas
//! ([`crate::linalg::solve_block2`]; a side-face line is all face nodes, one
//! scalar Thomas). It holds the face diagonal c1, the screening and the
//! graded x diffusion exactly and misses only the y, z couplings: relative
//! to what it keeps, θd/Δy² ≲ 1e-7 on a side-face line and θd k_yz²/λ_line
//! ~ 1e-2 on an inner line (λ_line ~ c1/(a h), the Debye layers' share of
//! the line's χ-constant, its slowest mode). Alone it takes 3–4 iterations
//! on the Table 1 box, but it is line Jacobi in y, z: on a small uniform
//! box with a long step (θd/Δ² ≫ c1, the y, z diffusion dominant) it
//! stalls (78–86 iterations, 24×12×24, dt = 4000 s) where P is near exact
//! (6).
//!
//! *The product.* The stage therefore uses the symmetric product
//! z = B_L r, z ← z + P⁻¹(r − Sz), z ← z + B_L(r − Sz), whose error
//! propagator is I − BS = E_L E_P E_L (E_L = I − B_L S, E_P = I − P⁻¹S). B is
//! M-symmetric. With ρ = ‖E_L‖_S < 1 (the line solve converges as an
//! iteration: line Jacobi of diagonally dominant y, z couplings) the
//! Rayleigh quotients of E_L E_P E_L lie in ρ²·[1 − λ_max, 1 − λ_min] of
//! P⁻¹S, so BS is positive definite with spectrum in
//! [1 − ρ²(1 − λ_min), 1 + ρ²(λ_max − 1)]: κ(BS) ≤ κ(P⁻¹S) always, and
//! κ(BS) → 1 where the line solve is near exact (ρ → 0). One application
//! costs two more S applications (two screened Dirichlet solves) and two
//! line solves, about three old iterations; measured per stage: 2
//! iterations on the Table 1 box (four TR-BDF2 steps 0.36 s against 12.1 s
//! with P alone), 6 on the long-step uniform box (as P alone), 3–10 at
//! dt = 1 ms (46–68 with P alone). A curvature ≤ 0 (B not positive
//! definite) stops the CG with an error rather than a wrong answer.
//!
//! The start state (ions not moved): ψ = 0 and L_Dφ_I = −Bg, one separable
//! Dirichlet Laplace solve.
//!
//! ## The face nodes relax by diffusion alone
//!
//! On a face node φ is held, so its ψ has no migration to follow: it changes
//! only by d L_N χ, i.e. by diffusion along the face (across the thickness:
//! time (2h)²/(π²d), ≈ 310 s at Table 1 values) and through the first cell
//! normal to the face (Δ²/d, ≈ 2e5 s for Δy = W/4), while the interior
//! charges in the double-layer time (≈ 0.15 s). The discrete steady state
//! and its order-2 convergence are unaffected (tests), but a run in time on
//! coarse y, z cells carries a lagging sheet of face charge, and a steady
//! state by time stepping needs t ≫ those times. [`steady_state_traces`]
//! computes the discrete steady state directly: f = d L_N χ + κ0 ψ = 0 gives
//! χ = c on every node (κ0 = 0), so (L_D − a²)φ_I = c − Bg, ψ = a²φ + c, with
//! c fixed by the conserved charge Σ Vψ = 0 of the consistent start; φ_I is
//! linear in c, so two screened separable solves and one scalar equation.

use std::collections::HashMap;

use ndarray::{Array3, Zip};
use rayon::prelude::*;

use super::laplacian;
use super::stepper::{Problem, State};
use crate::error::{Error, Result};
use crate::field::{Field, Point};
use crate::linalg::{
    dot, prolong_into, restrict, solve_block2, thomas, AxisBc, LinearSolver, Separable,
};
use crate::mesh::Grid;
use crate::params::Params;

/// CG tolerance on ‖b − Sχ‖_M/‖b‖_M of the stage.
const CG_TOL: f64 = 1e-12;
/// CG iteration cap per stage (the product preconditioner takes 2–10).
const CG_MAX: usize = 500;

const DIR: [AxisBc; 3] = [AxisBc::Dirichlet; 3];
const NEU: [AxisBc; 3] = [AxisBc::Neumann; 3];

/// Which preconditioner the stage CG uses (module doc); runs use
/// [`PrecondKind::Product`], the single factors are kept for the tests that
/// measure why.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) enum PrecondKind {
    /// The separable Neumann solve of α − β L_N alone.
    Separable,
    /// The x-line solve of S alone.
    Line,
    /// The symmetric product: line, separable, line.
    Product,
}

struct Stage {
    precond: Separable,
    line: LineSchur,
}

/// S with its y, z couplings dropped and their diagonal kept (line Jacobi of
/// the coupled χ–φ stage): on each x-line (j, k) the 2×2-block tridiagonal
/// system of the χ rows and (interior lines) the φ rows, solved exactly.
struct LineSchur {
    shape: (usize, usize, usize),
    lo: Vec<f64>,
    up: Vec<f64>,
    cy: Vec<f64>,
    cz: Vec<f64>,
    td: f64,
    c1: f64,
    a2: f64,
}

impl LineSchur {
    fn new(grid: &Grid, td: f64, c1: f64, a2: f64) -> LineSchur {
        let diag = |lo: &[f64], up: &[f64]| lo.iter().zip(up).map(|(l, u)| l + u).collect();
        LineSchur {
            shape: grid.shape(),
            lo: grid.x.lower().to_vec(),
            up: grid.x.upper().to_vec(),
            cy: diag(grid.y.lower(), grid.y.upper()),
            cz: diag(grid.z.lower(), grid.z.upper()),
            td,
            c1,
            a2,
        }
    }

    /// S_line⁻¹ r on line (j, k), in place.
    fn solve_line(&self, j: usize, k: usize, r: &mut [f64]) {
        let (nx, ny, nz) = self.shape;
        let (lo, up, td, c1, a2) = (&self.lo, &self.up, self.td, self.c1, self.a2);
        let cyz = self.cy[j] + self.cz[k];
        if j == 0 || k == 0 || j == ny - 1 || k == nz - 1 {
            let sub: Vec<f64> = lo.iter().map(|l| -td * l).collect();
            let sup: Vec<f64> = up.iter().map(|u| -td * u).collect();
            let dg: Vec<f64> = (0..nx).map(|i| c1 + td * (lo[i] + up[i] + cyz)).collect();
            thomas(&sub, &dg, &sup, r);
            return;
        }
        let inner = |i: usize| i > 0 && i + 1 < nx;
        let mut a = vec![[0.0; 4]; nx];
        let mut b = vec![[0.0; 4]; nx];
        let mut c = vec![[0.0; 4]; nx];
        let mut x = vec![[0.0; 2]; nx];
        for i in 0..nx {
            let dchi = c1 + td * (lo[i] + up[i] + cyz);
            let blk: [f64; 4] = if inner(i) {
                [dchi, c1 * a2, -1.0, -(lo[i] + up[i] + cyz) - a2]
            } else {
                [dchi, 0.0, 0.0, 1.0]
            };
            b[i] = blk;
            let phi_lo = if inner(i) && i >= 2 { lo[i] } else { 0.0 };
            let phi_up = if inner(i) && i + 2 < nx { up[i] } else { 0.0 };
            a[i] = [-td * lo[i], 0.0, 0.0, phi_lo];
            c[i] = [-td * up[i], 0.0, 0.0, phi_up];
            x[i] = [r[i], 0.0];
        }
        solve_block2(&a, &b, &c, &mut x);
        for (ri, xi) in r.iter_mut().zip(&x) {
            *ri = xi[0];
        }
    }

    fn solve(&self, r: &Array3<f64>) -> Array3<f64> {
        let (nx, ny, nz) = self.shape;
        let lines: Vec<Vec<f64>> = (0..ny * nz)
            .into_par_iter()
            .map(|jk| {
                let (j, k) = (jk / nz, jk % nz);
                let mut v: Vec<f64> = (0..nx).map(|i| r[[i, j, k]]).collect();
                self.solve_line(j, k, &mut v);
                v
            })
            .collect();
        let mut out = Array3::zeros(self.shape);
        for (jk, v) in lines.iter().enumerate() {
            let (j, k) = (jk / nz, jk % nz);
            for (i, x) in v.iter().enumerate() {
                out[[i, j, k]] = *x;
            }
        }
        out
    }
}

pub(crate) struct PhysicalTraces<'a> {
    grid: &'a Grid,
    d: f64,
    k: f64,
    a2: f64,
    field: &'a dyn Field,
    /// (a² I − L_D) on the interior nodes: R v = −solve(v).
    screened: Separable,
    /// Dual-cell volumes V on every node (the M inner product).
    vol: Array3<f64>,
    stages: HashMap<u64, Stage>,
    /// The last stage's χ (warm start).
    last_chi: Option<Array3<f64>>,
    stats: (usize, usize),
    /// Which preconditioner the stage CG uses.
    pub(crate) kind: PrecondKind,
    /// CG iterations of every stage solved, in order.
    pub(crate) history: Vec<usize>,
}

/// Whether node (i, j, k) of an (nx, ny, nz) grid lies on a face.
fn on_face(i: usize, j: usize, k: usize, (nx, ny, nz): (usize, usize, usize)) -> bool {
    i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1
}

impl<'a> PhysicalTraces<'a> {
    pub fn new(grid: &'a Grid, d: f64, k: f64, a: f64, field: &'a dyn Field) -> Result<Self> {
        let a2 = a * a;
        let screened = Separable::new(grid, DIR, a2, 1.0)?;
        let (vx, vy, vz) = (grid.x.volumes(), grid.y.volumes(), grid.z.volumes());
        let vol = Array3::from_shape_fn(grid.shape(), |(i, j, k)| vx[i] * vy[j] * vz[k]);
        Ok(PhysicalTraces {
            grid,
            d,
            k,
            a2,
            field,
            screened,
            vol,
            stages: HashMap::new(),
            last_chi: None,
            stats: (0, 0),
            kind: PrecondKind::Product,
            history: Vec::new(),
        })
    }

    /// g: the field's φ on the face nodes at time t, zero inside.
    fn traces(&self, t: f64) -> Result<Array3<f64>> {
        let shape = self.grid.shape();
        let (xs, ys, zs) = (
            self.grid.x.nodes(),
            self.grid.y.nodes(),
            self.grid.z.nodes(),
        );
        let mut g = Array3::zeros(shape);
        for ((i, j, k), v) in g.indexed_iter_mut() {
            if on_face(i, j, k, shape) {
                let x = self.field.phi(Point::new(xs[i], ys[j], zs[k], t))?;
                if !x.is_finite() {
                    return Err(Error::NonFinite {
                        stage: "physical traces face data".into(),
                        quantity: "phi on the faces".into(),
                        value: x,
                    });
                }
                *v = x;
            }
        }
        Ok(g)
    }

    /// B g = (L_N g) on the interior nodes.
    fn lifting(&self, g: &Array3<f64>) -> Array3<f64> {
        let mut lg = Array3::zeros(g.dim());
        laplacian::apply(self.grid, g, &mut lg);
        restrict(&lg, DIR)
    }

    /// E R Eᵀ v on every node (zero on the faces).
    fn resolvent(&self, v: &Array3<f64>) -> Result<Array3<f64>> {
        let (u, _) = self.screened.solve(&restrict(v, DIR))?;
        let mut out = Array3::zeros(v.dim());
        prolong_into(&(-u), &mut out, DIR);
        Ok(out)
    }

    /// S v = c1 v − θ d L_N v + c1 a² E R Eᵀ v.
    fn apply_s(&self, theta: f64, c1: f64, v: &Array3<f64>) -> Result<Array3<f64>> {
        let mut lv = Array3::zeros(v.dim());
        laplacian::apply(self.grid, v, &mut lv);
        let rv = self.resolvent(v)?;
        let (td, ca2) = (theta * self.d, c1 * self.a2);
        let mut out = Array3::zeros(v.dim());
        Zip::from(&mut out)
            .and(v)
            .and(&lv)
            .and(&rv)
            .par_for_each(|o, &v, &lv, &rv| *o = c1 * v - td * lv + ca2 * rv);
        Ok(out)
    }

    fn mdot(&self, a: &Array3<f64>, b: &Array3<f64>) -> f64 {
        let w: Array3<f64> = a * &self.vol;
        dot(
            w.as_slice().expect("standard layout"),
            b.as_slice().expect("standard layout"),
        )
    }

    fn stage(&mut self, theta: f64, c1: f64) -> Result<()> {
        let key = theta.to_bits();
        if self.stages.contains_key(&key) {
            return Ok(());
        }
        let ones = Array3::ones(self.grid.shape());
        let s1 = self.apply_s(theta, c1, &ones)?;
        let alpha = self.mdot(&ones, &s1) / self.mdot(&ones, &ones);
        let beta = theta * self.d + c1 / self.a2;
        let precond = Separable::new(self.grid, NEU, alpha, beta)?;
        let line = LineSchur::new(self.grid, theta * self.d, c1, self.a2);
        self.stages.insert(key, Stage { precond, line });
        Ok(())
    }

    /// z = B r, the stage's preconditioner.
    fn precondition(&self, theta: f64, c1: f64, r: &Array3<f64>) -> Result<Array3<f64>> {
        let st = &self.stages[&theta.to_bits()];
        match self.kind {
            PrecondKind::Separable => Ok(st.precond.solve(r)?.0),
            PrecondKind::Line => Ok(st.line.solve(r)),
            PrecondKind::Product => {
                let z1 = st.line.solve(r);
                let r1 = r - &self.apply_s(theta, c1, &z1)?;
                let z2 = z1 + st.precond.solve(&r1)?.0;
                let r2 = r - &self.apply_s(theta, c1, &z2)?;
                Ok(z2 + st.line.solve(&r2))
            }
        }
    }

    /// CG in the M inner product for S χ = b, from `x0`.
    fn cg(
        &self,
        theta: f64,
        c1: f64,
        b: &Array3<f64>,
        x0: Array3<f64>,
    ) -> Result<(Array3<f64>, usize)> {
        let bn = self.mdot(b, b).sqrt();
        if bn == 0.0 {
            return Ok((Array3::zeros(b.dim()), 0));
        }
        let mut x = x0;
        let mut res = b - &self.apply_s(theta, c1, &x)?;
        let mut z = self.precondition(theta, c1, &res)?;
        let mut p = z.clone();
        let mut rz = self.mdot(&res, &z);
        for it in 0..=CG_MAX {
            let rn = self.mdot(&res, &res).sqrt();
            if rn <= CG_TOL * bn {
                return Ok((x, it));
            }
            if it == CG_MAX {
                return Err(Error::NoConvergence {
                    solver: "physical traces stage (CG on the Schur complement in χ)".into(),
                    iterations: it,
                    residual: rn / bn,
                    tolerance: CG_TOL,
                });
            }
            let sp = self.apply_s(theta, c1, &p)?;
            let curv = self.mdot(&p, &sp);
            let positive = curv > 0.0 && rz > 0.0;
            if !positive {
                return Err(Error::NoConvergence {
                    solver: "physical traces stage (CG breakdown: S or the preconditioner not positive definite)".into(),
                    iterations: it,
                    residual: rn / bn,
                    tolerance: CG_TOL,
                });
            }
            let alpha = rz / curv;
            x.scaled_add(alpha, &p);
            res.scaled_add(-alpha, &sp);
            z = self.precondition(theta, c1, &res)?;
            let rz_new = self.mdot(&res, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            p *= beta;
            p += &z;
        }
        unreachable!("the loop returns at it == CG_MAX")
    }

    fn finish(&self, chi: &Array3<f64>, phi_i: Array3<f64>, g: Array3<f64>) -> Result<State> {
        let mut phi = g;
        prolong_into(&phi_i, &mut phi, DIR);
        let psi = chi + &(&phi * self.a2);
        if let Some(v) = psi.iter().chain(phi.iter()).find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "physical traces stage".into(),
                quantity: "psi/phi".into(),
                value: *v,
            });
        }
        Ok(State {
            psi,
            phi: Some(phi),
        })
    }
}

/// The discrete steady state (φ, ψ) on every node of the physical family
/// with `field`'s φ held on all six faces at time `t`
/// ([`super::BoundaryFamily::PhysicalTraces`]), for zero total charge Σ Vψ
/// (what a run from the consistent start conserves): χ = ψ − a²φ = c
/// everywhere, (L_D − a²)φ = c on the interior nodes, c from the charge.
/// The fixed point a run in time reaches only after the slow diffusion of
/// the face charge (module doc); here directly, by two separable solves.
///
/// ```
/// use ipmc3d::fd::steady_state_traces;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::field::{Field, Point};
/// use ipmc3d::model::potential::{Model, ModelOptions};
/// use ipmc3d::model::reading::ZFactorReading;
/// use ipmc3d::params::Params;
/// use ipmc3d::signal::VoltageInput;
/// let p = Params { h: 1e-4, w: 2e-4, l: 4e-4, c_minus: 1e-3, harmonics: 1, ..Params::default() };
/// let o = ModelOptions { z_factor: ZFactorReading::CornerConsistent, ..ModelOptions::default() };
/// let m = Model::new(&p, VoltageInput::Constant { value: 1.0 }, o).unwrap();
/// let g = Grid::uniform(&p, [24, 12, 24]).unwrap();
/// let (phi, _psi) = steady_state_traces(&g, &p, &m, 0.0).unwrap();
/// // U1 is that steady state in the continuum (∇²U1 = a²U1): 2nd-order close
/// // (max 2.13e-3 of V/2 on this grid, 5.5e-4 at twice the cells).
/// let (xs, ys, zs) = (g.x.nodes(), g.y.nodes(), g.z.nodes());
/// let mut err = 0.0f64;
/// for ((i, j, k), v) in phi.indexed_iter() {
///     let ex = m.phi(Point::new(xs[i], ys[j], zs[k], 0.0)).unwrap();
///     err = err.max((v - ex).abs() / 0.5);
/// }
/// assert!(err < 2.5e-3, "{err}");
/// ```
pub fn steady_state_traces(
    grid: &Grid,
    params: &Params,
    field: &dyn Field,
    t: f64,
) -> Result<(Array3<f64>, Array3<f64>)> {
    grid.check_box(params)?;
    let dv = params.derived()?;
    let pt = PhysicalTraces::new(grid, params.d, dv.k, dv.a, field)?;
    let g = pt.traces(t)?;
    let lift = pt.lifting(&g);
    let (phi0, _) = pt.screened.solve(&lift)?;
    let (phi1, _) = pt.screened.solve(&Array3::ones(lift.dim()))?;
    // φ_I = φ0 − c φ1; Σ V(a²φ + c) = 0.
    let mut full0 = g.clone();
    prolong_into(&phi0, &mut full0, DIR);
    let mut full1 = Array3::zeros(g.dim());
    prolong_into(&phi1, &mut full1, DIR);
    let ones = Array3::ones(g.dim());
    let (s0, s1, vt) = (
        pt.mdot(&ones, &full0),
        pt.mdot(&ones, &full1),
        pt.mdot(&ones, &ones),
    );
    let den = pt.a2 * s1 - vt;
    if !(den.is_finite() && den != 0.0) {
        return Err(Error::NonFinite {
            stage: "physical traces steady state".into(),
            quantity: "charge constraint a²Σ Vφ1 − Σ V".into(),
            value: den,
        });
    }
    let c = pt.a2 * s0 / den;
    let phi = full0 - &(full1 * c);
    let chi = Array3::from_elem(g.dim(), c);
    let st = pt.finish(&chi, restrict(&phi, DIR), g)?;
    Ok((st.phi.unwrap_or_default(), st.psi))
}

impl Problem for PhysicalTraces<'_> {
    fn rhs(&mut self, _t: f64, u: &State) -> Result<Array3<f64>> {
        let shape = u.psi.dim();
        let mut f = Array3::zeros(shape);
        laplacian::apply(self.grid, &u.psi, &mut f);
        let mut lq = Array3::zeros(shape);
        if let Some(phi) = &u.phi {
            laplacian::apply(self.grid, &(phi * self.a2), &mut lq);
        }
        let (d, k, kd) = (self.d, self.k, self.d * self.a2 - self.k);
        Zip::indexed(&mut f)
            .and(&u.psi)
            .and(&lq)
            .par_for_each(|(i, j, kk), f, &ps, &lq| {
                *f = if on_face(i, j, kk, shape) {
                    d * *f + kd * ps - d * lq
                } else {
                    d * *f - k * ps
                };
            });
        Ok(f)
    }

    fn solve(&mut self, t: f64, theta: f64, r: &Array3<f64>) -> Result<State> {
        let c1 = 1.0 - theta * (self.d * self.a2 - self.k);
        self.stage(theta, c1)?;
        let g = self.traces(t)?;
        let lift = self.lifting(&g);
        // φ_I of the face data alone: R(−Bg) = solve(Bg).
        let (phi_g, _) = self.screened.solve(&lift)?;
        let mut gext = g.clone();
        prolong_into(&phi_g, &mut gext, DIR);
        let b = r - &(&gext * (c1 * self.a2));
        let x0 = match &self.last_chi {
            Some(c) => c.clone(),
            None => Array3::zeros(r.dim()),
        };
        let (chi, iters) = self.cg(theta, c1, &b, x0)?;
        self.stats.0 += 1;
        self.stats.1 += iters;
        self.history.push(iters);
        // φ_I = R(χ_I − Bg) = −solve(χ_I) + solve(Bg).
        let (u, _) = self.screened.solve(&restrict(&chi, DIR))?;
        let phi_i = phi_g - u;
        let st = self.finish(&chi, phi_i, g)?;
        self.last_chi = Some(chi);
        Ok(st)
    }

    fn phi(&mut self, _t: f64, u: &State) -> Result<Array3<f64>> {
        Ok(u.phi.clone().unwrap_or_else(|| Array3::zeros(u.psi.dim())))
    }

    /// ψ = 0 and φ harmonic with the face data: L_D φ_I = −Bg.
    fn initial(&mut self) -> Result<State> {
        let g = self.traces(0.0)?;
        let z = Array3::zeros(self.grid.shape());
        if g.iter().all(|&v| v == 0.0) {
            return Ok(State {
                psi: z.clone(),
                phi: Some(z),
            });
        }
        let laplace = Separable::new(self.grid, DIR, 0.0, 1.0)?;
        let (phi_i, _) = laplace.solve(&self.lifting(&g))?;
        let mut phi = g;
        prolong_into(&phi_i, &mut phi, DIR);
        Ok(State {
            psi: z,
            phi: Some(phi),
        })
    }

    fn solver_stats(&self) -> (usize, usize) {
        self.stats
    }

    fn solver_name(&self) -> &'static str {
        "schur_cg_line_separable_line"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fd::scheme::{step, Scheme};
    use crate::mesh::{Side, Spacing, Stretch};
    use crate::model::potential::{Model, ModelOptions};
    use crate::model::reading::ZFactorReading;
    use crate::signal::VoltageInput;
    use std::time::Instant;

    fn run(
        kind: PrecondKind,
        grid: &Grid,
        p: &Params,
        field: &dyn Field,
        scheme: Scheme,
        dt: f64,
        steps: usize,
    ) -> (Vec<usize>, State, f64) {
        let dv = p.derived().unwrap();
        let t0 = Instant::now();
        let mut pt = PhysicalTraces::new(grid, p.d, dv.k, dv.a, field).unwrap();
        pt.kind = kind;
        let mut cur = pt.initial().unwrap();
        for n in 0..steps {
            cur = step(scheme, &mut pt, n as f64 * dt, dt, &cur, None).unwrap();
        }
        (pt.history, cur, t0.elapsed().as_secs_f64())
    }

    fn model(p: &Params, input: VoltageInput) -> Model {
        let o = ModelOptions {
            z_factor: ZFactorReading::CornerConsistent,
            ..ModelOptions::default()
        };
        Model::new(p, input, o).unwrap()
    }

    fn rel_diff(a: &State, b: &State) -> f64 {
        let m = |x: &Array3<f64>| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = |x: &Array3<f64>, y: &Array3<f64>| {
            x.iter()
                .zip(y)
                .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
                / m(x)
        };
        let (pa, pb) = (a.phi.as_ref().unwrap(), b.phi.as_ref().unwrap());
        d(&a.psi, &b.psi).max(d(pa, pb))
    }

    fn table1_sine() -> (Params, Model, Grid) {
        let p = Params {
            harmonics: 1,
            ..Params::default()
        };
        let input = VoltageInput::Sine {
            amplitude: 2.3,
            frequency: 0.16,
            phase: 0.0,
        };
        let sx = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(2e-9),
        };
        let g = Grid::new(&p, [128, 4, 16], [sx, Spacing::Uniform, Spacing::Uniform]).unwrap();
        let m = model(&p, input);
        (p, m, g)
    }

    /// The gap-decomposition box (Table 1, tanh-graded x with 2 nm first
    /// cells, 128×4×16), TR-BDF2 at dt = 1/32 s, two steps = four stages.
    /// Measured: the product preconditioner 2 iterations per stage, the
    /// separable solve alone 348–351; the states agree to 5.0e-11 of their
    /// largest value (both CGs stop at ‖b − Sχ‖_M ≤ 1e-12 ‖b‖_M; κ(S)
    /// amplifies that in the state). Asserted: ≤ 20 per stage, the separable
    /// solve alone > 100 (what the product is for), agreement within 1e-10.
    #[test]
    fn product_preconditioner_takes_few_iterations_on_the_table1_box() {
        let (p, m, g) = table1_sine();
        let (h_new, s_new, t_new) =
            run(PrecondKind::Product, &g, &p, &m, Scheme::TrBdf2, 0.03125, 2);
        let (h_old, s_old, t_old) = run(
            PrecondKind::Separable,
            &g,
            &p,
            &m,
            Scheme::TrBdf2,
            0.03125,
            2,
        );
        let diff = rel_diff(&s_old, &s_new);
        eprintln!("Table 1 box: product {h_new:?} ({t_new:.2} s), separable {h_old:?} ({t_old:.2} s), states differ by {diff:e}");
        assert_eq!(h_new.len(), 4);
        assert!(h_new.iter().all(|&n| (1..=20).contains(&n)), "{h_new:?}");
        assert!(h_old.iter().all(|&n| n > 100), "{h_old:?}");
        assert!(diff < 1e-10, "{diff:e}");
    }

    /// The small uniform box of `tests/library/fd_traces.rs` (a·h ≈ 5.3,
    /// 24×12×24), backward Euler, four steps: dt = 4000 s (y, z diffusion
    /// dominant, θd/Δy² ≈ 1e3) and dt = 1 ms (the face diagonal dominant).
    /// Measured: product 6, 6, 6, 6 and 10, 3, 3, 3; the line solve alone
    /// 78–86 at the long step (line Jacobi in y, z); the separable alone 6
    /// and 46–68. Asserted: the product ≤ 20 per stage at both steps and
    /// never above the separable solve alone; the line solve alone > 50 at
    /// the long step (why the product); at the long step the states agree
    /// with the separable solve's within 1e-10 (measured 1.7e-16).
    #[test]
    fn product_preconditioner_is_robust_on_a_uniform_box() {
        let p = Params {
            h: 1e-4,
            w: 2e-4,
            l: 4e-4,
            c_minus: 1e-3,
            harmonics: 1,
            ..Params::default()
        };
        let m = model(&p, VoltageInput::Constant { value: 1.0 });
        let g = Grid::uniform(&p, [24, 12, 24]).unwrap();
        for dt in [4000.0, 1e-3] {
            let be = Scheme::BackwardEuler;
            let (h_new, s_new, _) = run(PrecondKind::Product, &g, &p, &m, be, dt, 4);
            let (h_sep, s_sep, _) = run(PrecondKind::Separable, &g, &p, &m, be, dt, 4);
            let (h_line, _, _) = run(PrecondKind::Line, &g, &p, &m, be, dt, 4);
            let diff = rel_diff(&s_sep, &s_new);
            eprintln!("dt = {dt:e}: product {h_new:?}, separable {h_sep:?}, line {h_line:?}, states differ by {diff:e}");
            assert!(h_new.iter().all(|&n| (1..=20).contains(&n)), "{h_new:?}");
            assert!(
                h_new.iter().zip(&h_sep).all(|(a, b)| a <= b),
                "{h_new:?} {h_sep:?}"
            );
            if dt > 1.0 {
                assert!(h_line.iter().all(|&n| n > 50), "{h_line:?}");
                assert!(diff < 1e-10, "{diff:e}");
            }
        }
    }
}
