//! The coefficients a_mnp of U2 \[paper Eq (27)–(28)\], in closed form.
//!
//! ```text
//! a_mnp = (8K̂/(2hWL)) ∫∫∫ Ψ·Ξ dx dy dz / (kx_m² + ky_n² + kz_p² + K̂)    [paper Eq (27)]
//! ```
//!
//! Written as a_mnp = K̂·c_mnp/(k² + K̂), U2 solves ∇²U2 − K̂U2 = −K̂·S_N
//! exactly, with S_N = Σ c_mnp Ξ. Eq (27) takes c_mnp = (8/(2hWL))∫ΨΞ, which
//! is the L² projection of Ψ only if the basis is orthogonal. The y and z
//! factors are; the x factors sin((m+1)πx/(2h)) on \[−h, h\] are not
//! ([`crate::model::basis::gram_matrix`]). Printed reading:
//! [`CoefficientReading::Eq27`]. Alternative: the true L² projection in x,
//! G·c = b per (n, p) ([`CoefficientReading::GramProjection`]) — the tests in
//! `tests/series_projection.rs` measure which one makes S_N → Ψ.
//!
//! Every integral is a product of 1D closed-form moments (no quadrature).
//! Since Ψ is a sum of separable monomials, the x solve is done once per
//! power of x (≤ 3 right-hand sides), which equals solving per (n, p).
//!
//! # References
//!
//! - `[Adcock2014]` B. Adcock, D. Huybrechs, J. Martín-Vaquero, *On the
//!   numerical stability of Fourier extensions*, Found. Comput. Math. 14
//!   (2014) 635–687: sin(jπx/(2h)) on \[−h, h\] is a Fourier-extension frame,
//!   its Gram matrix is exponentially ill-conditioned, and a truncated
//!   eigen/SVD solve still gives accurate approximations.

use nalgebra::{Cholesky, DMatrix, DVector, SymmetricEigen};
use ndarray::Array3;

use crate::error::{Error, Result};
use crate::model::basis::{gram_matrix, SineBasis};
use crate::model::psi::{Psi, PsiReading};
use crate::params::{Derived, Params, MAX_HARMONICS};

/// How c_mnp is obtained from the moments b_mnp = ∫ΨΞ.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum CoefficientReading {
    /// c = (8/(2hWL))·b, as printed in Eq (27) (diagonal normalisation).
    #[default]
    Eq27,
    /// True L² projection: G·c = b in x per (n, p), diagonal in y and z.
    GramProjection,
    /// Eq (27) as printed on the complete orthogonal x-basis
    /// sin((m+1)π(x + h)/(2h)) ([`SineBasis::x_complete`]): the diagonal
    /// normalisation 1/h is then the exact L² projection and S_N → Ψ.
    CompleteSine,
}

impl CoefficientReading {
    /// Every reading.
    pub const ALL: [CoefficientReading; 3] = [
        CoefficientReading::Eq27,
        CoefficientReading::GramProjection,
        CoefficientReading::CompleteSine,
    ];

    /// The readings on the paper's x-basis sin((m+1)πx/(2h)), every
    /// function odd in x (S_N can reach only Ψ_odd).
    pub const ODD_X_BASIS: [CoefficientReading; 2] =
        [CoefficientReading::Eq27, CoefficientReading::GramProjection];

    /// Stable name for reports and scene files.
    pub fn name(self) -> &'static str {
        match self {
            CoefficientReading::Eq27 => "eq27",
            CoefficientReading::GramProjection => "gram_projection",
            CoefficientReading::CompleteSine => "complete_sine",
        }
    }
}

/// Condition numbers up to this are solved by Cholesky; above it the
/// truncated eigen solve is used.
pub(crate) const CHOLESKY_MAX_CONDITION: f64 = 1e10;

/// Eigenvalues below this fraction of the largest are dropped by the
/// truncated eigen solve (≈ 100 ε: below it they are rounding noise).
pub(crate) const EIGEN_CUTOFF: f64 = 1e-14;

/// How the x Gram system was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GramSolve {
    /// Not solved: the Eq (27) diagonal normalisation 1/h.
    Diagonal,
    /// Cholesky factorisation (condition ≤ 10¹⁰, `CHOLESKY_MAX_CONDITION`).
    Cholesky,
    /// Truncated symmetric eigen solve keeping `kept` of the N modes
    /// (eigenvalue > 10⁻¹⁴·λmax, `EIGEN_CUTOFF`) \[Adcock2014\].
    TruncatedEigen {
        /// Modes kept.
        kept: usize,
    },
}

