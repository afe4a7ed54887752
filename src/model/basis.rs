//! The 1D sine factors of Ξ \[paper Eq (22)\] and their closed-form integrals.
//!
//! Each axis carries `N` functions `sin(k_j s)`, `k_j = jπ/ℓ`, `j = 1 … N`
//! (the paper's index `m = j − 1`), on an interval whose ends are multiples
//! of ℓ/2:
//!
//! ```text
//! x: X_m = sin((m+1)πx/(2h)),  x ∈ [−h, h]   (ℓ = 2h, symmetric)   [paper Eq (22)]
//! y: Y_n = sin((n+1)πy/W),     y ∈ [0, W]    (ℓ = W, half range)
//! z: Z_p = sin((p+1)πz/L),     z ∈ [0, L]    (ℓ = L, half range)
//! ```
//!
//! Because `k_j·s` is a multiple of π/2 at both ends, every sine and cosine
//! at an end is taken exactly from {−1, 0, 1}: the moments
//! ∫ s^i sin(k_j s) ds (i ≤ 2) and the Gram matrix are exact closed forms,
//! and their zeros (even moments on the symmetric interval, same-parity Gram
//! entries) are exact zeros, not rounding noise.
//!
//! The x family is **not orthogonal** on [−h, h]: for j, k of different
//! parity, G_jk = h·\[sinc-like terms\] ≠ 0 (see [`gram_matrix`]). The y and z
//! families are orthogonal with G = ℓ/2·I.
//!
//! # The complete orthogonal x-basis ([`SineBasis::x_complete`])
//!
//! Shifting the argument by h, X_m = sin((m+1)π(x + h)/(2h)), gives the
//! Dirichlet eigenfunctions of d²/dx² on \[−h, h\]: for odd j = m + 1,
//! ±cos(jπx/(2h)) (even in x), for even j, ±sin(jπx/(2h)) (odd) — the
//! paper's odd half of the family plus the cosines that replace its other
//! half. It is the half-range sine basis of \[0, 2h\] in u = x + h, hence
//! complete and orthogonal in L²(−h, h) with ∫X_mX_n dx = h·δ_mn — exactly
//! the normalisation 1/h that Eq (27)'s factor 8/(2hWL) = (1/h)(2/W)(2/L)
//! applies. Under it Eq (27) as printed *is* the L² projection and
//! S_N → Ψ (not 2Ψ_odd). The eigenvalue is unchanged, −k_j², k_j = jπ/(2h),
//! so U2 still solves ∇²U2 − K̂U2 = −K̂S_N term by term. The moments are
//! closed forms again: with u = x + h,
//!
//! ```text
//! ∫_{−h}^{h} x^p sin(k_j(x + h)) dx = Σ_{i ≤ p} C(p, i)(−h)^{p−i} ∫_0^{2h} u^i sin(k_j u) du
//! ```
//!
//! and k_j·2h = jπ puts the ends on multiples of π/2 as before.

use std::f64::consts::PI;

use nalgebra::DMatrix;
use ndarray::Array2;

/// Where the interval sits relative to its scale ℓ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// \[−ℓ/2, ℓ/2\] (the x axis, ℓ = 2h).
    Symmetric,
    /// \[0, ℓ\] (the y and z axes).
    HalfRange,
    /// \[−ℓ/2, ℓ/2\] with functions sin(k_j(s + ℓ/2)): the complete
    /// orthogonal x-basis.
    Shifted,
}

/// `N` functions sin(jπs/ℓ), j = 1 … N, on one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct SineBasis {
    scale: f64,
    layout: Layout,
    k: Vec<f64>,
}

/// sin(q·π/2) for an integer q, exactly.
fn sin_quarter(q: i64) -> f64 {
    [0.0, 1.0, 0.0, -1.0][q.rem_euclid(4) as usize]
}

/// cos(q·π/2) for an integer q, exactly.
fn cos_quarter(q: i64) -> f64 {
    sin_quarter(q + 1)
}

impl SineBasis {
    /// A basis of `n` functions sin(jπs/ℓ) with `scale` ℓ \[m\] and `layout`.
    /// `scale > 0` and `n ≥ 1` are the caller's contract (checked at the
    /// model boundary, [`crate::model::coefficients::Coefficients`]).
    pub fn new(scale: f64, layout: Layout, n: usize) -> Self {
        let k = (1..=n).map(|j| j as f64 * PI / scale).collect();
        SineBasis { scale, layout, k }
    }

    /// The x factors X_m on \[−h, h\], `k = (m+1)π/(2h)` \[paper Eq (22)\].
    pub fn x(h: f64, n: usize) -> Self {
        Self::new(2.0 * h, Layout::Symmetric, n)
    }

