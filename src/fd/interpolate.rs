//! Point probes: trilinear interpolation of a node field.

use ndarray::Array3;

use crate::error::{Error, Result};
use crate::mesh::Grid;

fn locate(nodes: &[f64], v: f64) -> (usize, f64) {
    let n = nodes.len();
    let i = nodes.partition_point(|&x| x <= v).clamp(1, n - 1) - 1;
    let w = (v - nodes[i]) / (nodes[i + 1] - nodes[i]);
    (i, w.clamp(0.0, 1.0))
}

/// Trilinear interpolation of `u` (node values) at (x, y, z) \[m\].
///
/// ```
/// use ipmc3d::fd::interpolate::trilinear;
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Params { h: 0.5, w: 1.0, l: 1.0, ..Params::default() };
/// let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
/// let u = ndarray::Array3::from_shape_fn(g.shape(), |(i, j, k)| {
///     g.x.nodes()[i] + 2.0 * g.y.nodes()[j] + 3.0 * g.z.nodes()[k] });
/// assert!((trilinear(&g, &u, 0.1, 0.3, 0.7).unwrap() - 2.8).abs() < 1e-12);
/// ```
pub fn trilinear(grid: &Grid, u: &Array3<f64>, x: f64, y: f64, z: f64) -> Result<f64> {
    let axes = grid.axes();
    let mut loc = [(0, 0.0); 3];
    for (a, v) in [x, y, z].into_iter().enumerate() {
        let n = axes[a].nodes();
        if !(v >= n[0] && v <= n[n.len() - 1]) {
            return Err(Error::invalid(
                ["probe.x", "probe.y", "probe.z"][a],
                v,
                &format!("[{:e}, {:e}]", n[0], n[n.len() - 1]),
            ));
        }
        loc[a] = locate(n, v);
    }
    let mut s = 0.0;
    for di in 0..2 {
        for dj in 0..2 {
            for dk in 0..2 {
                let w = [di, dj, dk]
                    .iter()
                    .zip(loc.iter())
                    .map(|(&d, &(_, w))| if d == 1 { w } else { 1.0 - w })
                    .product::<f64>();
                s += w * u[[loc[0].0 + di, loc[1].0 + dj, loc[2].0 + dk]];
            }
        }
    }
    Ok(s)
}
