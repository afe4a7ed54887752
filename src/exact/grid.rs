//! φ and ψ on a tensor grid, separably: modes × 1D x-profiles, then two
//! small matrix products per x-plane (cos in y, cos in z), rayon over x.

use ndarray::{Array2, Array3, Axis as NdAxis};
use rayon::prelude::*;

use super::ratios::C64;
use super::solution::ExactSolution;
use crate::error::{Error, Result};
use crate::mesh::Grid;
use crate::signal::VoltageInput;

/// φ \[V\] and ψ = ∇²φ \[V/m²\] on a tensor grid (index order x, y, z, as `fd::Solution`).
#[derive(Debug, Clone)]
pub struct GridField {
    /// φ.
    pub phi: Array3<f64>,
    /// ψ.
    pub psi: Array3<f64>,
}

impl ExactSolution {
    /// φ, ψ at time `t` on the nodes xs × ys × zs for `input`, by fixed Talbot
    /// with `nodes` contour nodes.
    ///
    /// ```
    /// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let ex = ExactSolution::new(&p, ElectrodeProfile::Linear { a_l: 0.5 },
    ///     ModeCounts { ny: 1, nz: 64 }).unwrap();
    /// let v = VoltageInput::Constant { value: 1.0 };
    /// let g = ex.fields_on_nodes(&[-p.h, 0.0, p.h], &[0.0, p.w], &[0.5 * p.l], &v, 1e-6, 24).unwrap();
    /// // Antisymmetric in x; the mid-length electrode value (1 + a_L)/4, up to the
    /// // O(1/nz) truncation of the linear profile's cosine series.
    /// assert!((g.phi[[0, 0, 0]] + g.phi[[2, 0, 0]]).abs() < 1e-12);
    /// assert!((g.phi[[2, 1, 0]] - 0.375).abs() < 1e-2);
    /// ```
    pub fn fields_on_nodes(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        input: &VoltageInput,
        t: f64,
        nodes: usize,
    ) -> Result<GridField> {
        if xs.is_empty() || ys.is_empty() || zs.is_empty() {
            return Err(Error::invalid(
                "grid",
                "empty axis",
                "at least one node per axis",
            ));
        }
        for &x in xs {
            self.check_point(x, ys[0], zs[0])?;
        }
        for &y in ys {
            self.check_point(xs[0], y, zs[0])?;
        }
        for &z in zs {
            self.check_point(xs[0], ys[0], z)?;
        }
        let func = self.talbot_functional(input, t, nodes)?;
        let nm = self.mode_count();
        // Per node s_n: kernels and E_m(s_n), weighted by c_n/2.
        let per_node: Vec<_> = func
            .par_iter()
            .map(|(s, c)| {
                let (k, e) = self.kernels(*s);
                let w: Vec<C64> = e.iter().map(|v| v * c * 0.5).collect();
                (k, w)
            })
            .collect();
        let nx = xs.len();
        // f[m][i] = (φ, ψ) time-domain x-profile of mode m.
        let prof: Vec<Vec<(f64, f64)>> = (0..nm)
            .into_par_iter()
            .map(|m| {
                xs.iter()
                    .map(|&x| {
                        let (mut a, mut b) = (0.0, 0.0);
                        let sq = per_node.first().map_or(0.0, |(k, _)| k[m].dielectric(x));
                        for (k, w) in &per_node {
                            let (p, q) = k[m].profile_with(x, sq);
                            a += (w[m] * p).re;
                            b += (w[m] * q).re;
                        }
                        (a, b)
                    })
                    .collect()
            })
            .collect();
        let jmax = self.modes.j.iter().copied().max().unwrap_or(0) + 1;
        let kmax = self.modes.k.iter().copied().max().unwrap_or(0) + 1;
        let (w, l) = (self.ph.w, self.ph.l);
        let cy = Array2::from_shape_fn((ys.len(), jmax), |(i, j)| {
            (j as f64 * std::f64::consts::PI * ys[i] / w).cos()
        });
        let cz = Array2::from_shape_fn((kmax, zs.len()), |(k, i)| {
            (k as f64 * std::f64::consts::PI * zs[i] / l).cos()
        });
        let shape = (nx, ys.len(), zs.len());
        let mut phi = Array3::zeros(shape);
        let mut psi = Array3::zeros(shape);
        phi.axis_iter_mut(NdAxis(0))
            .into_par_iter()
            .zip(psi.axis_iter_mut(NdAxis(0)))
            .enumerate()
            .for_each(|(i, (mut pa, mut pb))| {
                let mut fa = Array2::zeros((jmax, kmax));
                let mut fb = Array2::zeros((jmax, kmax));
                for m in 0..nm {
                    fa[[self.modes.j[m], self.modes.k[m]]] += prof[m][i].0;
                    fb[[self.modes.j[m], self.modes.k[m]]] += prof[m][i].1;
                }
                pa.assign(&cy.dot(&fa.dot(&cz)));
                pb.assign(&cy.dot(&fb.dot(&cz)));
            });
        if let Some(v) = phi.iter().chain(psi.iter()).find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "exact.fields_on_nodes".into(),
                quantity: "phi/psi".into(),
                value: *v,
            });
        }
        Ok(GridField { phi, psi })
    }

    /// [`ExactSolution::fields_on_nodes`] on the nodes of an FD grid (same
    /// array layout as `fd::Solution::phi`).
    pub fn fields_on_grid(
        &self,
        grid: &Grid,
        input: &VoltageInput,
        t: f64,
        nodes: usize,
    ) -> Result<GridField> {
        self.fields_on_nodes(
            grid.x.nodes(),
            grid.y.nodes(),
            grid.z.nodes(),
            input,
            t,
            nodes,
        )
    }
}
