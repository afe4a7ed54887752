//! Generalized eigendecomposition of a 1D conservative operator (fast
//! diagonalization `[Lynch1964]`), with a DST-I / DCT-I fast path on uniform axes.
//!
//! With M = diag(V) the dual-cell lengths, M·L is symmetric, so
//! L = S Λ S⁻¹ with S⁻¹ = Sᵀ M after normalising Sᵀ M S = I. On a graded axis
//! the symmetric problem M^{1/2} L M^{−1/2} = Q Λ Qᵀ is solved by nalgebra and
//! S = M^{−1/2} Q. On a uniform axis the eigenvectors are known:
//!
//! ```text
//! Dirichlet (m interior nodes):  S_rk = sin(π(r+1)(k+1)/(m+1)),  λ_k = −(4/Δ²) sin²(π(k+1)/(2(m+1)))
//! Neumann   (N nodes):           S_rk = cos(π r k/(N−1)),        λ_k = −(4/Δ²) sin²(π k/(2(N−1)))
//! ```
//!
//! so û = S⁻¹u is one DST-I (resp. DCT-I) of `rustdct`, O(N log N) per line.
//!
//! # References
//! - `[Lynch1964]` R. E. Lynch, J. R. Rice, D. H. Thomas, *Direct solution of
//!   partial difference equations by tensor product methods*, Numer. Math. 6 (1964).

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{DMatrix, SymmetricEigen};
use ndarray::linalg::general_mat_mul;
use ndarray::{Array2, ArrayViewMut2};
use rustdct::{Dct1, DctPlanner, Dst1};

use super::parity::{split_eigen, Parity};
use crate::mesh::Axis;
use crate::mesh::AxisBc;

/// Transform direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// û = S⁻¹ u.
    Forward,
    /// u = S û.
    Inverse,
}

#[derive(Clone)]
enum Fast {
    Dst1(Arc<dyn Dst1<f64>>),
    Dct1(Arc<dyn Dct1<f64>>),
}

impl std::fmt::Debug for Fast {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Fast::Dst1(_) => write!(f, "Dst1"),
            Fast::Dct1(_) => write!(f, "Dct1"),
        }
    }
}

/// Λ, S and S⁻¹ of one axis operator restricted to its unknowns.
#[derive(Debug, Clone)]
pub struct Eigen1d {
    /// Eigenvalues λ ≤ 0 \[1/m²\].
    pub values: Vec<f64>,
    /// S: column q is eigenvector q (u = S û).
    pub inverse: Array2<f64>,
    /// S⁻¹ = Sᵀ M (û = S⁻¹ u).
    pub forward: Array2<f64>,
    fast: Option<Fast>,
    parity: Option<Parity>,
}

/// Below this many cells a uniform axis is transformed by the even/odd half
/// GEMMs even when a DST/DCT applies: measured on 256×64×181 (y: 64 cells),
/// the GEMM path took 0.100 s per in-plane transform against 0.110 s with the
/// DST; the dense cost grows as m², the DST's as m log m, crossing near 100.
const FAST_MIN_CELLS: usize = 100;

fn smooth(mut n: usize) -> bool {
    for p in [2, 3, 5, 7] {
        while n % p == 0 {
            n /= p;
        }
    }
    n == 1
}

fn is_uniform(axis: &Axis) -> bool {
    let n = axis.nodes();
    let dx = (n[n.len() - 1] - n[0]) / (n.len() - 1) as f64;
    n.windows(2)
        .all(|w| ((w[1] - w[0]) / dx - 1.0).abs() < 1e-12)
}

