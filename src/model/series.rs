//! Evaluation of the triple sine series U2 \[paper Eq (22)\] and its analytic
//! derivatives, at a point and on tensor grids.
//!
//! ```text
//! U2 = Σ_{m,n,p=0}^{N−1} a_mnp X_m(x) Y_n(y) Z_p(z)                    [paper Eq (22)]
//! ∂x∇²U2 = U_xxx + U_xyy + U_xzz  (and y, z alike)                   [paper Eqs (43)–(45)]
//! ```
//!
//! The grid evaluator contracts one axis at a time,
//! `T1 = a ×_z Z`, `T2 = T1 ×_y Y`, `U = T2 ×_x X`, costing
//! O(N³G + N²G² + NG³) instead of the O(N³G³) of [`U2Series::grid_naive`].
//! Each quantity is one contraction of a weighted coefficient tensor with
//! 1D derivative tables; ∇² uses ∇²Ξ = −|k|²Ξ on the grid, while the point
//! evaluator sums the second partials from the tables, so the two check each
//! other.

use ndarray::{linalg::general_mat_mul, Array2, Array3, ArrayView2, Axis};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::model::basis::SineBasis;
use crate::model::coefficients::Coefficients;

/// Everything the later equations need from U2 at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesValue {
    /// U2 \[V\].
    pub value: f64,
    /// ∇U2 = (∂x, ∂y, ∂z) U2 \[V/m\].
    pub grad: [f64; 3],
    /// ∇²U2 = U_xx + U_yy + U_zz \[V/m²\].
    pub laplacian: f64,
    /// ∇(∇²U2): (U_xxx + U_xyy + U_xzz, …) \[V/m³\] \[paper Eqs (43)–(45)\].
    pub grad_laplacian: [f64; 3],
    /// The projected source S_N = Σ c_mnp Ξ \[V\]; ∇²U2 − K̂U2 = −K̂·S_N.
    pub source: f64,
    /// ∇²S_N = −Σ c_mnp |k|² Ξ \[V/m²\]: d·K̂·k1e^{−λt}·∇²S_N is the residual
    /// of Eq (16) the truncated series leaves
    /// ([`crate::model::face_limit`], [`crate::model::potential::Model::eq16_defect_grid`]).
    pub source_laplacian: f64,
}

/// A field the grid evaluator can produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SeriesQuantity {
    /// U2.
    Value,
    /// ∂U2/∂x.
    Dx,
    /// ∂U2/∂y.
    Dy,
    /// ∂U2/∂z.
    Dz,
    /// ∇²U2.
    Laplacian,
    /// ∂x∇²U2 \[paper Eq (43)\].
    DxLaplacian,
    /// ∂y∇²U2 \[paper Eq (44)\].
    DyLaplacian,
    /// ∂z∇²U2 \[paper Eq (45)\].
    DzLaplacian,
    /// S_N = Σ c_mnp Ξ.
    Source,
    /// ∇²S_N = −Σ c_mnp |k|² Ξ.
    SourceLaplacian,
}

impl SeriesQuantity {
    /// Every quantity.
    pub const ALL: [SeriesQuantity; 10] = [
        SeriesQuantity::Value,
        SeriesQuantity::Dx,
        SeriesQuantity::Dy,
        SeriesQuantity::Dz,
        SeriesQuantity::Laplacian,
        SeriesQuantity::DxLaplacian,
        SeriesQuantity::DyLaplacian,
        SeriesQuantity::DzLaplacian,
        SeriesQuantity::Source,
        SeriesQuantity::SourceLaplacian,
    ];

