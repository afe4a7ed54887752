//! Tensor-product vertex grid on \[−h, h\] × \[0, W\] × \[0, L\].
//!
//! Each [`Axis`] holds its nodes x_0 < … < x_n (boundary nodes included), the
//! dual-cell volumes V_i and the two face coefficients of the conservative
//! 3-point operator (see the module doc of [`crate::fd`]).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::params::Params;

/// Which face(s) a stretched axis refines toward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The lower face (x = −h, y = 0, z = 0).
    Low,
    /// The upper face.
    High,
    /// Both faces (tanh only).
    Both,
}

/// How strong the stretching is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Stretch {
    /// Geometric: the growth ratio of consecutive cells (≥ 1). Tanh: the
    /// parameter δ > 0 of the map.
    Factor(f64),
    /// The size of the cell touching the refined face \[m\].
    FirstCell(f64),
}

/// Node distribution along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal cells.
    Uniform,
    /// Cells growing by a constant ratio away from `toward` (Low or High).
    Geometric {
        /// Refined face.
        toward: Side,
        /// Ratio or first cell.
        stretch: Stretch,
    },
    /// Vinokur-type tanh map ξ ↦ x clustering nodes at `toward`.
    Tanh {
        /// Refined face(s).
        toward: Side,
        /// δ or first cell.
        stretch: Stretch,
    },
}

/// One axis of the grid: nodes and conservative-stencil coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    nodes: Vec<f64>,
    /// Dual-cell length V_i \[m\].
    vol: Vec<f64>,
    /// c_{i−1/2}/V_i \[1/m²\] (0 at i = 0).
    lo: Vec<f64>,
    /// c_{i+1/2}/V_i \[1/m²\] (0 at i = n).
    up: Vec<f64>,
    /// Face coefficients c_{i+1/2} = 1/(x_{i+1} − x_i) \[1/m\], i = 0 … n−1.
    face: Vec<f64>,
}

/// Unit-interval map ξ ∈ \[0, 1\] ↦ s ∈ \[0, 1\] of a spacing with parameter `p`.
fn map(kind: &Spacing, p: f64, xi: f64) -> f64 {
    match kind {
        Spacing::Uniform => xi,
        Spacing::Geometric { toward, .. } => {
            // Cells Δ_i ∝ r^i from the refined face: s = (r^{nξ} − 1)/(r^n − 1),
            // with p = n·ln r.
            let g = |x: f64| {
                if p < 1e-12 {
                    x
                } else {
                    (p * x).exp_m1() / p.exp_m1()
                }
            };
            match toward {
                Side::High => 1.0 - g(1.0 - xi),
                _ => g(xi),
            }
        }
        Spacing::Tanh { toward, .. } => {
            let t = p.tanh();
            match toward {
                Side::Low => 1.0 - (p * (1.0 - xi)).tanh() / t,
                Side::High => (p * xi).tanh() / t,
                Side::Both => 0.5 * (1.0 + (p * (2.0 * xi - 1.0)).tanh() / t),
            }
        }
    }
}

fn first_cell_fraction(kind: &Spacing, p: f64, n: usize) -> f64 {
    let h = 1.0 / n as f64;
    match kind {
        Spacing::Tanh {
            toward: Side::High, ..
        }
        | Spacing::Geometric {
            toward: Side::High, ..
        } => 1.0 - map(kind, p, 1.0 - h),
        _ => map(kind, p, h),
    }
}

