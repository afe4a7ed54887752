//! A model field tabulated on a grid's nodes, as the verification family
//! reads it, and the relative error of an FD field against it: shared by
//! the series-limit study (`series_gap.rs`) and the corrected model's
//! like-for-like checks (`corrected.rs`).

use ndarray::Array3;

use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;

/// A static model field tabulated on a grid's nodes (φ, and ψ with the
/// chosen face data), scaled by the model's k1·e^{−λt}. The verification
/// family asks for values only at nodes.
pub(super) struct NodeTable<'a> {
    pub(super) grid: &'a Grid,
    pub(super) model: &'a Model,
    pub(super) phi: Array3<f64>,
    pub(super) psi: Array3<f64>,
    /// The model's own Eq (16) defect as forcing (`corrected_checks`), or none.
    pub(super) forcing: Option<Array3<f64>>,
}

impl NodeTable<'_> {
    fn index(&self, p: Point) -> ipmc3d::Result<[usize; 3]> {
        let mut idx = [0; 3];
        for (a, (v, axis)) in [p.x, p.y, p.z]
            .into_iter()
            .zip(self.grid.axes())
            .enumerate()
        {
            idx[a] = axis
                .nodes()
                .binary_search_by(|n| n.total_cmp(&v))
                .map_err(|_| {
                    ipmc3d::Error::invalid(["x", "y", "z"][a], v, "a node of the tabulated grid")
                })?;
        }
        Ok(idx)
    }

    pub(super) fn scale(&self, t: f64) -> f64 {
        self.model.time_factor(t) / self.model.time_factor(0.0)
    }
}

impl Field for NodeTable<'_> {
    fn phi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.phi[self.index(p)?] * self.scale(p.t))
    }

    fn psi(&self, p: Point) -> ipmc3d::Result<f64> {
        Ok(self.psi[self.index(p)?] * self.scale(p.t))
    }

    fn forcing(&self, p: Point) -> ipmc3d::Result<f64> {
        match &self.forcing {
            Some(f) => Ok(f[self.index(p)?] * self.scale(p.t)),
            None => Ok(0.0),
        }
    }
}

/// max |fd − scale·model| / (scale · max |model|).
pub(super) fn max_rel(fd: &Array3<f64>, model: &Array3<f64>, scale: f64) -> f64 {
    let scale_model = model.iter().fold(0.0f64, |m, v| m.max(v.abs())) * scale;
    let err = fd
        .iter()
        .zip(model.iter())
        .fold(0.0f64, |m, (a, b)| m.max((a - scale * b).abs()));
    err / scale_model.max(f64::MIN_POSITIVE)
}
