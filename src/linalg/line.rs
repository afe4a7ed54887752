//! Matrix-free x-line solver for (αI − βL)u = r on anisotropic grids.
//!
//! # The splitting
//!
//! Write A = αI − βL on the unknowns (the unweighted rows of [`super::Separable`],
//! Dirichlet neighbours lifted into r) as A = M − N, with M the x-tridiagonal
//! part of every (j, k) line (the whole diagonal of A and its x couplings) and
//! N the off-line (y, z) couplings, entrywise ≥ 0. Line-Jacobi is the
//! stationary iteration
//!
//! ```text
//! M u_{k+1} = r + N u_k,    δ_{k+1} = u_{k+1} − u_k = M⁻¹ N δ_k,    δ_0 = M⁻¹ r
//! ```
//!
//! and the residual of u_k is r − A u_k = N δ_k: it needs only the last
//! increment, so one pass over memory per iteration reads δ_k, forms N δ_k
//! plane by plane (N has no x coupling) while eliminating the x-tridiagonal
//! (the fused residual sweep), back-substitutes the line in cache and adds
//! δ_{k+1} to u.
//!
//! # Convergence and the stopping rule
//!
//! M is a tridiagonal M-matrix whose row excess (diagonal − |x couplings|)
//! is at least e = α + β(c_y + c_z) ≥ α, so ‖M⁻¹‖∞ ≤ 1/e_min and
//!
//! ```text
//! q = ‖M⁻¹N‖∞ ≤ ‖N‖∞ / e_min,      ‖δ_{k+1}‖∞ ≤ q ‖δ_k‖∞,      ‖r − A u_k‖∞ ≤ ‖N‖∞ ‖δ_k‖∞ .
//! ```
//!
//! Both bounds are computed from the factors, without an extra pass: the
//! iteration stops once ‖N‖∞‖δ_k‖∞ ≤ tol·‖r‖∞ (a rigorous bound of the
//! relative residual), and when q < 1 it knows one pass ahead that the next
//! pass is the last, so that pass writes u only (no increment array).
//! On the graded Table 1 box at a TR-BDF2 stage (dt = 1 ms) q ≈ 2e−8: the
//! first pass predicts that the second is the last, so a solve reads r,
//! writes δ_0, reads δ_0 and writes u — four array moves — and the relative
//! residual bound is ~3e−16. On a uniform grid with α ≪ β/Δ², q → 1 and line-Jacobi stalls:
//! [`SolverDecision::decide`] then picks the separable solver, and the line
//! solver itself stops with [`Error::NoConvergence`] after `max_iter` passes
//! instead of returning a wrong answer.
//!
//! # Shared factors
//!
//! The line operator of (j, k) is the x-tridiagonal plus β(c_y(j) + c_z(k)) on
//! its diagonal. The y rows are grouped into classes of equal c_y (relative
//! 1e−12; the class representative's diagonal is used in M and the small
//! difference moves to N, so the splitting stays exact); the factors are
//! stored per (row, y class, k): one z-line of factors per x row on a grid
//! uniform in y, against one full array per factor in the separable solver.
//!
//! Parallel over y rows (each task owns the (x, z) slab of one j), with
//! rayon; every value is computed by the same operations whatever the
//! number of threads, so the result is deterministic.

use std::sync::Mutex;

use ndarray::Array3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{AxisBc, LinearSolver, SolveInfo};
use crate::error::{Error, Result};
use crate::mesh::Grid;

/// Above this bound q of ‖M⁻¹N‖∞, [`SolverDecision::decide`] keeps the
/// separable solver. At q ≤ 1e−3 every pass gains at least three digits, so
/// a relative residual of 1e−12 takes at most five passes of about three
/// array moves each — cheaper than the separable solver's dense in-plane
/// transforms (about 495 flops per unknown on the 256×64×181 box); above it
/// the pass count grows as 12 / log10(1/q) and line-Jacobi loses its edge.
pub const AUTO_MAX_BOUND: f64 = 1e-3;

/// Relative tolerance under which two y rows share their line factors.
const CLASS_RTOL: f64 = 1e-12;

