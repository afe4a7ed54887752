//! The electrode data of the 3D driver [`super::Pnp3d`]: an amplitude on
//! the nodes of the electrode planes,
//!
//! ```text
//! ϕ(±h, y_j, z_k, t) = ±V_I(t)/2 · A(y_j, z_k) / (RT/F)
//! from a profile:  A = E(y_j, z_k) of ElectrodeProfile   uniform, linear A(z) [paper Eq (19)],
//!                                                        the model's Y·Z of U1 [paper Eq (21)]
//! from values:     any finite (ny × nz) table, or a function A(y, z) sampled on the nodes
//! ```
//!
//! A profile is sampled by [`crate::fd::electrode_amplitude`], the function
//! that gives the linear physical FD family its electrode data, so the two
//! engines hold the same numbers on the same grid (a 3D PNP run at small V
//! is then its linear FD counterpart to O(V²)). A is independent of time: the
//! electrode potential follows V_I(t) only through the factor V_I(t)/2.

use ndarray::Array2;

use crate::electrode::ElectrodeProfile;
use crate::error::{Error, Result};
use crate::fd::electrode_amplitude;
use crate::mesh::Grid;
use crate::params::Params;

/// The amplitude A(y_j, z_k) of the electrode potential ±V_I(t)/2·A on
/// the face nodes of a grid, node order (j, k) with k fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceProfile {
    ny: usize,
    nz: usize,
    a: Vec<f64>,
}

impl FaceProfile {
    /// E(y_j, z_k) of `profile` on the electrode nodes of `grid` (the
    /// numbers of the linear FD's electrode data): uniform, linear, or the
    /// model's Y·Z trace at its `volts`; a sheet-resistance electrode is
    /// refused (it has no static profile).
    ///
    /// ```
    /// use ipmc3d::fd::ElectrodeProfile;
    /// use ipmc3d::mesh::Grid;
    /// use ipmc3d::model::reading::ZFactorReading;
    /// use ipmc3d::params::Params;
    /// use ipmc3d::pnp::FaceProfile;
    /// let p = Params::default();
    /// let g = Grid::uniform(&p, [8, 4, 4]).unwrap();
    /// let model = ElectrodeProfile::Model { reading: ZFactorReading::CornerConsistent, volts: 2.3 };
    /// let f = FaceProfile::from_profile(&p, &g, model).unwrap();
    /// // Y·Z is symmetric about W/2 and falls off from the clamp z = 0 to the tip z = L.
    /// assert!((f.at(0, 2) - f.at(4, 2)).abs() < 1e-12 * f.at(0, 2).abs());
    /// assert!(f.at(2, 4).abs() < f.at(2, 0).abs());
    /// ```
    pub fn from_profile(p: &Params, grid: &Grid, profile: ElectrodeProfile) -> Result<FaceProfile> {
        FaceProfile::from_values(grid, electrode_amplitude(grid, p, profile)?)
    }

    /// A table `values` of shape (ny, nz), the node counts of `grid`'s y and
    /// z axes; every value finite.
    pub fn from_values(grid: &Grid, values: Array2<f64>) -> Result<FaceProfile> {
        check_shape(values.dim(), grid)?;
        let (ny, nz) = values.dim();
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "pnp3d.face_profile",
                bad,
                "finite at every face node",
            ));
        }
        Ok(FaceProfile {
            ny,
            nz,
            a: values.iter().copied().collect(),
        })
    }

    /// A(y, z) sampled on the electrode nodes of `grid` (y, z in metres).
    pub fn from_fn(grid: &Grid, a: impl Fn(f64, f64) -> f64) -> Result<FaceProfile> {
        let (ys, zs) = (grid.y.nodes(), grid.z.nodes());
        let values = Array2::from_shape_fn((ys.len(), zs.len()), |(j, k)| a(ys[j], zs[k]));
        FaceProfile::from_values(grid, values)
    }

    /// A at the face node (j, k).
    pub fn at(&self, j: usize, k: usize) -> f64 {
        self.a[j * self.nz + k]
    }

    /// Node counts (ny, nz).
    pub fn shape(&self) -> (usize, usize) {
        (self.ny, self.nz)
    }

    /// Refuses a profile whose shape is not `grid`'s (y, z) node counts.
    pub(crate) fn check_fits(&self, grid: &Grid) -> Result<()> {
        check_shape(self.shape(), grid)
    }

    /// half·A at every face node, (j, k) order with k fastest: the upper
    /// plane's ϕ for half = V_I/(2 RT/F).
    pub(crate) fn scaled(&self, half: f64) -> Vec<f64> {
        self.a.iter().map(|a| half * a).collect()
    }
}

/// The typed refusal of a face table of `shape` other than `grid`'s (ny, nz).
fn check_shape(shape: (usize, usize), grid: &Grid) -> Result<()> {
    let (ny, nz) = (grid.y.nodes().len(), grid.z.nodes().len());
    if shape != (ny, nz) {
        return Err(Error::invalid(
            "pnp3d.face_profile",
            format!("shape {shape:?}"),
            &format!("the grid's (y, z) node counts ({ny}, {nz})"),
        ));
    }
    Ok(())
}
