//! The 3D nondimensional mesh and the discrete operator of one implicit
//! stage: Scharfetter–Gummel fluxes through every face of the vertex-centred
//! dual cells, the Poisson rows, the residual, the exact face derivatives and
//! the Jacobian–vector product.
//!
//! ```text
//! face (p → q) along axis d, δ = ϕ_q − ϕ_p, area A, width Δ:
//!   F = −A[B(−δ) c_q − B(δ) c_p]/Δ                           [ScharfetterGummel1969]
//!   dF = A[B(δ) dc_p − B(−δ) dc_q + (B′(−δ)c_q + B′(δ)c_p)(dϕ_q − dϕ_p)]/Δ
//! Rᶜ_p = [m V_p (c_p − r_p) + θk Σ_faces F_out]/(V^y_j V^z_k)
//! Rᵠ_p = [Σ_nb A(ϕ_p − ϕ_nb)/Δ − V_p(c_p − 1)]/(V^y_j V^z_k)   (i ≠ 0, n_x)
//! Rᵠ_p = ϕ_p ∓ v/2·A(z_k)                                     (electrode planes)
//! ```
//!
//! With a Bikerman steric limit ν ([`super::double_layer`]) δ is the jump of
//! the effective potential ψ = ϕ − ln(1 − νc), and the exact derivative
//! g(dψ_q − dψ_p), dψ = dϕ + s dc, s = ν/(1 − νc), is folded into the dc
//! coefficients: B(δ)/Δ − g s_p and B(−δ)/Δ − g s_q (the layout of
//! [`FaceCoef`] and the Jacobian–vector product are unchanged).
//!
//! With a Stern layer δ the electrode rows are Robin rows,
//! Rᵠ_p = ϕ_p ∓ v/2·A(z_k) + δ q̃_p, with q̃_p = (−∇²ϕ row)_p − V_p(c_p − 1)
//! the half-cell Poisson balance of the electrode node (its lateral terms
//! included): the 1D rows of `operator.rs` for a state constant in (y, z).
//!
//! Every row is divided by the in-plane dual area V^y_j V^z_k, so that for a
//! state constant in (y, z) the rows are exactly the rows of the 1D operator
//! (`operator.rs`): the 3D problem with uniform electrodes is the 1D one.
//! Faces on the boundary of the box carry no flux (blocking electrodes,
//! insulating y and z faces); the y and z faces of the electrode planes do
//! carry ion flux (the c-rows there are balance equations like any other).
//!
//! Parallel and deterministic: each node's row is the sum over its own six
//! faces in a fixed order, computed independently (rayon over x-planes), so
//! the result does not depend on the number of threads.

use rayon::prelude::*;

/// Nodes below which a per-node loop runs on one thread: rayon's split and
/// join cost more than the work of a few thousand nodes (on the 48×3×3
/// grids of the default scenes two threads spent a third of the time in
/// `sched_yield`). Only the task size changes, never the arithmetic: every
/// parallel loop here writes its own entries, so the results are the same.
pub(crate) const PAR_MIN_NODES: usize = 8192;

/// Runs `f` on a worker of the rayon pool (inline when called from one). A
/// parallel loop entered from outside the pool hands its work to a worker
/// and blocks on a latch — a futex round trip per loop, even for a loop of
/// one task — while on a worker a loop of one task runs inline. The 3D
/// drivers enter the pool once per run: their tiny grids (the default
/// scenes' 48×3×3) run hundreds of thousands of short loops. Only where the
/// work runs changes, never the arithmetic.
pub(crate) fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

/// The minimum number of `chunk`-sized items per rayon task.
pub(crate) fn par_min_len(chunk: usize) -> usize {
    (PAR_MIN_NODES / chunk.max(1)).max(1)
}

use crate::mesh::{Axis, Grid};

/// (B(δ), B(−δ)) from one `exp_m1` at |δ|: B(|δ|) = |δ|/(e^{|δ|} − 1) and
/// B(−|δ|) = B(|δ|) + |δ| (a sum of positive terms, no cancellation); the
/// values of [`super::bernoulli`] to rounding.
#[inline]
fn bernoulli_pair(d: f64) -> (f64, f64) {
    let x = d.abs();
    let (small, large) = if x < 1e-12 {
        (1.0 - 0.5 * x, 1.0 + 0.5 * x)
    } else {
        let b = x / x.exp_m1();
        (b, b + x)
    };
    if d >= 0.0 {
        (small, large)
    } else {
        (large, small)
    }
}

