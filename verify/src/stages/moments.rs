//! The bending moment along the strip for a stress–charge coupling
//! ([`Coupling`], the scene key `coupling`), from the closed-form model and
//! from an FD field, and the elastica tip it bends the strip to. Shared by
//! the `beam` trajectory case, the `fd` physical tips and the
//! `coupling_tips` stage; a leaf (it imports no stage).
//!
//! ```text
//! paper_eq39:          M(z) of Eq (51) with σ of Eqs (39)–(41)   Model::moment_separable, fd_moment
//! charge_eigenstress:  M(z) = α0 ∬ x ρ dA                       Model::moment_charge_eigenstress,
//!                                                              fd_moment_charge_eigenstress
//! ```

use ndarray::Array3;

use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, MomentCoordinate, Tabulated, Tolerance};
use ipmc3d::exact::Coupling;
use ipmc3d::fd::diagnostics;
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;
use ipmc3d::params::Params;

/// The model's M(z_k, t) \[N·m\] for `coupling` at every z in `zs`.
pub fn model_moments(
    model: &Model,
    coupling: Coupling,
    zs: &[f64],
    t: f64,
) -> ipmc3d::Result<Vec<f64>> {
    zs.iter()
        .map(|&z| match coupling {
            Coupling::PaperEq39 => model.moment_separable(z, t),
            Coupling::ChargeEigenstress { alpha0 } => model.moment_charge_eigenstress(z, t, alpha0),
        })
        .collect()
}

/// M(z_k) \[N·m\] of the FD field ψ at every z node of `grid` for `coupling`.
pub fn fd_moments(
    p: &Params,
    grid: &Grid,
    psi: &Array3<f64>,
    coupling: Coupling,
) -> ipmc3d::Result<Vec<f64>> {
    match coupling {
        Coupling::PaperEq39 => diagnostics::fd_moment(p, grid, psi),
        Coupling::ChargeEigenstress { alpha0 } => {
            diagnostics::fd_moment_charge_eigenstress(p, grid, psi, alpha0)
        }
    }
}

/// The elastica tip deflection x(L) \[m\] of `beam` under the moment table
/// (z, M) (natural cubic spline), Eq (63) in arc length.
pub fn elastica_tip(
    beam: &Beam,
    zs: &[f64],
    m: Vec<f64>,
    coordinate: MomentCoordinate,
    tolerance: f64,
) -> ipmc3d::Result<f64> {
    let tol = Tolerance::new(tolerance)?;
    let table = Tabulated::new(zs.to_vec(), m, Interpolation::CubicNatural)?;
    Ok(solve_arc_length(beam, &table, coordinate, &tol)?.tip_x)
}
