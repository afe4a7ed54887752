//! Exact separable direct solver: fast diagonalization in y and z, Thomas in x.
//!
//! With L = Lx ⊗ I ⊗ I + I ⊗ Ly ⊗ I + I ⊗ I ⊗ Lz and Ly = Sy Λy Sy⁻¹,
//! Lz = Sz Λz Sz⁻¹, the system (αI − βL)u = r becomes, per in-plane mode (j, k),
//!
//! ```text
//! (α + β μ_jk) û − β Lx û = r̂,     μ_jk = −(λ_j + λ_k) ≥ 0
//! ```
//!
//! a diagonally dominant tridiagonal system across the (graded) thickness.
//! Cost per solve: two in-plane transforms (dense per plane, O(N·(ny + nz)))
//! and one vectorised Thomas sweep over all modes at once.

use ndarray::{s, Array2, Array3, ArrayView2, ArrayViewMut2, Axis as NdAxis, Zip};

use super::eigen1d::Direction;
use super::{AxisBc, Eigen1d, LinearSolver, SolveInfo};
use crate::error::{Error, Result};
use crate::mesh::Grid;
use rayon::prelude::*;

/// Modes per Thomas task: 255 rows × 128 modes × 8 B = 261 KB per block,
/// inside a core's L2.
const THOMAS_BLOCK: usize = 128;

/// The unknown part of a full node array for closures `bc` (a copy).
pub fn restrict(full: &Array3<f64>, bc: [AxisBc; 3]) -> Array3<f64> {
    let (nx, ny, nz) = full.dim();
    let (rx, ry, rz) = (bc[0].unknowns(nx), bc[1].unknowns(ny), bc[2].unknowns(nz));
    full.slice(s![rx, ry, rz]).to_owned()
}

/// Writes the unknown array `u` into its place in `full`.
pub fn prolong_into(u: &Array3<f64>, full: &mut Array3<f64>, bc: [AxisBc; 3]) {
    let (nx, ny, nz) = full.dim();
    let (rx, ry, rz) = (bc[0].unknowns(nx), bc[1].unknowns(ny), bc[2].unknowns(nz));
    full.slice_mut(s![rx, ry, rz]).assign(u);
}

/// Applies S⁻¹ (Forward) or S (Inverse) of `ey` along y and of `ez` along z
/// to one (ny, nz) plane in place.
pub fn transform_plane(
    p: &mut ndarray::ArrayViewMut2<f64>,
    ey: &Eigen1d,
    ez: &Eigen1d,
    dir: Direction,
) {
    // Along z: the lines are the rows of p, i.e. the columns of pᵀ.
    ez.apply_axis0(dir, p.view_mut().reversed_axes());
    ey.apply_axis0(dir, p.view_mut());
}

/// Applies the in-plane transforms to every x-plane (parallel over planes).
pub fn transform_yz(u: &Array3<f64>, ey: &Eigen1d, ez: &Eigen1d, dir: Direction) -> Array3<f64> {
    let mut out = u.as_standard_layout().into_owned();
    Zip::from(out.outer_iter_mut()).par_for_each(|mut p| transform_plane(&mut p, ey, ez, dir));
    out
}

/// û = Tx applied along x.
pub fn transform_x(u: &Array3<f64>, tx: &Array2<f64>) -> Array3<f64> {
    let (nx, ny, nz) = u.dim();
    let std = u.as_standard_layout();
    // A standard-layout (nx, ny, nz) array always reshapes to (nx, ny·nz).
    let flat: ArrayView2<f64> = std
        .view()
        .into_shape_with_order((nx, ny * nz))
        .expect("standard layout reshapes");
    let mut out = Array2::zeros((tx.nrows(), ny * nz));
    out.axis_chunks_iter_mut(NdAxis(1), 1024)
        .into_par_iter()
        .zip(flat.axis_chunks_iter(NdAxis(1), 1024).into_par_iter())
        .for_each(|(mut o, f)| o.assign(&tx.dot(&f)));
    out.into_shape_with_order((tx.nrows(), ny, nz))
        .expect("fresh array reshapes")
}

/// The factored separable solver of (αI − βL)u = r.
#[derive(Debug, Clone)]
pub struct Separable {
    bc: [AxisBc; 3],
    ey: Eigen1d,
    ez: Eigen1d,
    /// Thomas sub-diagonal per x row: −β·lo.
    sub: Vec<f64>,
    /// c′ (mx × modes) and 1/pivot (mx × modes).
    cp: Array2<f64>,
    pinv: Array2<f64>,
}

