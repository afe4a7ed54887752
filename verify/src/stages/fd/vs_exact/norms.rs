//! What both sequences of the exact comparison share: the error norms off
//! the electrode planes and the boundary family both engines solve.

use ipmc3d::fd::{BoundaryFamily, ElectrodeProfile};
use ipmc3d::mesh::Grid;
use ipmc3d::signal::VoltageInput;
use ndarray::Array3;

/// Error norms off the electrode planes relative to `scale`.
pub(super) struct Norms {
    pub(super) max: f64,
    pub(super) max_interior: f64,
    pub(super) l2: f64,
    /// The node of `max`.
    pub(super) at: (usize, usize, usize),
}

/// The norms of `fd − ex` over the nodes off the electrode planes, `l` the
/// length L (the interior band is z ∈ (L/4, 3L/4)).
pub(super) fn norms(g: &Grid, fd: &Array3<f64>, ex: &Array3<f64>, l: f64, scale: f64) -> Norms {
    let nx = fd.dim().0;
    let (xv, yv, zv) = (g.x.volumes(), g.y.volumes(), g.z.volumes());
    let zs = g.z.nodes();
    let mut n = Norms {
        max: 0.0,
        max_interior: 0.0,
        l2: 0.0,
        at: (0, 0, 0),
    };
    let mut vol = 0.0;
    for ((i, j, k), v) in fd.indexed_iter() {
        if i == 0 || i + 1 == nx {
            continue;
        }
        let e = (v - ex[[i, j, k]]).abs() / scale;
        if e > n.max {
            n.max = e;
            n.at = (i, j, k);
        }
        if zs[k] > 0.25 * l && zs[k] < 0.75 * l {
            n.max_interior = n.max_interior.max(e);
        }
        let w = xv[i] * yv[j] * zv[k];
        n.l2 += w * e * e;
        vol += w;
    }
    n.l2 = (n.l2 / vol.max(f64::MIN_POSITIVE)).sqrt();
    n
}

/// The physical family under `input` with `electrodes`, no electrode field.
pub(super) fn family(input: VoltageInput, electrodes: ElectrodeProfile) -> BoundaryFamily<'static> {
    BoundaryFamily::Physical {
        input,
        electrodes,
        electrode_field: None,
    }
}