/// Stopping rule of the line solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LineParams {
    /// Relative residual bound ‖N‖∞‖δ‖∞/‖r‖∞ at which to stop, in (0, 1).
    pub tol: f64,
    /// Most passes (line solves) before [`Error::NoConvergence`], ≥ 1.
    pub max_iter: usize,
}

impl Default for LineParams {
    /// tol 1e−12 (agreement with the separable solver to 1e−10 on the graded
    /// and uniform grids of the tests), at most 200 passes.
    fn default() -> Self {
        LineParams {
            tol: 1e-12,
            max_iter: 200,
        }
    }
}

impl LineParams {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return Err(Error::invalid("solver.line.tol", self.tol, "(0, 1)"));
        }
        if self.max_iter == 0 {
            return Err(Error::invalid(
                "solver.line.max_iter",
                self.max_iter,
                ">= 1",
            ));
        }
        Ok(())
    }
}

/// The off-line coupling of an operator, measured from its coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coupling {
    /// max over rows of (largest off-line entry) / (diagonal entry).
    pub ratio: f64,
    /// The bound q ≥ ‖M⁻¹N‖∞ of the line-Jacobi contraction (+∞ when M has
    /// no row excess, e.g. α = 0 with Neumann x closure).
    pub bound: f64,
}

/// Which solver `Auto` chose for one operator, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverDecision {
    /// "line" or "separable".
    pub solver: &'static str,
    /// The measured coupling.
    pub coupling: Coupling,
    /// One sentence for reports.
    pub reason: String,
}

impl SolverDecision {
    /// Measures the coupling of (αI − βL) on `grid` with closures `bc` and
    /// picks the line solver when its contraction bound is at most
    /// [`AUTO_MAX_BOUND`], the separable solver otherwise.
    pub fn decide(grid: &Grid, bc: [AxisBc; 3], alpha: f64, beta: f64) -> Result<SolverDecision> {
        let coupling = Line::new(grid, bc, alpha, beta, LineParams::default())?.coupling();
        let line = coupling.bound <= AUTO_MAX_BOUND;
        let reason = format!(
            "off-line coupling {:.2e} of the diagonal, line-Jacobi contraction bound {:.2e} {} {AUTO_MAX_BOUND:e}",
            coupling.ratio,
            coupling.bound,
            if line { "<=" } else { ">" }
        );
        Ok(SolverDecision {
            solver: if line { "line" } else { "separable" },
            coupling,
            reason,
        })
    }
}

/// The factored x-line solver (see the module doc).
#[derive(Debug)]
pub struct Line {
    bc: [AxisBc; 3],
    dims: (usize, usize, usize),
    /// −β·lo_x per x row (row 0 unused).
    sub: Vec<f64>,
    /// y class of every y row, and the number of classes.
    ycls: Vec<usize>,
    nyc: usize,
    /// c′ and 1/pivot at [(r·nyc + class)·mz + k].
    cp: Vec<f64>,
    pinv: Vec<f64>,
    /// Off-line weights β·c (0 towards a lifted or absent neighbour).
    wym: Vec<f64>,
    wyp: Vec<f64>,
    wzm: Vec<f64>,
    wzp: Vec<f64>,
    /// β(c_y(j) − c_y(class of j)): the diagonal left to N.
    dy: Vec<f64>,
    nnorm: f64,
    coupling: Coupling,
    params: LineParams,
    /// Increment arrays kept between solves (every element is overwritten
    /// by the pass that uses one, so their contents never matter).
    spare: Mutex<Vec<Array3<f64>>>,
}

/// A raw pointer to an output array; tasks write disjoint (j) slabs.
#[derive(Clone, Copy)]
struct Out(*mut f64);
// SAFETY: every task writes only the elements (·, j, ·) of its own j.
unsafe impl Send for Out {}
unsafe impl Sync for Out {}

/// What a pass does with u.
enum UMode<'a> {
    /// u is not touched (the first pass: u = δ_0, kept in the increment).
    Skip,
    /// u = base + δ into a fresh array.
    Init(&'a [f64], Out),
    /// u += δ in place.
    Add(Out),
}

/// Per-pass maxima: |N δ_prev| (the residual of the previous iterate), |δ|.
#[derive(Clone, Copy, Default)]
struct PassStats {
    res: f64,
    delta: f64,
    /// A non-finite increment was seen.
    bad: bool,
}