/// a_mnp and c_mnp of U2, with the bases they belong to.
#[derive(Debug, Clone)]
pub struct Coefficients {
    bx: SineBasis,
    by: SineBasis,
    bz: SineBasis,
    k_hat: f64,
    reading: CoefficientReading,
    c: Array3<f64>,
    a: Array3<f64>,
    x_proj: [Vec<f64>; 3],
    gram_condition: f64,
    solve: GramSolve,
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, v, "finite and > 0"))
    }
}

/// λmax/λmin of a symmetric positive matrix, λmin floored at ε·λmax (so at
/// most 1/ε ≈ 4.5e15; eigenvalues below that are rounding noise).
fn condition_of(eig: &SymmetricEigen<f64, nalgebra::Dyn>) -> f64 {
    let max = eig.eigenvalues.max();
    let min = eig.eigenvalues.min().max(max * f64::EPSILON);
    max / min
}

impl Coefficients {
    /// Coefficients from validated parameters: h, W, L, `harmonics`, Υ, γ
    /// and K̂ = `Derived::k_hat`.
    ///
    /// ```
    /// use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
    /// use ipmc3d::model::psi::PsiReading;
    /// use ipmc3d::params::Params;
    /// let mut p = Params { harmonics: 2, ..Params::default() };
    /// p.upsilon[0] = 1.0; // Ψ = x
    /// let d = p.derived().unwrap();
    /// let c = Coefficients::new(&p, &d, CoefficientReading::Eq27, PsiReading::Printed).unwrap();
    /// // c_000 = (1/h)∫x sin(πx/2h)dx · (2/W)∫sin(πy/W)dy · (2/L)∫sin(πz/L)dz
    /// //       = (8h/π²)·(4/π)·(4/π)
    /// let pi = std::f64::consts::PI;
    /// let want = 8.0 * p.h / (pi * pi) * 16.0 / (pi * pi);
    /// assert!((c.c()[[0, 0, 0]] / want - 1.0).abs() < 1e-14);
    /// ```
    pub fn new(
        p: &Params,
        d: &Derived,
        reading: CoefficientReading,
        psi_reading: PsiReading,
    ) -> Result<Self> {
        let psi = Psi::from_params(p, psi_reading);
        Self::from_psi(p.h, p.w, p.l, p.harmonics, d.k_hat, &psi, reading)
    }

