//! Physical quantities read off an FD field: the bending moment M_zy
//! \[paper Eq (51)\] of ψ_FD, the volume integrals of ψ (total charge), and the
//! surface charge density on an electrode.
//!
//! ```text
//! σ = −(κe σ0/(F r̂)) (r_M ∂x + r_ew ∂y + r_el ∂z) ψ        [paper Eqs (37), (39), (40)]
//! M_zy(z_k) = Σ_ij V_i V_j x_i σ_ijk                          [paper Eq (51)], dual-cell volumes
//! q_e(y, z) = −κe ∂n φ,   n the normal into the polymer       (charge per area on the electrode)
//! M_ce(z_k) = α0 Σ_ij V_i V_j x_i ρ_ijk,  ρ = −κe ψ             (charge eigenstress σ = α0ρ)
//! ```
//!
//! Derivatives are second order on nonuniform nodes: the three-point central
//! difference inside and the three-point one-sided difference at the ends.
//! The r_M ∂x term of the moment is integrated by parts instead,
//!
//! ```text
//! ∫_{−h}^{h} x ∂xψ dx = [xψ]_{−h}^{h} − ∫ψ dx = h(ψ(h) + ψ(−h)) − Σ_i V_i ψ_i
//! ```
//!
//! exact for the piecewise-linear interpolant of the nodal ψ (the trapezoid
//! rule is Σ V_i ψ_i), as `pnp::coupling` does in 1D. The x-term of the
//! Debye layers is ~a·L times the z-term that carries the moment, and with
//! x·∂xψ each node's value entered with a weight x_i·(stencil)/Δ ~ h/Δ
//! (≈ 5e4 in the 2 nm cells of the tanh grid), so node-level noise of ψ
//! (solver rounding, not odd in x) came out as moment noise; by parts an
//! interior node enters with its own V_i, and only the two electrode nodes
//! with h.
//! The electrode charge uses the half-cell Poisson balance of the physical
//! family, ∂xφ|₀ = V₀\[(L_Nφ)₀ − ψ₀\] (second order, and the same discrete
//! flux the integrator conserves), so for both electrodes
//!
//! ```text
//! q_e = −κe V_b [(L_N φ)_b − ψ_b]       (b = 0 at x = −h, b = n at x = +h)
//! ```
//!
//! Sign: q_e is the charge of the electrode (positive on the electrode at the
//! higher potential); with ρ = −κe ψ in the polymer, the electrodes and the
//! polymer together are neutral: Σ_b ∫q_e dA = κe ∫ψ dV.

use ndarray::{Array2, Array3};

use super::laplacian;
use crate::error::{finite, Error, Result};
use crate::mesh::{Grid, Side};
use crate::params::Params;

/// ∂u/∂c along `axis` at node `idx` on the nonuniform nodes `c`: three-point
/// central difference inside, three-point one-sided at the ends (both second
/// order; two-point at the ends when the axis has a single cell).
pub(crate) fn derivative(u: &Array3<f64>, c: &[f64], axis: usize, idx: [usize; 3]) -> f64 {
    let n = c.len();
    let at = |m: usize| {
        let mut q = idx;
        q[axis] = m;
        u[q]
    };
    let i = idx[axis];
    if n == 2 {
        return (at(1) - at(0)) / (c[1] - c[0]);
    }
    if i == 0 || i == n - 1 {
        // f′(x0) = −(2h1 + h2)/(h1(h1 + h2)) f0 + (h1 + h2)/(h1 h2) f1 − h1/(h2(h1 + h2)) f2,
        // with the mirrored stencil (and sign) at the upper end.
        let (i0, i1, i2, s) = if i == 0 {
            (0, 1, 2, 1.0)
        } else {
            (n - 1, n - 2, n - 3, -1.0)
        };
        let (h1, h2) = ((c[i1] - c[i0]).abs(), (c[i2] - c[i1]).abs());
        let d = -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * at(i0) + (h1 + h2) / (h1 * h2) * at(i1)
            - h1 / (h2 * (h1 + h2)) * at(i2);
        s * d
    } else {
        let (hm, hp) = (c[i] - c[i - 1], c[i + 1] - c[i]);
        (hm * hm * (at(i + 1) - at(i)) + hp * hp * (at(i) - at(i - 1))) / (hm * hp * (hm + hp))
    }
}