impl Line {
    /// Factors the line operators of (αI − βL) for `grid` with closures `bc`.
    ///
    /// ```
    /// use ipmc3d::mesh::Grid;
    /// use ipmc3d::linalg::{AxisBc, Line, LineParams, LinearSolver};
    /// use ipmc3d::params::Params;
    /// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
    /// let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
    /// let s = Line::new(&g, [AxisBc::Dirichlet; 3], 1.0, 1e-3, LineParams::default()).unwrap();
    /// let r = ndarray::Array3::from_elem((7, 7, 7), 2.0);
    /// let (u, info) = s.solve(&r).unwrap();
    /// assert!(info.residual <= 1e-12 && u[[3, 3, 3]] > 1.9);
    /// ```
    pub fn new(
        grid: &Grid,
        bc: [AxisBc; 3],
        alpha: f64,
        beta: f64,
        params: LineParams,
    ) -> Result<Line> {
        params.validate()?;
        if !(alpha.is_finite() && beta.is_finite() && alpha >= 0.0 && beta >= 0.0)
            || alpha + beta <= 0.0
        {
            return Err(Error::invalid(
                "line.(alpha, beta)",
                format!("({alpha:e}, {beta:e})"),
                "finite, >= 0, not both 0",
            ));
        }
        let ax = grid.axes();
        let idx: Vec<Vec<usize>> = (0..3)
            .map(|a| bc[a].unknowns(ax[a].nodes().len()).collect())
            .collect();
        let (mx, my, mz) = (idx[0].len(), idx[1].len(), idx[2].len());
        // Off-line weights towards unknown neighbours only.
        let weights = |a: usize| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let (lo, up) = (ax[a].lower(), ax[a].upper());
            let m = idx[a].len();
            let c: Vec<f64> = idx[a].iter().map(|&i| lo[i] + up[i]).collect();
            let wm = (0..m)
                .map(|q| if q > 0 { beta * lo[idx[a][q]] } else { 0.0 })
                .collect();
            let wp = (0..m)
                .map(|q| if q + 1 < m { beta * up[idx[a][q]] } else { 0.0 })
                .collect();
            (c, wm, wp)
        };
        let (cy, wym, wyp) = weights(1);
        let (cz, wzm, wzp) = weights(2);
        let mut reps: Vec<f64> = Vec::new();
        let ycls: Vec<usize> = cy
            .iter()
            .map(|&c| {
                match reps
                    .iter()
                    .position(|&r| (c - r).abs() <= CLASS_RTOL * r.abs())
                {
                    Some(p) => p,
                    None => {
                        reps.push(c);
                        reps.len() - 1
                    }
                }
            })
            .collect();
        let nyc = reps.len();
        let dy: Vec<f64> = cy
            .iter()
            .zip(&ycls)
            .map(|(&c, &q)| beta * (c - reps[q]))
            .collect();
        let (lo, up) = (grid.x.lower(), grid.x.upper());
        let sub: Vec<f64> = idx[0].iter().map(|&i| -beta * lo[i]).collect();
        let sup: Vec<f64> = idx[0].iter().map(|&i| -beta * up[i]).collect();
        let dx: Vec<f64> = idx[0]
            .iter()
            .map(|&i| alpha + beta * (lo[i] + up[i]))
            .collect();
        let mut cp = vec![0.0; mx * nyc * mz];
        let mut pinv = vec![0.0; mx * nyc * mz];
        let mut excess = f64::INFINITY;
        let mut ratio: f64 = 0.0;
        let off_z: Vec<f64> = (0..mz).map(|k| wzm[k].max(wzp[k])).collect();
        for (c, &rep) in reps.iter().enumerate() {
            for (k, &czk) in cz.iter().enumerate() {
                let mut prev_cp = 0.0;
                for r in 0..mx {
                    let d = dx[r] + beta * (rep + czk);
                    let x_off = if r > 0 { sub[r].abs() } else { 0.0 }
                        + if r + 1 < mx { sup[r].abs() } else { 0.0 };
                    excess = excess.min(d - x_off);
                    let den = d - if r > 0 { sub[r] * prev_cp } else { 0.0 };
                    let at = (r * nyc + c) * mz + k;
                    pinv[at] = 1.0 / den;
                    prev_cp = if r + 1 < mx { sup[r] / den } else { 0.0 };
                    cp[at] = prev_cp;
                }
            }
        }
        for j in 0..my {
            let off_y = wym[j].max(wyp[j]);
            for (&czk, &ozk) in cz.iter().zip(&off_z) {
                for &dxr in &dx {
                    let d = dxr + beta * (cy[j] + czk);
                    ratio = ratio.max(off_y.max(ozk) / d);
                }
            }
        }
        if pinv.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "line factor".into(),
                quantity: "pivot".into(),
                value: f64::NAN,
            });
        }
        let ny_norm = (0..my)
            .map(|j| wym[j] + wyp[j] + dy[j].abs())
            .fold(0.0, f64::max);
        let nz_norm = (0..mz).map(|k| wzm[k] + wzp[k]).fold(0.0, f64::max);
        let nnorm = ny_norm + nz_norm;
        let bound = if excess > 0.0 {
            nnorm / excess
        } else {
            f64::INFINITY
        };
        Ok(Line {
            bc,
            dims: (mx, my, mz),
            sub,
            ycls,
            nyc,
            cp,
            pinv,
            wym,
            wyp,
            wzm,
            wzp,
            dy,
            nnorm,
            coupling: Coupling { ratio, bound },
            params,
            spare: Mutex::new(Vec::new()),
        })
    }

    /// A spare increment array (reused across solves: no page faults).
    fn take(&self) -> Array3<f64> {
        let spare = self.spare.lock().ok().and_then(|mut v| v.pop());
        spare.unwrap_or_else(|| Array3::zeros(self.dims))
    }

    /// Returns an increment array to the spares (two are kept).
    fn give(&self, a: Array3<f64>) {
        if let Ok(mut v) = self.spare.lock() {
            if v.len() < 2 {
                v.push(a);
            }
        }
    }

    /// The measured off-line coupling and the contraction bound.
    pub fn coupling(&self) -> Coupling {
        self.coupling
    }

    /// Closures this solver was built for.
    pub fn bc(&self) -> [AxisBc; 3] {
        self.bc
    }

    /// Distinct line factorisations stored (y classes × z-lines).
    pub fn factorisations(&self) -> usize {
        self.nyc * self.dims.2
    }

    /// One pass: s = src (first pass) or s = N·src (the residual of the
    /// previous iterate), δ = M⁻¹ s line by line; δ written to `delta` if
    /// given, u updated per `u`.
    fn pass(&self, src: &[f64], residual: bool, delta: Option<Out>, u: UMode) -> PassStats {
        let (mx, my, mz) = self.dims;
        let plane = my * mz;
        let stats: Vec<PassStats> = (0..my)
            .into_par_iter()
            .map_init(
                || vec![0.0; mx * mz],
                |f, j| {
                    let mut st = PassStats::default();
                    let yc = self.ycls[j];
                    let (wm, wp, dj) = (self.wym[j], self.wyp[j], self.dy[j]);
                    for r in 0..mx {
                        let base = r * plane + j * mz;
                        let fac = (r * self.nyc + yc) * mz;
                        let piv = &self.pinv[fac..fac + mz];
                        let (done, rest) = f.split_at_mut(r * mz);
                        let row = &mut rest[..mz];
                        if residual {
                            let c = &src[base..base + mz];
                            let ym = if j > 0 { &src[base - mz..base] } else { c };
                            let yp = if j + 1 < my {
                                &src[base + mz..base + 2 * mz]
                            } else {
                                c
                            };
                            self.offline(c, ym, yp, wm, wp, dj, row);
                        } else {
                            row.copy_from_slice(&src[base..base + mz]);
                        }
                        if residual {
                            st.res = st.res.max(max_abs(row).0);
                        }
                        if r == 0 {
                            for (v, p) in row.iter_mut().zip(piv) {
                                *v *= p;
                            }
                        } else {
                            let sub = self.sub[r];
                            let prev = &done[(r - 1) * mz..];
                            for ((v, p), pv) in row.iter_mut().zip(piv).zip(prev) {
                                *v = (*v - sub * pv) * p;
                            }
                        }
                    }
                    for r in (0..mx.saturating_sub(1)).rev() {
                        let fac = (r * self.nyc + yc) * mz;
                        let cpr = &self.cp[fac..fac + mz];
                        let (head, tail) = f.split_at_mut((r + 1) * mz);
                        let row = &mut head[r * mz..];
                        for ((v, c), nv) in row.iter_mut().zip(cpr).zip(&tail[..mz]) {
                            *v -= c * nv;
                        }
                    }
                    for r in 0..mx {
                        let base = r * plane + j * mz;
                        let row = &f[r * mz..(r + 1) * mz];
                        let (m, finite) = max_abs(row);
                        st.bad |= !finite;
                        st.delta = st.delta.max(m);
                        // SAFETY: base..base + mz lies in the (r, j, ·) z-line of an
                        // array of mx·my·mz elements; only the task of this j writes it.
                        unsafe {
                            if let Some(Out(d)) = delta {
                                std::ptr::copy_nonoverlapping(row.as_ptr(), d.add(base), mz);
                            }
                            match u {
                                UMode::Skip => {}
                                UMode::Init(b, Out(p)) => {
                                    let out = std::slice::from_raw_parts_mut(p.add(base), mz);
                                    for ((o, v), bv) in out.iter_mut().zip(row).zip(&b[base..]) {
                                        *o = bv + v;
                                    }
                                }
                                UMode::Add(Out(p)) => {
                                    let out = std::slice::from_raw_parts_mut(p.add(base), mz);
                                    for (o, v) in out.iter_mut().zip(row) {
                                        *o += v;
                                    }
                                }
                            }
                        }
                    }
                    st
                },
            )
            .collect();
        stats.iter().fold(PassStats::default(), |a, s| PassStats {
            res: a.res.max(s.res),
            delta: a.delta.max(s.delta),
            bad: a.bad || s.bad,
        })
    }

    /// out = N δ on one z-line: c = δ(r, j, ·), ym/yp its y neighbours.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn offline(
        &self,
        c: &[f64],
        ym: &[f64],
        yp: &[f64],
        wm: f64,
        wp: f64,
        dj: f64,
        out: &mut [f64],
    ) {
        let n = out.len();
        let (zm, zp) = (&self.wzm[..n], &self.wzp[..n]);
        let (c, ym, yp) = (&c[..n], &ym[..n], &yp[..n]);
        let y = |k: usize| wm * ym[k] + wp * yp[k] - dj * c[k];
        if n == 1 {
            out[0] = y(0);
            return;
        }
        out[0] = y(0) + zp[0] * c[1];
        out[n - 1] = y(n - 1) + zm[n - 1] * c[n - 2];
        let m = n - 2;
        let (cl, cc, cr) = (&c[..m], &c[1..n - 1], &c[2..]);
        let (ym, yp, zm, zp) = (&ym[1..n - 1], &yp[1..n - 1], &zm[1..n - 1], &zp[1..n - 1]);
        let o = &mut out[1..n - 1];
        for k in 0..m {
            o[k] = wm * ym[k] + wp * yp[k] - dj * cc[k] + zm[k] * cl[k] + zp[k] * cr[k];
        }
    }
}

