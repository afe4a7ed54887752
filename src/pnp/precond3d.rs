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

use ndarray::ArrayViewMut2;
use rayon::prelude::*;

use super::grid3d::{par_min_len, Faces, Mesh3, PAR_MIN_NODES};
use crate::linalg::{solve_block2, transform_plane, Direction, Eigen1d};

/// The in-plane transforms, shared by every preconditioner of a problem.
pub(crate) struct Modes {
    pub ey: Eigen1d,
    pub ez: Eigen1d,
    /// μ per mode (j·nz + k), nondimensional (Debye units).
    pub mu: Vec<f64>,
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
        Modes { ey, ez, mu }
    }
}

/// One factor-free preconditioner: the x-blocks and the lateral coefficients.
pub(crate) struct Precond<'a> {
    mesh: &'a Mesh3,
    modes: &'a Modes,
    a: Vec<[f64; 4]>,
    b: Vec<[f64; 4]>,
    c: Vec<[f64; 4]>,
    /// Lateral c-row coefficients (θk V^x_i, θk V^x_i c̄_i) and Poisson V^x_i (0 on electrodes).
    lat: Vec<[f64; 3]>,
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
        let lat = (0..nx)
            .map(|i| {
                let p = match mesh.delta {
                    _ if i > 0 && i < nx - 1 => vol[i],
                    Some(d) => d * vol[i],
                    None => 0.0,
                };
                [tk * vol[i], tk * vol[i] * stats[i].1, p]
            })
            .collect();
        Precond {
            mesh,
            modes,
            a,
            b,
            c: cc,
            lat,
        }
    }

    /// out = P⁻¹ r, r = \[r_c; r_ϕ\] (2N, node order (i, j, k)). In place in
    /// `out` and one gather buffer: the in-plane transforms plane by plane,
    /// the x-solves per mode, the inverse transforms.
    pub fn apply(&self, r: &[f64], out: &mut [f64]) {
        let (nx, ny, nz) = self.mesh.shape();
        let n = nx * ny * nz;
        let modes = ny * nz;
        let (ey, ez) = (&self.modes.ey, &self.modes.ez);
        out.copy_from_slice(r);
        let transform = |u: &mut [f64], dir: Direction| {
            u.par_chunks_mut(modes)
                .with_min_len(par_min_len(modes))
                .for_each(|plane| {
                    let mut v = ArrayViewMut2::from_shape((ny, nz), plane).expect("plane shape");
                    transform_plane(&mut v, ey, ez, dir);
                });
        };
        transform(out, Direction::Forward);
        let (rc, rp) = out.split_at(n);
        let mut cols = vec![[0.0f64; 2]; modes * nx];
        cols.par_chunks_mut(nx)
            .with_min_len(par_min_len(nx))
            .enumerate()
            .for_each(|(m, col)| {
                let mu = self.modes.mu[m];
                let b: Vec<[f64; 4]> = self
                    .b
                    .iter()
                    .zip(&self.lat)
                    .map(|(b, l)| [b[0] + mu * l[0], b[1] + mu * l[1], b[2], b[3] + mu * l[2]])
                    .collect();
                for (i, v) in col.iter_mut().enumerate() {
                    *v = [rc[i * modes + m], rp[i * modes + m]];
                }
                solve_block2(&self.a, &b, &self.c, col);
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
        transform(out, Direction::Inverse);
    }
}
