//! Evidence 2 [paper Eq (30)]: "Eq (20) for small x, ignoring y and z, is
//! Farinholt's φ(x, t) = ρ0/(κe α̂1² sinh α̂1h)·(sinh α̂1x − (x/h) sinh α̂1h)·e^{−λt},
//! with ρ0 the boundary value of ρ at x = h".
//!
//! Three measurable statements: (i) Eq (30)'s own ρ(h) = −κe φ″(h) equals
//! ρ0; (ii) the 1D limit of Eq (20) has the form of Eq (30); (iii) Eq (30)
//! meets the electrode values ±V/2 of Eq (19).
//!
//! # The 1D limit of the printed Eq (27)
//!
//! In 1D (y, z ignored) α̂1² = K̂ (Eq 26 with α̂2 = α̂3 = 0), write α = √K̂,
//! U1 = (V/2)·sinh(αx)/sinh(αh) and, with Ψ = Υ1x, the printed series
//!
//! ```text
//! U2 = Σ_k a_k sin(b_k x),  b_k = kπ/(2h),  a_k = K̂ c_k/(b_k² + K̂),
//! c_k = (1/h)∫_{−h}^{h} Ψ sin(b_k x) dx            (Eq 27, 1D normalisation 2/(2h))
//! ```
//!
//! The sines sin(kπx/2h), k ≥ 1, are the complete orthogonal sine basis of
//! the doubled interval [0, 2h] (norm h), odd in x. The c_k are the sine
//! coefficients on [0, 2h] of S = 2Υ1x on [0, h] and S = 0 on (h, 2h]: the
//! printed normalisation counts the half-interval twice (the series
//! converges to 2Ψ_odd, see the series claims). So U2 solves
//!
//! ```text
//! U″ − K̂U = −K̂S on [0, 2h],  U(0) = U(2h) = 0,
//! ```
//!
//! whose solution on [0, h] (matching value and slope at x = h with
//! B·sinh α(2h − x) beyond) is
//!
//! ```text
//! U2 = 2Υ1x − Υ1(h + tanh(αh)/α)·sinh(αx)/sinh(αh),
//! φ  = U1 + U2 = P·sinh(αx)/sinh(αh) + Q·x,
//!      P = V/2 − Υ1(h + tanh(αh)/α),  Q = 2Υ1.
//! ```
//!
//! Eq (30) is A·(sinh(αx)/sinh(αh) − x/h): it needs P = −Qh, i.e.
//!
//! ```text
//! Υ1 = Υ1* = −V / (2(h − tanh(αh)/α)) ≈ −(V/2h)(1 + λ_D/h),
//! ```
//!
//! and then φ(±h) = 0: the form of Eq (30) and the electrode values ±V/2
//! of Eq (19) exclude each other. Everything is linear in (V, Υ1), so the
//! verdict does not depend on the size of V. The residual
//! |P + Qh|/(|P| + |Q|h) is analytic (no grid: the Debye layer is
//! λ_D = 1/α ≈ 17 nm of h = 88.9 µm); the closed-form U2 is checked against
//! the printed series summed directly (b_k up to 30α) at two points.

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::model::hyperbolic::Mode;

/// What the Evidence 2 claims share: h, κe, Υ1, the input's peak and the
/// mode sinh(αx) with α = √K̂.
pub(super) struct Ctx {
    h: f64,
    kappa_e: f64,
    u1: f64,
    peak: f64,
    alpha: f64,
    mode: Mode,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let alpha = p.derived()?.k_hat.sqrt();
    Ok(Ctx {
        h: p.h,
        kappa_e: p.kappa_e,
        u1: p.upsilon[0],
        peak: inp.input.peak().max(1e-3),
        alpha,
        mode: Mode::Hyperbolic(alpha),
    })
}

impl Ctx {
    /// tanh(αh)/α.
    fn t(&self) -> f64 {
        (self.alpha * self.h).tanh() / self.alpha
    }

    /// (P, Q) of φ = P·sinh(αx)/sinh(αh) + Q·x at voltage `v` and Υ1 = `u1`.
    fn p_q(&self, v: f64, u1: f64) -> (f64, f64) {
        (0.5 * v - u1 * (self.h + self.t()), 2.0 * u1)
    }

    /// Υ1* = −V/(2(h − tanh(αh)/α)), the one Υ1 that gives Eq (30)'s form.
    fn u1_star(&self, v: f64) -> f64 {
        -v / (2.0 * (self.h - self.t()))
    }

