//! Face data of the series U2 \[paper Eqs (22), (27)–(29)\]: the termwise
//! value of the truncated series against the one-sided limit of the
//! function the series represents.
//!
//! The FD verification family needs ψ = ∇²φ on the six faces of the box. The
//! model gives ψ_N = k1e^{−λt}(∇²U1 + ∇²U2_N) with, exactly for every N,
//!
//! ```text
//! ∇²U2_N = K̂·U2_N − K̂·S_N,        S_N = Σ_{m,n,p<N} c_mnp Ξ_mnp       (a_mnp = K̂c/(k² + K̂), Eq 27)
//! ```
//!
//! so everything hinges on what S_N converges to, in the box and on its faces.
//!
//! # The function S_N represents (derivation)
//!
//! Ψ is a polynomial (Eq 29), a sum of separable monomials f(x)g(y)e(z), and
//! c_mnp factorises into 1D coefficients, so S_N is a product of three 1D
//! series and each converges like a classical Fourier series.
//!
//! *y and z.* Y_n = sin((n+1)πy/W) on (0, W) is the Fourier sine basis; the
//! factor 2/W of Eq (27) is its exact normalisation. The sine series of a
//! polynomial g converges to g on the open interval (0, W) and to 0 — the
//! midpoint of the jump of the odd periodic extension, between g(0⁺) and
//! −g(0⁺) — at y = 0 and y = W. Every term vanishes there, so the termwise
//! value on the faces y = 0, W (and z = 0, L) is 0 for every N, while the
//! one-sided limit from inside is g(0⁺) = g(0) (g is continuous).
//!
//! *x.* X_m = sin(kπx/(2h)), k = m + 1, on (−h, h); every X_m is odd, so the
//! even part of Ψ in x projects to 0 and only f_odd(x) = (f(x) − f(−x))/2
//! matters. On (0, 2h) the X_m are the Fourier sine basis with norm h. The
//! printed Eq (27) reading ([`CoefficientReading::Eq27`]) takes
//!
//! ```text
//! c_m = (1/h) ∫_{−h}^{h} f X_m dx = (2/h) ∫_0^h f_odd X_m dx = (1/h) ∫_0^{2h} g X_m dx,
//! g(x) = 2 f_odd(x) on (0, h),   g(x) = 0 on (h, 2h),
//! ```
//!
//! i.e. c_m is the sine coefficient of g on (0, 2h): the series represents
//! g, extended oddly. In the box (|x| < h) it converges to **2 f_odd(x)**;
//! at x = ±h it converges to the midpoint of the jump from 2f_odd(±h) to 0,
//! **f_odd(±h)**. Under the true projection
//! ([`CoefficientReading::GramProjection`]) S_N is the L² projection of
//! f_odd on the first N X_m; their span is dense in the odd L²(−h, h)
//! functions, so S_N → f_odd in L², and the one-sided limit at ±h is
//! f_odd(±h). (The termwise value at ±h has no simple closed form there.)
//!
//! Together, with c_x = 2 (Eq 27) or 1 (Gram), the represented function is
//!
//! ```text
//! R(x, y, z) = c_x · Ψ_odd(x, y, z)        in the open box,
//! ```
//!
//! a polynomial, so its one-sided limit at any boundary point (faces, edges
//! and corners alike) is R evaluated there, in closed form. The termwise
//! series gives instead: 0 on y = 0, W and z = 0, L; on x = ±h (Eq 27, inside
//! the face) Ψ_odd(±h, y, z) = R/2.
//!
//! # The limit and its traces
//!
//! U2_N converges uniformly (|a_mnp| ≲ |c_mnp|·K̂/k², and |c_mnp| ≲ 1/(mnp)),
//! to U2_∞, which vanishes on y = 0, W and z = 0, L. In the box the limit
//! solves ∇²U2_∞ − K̂U2_∞ = −K̂R, so its ψ and the trace of ψ are
//!
//! ```text
//! ψ_∞ = k1e^{−λt}(∇²U1 + K̂U2_∞ − K̂R),      ψ_∞|face = k1e^{−λt}(∇²U1 + K̂U2_∞|face − K̂R|face).
//! ```
//!
//! For a harmonic Ψ (∇²Ψ = 0, e.g. Υ1x + Υ5xz) R is harmonic, and with
//! λ = K − dK̂ the limit φ_∞ solves Eq (16) in the box:
//! ∇²(∇² − K̂)U2_∞ = −K̂∇²R = 0 (and U1 solves it by Eq 26). Every truncation
//! fails it: ∇²(∇² − K̂)U2_N = −K̂∇²S_N = K̂ Σ c_mnp k² Ξ ≠ 0.
//!
//! [`FaceData::Termwise`] hands the FD the termwise ψ_N on the faces (what
//! [`Model::eval`] gives there); [`FaceData::OneSidedLimit`] hands it
//! k1e^{−λt}(∇²U1 + K̂U2_N − K̂R) — the trace of the limit with U2_∞ replaced by
//! its truncation, which converges to ψ_∞|face uniformly as N → ∞. The two
//! differ by k1e^{−λt}K̂(S_N − R) on the faces.
//!
//! # What a truncation solves: the defect of Eq (16), term by term
//!
//! Every term of U2 carries the *common* time factor T = k1e^{−λt} of
//! Eq (20), λ = K − dK̂. A single term φ = T·Ξ_mnp, ∇²Ξ = −k²Ξ, would solve
//! Eq (16) only if ∂t∇²φ = d∇⁴φ − K∇²φ, i.e. λk² = dk⁴ + Kk², i.e.
//! λ = K + dk² — its own time factor e^{−(dk² + K)t} (a decaying
//! eigenmode of the homogeneous problem), never the common e^{−λt}, since
//! K − dK̂ = K + dk² would need k² = −K̂ < 0. So no term and no truncation of
//! U2 solves Eq (16); the claim can only be about the limit. Exactly, for a
//! constant input (U1 static), with ψ_N = T(K̂U1 + ∇²U2_N) and
//! (∇² − K̂)U2_N = −K̂S_N:
//!
//! ```text
//! ∂tψ_N − d∇²ψ_N + Kψ_N = T[(K − λ − dK̂)(K̂U1 + ∇²U2_N) + d∇²(K̂U2_N − ∇²U2_N)]
//!                       = (K − λ − dK̂)·ψ_N + d·K̂·T·∇²S_N,        ∇²S_N = −Σ c_mnp k² Ξ_mnp
//! ```
//!
//! ([`Model::eq16_defect_grid`]; the first term is 0 for the λ of Eq 20).
//! φ_N is therefore the exact solution of Eq (16) forced by that defect, with
//! its own (termwise) traces on the faces: the FD run with this forcing must
//! converge to φ_N at the FD's order for every N — the like-for-like check of
//! the truncation. The defect does not vanish as N grows (c_mnp·k² does not
//! decay, so ‖∇²S_N‖ grows: S_N → Ψ only in L², ∇²S_N → ∇²Ψ only as a
//! distribution in the open box), but its effect on φ does for a harmonic
//! Ψ: that is the limit gap of the series-limit study.
//!
//! *The corrected basis* ([`CoefficientReading::CompleteSine`],
//! X_m = sin((m+1)π(x + h)/2h)): every X_m, Y_n, Z_p vanishes on its pair of
//! faces, so U2_N = S_N = 0 on all six faces for every N. The termwise face
//! data are then ψ = T·K̂U1 (Ψ missing, an N-independent error: the termwise
//! gap plateaus), while the one-sided limit is ψ = T·K̂(U1 − Ψ), exact and
//! N-independent: the FD field with limit face data is one field for every N
//! and converges to φ_∞ = T(U1 + U2_∞) at the FD's order; its distance to
//! φ_N is the truncation of U2 alone.

