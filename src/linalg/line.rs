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
//! increment, so a pass forms N δ_k plane by plane (N has no x coupling)
//! while eliminating the x-tridiagonal (the fused residual sweep) and
//! back-substitutes the line in cache.
//!
//! # Convergence and the number of passes
//!
//! M is a tridiagonal M-matrix whose row excess (diagonal − |x couplings|)
//! is at least e = α + β(c_y + c_z) ≥ α, so M⁻¹ ≥ 0, ‖M⁻¹‖∞ ≤ 1/e_min and
//!
//! ```text
//! q = ‖M⁻¹N‖∞ ≤ ‖N‖∞ / e_min,      ‖δ_{k+1}‖∞ ≤ q ‖δ_k‖∞,      ‖r − A u_k‖∞ ≤ ‖N‖∞ ‖δ_k‖∞ .
//! ```
//!
//! With ‖δ_0‖∞ ≤ ‖r‖∞/e_min, the p-pass iterate u_{p−1} has relative
//! residual ≤ ‖N‖∞ q^{p−1}/e_min = q^p: the pass count is known before the
//! first pass ([`Line::passes_bound`]). On the graded Table 1 box at a TR-BDF2
//! stage (dt = 1 ms) q ≈ 8e−8, so q² ≈ 7e−15 ≤ tol = 1e−12 < q: two passes,
//! u = δ_0 + M⁻¹N δ_0. The bound actually reached, ‖N‖∞‖δ_{p−1}‖∞/‖r‖∞
//! (~3e−15 there), is measured in the same sweep and returned; should
//! rounding ever leave it above tol, the multi-pass iteration decides.
//!
//! # One sweep over memory for two passes
//!
//! N δ_0 on y row j needs δ_0 on rows j − 1, j, j + 1 only. So the one- and
//! two-pass solves walk each task's range of y rows with δ_0 of three
//! (x, z) slabs in a ring (in cache), computing the slab j + 1 just before
//! slab j's second pass; r is read once (plus one slab either side of a
//! task's range) and u written once, with non-temporal stores (u is not read
//! back, so its lines need no read-for-ownership and do not evict the ring);
//! no increment array exists. The first pass software-prefetches r a few
//! rows ahead (a slab's z-rows, 1.4 KB each, lie a y-plane apart: too
//! short a stream for the hardware prefetcher). The hot loops run over
//! slices cut to the z-line length, in an AVX2 build when the CPU has it
//! (the same operations in the same order: bitwise the same result).
//!
//! The floor: any solver at this accuracy reads r and writes u, 2 × 8 B per
//! unknown (46.3 MB on the 2 891 700 unknowns of the graded box); the shared
//! factors (2·mx numbers per line operator) and the ring stay in cache. This
//! solver moves exactly that, plus the halo slabs, so its floor is those
//! bytes over the STREAM-triad bandwidth (`benches/fd_step.rs`, group
//! `line_vs_separable`; write-allocate not counted, as for the triad). With
//! p > 2 passes (q² > tol) the iteration runs one sweep per pass
//! (the multi-pass loop: read δ_k, write δ_{k+1} and u), the
//! pass predicted to be the last writing u only; on a uniform grid with
//! α ≪ β/Δ², q → 1 and line-Jacobi stalls: [`SolverDecision::decide`] then
//! picks the separable solver, and the line solver itself stops with
//! [`Error::NoConvergence`] after `max_iter` passes instead of returning a
//! wrong answer.
//!
//! # Shared factors
//!
//! The line operator of (j, k) is the x-tridiagonal plus β(c_y(j) + c_z(k))
//! on its diagonal. The y rows and the z points are grouped into classes of
//! equal c_y, c_z (relative 1e−12; the class representative's diagonal is
//! used in M and the small difference moves to N, so the splitting stays
//! exact); one factorisation (c′, 1/pivot: 2·mx numbers) is stored per
//! (y class, z class). On a grid uniform in y and z (the graded box) that is
//! one factorisation for all 11 098 lines — O(nx), against one full array
//! per factor in the separable solver. With several z classes the factors
//! are also spread over z (one row of mz per x row and y class) so that the
//! hot loop reads a contiguous row.
//!
//! Parallel over y rows (each task owns the (x, z) slabs of its rows), with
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
    /// y class of every y row, the numbers of y and z classes.
    ycls: Vec<usize>,
    nyc: usize,
    nzc: usize,
    /// c′ and 1/pivot of every distinct line operator, at
    /// [(r·nyc + y class)·nzc + z class]: O(nx) numbers per operator.
    cp: Vec<f64>,
    pinv: Vec<f64>,
    /// With more than one z class, the same factors spread over z,
    /// at [(r·nyc + y class)·mz + k] (empty otherwise), so that the hot loop
    /// reads a contiguous row instead of gathering through `zcls`.
    cp_rows: Vec<f64>,
    pinv_rows: Vec<f64>,
    /// Off-line weights β·c (0 towards a lifted or absent neighbour).
    wym: Vec<f64>,
    wyp: Vec<f64>,
    wzm: Vec<f64>,
    wzp: Vec<f64>,
    /// β(c_y(j) − c_y(class of j)) and β(c_z(k) − c_z(class of k)): the
    /// diagonal left to N.
    dy: Vec<f64>,
    dz: Vec<f64>,
    nnorm: f64,
    coupling: Coupling,
    params: LineParams,
    /// The CPU has AVX2 (the hot loops run in their AVX2 build).
    avx2: bool,
    /// Increment arrays kept between solves of the multi-pass path (every
    /// element is overwritten by the pass that uses one, so their contents
    /// never matter).
    spare: Mutex<Vec<Array3<f64>>>,
}