    /// |P + Qh| / (|P| + |Q|h): zero exactly when φ has Eq (30)'s form.
    fn form_residual(&self, v: f64, u1: f64) -> f64 {
        let (p, q) = self.p_q(v, u1);
        let den = p.abs() + q.abs() * self.h;
        if den > 0.0 {
            (p + q * self.h).abs() / den
        } else {
            0.0
        }
    }

    /// The closed-form U2 of the 1D printed series at x ∈ [0, h].
    fn u2_closed(&self, x: f64, u1: f64) -> Result<f64> {
        let (r, _) = self.mode.ratios(x, self.h, "27")?;
        Ok(2.0 * u1 * x - u1 * (self.h + self.t()) * r)
    }

    /// The 1D printed series U2 = Σ a_k sin(b_k x) summed to b_k = 30α.
    fn u2_series(&self, x: f64, u1: f64) -> f64 {
        let (h, k_hat) = (self.h, self.alpha * self.alpha);
        let n = (30.0 * self.alpha * 2.0 * h / std::f64::consts::PI).ceil() as usize;
        let mut sum = 0.0;
        for k in 1..=n {
            let b = k as f64 * std::f64::consts::PI / (2.0 * h);
            // c_k = (2Υ1/h)∫_0^h x sin(bx) dx.
            let c = 2.0 * u1 / h * ((b * h).sin() / (b * b) - h * (b * h).cos() / b);
            sum += k_hat * c / (b * b + k_hat) * (b * x).sin();
        }
        sum
    }
}

const EQ30_FORM: &str = "Eq (20) reduced to x is Farinholt's Eq (30)";

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "evidence2",
    context,
    claims: &[
        ClaimDecl {
            id: "eq30_rho0_is_boundary_value",
            equations: "15, 30",
            statement: "ρ0 in Eq (30) is the boundary value of ρ at x = h",
            paper: "§II.B, after Eq (30): \"ρ0 is the boundary value of ρ(x,t) in x = h\"",
            regime: "Eq (30) itself, any V",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 2.0),
            eval: eq30_rho0_is_boundary_value,
        },
        ClaimDecl {
            id: "evidence2_eq30_form",
            equations: "20, 21, 22, 26, 27, 30",
            statement: EQ30_FORM,
            paper: "§II.B, Evidence 2: \"If we extend Eq 20 just for small amount of x variable (Means small deformation situation) and ignore y and z variables, it will be changed to\" Eq (30)",
            regime: "1D (y, z ignored, α̂1² = K̂), Ψ = Υ1x, the printed Eq (27) in its N → ∞ limit; any V (Eq 20 is linear in V and Υ1)",
            judgement: HoldsIf("Υ1 = −V/(2(h − tanh(√K̂h)/√K̂)) ≈ −(V/2h)(1 + λ_D/h): the printed series' 1D limit solves U″ − K̂U = −2K̂Υ1x on [0, h] (zero source on (h, 2h], U = 0 at x = 2h), and only this Υ1 cancels the V/2 of U1 at x = h"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: evidence2_eq30_form,
        },
        ClaimDecl {
            id: "eq30_meets_eq19",
            equations: "19, 30",
            statement: "φ of Eq (30) meets the electrode values φ(±h) = ±V/2 of Eq (19)",
            paper: "§II.B, Eqs (19), (30): Eq (30) is offered as the 1D case of Eq (20), whose boundary conditions are Eq (19)",
            regime: "1D, any V ≠ 0",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 1.0),
            eval: eq30_meets_eq19,
        },
    ],
};

/// (i) ρ(h) of Eq (30) in units of ρ0 (take ρ0 = 1): φ″ = ρ0 α² sinh(αx)/(κe α² sinh αh).
fn eq30_rho0_is_boundary_value(c: &Ctx) -> Result<Outcome> {
    let (s_h, _) = c.mode.ratios(c.h, c.h, "30")?;
    let rho_h = -c.kappa_e * (1.0 / c.kappa_e) * s_h; // −κe φ″(h)
    Ok(Outcome::measured(
        (rho_h - 1.0).abs(),
        "|ρ(h)/ρ0 − 1| with ρ = −κe ∂²φ/∂x² of Eq (30): the sign makes ρ(h) = −ρ0",
    ))
}

