//! The separable preconditioner of the 3D Newton systems: the linearised
//! operator with (y, z)-independent coefficients, solved exactly by the
//! in-plane eigen-transforms of [`crate::linalg`] and one 2×2-block Thomas
//! sweep in x per in-plane mode — the structure of the linear physical
//! family's blocking-electrode stage (`fd/physical.rs`).
//!
//! ```text
//! P = X ⊗ I + D ⊗ (−L_y ⊕ −L_z),   L_y = S_y Λ_y S_y⁻¹ (Neumann, volume-weighted)
//! X:  the exact 1D Jacobian in x (operator.rs) with the face derivatives
//!     B(δ)/Δ, B(−δ)/Δ, g averaged over each x-plane (weights V^y V^z)
//! D_i = [[θk V^x_i, θk V^x_i c̄_i], [0, V^x_i]]  (i interior; [[θk V^x_i, θk V^x_i c̄_i], [0, 0]] on the electrodes)
//! ```
//!
//! D is the lateral part of the Jacobian linearised at a small lateral
//! potential difference (B(±δ) → 1, B′ → −1/2: dF ≈ −∇dc − c̄∇dϕ), c̄_i the
//! plane mean of c. In the mode (j, k) with μ = −(λ_j + λ_k) ≥ 0 the system is
//! X + μD: one block-tridiagonal solve. P is exact when the state does not
//! depend on (y, z) (uniform electrodes: GMRES converges in one iteration),
//! and at c = 1, ϕ = 0 it is the linear physical family's stage operator.
//!
//! **Cost, and why it is the same operator bit for bit.** One
//! preconditioner serves every application of one linearisation (GMRES
//! iterations, its final update, the simplified corrections of the damping
//! test), so [`Precond::new`] factors X + μD once per mode — the pivots
//! (B_i − A_i C′_{i−1})⁻¹ and C′_i of the block Thomas algorithm
//! ([`crate::linalg::solve_block2`]) — and [`Precond::apply`] runs only its
//! substitutions: the same operations on the same numbers in the same order
//! as the unfactored sweep, so P⁻¹r is unchanged to the last bit. Axes of at
//! most `SMALL_AXIS` nodes (the default scenes' 3 × 3-cell cross-sections)
//! are transformed by plain loops that replay [`Eigen1d`]'s GEMM path term
//! for term (fused multiply–adds accumulated from zero in index order, the
//! arithmetic of the FMA GEMM kernel, and the mirror-parity folds), without
//! the GEMM's packing and allocation per 4-node line.

use std::sync::Mutex;

use ndarray::ArrayViewMut2;
use rayon::prelude::*;

use super::grid3d::{par_min_len, Faces, Mesh3, PAR_MIN_NODES};
use crate::linalg::{transform_plane, Direction, Eigen1d};

// A 2×2 block [[m00, m01], [m10, m11]] (the layout of `solve_block2`), with
// its product, matrix–vector product and inverse from the same module.
use crate::linalg::tridiag::{inv, mul, mulv, Block};

/// Axes of at most this many nodes are transformed by [`SmallAxis`] (plain
/// loops) instead of [`Eigen1d`]'s GEMMs, whose call, packing and
/// allocation cost dwarf a 4-node product (the 3 × 3-cell cross-sections
/// of the default scenes spent most of their time there).
const SMALL_AXIS: usize = 32;

/// The dense in-plane transform of one short axis, replayed exactly: the
/// same products in the same order as [`Eigen1d`]'s GEMM path (one fused
/// multiply–add per term, accumulated from zero in index order — the
/// arithmetic of the FMA GEMM kernel), with the mirror-parity folds when
/// the axis uses them. Plain loops over a stack buffer, no allocation.
struct SmallAxis {
    m: usize,
    /// Even modes of the parity split (`None`: one dense product).
    even: Option<usize>,
    /// S⁻¹ (forward) and S (inverse), row-major m × m.
    forward: Vec<f64>,
    inverse: Vec<f64>,
}

impl SmallAxis {
    fn new(e: &Eigen1d) -> Option<SmallAxis> {
        let m = e.values.len();
        if e.is_fast() || m > SMALL_AXIS || m == 0 {
            return None;
        }
        let (f, i) = (e.matrix(Direction::Forward), e.matrix(Direction::Inverse));
        if f.dim() != (m, m) || i.dim() != (m, m) {
            return None;
        }
        // `iter` walks an array in logical (row-major) order whatever its layout.
        Some(SmallAxis {
            m,
            even: e.parity_even_modes(),
            forward: f.iter().copied().collect(),
            inverse: i.iter().copied().collect(),
        })
    }

