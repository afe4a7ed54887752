//! [`ExactSolution`]: the modal solution and its Laplace/frequency-domain
//! quantities, each per volt of input (a transfer function of s).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::kernel::{Kernel, Physics};
use super::profile::{admittance_per_area, ElectrodeProfile, ModeSet};
use super::ratios::C64;
use crate::beam::Beam;
use crate::error::{Error, Result};
use crate::params::Params;

/// How many cosine modes to keep per in-plane axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModeCounts {
    /// Modes j = 0 … ny − 1 in y.
    pub ny: usize,
    /// Modes k = 0 … nz − 1 in z.
    pub nz: usize,
}

/// Upper limit on ny·nz (memory guard).
pub(crate) const MAX_MODES: usize = 1 << 22;

/// Stress–charge coupling used for the bending moment \[paper Eq (51)\].
/// JSON (the scene key `coupling`): `{"kind": "paper_eq39"}` (the default)
/// or `{"kind": "charge_eigenstress", "alpha0": …}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Coupling {
    /// σ = σ0 ∇_A C⁺, C⁺ = C⁻ − (κe/F)ψ \[paper Eqs (37), (39), (40)\] — the
    /// model's `StressReading::FromEq39`, with σ0, r_M, r_ew, r_el from `Params`.
    #[default]
    PaperEq39,
    /// σ = α0·ρ (Nemat-Nasser's eigenstress \[paper Eq (31)\]): M = α0 ∬ x ρ dA.
    ChargeEigenstress {
        /// α0 \[Pa·m³/C\]; no default — the caller must choose it.
        alpha0: f64,
    },
}

impl Coupling {
    /// Stable name.
    pub fn name(&self) -> &'static str {
        match self {
            Coupling::PaperEq39 => "paper_eq39",
            Coupling::ChargeEigenstress { .. } => "charge_eigenstress",
        }
    }
}

/// φ̂/V̂, ψ̂/V̂ and ρ̂/V̂ at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldHat {
    /// φ̂/V̂ \[1\].
    pub phi: C64,
    /// ψ̂/V̂ = ∇²φ̂/V̂ \[1/m²\].
    pub psi: C64,
    /// ρ̂/V̂ = −κe ψ̂/V̂ \[C/(m³·V)\].
    pub rho: C64,
}

/// One row of the frequency response (report keys of DESIGN.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrequencyPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// |Z| \[Ω\].
    pub z_abs_ohm: f64,
    /// arg Z \[deg\].
    pub z_phase_deg: f64,
    /// |Q̂/V̂| / (WL): mean electrode charge per area per volt \[C/(m²·V)\].
    pub q_abs: f64,
    /// |tip/V̂| small deflection \[m/V\].
    pub tip_abs_m: f64,
    /// arg(tip/V̂) \[deg\].
    pub tip_phase_deg: f64,
}

/// The exact solution of the linear blocking-electrode problem on the box.
#[derive(Debug, Clone)]
pub struct ExactSolution {
    pub(crate) ph: Physics,
    pub(crate) modes: ModeSet,
    profile: ElectrodeProfile,
    params: Params,
}

impl ExactSolution {
    /// The solution for `p` (validated) with electrode `profile`, keeping `counts` modes.
    ///
    /// ```
    /// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts};
    /// use ipmc3d::params::Params;
    /// let ex = ExactSolution::new(&Params::default(), ElectrodeProfile::Uniform,
    ///     ModeCounts { ny: 1, nz: 1 }).unwrap();
    /// // Steady state (s → 0): the Debye profile, φ(h − 1/a) = (V/2)·e^{−1}.
    /// let a = ex.physics().a();
    /// let v = ex.field_hat(0.0889e-3 - 1.0 / a, 0.0, 0.0, 1e-9f64.into()).unwrap().phi.re;
    /// assert!((v - 0.5 * (-1.0f64).exp()).abs() < 1e-6);
    /// ```
    pub fn new(p: &Params, profile: ElectrodeProfile, counts: ModeCounts) -> Result<Self> {
        let ph = Physics::new(p)?;
        if counts.ny == 0 || counts.nz == 0 || counts.ny.saturating_mul(counts.nz) > MAX_MODES {
            return Err(Error::invalid(
                "modes",
                format!("ny = {}, nz = {}", counts.ny, counts.nz),
                &format!("ny, nz ≥ 1 and ny·nz ≤ {MAX_MODES}"),
            ));
        }
        let modes = ModeSet::new(p, &ph, profile, counts.ny, counts.nz)?;
        Ok(ExactSolution {
            ph,
            modes,
            profile,
            params: p.clone(),
        })
    }