impl Eigen1d {
    /// ```
    /// use ipmc3d::fd::{Axis, Spacing};
    /// use ipmc3d::linalg::{AxisBc, Eigen1d};
    /// let a = Axis::new("grid.y", 0.0, 1.0, 8, Spacing::Uniform).unwrap();
    /// let e = Eigen1d::new(&a, AxisBc::Dirichlet);
    /// // Smallest |λ| = (4/Δ²) sin²(π/16) with Δ = 1/8.
    /// let want = 256.0 * (std::f64::consts::PI / 16.0).sin().powi(2);
    /// assert!((e.values[0] + want).abs() < 1e-12);
    /// ```
    ///
    /// Decomposes the operator of `axis` with closure `bc`: the DST/DCT fast
    /// path when the axis is uniform, has at least `FAST_MIN_CELLS` cells and
    /// the FFT length behind the type-1 transform (2(m+1) resp. 2(N−1)) is
    /// 2·3·5·7-smooth; otherwise GEMMs (batched over all lines of a plane)
    /// with the analytic eigenvectors (uniform) or nalgebra's (graded), on
    /// half-length vectors when the axis is mirror-symmetric. rustdct's
    /// DST-I of prime-factor length 362 (z: 181 cells) took 0.173 s per
    /// in-plane transform of 256×64×181 against 0.101 s by GEMM.
    pub fn new(axis: &Axis, bc: AxisBc) -> Eigen1d {
        let fft_len = 2 * axis.cells();
        if !is_uniform(axis) {
            Eigen1d::dense(axis, bc)
        } else if smooth(fft_len) && axis.cells() >= FAST_MIN_CELLS {
            Eigen1d::uniform(axis, bc)
        } else if axis.cells() >= 2 {
            // Exact analytic eigenvectors, applied as even/odd half GEMMs.
            let mut e = Eigen1d::uniform(axis, bc);
            e.fast = None;
            e.with_parity()
        } else {
            Eigen1d::dense(axis, bc)
        }
    }

    fn uniform(axis: &Axis, bc: AxisBc) -> Eigen1d {
        let n = axis.cells();
        let dx = (axis.nodes()[n] - axis.nodes()[0]) / n as f64;
        let mut planner = DctPlanner::new();
        let (m, values, s, f, fast) = match bc {
            AxisBc::Dirichlet => {
                let m = n - 1;
                let arg = |r: usize, k: usize| PI * ((r + 1) * (k + 1)) as f64 / (m + 1) as f64;
                let vals = (0..m)
                    .map(|k| {
                        -4.0 / (dx * dx)
                            * (PI * (k + 1) as f64 / (2 * (m + 1)) as f64).sin().powi(2)
                    })
                    .collect();
                let s = Array2::from_shape_fn((m, m), |(r, k)| arg(r, k).sin());
                let f =
                    Array2::from_shape_fn((m, m), |(k, r)| 2.0 / (m + 1) as f64 * arg(r, k).sin());
                (m, vals, s, f, Fast::Dst1(planner.plan_dst1(m)))
            }
            AxisBc::Neumann => {
                let nn = n + 1;
                let w = |i: usize| if i == 0 || i == n { 0.5 } else { 1.0 };
                let arg = |r: usize, k: usize| PI * (r * k) as f64 / n as f64;
                let vals = (0..nn)
                    .map(|k| -4.0 / (dx * dx) * (PI * k as f64 / (2 * n) as f64).sin().powi(2))
                    .collect();
                let s = Array2::from_shape_fn((nn, nn), |(r, k)| arg(r, k).cos());
                let f = Array2::from_shape_fn((nn, nn), |(k, r)| {
                    2.0 / n as f64 * w(k) * w(r) * arg(r, k).cos()
                });
                (nn, vals, s, f, Fast::Dct1(planner.plan_dct1(nn)))
            }
        };
        debug_assert_eq!(s.nrows(), m);
        Eigen1d {
            values,
            inverse: s,
            forward: f,
            fast: Some(fast),
            parity: None,
        }
    }