    /// Σ_r row\[r\]·x\[r\], fused, from zero, r ascending.
    #[inline]
    fn dot(row: &[f64], x: &[f64]) -> f64 {
        row.iter()
            .zip(x)
            .fold(0.0, |acc, (a, b)| a.mul_add(*b, acc))
    }

    /// Transforms the line `x` (length m) in place.
    fn apply(&self, dir: Direction, x: &mut [f64]) {
        let m = self.m;
        let mut buf = [0.0f64; 2 * SMALL_AXIS];
        let (t, u) = buf.split_at_mut(SMALL_AXIS);
        let Some(ne) = self.even else {
            let a = match dir {
                Direction::Forward => &self.forward,
                Direction::Inverse => &self.inverse,
            };
            t[..m].copy_from_slice(x);
            for (q, v) in x.iter_mut().enumerate() {
                *v = Self::dot(&a[q * m..q * m + m], &t[..m]);
            }
            return;
        };
        let (h, hc) = (m / 2, m.div_ceil(2));
        match dir {
            Direction::Forward => {
                // us = x_r + x_{m−1−r} (centre once), ua = x_r − x_{m−1−r}.
                for r in 0..h {
                    t[r] = x[r] + x[m - 1 - r];
                    u[r] = x[r] - x[m - 1 - r];
                }
                if hc > h {
                    t[h] = x[h];
                }
                let f = &self.forward;
                for q in 0..ne {
                    x[q] = Self::dot(&f[q * m..q * m + hc], &t[..hc]);
                }
                for q in ne..m {
                    x[q] = Self::dot(&f[q * m..q * m + h], &u[..h]);
                }
            }
            Direction::Inverse => {
                let s = &self.inverse;
                for r in 0..hc {
                    t[r] = Self::dot(&s[r * m..r * m + ne], &x[..ne]);
                }
                for r in 0..h {
                    u[r] = Self::dot(&s[r * m + ne..r * m + m], &x[ne..m]);
                }
                for r in 0..h {
                    x[r] = t[r] + u[r];
                    x[m - 1 - r] = t[r] - u[r];
                }
                if hc > h {
                    x[h] = t[h];
                }
            }
        }
    }
}

/// The in-plane transforms, shared by every preconditioner of a problem.
pub(crate) struct Modes {
    pub ey: Eigen1d,
    pub ez: Eigen1d,
    /// μ per mode (j·nz + k), nondimensional (Debye units).
    pub mu: Vec<f64>,
    /// Both axes short: their loop replays (y, z).
    small: Option<(SmallAxis, SmallAxis)>,
}

impl Modes {
    pub fn new(grid: &crate::mesh::Grid, a: f64) -> Modes {
        use crate::mesh::AxisBc;
        let ey = Eigen1d::new(&grid.y, AxisBc::Neumann);
        let ez = Eigen1d::new(&grid.z, AxisBc::Neumann);
        let nz = ez.values.len();
        let mu = (0..ey.values.len() * nz)
            .map(|m| -(ey.values[m / nz] + ez.values[m % nz]) / (a * a))
            .collect();
        let small = SmallAxis::new(&ey).zip(SmallAxis::new(&ez));
        Modes { ey, ez, mu, small }
    }

    /// S⁻¹ (Forward) or S (Inverse) in y and z on one (ny, nz) plane, row-major:
    /// z first, then y, as [`transform_plane`].
    fn transform(&self, plane: &mut [f64], dir: Direction) {
        let (ny, nz) = (self.ey.values.len(), self.ez.values.len());
        match &self.small {
            Some((sy, sz)) => {
                for row in plane.chunks_exact_mut(nz) {
                    sz.apply(dir, row);
                }
                let mut col = [0.0f64; SMALL_AXIS];
                for k in 0..nz {
                    for j in 0..ny {
                        col[j] = plane[j * nz + k];
                    }
                    sy.apply(dir, &mut col[..ny]);
                    for j in 0..ny {
                        plane[j * nz + k] = col[j];
                    }
                }
            }
            None => {
                let mut v = ArrayViewMut2::from_shape((ny, nz), plane).expect("plane shape");
                transform_plane(&mut v, &self.ey, &self.ez, dir);
            }
        }
    }
}

