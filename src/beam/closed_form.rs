//! The paper's closed-form deflection ω(z, t) \[paper Eqs (64)–(69)\], checked
//! against the equation it claims to solve, Eq (63), and the clamp.
//!
//! ```text
//! ω = [f Ln P + S q] / [(f/g) Ln(1/P(0)) − S q(0)] + g          Eq (64)
//! P = |(f tan(q/2) + S − YI) / (f tan(q/2) − S − YI)|           Eq (65)
//! S = √((YI − f)(YI + f))                                        Eq (66)
//! q = arcsin((m + f)/YI)                                         Eq (67)
//! f = k_f e^{−t/τ_f},  g = k_g e^{−t/τ_g}                        Eqs (68), (69)
//! ```
//!
//! The paper never defines m(z, t). The arcsin argument must be dimensionless
//! and YI is N·m², so m must be N·m²: the first integral of Eq (63) is
//! sin ψ = (∫₀^z M dz′ + C)/YI (ψ the slope angle), which suggests
//! m = ∫₀^z M. Printed reading: m = M_zy(z, t) itself ([`MReading::Printed`]).
//! Alternative: m = ∫₀^z M_zy dz′ ([`MReading::Integrated`]) — the residual
//! check [`PaperOmega::check`] shows which (if either) satisfies Eq (63).
//!
//! Eq (64) is evaluated as ω = g + g (f Ln P + S q)/(f Ln(1/P(0)) − g S q(0)),
//! algebraically equal and finite when g underflows (τ_g = 0.07 s in Table 2,
//! so g = 0 in f64 for t ≳ 52 s).

use crate::error::{Error, Result};
use crate::params::Params;

use super::moment_profile::MomentProfile;

/// What m(z, t) in Eq (67) stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum MReading {
    /// m = M_zy(z, t) (the symbol taken as the moment itself; units N·m).
    Printed,
    /// m = ∫₀^z M_zy dz′ (units N·m², as the arcsin argument requires).
    Integrated,
}

impl MReading {
    /// Every reading, for checks to iterate.
    pub const ALL: [MReading; 2] = [MReading::Printed, MReading::Integrated];

    /// Stable name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            MReading::Printed => "printed",
            MReading::Integrated => "integrated",
        }
    }
}

/// The time from which S of Eq (66) is real: f(t) ≤ YI ⇔ t ≥ τ_f ln(k_f/YI)
/// (0 when |k_f| ≤ YI already).
///
/// ```
/// // Table 2 (k_f = 0.5, τ_f = 44 s) with YI = 1.6e-6 N·m²: about 556 s.
/// let t = ipmc3d::beam::closed_form::real_s_from(0.5, 44.0, 1.6e-6);
/// assert!((t - 556.0).abs() < 1.0);
/// ```
pub fn real_s_from(k_f: f64, tau_f: f64, yi: f64) -> f64 {
    if k_f.abs() <= yi {
        0.0
    } else {
        tau_f * (k_f.abs() / yi).ln()
    }
}

/// ω(z) of Eq (64) at one time t, for one moment profile and reading of m.
pub struct PaperOmega<'a> {
    profile: &'a dyn MomentProfile,
    reading: MReading,
    yi: f64,
    /// Time t \[s\].
    pub t: f64,
    /// f(t) of Eq (68) \[N·m²\].
    pub f: f64,
    /// g(t) of Eq (69) \[m\].
    pub g: f64,
    /// S(t) of Eq (66) \[N·m²\].
    pub s: f64,
    /// f Ln(1/P(0)) − g S q(0): g × the denominator of Eq (64).
    denom_g: f64,
}

/// What the Eq (63) check measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormCheck {
    /// ω(0) \[m\] (the clamp demands 0).
    pub omega0: f64,
    /// ω′(0) (the clamp demands 0).
    pub slope0: f64,
    /// max over the interior points of |ω″ − (M/YI)(1 + ω′²)^{3/2}| \[1/m\].
    pub max_residual: f64,
    /// max |M|/YI on the same points \[1/m\], the scale of each term.
    pub curvature_scale: f64,
}

