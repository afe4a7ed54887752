//! Matrix-free conservative Laplacian, rayon-parallel over x-planes.
//!
//! Applies the Neumann-closed operator L_N (zero flux through every face) at
//! every node; Dirichlet rows are the caller's to overwrite or ignore.

use ndarray::Array3;
use rayon::prelude::*;

use crate::mesh::Grid;

/// out = L_N u on every node of `grid`.
///
/// # Panics
/// If `u` or `out` does not have the grid's shape or is not in standard
/// (row-major) layout — a caller contract, not an input error.
///
/// ```
/// use ipmc3d::fd::laplacian;
/// use ipmc3d::mesh::Grid;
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
    #[cfg(target_arch = "x86_64")]
    let avx2 = std::arch::is_x86_feature_detected!("avx2");
    os.par_chunks_mut(plane).enumerate().for_each(|(i, op)| {
        let pl = |a: usize| &us[a * plane..(a + 1) * plane];
        let pw = Plane {
            c: pl(i),
            m: pl(i.saturating_sub(1)),
            p: pl((i + 1).min(nx - 1)),
            cx: [xlo[i], xup[i]],
            ylo,
            yup,
            zlo,
            zup,
        };
        #[cfg(target_arch = "x86_64")]
        if avx2 {
            // SAFETY: AVX2 was detected on this CPU just above.
            unsafe { pw.run_avx2(op) };
            return;
        }
        pw.run(op);
    });
}

/// One x-plane's inputs: planes i, i−1, i+1 of u and the face weights.
struct Plane<'a> {
    c: &'a [f64],
    m: &'a [f64],
    p: &'a [f64],
    cx: [f64; 2],
    ylo: &'a [f64],
    yup: &'a [f64],
    zlo: &'a [f64],
    zup: &'a [f64],
}

impl Plane<'_> {
    /// Output plane `op` = L_N u, one contiguous z-line at a time.
    #[inline(always)]
    fn run(&self, op: &mut [f64]) {
        let (ny, nz) = (self.ylo.len(), self.zlo.len());
        for (j, o) in op.chunks_exact_mut(nz).enumerate() {
            let jm = j.saturating_sub(1);
            let jp = (j + 1).min(ny - 1);
            let r = |b: usize| b * nz..(b + 1) * nz;
            let lines = Lines {
                c: &self.c[r(j)],
                xm: &self.m[r(j)],
                xp: &self.p[r(j)],
                ym: &self.c[r(jm)],
                yp: &self.c[r(jp)],
            };
            let [cxm, cxp] = self.cx;
            lines.apply([cxm, cxp, self.ylo[j], self.yup[j]], self.zlo, self.zup, o);
        }
    }

    /// [`Plane::run`] compiled for AVX2 (4-wide; the same operations in the
    /// same order, so bitwise the same result: no FMA contraction).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn run_avx2(&self, op: &mut [f64]) {
        self.run(op);
    }
}

/// The five z-lines one output z-line reads: centre, x∓1, y∓1.
struct Lines<'a> {
    c: &'a [f64],
    xm: &'a [f64],
    xp: &'a [f64],
    ym: &'a [f64],
    yp: &'a [f64],
}

impl Lines<'_> {
    /// o = L_N u on one z-line; `cw` = (x−, x+, y−, y+) face weights.
    /// Every slice is cut to one length first so the inner loop runs
    /// without bounds checks and vectorises.
    #[inline(always)]
    fn apply(&self, cw: [f64; 4], zlo: &[f64], zup: &[f64], o: &mut [f64]) {
        let n = o.len();
        let [cxm, cxp, cym, cyp] = cw;
        let (c, xm, xp, ym, yp) = (
            &self.c[..n],
            &self.xm[..n],
            &self.xp[..n],
            &self.ym[..n],
            &self.yp[..n],
        );
        let (zlo, zup) = (&zlo[..n], &zup[..n]);
        let base = |k: usize| {
            let v = c[k];
            cxm * (xm[k] - v) + cxp * (xp[k] - v) + cym * (ym[k] - v) + cyp * (yp[k] - v)
        };
        o[0] = base(0) + zup[0] * (c[1] - c[0]);
        let inner = n - 2;
        let (cl, cc, cr) = (&c[..inner], &c[1..n - 1], &c[2..]);
        let (xm, xp, ym, yp) = (&xm[1..n - 1], &xp[1..n - 1], &ym[1..n - 1], &yp[1..n - 1]);
        let (zl, zu) = (&zlo[1..n - 1], &zup[1..n - 1]);
        let oi = &mut o[1..n - 1];
        for k in 0..inner {
            let v = cc[k];
            oi[k] = cxm * (xm[k] - v)
                + cxp * (xp[k] - v)
                + cym * (ym[k] - v)
                + cyp * (yp[k] - v)
                + zl[k] * (cl[k] - v)
                + zu[k] * (cr[k] - v);
        }
        o[n - 1] = base(n - 1) + zlo[n - 1] * (c[n - 2] - c[n - 1]);
    }
}

/// Volume-weighted sum Σ V_ijk u_ijk (the discrete ∫u dV).
///
/// ```
/// use ipmc3d::fd::laplacian;
/// use ipmc3d::mesh::Grid;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Side, Spacing, Stretch};
    use crate::params::Params;

    /// The previous per-element form (0.0060-0.0062 s on 256×64×181).
    fn apply_reference(grid: &Grid, u: &Array3<f64>, out: &mut Array3<f64>) {
        let (nx, ny, nz) = grid.shape();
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

    #[test]
    fn laplacian_kernel_bitwise_equals_reference_graded() {
        let p = Params::default();
        let sp = [
            Spacing::Tanh {
                toward: Side::Both,
                stretch: Stretch::FirstCell(5e-9),
            },
            Spacing::Uniform,
            Spacing::Tanh {
                toward: Side::Low,
                stretch: Stretch::Factor(1.5),
            },
        ];
        let g = Grid::new(&p, [6, 5, 9], sp).unwrap();
        let u = Array3::from_shape_fn(g.shape(), |(i, j, k)| {
            ((i * 7 + j * 3 + k * 5) % 11) as f64 - 5.0 + 1e-3 * k as f64
        });
        let (mut a, mut b) = (Array3::zeros(g.shape()), Array3::zeros(g.shape()));
        apply(&g, &u, &mut a);
        apply_reference(&g, &u, &mut b);
        // Same operations in the same order: equal to the last bit.
        assert_eq!(a, b);
        assert!(a.iter().any(|v| v.abs() > 1.0));
    }
}
