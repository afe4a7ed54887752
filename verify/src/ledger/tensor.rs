//! Model fields on a tensor grid of points, for the claims that integrate
//! over the cross section.
//!
//! A quadrature over G_x × G_y nodes that calls the point evaluation costs
//! G_x·G_y·N³ multiply-adds (the point sum of U2 is O(N³)); the node count of
//! the y rule grows with N, so the whole claim grows as N⁴. The same values
//! on the tensor grid by the separable contraction of
//! [`ipmc3d::model::series::U2Series::grid`] cost N³ + N²·G_y + N·G_x·G_y:
//! at N = 128 and the 512 × 64 moment rule, 1.5e7 instead of 7e10.
//!
//! The values agree with the point evaluation to rounding (the contraction
//! sums the same terms in another order); the test below holds them to
//! 1e-12 of the largest |σ|.

use ndarray::Array2;

use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;
use ipmc3d::model::reading::StressReading;
use ipmc3d::model::series::SeriesQuantity;

/// σ of Eq (41) (the model's stress reading) at every (x, y) of `xs × ys`,
/// at `z` and time `t`: the same value as [`Model::sigma`] at each point,
/// shape (len xs, len ys).
pub fn sigma_grid(m: &Model, xs: &[f64], ys: &[f64], z: f64, t: f64) -> Result<Array2<f64>> {
    let p = m.params();
    let d = m.derived();
    let r = [p.r_m, p.r_ew, p.r_el];
    let dot = |g: [f64; 3]| r[0] * g[0] + r[1] * g[1] + r[2] * g[2];
    let pre = -p.kappa_e * p.sigma_0 / (p.faraday * d.r_hat);
    let u2 = m.series();
    let zs = [z];
    // ∂x∇²U2, ∂y∇²U2, ∂z∇²U2 [paper Eqs (43)–(45)].
    let gl = [
        SeriesQuantity::DxLaplacian,
        SeriesQuantity::DyLaplacian,
        SeriesQuantity::DzLaplacian,
    ]
    .map(|q| u2.grid(xs, ys, &zs, q));
    let [gx, gy, gz] = gl;
    let (gx, gy, gz) = (gx?, gy?, gz?);
    let u1 = m.u1(t)?;
    let s = m.time_factor(t);
    let reading = m.options().stress;
    let mut out = Array2::<f64>::zeros((xs.len(), ys.len()));
    for (i, &x) in xs.iter().enumerate() {
        for (j, &y) in ys.iter().enumerate() {
            let a = u1.eval(x, y, z)?;
            let b = [gx[[i, j, 0]], gy[[i, j, 0]], gz[[i, j, 0]]];
            let sigma = match reading {
                StressReading::Printed => pre * (d.k_hat * dot(a.grad) + dot(b)), // Eqs (41)–(45)
                StressReading::FromEq39 => {
                    let g = a.grad_laplacian;
                    pre * dot([s * (g[0] + b[0]), s * (g[1] + b[1]), s * (g[2] + b[2])])
                } // Eqs (37), (39), (40)
            };
            if !sigma.is_finite() {
                // The point evaluation names the failure.
                m.sigma(Point::new(x, y, z, t))?;
            }
            out[[i, j]] = sigma;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipmc3d::model::potential::ModelOptions;
    use ipmc3d::params::Params;
    use ipmc3d::signal::VoltageInput;

    /// Every point of a 3 × 4 grid against the point evaluation, for both
    /// stress readings, with every Ψ constant non-zero (both parities).
    #[test]
    fn sigma_grid_is_the_point_sigma() {
        let p = Params {
            harmonics: 6,
            k1: 2.0,
            lambda: Some(1.0),
            upsilon: [1e3, 2e3, 3e3, 1e6, 2e6, 3e6, 4e6, 1.0],
            gamma: [1e6, 2e6, 3e6],
            ..Params::default()
        };
        for stress in [StressReading::Printed, StressReading::FromEq39] {
            let opts = ModelOptions {
                stress,
                ..ModelOptions::default()
            };
            let m = Model::new(&p, VoltageInput::Constant { value: 2.3 }, opts).unwrap();
            let xs = [-0.9 * p.h, 0.1 * p.h, 0.8 * p.h];
            let ys = [0.1 * p.w, 0.4 * p.w, 0.7 * p.w, 0.95 * p.w];
            let (z, t) = (0.3 * p.l, 0.5);
            let g = sigma_grid(&m, &xs, &ys, z, t).unwrap();
            let point = |i: usize, j: usize| m.sigma(Point::new(xs[i], ys[j], z, t)).unwrap();
            let scale = (0..3)
                .flat_map(|i| (0..4).map(move |j| (i, j)))
                .map(|(i, j)| point(i, j).abs())
                .fold(0.0, f64::max);
            assert!(scale > 0.0);
            for i in 0..3 {
                for j in 0..4 {
                    let e = (g[[i, j]] - point(i, j)).abs() / scale;
                    assert!(e < 1e-12, "{stress:?} ({i}, {j}): {e:e}");
                }
            }
        }
    }
}