    /// Stable name for reports.
    pub fn name(self) -> &'static str {
        match self {
            SeriesQuantity::Value => "u2",
            SeriesQuantity::Dx => "u2_x",
            SeriesQuantity::Dy => "u2_y",
            SeriesQuantity::Dz => "u2_z",
            SeriesQuantity::Laplacian => "lap_u2",
            SeriesQuantity::DxLaplacian => "lap_u2_x",
            SeriesQuantity::DyLaplacian => "lap_u2_y",
            SeriesQuantity::DzLaplacian => "lap_u2_z",
            SeriesQuantity::Source => "source",
            SeriesQuantity::SourceLaplacian => "lap_source",
        }
    }

    /// Derivative order per axis, and whether the tensor is weighted by −|k|²
    /// (a Laplacian) or is c instead of a (the source).
    fn recipe(self) -> ([u8; 3], Weight) {
        use SeriesQuantity::*;
        match self {
            Value => ([0, 0, 0], Weight::A),
            Dx => ([1, 0, 0], Weight::A),
            Dy => ([0, 1, 0], Weight::A),
            Dz => ([0, 0, 1], Weight::A),
            Laplacian => ([0, 0, 0], Weight::LapA),
            DxLaplacian => ([1, 0, 0], Weight::LapA),
            DyLaplacian => ([0, 1, 0], Weight::LapA),
            DzLaplacian => ([0, 0, 1], Weight::LapA),
            Source => ([0, 0, 0], Weight::C),
            SourceLaplacian => ([0, 0, 0], Weight::LapC),
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Weight {
    A,
    LapA,
    C,
    LapC,
}

/// The series U2 of given coefficients, ready to evaluate.
#[derive(Debug, Clone)]
pub struct U2Series {
    coef: Coefficients,
    lap_a: Array3<f64>,
    lap_c: Array3<f64>,
}

fn check_finite(name: &str, s: &[f64]) -> Result<()> {
    match s.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::invalid(
            &format!("{name}[{i}]"),
            s[i],
            "a finite coordinate [m]",
        )),
        None => Ok(()),
    }
}