/// A raw pointer to an output array; tasks write disjoint (j) slabs.
#[derive(Clone, Copy)]
struct Out(*mut f64);
// SAFETY: every task writes only the elements (·, j, ·) of its own j.
unsafe impl Send for Out {}
unsafe impl Sync for Out {}

/// The z-rows (r, ·) of one slab, either inside a full (mx, my, mz) array
/// (offset j·mz, stride my·mz) or in a slab buffer (offset 0, stride mz).
#[derive(Clone, Copy)]
struct Rows<'a> {
    s: &'a [f64],
    off: usize,
    stride: usize,
    mz: usize,
}

impl<'a> Rows<'a> {
    #[inline(always)]
    fn row(&self, r: usize) -> &'a [f64] {
        let a = self.off + r * self.stride;
        &self.s[a..a + self.mz]
    }
}

/// Where the rows (r, j, ·) of a finished slab go.
#[derive(Clone, Copy)]
enum UMode<'a> {
    /// Nowhere (the first multi-pass pass: u = δ_0, kept in the increment).
    Skip,
    /// u = base + δ.
    Init(Rows<'a>, Out),
    /// u += δ in place.
    Add(Out),
    /// u = δ.
    Set(Out),
}

/// One x row's factor over a z-line: a single value when every z point
/// shares the line operator, a row otherwise.
#[derive(Clone, Copy)]
enum Coef<'a> {
    One(f64),
    Row(&'a [f64]),
}

/// Per-pass maxima: |r| read, |N δ_prev| (the residual of the previous
/// iterate), |δ|, and whether a non-finite value was written.
#[derive(Clone, Copy, Default)]
struct PassStats {
    rhs: f64,
    res: f64,
    delta: f64,
    bad: bool,
}

impl PassStats {
    fn join(self, s: PassStats) -> PassStats {
        PassStats {
            rhs: self.rhs.max(s.rhs),
            res: self.res.max(s.res),
            delta: self.delta.max(s.delta),
            bad: self.bad || s.bad,
        }
    }
}