impl<'a> PaperOmega<'a> {
    /// Builds ω(·, t) with Table 2's k_f, τ_f, k_g, τ_g from `params`.
    ///
    /// Errors: [`Error::Domain`] for Eq (66) when S² = (YI − f)(YI + f) < 0, and for
    /// Eq (67) or (65) when q(0) or P(0) cannot be evaluated.
    ///
    /// ```
    /// use ipmc3d::beam::{closed_form::{MReading, PaperOmega}, Uniform};
    /// use ipmc3d::params::Params;
    /// let m = Uniform::new(1e-7).unwrap();
    /// // Table 2 with YI = 1.6e-6 N·m²: S is imaginary at t = 100 s.
    /// let e = PaperOmega::new(&Params::default(), 1.6e-6, &m, MReading::Printed, 100.0);
    /// assert!(e.err().unwrap().to_string().contains("Eq (66)"));
    /// let w = PaperOmega::new(&Params::default(), 1.6e-6, &m, MReading::Printed, 600.0).unwrap();
    /// assert!(w.f < 1.6e-6 && w.g == 0.0);
    /// ```
    pub fn new(
        params: &Params,
        yi: f64,
        profile: &'a dyn MomentProfile,
        reading: MReading,
        t: f64,
    ) -> Result<Self> {
        params.validate()?;
        Self::with_coefficients(
            (params.k_f, params.tau_f, params.k_g, params.tau_g),
            yi,
            profile,
            reading,
            t,
        )
    }

    /// As [`PaperOmega::new`] with explicit (k_f, τ_f \[s\], k_g, τ_g \[s\]).
    pub fn with_coefficients(
        (k_f, tau_f, k_g, tau_g): (f64, f64, f64, f64),
        yi: f64,
        profile: &'a dyn MomentProfile,
        reading: MReading,
        t: f64,
    ) -> Result<Self> {
        if !(yi.is_finite() && yi > 0.0) {
            return Err(Error::invalid("YI", yi, "finite and > 0 N·m²"));
        }
        if !t.is_finite() {
            return Err(Error::invalid("t", t, "a finite time [s]"));
        }
        let f = k_f * (-t / tau_f).exp(); // Eq (68)
        let g = k_g * (-t / tau_g).exp(); // Eq (69)
        let s2 = (yi - f) * (yi + f);
        if s2 < 0.0 {
            return Err(Error::domain(
                "66",
                format!("S² = (YI − f)(YI + f) < 0 at t = {t} s (f = {f:e}, YI = {yi:e}); S is real from t = {:.3} s", real_s_from(k_f, tau_f, yi)),
                s2,
            ));
        }
        let s = s2.sqrt(); // Eq (66)
        let mut w = PaperOmega {
            profile,
            reading,
            yi,
            t,
            f,
            g,
            s,
            denom_g: 0.0,
        };
        let (q0, _) = w.q(0.0)?;
        let ln_p0 = w.ln_p(q0, 0.0)?;
        w.denom_g = -f * ln_p0 - g * s * q0;
        if w.denom_g == 0.0 || !w.denom_g.is_finite() {
            return Err(Error::domain(
                "64",
                format!("denominator (f/g) Ln(1/P(0)) − S q(0) vanishes at t = {t} s"),
                w.denom_g,
            ));
        }
        Ok(w)
    }

    /// (m, dm/dz) at z under the chosen reading.
    fn m(&self, z: f64) -> (f64, f64) {
        match self.reading {
            MReading::Printed => (self.profile.moment(z), self.profile.derivative(z)),
            MReading::Integrated => (self.profile.integral(z), self.profile.moment(z)),
        }
    }

    /// (q, q′) of Eq (67).
    fn q(&self, z: f64) -> Result<(f64, f64)> {
        let (m, dm) = self.m(z);
        let u = (m + self.f) / self.yi;
        if !(-1.0..=1.0).contains(&u) {
            return Err(Error::domain(
                "67",
                format!("arcsin argument (m + f)/YI outside [−1, 1] at z = {z:e} m, t = {} s ({} reading)", self.t, self.reading.name()),
                u,
            ));
        }
        let dq = dm / self.yi / (1.0 - u * u).sqrt();
        Ok((u.asin(), dq))
    }

