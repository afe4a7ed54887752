//! Matrix-free conservative Laplacian, rayon-parallel over x-planes.
//!
//! Applies the Neumann-closed operator L_N (zero flux through every face) at
//! every node; Dirichlet rows are the caller's to overwrite or ignore.

use ndarray::Array3;
use rayon::prelude::*;

use super::grid::Grid;

/// out = L_N u on every node of `grid`.
///
/// # Panics
/// If `u` or `out` does not have the grid's shape or is not in standard
/// (row-major) layout — a caller contract, not an input error.
///
/// ```
/// use ipmc3d::fd::{laplacian, Grid};
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
/// // u = y² has ∇²u = 2 at interior nodes (exact for the 3-point stencil).
/// let u = ndarray::Array3::from_shape_fn(g.shape(), |(_, j, _)| g.y.nodes()[j].powi(2));
/// let mut out = ndarray::Array3::zeros(g.shape());
/// laplacian::apply(&g, &u, &mut out);
/// assert!((out[[2, 2, 2]] - 2.0).abs() < 1e-12);
/// ```
pub fn apply(grid: &Grid, u: &Array3<f64>, out: &mut Array3<f64>) {
    let (nx, ny, nz) = grid.shape();
    assert_eq!(u.dim(), (nx, ny, nz), "laplacian::apply: u shape");
    assert_eq!(out.dim(), (nx, ny, nz), "laplacian::apply: out shape");
    let us = u.as_slice().expect("standard layout");
    let os = out.as_slice_mut().expect("standard layout");
    let plane = ny * nz;
    let (xlo, xup) = (grid.x.lower(), grid.x.upper());
    let (ylo, yup) = (grid.y.lower(), grid.y.upper());
    let (zlo, zup) = (grid.z.lower(), grid.z.upper());
    os.par_chunks_mut(plane).enumerate().for_each(|(i, op)| {
        let im = i.saturating_sub(1);
        let ip = (i + 1).min(nx - 1);
        let (cxm, cxp) = (xlo[i], xup[i]);
        for j in 0..ny {
            let jm = j.saturating_sub(1);
            let jp = (j + 1).min(ny - 1);
            let (cym, cyp) = (ylo[j], yup[j]);
            let row = |a: usize, b: usize| &us[a * plane + b * nz..a * plane + b * nz + nz];
            let c = row(i, j);
            let xm = row(im, j);
            let xp = row(ip, j);
            let ym = row(i, jm);
            let yp = row(i, jp);
            let o = &mut op[j * nz..j * nz + nz];
            let base = |k: usize| {
                let v = c[k];
                cxm * (xm[k] - v) + cxp * (xp[k] - v) + cym * (ym[k] - v) + cyp * (yp[k] - v)
            };
            o[0] = base(0) + zup[0] * (c[1] - c[0]);
            for k in 1..nz - 1 {
                let v = c[k];
                o[k] = base(k) + zlo[k] * (c[k - 1] - v) + zup[k] * (c[k + 1] - v);
            }
            o[nz - 1] = base(nz - 1) + zlo[nz - 1] * (c[nz - 2] - c[nz - 1]);
        }
    });
}

/// Volume-weighted sum Σ V_ijk u_ijk (the discrete ∫u dV).
///
/// ```
/// use ipmc3d::fd::{laplacian, Grid};
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 2.0, l: 3.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 5, 6]).unwrap();
/// let one = ndarray::Array3::from_elem(g.shape(), 1.0);
/// assert!((laplacian::integral(&g, &one) - 6.0).abs() < 1e-12); // 1 × 2 × 3
/// ```
pub fn integral(grid: &Grid, u: &Array3<f64>) -> f64 {
    let (vx, vy, vz) = (grid.x.volumes(), grid.y.volumes(), grid.z.volumes());
    u.outer_iter()
        .into_par_iter()
        .enumerate()
        .map(|(i, p)| {
            let mut s = 0.0;
            for (j, r) in p.outer_iter().enumerate() {
                let mut t = 0.0;
                for (k, v) in r.iter().enumerate() {
                    t += vz[k] * v;
                }
                s += vy[j] * t;
            }
            vx[i] * s
        })
        .sum()
}
