//! Preconditioned conjugate gradients on the assembled, volume-weighted operator.
//!
//! The cells of the physical grid are ~10⁴ times longer in-plane than across
//! the thickness, so the x-couplings dominate: the *line* preconditioner
//! inverts, for every (y, z) column, the tridiagonal part of A along x
//! (exactly, by Thomas); [`Preconditioner::Jacobi`] is the diagonal only, kept
//! for comparison.

use ndarray::{Array3, ArrayView2, ArrayViewMut2, Axis, Zip};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sprs::CsMat;

use super::assemble;
use super::reduce::dot;
use super::{AxisBc, LinearSolver, SolveInfo};
use crate::error::{Error, Result};
use crate::mesh::Grid;

/// PCG preconditioners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Preconditioner {
    /// diag(A)⁻¹.
    Jacobi,
    /// Tridiagonal solves along every x line.
    Line,
}

impl Preconditioner {
    /// Every preconditioner.
    pub const ALL: [Preconditioner; 2] = [Preconditioner::Jacobi, Preconditioner::Line];

    /// Stable name.
    pub fn name(self) -> &'static str {
        match self {
            Preconditioner::Jacobi => "jacobi",
            Preconditioner::Line => "line",
        }
    }
}

/// The settings of [`Pcg`], validated once by [`PcgParams::validate`].
///
/// JSON (under a scene's `fd.solver`): `{"pcg": {"preconditioner": "line",
/// "tol": 1e-10, "max_iter": 1000}}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct PcgParams {
    /// Preconditioner.
    pub preconditioner: Preconditioner,
    /// Relative residual ‖r − Au‖/‖r‖ to reach, in (0, 1).
    pub tol: f64,
    /// Iteration cap, ≥ 1.
    pub max_iter: usize,
}

impl PcgParams {
    /// Checks `tol` ∈ (0, 1) and `max_iter` ≥ 1; the error names the key
    /// (`solver.pcg.tol`, `solver.pcg.max_iter`) and the allowed range.
    ///
    /// ```
    /// use ipmc3d::linalg::{PcgParams, Preconditioner};
    /// let p = PcgParams { preconditioner: Preconditioner::Line, tol: 0.0, max_iter: 10 };
    /// assert!(p.validate().unwrap_err().to_string().contains("solver.pcg.tol"));
    /// ```
    pub fn validate(&self) -> Result<()> {
        if !(self.tol.is_finite() && self.tol > 0.0 && self.tol < 1.0) {
            return Err(Error::invalid("solver.pcg.tol", self.tol, "(0, 1)"));
        }
        if self.max_iter == 0 {
            return Err(Error::invalid("solver.pcg.max_iter", self.max_iter, ">= 1"));
        }
        Ok(())
    }
}

/// PCG for (αI − βL)u = r, solved as M(αI − βL)u = M r.
///
/// Bitwise deterministic across rayon thread counts: the matrix-vector
/// product, the preconditioners and the vector updates are per-entry (or
/// per-line), and every reduction (dot products, norms) sums fixed chunks of
/// 4096 entries in parallel and then the chunk sums in chunk order.
#[derive(Debug, Clone)]
pub struct Pcg {
    a: CsMat<f64>,
    weight: Vec<f64>,
    shape: (usize, usize, usize),
    precond: Preconditioner,
    /// Line factors: c′ and 1/pivot per unknown (Jacobi: pinv = 1/diag).
    cp: Vec<f64>,
    pinv: Vec<f64>,
    sub: Vec<f64>,
    params: PcgParams,
}

fn matvec(a: &CsMat<f64>, x: &[f64], y: &mut [f64]) {
    let ip = a.indptr();
    let ip = ip.raw_storage();
    let (ix, d) = (a.indices(), a.data());
    y.par_iter_mut().enumerate().for_each(|(r, yr)| {
        let mut s = 0.0;
        for e in ip[r]..ip[r + 1] {
            s += d[e] * x[ix[e]];
        }
        *yr = s;
    });
}

impl Pcg {
    /// Assembles and prepares PCG after validating `params`.
    ///
    /// ```
    /// use ipmc3d::mesh::Grid;
    /// use ipmc3d::linalg::{AxisBc, LinearSolver, Pcg, PcgParams, Preconditioner};
    /// use ipmc3d::params::Params;
    /// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
    /// let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
    /// let params = PcgParams { preconditioner: Preconditioner::Line, tol: 1e-12, max_iter: 10 };
    /// let s = Pcg::new(&g, [AxisBc::Dirichlet; 3], 3.0, 0.0, params).unwrap();
    /// let (u, info) = s.solve(&ndarray::Array3::from_elem((7, 7, 7), 6.0)).unwrap();
    /// assert!((u[[1, 2, 3]] - 2.0).abs() < 1e-12 && info.iterations == 1);
    /// ```
    pub fn new(
        grid: &Grid,
        bc: [AxisBc; 3],
        alpha: f64,
        beta: f64,
        params: PcgParams,
    ) -> Result<Pcg> {
        params.validate()?;
        let precond = params.preconditioner;
        let a = assemble::assemble(grid, bc, alpha, beta);
        let weight = assemble::volumes(grid, bc);
        let axes = grid.axes();
        let m: Vec<usize> = (0..3)
            .map(|i| bc[i].unknowns(axes[i].nodes().len()).len())
            .collect();
        let shape = (m[0], m[1], m[2]);
        let stride = m[1] * m[2];
        let n = weight.len();
        let (mut diag, mut sub, mut sup) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (r, row) in a.outer_iterator().enumerate() {
            for (c, &v) in row.iter() {
                if c == r {
                    diag[r] = v;
                } else if c + stride == r {
                    sub[r] = v;
                } else if r + stride == c {
                    sup[r] = v;
                }
            }
        }
        let (cp, pinv) = match precond {
            Preconditioner::Jacobi => (vec![0.0; n], diag.iter().map(|d| 1.0 / d).collect()),
            Preconditioner::Line => {
                let (mut cp, mut pinv) = (vec![0.0; n], vec![0.0; n]);
                for r in 0..n {
                    let den = diag[r]
                        - if r >= stride {
                            sub[r] * cp[r - stride]
                        } else {
                            0.0
                        };
                    pinv[r] = 1.0 / den;
                    cp[r] = sup[r] / den;
                }
                (cp, pinv)
            }
        };
        Ok(Pcg {
            a,
            weight,
            shape,
            precond,
            cp,
            pinv,
            sub,
            params,
        })
    }