    /// Ln P of Eq (65) at q.
    fn ln_p(&self, q: f64, z: f64) -> Result<f64> {
        let ft = self.f * (q / 2.0).tan();
        let (num, den) = (ft + self.s - self.yi, ft - self.s - self.yi);
        let lp = (num / den).abs().ln(); // Eq (65)
        if !lp.is_finite() {
            // P = 0 exactly where m(z) = 0: then tan(q/2) = f/(YI + S), so f tan(q/2) = YI − S.
            return Err(Error::domain(
                "65",
                format!("P = {:e}, Ln P infinite at z = {z:e} m, t = {} s ({} reading; P = 0 wherever m(z) = 0)", (num / den).abs(), self.t, self.reading.name()),
                num / den,
            ));
        }
        Ok(lp)
    }

    /// ω(z) \[m\] of Eq (64).
    ///
    /// ```
    /// use ipmc3d::beam::{closed_form::{MReading, PaperOmega}, Uniform};
    /// use ipmc3d::params::Params;
    /// let m = Uniform::new(1e-7).unwrap();
    /// let w = PaperOmega::new(&Params::default(), 1.6e-6, &m, MReading::Printed, 600.0).unwrap();
    /// assert_eq!(w.omega(0.01).unwrap(), 0.0); // g(600 s) = 0 in f64: Eq (64) collapses to 0
    /// // Integrated reading: m(0) = 0 makes P(0) = 0 identically (f tan(q/2) = YI − S), Ln(1/P(0)) = ∞.
    /// let e = PaperOmega::new(&Params::default(), 1.6e-6, &m, MReading::Integrated, 600.0);
    /// assert!(e.err().unwrap().to_string().contains("Eq (65)"));
    /// ```
    pub fn omega(&self, z: f64) -> Result<f64> {
        let (q, _) = self.q(z)?;
        let lp = self.ln_p(q, z)?;
        Ok(self.g + self.g * (self.f * lp + self.s * q) / self.denom_g) // Eq (64)
    }

    /// ω′(z), differentiated analytically.
    ///
    /// ```
    /// use ipmc3d::beam::{closed_form::{MReading, PaperOmega}, Polynomial};
    /// let m = Polynomial::new(vec![0.2, 0.3]).unwrap(); // M = 0.2 + 0.3 z, YI = 1, f = 0.1, g = 0.5
    /// let w = PaperOmega::with_coefficients((0.1, 1e300, 0.5, 1e300), 1.0, &m, MReading::Printed, 0.0).unwrap();
    /// let h = 1e-5;
    /// let fd = (w.omega(0.5 + h).unwrap() - w.omega(0.5 - h).unwrap()) / (2.0 * h);
    /// assert!((w.slope(0.5).unwrap() - fd).abs() < 1e-8);
    /// ```
    pub fn slope(&self, z: f64) -> Result<f64> {
        let (q, dq) = self.q(z)?;
        let c = (q / 2.0).cos();
        let ft = self.f * (q / 2.0).tan();
        let (num, den) = (ft + self.s - self.yi, ft - self.s - self.yi);
        let dtau = dq / (2.0 * c * c);
        let dlp = self.f * dtau * (1.0 / num - 1.0 / den);
        Ok(self.g * (self.f * dlp + self.s * dq) / self.denom_g)
    }

    /// ω″ − (M/YI)(1 + ω′²)^{3/2} at z \[1/m\] (Eq 63), ω″ by a Richardson-extrapolated
    /// central difference of the analytic ω′ (4th order, step `h` \[m\]).
    pub fn residual_eq63(&self, z: f64, h: f64) -> Result<f64> {
        let d =
            |h: f64| -> Result<f64> { Ok((self.slope(z + h)? - self.slope(z - h)?) / (2.0 * h)) };
        let w2 = (4.0 * d(h / 2.0)? - d(h)?) / 3.0;
        let w1 = self.slope(z)?;
        Ok(w2 - self.profile.moment(z) / self.yi * (1.0 + w1 * w1).powf(1.5))
    }

