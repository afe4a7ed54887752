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
//! so û = S⁻¹u is one DST-I (resp. DCT-I), O(N log N) per line, done as one
//! complex FFT (rustfft) per *pair* of lines: the FFT of the odd (even)
//! extension of a real line is purely imaginary (real), so two lines packed as
//! real and imaginary part separate without post-processing (`pair_transform`).
//!
//! # References
//! - `[Lynch1964]` R. E. Lynch, J. R. Rice, D. H. Thomas, *Direct solution of
//!   partial difference equations by tensor product methods*, Numer. Math. 6 (1964).

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{DMatrix, SymmetricEigen};
use ndarray::linalg::general_mat_mul;
use ndarray::{Array2, ArrayViewMut2};
// rustdct's own `Dst1ConvertToFft` (0.7.1) reads two FFT slots it never
// writes from the caller's scratch (a residue that grew line to line into NaN on
// `peer_export --grid 8 384 384`); the type-1 transforms here are done on its re-exported rustfft.
use rustdct::num_complex::Complex;
use rustdct::rustfft::{Fft, FftPlanner};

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

/// Which type-1 transform diagonalises a uniform axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fast {
    /// Dirichlet: sines, DST-I.
    Dst1,
    /// Neumann: cosines, DCT-I.
    Dct1,
}

/// The complex FFT of the odd (DST-I) or even (DCT-I) extension, length
/// 2(m + 1) resp. 2(N − 1), through which `pair_transform` transforms two
/// real lines per FFT.
#[derive(Clone)]
struct PairFft(Arc<dyn Fft<f64>>);

impl std::fmt::Debug for PairFft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PairFft({})", self.0.len())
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
    pair: Option<PairFft>,
    parity: Option<Parity>,
}