/// (ii) the exact 1D limit of Eq (20) under the printed Eq (27) against
/// the Eq (30) form, at Υ1* (the condition), with the scene's Υ1 in the detail.
fn evidence2_eq30_form(c: &Ctx) -> Result<Outcome> {
    let v = c.peak;
    let star = c.u1_star(v);
    let at_star = c.form_residual(v, star);
    let at_scene = c.form_residual(v, c.u1);
    // The closed-form U2 against the printed series summed directly.
    let ld = 1.0 / c.alpha;
    let mut worst: f64 = 0.0;
    for x in [0.5 * c.h, c.h - ld] {
        let (closed, series) = (c.u2_closed(x, star)?, c.u2_series(x, star));
        worst = worst.max((series - closed).abs() / (star * c.h).abs());
    }
    Ok(Outcome::measured(
        at_star,
        format!(
            "|P + Qh|/(|P| + |Q|h) of φ = P·sinh(αx)/sinh(αh) + Q·x (α = √K̂ = {:.4e} 1/m, λ_D = {:.3e} m, h = {:.4e} m) at Υ1* = {star:.6e} V/m for V = {v} V; the scene's Υ1 = {} V/m gives {at_scene:.4} (fails); the closed-form U2 matches the printed 1D series summed to b_k = 30α within {worst:.1e} of |Υ1*h| at x = h/2 and h − λ_D",
            c.alpha, ld, c.h, c.u1
        ),
    ))
}

/// (iii) Eq (30) vanishes at x = ±h whatever ρ0: against ±V/2, relative error 1.
fn eq30_meets_eq19(c: &Ctx) -> Result<Outcome> {
    let v = c.peak;
    let (s_h, _) = c.mode.ratios(c.h, c.h, "30")?;
    // φ(h)/(ρ0/(κe α²)) = sinh(αh)/sinh(αh) − h/h.
    let phi_h = s_h - 1.0;
    let want = 0.5 * v;
    Ok(Outcome::measured(
        (phi_h * want - want).abs() / want,
        format!(
            "|φ(h) − V/2|/(V/2) at V = {v} V: Eq (30) gives φ(±h) = (ρ0/κeα̂1²)(sinh α̂1h − sinh α̂1h) = {phi_h} for every ρ0 — a short circuit, whatever the amplitude"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipmc3d::params::Params;

    fn ctx() -> Ctx {
        let p = Params::default();
        let alpha = p.derived().unwrap().k_hat.sqrt();
        Ctx {
            h: p.h,
            kappa_e: p.kappa_e,
            u1: 1e3,
            peak: 2.3,
            alpha,
            mode: Mode::Hyperbolic(alpha),
        }
    }

    /// The closed-form 1D limit of the printed series is the series: the
    /// direct sum to b_k = 30α agrees to its truncation (≈ (α/b_K)², a few
    /// 1e-6 of Υ1h) in the bulk and inside the Debye layer.
    #[test]
    fn evidence2_closed_form_limit_is_the_printed_series() {
        let c = ctx();
        for x in [
            0.25 * c.h,
            0.5 * c.h,
            c.h - 5.0 / c.alpha,
            c.h - 1.0 / c.alpha,
        ] {
            let (a, b) = (c.u2_closed(x, c.u1).unwrap(), c.u2_series(x, c.u1));
            assert!((a - b).abs() < 1e-5 * c.u1 * c.h, "x = {x}: {a} vs {b}");
        }
        // U2 → 2Υ1x in the bulk (the source 2Ψ_odd), not Υ1x.
        let x = 0.5 * c.h;
        assert!((c.u2_closed(x, c.u1).unwrap() - 2.0 * c.u1 * x).abs() < 1e-12 * c.u1 * c.h);
    }

    /// The form residual is 0 at Υ1* for any V and scales out of V.
    #[test]
    fn evidence2_form_residual_zero_only_at_upsilon_star() {
        let c = ctx();
        for v in [1e-3, 2.3, -4.0] {
            assert!(c.form_residual(v, c.u1_star(v)) < 1e-14);
            assert!(c.form_residual(v, 0.5 * c.u1_star(v)) > 0.1);
        }
        let r1 = c.form_residual(1e-3, 1e3 * 1e-3);
        let r2 = c.form_residual(2.3, 1e3 * 2.3);
        assert!((r1 - r2).abs() < 1e-12, "{r1} vs {r2}");
    }
}