use ndarray::Array3;
use serde::{Deserialize, Serialize};

use super::coefficients::CoefficientReading;
use super::potential::Model;
use super::psi::Psi;
use super::series::SeriesQuantity;
use crate::error::{finite, Result};

/// Which ψ the FD verification family takes on the faces of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum FaceData {
    /// The truncated series evaluated term by term on the face (the model's ψ_N).
    Termwise,
    /// The one-sided limit, from inside the box, of the function the series
    /// represents (see the module docs).
    #[serde(rename = "limit")]
    OneSidedLimit,
}

impl FaceData {
    /// Both kinds.
    pub const ALL: [FaceData; 2] = [FaceData::Termwise, FaceData::OneSidedLimit];

    /// Stable name for reports and scene files.
    pub fn name(self) -> &'static str {
        match self {
            FaceData::Termwise => "termwise",
            FaceData::OneSidedLimit => "limit",
        }
    }
}

/// c_x of the module docs: the factor by which the x series scales Ψ_odd in
/// the box (2 as printed in Eq 27, 1 for the true projection); `None` for
/// the complete sine basis of the corrected model, whose series represents
/// Ψ itself (both parities), not a multiple of its odd part.
pub fn representation_factor(reading: CoefficientReading) -> Option<f64> {
    match reading {
        CoefficientReading::Eq27 => Some(2.0),
        CoefficientReading::GramProjection => Some(1.0),
        CoefficientReading::CompleteSine => None,
    }
}