/// M_zy(z_k) \[N·m\] at every z node of the FD field ψ: \[paper Eq (51)\] with σ of
/// \[paper Eqs (37), (39), (40)\] (∇ψ by second-order differences, the section
/// integral by the dual-cell volumes).
///
/// ```
/// use ipmc3d::fd::diagnostics::fd_moment;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Params { h: 1e-4, w: 2e-4, l: 4e-4, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 3, 4]).unwrap();
/// // ψ = z: σ is uniform and odd moments vanish, ∫x dx = 0 → M = 0.
/// let psi = ndarray::Array3::from_shape_fn(g.shape(), |(_, _, k)| g.z.nodes()[k]);
/// let m = fd_moment(&p, &g, &psi).unwrap();
/// assert!(m.iter().all(|v| v.abs() < 1e-20));
/// ```
pub fn fd_moment(params: &Params, grid: &Grid, psi: &Array3<f64>) -> Result<Vec<f64>> {
    let p = params;
    let r_hat = p.derived()?.r_hat;
    let pre = -p.kappa_e * p.sigma_0 / (p.faraday * r_hat);
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    let (vx, vy) = (grid.x.volumes(), grid.y.volumes());
    let mut out = Vec::with_capacity(zs.len());
    let n = xs.len() - 1;
    for k in 0..zs.len() {
        let mut m = 0.0;
        for (j, wy) in vy.iter().enumerate() {
            // r_M: ∫x∂xψ dx by parts, [xψ] − Σ V ψ (module docs).
            let trapezoid: f64 = vx.iter().enumerate().map(|(i, w)| w * psi[[i, j, k]]).sum();
            let by_parts = xs[n] * psi[[n, j, k]] - xs[0] * psi[[0, j, k]] - trapezoid;
            let mut rest = 0.0;
            for (i, (wx, x)) in vx.iter().zip(xs).enumerate() {
                let q = [i, j, k];
                let dot = p.r_ew * derivative(psi, ys, 1, q) + p.r_el * derivative(psi, zs, 2, q);
                rest += wx * x * dot;
            }
            m += wy * pre * (p.r_m * by_parts + rest); // Eq (51)
        }
        out.push(finite("fd", "M_zy of the FD field", m)?);
    }
    Ok(out)
}

/// M_zy(z_k) \[N·m\] at every z node of the FD field ψ for the
/// charge-eigenstress coupling σ = α0·ρ (Nemat-Nasser & Li 2000; Chen & Tan
/// 2008): M = α0 ∬ x ρ dA with ρ = −κe ψ \[paper Eq (15)\], the section
/// integral by the dual-cell volumes (the same quadrature as [`fd_moment`]).
/// `alpha0` \[Pa·m³/C\] has no default (finite, ≠ 0).
///
/// ```
/// use ipmc3d::fd::diagnostics::fd_moment_charge_eigenstress;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, kappa_e: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 3, 3]).unwrap();
/// // ψ = −x (ρ = κe x): M = α0·W·Σ V_i x_i² = 2·(2·0.125·0.25 + 2·0.25·0.0625) = 0.1875
/// // (nodes 0, ±0.25, ±0.5 with dual volumes 0.25 and 0.125; W = 1).
/// let psi = ndarray::Array3::from_shape_fn(g.shape(), |(i, _, _)| -g.x.nodes()[i]);
/// let m = fd_moment_charge_eigenstress(&p, &g, &psi, 2.0).unwrap();
/// assert!((m[0] - 0.1875).abs() < 1e-12);
/// ```
pub fn fd_moment_charge_eigenstress(
    params: &Params,
    grid: &Grid,
    psi: &Array3<f64>,
    alpha0: f64,
) -> Result<Vec<f64>> {
    if !(alpha0.is_finite() && alpha0 != 0.0) {
        return Err(Error::invalid(
            "alpha0",
            alpha0,
            "finite and ≠ 0 Pa·m³/C (required: no default value is taken from the literature)",
        ));
    }
    if psi.dim() != grid.shape() {
        return Err(Error::invalid(
            "fd_moment_charge_eigenstress: psi shape",
            format!("{:?}", psi.dim()),
            &format!("{:?} (the grid's nodes)", grid.shape()),
        ));
    }
    let pre = -alpha0 * params.kappa_e;
    let xs = grid.x.nodes();
    let (vx, vy) = (grid.x.volumes(), grid.y.volumes());
    let nz = grid.z.nodes().len();
    let mut out = Vec::with_capacity(nz);
    for k in 0..nz {
        let mut m = 0.0;
        for (j, wy) in vy.iter().enumerate() {
            for (i, (wx, x)) in vx.iter().zip(xs).enumerate() {
                m += wx * wy * x * psi[[i, j, k]];
            }
        }
        out.push(finite(
            "fd",
            "M_zy of the FD field (charge eigenstress)",
            pre * m,
        )?);
    }
    Ok(out)
}