/// One preconditioner: the x-blocks and, per in-plane mode, the block-LU
/// factors of X + μD (factored once here, applied by every [`Precond::apply`]).
pub(crate) struct Precond<'a> {
    mesh: &'a Mesh3,
    modes: &'a Modes,
    /// Sub-diagonal blocks A_i of X (the lateral part D is block-diagonal, so A is every mode's).
    a: Vec<Block>,
    /// Per mode m, at m·nx + i: the inverse pivot (B_i − A_i C′_{i−1})⁻¹ and
    /// C′_i = that pivot · C_i, the factors of [`crate::linalg::solve_block2`].
    pivot: Vec<Block>,
    cprime: Vec<Block>,
    /// The mode-major gather buffer of [`Precond::apply`], kept across calls.
    cols: Mutex<Vec<[f64; 2]>>,
}

/// The x-blocks of X (sub, diagonal, super) and the lateral coefficients
/// of D per x-plane: (θk V^x_i, θk V^x_i c̄_i) of the c rows, V^x_i of
/// Poisson (δV^x_i on Stern electrode rows, 0 on Dirichlet ones).
struct XBlocks {
    a: Vec<Block>,
    b: Vec<Block>,
    c: Vec<Block>,
    lat: Vec<[f64; 3]>,
}

impl XBlocks {
    fn new(mesh: &Mesh3, faces: Option<&Faces>, c: &[f64], mass: f64, tk: f64) -> XBlocks {
        let (nx, ny, nz) = mesh.shape();
        let plane = ny * nz;
        let area: f64 = mesh.y.vol.iter().sum::<f64>() * mesh.z.vol.iter().sum::<f64>();
        let mean = |i: usize, f: &dyn Fn(usize) -> f64| -> f64 {
            let mut s = 0.0;
            for j in 0..ny {
                let mut sj = 0.0;
                for k in 0..nz {
                    sj += mesh.z.vol[k] * f(i * plane + j * nz + k);
                }
                s += mesh.y.vol[j] * sj;
            }
            s / area
        };
        let stats: Vec<([f64; 3], f64)> = (0..nx)
            .into_par_iter()
            .with_min_len(par_min_len(plane))
            .map(|i| {
                let cbar = mean(i, &|p| c[p]);
                let cf = match faces {
                    Some(f) if i + 1 < nx => [
                        mean(i, &|p| f.x[p][0]),
                        mean(i, &|p| f.x[p][1]),
                        mean(i, &|p| f.x[p][2]),
                    ],
                    _ => {
                        let inv = if i + 1 < nx { 1.0 / mesh.x.dx[i] } else { 0.0 };
                        [inv, inv, -cbar * inv]
                    }
                };
                (cf, cbar)
            })
            .collect();
        let vol = &mesh.x.vol;
        let mut a = vec![[0.0; 4]; nx];
        let mut cc = vec![[0.0; 4]; nx];
        let mut b: Vec<[f64; 4]> = (0..nx).map(|i| [mass * vol[i], 0.0, 0.0, 0.0]).collect();
        for j in 0..nx - 1 {
            let [pl, pr, g] = stats[j].0;
            b[j][0] += tk * pl;
            b[j][1] += -tk * g;
            cc[j][0] += -tk * pr;
            cc[j][1] += tk * g;
            a[j + 1][0] -= tk * pl;
            a[j + 1][1] -= -tk * g;
            b[j + 1][0] -= -tk * pr;
            b[j + 1][1] -= tk * g;
        }
        let dx = &mesh.x.dx;
        for i in 0..nx {
            if i == 0 || i == nx - 1 {
                b[i][3] = 1.0;
                if let Some(d) = mesh.delta {
                    // Robin rows ϕ + δ(x-flux + lateral − V(c − 1)), exact in x.
                    let inv = 1.0 / dx[if i == 0 { 0 } else { nx - 2 }];
                    b[i][3] += d * inv;
                    b[i][2] = -d * vol[i];
                    if i == 0 {
                        cc[0][3] = -d * inv;
                    } else {
                        a[i][3] = -d * inv;
                    }
                }
            } else {
                b[i][2] = -vol[i];
                b[i][3] = 1.0 / dx[i] + 1.0 / dx[i - 1];
                a[i][3] = -1.0 / dx[i - 1];
                cc[i][3] = -1.0 / dx[i];
            }
        }
        let lat: Vec<[f64; 3]> = (0..nx)
            .map(|i| {
                let p = match mesh.delta {
                    _ if i > 0 && i < nx - 1 => vol[i],
                    Some(d) => d * vol[i],
                    None => 0.0,
                };
                [tk * vol[i], tk * vol[i] * stats[i].1, p]
            })
            .collect();
        XBlocks { a, b, c: cc, lat }
    }