/// (B(δ), B(−δ), B′(δ), B′(−δ)) from one `exp_m1`: B′(x) = B(x)(1 − B(x) − x)/x
/// at x = |δ| (the series of [`super::bernoulli_derivative`] for |δ| < 0.1,
/// at both signs) and B′(−x) = −1 − B′(x).
#[inline]
fn bernoulli_quad(d: f64) -> (f64, f64, f64, f64) {
    let x = d.abs();
    if x < 0.1 {
        let (b, bm) = bernoulli_pair(d);
        let series = |x: f64| {
            let x2 = x * x;
            -0.5 + x * (1.0 / 6.0 + x2 * (-1.0 / 180.0 + x2 * (1.0 / 5040.0 - x2 / 151_200.0)))
        };
        return (b, bm, series(d), series(-d));
    }
    let b = x / x.exp_m1();
    let bp = b * (1.0 - b - x) / x;
    let (bl, bpl) = (b + x, -1.0 - bp);
    if d >= 0.0 {
        (b, bl, bp, bpl)
    } else {
        (bl, b, bpl, bp)
    }
}

/// One nondimensional axis: nodes, cell widths Δ and dual lengths V.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis1 {
    pub dx: Vec<f64>,
    pub vol: Vec<f64>,
}

impl Axis1 {
    fn new(axis: &Axis, a: f64) -> Axis1 {
        let xi: Vec<f64> = axis.nodes().iter().map(|x| x * a).collect();
        let n = xi.len() - 1;
        let dx: Vec<f64> = xi.windows(2).map(|w| w[1] - w[0]).collect();
        let vol = (0..=n)
            .map(|i| 0.5 * (if i > 0 { dx[i - 1] } else { 0.0 } + if i < n { dx[i] } else { 0.0 }))
            .collect();
        Axis1 { dx, vol }
    }

    pub fn len(&self) -> usize {
        self.vol.len()
    }
}

/// The 3D mesh in Debye units (every axis scaled by a).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mesh3 {
    pub x: Axis1,
    pub y: Axis1,
    pub z: Axis1,
    /// Steric ν (0: the dilute SG flux, its historical expressions).
    pub nu: f64,
    /// Stern δ of the electrode rows (`None`: Dirichlet rows).
    pub delta: Option<f64>,
}

/// Exact face derivatives per unit area of one face: \[B(δ)/Δ, B(−δ)/Δ, g\],
/// g = (B′(−δ)c_q + B′(δ)c_p)/Δ; index of the lower node p.
pub(crate) type FaceCoef = [f64; 3];

/// Face coefficients of the three directions, indexed by the lower node.
pub(crate) struct Faces {
    pub x: Vec<FaceCoef>,
    pub y: Vec<FaceCoef>,
    pub z: Vec<FaceCoef>,
}

impl Mesh3 {
    pub fn new(grid: &Grid, a: f64) -> Mesh3 {
        Mesh3 {
            x: Axis1::new(&grid.x, a),
            y: Axis1::new(&grid.y, a),
            z: Axis1::new(&grid.z, a),
            nu: 0.0,
            delta: None,
        }
    }

    /// SG argument δ of the face p → q: ϕ_q − ϕ_p, or ψ_q − ψ_p with a steric limit.
    fn face_drop(&self, c: &[f64], phi: &[f64], p: usize, q: usize) -> f64 {
        if self.nu == 0.0 {
            phi[q] - phi[p]
        } else {
            phi[q] - phi[p] - (-self.nu * c[q]).ln_1p() + (-self.nu * c[p]).ln_1p()
        }
    }

    pub fn shape(&self) -> (usize, usize, usize) {
        (self.x.len(), self.y.len(), self.z.len())
    }

    pub fn nodes(&self) -> usize {
        self.x.len() * self.y.len() * self.z.len()
    }

    /// Σ V_p u_p (the trapezoid integral, Debye units).
    pub fn integral(&self, u: &[f64]) -> f64 {
        let (_, ny, nz) = self.shape();
        let plane = ny * nz;
        let parts: Vec<f64> = u
            .par_chunks(plane)
            .with_min_len(par_min_len(plane))
            .enumerate()
            .map(|(i, p)| {
                let mut s = 0.0;
                for j in 0..ny {
                    let mut sj = 0.0;
                    for k in 0..nz {
                        sj += self.z.vol[k] * p[j * nz + k];
                    }
                    s += self.y.vol[j] * sj;
                }
                self.x.vol[i] * s
            })
            .collect();
        parts.iter().sum()
    }