/// R = c_x·Ψ_odd at (x, y, z) \[V\]: the function S_N → R represents in the
/// open box, and at a boundary point its one-sided limit from inside.
///
/// ```
/// use ipmc3d::model::coefficients::CoefficientReading;
/// use ipmc3d::model::face_limit::represented_source;
/// use ipmc3d::model::psi::{Psi, PsiReading};
/// let mut ups = [0.0; 8];
/// ups[0] = 2.0; // Υ1 x
/// ups[7] = 5.0; // Υ8, even in x: drops out
/// let psi = Psi::from_constants(&ups, &[0.0; 3], PsiReading::Printed);
/// let r = represented_source(&psi, CoefficientReading::Eq27, 0.5, 0.0, 0.0);
/// assert_eq!(r, 2.0 * 2.0 * 0.5);
/// ```
pub fn represented_source(psi: &Psi, reading: CoefficientReading, x: f64, y: f64, z: f64) -> f64 {
    match representation_factor(reading) {
        Some(c_x) => c_x * psi.odd_in_x().value(x, y, z),
        // The complete basis sin((m+1)π(x + h)/(2h)) spans L²(−h, h): S_N → Ψ.
        None => psi.value(x, y, z),
    }
}

/// Is node (i, j, k) of a (nx, ny, nz) tensor grid on the boundary?
fn on_boundary(i: usize, j: usize, k: usize, (nx, ny, nz): (usize, usize, usize)) -> bool {
    i == 0 || j == 0 || k == 0 || i + 1 == nx || j + 1 == ny || k + 1 == nz
}

impl Model {
    /// Ψ of Eq (29) under the model's reading.
    pub fn psi_polynomial(&self) -> Psi {
        Psi::from_params(self.params(), self.options().psi)
    }