    /// The diagonal block of X + μD in the x-plane i.
    #[inline]
    fn diag(&self, i: usize, mu: f64) -> Block {
        let (b, l) = (&self.b[i], &self.lat[i]);
        [b[0] + mu * l[0], b[1] + mu * l[1], b[2], b[3] + mu * l[2]]
    }
}

impl<'a> Precond<'a> {
    /// Built at the state c with face derivatives `faces` (x part used), for
    /// a stage with mass m and θk.
    pub fn new(
        mesh: &'a Mesh3,
        modes: &'a Modes,
        faces: Option<&Faces>,
        c: &[f64],
        mass: f64,
        tk: f64,
    ) -> Precond<'a> {
        let (nx, ny, nz) = mesh.shape();
        let plane = ny * nz;
        let x = XBlocks::new(mesh, faces, c, mass, tk);
        // Block LU of X + μD per mode: the factorisation half of
        // `solve_block2`, operation for operation.
        let mut pivot = vec![[0.0; 4]; plane * nx];
        let mut cprime = vec![[0.0; 4]; plane * nx];
        pivot
            .par_chunks_mut(nx)
            .zip(cprime.par_chunks_mut(nx))
            .with_min_len(par_min_len(nx))
            .enumerate()
            .for_each(|(m, (piv, cp))| {
                let mu = modes.mu[m];
                let mut bi = inv(&x.diag(0, mu));
                piv[0] = bi;
                cp[0] = mul(&bi, &x.c[0]);
                for i in 1..nx {
                    let ac = mul(&x.a[i], &cp[i - 1]);
                    let bt = x.diag(i, mu);
                    bi = inv(&[bt[0] - ac[0], bt[1] - ac[1], bt[2] - ac[2], bt[3] - ac[3]]);
                    piv[i] = bi;
                    if i + 1 < nx {
                        cp[i] = mul(&bi, &x.c[i]);
                    }
                }
            });
        Precond {
            mesh,
            modes,
            a: x.a,
            pivot,
            cprime,
            cols: Mutex::new(Vec::new()),
        }
    }

    /// out = P⁻¹ r, r = \[r_c; r_ϕ\] (2N, node order (i, j, k)). In place in
    /// `out` and the kept gather buffer: the in-plane transforms plane by
    /// plane, the factored x-solves per mode, the inverse transforms.
    pub fn apply(&self, r: &[f64], out: &mut [f64]) {
        let (nx, ny, nz) = self.mesh.shape();
        let n = nx * ny * nz;
        let modes = ny * nz;
        out.copy_from_slice(r);
        let transform = |u: &mut [f64], dir: Direction| {
            u.par_chunks_mut(modes)
                .with_min_len(par_min_len(modes))
                .for_each(|plane| self.modes.transform(plane, dir));
        };
        transform(out, Direction::Forward);
        let mut cols = self.cols.lock().unwrap_or_else(|e| e.into_inner());
        cols.resize(modes * nx, [0.0; 2]);
        let (rc, rp) = out.split_at(n);
        let (a, pivot, cprime) = (&self.a, &self.pivot, &self.cprime);
        cols.par_chunks_mut(nx)
            .with_min_len(par_min_len(nx))
            .enumerate()
            .for_each(|(m, col)| {
                let (piv, cp) = (&pivot[m * nx..(m + 1) * nx], &cprime[m * nx..(m + 1) * nx]);
                // The substitution half of `solve_block2`, operation for operation.
                col[0] = mulv(&piv[0], [rc[m], rp[m]]);
                for i in 1..nx {
                    let ar = mulv(&a[i], col[i - 1]);
                    let q = i * modes + m;
                    col[i] = mulv(&piv[i], [rc[q] - ar[0], rp[q] - ar[1]]);
                }
                for i in (0..nx - 1).rev() {
                    let cx = mulv(&cp[i], col[i + 1]);
                    col[i] = [col[i][0] - cx[0], col[i][1] - cx[1]];
                }
            });
        let (sc, sp) = out.split_at_mut(n);
        sc.par_iter_mut()
            .zip(sp.par_iter_mut())
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(q, (c, p))| {
                let (i, m) = (q / modes, q % modes);
                let v = cols[m * nx + i];
                *c = v[0];
                *p = v[1];
            });
        drop(cols);
        transform(out, Direction::Inverse);
    }
}

