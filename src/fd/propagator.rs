//! Exact-in-time propagator of the semi-discrete verification problem with
//! zero Dirichlet data and no forcing: ψ(t) = S e^{(dΛ − K)t} S⁻¹ ψ(0) with the
//! 1D eigendecompositions of all three axes. The reference that separates
//! time error from space error.

use ndarray::{Array3, Zip};

use crate::error::Result;
use crate::linalg::{
    prolong_into, restrict, transform_x, transform_yz, AxisBc, Direction, Eigen1d,
};
use crate::mesh::Grid;
use crate::params::Params;

/// ψ at time `t` \[s\] from `psi0` (node array; its boundary values are taken as 0).
///
/// ```
/// use ipmc3d::fd::{propagator, manufactured::{Mms, SineMode}};
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::field::{Field, Point};
/// let p = Mms::unit_params(1.0, 1.0);
/// let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
/// let m = SineMode::new(&g, &p, [1, 1, 1]).unwrap();
/// let u0 = ndarray::Array3::from_shape_fn(g.shape(), |(i, j, k)| {
///     m.psi(Point::new(g.x.nodes()[i], g.y.nodes()[j], g.z.nodes()[k], 0.0)).unwrap() });
/// let u = propagator::propagate(&g, &p, &u0, 0.1).unwrap();
/// assert!((u[[4, 4, 4]] - (m.sigma() * 0.1).exp()).abs() < 1e-12);
/// ```
pub fn propagate(grid: &Grid, p: &Params, psi0: &Array3<f64>, t: f64) -> Result<Array3<f64>> {
    let dv = p.derived()?;
    let bc = [AxisBc::Dirichlet; 3];
    let e: Vec<Eigen1d> = grid
        .axes()
        .iter()
        .map(|a| Eigen1d::new(a, AxisBc::Dirichlet))
        .collect();
    let u = restrict(psi0, bc);
    let fw = transform_yz(&u, &e[1], &e[2], Direction::Forward);
    let mut h = transform_x(&fw, &e[0].forward);
    let (d, k) = (p.d, dv.k);
    Zip::indexed(&mut h).par_for_each(|(i, j, l), v| {
        let lam = e[0].values[i] + e[1].values[j] + e[2].values[l];
        *v *= ((d * lam - k) * t).exp();
    });
    let back = transform_yz(
        &transform_x(&h, &e[0].inverse),
        &e[1],
        &e[2],
        Direction::Inverse,
    );
    let mut out = Array3::zeros(psi0.dim());
    prolong_into(&back, &mut out, bc);
    Ok(out)
}
