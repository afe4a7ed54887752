//! The conservative operator assembled as an `sprs` CSR matrix.
//!
//! Rows and columns are the unknown nodes (see [`crate::mesh::AxisBc`]) in
//! the order of the restricted array (x slowest, z fastest). The matrix is
//! volume-weighted, A = M(αI − βL) with M = diag(V_x V_y V_z), and built from
//! the face coefficients so that it is exactly symmetric.

use sprs::CsMat;

use crate::mesh::AxisBc;
use crate::mesh::Grid;

/// A = M(αI − βL) on the unknowns of `bc`.
///
/// ```
/// use ipmc3d::linalg::assemble;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::linalg::AxisBc;
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
/// let a = assemble::assemble(&g, [AxisBc::Dirichlet; 3], 0.0, 1.0);
/// assert_eq!(a.rows(), 27);
/// // Interior row: 6 faces of 1/Δ² times V = Δ³: 6·Δ = 6 · 0.25 (x spacing 0.25).
/// assert!((a.get(13, 13).unwrap() - 6.0 * 0.25).abs() < 1e-14);
/// ```
pub fn assemble(grid: &Grid, bc: [AxisBc; 3], alpha: f64, beta: f64) -> CsMat<f64> {
    let axes = grid.axes();
    let idx: Vec<Vec<usize>> = (0..3)
        .map(|a| bc[a].unknowns(axes[a].nodes().len()).collect())
        .collect();
    let (mx, my, mz) = (idx[0].len(), idx[1].len(), idx[2].len());
    let n = mx * my * mz;
    let mut indptr = Vec::with_capacity(n + 1);
    let mut indices = Vec::with_capacity(7 * n);
    let mut data = Vec::with_capacity(7 * n);
    indptr.push(0);
    let (vx, vy, vz) = (grid.x.volumes(), grid.y.volumes(), grid.z.volumes());
    let (fx, fy, fz) = (grid.x.faces(), grid.y.faces(), grid.z.faces());
    let (nx1, ny1, nz1) = (vx.len() - 1, vy.len() - 1, vz.len() - 1);
    let sy = mz;
    let sx = my * mz;
    for (r, &i) in idx[0].iter().enumerate() {
        for (q, &j) in idx[1].iter().enumerate() {
            for (p, &k) in idx[2].iter().enumerate() {
                let row = r * sx + q * sy + p;
                // Face weights: c·(area of the dual face).
                let wxm = if i > 0 {
                    fx[i - 1] * vy[j] * vz[k]
                } else {
                    0.0
                };
                let wxp = if i < nx1 { fx[i] * vy[j] * vz[k] } else { 0.0 };
                let wym = if j > 0 {
                    fy[j - 1] * vx[i] * vz[k]
                } else {
                    0.0
                };
                let wyp = if j < ny1 { fy[j] * vx[i] * vz[k] } else { 0.0 };
                let wzm = if k > 0 {
                    fz[k - 1] * vx[i] * vy[j]
                } else {
                    0.0
                };
                let wzp = if k < nz1 { fz[k] * vx[i] * vy[j] } else { 0.0 };
                let diag =
                    alpha * vx[i] * vy[j] * vz[k] + beta * (wxm + wxp + wym + wyp + wzm + wzp);
                let mut push = |col: usize, v: f64| {
                    indices.push(col);
                    data.push(v);
                };
                if r > 0 && wxm > 0.0 {
                    push(row - sx, -beta * wxm);
                }
                if q > 0 && wym > 0.0 {
                    push(row - sy, -beta * wym);
                }
                if p > 0 && wzm > 0.0 {
                    push(row - 1, -beta * wzm);
                }
                push(row, diag);
                if p + 1 < mz && wzp > 0.0 {
                    push(row + 1, -beta * wzp);
                }
                if q + 1 < my && wyp > 0.0 {
                    push(row + sy, -beta * wyp);
                }
                if r + 1 < mx && wxp > 0.0 {
                    push(row + sx, -beta * wxp);
                }
                indptr.push(indices.len());
            }
        }
    }
    CsMat::new((n, n), indptr, indices, data)
}

/// M restricted to the unknowns of `bc`, in row order.
pub fn volumes(grid: &Grid, bc: [AxisBc; 3]) -> Vec<f64> {
    let axes = grid.axes();
    let v: Vec<Vec<f64>> = (0..3)
        .map(|a| {
            bc[a]
                .unknowns(axes[a].nodes().len())
                .map(|i| axes[a].volumes()[i])
                .collect()
        })
        .collect();
    let mut out = Vec::with_capacity(v[0].len() * v[1].len() * v[2].len());
    for a in &v[0] {
        for b in &v[1] {
            for c in &v[2] {
                out.push(a * b * c);
            }
        }
    }
    out
}