    /// Clamp values and the max Eq (63) residual on `n` interior points of (0, L).
    ///
    /// ```
    /// use ipmc3d::beam::{closed_form::{MReading, PaperOmega}, Polynomial};
    /// let m = Polynomial::new(vec![0.2, 0.3]).unwrap(); // M = 0.2 + 0.3 z, YI = 1, f = 0.1, g = 0.5
    /// let w = PaperOmega::with_coefficients((0.1, 1e300, 0.5, 1e300), 1.0, &m, MReading::Printed, 0.0).unwrap();
    /// let c = w.check(1.0, 32).unwrap();
    /// assert!((c.omega0 - 0.2027).abs() < 1e-4 && (c.slope0 - 0.6277).abs() < 1e-4); // not (0, 0)
    /// assert!(c.max_residual > c.curvature_scale); // Eq (63) fails by more than its own terms
    /// ```
    pub fn check(&self, length: f64, n: usize) -> Result<ClosedFormCheck> {
        let h = 1e-3 * length / n.max(1) as f64;
        let mut max_residual: f64 = 0.0;
        let mut curvature_scale: f64 = 0.0;
        for i in 1..=n {
            let z = length * i as f64 / (n + 1) as f64;
            max_residual = max_residual.max(self.residual_eq63(z, h)?.abs());
            curvature_scale = curvature_scale.max((self.profile.moment(z) / self.yi).abs());
        }
        Ok(ClosedFormCheck {
            omega0: self.omega(0.0)?,
            slope0: self.slope(0.0)?,
            max_residual,
            curvature_scale,
        })
    }

    /// δ_tip by Eq (70): ω(L) \[m\].
    pub fn tip_eq70(&self, length: f64) -> Result<f64> {
        self.omega(length)
    }

    /// (z_L, δ_tip) \[m\] by Eqs (71)–(72): 5-point Gauss–Legendre on 400 panels of
    /// \[0, L\] for the arc length of ω, bisection inside the crossing panel.
    ///
    /// ```
    /// use ipmc3d::beam::{closed_form::{MReading, PaperOmega}, Polynomial};
    /// let m = Polynomial::new(vec![0.2, 0.3]).unwrap(); // M = 0.2 + 0.3 z, YI = 1, f = 0.1, g = 0.5
    /// let w = PaperOmega::with_coefficients((0.1, 1e300, 0.5, 1e300), 1.0, &m, MReading::Printed, 0.0).unwrap();
    /// let (zl, d71) = w.tip_eq71(1.0).unwrap();
    /// let d70 = w.tip_eq70(1.0).unwrap();
    /// assert!(zl < 1.0 && (d71 - w.omega(zl).unwrap()).abs() < 1e-15 && d70 != d71);
    /// ```
    pub fn tip_eq71(&self, length: f64) -> Result<(f64, f64)> {
        const X: [f64; 5] = [
            0.0,
            -0.538_469_310_105_683,
            0.538_469_310_105_683,
            -0.906_179_845_938_664,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
            0.236_926_885_056_189,
        ];
        let arc = |a: f64, b: f64| -> Result<f64> {
            let (c, r) = ((a + b) / 2.0, (b - a) / 2.0);
            let mut s = 0.0;
            for (x, w) in X.iter().zip(W) {
                let d = self.slope(c + r * x)?;
                s += w * (1.0 + d * d).sqrt();
            }
            Ok(s * r)
        };
        let n = 400;
        let dz = length / n as f64;
        let mut s = 0.0;
        for i in 0..n {
            let a = i as f64 * dz;
            let ds = arc(a, a + dz)?;
            if s + ds >= length {
                let (mut lo, mut hi) = (a, a + dz);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if s + arc(a, mid)? < length {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let zl = 0.5 * (lo + hi);
                return Ok((zl, self.omega(zl)?));
            }
            s += ds;
        }
        Ok((length, self.omega(length)?))
    }
}