#[cfg(test)]
mod tests {
    use super::{Modes, Precond, XBlocks};
    use crate::linalg::{solve_block2, transform_plane, Direction};
    use crate::mesh::{Grid, Side, Spacing, Stretch};
    use crate::params::Params;
    use crate::pnp::grid3d::Mesh3;
    use crate::pnp::scales::Scales;
    use ndarray::ArrayViewMut2;

    /// A deterministic pseudo-random sequence in (−1, 1).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The factored preconditioner with the short-axis loops equals the
    /// unfactored one it replaced — Eigen1d's GEMM transforms and one
    /// `solve_block2` sweep per mode — on a lateral state that varies in
    /// (y, z), for a parity-split y axis (uniform) and a dense z axis
    /// (geometric, not mirror-symmetric), with and without a Stern layer.
    /// Bitwise on an FMA machine; the bound 1e-13 of max |P⁻¹r| allows a
    /// GEMM kernel without FMA, and a wrong index or factor is O(1).
    #[test]
    fn factored_short_axis_precond_matches_the_unfactored_sweep() {
        let p = Params::default();
        let a = Scales::new(&p).unwrap().a;
        let geo = Spacing::Geometric {
            toward: Side::Low,
            stretch: Stretch::Factor(1.3),
        };
        let tanh = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(2e-9),
        };
        let grid = Grid::new(&p, [12, 3, 5], [tanh, Spacing::Uniform, geo]).unwrap();
        let modes = Modes::new(&grid, a);
        let (sy, sz) = modes.small.as_ref().expect("short axes");
        assert!(sy.even.is_some() && sz.even.is_none(), "parity y, dense z");
        for delta in [None, Some(1.0)] {
            let mut mesh = Mesh3::new(&grid, a);
            mesh.delta = delta;
            let (nx, ny, nz) = mesh.shape();
            let (n, plane) = (mesh.nodes(), ny * nz);
            let c: Vec<f64> = noise(n, 1).iter().map(|v| 1.0 + 0.9 * v).collect();
            let phi: Vec<f64> = noise(n, 2).iter().map(|v| 3.0 * v).collect();
            let faces = mesh.faces(&c, &phi);
            let tk = 0.7;
            let pc = Precond::new(&mesh, &modes, Some(&faces), &c, 1.0, tk);
            let r = noise(2 * n, 3);
            let mut got = vec![0.0; 2 * n];
            pc.apply(&r, &mut got);
            // The reference, as before the factorisation.
            let x = XBlocks::new(&mesh, Some(&faces), &c, 1.0, tk);
            let mut want = r.clone();
            let gemm = |u: &mut [f64], dir: Direction| {
                for pl in u.chunks_exact_mut(plane) {
                    let mut v = ArrayViewMut2::from_shape((ny, nz), pl).unwrap();
                    transform_plane(&mut v, &modes.ey, &modes.ez, dir);
                }
            };
            gemm(&mut want, Direction::Forward);
            for m in 0..plane {
                let b: Vec<[f64; 4]> = (0..nx).map(|i| x.diag(i, modes.mu[m])).collect();
                let mut col: Vec<[f64; 2]> = (0..nx)
                    .map(|i| [want[i * plane + m], want[n + i * plane + m]])
                    .collect();
                solve_block2(&x.a, &b, &x.c, &mut col);
                for (i, v) in col.iter().enumerate() {
                    want[i * plane + m] = v[0];
                    want[n + i * plane + m] = v[1];
                }
            }
            gemm(&mut want, Direction::Inverse);
            let size = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let err = got
                .iter()
                .zip(&want)
                .fold(0.0f64, |s, (g, w)| s.max((g - w).abs()));
            assert!(
                size > 1.0 && err <= 1e-13 * size,
                "{delta:?}: {err:e} of {size:e}"
            );
        }
    }
}
