//! Physical boundary family: blocking electrodes at x = ±h, insulating
//! faces elsewhere \[paper Eq (19) for the electrode voltage\].
//!
//! ```text
//! x = ±h:   φ = ±V_I(t)/2 · E(y, z)     E of [`crate::electrode::ElectrodeProfile`] (or a field's trace)
//!           ∂x(ψ − a²φ) = 0             (zero cation flux, J = (dκe/F)∇(ψ − a²φ))
//! y, z faces: ∂nφ = 0, ∂nψ = 0
//! ```
//!
//! Discretely the ψ flux through an electrode is a² times the φ flux, and the
//! φ flux is read off the half-cell Poisson balance at the electrode node,
//! ∂xφ|₀ = V₀\[(L_Nφ)₀ − ψ₀\] (L_N: zero-flux-closed operator). So at the
//! electrode planes
//!
//! ```text
//! f = d L_N ψ + (d a² − K) ψ − d a² L_N φ,      elsewhere f = d L_N ψ − K ψ,
//! ```
//!
//! and Σ V f = (d a² − K) Σ V ψ = 0: the discrete charge Σ V ψ is conserved
//! exactly (K = d a², Eq 18). With q = a²φ the stage in (y, z)-cosine space is
//! one 2×2-block tridiagonal system in x per mode, solved monolithically.

use std::collections::HashMap;

use ndarray::{s, Array2, Array3, Zip};
use rayon::prelude::*;

use super::laplacian;
use super::stepper::{Problem, State};
use crate::error::{Error, Result};
use crate::field::{Field, Point};
use crate::linalg::{solve_block2, transform_plane, transform_yz, AxisBc, Direction, Eigen1d};
use crate::mesh::Grid;
use crate::signal::VoltageInput;

/// The electrode data of [`Physical`], resolved from
/// [`crate::electrode::ElectrodeProfile`] by the driver.
pub(crate) enum ElectrodeData<'a> {
    /// ±V_I(t)/2·E(y_j, z_k), E on the electrode nodes.
    Static(Array2<f64>),
    /// φ(±h, y, z, t) of a field.
    Field(&'a dyn Field),
}

struct Coupled {
    ey: Eigen1d,
    ez: Eigen1d,
    theta: f64,
}

pub(crate) struct Physical<'a> {
    grid: &'a Grid,
    d: f64,
    k: f64,
    a2: f64,
    input: VoltageInput,
    electrodes: ElectrodeData<'a>,
    stages: HashMap<u64, Coupled>,
    stats: (usize, usize),
}

impl<'a> Physical<'a> {
    pub fn new(
        grid: &'a Grid,
        d: f64,
        k: f64,
        a: f64,
        input: VoltageInput,
        electrodes: ElectrodeData<'a>,
    ) -> Self {
        Physical {
            grid,
            d,
            k,
            a2: a * a,
            input,
            electrodes,
            stages: HashMap::new(),
            stats: (0, 0),
        }
    }

    /// q = a²φ on the electrode x = −h (sign −1) or x = +h (sign +1).
    fn electrode(&self, t: f64, sign: f64) -> Result<Array2<f64>> {
        let (nx, ny, nz) = self.grid.shape();
        let v = self.input.at(t);
        let (ys, zs) = (self.grid.y.nodes(), self.grid.z.nodes());
        let q = match &self.electrodes {
            ElectrodeData::Static(e) => e * (sign * 0.5 * v * self.a2),
            ElectrodeData::Field(f) => {
                let x = self.grid.x.nodes()[if sign < 0.0 { 0 } else { nx - 1 }];
                let mut q = Array2::zeros((ny, nz));
                for ((j, k), v) in q.indexed_iter_mut() {
                    *v = f.phi(Point::new(x, ys[j], zs[k], t))? * self.a2;
                }
                q
            }
        };
        if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "physical electrode data".into(),
                quantity: "phi on the electrode".into(),
                value: *bad,
            });
        }
        Ok(q)
    }

    fn coupled_solve(
        &self,
        c: &Coupled,
        r: &Array3<f64>,
        q0: &Array2<f64>,
        qn: &Array2<f64>,
    ) -> (Array3<f64>, Array3<f64>) {
        let (nx, ny, nz) = r.dim();
        let rh = transform_yz(r, &c.ey, &c.ez, Direction::Forward);
        let fwd = |q: &Array2<f64>| {
            let mut h = q.clone();
            transform_plane(&mut h.view_mut(), &c.ey, &c.ez, Direction::Forward);
            h
        };
        let (qh0, qhn) = (fwd(q0), fwd(qn));
        let modes = ny * nz;
        let rs = rh.as_slice().expect("layout");
        let (qs0, qsn) = (
            qh0.as_slice().expect("layout"),
            qhn.as_slice().expect("layout"),
        );
        let (lo, up) = (self.grid.x.lower(), self.grid.x.upper());
        let (th, d, kk) = (c.theta, self.d, self.k);
        let react = 1.0 + th * (kk - d * self.a2);
        let td = th * d;
        let a2 = self.a2;
        let mut cols = vec![[0.0f64; 2]; modes * nx];
        cols.par_chunks_mut(nx).enumerate().for_each(|(m, col)| {
            let mu = -(c.ey.values[m / nz] + c.ez.values[m % nz]);
            let mut a = vec![[0.0; 4]; nx];
            let mut b = vec![[0.0; 4]; nx];
            let mut cc = vec![[0.0; 4]; nx];
            for i in 0..nx {
                col[i] = [rs[i * modes + m], 0.0];
                if i == 0 || i == nx - 1 {
                    let w = if i == 0 { up[0] } else { lo[nx - 1] };
                    b[i] = [react + td * (w + mu), -td * (w + mu), 0.0, 1.0];
                    let off = [-td * w, td * w, 0.0, 0.0];
                    if i == 0 {
                        cc[i] = off;
                        col[i][1] = qs0[m];
                    } else {
                        a[i] = off;
                        col[i][1] = qsn[m];
                    }
                } else {
                    a[i] = [-td * lo[i], 0.0, 0.0, lo[i]];
                    b[i] = [
                        1.0 + th * kk + td * (lo[i] + up[i] + mu),
                        0.0,
                        -a2,
                        -(lo[i] + up[i] + mu),
                    ];
                    cc[i] = [-td * up[i], 0.0, 0.0, up[i]];
                }
            }
            solve_block2(&a, &b, &cc, col);
        });
        let mut ph = Array3::zeros((nx, ny, nz));
        let mut qh = Array3::zeros((nx, ny, nz));
        Zip::indexed(&mut ph)
            .and(&mut qh)
            .par_for_each(|(i, j, k), p, q| {
                let v = cols[(j * nz + k) * nx + i];
                *p = v[0];
                *q = v[1];
            });
        let psi = transform_yz(&ph, &c.ey, &c.ez, Direction::Inverse);
        let mut q = transform_yz(&qh, &c.ey, &c.ez, Direction::Inverse);
        q.slice_mut(s![0, .., ..]).assign(q0);
        q.slice_mut(s![nx - 1, .., ..]).assign(qn);
        (psi, q)
    }
}