    /// Coefficients for any Ψ on the box \[−h, h\]×\[0, W\]×\[0, L\] with N
    /// harmonics per axis and separation constant K̂ \[1/m²\].
    ///
    /// ```
    /// use ipmc3d::model::coefficients::{CoefficientReading, Coefficients, GramSolve};
    /// use ipmc3d::model::psi::{Monomial, Psi};
    /// let psi = Psi::from_terms(vec![Monomial { coef: 1.0, px: 1, py: 0, pz: 0 }]).unwrap();
    /// let c = Coefficients::from_psi(1.0, 1.0, 1.0, 4, 1.0, &psi, CoefficientReading::GramProjection)
    ///     .unwrap();
    /// assert_eq!(c.gram_solve(), GramSolve::Cholesky);
    /// assert!((c.gram_condition() / 4.0849e3 - 1.0).abs() < 1e-3); // cond(G), N = 4
    /// ```
    pub fn from_psi(
        h: f64,
        w: f64,
        l: f64,
        n: usize,
        k_hat: f64,
        psi: &Psi,
        reading: CoefficientReading,
    ) -> Result<Self> {
        positive("h", h)?;
        positive("W", w)?;
        positive("L", l)?;
        positive("K_hat", k_hat)?;
        if n == 0 || n > MAX_HARMONICS {
            return Err(Error::invalid(
                "harmonics",
                n,
                &format!("1 ..= {MAX_HARMONICS}"),
            ));
        }
        let bx = match reading {
            CoefficientReading::CompleteSine => SineBasis::x_complete(h, n),
            _ => SineBasis::x(h, n),
        };
        let (by, bz) = (SineBasis::y(w, n), SineBasis::z(l, n));
        let moments = |b: &SineBasis| -> [Vec<f64>; 3] {
            // powers ≤ 2 always have a closed form
            [0u8, 1, 2].map(|i| b.moments(i).unwrap_or_default())
        };
        let (mx, my, mz) = (moments(&bx), moments(&by), moments(&bz));

        let gram = gram_matrix(&bx);
        let eig = SymmetricEigen::new(gram.clone());
        let gram_condition = condition_of(&eig);
        let (x_proj, solve) = match reading {
            CoefficientReading::Eq27 | CoefficientReading::CompleteSine => (
                mx.map(|v| v.iter().map(|b| b / h).collect()),
                GramSolve::Diagonal,
            ),
            CoefficientReading::GramProjection => solve_gram(&gram, &eig, gram_condition, &mx),
        };

        let (wy, wz) = (2.0 / w, 2.0 / l); // (2/W)·(2/L)·(1/h) = 8/(2hWL), Eq (27)
        let mut c = Array3::<f64>::zeros((n, n, n));
        for t in psi.terms() {
            let (cx, cy, cz) = (
                &x_proj[t.px as usize],
                &my[t.py as usize],
                &mz[t.pz as usize],
            );
            for ((m, nn, pp), v) in c.indexed_iter_mut() {
                *v += t.coef * cx[m] * (wy * cy[nn]) * (wz * cz[pp]);
            }
        }
        let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
        let a = Array3::from_shape_fn((n, n, n), |(m, nn, pp)| {
            let k2 = kx[m] * kx[m] + ky[nn] * ky[nn] + kz[pp] * kz[pp];
            k_hat * c[[m, nn, pp]] / (k2 + k_hat) // Eq (27)
        });
        for (name, arr) in [("c_mnp", &c), ("a_mnp", &a)] {
            if let Some(v) = arr.iter().find(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    stage: "model::coefficients".into(),
                    quantity: name.into(),
                    value: *v,
                });
            }
        }
        Ok(Coefficients {
            bx,
            by,
            bz,
            k_hat,
            reading,
            c,
            a,
            x_proj,
            gram_condition,
            solve,
        })
    }

    /// a_mnp, shape (N, N, N) \[V\] \[paper Eq (27)\].
    pub fn a(&self) -> &Array3<f64> {
        &self.a
    }

    /// c_mnp of the projected source S_N = Σ c_mnp Ξ \[V\].
    pub fn c(&self) -> &Array3<f64> {
        &self.c
    }

    /// Harmonics per axis N.
    pub fn harmonics(&self) -> usize {
        self.bx.len()
    }

    /// K̂ \[1/m²\].
    pub fn k_hat(&self) -> f64 {
        self.k_hat
    }

    /// The reading used.
    pub fn reading(&self) -> CoefficientReading {
        self.reading
    }

    /// The x, y, z bases.
    pub fn bases(&self) -> [&SineBasis; 3] {
        [&self.bx, &self.by, &self.bz]
    }

    /// The x coefficients of the monomial x^power (power ≤ 2) under this
    /// reading: S^x = Σ_m x_projection\[m\]·X_m approximates x^power.
    pub fn x_projection(&self, power: u8) -> Option<&[f64]> {
        self.x_proj.get(power as usize).map(|v| v.as_slice())
    }

    /// Condition number of the x Gram matrix (2-norm, floored at 1/ε).
    pub fn gram_condition(&self) -> f64 {
        self.gram_condition
    }

    /// How the x system was solved.
    pub fn gram_solve(&self) -> GramSolve {
        self.solve
    }
}

/// G·c = b for each x-moment vector: Cholesky when well conditioned, else a
/// truncated eigen solve \[Adcock2014\].
fn solve_gram(
    gram: &DMatrix<f64>,
    eig: &SymmetricEigen<f64, nalgebra::Dyn>,
    condition: f64,
    rhs: &[Vec<f64>; 3],
) -> ([Vec<f64>; 3], GramSolve) {
    if condition <= CHOLESKY_MAX_CONDITION {
        if let Some(ch) = Cholesky::new(gram.clone()) {
            let sol = rhs
                .clone()
                .map(|b| ch.solve(&DVector::from_vec(b)).iter().copied().collect());
            return (sol, GramSolve::Cholesky);
        }
    }
    let max = eig.eigenvalues.max();
    let keep: Vec<usize> = (0..eig.eigenvalues.len())
        .filter(|&i| eig.eigenvalues[i] > EIGEN_CUTOFF * max)
        .collect();
    let sol = rhs.clone().map(|b| {
        let b = DVector::from_vec(b);
        let mut x = DVector::zeros(b.len());
        for &i in &keep {
            let v = eig.eigenvectors.column(i);
            x += v * (v.dot(&b) / eig.eigenvalues[i]);
        }
        x.iter().copied().collect()
    });
    (sol, GramSolve::TruncatedEigen { kept: keep.len() })
}