impl Axis {
    /// An axis over \[lo, hi\] with `cells` cells. `key` names the axis in errors
    /// (e.g. `"grid.x"`).
    ///
    /// ```
    /// use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
    /// let s = Spacing::Tanh { toward: Side::Both, stretch: Stretch::FirstCell(1e-3) };
    /// let a = Axis::new("grid.x", -0.5, 0.5, 40, s).unwrap();
    /// assert!((a.nodes()[1] - a.nodes()[0] - 1e-3).abs() < 1e-12);
    /// ```
    pub fn new(key: &str, lo: f64, hi: f64, cells: usize, spacing: Spacing) -> Result<Axis> {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(Error::invalid(
                &format!("{key}.extent"),
                format!("[{lo}, {hi}]"),
                "finite with hi > lo",
            ));
        }
        if cells < 3 {
            return Err(Error::invalid(&format!("{key}.cells"), cells, ">= 3"));
        }
        let len = hi - lo;
        let p = match spacing {
            Spacing::Uniform => 0.0,
            Spacing::Geometric { toward, stretch } => {
                if toward == Side::Both {
                    return Err(Error::invalid(
                        &format!("{key}.toward"),
                        "both",
                        "low or high for geometric spacing (use tanh for both)",
                    ));
                }
                match stretch {
                    Stretch::Factor(r) if r.is_finite() && r >= 1.0 => cells as f64 * r.ln(),
                    Stretch::Factor(r) => {
                        return Err(Error::invalid(&format!("{key}.stretch"), r, ">= 1"))
                    }
                    Stretch::FirstCell(f) => solve_param(key, &spacing, f / len, cells, 700.0)?,
                }
            }
            Spacing::Tanh { stretch, .. } => match stretch {
                Stretch::Factor(d) if d.is_finite() && d > 0.0 && d <= 300.0 => d,
                Stretch::Factor(d) => {
                    return Err(Error::invalid(&format!("{key}.stretch"), d, "(0, 300]"))
                }
                Stretch::FirstCell(f) => solve_param(key, &spacing, f / len, cells, 300.0)?,
            },
        };
        let mut nodes: Vec<f64> = (0..=cells)
            .map(|i| lo + len * map(&spacing, p, i as f64 / cells as f64))
            .collect();
        nodes[0] = lo;
        nodes[cells] = hi;
        for i in 0..cells {
            if nodes[i + 1].partial_cmp(&nodes[i]) != Some(std::cmp::Ordering::Greater) {
                return Err(Error::invalid(
                    &format!("{key}.nodes"),
                    format!(
                        "x[{}] = {:e} >= x[{}] = {:e}",
                        i,
                        nodes[i],
                        i + 1,
                        nodes[i + 1]
                    ),
                    "strictly increasing (stretching too strong for this cell count)",
                ));
            }
        }
        Ok(Axis::from_nodes(nodes))
    }

    fn from_nodes(nodes: Vec<f64>) -> Axis {
        let n = nodes.len() - 1;
        let dx: Vec<f64> = nodes.windows(2).map(|w| w[1] - w[0]).collect();
        let mut vol = vec![0.0; n + 1];
        let mut lo = vec![0.0; n + 1];
        let mut up = vec![0.0; n + 1];
        for i in 0..=n {
            let dm = if i > 0 { dx[i - 1] } else { 0.0 };
            let dp = if i < n { dx[i] } else { 0.0 };
            vol[i] = 0.5 * (dm + dp);
            if i > 0 {
                lo[i] = 1.0 / (dm * vol[i]);
            }
            if i < n {
                up[i] = 1.0 / (dp * vol[i]);
            }
        }
        let face = dx.iter().map(|d| 1.0 / d).collect();
        Axis {
            nodes,
            vol,
            lo,
            up,
            face,
        }
    }

    /// Node coordinates x_0 … x_n \[m\].
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }
    /// Number of cells n.
    pub fn cells(&self) -> usize {
        self.nodes.len() - 1
    }
    /// Dual-cell lengths V_i \[m\].
    pub fn volumes(&self) -> &[f64] {
        &self.vol
    }
    /// Lower stencil coefficients c_{i−1/2}/V_i \[1/m²\].
    pub fn lower(&self) -> &[f64] {
        &self.lo
    }
    /// Upper stencil coefficients c_{i+1/2}/V_i \[1/m²\].
    pub fn upper(&self) -> &[f64] {
        &self.up
    }
    /// Face coefficients c_{i+1/2} = 1/(x_{i+1} − x_i) \[1/m\].
    pub fn faces(&self) -> &[f64] {
        &self.face
    }
    /// Smallest cell \[m\].
    pub fn min_cell(&self) -> f64 {
        self.nodes
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
    }
}

/// Bisection for the map parameter giving first-cell fraction `f`.
fn solve_param(key: &str, s: &Spacing, f: f64, n: usize, pmax: f64) -> Result<f64> {
    let uniform = 1.0 / n as f64;
    let fmin = first_cell_fraction(s, pmax, n);
    if !(f.is_finite() && f > fmin && f <= uniform) {
        return Err(Error::invalid(
            &format!("{key}.first_cell"),
            f,
            &format!("a fraction of the length in ({fmin:e}, {uniform:e}] for {n} cells"),
        ));
    }
    let (mut a, mut b) = (0.0, pmax);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if first_cell_fraction(s, m.max(1e-300), n) > f {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}

/// The tensor-product grid: x across the thickness, y across the width, z along the length.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Across the thickness, \[−h, h\].
    pub x: Axis,
    /// Across the width, \[0, W\].
    pub y: Axis,
    /// Along the length, \[0, L\].
    pub z: Axis,
}