/// Σ V ψ and Σ V |ψ| \[V·m\] over the grid (dual-cell volumes): the total
/// polymer charge is −κe Σ V ψ.
///
/// ```
/// use ipmc3d::fd::diagnostics::psi_volume_integrals;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
/// let u = ndarray::Array3::from_elem(g.shape(), -2.0);
/// let (net, abs) = psi_volume_integrals(&g, &u);
/// assert!((net + 2.0).abs() < 1e-12 && (abs - 2.0).abs() < 1e-12);
/// ```
pub fn psi_volume_integrals(grid: &Grid, psi: &Array3<f64>) -> (f64, f64) {
    let (vx, vy, vz) = (grid.x.volumes(), grid.y.volumes(), grid.z.volumes());
    let (mut q, mut a) = (0.0, 0.0);
    for ((i, j, k), v) in psi.indexed_iter() {
        let w = vx[i] * vy[j] * vz[k];
        q += w * v;
        a += w * v.abs();
    }
    (q, a)
}

/// Charge per unit area \[C/m²\] on the electrode at x = −h (`Side::Low`) or
/// x = +h (`Side::High`), at every (y, z) node: q_e = −κe V_b\[(L_Nφ)_b − ψ_b\],
/// the discrete flux of the physical family (see the module docs for the sign).
/// `kappa_e` is the permittivity κe \[F/m\].
///
/// ```
/// use ipmc3d::fd::diagnostics::electrode_charge_density;
/// use ipmc3d::mesh::{Grid, Side};
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [8, 3, 3]).unwrap();
/// // φ = V x/(2h) with V = 2, ψ = 0: q = ±κe V/(2h) = ±2κe.
/// let phi = ndarray::Array3::from_shape_fn(g.shape(), |(i, _, _)| 2.0 * g.x.nodes()[i]);
/// let psi = ndarray::Array3::zeros(g.shape());
/// let q = electrode_charge_density(&g, &phi, &psi, 1.0, Side::High).unwrap();
/// assert!((q[[1, 1]] - 2.0).abs() < 1e-12);
/// ```
pub fn electrode_charge_density(
    grid: &Grid,
    phi: &Array3<f64>,
    psi: &Array3<f64>,
    kappa_e: f64,
    side: Side,
) -> Result<Array2<f64>> {
    let (nx, ny, nz) = grid.shape();
    if phi.dim() != grid.shape() || psi.dim() != grid.shape() {
        return Err(Error::invalid(
            "electrode_charge_density: phi/psi shape",
            format!("{:?}, {:?}", phi.dim(), psi.dim()),
            &format!("{:?} (the grid's nodes)", grid.shape()),
        ));
    }
    let b = match side {
        Side::Low => 0,
        Side::High => nx - 1,
        Side::Both => {
            return Err(Error::invalid(
                "electrode_charge_density: side",
                "both",
                "low (x = −h) or high (x = +h)",
            ))
        }
    };
    let mut lphi = Array3::zeros(phi.dim());
    laplacian::apply(grid, phi, &mut lphi);
    let vb = grid.x.volumes()[b];
    let q = Array2::from_shape_fn((ny, nz), |(j, k)| {
        -kappa_e * vb * (lphi[[b, j, k]] - psi[[b, j, k]])
    });
    if let Some(v) = q.iter().find(|v| !v.is_finite()) {
        finite("fd", "electrode charge density", *v)?;
    }
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Spacing, Stretch};

    /// The r_M term of Eq (51) for an odd Debye-layer ψ on the
    /// table1-physical x-grid (tanh toward both, 2 nm first cells, Table 1 h
    /// and a), relative to the r_el term that carries the moment (ψ ∝
    /// 1 − z/(2L)); exact: 0. By parts against Σ V x ∂xψ with the three-point
    /// derivative, the form used before. Seen: clean ψ, by parts 3.2e-13,
    /// derivative form 1.3e-8; with node noise at ψ's own rounding (1e-16
    /// relative), 9.4e-12 against 1.3e-8. The derivative form's floor is the
    /// rounding of ∂xψ in the 2 nm cells (nodes symmetric only to rounding),
    /// weighted by x ~ h: a·L ≈ 1e6 times larger than the z-term's.
    #[test]
    fn moment_x_term_by_parts_drops_the_noise() {
        let p = Params::default();
        let a = p.derived().unwrap().a;
        let sp = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(2e-9),
        };
        let g = Grid::new(&p, [200, 3, 4], [sp, Spacing::Uniform, Spacing::Uniform]).unwrap();
        let (xs, zs) = (g.x.nodes(), g.z.nodes());
        let h = p.h;
        // sinh(ax)/sinh(ah), overflow-safe for a·h ≈ 5e3.
        let layer =
            |x: f64| ((a * (x - h)).exp() - (-a * (x + h)).exp()) / (1.0 - (-2.0 * a * h).exp());
        let mut seed = 12345u64;
        let mut noise = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let psi = Array3::from_shape_fn(g.shape(), |(i, _, k)| {
            a * a * layer(xs[i]) * (1.0 - 0.5 * zs[k] / p.l)
        });
        let noisy = psi.mapv(|v| v + 1e-16 * a * a * noise());
        let (vx, n) = (g.x.volumes(), xs.len() - 1);
        let (j, k) = (1, 2);
        let by_parts = |u: &Array3<f64>| {
            let t: f64 = vx.iter().enumerate().map(|(i, w)| w * u[[i, j, k]]).sum();
            xs[n] * u[[n, j, k]] - xs[0] * u[[0, j, k]] - t
        };
        let derivative_form = |u: &Array3<f64>| -> f64 {
            (0..=n)
                .map(|i| vx[i] * xs[i] * derivative(u, xs, 0, [i, j, k]))
                .sum()
        };
        let z_term: f64 = (0..=n)
            .map(|i| vx[i] * xs[i] * derivative(&psi, zs, 2, [i, j, k]))
            .sum::<f64>()
            .abs()
            * p.r_el;
        let rel = |v: f64| (p.r_m * v).abs() / z_term;
        for u in [&psi, &noisy] {
            let (new, old) = (rel(by_parts(u)), rel(derivative_form(u)));
            println!("x-term / z-term: by parts {new:e}, derivative form {old:e}");
            assert!(
                new < 1e-10 && new < 1e-2 * old,
                "by parts {new:e}, derivative form {old:e}"
            );
        }
    }

    /// The one-sided end stencils are exact for quadratics on graded nodes.
    #[test]
    fn derivative_exact_for_quadratics_graded_ends() {
        let p = Params {
            h: 0.5,
            w: 1.0,
            l: 1.0,
            ..Params::default()
        };
        let sp = Spacing::Geometric {
            toward: Side::Low,
            stretch: Stretch::Factor(1.3),
        };
        let g = Grid::new(&p, [7, 3, 3], [sp, Spacing::Uniform, Spacing::Uniform]).unwrap();
        let xs = g.x.nodes();
        let u = Array3::from_shape_fn(g.shape(), |(i, _, _)| 3.0 * xs[i] * xs[i] - xs[i]);
        for i in 0..xs.len() {
            let want = 6.0 * xs[i] - 1.0;
            let got = derivative(&u, xs, 0, [i, 1, 1]);
            assert!((got - want).abs() < 1e-12, "node {i}: {got} vs {want}");
        }
    }
}