impl U2Series {
    /// Wraps coefficients (precomputes −|k|²·a_mnp and −|k|²·c_mnp).
    pub fn new(coef: Coefficients) -> Self {
        let [bx, by, bz] = coef.bases();
        let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
        let k2 = |m: usize, n: usize, p: usize| kx[m] * kx[m] + ky[n] * ky[n] + kz[p] * kz[p];
        let lap_a = Array3::from_shape_fn(coef.a().dim(), |(m, n, p)| {
            -k2(m, n, p) * coef.a()[[m, n, p]]
        });
        let lap_c = Array3::from_shape_fn(coef.c().dim(), |(m, n, p)| {
            -k2(m, n, p) * coef.c()[[m, n, p]]
        });
        U2Series { coef, lap_a, lap_c }
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &Coefficients {
        &self.coef
    }

    /// U2 and its derivatives at one point, from 1D tables of orders 0–3.
    /// O(N³). Coordinates must be finite.
    ///
    /// ```
    /// use ipmc3d::model::{coefficients::*, psi::*, series::U2Series};
    /// let psi = Psi::from_terms(vec![Monomial { coef: 1.0, px: 1, py: 0, pz: 0 }]).unwrap();
    /// let c = Coefficients::from_psi(1.0, 1.0, 1.0, 1, 1.0, &psi, CoefficientReading::Eq27).unwrap();
    /// let v = U2Series::new(c).point(0.0, 0.5, 0.5).unwrap();
    /// // sin(0) = 0 at x = 0; the x-derivative is a·(π/2) with a = K̂c/(k²+K̂)
    /// let pi = std::f64::consts::PI;
    /// let c0 = 8.0 / (pi * pi) * 16.0 / (pi * pi);
    /// let a0 = c0 / (pi * pi / 4.0 + 2.0 * pi * pi + 1.0);
    /// assert_eq!(v.value, 0.0);
    /// assert!((v.grad[0] - a0 * pi / 2.0).abs() < 1e-14);
    /// ```
    pub fn point(&self, x: f64, y: f64, z: f64) -> Result<SeriesValue> {
        check_finite("point", &[x, y, z])?;
        let [bx, by, bz] = self.coef.bases();
        let t = |b: &SineBasis, s: f64| -> [Vec<f64>; 4] {
            [0u8, 1, 2, 3].map(|o| (0..b.len()).map(|j| b.derivative(j, s, o)).collect())
        };
        let (tx, ty, tz) = (t(bx, x), t(by, y), t(bz, z));
        let (a, c) = (self.coef.a(), self.coef.c());
        let n = self.coef.harmonics();
        let mut v = SeriesValue {
            value: 0.0,
            grad: [0.0; 3],
            laplacian: 0.0,
            grad_laplacian: [0.0; 3],
            source: 0.0,
            source_laplacian: 0.0,
        };
        for m in 0..n {
            for q in 0..n {
                for p in 0..n {
                    let (am, cm) = (a[[m, q, p]], c[[m, q, p]]);
                    let f = |ox: usize, oy: usize, oz: usize| tx[ox][m] * ty[oy][q] * tz[oz][p];
                    v.value += am * f(0, 0, 0);
                    v.source += cm * f(0, 0, 0);
                    v.source_laplacian += cm * (f(2, 0, 0) + f(0, 2, 0) + f(0, 0, 2));
                    v.grad[0] += am * f(1, 0, 0);
                    v.grad[1] += am * f(0, 1, 0);
                    v.grad[2] += am * f(0, 0, 1);
                    v.laplacian += am * (f(2, 0, 0) + f(0, 2, 0) + f(0, 0, 2));
                    v.grad_laplacian[0] += am * (f(3, 0, 0) + f(1, 2, 0) + f(1, 0, 2)); // Eq (43)
                    v.grad_laplacian[1] += am * (f(2, 1, 0) + f(0, 3, 0) + f(0, 1, 2)); // Eq (44)
                    v.grad_laplacian[2] += am * (f(2, 0, 1) + f(0, 2, 1) + f(0, 0, 3));
                    // Eq (45)
                }
            }
        }
        Ok(v)
    }

    fn weights(&self, w: Weight) -> &Array3<f64> {
        match w {
            Weight::A => self.coef.a(),
            Weight::LapA => &self.lap_a,
            Weight::C => self.coef.c(),
            Weight::LapC => &self.lap_c,
        }
    }

    fn tables(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        orders: [u8; 3],
    ) -> Result<[Array2<f64>; 3]> {
        check_finite("xs", xs)?;
        check_finite("ys", ys)?;
        check_finite("zs", zs)?;
        let [bx, by, bz] = self.coef.bases();
        Ok([
            bx.table(xs, orders[0]),
            by.table(ys, orders[1]),
            bz.table(zs, orders[2]),
        ])
    }

    /// A quantity on the tensor grid xs × ys × zs (any 1D coordinates, e.g.
    /// graded), shape (len xs, len ys, len zs), by three rayon-parallel
    /// contractions.
    ///
    /// ```
    /// use ipmc3d::model::{coefficients::*, psi::*, series::*};
    /// let psi = Psi::from_terms(vec![Monomial { coef: 1.0, px: 1, py: 0, pz: 0 }]).unwrap();
    /// let c = Coefficients::from_psi(1.0, 1.0, 1.0, 3, 1.0, &psi, CoefficientReading::Eq27).unwrap();
    /// let s = U2Series::new(c);
    /// let g = s.grid(&[0.3], &[0.2, 0.6], &[0.5], SeriesQuantity::Value).unwrap();
    /// let p = s.point(0.3, 0.6, 0.5).unwrap();
    /// assert!((g[[0, 1, 0]] - p.value).abs() < 1e-15);
    /// ```
    pub fn grid(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        q: SeriesQuantity,
    ) -> Result<Array3<f64>> {
        let (orders, w) = q.recipe();
        let [tx, ty, tz] = self.tables(xs, ys, zs, orders)?;
        contract(&tx, &ty, &tz, self.weights(w))
    }

    /// ∂^(ox+oy+oz)U2/∂x^ox∂y^oy∂z^oz on a tensor grid, `orders = [ox, oy, oz]`.
    ///
    /// ```
    /// use ipmc3d::model::{coefficients::*, psi::*, series::*};
    /// let psi = Psi::from_terms(vec![Monomial { coef: 1.0, px: 1, py: 1, pz: 0 }]).unwrap();
    /// let c = Coefficients::from_psi(1.0, 1.0, 1.0, 4, 1.0, &psi, CoefficientReading::Eq27).unwrap();
    /// let s = U2Series::new(c);
    /// let uxy = s.grid_partial(&[0.1], &[0.2], &[0.3], [1, 1, 0]).unwrap();
    /// // U_xyy + U_xzz + U_xxx = ∂x∇²U2
    /// let sum: f64 = [[3, 0, 0], [1, 2, 0], [1, 0, 2]]
    ///     .iter()
    ///     .map(|o| s.grid_partial(&[0.1], &[0.2], &[0.3], *o).unwrap()[[0, 0, 0]])
    ///     .sum();
    /// let p = s.point(0.1, 0.2, 0.3).unwrap();
    /// assert!((sum - p.grad_laplacian[0]).abs() < 1e-12 * p.grad_laplacian[0].abs());
    /// assert!(uxy[[0, 0, 0]].is_finite());
    /// ```
    pub fn grid_partial(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        orders: [u8; 3],
    ) -> Result<Array3<f64>> {
        let [tx, ty, tz] = self.tables(xs, ys, zs, orders)?;
        contract(&tx, &ty, &tz, self.coef.a())
    }

    /// The same as [`U2Series::grid`] by the direct O(N³·G³) sum at every
    /// grid point. Reference and benchmark only: never use it for real grids.
    ///
    /// ```
    /// use ipmc3d::model::{coefficients::*, psi::*, series::*};
    /// let psi = Psi::from_terms(vec![Monomial { coef: 2.0, px: 1, py: 0, pz: 1 }]).unwrap();
    /// let c = Coefficients::from_psi(1.0, 2.0, 3.0, 3, 5.0, &psi, CoefficientReading::Eq27).unwrap();
    /// let s = U2Series::new(c);
    /// let (xs, ys, zs) = ([-0.4, 0.7], [0.5, 1.5], [1.0]);
    /// let fast = s.grid(&xs, &ys, &zs, SeriesQuantity::Dz).unwrap();
    /// let slow = s.grid_naive(&xs, &ys, &zs, SeriesQuantity::Dz).unwrap();
    /// assert!((fast[[1, 0, 0]] - slow[[1, 0, 0]]).abs() < 1e-14);
    /// ```
    pub fn grid_naive(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        q: SeriesQuantity,
    ) -> Result<Array3<f64>> {
        let (orders, w) = q.recipe();
        let [tx, ty, tz] = self.tables(xs, ys, zs, orders)?;
        let wt = self.weights(w);
        let n = self.coef.harmonics();
        let mut out = Array3::<f64>::zeros((xs.len(), ys.len(), zs.len()));
        out.axis_iter_mut(Axis(0))
            .into_par_iter()
            .enumerate()
            .for_each(|(i, mut slab)| {
                for ((j, l), v) in slab.indexed_iter_mut() {
                    let mut sum = 0.0;
                    for m in 0..n {
                        for q in 0..n {
                            for p in 0..n {
                                sum += wt[[m, q, p]] * tx[[i, m]] * ty[[j, q]] * tz[[l, p]];
                            }
                        }
                    }
                    *v = sum;
                }
            });
        Ok(out)
    }
}

/// Columns per parallel task of a matrix product (keeps tasks ≥ ~32 kB).
const CHUNK: usize = 64;

/// out = lhs · rhs, parallel over column blocks of rhs/out.
fn par_mat_mul(
    lhs: &ArrayView2<f64>,
    rhs: &ArrayView2<f64>,
    out: &mut ndarray::ArrayViewMut2<f64>,
) {
    out.axis_chunks_iter_mut(Axis(1), CHUNK)
        .into_par_iter()
        .zip(rhs.axis_chunks_iter(Axis(1), CHUNK).into_par_iter())
        .for_each(|(mut o, r)| general_mat_mul(1.0, lhs, &r, 0.0, &mut o));
}

/// U\[i,j,l\] = Σ_m X\[i,m\] Σ_n Y\[j,n\] Σ_p Z\[l,p\] w\[m,n,p\], axis by axis.
fn contract(
    tx: &Array2<f64>,
    ty: &Array2<f64>,
    tz: &Array2<f64>,
    w: &Array3<f64>,
) -> Result<Array3<f64>> {
    let n = w.dim().0;
    let (gx, gy, gz) = (tx.nrows(), ty.nrows(), tz.nrows());
    // T1[(m,n), l] = Σ_p w[(m,n), p] Z[l, p]          O(N³G)
    let w2 = w
        .view()
        .into_shape_with_order((n * n, n))
        .map_err(shape_error)?;
    let mut t1 = Array2::<f64>::zeros((n * n, gz));
    par_mat_mul(&w2, &tz.t(), &mut t1.view_mut());
    // T2[m, j, l] = Σ_n Y[j, n] T1[m, n, l]           O(N²G²)
    let t1 = t1.into_shape_with_order((n, n, gz)).map_err(shape_error)?;
    let mut t2 = Array3::<f64>::zeros((n, gy, gz));
    t2.axis_iter_mut(Axis(0))
        .into_par_iter()
        .zip(t1.axis_iter(Axis(0)).into_par_iter())
        .for_each(|(mut o, s)| general_mat_mul(1.0, ty, &s, 0.0, &mut o));
    // U[i, (j,l)] = Σ_m X[i, m] T2[m, (j,l)]          O(NG³)
    let t2 = t2
        .into_shape_with_order((n, gy * gz))
        .map_err(shape_error)?;
    let mut u = Array2::<f64>::zeros((gx, gy * gz));
    par_mat_mul(&tx.view(), &t2.view(), &mut u.view_mut());
    u.into_shape_with_order((gx, gy, gz)).map_err(shape_error)
}

/// Reshapes of freshly allocated standard-layout arrays cannot fail; if one
/// ever does, it is reported, not panicked on.
fn shape_error(e: ndarray::ShapeError) -> Error {
    Error::Unsupported {
        what: "series contraction reshape".into(),
        value: 0.0,
        allowed: e.to_string(),
    }
}