impl Grid {
    /// A grid on the box of `p` with the given spacing per axis.
    pub fn new(p: &Params, cells: [usize; 3], spacing: [Spacing; 3]) -> Result<Grid> {
        Ok(Grid {
            x: Axis::new("grid.x", -p.h, p.h, cells[0], spacing[0])?,
            y: Axis::new("grid.y", 0.0, p.w, cells[1], spacing[1])?,
            z: Axis::new("grid.z", 0.0, p.l, cells[2], spacing[2])?,
        })
    }

    /// The electrode-graded grid of the physical family: tanh toward both
    /// electrodes x = ±h with first cell `first_cell` \[m\] (a few nm resolves
    /// the 17 nm Debye layers of Table 1), uniform in y and z.
    pub fn electrode_graded(p: &Params, cells: [usize; 3], first_cell: f64) -> Result<Grid> {
        let x = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(first_cell),
        };
        Grid::new(p, cells, [x, Spacing::Uniform, Spacing::Uniform])
    }

    /// A uniform grid on the box of `p`.
    pub fn uniform(p: &Params, cells: [usize; 3]) -> Result<Grid> {
        Grid::new(p, cells, [Spacing::Uniform; 3])
    }

    /// Node counts (nx + 1, ny + 1, nz + 1): the shape of every field array.
    pub fn shape(&self) -> (usize, usize, usize) {
        (self.x.nodes.len(), self.y.nodes.len(), self.z.nodes.len())
    }

    /// Number of cells nx·ny·nz.
    pub fn cell_count(&self) -> usize {
        self.x.cells() * self.y.cells() * self.z.cells()
    }

    /// The three axes in order x, y, z.
    pub fn axes(&self) -> [&Axis; 3] {
        [&self.x, &self.y, &self.z]
    }

    /// Checks that the grid spans the box of `p` (relative tolerance 1e-12).
    pub fn check_box(&self, p: &Params) -> Result<()> {
        let want = [
            (-p.h, p.h, "grid.x"),
            (0.0, p.w, "grid.y"),
            (0.0, p.l, "grid.z"),
        ];
        for (ax, (lo, hi, key)) in self.axes().iter().zip(want) {
            let n = ax.nodes();
            let tol = 1e-12 * (hi - lo);
            if (n[0] - lo).abs() > tol || (n[n.len() - 1] - hi).abs() > tol {
                return Err(Error::invalid(
                    key,
                    format!("[{:e}, {:e}]", n[0], n[n.len() - 1]),
                    &format!("the box extent [{lo:e}, {hi:e}] of the parameters"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn axis_rejects_bad_input_with_key() {
        let e = Axis::new("grid.y", 0.0, 1.0, 2, Spacing::Uniform).unwrap_err();
        assert!(e.to_string().contains("grid.y.cells") && e.to_string().contains(">= 3"));
        let s = Spacing::Geometric {
            toward: Side::Low,
            stretch: Stretch::FirstCell(0.5),
        };
        let e = Axis::new("grid.z", 0.0, 1.0, 10, s).unwrap_err();
        assert!(e.to_string().contains("grid.z.first_cell"), "{e}");
        let e = Axis::new("grid.x", 1.0, 0.0, 10, Spacing::Uniform).unwrap_err();
        assert!(e.to_string().contains("grid.x.extent"), "{e}");
    }

    #[test]
    fn axis_first_cell_is_met_and_volumes_sum_to_length() {
        for toward in [Side::Low, Side::High] {
            for kind in 0..2 {
                let stretch = Stretch::FirstCell(1e-4);
                let s = if kind == 0 {
                    Spacing::Geometric { toward, stretch }
                } else {
                    Spacing::Tanh { toward, stretch }
                };
                let a = Axis::new("grid.z", 0.0, 2.0, 50, s).unwrap();
                let n = a.nodes();
                let first = if toward == Side::Low {
                    n[1] - n[0]
                } else {
                    n[50] - n[49]
                };
                assert!((first / 1e-4 - 1.0).abs() < 1e-9, "{s:?}: {first}");
                let total: f64 = a.volumes().iter().sum();
                assert_abs_diff_eq!(total, 2.0, epsilon = 1e-14);
            }
        }
    }
}