    /// The dense generalized eigendecomposition (any grading).
    pub fn dense(axis: &Axis, bc: AxisBc) -> Eigen1d {
        let nodes = axis.nodes().len();
        let idx: Vec<usize> = bc.unknowns(nodes).collect();
        let m = idx.len();
        let (vol, lo, up, face) = (axis.volumes(), axis.lower(), axis.upper(), axis.faces());
        let mut b = DMatrix::<f64>::zeros(m, m);
        for (r, &i) in idx.iter().enumerate() {
            b[(r, r)] = -(lo[i] + up[i]);
            if r + 1 < m {
                let off = face[i] / (vol[i] * vol[i + 1]).sqrt();
                b[(r, r + 1)] = off;
                b[(r + 1, r)] = off;
            }
        }
        let sq: Vec<f64> = idx.iter().map(|&i| vol[i].sqrt()).collect();
        let n = axis.nodes();
        let mirror = (0..nodes).all(|i| {
            ((n[i] - n[0]) - (n[nodes - 1] - n[nodes - 1 - i])).abs()
                <= 1e-13 * (n[nodes - 1] - n[0])
        });
        let (vals, q) = if mirror {
            split_eigen(&b)
        } else {
            let eig = SymmetricEigen::new(b);
            (eig.eigenvalues.iter().copied().collect(), eig.eigenvectors)
        };
        let mut inverse = Array2::zeros((m, m));
        let mut forward = Array2::zeros((m, m));
        for r in 0..m {
            for c in 0..m {
                let v = q[(r, c)];
                inverse[[r, c]] = v / sq[r];
                forward[[c, r]] = v * sq[r];
            }
        }
        let e = Eigen1d {
            values: vals,
            inverse,
            forward,
            fast: None,
            parity: None,
        };
        e.with_parity()
    }

    /// Reorders the modes even-first and attaches the half-size products
    /// when every eigenvector has mirror parity.
    fn with_parity(self) -> Eigen1d {
        match Parity::detect(&self.values, &self.inverse, &self.forward) {
            Some((values, inverse, forward, parity)) => Eigen1d {
                values,
                inverse,
                forward,
                fast: None,
                parity: Some(parity),
            },
            None => self,
        }
    }

    /// out = p · Tᵀ for the transform T of direction `dir` (p: rows × m).
    #[cfg(test)]
    pub(crate) fn right_apply(&self, dir: Direction, p: ndarray::ArrayView2<f64>) -> Array2<f64> {
        let mut out = p.to_owned();
        self.apply_axis0(dir, out.view_mut().reversed_axes());
        out
    }

    /// Transforms every column of `q` (m × n, any strides) in place:
    /// q ← T q for the transform T of direction `dir` — per line by DST/DCT,
    /// or as GEMMs over all n lines at once (half-size when parity applies).
    pub(crate) fn apply_axis0(&self, dir: Direction, mut q: ArrayViewMut2<f64>) {
        if self.fast.is_some() {
            let mut t = q.t().as_standard_layout().into_owned();
            let mut scratch = Vec::new();
            for mut row in t.rows_mut() {
                if let Some(sl) = row.as_slice_mut() {
                    self.line(dir, sl, &mut scratch);
                }
            }
            q.assign(&t.t());
            return;
        }
        if let Some(par) = &self.parity {
            par.apply_axis0(dir, q);
            return;
        }
        let tmp = q.to_owned();
        general_mat_mul(1.0, self.matrix(dir), &tmp, 0.0, &mut q);
    }

