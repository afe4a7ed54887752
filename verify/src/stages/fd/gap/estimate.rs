//! The gap decomposition's linear-beam estimate (derivation in the parent
//! module): ratio = |P(E)/P(E_model)|/√(1 + (ωτ)²), lag = atan(ωτ), with
//! P(E) = ∫₀ᴸ (Ē(z) − Ē(0)) dz of the electrode trace E.

use super::runs::Setup;
use crate::error::Result;
use crate::stages::Ctx;
use ipmc3d::field::{Field, Point};

/// Panels per axis of the composite Simpson rule of [`profile_integral`].
const PANELS: usize = 200;

/// ∫₀ᴸ (Ē(z) − Ē(0)) dz of the electrode trace E(y, z) = φ(h, y, z, t)/(V_I(t)/2),
/// composite Simpson on 200 × 200 panels.
fn profile_integral(e: &dyn Fn(f64, f64) -> ipmc3d::Result<f64>, w: f64, l: f64) -> Result<f64> {
    let n = PANELS;
    let simpson = |i: usize| {
        if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    let ebar = |z: f64| -> Result<f64> {
        let mut s = 0.0;
        for j in 0..=n {
            s += simpson(j) * e(w * j as f64 / n as f64, z)?;
        }
        Ok(s / (3.0 * n as f64))
    };
    let e0 = ebar(0.0)?;
    let mut s = 0.0;
    for k in 0..=n {
        s += simpson(k) * (ebar(l * k as f64 / n as f64)? - e0);
    }
    Ok(s * l / (3.0 * n as f64))
}

/// The estimate's ingredients: the charging factor and the profile integrals.
pub(super) struct Estimate {
    /// 1/√(1 + (ωτ)²): the charging's amplitude factor.
    pub(super) dyn_amp: f64,
    /// atan(ωτ) [deg]: the charging's phase lag.
    pub(super) dyn_lag: f64,
    /// P(E) of the model's trace [m].
    pub(super) p_model: f64,
    /// P(E) of the linear profile A(z) [m].
    pub(super) p_linear: f64,
}

impl Estimate {
    /// The estimate for the charging time `tau` [s] of the scene in `setup`.
    pub(super) fn new(setup: &Setup, tau: f64) -> Result<Estimate> {
        let p = &setup.scene.params;
        let v0 = setup.window.amplitude;
        let wt = 2.0 * std::f64::consts::PI * setup.window.frequency * tau;
        let model_c = &setup.model_c;
        let trace_model = |y: f64, z: f64| -> ipmc3d::Result<f64> {
            Ok(model_c.phi(Point::new(p.h, y, z, 0.0))? / (0.5 * v0))
        };
        let a_l = p.a_l.at(v0);
        let trace_linear =
            |_y: f64, z: f64| -> ipmc3d::Result<f64> { Ok(1.0 + (a_l - 1.0) * z / p.l) };
        Ok(Estimate {
            dyn_amp: 1.0 / (1.0 + wt * wt).sqrt(),
            dyn_lag: wt.atan().to_degrees(),
            p_model: profile_integral(&trace_model, p.w, p.l)?,
            p_linear: profile_integral(&trace_linear, p.w, p.l)?,
        })
    }

    /// The estimated tip ratio of electrode data with profile integral `pe`.
    pub(super) fn ratio(&self, pe: f64) -> f64 {
        (pe / self.p_model).abs() * self.dyn_amp
    }

    /// `fd_gap_profile_integral_ratio_linear`.
    pub(super) fn emit_check(&self, ctx: &mut Ctx) {
        let (p_model, p_linear) = (self.p_model, self.p_linear);
        ctx.check(
            "fd_gap_profile_integral_ratio_linear",
            p_linear / p_model,
            format!("P(linear)/P(model), P(E) = ∫₀ᴸ(Ē(z) − Ē(0))dz: the linear-beam estimate of the tip ratio without charging (P(model) = {p_model:e} m, P(linear) = {p_linear:e} m; P(uniform) = 0)"),
        );
    }
}