    /// The physical constants in use.
    pub fn physics(&self) -> &Physics {
        &self.ph
    }

    /// The electrode profile.
    pub fn profile(&self) -> ElectrodeProfile {
        self.profile
    }

    /// Number of retained modes.
    pub fn mode_count(&self) -> usize {
        self.modes.q2.len()
    }

    pub(crate) fn check_point(&self, x: f64, y: f64, z: f64) -> Result<()> {
        let ph = &self.ph;
        let inside = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !inside(x, -ph.h, ph.h) {
            return Err(Error::invalid(
                "x",
                x,
                &format!("[−h, h] = [{:e}, {:e}] m", -ph.h, ph.h),
            ));
        }
        if !inside(y, 0.0, ph.w) {
            return Err(Error::invalid(
                "y",
                y,
                &format!("[0, W] = [0, {:e}] m", ph.w),
            ));
        }
        if !inside(z, 0.0, ph.l) {
            return Err(Error::invalid(
                "z",
                z,
                &format!("[0, L] = [0, {:e}] m", ph.l),
            ));
        }
        Ok(())
    }

    fn cos_y(&self, j: usize, y: f64) -> f64 {
        (j as f64 * PI * y / self.ph.w).cos()
    }

    fn cos_z(&self, k: usize, z: f64) -> f64 {
        (k as f64 * PI * z / self.ph.l).cos()
    }

    /// Kernels and E_m(s) of every mode.
    pub(crate) fn kernels(&self, s: C64) -> (Vec<Kernel>, Vec<C64>) {
        let kr = self
            .modes
            .q2
            .iter()
            .map(|&q2| Kernel::new(&self.ph, q2, s))
            .collect();
        (kr, self.modes.coefficients(&self.ph, s))
    }

    /// φ̂, ψ̂, ρ̂ per volt at (x, y, z) and Laplace variable `s` (Re s ≥ 0 or on a Talbot contour).
    pub fn field_hat(&self, x: f64, y: f64, z: f64, s: C64) -> Result<FieldHat> {
        self.check_point(x, y, z)?;
        let (kr, e) = self.kernels(s);
        let (mut phi, mut psi) = (C64::default(), C64::default());
        for (m, (k, c)) in kr.iter().zip(&e).enumerate() {
            let w = self.cos_y(self.modes.j[m], y) * self.cos_z(self.modes.k[m], z);
            let (a, b) = k.profile(x);
            phi += a * *c * (0.5 * w);
            psi += b * *c * (0.5 * w);
        }
        Ok(FieldHat {
            phi,
            psi,
            rho: psi * -self.ph.kappa_e,
        })
    }

    /// q̂_e/V̂: charge per area on the electrode x = +h at (y, z), q_e = κe ∂xφ|_{x=h}
    /// (Gauss: the conductor's surface charge, equal and opposite to the
    /// ionic + polarisation charge of the half x > 0) \[C/(m²·V)\].
    pub(crate) fn electrode_charge_hat(&self, y: f64, z: f64, s: C64) -> Result<C64> {
        self.check_point(self.ph.h, y, z)?;
        let (kr, e) = self.kernels(s);
        let mut q = C64::default();
        for (m, (k, c)) in kr.iter().zip(&e).enumerate() {
            let w = self.cos_y(self.modes.j[m], y) * self.cos_z(self.modes.k[m], z);
            q += k.slope_h * *c * (0.5 * w * self.ph.kappa_e);
        }
        Ok(q)
    }

    /// î/V̂ = s q̂_e/V̂: current density into the x = +h electrode at (y, z) \[A/(m²·V)\].
    pub fn current_density_hat(&self, y: f64, z: f64, s: C64) -> Result<C64> {
        Ok(self.electrode_charge_hat(y, z, s)? * s)
    }

    /// Q̂/V̂ = ∬ q̂_e dA over the W×L electrode (only mode (0, 0) contributes) \[C/V\].
    pub(crate) fn total_charge_hat(&self, s: C64) -> C64 {
        let e00 = self.modes.coefficients(&self.ph, s)[0];
        let k = Kernel::new(&self.ph, 0.0, s);
        k.slope_h * e00 * (0.5 * self.ph.kappa_e * self.ph.w * self.ph.l)
    }

