//! Claims about φ \[paper Eqs (16), (19)–(26)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic,
};
use super::{sample_points, LedgerInputs, Verdict, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::face_limit::representation_factor;
use ipmc3d::model::potential::{Eq16Residual, Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::model::u1::U1;
use ipmc3d::model::wavenumbers::Wavenumbers;
use ipmc3d::params::{Derived, Params};
use ipmc3d::signal::VoltageInput;

const EQ16: &str = "§II.B, Eq (20): \"the calculated φ(x,y,z,t) using this method [separation of variables]\" is \"the answer of Eq (16)\"";
const EQ19: &str = "§II.B, Eq (19): \"the governing boundary conditions of this boundary problem\" — φ = ±V_I/2 at the clamp corners, ±a_L·V_I/2 at z = L";
const SOLVES_EQ16: &str = "φ of Eq (20) solves Eq (16)";
const MEETS_EQ19: &str = "φ of Eq (20) meets the corner values of Eq (19)";

/// What the φ claims share.
pub(super) struct Ctx {
    inp: LedgerInputs,
    d: Derived,
    /// The input's peak voltage, held constant.
    v: f64,
    /// The corner-consistent reading of Eq (21).
    opts: ModelOptions,
    /// The parameters with Ψ = 0.
    no_psi: Params,
    /// The series U2 at N and 2N harmonics, when Ψ ≠ 0.
    series: Option<Series>,
}

/// The model with the series, and its Eq (16) residuals at the sample
/// points for N and 2N harmonics (three claims read them).
struct Series {
    model: Model,
    at_n: Vec<Eq16Residual>,
    at_2n: Vec<Eq16Residual>,
}

impl Ctx {
    fn constant(&self) -> VoltageInput {
        VoltageInput::Constant { value: self.v }
    }
}

/// Eq (16)'s residual at every sample point at time `t`.
fn residuals(m: &Model, t: f64) -> Result<Vec<Eq16Residual>> {
    sample_points(m.params(), m.derived().debye_length())
        .into_iter()
        .map(|(x, y, z)| Ok(m.eq16_residual(Point::new(x, y, z, t))?))
        .collect()
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let v = inp.input.peak().max(1e-3);
    let opts = ModelOptions {
        z_factor: ZFactorReading::CornerConsistent,
        ..inp.options
    };
    let constant = VoltageInput::Constant { value: v };
    let series = if p.upsilon.iter().chain(&p.gamma).any(|c| *c != 0.0) {
        let model = Model::new(p, constant, opts)?;
        let at_n = residuals(&model, 0.0)?;
        let q = Params {
            harmonics: 2 * p.harmonics,
            ..p.clone()
        };
        let at_2n = residuals(&Model::new(&q, constant, opts)?, 0.0)?;
        Some(Series { model, at_n, at_2n })
    } else {
        None
    };
    Ok(Ctx {
        inp: inp.clone(),
        d: p.derived()?,
        v,
        opts,
        no_psi: Params {
            upsilon: [0.0; 8],
            gamma: [0.0; 3],
            ..p.clone()
        },
        series,
    })
}

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "potential",
    context,
    claims: &[
        ClaimDecl {
            id: "eq16_by_eq20_u1_lambda_model",
            equations: "16, 20, 21",
            statement: SOLVES_EQ16,
            paper: EQ16,
            regime: "constant V, U2 = 0 (Ψ = 0); k1, λ \"constant coefficients\" left free",
            judgement: HoldsIf("λ = K − dK̂ (the paper fixes no λ; with K̂ = a² this is λ = 0)"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: |c| u1_lambda(c, None),
        },
        ClaimDecl {
            id: "eq16_by_eq20_u1_lambda_one_per_s",
            equations: "16, 20, 21",
            statement: SOLVES_EQ16,
            paper: EQ16,
            regime: "constant V, U2 = 0",
            judgement: OutOfScope("the paper fixes no λ; λ = 1/s is our choice, showing λ = K − dK̂ is necessary"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::OutOfScope, 1.41928e-05),
            eval: |c| u1_lambda(c, Some(1.0)),
        },
        ClaimDecl {
            id: "eq16_by_eq20_u1_lambda_k",
            equations: "16, 20, 21",
            statement: SOLVES_EQ16,
            paper: EQ16,
            regime: "constant V, U2 = 0",
            judgement: OutOfScope("the paper fixes no λ; λ = K is our choice, showing λ = K − dK̂ is necessary"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::OutOfScope, 0.333333),
            eval: |c| u1_lambda(c, Some(c.d.k)),
        },
        ClaimDecl {
            id: "eq16_by_eq20_time_varying_input",
            equations: "16, 20, 21",
            statement: SOLVES_EQ16,
            paper: EQ16,
            regime: "V_I(t) time-varying: U1(x,y,z,t) of Eq (21) carries V_I(t), the paper's sine/chirp/PRBS inputs",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 3.85522e-06),
            eval: time_varying_input,
        },
        ClaimDecl {
            id: "eq16_by_eq20_with_u2",
            equations: "16, 20, 22, 27",
            statement: SOLVES_EQ16,
            paper: EQ16,
            regime: "the series U2 of Eq (22) has N → ∞ terms",
            judgement: OutOfScope("a truncation (N = harmonics per axis) is tested; the truncated series is not the series — see eq16_by_eq20_with_u2_n_to_inf (the limit) and eq16_by_eq20_with_u2_termwise_trend"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::OutOfScope, 1.0),
            eval: with_u2,
        },
        ClaimDecl {
            id: "eq16_by_eq20_with_u2_termwise_trend",
            equations: "16, 20, 22, 27",
            statement: "the termwise Eq (16) residual of the truncated series U2_N falls as N grows",
            paper: EQ16,
            regime: "finite N, N → 2N, the truncated series differentiated term by term",
            judgement: OutOfScope("the paper claims the limit (eq16_by_eq20_with_u2_n_to_inf), not that the termwise-differentiated truncation converges; ∇² of the k-th term grows as k² against its 1/k coefficient"),
            threshold: 0.9,
            pin: pin(Verdict::OutOfScope, 1.32376),
            eval: with_u2_termwise_trend,
        },
        ClaimDecl {
            id: "eq16_by_eq20_with_u2_n_to_inf",
            equations: "16, 20, 22, 27, 29",
            statement: "φ of Eq (20) with the series U2 (N → ∞) solves Eq (16)",
            paper: EQ16,
            regime: "N → ∞: the limit S_N → R of the x-series, constant V, interior points",
            judgement: HoldsIf("Ψ_odd harmonic (∇²R = 0): γ3 = 0 under the printed Eq (29), whose γ3·x·z²/2 is its only odd term with ∇² ≠ 0, or the symmetric γ3 reading"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: with_u2_n_to_inf,
        },
        ClaimDecl {
            id: "eq19_corners_printed",
            equations: "19, 20, 21",
            statement: MEETS_EQ19,
            paper: EQ19,
            regime: "t = 0, constant V, Eq (21) as printed",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 18.248),
            eval: |c| corners(c, ZFactorReading::Printed),
        },
        ClaimDecl {
            id: "eq19_corners_corner_consistent",
            equations: "19, 20, 21",
            statement: MEETS_EQ19,
            paper: EQ19,
            regime: "t = 0, constant V",
            judgement: HoldsIf("Eq (21)'s z-factor read c3·sinh α̂3z + cosh α̂3z (not the printed c3(sinh + cosh)), k1 = 1"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: |c| corners(c, ZFactorReading::CornerConsistent),
        },
        ClaimDecl {
            id: "eq19_corners_eq53_consistent",
            equations: "19, 20, 21",
            statement: MEETS_EQ19,
            paper: EQ19,
            regime: "t = 0, constant V, Eq (21)'s z-factor as Eq (53) integrates it (c3·sinh α̂3z)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 9.52683),
            eval: |c| corners(c, ZFactorReading::Eq53Consistent),
        },
        ClaimDecl {
            id: "eq26_identity",
            equations: "23, 24, 25, 26",
            statement: "α̂1² + α̂2² + α̂3² = K̂",
            paper: "§II.B, Eq (26): α̂1, α̂2, α̂3 \"have to always satisfy the following condition\"",
            regime: "any a_L",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq26_identity,
        },
    ],
};

/// max over the sample points of |R|/scale for Eq (16), or undefined when
/// the field vanishes at every point (nothing to measure).
fn eq16_max(r: &[Eq16Residual], detail: String) -> Outcome {
    let mut worst: Option<f64> = None;
    for r in r {
        if r.scale > 0.0 {
            worst = Some(worst.unwrap_or(0.0).max(r.residual.abs() / r.scale));
        }
    }
    match worst {
        Some(w) => Outcome::measured(w, detail),
        None => Outcome::undefined(format!(
            "the field vanishes at every sample point; {detail}"
        )),
    }
}

/// U2 = 0, constant V, at λ (`None`: the model's K − dK̂).
fn u1_lambda(c: &Ctx, lambda: Option<f64>) -> Result<Outcome> {
    let (p, d, v) = (&c.inp.params, &c.d, c.v);
    let q = Params {
        lambda: lambda.or(p.lambda),
        ..c.no_psi.clone()
    };
    let m = Model::new(&q, c.constant(), c.opts)?;
    let lam = m.derived().lambda;
    Ok(eq16_max(
        &residuals(&m, 0.0)?,
        format!(
            "U2 = 0, constant V = {v} V, t = 0, λ = {lam:.4e} 1/s (K − dK̂ = {:.4e}): max |∂tψ − d∇²ψ + Kψ| / (|∂tψ| + d|∇²ψ| + K|ψ|) over 45 points",
            d.k - p.d * d.k_hat
        ),
    ))
}

/// A time-varying input: separation of variables assumed V constant.
fn time_varying_input(c: &Ctx) -> Result<Outcome> {
    let input = c.inp.input;
    let m = Model::new(&c.no_psi, input, c.opts)?;
    let t = 1.3;
    Ok(eq16_max(
        &residuals(&m, t)?,
        format!(
            "U2 = 0, the scene's input at t = {t} s (V = {:.3} V, dV/dt = {:.3} V/s): U1 ∝ V_I(t) adds K̂·∂tU1 to ∂tψ, which Eq (16) does not balance",
            input.at(t),
            input.derivative(t)
        ),
    ))
}

/// With the series: ∇⁴U2 ≠ (K − λ)/d ∇²U2 unless ∇²S_N = 0.
fn with_u2(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    Ok(eq16_max(
        &s.at_n,
        format!(
            "constant V, Ψ of the scene, N = {}: the U2 part leaves dK̂·∇²S_N (S_N the truncated source)",
            c.inp.params.harmonics
        ),
    ))
}

/// The claim is about the series (N → ∞). Termwise: does the residual
/// dK̂·∇²S_N of the truncated series fall with N? (It cannot: ∇² of the
/// k-th term carries k² against a 1/k decay of its coefficient.)
fn with_u2_termwise_trend(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    let worst = |r: &[Eq16Residual]| r.iter().fold(0.0f64, |w, r| w.max(r.residual.abs()));
    let (r1, r2) = (worst(&s.at_n), worst(&s.at_2n));
    let n = c.inp.params.harmonics;
    Ok(Outcome::measured(
        r2 / r1,
        format!(
            "convergence factor max|R_2N| / max|R_N| of the absolute Eq (16) residual dK̂·∇²S_N over 45 interior points, N = {n}: {r1:.3e} → {r2:.3e}"
        ),
    ))
}

/// The limit: S_N → R (the function the x-series represents,
/// `ipmc3d::model::face_limit`), so ∇²U2 = K̂(U2 − R) and Eq (16) leaves
/// d·K̂·k1e^{−λt}·∇²R (with λ = K − dK̂). Ψ has powers ≤ 2, so ∇²R is exact.
fn with_u2_n_to_inf(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    let (p, m) = (&c.inp.params, &s.model);
    let k_hat = m.derived().k_hat;
    let tau = m.time_factor(0.0);
    let lap_r = |x: f64, y: f64, z: f64| -> f64 {
        let psi = m.psi_polynomial();
        let (c, terms) = match representation_factor(c.opts.coefficients) {
            Some(c) => (c, psi.odd_in_x().terms().to_vec()),
            None => (1.0, psi.terms().to_vec()),
        };
        c * terms
            .iter()
            .map(|t| {
                let v = |u: f64, k: u8| u.powi(k as i32);
                let mut l = 0.0;
                if t.px == 2 {
                    l += 2.0 * v(y, t.py) * v(z, t.pz);
                }
                if t.py == 2 {
                    l += 2.0 * v(x, t.px) * v(z, t.pz);
                }
                if t.pz == 2 {
                    l += 2.0 * v(x, t.px) * v(y, t.py);
                }
                t.coef * l
            })
            .sum::<f64>()
    };
    let mut worst: f64 = 0.0;
    for ((x, y, z), r) in sample_points(p, m.derived().debye_length())
        .into_iter()
        .zip(&s.at_2n)
    {
        let res = p.d * k_hat * tau * lap_r(x, y, z);
        if r.scale > 0.0 {
            worst = worst.max(res.abs() / r.scale);
        }
    }
    Ok(Outcome::measured(
        worst,
        format!(
            "the limit S_N → R = c_x·Ψ_odd (R = Ψ on the complete basis) leaves d·K̂·k1e^{{−λt}}·∇²R in Eq (16); max over 45 interior points of its size relative to the Eq (16) scale at N = {}; the FD confirms it (scene series-limit: with the limit's face data the gap falls as N^−1.7)",
            2 * p.harmonics
        ),
    ))
}

/// Eq (19): the corner values, for one reading of Eq (21).
fn corners(c: &Ctx, reading: ZFactorReading) -> Result<Outcome> {
    let (p, d, v) = (&c.inp.params, &c.d, c.v);
    let u1 = match U1::new(p, d, reading, v) {
        Ok(u1) => u1,
        Err(e) => return Ok(Outcome::undefined_in("19, 21", MEETS_EQ19, e.to_string())),
    };
    let a_l = u1.a_l();
    let s = p.k1 * (-d.lambda * 0.0f64).exp();
    let mut worst: f64 = 0.0;
    for (x, sign) in [(p.h, 1.0), (-p.h, -1.0)] {
        for y in [0.0, p.w] {
            for (z, att) in [(0.0, 1.0), (p.l, a_l)] {
                let want = sign * att * 0.5 * v;
                let got = s * u1.eval(x, y, z)?.value;
                worst = worst.max((got - want).abs() / want.abs());
            }
        }
    }
    Ok(Outcome::measured(
        worst,
        format!(
            "max relative corner error over the 8 corners at t = 0, V = {v} V, a_L = {a_l}, k1 = {}",
            p.k1
        ),
    ))
}

/// Eq (26) at the input's a_L.
fn eq26_identity(c: &Ctx) -> Result<Outcome> {
    let (p, d) = (&c.inp.params, &c.d);
    let w = Wavenumbers::new(p, d, p.a_l.at(c.v));
    Ok(Outcome::measured(
        w.eq26_residual(d.k_hat),
        format!(
            "holds by construction of Eq (23); α̂3² = {:.4e} 1/m² ({} for a_L > 4W/L = {:.4})",
            w.alpha3_sq,
            if w.alpha3_sq < 0.0 {
                "negative"
            } else {
                "positive; negative"
            },
            Wavenumbers::a_l_threshold(p)
        ),
    ))
}