/// Groups `c` into classes of equal value (relative [`CLASS_RTOL`]):
/// (class of every entry, class representatives).
fn classes(c: &[f64]) -> (Vec<usize>, Vec<f64>) {
    let mut reps: Vec<f64> = Vec::new();
    let cls = c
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
    (cls, reps)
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
        let (ycls, yreps) = classes(&cy);
        let (zcls, zreps) = classes(&cz);
        let (nyc, nzc) = (yreps.len(), zreps.len());
        let dy: Vec<f64> = cy
            .iter()
            .zip(&ycls)
            .map(|(&c, &q)| beta * (c - yreps[q]))
            .collect();
        let dz: Vec<f64> = cz
            .iter()
            .zip(&zcls)
            .map(|(&c, &q)| beta * (c - zreps[q]))
            .collect();
        let (lo, up) = (grid.x.lower(), grid.x.upper());
        let sub: Vec<f64> = idx[0].iter().map(|&i| -beta * lo[i]).collect();
        let sup: Vec<f64> = idx[0].iter().map(|&i| -beta * up[i]).collect();
        let dx: Vec<f64> = idx[0]
            .iter()
            .map(|&i| alpha + beta * (lo[i] + up[i]))
            .collect();
        let mut cp = vec![0.0; mx * nyc * nzc];
        let mut pinv = vec![0.0; mx * nyc * nzc];
        let mut excess = f64::INFINITY;
        for (yc, &yrep) in yreps.iter().enumerate() {
            for (zc, &zrep) in zreps.iter().enumerate() {
                let mut prev_cp = 0.0;
                for r in 0..mx {
                    let d = dx[r] + beta * (yrep + zrep);
                    let x_off = if r > 0 { sub[r].abs() } else { 0.0 }
                        + if r + 1 < mx { sup[r].abs() } else { 0.0 };
                    excess = excess.min(d - x_off);
                    let den = d - if r > 0 { sub[r] * prev_cp } else { 0.0 };
                    let at = (r * nyc + yc) * nzc + zc;
                    pinv[at] = 1.0 / den;
                    prev_cp = if r + 1 < mx { sup[r] / den } else { 0.0 };
                    cp[at] = prev_cp;
                }
            }
        }
        let mut ratio: f64 = 0.0;
        let off_z: Vec<f64> = (0..mz).map(|k| wzm[k].max(wzp[k])).collect();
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
        let spread = |f: &[f64]| -> Vec<f64> {
            if nzc == 1 {
                return Vec::new();
            }
            (0..mx * nyc)
                .flat_map(|ry| zcls.iter().map(move |&zc| f[ry * nzc + zc]))
                .collect()
        };
        let (cp_rows, pinv_rows) = (spread(&cp), spread(&pinv));
        let ny_norm = (0..my)
            .map(|j| wym[j] + wyp[j] + dy[j].abs())
            .fold(0.0, f64::max);
        let nz_norm = (0..mz)
            .map(|k| wzm[k] + wzp[k] + dz[k].abs())
            .fold(0.0, f64::max);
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
            nzc,
            cp,
            pinv,
            cp_rows,
            pinv_rows,
            wym,
            wyp,
            wzm,
            wzp,
            dy,
            dz,
            nnorm,
            coupling: Coupling { ratio, bound },
            params,
            #[cfg(target_arch = "x86_64")]
            avx2: std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            avx2: false,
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

    /// Distinct line operators factored (y classes × z classes); each
    /// factorisation is 2·(unknowns per x-line) numbers.
    pub fn factorisations(&self) -> usize {
        self.nyc * self.nzc
    }

    /// Passes that the a priori bound guarantees: the residual of the
    /// p-pass iterate is N δ_{p−1} with ‖δ_{p−1}‖∞ ≤ q^{p−1}‖δ_0‖∞ ≤
    /// q^{p−1}‖r‖∞/e_min, so ‖r − A u‖∞/‖r‖∞ ≤ ‖N‖∞ q^{p−1}/e_min = q^p.
    /// `None` above the passes the fused path handles (two).
    pub fn passes_bound(&self) -> Option<usize> {
        let (q, tol) = (self.coupling.bound, self.params.tol);
        if q <= tol {
            Some(1)
        } else if q * q <= tol {
            Some(2)
        } else {
            None
        }
    }

    /// The factors (c′, 1/pivot) of x row r on the lines of y class `yc`.
    #[inline(always)]
    fn coefs(&self, r: usize, yc: usize) -> (Coef<'_>, Coef<'_>) {
        if self.nzc == 1 {
            let at = r * self.nyc + yc;
            (Coef::One(self.cp[at]), Coef::One(self.pinv[at]))
        } else {
            let mz = self.dims.2;
            let at = (r * self.nyc + yc) * mz;
            (
                Coef::Row(&self.cp_rows[at..at + mz]),
                Coef::Row(&self.pinv_rows[at..at + mz]),
            )
        }
    }

    /// Forward elimination of row r of slab buffer `f`: f_r = (s − sub_r
    /// f_{r−1})·(1/pivot), with s = `src` when given (read straight from the
    /// right-hand side, no copy), the row's present contents otherwise.
    #[inline(always)]
    fn forward(&self, f: &mut [f64], r: usize, src: Option<&[f64]>, p: Coef) {
        let mz = self.dims.2;
        let (done, rest) = f.split_at_mut(r * mz);
        let row = &mut rest[..mz];
        let prev = (r > 0).then(|| &done[(r - 1) * mz..r * mz]);
        let sub = if r > 0 { self.sub[r] } else { 0.0 };
        match (src, prev, p) {
            (Some(s), Some(pv), Coef::One(p)) => elim(row, &s[..mz], pv, sub, |_| p),
            (Some(s), Some(pv), Coef::Row(p)) => elim(row, &s[..mz], pv, sub, |k| p[k]),
            (Some(s), None, Coef::One(p)) => scale(row, &s[..mz], |_| p),
            (Some(s), None, Coef::Row(p)) => scale(row, &s[..mz], |k| p[k]),
            (None, Some(pv), Coef::One(p)) => elim_in(row, pv, sub, |_| p),
            (None, Some(pv), Coef::Row(p)) => elim_in(row, pv, sub, |k| p[k]),
            (None, None, Coef::One(p)) => row.iter_mut().for_each(|v| *v *= p),
            (None, None, Coef::Row(p)) => row.iter_mut().zip(p).for_each(|(v, p)| *v *= p),
        }
    }

    /// Back substitution of row r < mx − 1 of slab buffer `f`: f_r −= c′_r f_{r+1}.
    #[inline(always)]
    fn backward(&self, f: &mut [f64], r: usize, c: Coef) {
        let mz = self.dims.2;
        let (head, tail) = f.split_at_mut((r + 1) * mz);
        let row = &mut head[r * mz..];
        let next = &tail[..mz];
        match c {
            Coef::One(c) => {
                for (v, nv) in row.iter_mut().zip(next) {
                    *v -= c * nv;
                }
            }
            Coef::Row(c) => {
                for ((v, c), nv) in row.iter_mut().zip(c).zip(next) {
                    *v -= c * nv;
                }
            }
        }
    }

    /// Solves the lines of slab j, f = M_j⁻¹ s, where s is `src` (the first
    /// pass) or N applied to `src`, the rows of slabs j − 1, j, j + 1 (a
    /// later pass; `src[1]` is slab j). The back substitution hands each
    /// finished row to `delta` (a full array) and `u` at once, so the slab
    /// buffer is read once more in cache and never again. Dispatches to the
    /// AVX2 build of the same code when the CPU has it (4-wide; the same
    /// operations in the same order, no FMA contraction: bitwise the same).
    fn slab(
        &self,
        j: usize,
        src: [Option<Rows>; 3],
        residual: bool,
        f: &mut [f64],
        delta: Option<Out>,
        u: UMode,
    ) -> PassStats {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: AVX2 was detected on this CPU when the solver was built.
            return unsafe { self.slab_avx2(j, src, residual, f, delta, u) };
        }
        self.slab_body(j, src, residual, f, delta, u)
    }

    /// [`Line::slab_body`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn slab_avx2(
        &self,
        j: usize,
        src: [Option<Rows>; 3],
        residual: bool,
        f: &mut [f64],
        delta: Option<Out>,
        u: UMode,
    ) -> PassStats {
        self.slab_body(j, src, residual, f, delta, u)
    }

    /// See [`Line::slab`]. Every loop runs over slices cut to the z-line
    /// length first, so that it vectorises without bounds checks.
    #[inline(always)]
    fn slab_body(
        &self,
        j: usize,
        src: [Option<Rows>; 3],
        residual: bool,
        f: &mut [f64],
        delta: Option<Out>,
        u: UMode,
    ) -> PassStats {
        let (mx, my, mz) = self.dims;
        let plane = my * mz;
        let mut st = PassStats::default();
        let yc = self.ycls[j];
        let (wm, wp, dj) = (self.wym[j], self.wyp[j], self.dy[j]);
        let c = src[1].expect("slab j");
        for r in 0..mx {
            let (_, p) = self.coefs(r, yc);
            let row = &mut f[r * mz..(r + 1) * mz];
            let cr = c.row(r);
            if residual {
                // A missing neighbour has weight 0: any row of the right length will do.
                let ym = src[0].map_or(cr, |s| s.row(r));
                let yp = src[2].map_or(cr, |s| s.row(r));
                self.offline(cr, ym, yp, wm, wp, dj, row);
                st.res = st.res.max(max_abs(row).0);
                self.forward(f, r, None, p);
            } else {
                if r + PREFETCH_ROWS < mx {
                    prefetch(c.row(r + PREFETCH_ROWS));
                }
                st.rhs = st.rhs.max(max_abs(cr).0);
                self.forward(f, r, Some(cr), p);
            }
        }
        for r in (0..mx).rev() {
            if r + 1 < mx {
                let (cpr, _) = self.coefs(r, yc);
                self.backward(f, r, cpr);
            }
            let row = &f[r * mz..(r + 1) * mz];
            let (m, finite) = max_abs(row);
            st.bad |= !finite;
            st.delta = st.delta.max(m);
            let base = r * plane + j * mz;
            // SAFETY: base..base + mz is the (r, j, ·) z-line of an array of
            // mx·my·mz elements; only the task of this j writes it.
            unsafe {
                if let Some(Out(d)) = delta {
                    std::ptr::copy_nonoverlapping(row.as_ptr(), d.add(base), mz);
                }
                match u {
                    UMode::Skip => {}
                    UMode::Init(b, Out(p)) => store_row(p.add(base), Some(b.row(r)), row),
                    UMode::Add(Out(p)) => {
                        let out = std::slice::from_raw_parts_mut(p.add(base), mz);
                        for (o, v) in out.iter_mut().zip(&row[..mz]) {
                            *o += v;
                        }
                    }
                    UMode::Set(Out(p)) => store_row(p.add(base), None, row),
                }
            }
        }
        st
    }

    /// One pass of the multi-pass iteration over full arrays: s = src (first
    /// pass) or s = N·src, δ = M⁻¹ s line by line; δ written to `delta` if
    /// given, u updated per `u`.
    fn pass(&self, src: &[f64], residual: bool, delta: Option<Out>, u: UMode) -> PassStats {
        let (mx, my, mz) = self.dims;
        let at = |j: usize| Rows {
            s: src,
            off: j * mz,
            stride: my * mz,
            mz,
        };
        (0..my)
            .into_par_iter()
            .map_init(
                || vec![0.0; mx * mz],
                |f, j| {
                    let nb = [
                        (residual && j > 0).then(|| at(j - 1)),
                        Some(at(j)),
                        (residual && j + 1 < my).then(|| at(j + 1)),
                    ];
                    let u = match u {
                        UMode::Init(b, o) => UMode::Init(Rows { off: j * mz, ..b }, o),
                        other => other,
                    };
                    let st = self.slab(j, nb, residual, f, delta, u);
                    store_fence();
                    st
                },
            )
            .reduce(PassStats::default, PassStats::join)
    }

    /// The one- or two-pass solve in one sweep over memory. Two passes:
    /// u = δ_0 + M⁻¹N δ_0, and N δ_0 on slab j needs δ_0 on slabs j − 1, j,
    /// j + 1 only, so each task walks its range of y rows keeping δ_0 of
    /// three slabs in a ring (in cache) and computing the next one just
    /// ahead: r is read once (plus one slab either side of a task's range)
    /// and u written once; no increment array exists.
    fn fused(&self, r: &[f64], passes: usize, u: Out) -> PassStats {
        let (mx, my, mz) = self.dims;
        let sz = mx * mz;
        let full = |j: usize| Rows {
            s: r,
            off: j * mz,
            stride: my * mz,
            mz,
        };
        if passes == 1 {
            return (0..my)
                .into_par_iter()
                .map_init(
                    || vec![0.0; sz],
                    |f, j| {
                        let st = self.slab(
                            j,
                            [None, Some(full(j)), None],
                            false,
                            f,
                            None,
                            UMode::Set(u),
                        );
                        store_fence();
                        st
                    },
                )
                .reduce(PassStats::default, PassStats::join);
        }
        // A few ranges per thread (load balance on a shared machine) of at
        // least four rows (the halo slabs are recomputed by both neighbours).
        let len = my.div_ceil(2 * rayon::current_num_threads()).max(4);
        (0..my.div_ceil(len))
            .into_par_iter()
            .map(|c| {
                let (j0, j1) = (c * len, ((c + 1) * len).min(my));
                let mut buf = vec![0.0; 4 * sz];
                let (ring, f) = buf.split_at_mut(3 * sz);
                let mut st = PassStats::default();
                let mut first = |j: usize, ring: &mut [f64]| {
                    let d = &mut ring[(j % 3) * sz..(j % 3 + 1) * sz];
                    let s = self.slab(j, [None, Some(full(j)), None], false, d, None, UMode::Skip);
                    st.rhs = st.rhs.max(s.rhs);
                    st.bad |= s.bad;
                };
                for j in j0.saturating_sub(1)..(j0 + 1).min(my) {
                    first(j, ring);
                }
                let mut out = PassStats::default();
                for j in j0..j1 {
                    if j + 1 < my {
                        first(j + 1, ring);
                    }
                    let slab = |i: usize| Rows {
                        s: &ring[(i % 3) * sz..(i % 3 + 1) * sz],
                        off: 0,
                        stride: mz,
                        mz,
                    };
                    let nb = [
                        (j > 0).then(|| slab(j - 1)),
                        Some(slab(j)),
                        (j + 1 < my).then(|| slab(j + 1)),
                    ];
                    let s = self.slab(j, nb, true, f, None, UMode::Init(slab(j), u));
                    out = out.join(s);
                }
                store_fence();
                out.rhs = st.rhs;
                out.bad |= st.bad;
                out
            })
            .reduce(PassStats::default, PassStats::join)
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
        } else {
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
        if self.nzc > 1 {
            for ((o, d), v) in out.iter_mut().zip(&self.dz).zip(c) {
                *o -= d * v;
            }
        }
    }
}