    /// C_geo = lim_{s→∞} Q̂/V̂ = κe W L E_00/(2h) \[F\]: the geometric
    /// (dielectric) capacitance of the strip, the weight of the current's δ
    /// per volt of a step (see [`super::Quantity::CurrentRegular`]). 0 for the
    /// sheet-resistance electrode: there E_00(s) = tanh(γL)/(γL) → 0, the
    /// line delays the charge and the current has no δ (its step response
    /// grows like t^(−1/2) at t → 0⁺, integrable).
    pub fn geometric_capacitance(&self) -> f64 {
        match self.profile {
            ElectrodeProfile::SheetResistance { .. } => 0.0,
            _ => {
                let e00 = self.modes.coefficients(&self.ph, C64::new(1.0, 0.0))[0].re;
                0.5 * self.ph.kappa_e * self.ph.w * self.ph.l * e00 / self.ph.h
            }
        }
    }

    /// Y_a(s) = î/V̂ per area of the 1D problem (E = 1) \[S/m²\].
    pub fn admittance_per_area(&self, s: C64) -> C64 {
        admittance_per_area(&self.ph, s)
    }

    /// Z(s) = V̂/Î of the strip, Î = s Q̂ \[Ω\].
    ///
    /// ```
    /// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts};
    /// use ipmc3d::params::Params;
    /// let ex = ExactSolution::new(&Params::default(), ElectrodeProfile::Uniform,
    ///     ModeCounts { ny: 1, nz: 1 }).unwrap();
    /// // Between 1/RC ≈ 7 s⁻¹ and K ≈ 3.5e4 s⁻¹ the strip is its bulk resistance.
    /// let z = ex.impedance(nalgebra::Complex::new(0.0, 2e3)).unwrap();
    /// let r = ex.low_frequency().r_bulk;
    /// assert!((z.re / r - 1.0).abs() < 1e-2);
    /// ```
    pub fn impedance(&self, s: C64) -> Result<C64> {
        let z = 1.0 / (self.total_charge_hat(s) * s);
        if z.re.is_finite() && z.im.is_finite() {
            Ok(z)
        } else {
            Err(Error::NonFinite {
                stage: "exact.impedance".into(),
                quantity: format!("Z(s = {s})"),
                value: z.norm(),
            })
        }
    }

    /// M̂(z)/V̂ of \[paper Eq (51)\] with the exact field and `coupling` \[N·m/V\].
    ///
    /// Paper coupling: σ = −(κeσ0/(F r̂))(r_M ∂x + r_ew ∂y + r_el ∂z)ψ;
    /// ∫x∂xψ dx = 0 (ψ odd in x), so
    /// M = −(κeσ0/(F r̂)) Σ X1_jk \[r_ew((−1)^j − 1) cos(k′z) − r_el W δ_j0 k′ sin(k′z)\],
    /// X1_jk = ∫ x ψ̂_jk dx. For E = 1 this is exactly 0.
    pub fn moment_hat(&self, z: f64, s: C64, coupling: Coupling) -> Result<C64> {
        self.check_point(0.0, 0.0, z)?;
        let (kr, e) = self.kernels(s);
        let (w, l) = (self.ph.w, self.ph.l);
        let mut m = C64::default();
        let pre = self.prefactor(coupling)?;
        for (i, (k, c)) in kr.iter().zip(&e).enumerate() {
            let (j, kk) = (self.modes.j[i], self.modes.k[i]);
            let kp = kk as f64 * PI / l;
            let x1 = k.x_moment * *c * 0.5;
            let shape = match coupling {
                Coupling::PaperEq39 => {
                    let p = &self.params;
                    let ry = p.r_ew * (if j % 2 == 1 { -2.0 } else { 0.0 }) * (kp * z).cos();
                    let rz = if j == 0 {
                        -p.r_el * w * kp * (kp * z).sin()
                    } else {
                        0.0
                    };
                    ry + rz
                }
                Coupling::ChargeEigenstress { .. } => {
                    if j == 0 {
                        w * (kp * z).cos()
                    } else {
                        0.0
                    }
                }
            };
            m += x1 * (pre * shape);
        }
        Ok(m)
    }

    fn prefactor(&self, coupling: Coupling) -> Result<f64> {
        let p = &self.params;
        match coupling {
            Coupling::PaperEq39 => {
                let r_hat = p.derived()?.r_hat;
                Ok(-p.kappa_e * p.sigma_0 / (p.faraday * r_hat))
            }
            Coupling::ChargeEigenstress { alpha0 } => {
                if !alpha0.is_finite() {
                    return Err(Error::invalid("coupling.alpha0", alpha0, "a finite number"));
                }
                Ok(-alpha0 * p.kappa_e)
            }
        }
    }