    /// The complete orthogonal x factors X_m = sin((m+1)π(x + h)/(2h)) on
    /// \[−h, h\] (module doc).
    ///
    /// ```
    /// use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
    /// let b = SineBasis::x_complete(1.0, 8);
    /// assert_eq!(max_off_diagonal_ratio(&gram_matrix(&b)), 0.0);
    /// // X_0 = sin(π(x + 1)/2) = cos(πx/2): even in x
    /// assert!((b.derivative(0, 0.3, 0) - (0.15 * std::f64::consts::PI).cos()).abs() < 1e-15);
    /// // ∫ X_0 dx = 4/π
    /// assert!((b.moment(0, 0).unwrap() - 4.0 / std::f64::consts::PI).abs() < 1e-15);
    /// ```
    pub fn x_complete(h: f64, n: usize) -> Self {
        Self::new(2.0 * h, Layout::Shifted, n)
    }

    /// The y factors Y_n on \[0, W\], `k = (n+1)π/W` \[paper Eq (22)\].
    pub fn y(w: f64, n: usize) -> Self {
        Self::new(w, Layout::HalfRange, n)
    }

    /// The z factors Z_p on \[0, L\], `k = (p+1)π/L` \[paper Eq (22)\].
    pub fn z(l: f64, n: usize) -> Self {
        Self::new(l, Layout::HalfRange, n)
    }

    /// Number of functions N.
    pub fn len(&self) -> usize {
        self.k.len()
    }

    /// Always false (N ≥ 1); present for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.k.is_empty()
    }

    /// Wavenumbers k_j \[1/m\], index 0 … N−1 (the paper's m, n or p).
    pub fn wavenumbers(&self) -> &[f64] {
        &self.k
    }

    /// The interval \[lo, hi\] \[m\].
    pub fn interval(&self) -> (f64, f64) {
        match self.layout {
            Layout::Symmetric | Layout::Shifted => (-0.5 * self.scale, 0.5 * self.scale),
            Layout::HalfRange => (0.0, self.scale),
        }
    }

    /// The layout.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The shift s0 of the argument: the functions are sin(k_j(s − s0)).
    fn shift(&self) -> f64 {
        match self.layout {
            Layout::Shifted => -0.5 * self.scale,
            _ => 0.0,
        }
    }

    /// The interval in the shifted variable u = s − s0.
    fn reference_interval(&self) -> (f64, f64) {
        match self.layout {
            Layout::Symmetric => (-0.5 * self.scale, 0.5 * self.scale),
            Layout::HalfRange | Layout::Shifted => (0.0, self.scale),
        }
    }

    /// Quarter-turn counts (q_lo, q_hi) with k_j·end = q·π/2 for j = 1 (in u).
    fn quarter_ends(&self) -> (i64, i64) {
        match self.layout {
            Layout::Symmetric => (-1, 1),
            Layout::HalfRange | Layout::Shifted => (0, 2),
        }
    }

    /// d^order/ds^order of sin(k_idx s) at `s`; `order` ≤ 3 is all the model needs,
    /// any order works: k^r sin(ks + rπ/2).
    ///
    /// ```
    /// use ipmc3d::model::basis::SineBasis;
    /// let b = SineBasis::x(1.0, 3); // k_2 = 3π/2
    /// let k = 1.5 * std::f64::consts::PI;
    /// assert!((b.derivative(2, 0.0, 3) + k.powi(3)).abs() < 1e-12); // −k³cos(0)
    /// ```
    pub fn derivative(&self, idx: usize, s: f64, order: u8) -> f64 {
        let k = self.k[idx];
        let (sn, cs) = (k * (s - self.shift())).sin_cos();
        let v = match order % 4 {
            0 => sn,
            1 => cs,
            2 => -sn,
            _ => -cs,
        };
        v * k.powi(order as i32)
    }

    /// Table T\[g, j\] = d^order/ds^order sin(k_j s_g), shape (len(s), N).
    ///
    /// ```
    /// use ipmc3d::model::basis::SineBasis;
    /// let t = SineBasis::y(2.0, 2).table(&[0.5, 1.0], 0); // sin(jπs/2)
    /// assert!((t[[0, 1]] - 1.0).abs() < 1e-15 && t[[1, 1]].abs() < 1e-15);
    /// ```
    pub fn table(&self, s: &[f64], order: u8) -> Array2<f64> {
        Array2::from_shape_fn((s.len(), self.len()), |(g, j)| {
            self.derivative(j, s[g], order)
        })
    }

    /// Moment ∫ s^power sin(k_idx s) ds over the interval, in closed form
    /// (power ≤ 2; `None` above, the only powers Ψ of Eq (29) has).
    ///
    /// ```text
    /// ∫ sin(ks)    = −cos(ks)/k
    /// ∫ s sin(ks)  = −s cos(ks)/k + sin(ks)/k²
    /// ∫ s² sin(ks) = −s² cos(ks)/k + 2s sin(ks)/k² + 2 cos(ks)/k³
    /// ```
    /// ```
    /// use ipmc3d::model::basis::SineBasis;
    /// // ∫_0^1 s sin(πs) ds = 1/π
    /// let b = SineBasis::y(1.0, 1);
    /// assert!((b.moment(0, 1).unwrap() - 1.0 / std::f64::consts::PI).abs() < 1e-15);
    /// ```
    pub fn moment(&self, idx: usize, power: u8) -> Option<f64> {
        if power > 2 {
            return None;
        }
        let s0 = self.shift();
        if s0 == 0.0 {
            return self.moment_unshifted(idx, power);
        }
        // ∫ s^p sin(k(s − s0)) ds = Σ C(p, i) s0^{p−i} ∫ u^i sin(ku) du.
        let binom = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 2.0, 1.0]];
        let p = power as usize;
        let mut total = 0.0;
        for (i, &c) in binom[p].iter().enumerate().take(p + 1) {
            total += c * s0.powi((p - i) as i32) * self.moment_unshifted(idx, i as u8)?;
        }
        Some(total)
    }

    /// ∫ u^power sin(k_idx u) du over the reference interval of u = s − s0.
    fn moment_unshifted(&self, idx: usize, power: u8) -> Option<f64> {
        let j = idx as i64 + 1;
        let k = self.k[idx];
        let (lo, hi) = self.reference_interval();
        let (qlo, qhi) = self.quarter_ends();
        let anti = |s: f64, q: i64| -> Option<f64> {
            let (sn, cs) = (sin_quarter(q * j), cos_quarter(q * j));
            match power {
                0 => Some(-cs / k),
                1 => Some(-s * cs / k + sn / (k * k)),
                2 => Some(-s * s * cs / k + 2.0 * s * sn / (k * k) + 2.0 * cs / (k * k * k)),
                _ => None,
            }
        };
        Some(anti(hi, qhi)? - anti(lo, qlo)?)
    }

    /// All N moments of one power.
    pub fn moments(&self, power: u8) -> Option<Vec<f64>> {
        (0..self.len()).map(|j| self.moment(j, power)).collect()
    }

    /// ∫ s^power ds over the interval (the L² pairing of monomials).
    ///
    /// ```
    /// use ipmc3d::model::basis::SineBasis;
    /// assert_eq!(SineBasis::x(1.0, 1).monomial_integral(2), 2.0 / 3.0);
    /// ```
    pub fn monomial_integral(&self, power: u32) -> f64 {
        let (lo, hi) = self.interval();
        let p = power as i32 + 1;
        (hi.powi(p) - lo.powi(p)) / p as f64
    }
}