impl Line {
    /// The multi-pass iteration (a priori more than two passes, or the fused
    /// path's bound missed by rounding): one sweep over memory per pass,
    /// stopping on the residual bound; the pass predicted to be the last
    /// writes u only.
    fn iterate(&self, r: &[f64]) -> Result<(Array3<f64>, SolveInfo)> {
        let LineParams { tol, max_iter } = self.params;
        let q = self.coupling.bound;
        let mut dprev = self.take();
        let st = self.pass(r, false, Some(Out(dprev.as_mut_ptr())), UMode::Skip);
        if st.bad || !st.rhs.is_finite() {
            return Err(nonfinite());
        }
        // max |r|, read by the first pass.
        let rn = st.rhs;
        if rn == 0.0 {
            self.give(dprev);
            return Ok((Array3::zeros(self.dims), SolveInfo::default()));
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
                    let st = self.pass(
                        src,
                        true,
                        dout,
                        UMode::Init(
                            Rows {
                                s: src,
                                off: 0,
                                stride: self.dims.1 * self.dims.2,
                                mz: self.dims.2,
                            },
                            out,
                        ),
                    );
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
}

/// row = (s − sub·prev)·p(k).
#[inline(always)]
fn elim(row: &mut [f64], s: &[f64], prev: &[f64], sub: f64, p: impl Fn(usize) -> f64) {
    let n = row.len();
    for (k, ((o, s), pv)) in row.iter_mut().zip(&s[..n]).zip(&prev[..n]).enumerate() {
        *o = (s - sub * pv) * p(k);
    }
}

/// row = (row − sub·prev)·p(k).
#[inline(always)]
fn elim_in(row: &mut [f64], prev: &[f64], sub: f64, p: impl Fn(usize) -> f64) {
    let n = row.len();
    for (k, (o, pv)) in row.iter_mut().zip(&prev[..n]).enumerate() {
        *o = (*o - sub * pv) * p(k);
    }
}

/// row = s·p(k).
#[inline(always)]
fn scale(row: &mut [f64], s: &[f64], p: impl Fn(usize) -> f64) {
    let n = row.len();
    for (k, (o, s)) in row.iter_mut().zip(&s[..n]).enumerate() {
        *o = s * p(k);
    }
}

/// out[k] = b[k] + v[k] (b absent: v[k]) for k < v.len(). u is written once
/// per solve and never read back by it, so on x86-64 the stores are
/// non-temporal (`movntpd`): they bypass the caches (which keep the slab
/// buffers) and spare the read-for-ownership of every line. The caller
/// issues the store fence before its writes are handed on.
///
/// # Safety
/// `out..out + v.len()` must be valid for writes and written by no one else.
#[inline(always)]
unsafe fn store_row(out: *mut f64, b: Option<&[f64]>, v: &[f64]) {
    let n = v.len();
    let b = b.map(|b| &b[..n]);
    let val = |k: usize| match b {
        Some(b) => b[k] + v[k],
        None => v[k],
    };
    let mut k = 0;
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_set_pd, _mm_stream_pd};
        if n > 0 && (out as usize) % 16 != 0 {
            // SAFETY: k = 0 < n.
            unsafe { *out = val(0) };
            k = 1;
        }
        while k + 2 <= n {
            // SAFETY: out + k is 16-byte aligned (out is 8-aligned, and
            // odd-aligned starts took one scalar store) and k + 1 < n.
            unsafe { _mm_stream_pd(out.add(k), _mm_set_pd(val(k + 1), val(k))) };
            k += 2;
        }
    }
    while k < n {
        // SAFETY: k < n.
        unsafe { *out.add(k) = val(k) };
        k += 1;
    }
}

