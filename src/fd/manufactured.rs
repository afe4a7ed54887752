//! Manufactured solutions (they implement [`Field`]) and error norms.

use std::f64::consts::PI;

use ndarray::Array3;

use crate::error::{Error, Result};
use crate::field::{Field, Point};
use crate::mesh::Grid;
use crate::params::Params;

/// φ = e^{−βt} Π_a sin(k_a ξ_a + c_a) with ξ = (x + h, y, z), ψ = −|k|²φ and
/// the forcing s = ψ_t − d∇²ψ + Kψ = (d|k|² + K − β)ψ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mms {
    /// Wavenumbers k_a \[1/m\].
    pub k: [f64; 3],
    /// Phases c_a.
    pub phase: [f64; 3],
    /// Decay rate β \[1/s\].
    pub beta: f64,
    /// Lower corner (−h, 0, 0) \[m\].
    pub origin: [f64; 3],
    /// d \[m²/s\].
    pub d: f64,
    /// K \[1/s\].
    pub kk: f64,
}

impl Mms {
    /// Parameters on the box \[−½, ½\]×\[0, 1\]×\[0, 1\] m with diffusivity `d`
    /// \[m²/s\] and K = `k` \[1/s\] (C⁻ chosen to give K, everything else Table 1).
    ///
    /// ```
    /// let p = ipmc3d::fd::manufactured::Mms::unit_params(2.0, 5.0);
    /// assert!((p.derived().unwrap().k - 5.0).abs() < 1e-12);
    /// ```
    pub fn unit_params(d: f64, k: f64) -> Params {
        let base = Params::default();
        let c_minus =
            k * base.gas_constant * base.temperature * base.kappa_e / (base.faraday.powi(2) * d);
        Params {
            h: 0.5,
            w: 1.0,
            l: 1.0,
            d,
            c_minus,
            ..base
        }
    }

    /// The field with wavenumbers `k`, phases `phase` and decay `beta` for `p`.
    pub fn new(p: &Params, k: [f64; 3], phase: [f64; 3], beta: f64) -> Mms {
        let kk = crate::params::Derived::new(p).k;
        Mms {
            k,
            phase,
            beta,
            origin: [-p.h, 0.0, 0.0],
            d: p.d,
            kk,
        }
    }

    fn k2(&self) -> f64 {
        self.k.iter().map(|k| k * k).sum()
    }
}

impl Field for Mms {
    fn phi(&self, p: Point) -> Result<f64> {
        let c = [p.x, p.y, p.z];
        Ok((-self.beta * p.t).exp()
            * (0..3)
                .map(|a| (self.k[a] * (c[a] - self.origin[a]) + self.phase[a]).sin())
                .product::<f64>())
    }
    fn psi(&self, p: Point) -> Result<f64> {
        Ok(-self.k2() * self.phi(p)?)
    }
    fn forcing(&self, p: Point) -> Result<f64> {
        Ok((self.d * self.k2() + self.kk - self.beta) * self.psi(p)?)
    }
}

/// A discrete eigenmode of the 3-point operator on a *uniform* grid with
/// zero Dirichlet data: ψ = e^{σt} Π sin(m_a π ξ_a / ℓ_a), σ = dλ − K,
/// λ = −Σ (4/Δ_a²) sin²(m_a π Δ_a / (2ℓ_a)), φ = ψ/λ. The semi-discrete
/// problem reproduces it exactly, so the error of a run is time error only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineMode {
    m: [usize; 3],
    origin: [f64; 3],
    len: [f64; 3],
    lambda: f64,
    sigma: f64,
}

impl SineMode {
    /// The mode (m_x, m_y, m_z) of `grid` (must be uniform) for `p`.
    pub fn new(grid: &Grid, p: &Params, m: [usize; 3]) -> Result<SineMode> {
        let dv = p.derived()?;
        let mut origin = [0.0; 3];
        let mut len = [0.0; 3];
        let mut lambda = 0.0;
        for (a, ax) in grid.axes().into_iter().enumerate() {
            let n = ax.nodes();
            let cells = ax.cells();
            let dx = (n[cells] - n[0]) / cells as f64;
            if n.windows(2)
                .any(|w| ((w[1] - w[0]) / dx - 1.0).abs() > 1e-9)
            {
                return Err(Error::invalid(
                    "grid",
                    "graded",
                    "uniform axes for SineMode",
                ));
            }
            if m[a] == 0 || m[a] >= cells {
                return Err(Error::invalid(
                    "mode",
                    m[a],
                    &format!("1 ..= {}", cells - 1),
                ));
            }
            origin[a] = n[0];
            len[a] = n[cells] - n[0];
            lambda -= 4.0 / (dx * dx) * (m[a] as f64 * PI * dx / (2.0 * len[a])).sin().powi(2);
        }
        Ok(SineMode {
            m,
            origin,
            len,
            lambda,
            sigma: p.d * lambda - dv.k,
        })
    }

    /// Growth rate σ = dλ − K \[1/s\] of the semi-discrete mode.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
}

impl Field for SineMode {
    fn phi(&self, p: Point) -> Result<f64> {
        Ok(self.psi(p)? / self.lambda)
    }
    fn psi(&self, p: Point) -> Result<f64> {
        let c = [p.x, p.y, p.z];
        Ok((self.sigma * p.t).exp()
            * (0..3)
                .map(|a| (self.m[a] as f64 * PI * (c[a] - self.origin[a]) / self.len[a]).sin())
                .product::<f64>())
    }
}

fn errors(
    grid: &Grid,
    u: &Array3<f64>,
    t: f64,
    f: &dyn Fn(Point) -> Result<f64>,
) -> Result<(f64, f64)> {
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let (vx, vy, vz) = (grid.x.volumes(), grid.y.volumes(), grid.z.volumes());
    let (mut mx, mut s2, mut vol) = (0.0f64, 0.0, 0.0);
    for ((i, j, k), &v) in u.indexed_iter() {
        let e = v - f(Point::new(xs[i], ys[j], zs[k], t))?;
        let w = vx[i] * vy[j] * vz[k];
        mx = mx.max(e.abs());
        s2 += w * e * e;
        vol += w;
    }
    Ok((mx, (s2 / vol).sqrt()))
}

/// max over nodes of |u − f(·, t)|; the first error of `f` is returned.
pub fn max_error(
    grid: &Grid,
    u: &Array3<f64>,
    t: f64,
    f: &dyn Fn(Point) -> Result<f64>,
) -> Result<f64> {
    Ok(errors(grid, u, t, f)?.0)
}

/// Volume-weighted RMS of u − f(·, t): √(Σ V e² / Σ V); the first error of
/// `f` is returned.
pub fn l2_error(
    grid: &Grid,
    u: &Array3<f64>,
    t: f64,
    f: &dyn Fn(Point) -> Result<f64>,
) -> Result<f64> {
    Ok(errors(grid, u, t, f)?.1)
}