/// The Gram matrix G_jk = ∫ sin(k_j s) sin(k_k s) ds of a basis, closed form.
///
/// ```text
/// G_jk = ½[(sin(d·hi) − sin(d·lo))/d − (sin(σ·hi) − sin(σ·lo))/σ],  d = k_j − k_k, σ = k_j + k_k
/// G_jj = ½[(hi − lo) − (sin(2k_j hi) − sin(2k_j lo))/(2k_j)]
/// ```
/// For the x basis (ℓ = 2h, \[−h, h\]): G_jj = h; G_jk = 0 when j − k is even;
/// when j − k is odd, G_jk = (2h/π)·\[sin((j−k)π/2)/(j−k) − sin((j+k)π/2)/(j+k)\] ≠ 0.
/// ```
/// use ipmc3d::model::basis::{gram_matrix, SineBasis};
/// let g = gram_matrix(&SineBasis::x(1.0, 2));
/// // j = 1, k = 2: (2/π)(sin(−π/2)/(−1) − sin(3π/2)/3) = (2/π)(4/3)
/// assert!((g[(0, 1)] - 8.0 / (3.0 * std::f64::consts::PI)).abs() < 1e-15);
/// assert_eq!(g[(0, 0)], 1.0);
/// ```
pub fn gram_matrix(b: &SineBasis) -> DMatrix<f64> {
    let n = b.len();
    let (lo, hi) = b.reference_interval();
    let (qlo, qhi) = b.quarter_ends();
    let unit = PI / b.scale; // k_j = j·unit
    let term = |q: i64, wave: i64| -> f64 {
        // (sin(q_hi·wave·π/2) − sin(q_lo·wave·π/2)) / (wave·unit)
        (sin_quarter(qhi * q * wave) - sin_quarter(qlo * q * wave)) / (wave as f64 * unit)
    };
    DMatrix::from_fn(n, n, |r, c| {
        let (j, k) = (r as i64 + 1, c as i64 + 1);
        if j == k {
            0.5 * ((hi - lo) - term(1, 2 * j))
        } else {
            0.5 * (term(1, j - k) - term(1, j + k))
        }
    })
}

/// max over j ≠ k of |G_jk| / √(G_jj G_kk): 0 for an orthogonal basis.
///
/// ```
/// use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
/// // X_1, X_2 of the x basis: 8/(3π) ≈ 0.849, for any h and N ≥ 2
/// let r = max_off_diagonal_ratio(&gram_matrix(&SineBasis::x(1e-4, 16)));
/// assert!((r - 8.0 / (3.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
pub fn max_off_diagonal_ratio(g: &DMatrix<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for r in 0..g.nrows() {
        for c in 0..g.ncols() {
            if r != c {
                worst = worst.max(g[(r, c)].abs() / (g[(r, r)] * g[(c, c)]).sqrt());
            }
        }
    }
    worst
}