    /// Whether lines are transformed by a DST/DCT rather than a dense product.
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }

    /// Transforms one contiguous line in place (fast path only; returns false
    /// when this axis has no fast path). `scratch` must be long enough.
    pub(crate) fn line(&self, dir: Direction, x: &mut [f64], scratch: &mut Vec<f64>) -> bool {
        let n = x.len();
        match &self.fast {
            None => return false,
            Some(Fast::Dst1(t)) => {
                // rustdct 0.7.1's `Dst1ConvertToFft` writes the odd extension
                // into the head of `scratch` but never its two zero entries
                // (FFT slots 0 and m + 1): it reads whatever the previous
                // line's FFT left there. That residue (the FFT of the
                // extension at those slots, ~1e-16 of the data) is fed back
                // and roughly doubles from line to line, so after a few
                // hundred lines of one plane the transform overflows (the NaN
                // of `peer_export --grid 8 384 384`). Zeroing the scratch per
                // line restores the documented contract (scratch contents do
                // not matter); DCT-I writes its whole buffer and needs nothing.
                scratch.clear();
                scratch.resize(t.get_scratch_len(), 0.0);
                t.process_dst1_with_scratch(x, scratch);
                if dir == Direction::Forward {
                    let c = 2.0 / (n + 1) as f64;
                    x.iter_mut().for_each(|v| *v *= c);
                }
            }
            Some(Fast::Dct1(t)) => {
                scratch.resize(t.get_scratch_len(), 0.0);
                if dir == Direction::Inverse {
                    x[0] *= 2.0;
                    x[n - 1] *= 2.0;
                }
                t.process_dct1_with_scratch(x, scratch);
                if dir == Direction::Forward {
                    let c = 2.0 / (n - 1) as f64;
                    x.iter_mut().for_each(|v| *v *= c);
                    x[0] *= 0.5;
                    x[n - 1] *= 0.5;
                }
            }
        }
        true
    }

    /// The dense matrix of direction `dir`.
    pub fn matrix(&self, dir: Direction) -> &Array2<f64> {
        match dir {
            Direction::Forward => &self.forward,
            Direction::Inverse => &self.inverse,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Spacing;

    #[test]
    fn eigen1d_parity_products_equal_dense() {
        use crate::mesh::{Side, Stretch};
        let sp = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(2.0),
        };
        for cells in [9, 10] {
            for bc in AxisBc::ALL {
                let a = Axis::new("grid.z", 0.0, 1.0, cells, sp).unwrap();
                let e = Eigen1d::dense(&a, bc);
                assert!(e.parity.is_some(), "symmetric axis must split");
                let m = e.values.len();
                let p = Array2::from_shape_fn((3, m), |(i, j)| ((i * 5 + j * 3) % 7) as f64 - 3.0);
                for dir in [Direction::Forward, Direction::Inverse] {
                    let got = e.right_apply(dir, p.view());
                    let want = p.dot(&e.matrix(dir).t());
                    let d = (&got - &want).iter().fold(0.0f64, |x, v| x.max(v.abs()));
                    assert!(d < 1e-12, "{cells} {bc:?} {dir:?}: {d}");
                }
            }
        }
        let g = Axis::new(
            "grid.z",
            0.0,
            1.0,
            9,
            Spacing::Geometric {
                toward: Side::Low,
                stretch: Stretch::Factor(1.2),
            },
        )
        .unwrap();
        assert!(Eigen1d::dense(&g, AxisBc::Dirichlet).parity.is_none());
    }

    #[test]
    fn eigen1d_fast_equals_dense_and_inverts() {
        for bc in AxisBc::ALL {
            // 105 cells: FFT length 210 = 2·3·5·7, above FAST_MIN_CELLS.
            let a = Axis::new("grid.y", 0.0, 2.0, 105, Spacing::Uniform).unwrap();
            let fast = Eigen1d::new(&a, bc);
            assert!(fast.is_fast(), "{bc:?}");
            let dense = Eigen1d::dense(&a, bc);
            let m = fast.values.len();
            let x: Vec<f64> = (0..m).map(|i| ((i * 7 + 3) % 5) as f64 - 2.0).collect();
            let mut scratch = vec![];
            for dir in [Direction::Forward, Direction::Inverse] {
                let mut y = x.clone();
                assert!(fast.line(dir, &mut y, &mut scratch));
                let want = fast.matrix(dir).dot(&ndarray::Array1::from(x.clone()));
                for (a, b) in y.iter().zip(want.iter()) {
                    assert!((a - b).abs() < 1e-12, "{bc:?} {dir:?}: {a} vs {b}");
                }
            }
            let id = fast.forward.dot(&fast.inverse);
            for ((r, c), v) in id.indexed_iter() {
                assert!((v - if r == c { 1.0 } else { 0.0 }).abs() < 1e-12, "{bc:?}");
            }
            let mut lv = fast.values.clone();
            let mut dv = dense.values.clone();
            lv.sort_by(f64::total_cmp);
            dv.sort_by(f64::total_cmp);
            for (a, b) in lv.iter().zip(&dv) {
                assert!(
                    (a - b).abs() < 1e-10 * b.abs().max(1.0),
                    "{bc:?}: {a} vs {b}"
                );
            }
        }
    }
}
