//! Ψ(x, y, z) of \[paper Eq (29)\], the polynomial the series U2 projects.
//!
//! ```text
//! Ψ = Υ1x + Υ2y + Υ3z + Υ4xy + Υ5xz + Υ6yz + Υ7xyz + Υ8
//!     + (γ1/2)x² + (γ2/2)y² + (γ3/2)·x·z²                    [paper Eq (29)]
//! ```
//!
//! Printed reading: the last term is (γ3/2)·x·z². Alternative: (γ3/2)·z²,
//! which continues the pattern (γ1/2)x², (γ2/2)y² of the two terms before it
//! ([`PsiReading::SymmetricGamma3`]). Ψ is held as a list of separable
//! monomials c·x^i·y^j·z^k, i, j, k ≤ 2, so every integral against Ξ is a
//! product of 1D moments ([`crate::model::basis::SineBasis::moment`]).

use crate::error::{Error, Result};

/// The two readings of the γ3 term of Eq (29).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum PsiReading {
    /// (γ3/2)·x·z², as printed.
    #[default]
    Printed,
    /// (γ3/2)·z², the pattern of the γ1 and γ2 terms.
    SymmetricGamma3,
}

impl PsiReading {
    /// Every reading.
    pub const ALL: [PsiReading; 2] = [PsiReading::Printed, PsiReading::SymmetricGamma3];

    /// Stable name for reports and scene files.
    pub fn name(self) -> &'static str {
        match self {
            PsiReading::Printed => "printed",
            PsiReading::SymmetricGamma3 => "symmetric_gamma3",
        }
    }
}

/// One separable term c·x^px·y^py·z^pz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monomial {
    /// Coefficient c \[V/m^(px+py+pz)\].
    pub coef: f64,
    /// Power of x (≤ 2).
    pub px: u8,
    /// Power of y (≤ 2).
    pub py: u8,
    /// Power of z (≤ 2).
    pub pz: u8,
}

impl Monomial {
    /// c·x^px·y^py·z^pz at a point.
    pub fn value(&self, x: f64, y: f64, z: f64) -> f64 {
        self.coef * x.powi(self.px as i32) * y.powi(self.py as i32) * z.powi(self.pz as i32)
    }
}

/// Ψ as a sum of monomials.
#[derive(Debug, Clone, PartialEq)]
pub struct Psi {
    terms: Vec<Monomial>,
}

impl Psi {
    /// Ψ of Eq (29) from Υ1..Υ8 and γ1..γ3 under a reading. Zero
    /// coefficients are dropped.
    ///
    /// ```
    /// use ipmc3d::model::psi::{Psi, PsiReading};
    /// let mut ups = [0.0; 8];
    /// ups[0] = 2.0; // Υ1 x
    /// let psi = Psi::from_constants(&ups, &[0.0, 0.0, 4.0], PsiReading::Printed);
    /// // 2·0.5 + (4/2)·0.5·3² = 10
    /// assert_eq!(psi.value(0.5, 7.0, 3.0), 10.0);
    /// ```
    pub fn from_constants(upsilon: &[f64; 8], gamma: &[f64; 3], reading: PsiReading) -> Self {
        let m = |coef, px, py, pz| Monomial { coef, px, py, pz };
        let u = upsilon;
        let g3 = match reading {
            PsiReading::Printed => m(0.5 * gamma[2], 1, 0, 2), // Eq (29), printed
            PsiReading::SymmetricGamma3 => m(0.5 * gamma[2], 0, 0, 2),
        };
        let terms = vec![
            m(u[0], 1, 0, 0),           // Eq (29) Υ1 x
            m(u[1], 0, 1, 0),           // Υ2 y
            m(u[2], 0, 0, 1),           // Υ3 z
            m(u[3], 1, 1, 0),           // Υ4 xy
            m(u[4], 1, 0, 1),           // Υ5 xz
            m(u[5], 0, 1, 1),           // Υ6 yz
            m(u[6], 1, 1, 1),           // Υ7 xyz
            m(u[7], 0, 0, 0),           // Υ8
            m(0.5 * gamma[0], 2, 0, 0), // γ1 x²/2
            m(0.5 * gamma[1], 0, 2, 0), // γ2 y²/2
            g3,
        ];
        Psi {
            terms: terms.into_iter().filter(|t| t.coef != 0.0).collect(),
        }
    }

    /// Ψ of Eq (29) from `Params::upsilon` and `Params::gamma`.
    pub fn from_params(p: &crate::params::Params, reading: PsiReading) -> Self {
        Self::from_constants(&p.upsilon, &p.gamma, reading)
    }

    /// Ψ from arbitrary monomials (powers ≤ 2, finite coefficients).
    pub fn from_terms(terms: Vec<Monomial>) -> Result<Self> {
        for (i, t) in terms.iter().enumerate() {
            if !t.coef.is_finite() {
                return Err(Error::invalid(
                    &format!("Psi term {i} coef"),
                    t.coef,
                    "finite",
                ));
            }
            let worst = t.px.max(t.py).max(t.pz);
            if worst > 2 {
                return Err(Error::invalid(
                    &format!("Psi term {i} power"),
                    worst,
                    "0 ..= 2",
                ));
            }
        }
        Ok(Psi { terms })
    }

    /// The monomials.
    pub fn terms(&self) -> &[Monomial] {
        &self.terms
    }

    /// Ψ(x, y, z) \[V\].
    pub fn value(&self, x: f64, y: f64, z: f64) -> f64 {
        self.terms.iter().map(|t| t.value(x, y, z)).sum()
    }

    /// The part odd in x (odd powers of x): the only part the x factors
    /// sin((m+1)πx/(2h)), all odd in x, can represent.
    pub fn odd_in_x(&self) -> Psi {
        Psi {
            terms: self
                .terms
                .iter()
                .copied()
                .filter(|t| t.px % 2 == 1)
                .collect(),
        }
    }

    /// The part even in x; it projects to zero on every X_m.
    pub fn even_in_x(&self) -> Psi {
        Psi {
            terms: self
                .terms
                .iter()
                .copied()
                .filter(|t| t.px % 2 == 0)
                .collect(),
        }
    }
}