    /// φ and ψ on the tensor grid xs × ys × zs at time t, where xs, ys, zs
    /// run from face to face (first and last entries −h, h; 0, W; 0, L): ψ is
    /// the model's termwise ψ_N inside, and on the boundary nodes the face
    /// data of kind `data` (module docs).
    ///
    /// ```
    /// use ipmc3d::model::face_limit::FaceData;
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let mut p = Params { h: 1e-4, w: 2e-4, l: 4e-4, c_minus: 1e-3, harmonics: 4, ..Params::default() };
    /// p.upsilon[0] = 2e3;
    /// let m = Model::new(&p, VoltageInput::Constant { value: 1.0 }, ModelOptions::default()).unwrap();
    /// let (xs, ys, zs) = ([-1e-4, 0.0, 1e-4], [0.0, 1e-4, 2e-4], [0.0, 2e-4, 4e-4]);
    /// let (_, tw) = m.grid_face_data(&xs, &ys, &zs, 0.0, FaceData::Termwise).unwrap();
    /// let (_, lim) = m.grid_face_data(&xs, &ys, &zs, 0.0, FaceData::OneSidedLimit).unwrap();
    /// // On y = 0 the termwise S_N is 0; the limit subtracts K̂·R = K̂·2Υ1x.
    /// let k_hat = m.derived().k_hat;
    /// let want = -k_hat * 2.0 * 2e3 * 1e-4;
    /// assert!(((lim[[2, 0, 1]] - tw[[2, 0, 1]]) / want - 1.0).abs() < 1e-12);
    /// assert_eq!(lim[[1, 1, 1]], tw[[1, 1, 1]]); // interior untouched
    /// ```
    /// The residual of Eq (16) that φ_N of Eq (20) leaves on the tensor grid
    /// xs × ys × zs at time t, for a constant input: (K − λ − dK̂)·ψ_N +
    /// d·K̂·k1e^{−λt}·∇²S_N (module docs), \[V/(m²·s)\]. φ_N solves
    /// ψ_t = d∇²ψ − Kψ + s exactly with s this grid.
    ///
    /// A varying input adds k1e^{−λt}K̂∂tU1 (see [`Model::eq16_residual`]);
    /// it is refused with a typed error naming `input`.
    ///
    /// ```
    /// use ipmc3d::field::Point;
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let mut p = Params { h: 1e-4, w: 2e-4, l: 4e-4, c_minus: 1e-3, harmonics: 4, ..Params::default() };
    /// p.upsilon[0] = 2e3;
    /// let m = Model::new(&p, VoltageInput::Constant { value: 1.0 }, ModelOptions::corrected()).unwrap();
    /// let s = m.eq16_defect_grid(&[3e-5], &[7e-5], &[1.1e-4], 0.0).unwrap()[[0, 0, 0]];
    /// let r = m.eq16_residual(Point::new(3e-5, 7e-5, 1.1e-4, 0.0)).unwrap();
    /// assert!((s - r.residual).abs() < 1e-9 * r.scale);
    /// ```
    pub fn eq16_defect_grid(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        t: f64,
    ) -> Result<Array3<f64>> {
        if self.input().derivative(t) != 0.0 {
            return Err(crate::error::Error::Unsupported {
                what: "input (Model::eq16_defect_grid)".into(),
                value: self.input().derivative(t),
                allowed: "a constant input (dV/dt = 0; a varying one adds k1e^{−λt}K̂∂tU1)".into(),
            });
        }
        let d = self.derived();
        let k_hat = self.series().coefficients().k_hat();
        let psi = self.grid(xs, ys, zs, t, true)?;
        let mut lap_s = self
            .series()
            .grid(xs, ys, zs, SeriesQuantity::SourceLaplacian)?;
        let (a, b) = (
            d.k - d.lambda - self.params().d * k_hat,
            self.params().d * k_hat * self.time_factor(t),
        );
        for (v, &ps) in lap_s.iter_mut().zip(psi.iter()) {
            *v = finite("model.eq16_defect", "s", a * ps + b * *v)?;
        }
        Ok(lap_s)
    }