impl Separable {
    /// Factors (αI − βL) for `grid` with closures `bc` (x, y, z).
    ///
    /// ```
    /// use ipmc3d::mesh::Grid;
    /// use ipmc3d::linalg::{AxisBc, LinearSolver, Separable};
    /// use ipmc3d::params::Params;
    /// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
    /// let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
    /// let s = Separable::new(&g, [AxisBc::Dirichlet; 3], 1.0, 0.0).unwrap();
    /// let r = ndarray::Array3::from_elem((7, 7, 7), 2.0);
    /// let (u, _) = s.solve(&r).unwrap();
    /// assert!((u[[3, 3, 3]] - 2.0).abs() < 1e-12);
    /// ```
    pub fn new(grid: &Grid, bc: [AxisBc; 3], alpha: f64, beta: f64) -> Result<Separable> {
        if !(alpha.is_finite() && beta.is_finite() && alpha >= 0.0 && beta >= 0.0)
            || alpha + beta <= 0.0
        {
            return Err(Error::invalid(
                "separable.(alpha, beta)",
                format!("({alpha:e}, {beta:e})"),
                "finite, >= 0, not both 0",
            ));
        }
        if alpha == 0.0 && bc.iter().all(|b| *b == AxisBc::Neumann) {
            return Err(Error::invalid(
                "separable.bc",
                "neumann on every axis with alpha = 0",
                "at least one Dirichlet axis (pure-Neumann Poisson is singular)",
            ));
        }
        let ey = Eigen1d::new(&grid.y, bc[1]);
        let ez = Eigen1d::new(&grid.z, bc[2]);
        let xi: Vec<usize> = bc[0].unknowns(grid.x.nodes().len()).collect();
        let (lo, up) = (grid.x.lower(), grid.x.upper());
        let mx = xi.len();
        let (my, mz) = (ey.values.len(), ez.values.len());
        let modes = my * mz;
        let mu: Vec<f64> = (0..modes)
            .map(|m| -(ey.values[m / mz] + ez.values[m % mz]))
            .collect();
        let sub: Vec<f64> = xi.iter().map(|&i| -beta * lo[i]).collect();
        let sup: Vec<f64> = xi.iter().map(|&i| -beta * up[i]).collect();
        let d0: Vec<f64> = xi.iter().map(|&i| alpha + beta * (lo[i] + up[i])).collect();
        let mut cp = Array2::zeros((mx, modes));
        let mut pinv = Array2::zeros((mx, modes));
        for r in 0..mx {
            let (prev, mut cur) = cp.view_mut().split_at(NdAxis(0), r);
            let mut pr = pinv.row_mut(r);
            let prev_row = if r > 0 { Some(prev.row(r - 1)) } else { None };
            for m in 0..modes {
                let den = d0[r] + beta * mu[m] - prev_row.map_or(0.0, |p| sub[r] * p[m]);
                pr[m] = 1.0 / den;
                cur[[0, m]] = if r + 1 < mx { sup[r] / den } else { 0.0 };
            }
        }
        if pinv.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "separable factor".into(),
                quantity: "pivot".into(),
                value: f64::NAN,
            });
        }
        Ok(Separable {
            bc,
            ey,
            ez,
            sub,
            cp,
            pinv,
        })
    }

    /// Thomas on one block of modes (columns), in place: forward
    /// elimination d′_r = (r_r − sub_r d′_{r−1}) / pivot_r, then back
    /// substitution u_r = d′_r − c′_r u_{r+1}.
    fn sweep(&self, mut f: ArrayViewMut2<f64>, cp: ArrayView2<f64>, pinv: ArrayView2<f64>) {
        let mx = f.nrows();
        if mx == 0 {
            return;
        }
        // Row 0 without the branch in the inner loop (same arithmetic).
        Zip::from(f.row_mut(0))
            .and(pinv.row(0))
            .for_each(|c, &piv| *c *= piv);
        let mut prev = f.row(0).to_vec();
        for r in 1..mx {
            let sub = self.sub[r];
            Zip::from(f.row_mut(r))
                .and(&mut prev)
                .and(pinv.row(r))
                .for_each(|c, pv, &piv| {
                    *c = (*c - sub * *pv) * piv;
                    *pv = *c;
                });
        }
        for r in (0..mx.saturating_sub(1)).rev() {
            Zip::from(f.row_mut(r))
                .and(&mut prev)
                .and(cp.row(r))
                .for_each(|c, nv, &cpv| {
                    *c -= cpv * *nv;
                    *nv = *c;
                });
        }
    }

    /// Closures this solver was built for.
    pub fn bc(&self) -> [AxisBc; 3] {
        self.bc
    }
}

impl LinearSolver for Separable {
    fn solve(&self, rhs: &Array3<f64>) -> Result<(Array3<f64>, SolveInfo)> {
        let want = (self.cp.nrows(), self.ey.values.len(), self.ez.values.len());
        if rhs.dim() != want {
            return Err(Error::invalid(
                "separable.rhs shape",
                format!("{:?}", rhs.dim()),
                &format!("{want:?} (the unknowns of the factored operator)"),
            ));
        }
        let mut u = transform_yz(rhs, &self.ey, &self.ez, Direction::Forward);
        let (mx, my, mz) = u.dim();
        {
            let mut f = u
                .view_mut()
                .into_shape_with_order((mx, my * mz))
                .expect("layout");
            // One task per block of modes, each a full forward + back sweep
            // whose rows stay in cache (not one fork per x row).
            f.axis_chunks_iter_mut(NdAxis(1), THOMAS_BLOCK)
                .into_par_iter()
                .zip(self.cp.axis_chunks_iter(NdAxis(1), THOMAS_BLOCK))
                .zip(self.pinv.axis_chunks_iter(NdAxis(1), THOMAS_BLOCK))
                .for_each(|((fb, cb), pb)| self.sweep(fb, cb, pb));
        }
        Zip::from(u.outer_iter_mut())
            .par_for_each(|mut p| transform_plane(&mut p, &self.ey, &self.ez, Direction::Inverse));
        if let Some(v) = u.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "separable solve".into(),
                quantity: "solution".into(),
                value: *v,
            });
        }
        Ok((u, SolveInfo::default()))
    }

    fn name(&self) -> &'static str {
        "separable"
    }
}