/// (max |v|, all finite) over a slice, eight lanes at a time so that it
/// vectorises: the max skips NaN, so finiteness is the sum of v·0 (NaN as
/// soon as one value is NaN or ±inf).
fn max_abs(v: &[f64]) -> (f64, bool) {
    let mut lanes = [0.0f64; 8];
    let mut zero = [0.0f64; 8];
    let mut it = v.chunks_exact(8);
    for ch in &mut it {
        for ((l, z), x) in lanes.iter_mut().zip(&mut zero).zip(ch) {
            let a = x.abs();
            *l = if a > *l { a } else { *l };
            *z += x * 0.0;
        }
    }
    let rest = it.remainder();
    let tail = rest
        .iter()
        .fold(0.0f64, |m, x| if x.abs() > m { x.abs() } else { m });
    let z = zero.iter().sum::<f64>() + rest.iter().map(|x| x * 0.0).sum::<f64>();
    (
        lanes.iter().fold(tail, |m, &l| if l > m { l } else { m }),
        z.is_finite(),
    )
}

impl LinearSolver for Line {
    fn solve(&self, rhs: &Array3<f64>) -> Result<(Array3<f64>, SolveInfo)> {
        if rhs.dim() != self.dims {
            return Err(Error::invalid(
                "line.rhs shape",
                format!("{:?}", rhs.dim()),
                &format!("{:?} (the unknowns of the factored operator)", self.dims),
            ));
        }
        let rs = rhs.as_standard_layout();
        let r = rs.as_slice().expect("standard layout");
        let rn = max_abs(r).0;
        if rn == 0.0 {
            return Ok((Array3::zeros(self.dims), SolveInfo::default()));
        }
        let LineParams { tol, max_iter } = self.params;
        let q = self.coupling.bound;
        let mut dprev = self.take();
        let st = self.pass(r, false, Some(Out(dprev.as_mut_ptr())), UMode::Skip);
        if st.bad {
            return Err(nonfinite());
        }
        let mut dmax = st.delta;
        let mut u: Option<Array3<f64>> = None;
        let mut iterations = 1;
        loop {
            let bound = self.nnorm * dmax / rn;
            if bound <= tol {
                let u = u.unwrap_or_else(|| dprev.clone());
                self.give(dprev);
                return Ok(done(u, iterations, bound));
            }
            if iterations >= max_iter {
                return Err(Error::NoConvergence {
                    solver: "line (x-line Jacobi)".into(),
                    iterations,
                    residual: bound,
                    tolerance: tol,
                });
            }
            // The next pass is the last when its increment is bound to be small
            // enough (factor 2 of margin for rounding): it then writes u only.
            let last = q < 1.0 && 2.0 * self.nnorm * q * dmax <= tol * rn;
            let mut dnext = if last { None } else { Some(self.take()) };
            let dout = dnext.as_mut().map(|d| Out(d.as_mut_ptr()));
            let src = dprev.as_slice().expect("fresh array");
            let st = match u.as_mut() {
                None => {
                    // Uninitialised: the pass writes every element (no memset,
                    // and no page faults when the allocator reuses memory).
                    let mut un = Array3::<f64>::uninit(self.dims);
                    let out = Out(un.as_mut_ptr().cast::<f64>());
                    let st = self.pass(src, true, dout, UMode::Init(src, out));
                    // SAFETY: UMode::Init wrote u(r, j, k) for every r, j, k (every
                    // task j writes all r and k of its slab, and every j has a task).
                    u = Some(unsafe { un.assume_init() });
                    st
                }
                Some(uu) => self.pass(src, true, dout, UMode::Add(Out(uu.as_mut_ptr()))),
            };
            iterations += 1;
            let measured = st.res / rn;
            dmax = st.delta;
            if st.bad {
                return Err(nonfinite());
            }
            if last {
                let bound = self.nnorm * dmax / rn;
                if bound > tol {
                    return Err(Error::NoConvergence {
                        solver: "line (x-line Jacobi, predicted last pass)".into(),
                        iterations,
                        residual: bound,
                        tolerance: tol,
                    });
                }
                self.give(dprev);
                return Ok(done(u.expect("set above"), iterations, bound));
            }
            // The measured residual of the previous iterate already meets tol:
            // the iterate just formed is at least as good.
            if measured <= tol {
                self.give(dprev);
                if let Some(d) = dnext {
                    self.give(d);
                }
                return Ok(done(u.expect("set above"), iterations, measured));
            }
            self.give(std::mem::replace(
                &mut dprev,
                dnext.expect("not the last pass"),
            ));
        }
    }

    fn name(&self) -> &'static str {
        "line"
    }
}

fn nonfinite() -> Error {
    Error::NonFinite {
        stage: "line solve".into(),
        quantity: "solution increment".into(),
        value: f64::NAN,
    }
}

fn done(u: Array3<f64>, iterations: usize, residual: f64) -> (Array3<f64>, SolveInfo) {
    (
        u,
        SolveInfo {
            iterations,
            residual,
        },
    )
}