    fn apply_precond(&self, r: &[f64], z: &mut [f64]) {
        match self.precond {
            Preconditioner::Jacobi => z
                .par_iter_mut()
                .zip(r.par_iter().zip(&self.pinv))
                .for_each(|(z, (r, p))| *z = r * p),
            Preconditioner::Line => {
                let shape = (self.shape.0, self.shape.1 * self.shape.2);
                z.copy_from_slice(r);
                let (sub, pinv, cp) = (
                    view(shape, &self.sub),
                    view(shape, &self.pinv),
                    view(shape, &self.cp),
                );
                let mut zv = ArrayViewMut2::from_shape(shape, z).expect("sized in new");
                // One task per block of lines (columns), each a whole
                // forward + back sweep along x: no fork per x row.
                zv.axis_chunks_iter_mut(Axis(1), LINE_BLOCK)
                    .into_par_iter()
                    .zip(sub.axis_chunks_iter(Axis(1), LINE_BLOCK))
                    .zip(pinv.axis_chunks_iter(Axis(1), LINE_BLOCK))
                    .zip(cp.axis_chunks_iter(Axis(1), LINE_BLOCK))
                    .for_each(|(((zb, sb), pb), cb)| line_sweep(zb, sb, pb, cb));
            }
        }
    }
}

fn view(shape: (usize, usize), v: &[f64]) -> ArrayView2<'_, f64> {
    ArrayView2::from_shape(shape, v).expect("sized in new")
}

/// Lines per preconditioner task (rows × 128 × 8 B stays in L2).
const LINE_BLOCK: usize = 128;

/// The Thomas solve of the line preconditioner on one block of lines, in place.
fn line_sweep(
    mut z: ArrayViewMut2<f64>,
    sub: ArrayView2<f64>,
    pinv: ArrayView2<f64>,
    cp: ArrayView2<f64>,
) {
    let rows = z.nrows();
    let mut prev = vec![0.0; z.ncols()];
    for x in 0..rows {
        Zip::from(z.row_mut(x))
            .and(&mut prev)
            .and(sub.row(x))
            .and(pinv.row(x))
            .for_each(|c, pv, &sb, &piv| {
                let s = if x > 0 { sb * *pv } else { 0.0 };
                *c = (*c - s) * piv;
                *pv = *c;
            });
    }
    for x in (0..rows.saturating_sub(1)).rev() {
        Zip::from(z.row_mut(x))
            .and(&mut prev)
            .and(cp.row(x))
            .for_each(|c, nv, &cpv| {
                *c -= cpv * *nv;
                *nv = *c;
            });
    }
}

impl LinearSolver for Pcg {
    fn solve(&self, rhs: &Array3<f64>) -> Result<(Array3<f64>, SolveInfo)> {
        if rhs.dim() != self.shape {
            return Err(Error::invalid(
                "pcg.rhs shape",
                format!("{:?}", rhs.dim()),
                &format!("{:?} (the unknowns of the assembled operator)", self.shape),
            ));
        }
        let n = self.weight.len();
        let b: Vec<f64> = rhs.iter().zip(&self.weight).map(|(r, w)| r * w).collect();
        let bnorm = dot(&b, &b).sqrt();
        let mut x = vec![0.0; n];
        if bnorm == 0.0 {
            let u = Array3::from_shape_vec(self.shape, x).expect("shape");
            return Ok((u, SolveInfo::default()));
        }
        let mut r = b;
        let mut z = vec![0.0; n];
        self.apply_precond(&r, &mut z);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut ap = vec![0.0; n];
        let mut res = 1.0;
        for it in 1..=self.params.max_iter {
            matvec(&self.a, &p, &mut ap);
            let alpha = rz / dot(&p, &ap);
            x.par_iter_mut().zip(&p).for_each(|(x, p)| *x += alpha * p);
            r.par_iter_mut().zip(&ap).for_each(|(r, a)| *r -= alpha * a);
            res = dot(&r, &r).sqrt() / bnorm;
            if !res.is_finite() {
                return Err(Error::NonFinite {
                    stage: "pcg".into(),
                    quantity: "residual".into(),
                    value: res,
                });
            }
            if res <= self.params.tol {
                let u = Array3::from_shape_vec(self.shape, x).expect("shape");
                return Ok((
                    u,
                    SolveInfo {
                        iterations: it,
                        residual: res,
                    },
                ));
            }
            self.apply_precond(&r, &mut z);
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            p.par_iter_mut()
                .zip(&z)
                .for_each(|(p, z)| *p = z + beta * *p);
        }
        Err(Error::NoConvergence {
            solver: format!("pcg ({})", self.precond.name()),
            iterations: self.params.max_iter,
            residual: res,
            tolerance: self.params.tol,
        })
    }

    fn name(&self) -> &'static str {
        match self.precond {
            Preconditioner::Jacobi => "pcg_jacobi",
            Preconditioner::Line => "pcg_line",
        }
    }
}