    /// The face coefficients at the state (c, ϕ).
    pub fn faces(&self, c: &[f64], phi: &[f64]) -> Faces {
        let (nx, ny, nz) = self.shape();
        let nu = self.nu;
        let coef = |p: usize, q: usize, dx: f64| -> FaceCoef {
            let d = self.face_drop(c, phi, p, q);
            let inv = 1.0 / dx;
            let (b, bm, bp, bpm) = bernoulli_quad(d);
            let g = (bpm * c[q] + bp * c[p]) * inv;
            if nu == 0.0 {
                [b * inv, bm * inv, g]
            } else {
                let (sp, sq) = (nu / (1.0 - nu * c[p]), nu / (1.0 - nu * c[q]));
                [b * inv - g * sp, bm * inv - g * sq, g]
            }
        };
        let n = nx * ny * nz;
        let mut fx = vec![[0.0; 3]; n];
        let mut fy = vec![[0.0; 3]; n];
        let mut fz = vec![[0.0; 3]; n];
        fx.par_iter_mut()
            .zip(fy.par_iter_mut().zip(fz.par_iter_mut()))
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, (fx, (fy, fz)))| {
                let (i, j, k) = (p / (ny * nz), (p / nz) % ny, p % nz);
                if i + 1 < nx {
                    *fx = coef(p, p + ny * nz, self.x.dx[i]);
                }
                if j + 1 < ny {
                    *fy = coef(p, p + nz, self.y.dx[j]);
                }
                if k + 1 < nz {
                    *fz = coef(p, p + 1, self.z.dx[k]);
                }
            });
        Faces {
            x: fx,
            y: fy,
            z: fz,
        }
    }

    /// Σ_faces F_out per in-plane area at every node (the divergence term D,
    /// dc/dτ = −D/V^x_i), from the SG fluxes at (c, ϕ).
    pub fn divergence(&self, c: &[f64], phi: &[f64], out: &mut [f64]) {
        let (nx, ny, nz) = self.shape();
        let flux = |p: usize, q: usize, dx: f64| {
            let (b, bm) = bernoulli_pair(self.face_drop(c, phi, p, q));
            -(bm * c[q] - b * c[p]) / dx
        };
        out.par_iter_mut()
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, o)| {
                let (i, j, k) = (p / (ny * nz), (p / nz) % ny, p % nz);
                let (sx, sy, sz) = (ny * nz, nz, 1);
                let mut s = 0.0;
                if i + 1 < nx {
                    s += flux(p, p + sx, self.x.dx[i]);
                }
                if i > 0 {
                    s -= flux(p - sx, p, self.x.dx[i - 1]);
                }
                let mut t = 0.0;
                if j + 1 < ny {
                    t += flux(p, p + sy, self.y.dx[j]);
                }
                if j > 0 {
                    t -= flux(p - sy, p, self.y.dx[j - 1]);
                }
                s += t * self.x.vol[i] / self.y.vol[j];
                let mut u = 0.0;
                if k + 1 < nz {
                    u += flux(p, p + sz, self.z.dx[k]);
                }
                if k > 0 {
                    u -= flux(p - sz, p, self.z.dx[k - 1]);
                }
                s += u * self.x.vol[i] / self.z.vol[k];
                *o = s;
            });
    }

    /// Σ_nb A(ϕ_p − ϕ_nb)/Δ per in-plane area (−∇²ϕ volume-integrated) at every node.
    pub fn neg_laplacian(&self, phi: &[f64], out: &mut [f64]) {
        let (nx, ny, nz) = self.shape();
        out.par_iter_mut()
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, o)| {
                let (i, j, k) = (p / (ny * nz), (p / nz) % ny, p % nz);
                let (sx, sy) = (ny * nz, nz);
                let mut s = 0.0;
                if i + 1 < nx {
                    s += (phi[p] - phi[p + sx]) / self.x.dx[i];
                }
                if i > 0 {
                    s += (phi[p] - phi[p - sx]) / self.x.dx[i - 1];
                }
                let mut t = 0.0;
                if j + 1 < ny {
                    t += (phi[p] - phi[p + sy]) / self.y.dx[j];
                }
                if j > 0 {
                    t += (phi[p] - phi[p - sy]) / self.y.dx[j - 1];
                }
                s += t * self.x.vol[i] / self.y.vol[j];
                let mut u = 0.0;
                if k + 1 < nz {
                    u += (phi[p] - phi[p + 1]) / self.z.dx[k];
                }
                if k > 0 {
                    u += (phi[p] - phi[p - 1]) / self.z.dx[k - 1];
                }
                s += u * self.x.vol[i] / self.z.vol[k];
                *o = s;
            });
    }

    /// The linearised divergence dD = Σ_faces dF_out per in-plane area for
    /// the perturbation (dc, dϕ), from the exact face coefficients.
    pub fn divergence_jvp(&self, f: &Faces, dc: &[f64], dphi: &[f64], out: &mut [f64]) {
        let (nx, ny, nz) = self.shape();
        let df = |cf: &FaceCoef, p: usize, q: usize| {
            cf[0] * dc[p] - cf[1] * dc[q] + cf[2] * (dphi[q] - dphi[p])
        };
        out.par_iter_mut()
            .with_min_len(PAR_MIN_NODES)
            .enumerate()
            .for_each(|(p, o)| {
                let (i, j, k) = (p / (ny * nz), (p / nz) % ny, p % nz);
                let (sx, sy) = (ny * nz, nz);
                let mut s = 0.0;
                if i + 1 < nx {
                    s += df(&f.x[p], p, p + sx);
                }
                if i > 0 {
                    s -= df(&f.x[p - sx], p - sx, p);
                }
                let mut t = 0.0;
                if j + 1 < ny {
                    t += df(&f.y[p], p, p + sy);
                }
                if j > 0 {
                    t -= df(&f.y[p - sy], p - sy, p);
                }
                s += t * self.x.vol[i] / self.y.vol[j];
                let mut u = 0.0;
                if k + 1 < nz {
                    u += df(&f.z[p], p, p + 1);
                }
                if k > 0 {
                    u -= df(&f.z[p - 1], p - 1, p);
                }
                s += u * self.x.vol[i] / self.z.vol[k];
                *o = s;
            });
    }

    /// Electrode charge on x = +h, Σ_jk V^y_j V^z_k q̃_jk with the half-cell
    /// Poisson balance q̃ = (ϕₙ − ϕₙ₋₁)/Δₙ₋₁ − Vₙ(cₙ − 1) (Debye units; the
    /// lateral terms of the balance sum to zero over the plane).
    pub fn charge_upper(&self, c: &[f64], phi: &[f64]) -> f64 {
        let (nx, ny, nz) = self.shape();
        let (n, plane) = (nx - 1, ny * nz);
        let mut s = 0.0;
        for j in 0..ny {
            let mut sj = 0.0;
            for k in 0..nz {
                let p = n * plane + j * nz + k;
                let q = (phi[p] - phi[p - plane]) / self.x.dx[n - 1] - self.x.vol[n] * (c[p] - 1.0);
                sj += self.z.vol[k] * q;
            }
            s += self.y.vol[j] * sj;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::{bernoulli_pair, bernoulli_quad};
    use crate::pnp::{bernoulli, bernoulli_derivative};

    /// The one-`exp_m1` pairs equal the separate evaluations to a few ulps
    /// (relative 1e-14; absolute 1e-300 where B underflows) across the range,
    /// on both sides of the series switches at 1e-12 and 0.1.
    #[test]
    fn bernoulli_pairs_match_separate_evaluations() {
        for &d in &[
            -800.0, -700.0, -30.0, -1.0, -0.1000001, -0.0999999, -1e-6, -1e-13, 0.0, 1e-13, 1e-6,
            0.0999999, 0.1000001, 1.0, 30.0, 700.0, 800.0,
        ] {
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300 / 1e-14);
            let (b, bm) = bernoulli_pair(d);
            assert!(close(b, bernoulli(d)) && close(bm, bernoulli(-d)), "{d}");
            let (b, bm, bp, bpm) = bernoulli_quad(d);
            assert!(close(b, bernoulli(d)) && close(bm, bernoulli(-d)), "{d}");
            assert!(
                (bp - bernoulli_derivative(d)).abs() <= 1e-13
                    && (bpm - bernoulli_derivative(-d)).abs() <= 1e-13,
                "{d}: {bp} {} {bpm} {}",
                bernoulli_derivative(d),
                bernoulli_derivative(-d)
            );
        }
    }
}