/// Below this many cells a uniform axis is transformed by the even/odd half
/// GEMMs even when a DST/DCT applies. Measured (CPU time of one solve on one
/// thread, 256×64×180 graded stage, z on the paired-FFT DST): y = 64 cells
/// by GEMM 0.067 s, by the paired-FFT DST 0.076 s. The dense cost grows as
/// m², the FFT's as m log m; the GEMM kernel runs at ~40 GFlop/s on one core,
/// the FFT well below, so the crossing is near 100 cells.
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
    /// use ipmc3d::mesh::{Axis, Spacing};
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
    /// half-length vectors when the axis is mirror-symmetric. On the
    /// 256×64×n_z graded stage (CPU time per solve, one thread) n_z = 181
    /// (FFT length 362 = 2·181, dense) took 0.070 s and n_z = 180 (FFT 360,
    /// paired-FFT DST) 0.067 s: the fast length saves ~4 % there.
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
            e.pair = None;
            e.with_parity()
        } else {
            Eigen1d::dense(axis, bc)
        }
    }

    fn uniform(axis: &Axis, bc: AxisBc) -> Eigen1d {
        let n = axis.cells();
        let dx = (axis.nodes()[n] - axis.nodes()[0]) / n as f64;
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
                (m, vals, s, f, Fast::Dst1)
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
                (nn, vals, s, f, Fast::Dct1)
            }
        };
        debug_assert_eq!(s.nrows(), m);
        let pair = PairFft(FftPlanner::new().plan_fft_forward(2 * n));
        Eigen1d {
            values,
            inverse: s,
            forward: f,
            fast: Some(fast),
            pair: Some(pair),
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
            pair: None,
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
                pair: None,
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
        if let (Some(fast), Some(pair)) = (&self.fast, &self.pair) {
            pair_transform(*fast, &pair.0, dir, q);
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

    /// The number of even modes when lines are transformed by the two
    /// half-size products of the mirror-parity split (`None`: one dense
    /// product, or a DST/DCT) — for callers that replay the transform.
    pub(crate) fn parity_even_modes(&self) -> Option<usize> {
        self.parity.as_ref().map(Parity::even_modes)
    }

    /// The dense matrix of direction `dir`.
    pub fn matrix(&self, dir: Direction) -> &Array2<f64> {
        match dir {
            Direction::Forward => &self.forward,
            Direction::Inverse => &self.inverse,
        }
    }
}

/// DST-I / DCT-I of every column of `q` (m × n, any strides), two columns
/// per complex FFT, all pairs of `q` in one batched FFT call.
///
/// The type-1 transforms are FFTs of the extension y of a line x, odd for
/// the DST-I (y = \[0, x, 0, −x reversed\], length L = 2(m + 1)) and even
/// for the DCT-I (y = \[x, x(N−2..1) reversed\], L = 2(N − 1)). The FFT of
/// a real odd sequence is imaginary, Y_k = −2i Σ_n x_n sin(π(n+1)k/(m+1)),
/// and that of a real even one real, Y_k = 2(DCT-I x)_k. So the FFT of
/// z = y_a + i·y_b for two lines a, b separates without post-processing:
///
/// ```text
/// DST-I:  X_a,j = −Im Z_{j+1} / 2,   X_b,j = Re Z_{j+1} / 2
/// DCT-I:  X_a,k =  Re Z_k / 2,       X_b,k = Im Z_k / 2
/// ```
///
/// half the FFTs of one per line, and none of rustdct's per-line
/// copy-in/copy-out. The direction's normalisation is that of
/// the analytic S and S⁻¹ of [`Eigen1d::new`] (S⁻¹ = (2/L)·(the type-1 transform), with the DCT-I's
/// end weights).
fn pair_transform(fast: Fast, fft: &Arc<dyn Fft<f64>>, dir: Direction, mut q: ArrayViewMut2<f64>) {
    let (m, n) = q.dim();
    if m < 2 || n == 0 {
        // Fast axes have at least FAST_MIN_CELLS cells; nothing to do for
        // an empty batch.
        debug_assert!(n == 0, "pair_transform: {m} nodes per line");
        return;
    }
    let len = fft.len();
    let dst = fast == Fast::Dst1;
    // Lines as contiguous rows (a copy unless q's columns are contiguous).
    let lines = q.t().as_standard_layout().into_owned();
    let zero = Complex::new(0.0, 0.0);
    let mut buf = vec![zero; n.div_ceil(2) * len];
    for (p, chunk) in buf.chunks_exact_mut(len).enumerate() {
        let a = lines.row(2 * p);
        let b = (2 * p + 1 < n).then(|| lines.row(2 * p + 1));
        let a = a.as_slice().expect("standard layout");
        let b = b.as_ref().map(|b| b.as_slice().expect("standard layout"));
        let z = |r: usize| Complex::new(a[r], b.map_or(0.0, |b| b[r]));
        if dst {
            // y = [0, x, 0, −x reversed].
            for r in 0..m {
                let v = z(r);
                chunk[r + 1] = v;
                chunk[len - 1 - r] = -v;
            }
        } else {
            // y = [x, x(N−2..1) reversed]; the inverse DCT-I counts the end
            // samples twice (S = the cosines, the transform halves them).
            for (r, c) in chunk[..m].iter_mut().enumerate() {
                *c = z(r);
            }
            for r in 1..m - 1 {
                chunk[len - r] = chunk[r];
            }
            if dir == Direction::Inverse {
                chunk[0] *= 2.0;
                chunk[m - 1] *= 2.0;
            }
        }
    }
    let mut scratch = vec![zero; fft.get_inplace_scratch_len()];
    fft.process_with_scratch(&mut buf, &mut scratch);
    let scale = 0.5
        * match (dir, dst) {
            (Direction::Inverse, _) => 1.0,
            (Direction::Forward, true) => 2.0 / (m + 1) as f64,
            (Direction::Forward, false) => 2.0 / (m - 1) as f64,
        };
    let mut out = Array2::<f64>::zeros((n, m));
    for (p, chunk) in buf.chunks_exact(len).enumerate() {
        let (mut head, mut tail) = out
            .view_mut()
            .split_at(ndarray::Axis(0), (2 * p + 1).min(n));
        let mut a = head.row_mut(2 * p);
        if dst {
            for (o, z) in a.iter_mut().zip(&chunk[1..=m]) {
                *o = -z.im * scale;
            }
        } else {
            for (o, z) in a.iter_mut().zip(&chunk[..m]) {
                *o = z.re * scale;
            }
        }
        if 2 * p + 1 < n {
            let mut b = tail.row_mut(0);
            if dst {
                for (o, z) in b.iter_mut().zip(&chunk[1..=m]) {
                    *o = z.re * scale;
                }
            } else {
                for (o, z) in b.iter_mut().zip(&chunk[..m]) {
                    *o = z.im * scale;
                }
            }
        }
    }
    if !dst && dir == Direction::Forward {
        // Forward DCT-I: the end modes carry half weight (the w(k) of S⁻¹).
        out.column_mut(0).mapv_inplace(|v| 0.5 * v);
        out.column_mut(m - 1).mapv_inplace(|v| 0.5 * v);
    }
    q.assign(&out.t());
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
            // 1, 2 and 7 lines (an unpaired last line), as rows of p.
            for lines in [1, 2, 7] {
                let p = Array2::from_shape_fn((lines, m), |(i, j)| {
                    ((i * 5 + j * 7 + 3) % 11) as f64 - 5.0
                });
                for dir in [Direction::Forward, Direction::Inverse] {
                    let got = fast.right_apply(dir, p.view());
                    let want = p.dot(&fast.matrix(dir).t());
                    let d = (&got - &want).iter().fold(0.0f64, |x, v| x.max(v.abs()));
                    assert!(d < 1e-12, "{bc:?} {dir:?} {lines} lines: {d}");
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
