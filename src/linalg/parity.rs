//! Even/odd (mirror-parity) split of the 1D eigenproblem of a
//! mirror-symmetric axis: exact-parity eigenvectors and half-size transforms.

use nalgebra::{DMatrix, SymmetricEigen};
use ndarray::linalg::general_mat_mul;
use ndarray::{s, Array2, ArrayViewMut2, ShapeBuilder};

use super::Direction;

/// Even/odd split of the eigenvectors of a mirror-symmetric axis: modes are
/// ordered even first, and each dense product is done on half-length vectors
/// (half the flops).
#[derive(Debug, Clone)]
pub(super) struct Parity {
    ne: usize,
    /// Forward, even modes × first ⌈m/2⌉ nodes.
    fe: Array2<f64>,
    /// Forward, odd modes × first ⌊m/2⌋ nodes.
    fo: Array2<f64>,
    /// Inverse, first ⌈m/2⌉ nodes × even modes.
    se: Array2<f64>,
    /// Inverse, first ⌊m/2⌋ nodes × odd modes.
    so: Array2<f64>,
}

/// Eigenpairs of a symmetric, persymmetric matrix from its even and odd
/// halves, so that every eigenvector has exact mirror parity (nearly
/// degenerate pairs — one mode in each end layer of a stretched axis —
/// would otherwise come out mixed). Even vectors first.
pub(super) fn split_eigen(b: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let m = b.nrows();
    let (h, hc) = (m / 2, m.div_ceil(2));
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    let mut qe = DMatrix::<f64>::zeros(m, hc);
    let mut qo = DMatrix::<f64>::zeros(m, h);
    for r in 0..h {
        qe[(r, r)] = r2;
        qe[(m - 1 - r, r)] = r2;
        qo[(r, r)] = r2;
        qo[(m - 1 - r, r)] = -r2;
    }
    if hc > h {
        qe[(h, h)] = 1.0;
    }
    let mut vals = Vec::with_capacity(m);
    let mut q = DMatrix::<f64>::zeros(m, m);
    let mut col = 0;
    for basis in [qe, qo] {
        let bb = basis.transpose() * b * &basis;
        let bb = (&bb + bb.transpose()) * 0.5;
        let eig = SymmetricEigen::new(bb);
        let full = &basis * &eig.eigenvectors;
        for c in 0..full.ncols() {
            q.set_column(col, &full.column(c));
            vals.push(eig.eigenvalues[c]);
            col += 1;
        }
    }
    (vals, q)
}

/// (values, S, S⁻¹, parity) with the modes reordered even-first.
type Reordered = (Vec<f64>, Array2<f64>, Array2<f64>, Parity);

impl Parity {
    /// Detects mirror parity of every eigenvector (columns of `inverse`);
    /// `None` when one has none (asymmetric axis).
    pub(super) fn detect(
        values: &[f64],
        inverse: &Array2<f64>,
        forward: &Array2<f64>,
    ) -> Option<Reordered> {
        let m = values.len();
        let s = inverse;
        let mut even = vec![];
        let mut odd = vec![];
        for k in 0..m {
            let big = (0..m).fold(0.0f64, |a, r| a.max(s[[r, k]].abs()));
            let dev = |sg: f64| {
                (0..m).fold(0.0f64, |a, r| {
                    a.max((s[[r, k]] - sg * s[[m - 1 - r, k]]).abs())
                })
            };
            if dev(1.0) <= 1e-11 * big {
                even.push(k);
            } else if dev(-1.0) <= 1e-11 * big {
                odd.push(k);
            } else {
                return None;
            }
        }
        let (h, hc) = (m / 2, m.div_ceil(2));
        if even.len() != hc || odd.len() != h {
            return None;
        }
        let order: Vec<usize> = even.iter().chain(&odd).copied().collect();
        let vals = order.iter().map(|&k| values[k]).collect();
        let inv = Array2::from_shape_fn((m, m), |(r, q)| s[[r, order[q]]]);
        let fwd = Array2::from_shape_fn((m, m), |(q, r)| forward[[order[q], r]]);
        let ne = even.len();
        let parity = Parity {
            ne,
            fe: Array2::from_shape_fn((ne, hc), |(q, r)| fwd[[q, r]]),
            fo: Array2::from_shape_fn((m - ne, h), |(q, r)| fwd[[ne + q, r]]),
            se: Array2::from_shape_fn((hc, ne), |(r, q)| inv[[r, q]]),
            so: Array2::from_shape_fn((h, m - ne), |(r, q)| inv[[r, ne + q]]),
        };
        Some((vals, inv, fwd, parity))
    }

    /// The number of even modes (ordered first).
    pub(super) fn even_modes(&self) -> usize {
        self.ne
    }

    /// Transforms every column of `q` (m × n, any strides) in place: two
    /// half-size GEMMs (BLAS-3 over all n vectors at once) plus the even/odd
    /// folds. Temporaries follow the memory order of `q`.
    pub(super) fn apply_axis0(&self, dir: Direction, mut q: ArrayViewMut2<f64>) {
        let (m, n) = q.dim();
        let (h, hc, ne) = (m / 2, m.div_ceil(2), self.ne);
        let f_order = q.strides()[0].unsigned_abs() < q.strides()[1].unsigned_abs();
        let alloc = |rows: usize| {
            if f_order {
                Array2::<f64>::zeros((rows, n).f())
            } else {
                Array2::<f64>::zeros((rows, n))
            }
        };
        match dir {
            Direction::Forward => {
                // u_s = u_r + u_{m−1−r} (centre once), u_a = u_r − u_{m−1−r}.
                let mut us = alloc(hc);
                let mut ua = alloc(h);
                {
                    let top = q.slice(s![..h, ..]);
                    let bot = q.slice(s![m - h..;-1, ..]);
                    ndarray::Zip::from(us.slice_mut(s![..h, ..]))
                        .and(&mut ua)
                        .and(top)
                        .and(bot)
                        .for_each(|s, a, &t, &b| {
                            *s = t + b;
                            *a = t - b;
                        });
                    if hc > h {
                        us.row_mut(h).assign(&q.row(h));
                    }
                }
                general_mat_mul(1.0, &self.fe, &us, 0.0, &mut q.slice_mut(s![..ne, ..]));
                general_mat_mul(1.0, &self.fo, &ua, 0.0, &mut q.slice_mut(s![ne.., ..]));
            }
            Direction::Inverse => {
                let mut e = alloc(hc);
                let mut o = alloc(h);
                general_mat_mul(1.0, &self.se, &q.slice(s![..ne, ..]), 0.0, &mut e);
                general_mat_mul(1.0, &self.so, &q.slice(s![ne.., ..]), 0.0, &mut o);
                ndarray::Zip::from(q.slice_mut(s![..h, ..]))
                    .and(e.slice(s![..h, ..]))
                    .and(&o)
                    .for_each(|t, &ev, &ov| *t = ev + ov);
                ndarray::Zip::from(q.slice_mut(s![m - h..;-1, ..]))
                    .and(e.slice(s![..h, ..]))
                    .and(&o)
                    .for_each(|b, &ev, &ov| *b = ev - ov);
                if hc > h {
                    q.row_mut(h).assign(&e.row(h));
                }
            }
        }
    }
}