    /// φ and ψ on the tensor grid xs × ys × zs at time t, with ψ on the
    /// faces of the box taken as `data` says.
    pub fn grid_face_data(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        t: f64,
        data: FaceData,
    ) -> Result<(Array3<f64>, Array3<f64>)> {
        let phi = self.grid(xs, ys, zs, t, false)?;
        let mut psi = self.grid(xs, ys, zs, t, true)?;
        if data == FaceData::OneSidedLimit {
            let s_n = self.series().grid(xs, ys, zs, SeriesQuantity::Source)?;
            let poly = self.psi_polynomial();
            let reading = self.options().coefficients;
            let scale = self.time_factor(t) * self.series().coefficients().k_hat();
            let dim = psi.dim();
            for ((i, j, k), v) in psi.indexed_iter_mut() {
                if on_boundary(i, j, k, dim) {
                    let r = represented_source(&poly, reading, xs[i], ys[j], zs[k]);
                    *v += scale * (s_n[[i, j, k]] - r);
                    finite("model.face_limit", "psi", *v)?;
                }
            }
        }
        Ok((phi, psi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::coefficients::Coefficients;
    use crate::model::psi::Monomial;
    use crate::model::series::U2Series;

    fn series(n: usize, reading: CoefficientReading) -> (Psi, U2Series) {
        // Ψ = 2x + 3xz + 7 (harmonic odd part, an even constant).
        let psi = Psi::from_terms(vec![
            Monomial {
                coef: 2.0,
                px: 1,
                py: 0,
                pz: 0,
            },
            Monomial {
                coef: 3.0,
                px: 1,
                py: 0,
                pz: 1,
            },
            Monomial {
                coef: 7.0,
                px: 0,
                py: 0,
                pz: 0,
            },
        ])
        .unwrap();
        let c = Coefficients::from_psi(1.0, 2.0, 4.0, n, 10.0, &psi, reading).unwrap();
        (psi, U2Series::new(c))
    }

    /// Relative RMS of S_N − R over interior points (a quarter of each
    /// axis away from the faces), and S_N at the face points x = 1, y = 0.
    fn interior_rms(n: usize, reading: CoefficientReading) -> (f64, f64, f64, f64) {
        let (psi, s) = series(n, reading);
        let lin = |a: f64, b: f64| {
            (0..9)
                .map(|i| a + (b - a) * i as f64 / 8.0)
                .collect::<Vec<f64>>()
        };
        let (xs, ys, zs) = (lin(0.25, 0.75), lin(0.5, 1.5), lin(1.0, 3.0));
        let g = s.grid(&xs, &ys, &zs, SeriesQuantity::Source).unwrap();
        let (mut num, mut den) = (0.0, 0.0);
        for ((i, j, k), v) in g.indexed_iter() {
            let r = represented_source(&psi, reading, xs[i], ys[j], zs[k]);
            num += (v - r) * (v - r);
            den += r * r;
        }
        let face = s
            .grid(&[1.0], &[1.0], &[2.0], SeriesQuantity::Source)
            .unwrap()[[0, 0, 0]];
        let mid = 0.5 * represented_source(&psi, reading, 1.0, 1.0, 2.0);
        let yface = s
            .grid(&[0.5], &[0.0], &[2.0], SeriesQuantity::Source)
            .unwrap()[[0, 0, 0]];
        ((num / den).sqrt(), face, mid, yface)
    }

    /// Eq 27: S_N → R = 2Ψ_odd inside (the RMS error halves with N), → the
    /// midpoint Ψ_odd = R/2 at x = h inside the face, and is 0 on y = 0.
    #[test]
    fn eq27_series_represents_twice_the_odd_part() {
        let (psi, _) = series(1, CoefficientReading::Eq27);
        let r = represented_source(&psi, CoefficientReading::Eq27, 0.4, 0.9, 1.7);
        assert_eq!(r, 2.0 * (2.0 * 0.4 + 3.0 * 0.4 * 1.7));
        let (mut errs, mut face_errs) = (Vec::new(), Vec::new());
        for n in [16, 32, 64] {
            let (e, face, mid, yface) = interior_rms(n, CoefficientReading::Eq27);
            errs.push(e);
            face_errs.push((face - mid).abs() / mid.abs());
            assert_eq!(yface, 0.0);
        }
        // measured: RMS 0.081, 0.056, 0.035 (against 2Ψ_odd; against Ψ_odd
        // it would stay ≈ 0.5); face 0.101, 0.052, 0.026 (halving: 1/N).
        assert!(
            errs[0] < 0.1 && errs[1] < 0.75 * errs[0] && errs[2] < 0.75 * errs[1],
            "{errs:?}"
        );
        assert!(
            face_errs[1] < 0.55 * face_errs[0] && face_errs[2] < 0.55 * face_errs[1],
            "{face_errs:?}"
        );
    }

    /// The true projection represents Ψ_odd itself (c_x = 1).
    #[test]
    fn gram_series_represents_the_odd_part() {
        let errs: Vec<f64> = [16, 32, 64]
            .map(|n| interior_rms(n, CoefficientReading::GramProjection).0)
            .to_vec();
        // measured: 0.067, 0.047, 0.023
        assert!(errs[2] < 0.05 && errs[2] < errs[0], "{errs:?}");
    }
}