impl Problem for Physical<'_> {
    fn rhs(&mut self, _t: f64, u: &State) -> Result<Array3<f64>> {
        let (nx, _, _) = u.psi.dim();
        let mut f = Array3::zeros(u.psi.dim());
        laplacian::apply(self.grid, &u.psi, &mut f);
        let mut lq = Array3::zeros(u.psi.dim());
        if let Some(phi) = &u.phi {
            let q = phi * self.a2;
            laplacian::apply(self.grid, &q, &mut lq);
        }
        let (d, k, kd) = (self.d, self.k, self.d * self.a2 - self.k);
        Zip::indexed(&mut f)
            .and(&u.psi)
            .and(&lq)
            .par_for_each(|(i, _, _), f, &ps, &lq| {
                *f = if i == 0 || i == nx - 1 {
                    d * *f + kd * ps - d * lq
                } else {
                    d * *f - k * ps
                };
            });
        Ok(f)
    }

    fn solve(&mut self, t: f64, theta: f64, r: &Array3<f64>) -> Result<State> {
        let key = theta.to_bits();
        if !self.stages.contains_key(&key) {
            let c = Coupled {
                ey: Eigen1d::new(&self.grid.y, AxisBc::Neumann),
                ez: Eigen1d::new(&self.grid.z, AxisBc::Neumann),
                theta,
            };
            self.stages.insert(key, c);
        }
        let (q0, qn) = (self.electrode(t, -1.0)?, self.electrode(t, 1.0)?);
        let (psi, q) = self.coupled_solve(&self.stages[&key], r, &q0, &qn);
        self.stats.0 += 1;
        if let Some(v) = psi.iter().chain(q.iter()).find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "physical coupled solve".into(),
                quantity: "psi/phi".into(),
                value: *v,
            });
        }
        let phi = q / self.a2;
        Ok(State {
            psi,
            phi: Some(phi),
        })
    }

    fn phi(&mut self, _t: f64, u: &State) -> Result<Array3<f64>> {
        Ok(u.phi.clone().unwrap_or_else(|| Array3::zeros(u.psi.dim())))
    }

    /// The state consistent with the electrode data at t = 0: the ions have
    /// not moved, so ψ = 0, and φ solves Laplace with the electrode values
    /// (zero flux elsewhere). It is the θ = 0 coupled stage with r = 0
    /// (ψ rows: ψ = 0; Poisson rows: L_N φ = 0). Zero electrode data gives
    /// the zero state directly (no solve).
    fn initial(&mut self) -> Result<State> {
        let z = Array3::zeros(self.grid.shape());
        let (q0, qn) = (self.electrode(0.0, -1.0)?, self.electrode(0.0, 1.0)?);
        if q0.iter().chain(qn.iter()).all(|&v| v == 0.0) {
            return Ok(State {
                psi: z.clone(),
                phi: Some(z),
            });
        }
        let mut u = self.solve(0.0, 0.0, &z)?;
        u.psi.fill(0.0);
        Ok(u)
    }

    fn solver_stats(&self) -> (usize, usize) {
        self.stats
    }

    fn solver_name(&self) -> &'static str {
        "separable_block"
    }
}