/// How many z-rows ahead the first pass prefetches the right-hand side:
/// the rows of one slab lie a y-plane apart (88 KB on the graded box), too
/// short (1.4 KB) a stream for the hardware prefetcher to get ahead of.
const PREFETCH_ROWS: usize = 4;

/// Asks for the cache lines of `row` (x86-64; nothing elsewhere).
#[inline(always)]
fn prefetch(row: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    for line in row.chunks(8) {
        // SAFETY: a prefetch is a hint; the address is that of a live slice.
        unsafe {
            std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                line.as_ptr().cast::<i8>(),
            )
        };
    }
}

/// Orders the non-temporal stores of [`store_row`] before what follows.
#[inline(always)]
fn store_fence() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE2 is part of the x86-64 baseline.
    unsafe {
        std::arch::x86_64::_mm_sfence()
    };
}

/// (max |v|, all finite) over a slice, eight lanes at a time so that it
/// vectorises: the max skips NaN, so finiteness is the sum of v·0 (NaN as
/// soon as one value is NaN or ±inf).
#[inline(always)]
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
        if let Some(passes) = self.passes_bound() {
            // Uninitialised: every (r, j, k) is written by the task of its j.
            let mut un = Array3::<f64>::uninit(self.dims);
            let st = self.fused(r, passes, Out(un.as_mut_ptr().cast::<f64>()));
            // SAFETY: `fused` wrote u(r, j, k) for every r, j, k (each j is
            // in exactly one range, each range writes all r and k of its j).
            let u = unsafe { un.assume_init() };
            if st.bad || !st.rhs.is_finite() {
                return Err(nonfinite());
            }
            if st.rhs == 0.0 {
                return Ok(done(u, 0, 0.0));
            }
            // The residual of the last iterate is N δ_{p−1}: measured, not assumed.
            let bound = self.nnorm * st.delta / st.rhs;
            if bound <= self.params.tol {
                return Ok(done(u, passes, bound));
            }
            // Rounding beat the a priori bound: the multi-pass iteration decides.
        }
        self.iterate(r)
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