    /// Small-deflection tip/V̂ = ∫₀ᴸ (L − z) M̂(z)/(YI) dz \[paper Eq (59)\] \[m/V\].
    pub(crate) fn tip_hat(&self, s: C64, coupling: Coupling, beam: &Beam) -> Result<C64> {
        beam.validate()?;
        let (kr, e) = self.kernels(s);
        let (w, l) = (self.ph.w, self.ph.l);
        let pre = self.prefactor(coupling)?;
        let mut tip = C64::default();
        for (i, (k, c)) in kr.iter().zip(&e).enumerate() {
            let (j, kk) = (self.modes.j[i], self.modes.k[i]);
            let kp = kk as f64 * PI / l;
            // ∫(L − z)cos(k′z) dz and ∫(L − z)sin(k′z) dz.
            let icos = if kk == 0 {
                0.5 * l * l
            } else {
                (1.0 - if kk % 2 == 1 { -1.0 } else { 1.0 }) / (kp * kp)
            };
            let isin = if kk == 0 { 0.0 } else { l / kp };
            let x1 = k.x_moment * *c * 0.5;
            let shape = match coupling {
                Coupling::PaperEq39 => {
                    let p = &self.params;
                    let ry = p.r_ew * (if j % 2 == 1 { -2.0 } else { 0.0 }) * icos;
                    let rz = if j == 0 { -p.r_el * w * kp * isin } else { 0.0 };
                    ry + rz
                }
                Coupling::ChargeEigenstress { .. } => {
                    if j == 0 {
                        w * icos
                    } else {
                        0.0
                    }
                }
            };
            tip += x1 * (pre * shape);
        }
        Ok(tip / beam.yi)
    }

    /// The frequency response at `f_hz` \[Hz\] (s = 2πi f).
    pub fn frequency_point(
        &self,
        f_hz: f64,
        coupling: Coupling,
        beam: &Beam,
    ) -> Result<FrequencyPoint> {
        if !(f_hz.is_finite() && f_hz > 0.0) {
            return Err(Error::invalid("f_hz", f_hz, "finite and > 0 Hz"));
        }
        let s = C64::new(0.0, 2.0 * PI * f_hz);
        let z = self.impedance(s)?;
        let q = self.total_charge_hat(s);
        let tip = self.tip_hat(s, coupling, beam)?;
        let row = FrequencyPoint {
            f_hz,
            z_abs_ohm: z.norm(),
            z_phase_deg: z.arg().to_degrees(),
            q_abs: q.norm() / (self.ph.w * self.ph.l),
            tip_abs_m: tip.norm(),
            tip_phase_deg: tip.arg().to_degrees(),
        };
        for v in [
            row.z_abs_ohm,
            row.q_abs,
            row.tip_abs_m,
            row.z_phase_deg,
            row.tip_phase_deg,
        ] {
            crate::error::finite("exact.frequency_response", "frequency point", v)?;
        }
        Ok(row)
    }

    /// The response at `n` log-spaced frequencies from `f_lo` to `f_hi` \[Hz\].
    pub fn frequency_sweep(
        &self,
        f_lo: f64,
        f_hi: f64,
        n: usize,
        coupling: Coupling,
        beam: &Beam,
    ) -> Result<Vec<FrequencyPoint>> {
        if !(f_lo > 0.0 && f_hi > f_lo && f_hi.is_finite()) || n < 2 {
            return Err(Error::invalid(
                "sweep",
                format!("{f_lo} .. {f_hi}, n = {n}"),
                "0 < f_lo < f_hi finite, n ≥ 2",
            ));
        }
        (0..n)
            .map(|i| {
                let f = f_lo * (f_hi / f_lo).powf(i as f64 / (n - 1) as f64);
                self.frequency_point(f, coupling, beam)
            })
            .collect()
    }
}

impl ExactSolution {
    /// For [`ElectrodeProfile::SheetResistance`]: the exact line voltage
    /// E(z; s) = cosh(γ(L − z))/cosh(γL) (the sum its cosine modes converge to);
    /// `None` for the other profiles.
    pub fn sheet_profile_hat(&self, z: f64, s: C64) -> Result<Option<C64>> {
        self.check_point(0.0, 0.0, z)?;
        Ok(self
            .modes
            .line_gamma(&self.ph, s)
            .map(|g| super::ratios::cosh_ratio(g, z, self.ph.l)))
    }
}
