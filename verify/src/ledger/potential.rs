//! Claims about φ \[paper Eqs (16), (19)–(26)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic, UNDEFINED,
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
            id: "eq16_by_eq20_with_u2_n_to_inf_gamma3",
            equations: "16, 20, 22, 27, 29",
            statement: "φ of Eq (20) with the series U2 (N → ∞) solves Eq (16)",
            paper: EQ16,
            regime: "N → ∞, constant V, interior points; the scene's Ψ plus γ3 = 1e6 V/m³ under the printed Eq (29) (γ3·x·z²/2, odd in x, ∇² = γ3·x)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 6.4559e-07),
            eval: with_u2_n_to_inf_gamma3,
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
        ClaimDecl {
            id: "eq19_unique",
            equations: "16, 19, 20, 22",
            statement: "the eight corner values of Eq (19) fix φ (the boundary problem has one solution)",
            paper: EQ19,
            regime: "t = 0, constant V; Eq (16) is 4th order in space, Eq (19) gives values at 8 points",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 0.150349),
            eval: eq19_unique,
        },
        ClaimDecl {
            id: "eq19_face_uniform",
            equations: "19, 21",
            statement: "U1 of Eq (21) is uniform across the electrode face's width: φ(h, W/2, z) = φ(h, 0, z)",
            paper: "§II.B, after Eq (19): for perfect electrodes \"the voltage of the clamp region is constant across the whole surface of electrodes\"; a_L models only the attenuation \"along the z-axis\"",
            regime: "t = 0, constant V, Eq (21) read as meeting Eq (19) (corner-consistent), any z",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 0.0256218),
            eval: eq19_face_uniform,
        },
        ClaimDecl {
            id: "eq19_face_uniform_u2",
            equations: "19, 20, 22",
            statement: "U2 of Eq (22) adds nothing on the electrode faces x = ±h (φ there is U1's)",
            paper: EQ19,
            regime: "t = 0, the scene's Ψ, N harmonics, points of the face x = h",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 0.0960234),
            eval: eq19_face_uniform_u2,
        },
        ClaimDecl {
            id: "eq20_modes_separable",
            equations: "16, 20, 22",
            statement: "each mode a_mnp·Ξ_mnp of U2, like U1, is a separated solution of Eq (16) with Eq (20)'s one time factor k1e^{−λt}",
            paper: "§II.B, Eq (20): \"The method that we have chosen to solve Eq (16) is the separation of variables method\", one factor k1e^{−λt} for U1 + U2",
            regime: "the modes of Eq (22) with m, n, p < N; λ the one that U1 needs (K − dK̂)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 1.0),
            eval: eq20_modes_separable,
        },
        ClaimDecl {
            id: "khat_defined",
            equations: "23, 26, 27, 42, 53, 58",
            statement: "K̂ of Eqs (23), (26), (27), (42), (53), (58) is defined",
            paper: "§II.B, Eqs (23)–(27): K̂ enters α̂1, Eq (26) and a_mnp; it is not in the nomenclature, the text or Tables 1–2",
            regime: "the paper as printed",
            judgement: HoldsIf("K̂ read as a² = F²C⁻(1 − C⁻ΔV)/(RTκe) of Eq (18), the ledger's default (`K_hat`: null), which makes λ = K − dK̂ = 0"),
            threshold: IDENTITY_TOL,
            pin: UNDEFINED,
            eval: khat_defined,
        },
        ClaimDecl {
            id: "eq24_mu_range",
            equations: "24",
            statement: "α̂2 = (μ/W)·ln(1 − 1/μ²) of Eq (24) is real and finite for μ > 1 and not for 0 < μ ≤ 1, as §II.B requires (μ \"should be bigger than 1\")",
            paper: "§II.B, after Eq (25): \"μ is a constant coefficient that it should be bigger than 1\"",
            regime: "μ ∈ {0.5, 0.9, 1, 1 + 1e-9, 1.5, 2.4 (Table 2), 10}",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq24_mu_range,
        },
        ClaimDecl {
            id: "eq25_alpha3_at_aL_1",
            equations: "19, 21, 25",
            statement: "α̂3 of Eq (25) is real for perfect electrodes, a_L = 1",
            paper: "§II.B, after Eq (19): a_L ∈ (0, 1], \"1 means that the electrodes have perfect conductivity\"",
            regime: "a_L = 1, Table 1's W, L",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: UNDEFINED,
            eval: eq25_alpha3_at_al_1,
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

/// max over the sample points of |d·K̂·k1e^{−λt}·∇²R| relative to the
/// Eq (16) scale of `at_2n`, for the model `m`'s Ψ.
fn limit_residual(c: &Ctx, m: &Model, at_2n: &[Eq16Residual]) -> f64 {
    let p = m.params();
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
        .zip(at_2n)
    {
        let res = p.d * k_hat * tau * lap_r(x, y, z);
        if r.scale > 0.0 {
            worst = worst.max(res.abs() / r.scale);
        }
    }
    worst
}

/// The limit: S_N → R (the function the x-series represents,
/// `ipmc3d::model::face_limit`), so ∇²U2 = K̂(U2 − R) and Eq (16) leaves
/// d·K̂·k1e^{−λt}·∇²R (with λ = K − dK̂). Ψ has powers ≤ 2, so ∇²R is exact.
fn with_u2_n_to_inf(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    Ok(Outcome::measured(
        limit_residual(c, &s.model, &s.at_2n),
        format!(
            "the limit S_N → R = c_x·Ψ_odd (R = Ψ on the complete basis) leaves d·K̂·k1e^{{−λt}}·∇²R in Eq (16); max over 45 interior points of its size relative to the Eq (16) scale at N = {}; the FD confirms it (scene series-limit: with the limit's face data the gap falls as N^−1.7)",
            2 * c.inp.params.harmonics
        ),
    ))
}

/// γ3 of the γ3 case \[V/m³\]: γ3·h·L²/2 ≈ 0.035 V, the size of Υ1·h.
const GAMMA3: f64 = 1e6;

/// The same limit with γ3 ≠ 0: ∇²R = c_x·γ3·x ≠ 0 under the printed Eq (29).
fn with_u2_n_to_inf_gamma3(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let q = Params {
        gamma: [p.gamma[0], p.gamma[1], GAMMA3],
        harmonics: 2 * p.harmonics,
        ..p.clone()
    };
    let m = Model::new(&q, c.constant(), c.opts)?;
    let at_2n = residuals(&m, 0.0)?;
    Ok(Outcome::measured(
        limit_residual(c, &m, &at_2n),
        format!(
            "as eq16_by_eq20_with_u2_n_to_inf with γ3 = {GAMMA3:e} V/m³ added ({} reading of Eq 29): the limit leaves d·K̂·k1e^{{−λt}}·c_x·γ3·x, whose size relative to the Eq (16) scale at N = {} is the residual — the condition γ3 = 0 of eq16_by_eq20_with_u2_n_to_inf is needed",
            c.opts.psi.name(),
            q.harmonics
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

/// Eq (19) fixes φ only at 8 corners: U2 vanishes at all of them (each Ξ
/// has sin((n+1)πy/W) and sin((p+1)πz/L), zero at y ∈ {0, W}, z ∈ {0, L})
/// and is non-zero inside, so φ = U1 + U2 and φ = U1 meet Eq (19) alike.
fn eq19_unique(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    let (p, v) = (&c.inp.params, c.v);
    let u2 = s.model.series();
    let mut corner: f64 = 0.0;
    for x in [p.h, -p.h] {
        for y in [0.0, p.w] {
            for z in [0.0, p.l] {
                corner = corner.max(u2.point(x, y, z)?.value.abs());
            }
        }
    }
    let mut inside: f64 = 0.0;
    for (x, y, z) in sample_points(p, c.d.debye_length()) {
        inside = inside.max(u2.point(x, y, z)?.value.abs());
    }
    Ok(Outcome::measured(
        inside / (0.5 * v),
        format!(
            "two fields meet the 8 corner values: φ = U1 + U2 and φ = U1 (both solve Eq 16 in the limit of eq16_by_eq20_with_u2_n_to_inf); their difference U2 is {corner:.1e} V at the corners and up to {inside:.4} V at the 45 interior points (the scene's Ψ, N = {}); residual max|U2|/(V/2), V = {v} V. Any Ψ gives another: 8 point values cannot fix a 4th-order problem in 3D",
            p.harmonics
        ),
    ))
}

/// U1's y-factor (1 − cosh α̂2W)/sinh(α̂2W)·sinh(α̂2y) + cosh(α̂2y) =
/// cosh(α̂2(y − W/2))/cosh(α̂2W/2): 1 at y = 0, W and sech(α̂2W/2) at W/2.
fn eq19_face_uniform(c: &Ctx) -> Result<Outcome> {
    let (p, d, v) = (&c.inp.params, &c.d, c.v);
    let u1 = U1::new(p, d, ZFactorReading::CornerConsistent, v)?;
    let mut worst: f64 = 0.0;
    for z in [0.0, 0.5 * p.l, p.l] {
        let edge = u1.eval(p.h, 0.0, z)?.value;
        let mid = u1.eval(p.h, 0.5 * p.w, z)?.value;
        worst = worst.max((1.0 - mid / edge).abs());
    }
    let a2 = u1.wavenumbers().alpha2;
    Ok(Outcome::measured(
        worst,
        format!(
            "max over z ∈ {{0, L/2, L}} of |1 − φ(h, W/2, z)/φ(h, 0, z)| for U1 (corner-consistent Eq 21, V = {v} V): the y-factor is cosh(α̂2(y − W/2))/cosh(α̂2W/2), so the face sags by 1 − sech(α̂2W/2) = {:.6} (α̂2 = {a2:.4} 1/m, μ = {}) at mid-width, for every z; the U2 part on the face is eq19_face_uniform_u2",
            1.0 - 1.0 / (0.5 * a2 * p.w).cosh(),
            p.mu
        ),
    ))
}

/// U2 on the face x = h: sin((m+1)π/2) = ±1 for even m, so the series does
/// not vanish there.
fn eq19_face_uniform_u2(c: &Ctx) -> Result<Outcome> {
    let Some(s) = &c.series else {
        return Ok(Outcome::Absent);
    };
    let (p, v) = (&c.inp.params, c.v);
    let u2 = s.model.series();
    let mut worst: f64 = 0.0;
    for y in [0.2 * p.w, 0.5 * p.w, 0.85 * p.w] {
        for z in [0.1 * p.l, 0.5 * p.l, 0.9 * p.l] {
            worst = worst.max(u2.point(p.h, y, z)?.value.abs());
        }
    }
    Ok(Outcome::measured(
        worst / (0.5 * v),
        format!(
            "max |U2(h, y, z)|/(V/2) over 3 × 3 face points (the scene's Ψ, N = {}, V = {v} V): U2 = {worst:.4} V on the electrode face — the x-basis sin((m+1)πx/2h) is ±1 at x = h for even m, so U2 moves the face potential by a Ψ-dependent amount that varies over y and z",
            p.harmonics
        ),
    ))
}

/// A mode T(t)·Ξ with ∇²Ξ = −k²Ξ solves Eq (16) iff T′ = −(K + d·k²)T, so
/// mode (m, n, p) needs λ_mnp = K + d·k²_mnp; U1 (∇²U1 = K̂U1) needs
/// λ = K − dK̂.
fn eq20_modes_separable(c: &Ctx) -> Result<Outcome> {
    let (p, d) = (&c.inp.params, &c.d);
    let n = p.harmonics;
    let pi = std::f64::consts::PI;
    let k2 = |m: usize, nn: usize, q: usize| {
        ((m + 1) as f64 * pi / (2.0 * p.h)).powi(2)
            + ((nn + 1) as f64 * pi / p.w).powi(2)
            + ((q + 1) as f64 * pi / p.l).powi(2)
    };
    let lam = d.lambda;
    let (lo, hi) = (d.k + p.d * k2(0, 0, 0), d.k + p.d * k2(n - 1, n - 1, n - 1));
    let worst = [lo, hi]
        .iter()
        .map(|l| (l - lam).abs() / l.abs().max(lam.abs()))
        .fold(0.0, f64::max);
    Ok(Outcome::measured(
        worst,
        format!(
            "max over the modes m, n, p < {n} of |λ_mnp − λ|/max(λ_mnp, |λ|), λ_mnp = K + d·k²_mnp from {lo:.6e} to {hi:.6e} 1/s (relative spread {:.2e}: every mode its own rate), λ = K − dK̂ = {lam:.4e} 1/s for U1 (K = {:.4e} 1/s): the U2 modes decay in 1/K ≈ {:.1} µs while U1 stays — no single k1e^{{−λt}} fits U1 and the modes",
            (hi - lo) / lo,
            d.k,
            1e6 / d.k
        ),
    ))
}

/// K̂ is used and never defined.
fn khat_defined(c: &Ctx) -> Result<Outcome> {
    let d = &c.d;
    Ok(Outcome::undefined(format!(
        "K̂ enters α̂1 (Eq 23), Eq (26), a_mnp (Eq 27), σ (Eq 42) and M (Eqs 53, 58) but is never defined, not in the nomenclature and not in Tables 1–2; every K̂-dependent number of the ledger is at K̂ = {:.4e} 1/m² (= a² = K/d, λ_D = 1/√K̂ = {:.3e} m); another K̂ moves α̂1, λ = K − dK̂ and the series",
        d.k_hat,
        1.0 / d.k_hat.sqrt()
    )))
}

/// α̂2 real and finite exactly when μ > 1 (for μ > 0).
fn eq24_mu_range(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let mus = [0.5, 0.9, 1.0, 1.0 + 1e-9, 1.5, 2.4, 10.0];
    let mut wrong = 0usize;
    let mut shown = Vec::new();
    for mu in mus {
        let q = Params { mu, ..p.clone() };
        let a2w = Wavenumbers::new(&q, &c.d, 0.5).alpha2 * q.w;
        if a2w.is_finite() != (mu > 1.0) {
            wrong += 1;
        }
        shown.push(format!("μ = {mu}: α̂2W = {a2w:.4}"));
    }
    Ok(Outcome::measured(
        wrong as f64 / mus.len() as f64,
        format!(
            "fraction of the μ where (α̂2 real and finite) ≠ (μ > 1): {}; μ < 1 makes 1 − 1/μ² < 0 (α̂2 complex, no real U1), μ = 1 makes α̂2 = −∞, μ → 1⁺ makes |α̂2|W → ∞ and μ → ∞ makes α̂2W → −1/μ → 0 (uniform across the width); μ < −1 would also be real (the true condition is μ² > 1)",
            shown.join(", ")
        ),
    ))
}

/// a_L = 1: ln(4W/L) < 0 for L > 4W, so α̂3² < 0.
fn eq25_alpha3_at_al_1(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let w = Wavenumbers::new(p, &c.d, 1.0);
    let beta = (-w.alpha3_sq).max(0.0).sqrt();
    // The continuation α̂3 = iβ of the corner-consistent z-factor:
    // Z = cos βz + ((a_L − cos βL)/sin βL)·sin βz, real; the printed
    // c3(sinh + cosh) continues to a complex Z.
    let c3 = (1.0 - (beta * p.l).cos()) / (beta * p.l).sin();
    let (mut peak, mut at) = (0.0f64, 0.0);
    for i in 0..=1000 {
        let z = p.l * i as f64 / 1000.0;
        let zf = (beta * z).cos() + c3 * (beta * z).sin();
        if zf > peak {
            (peak, at) = (zf, z);
        }
    }
    Ok(Outcome::undefined(format!(
        "α̂3² = (2/(WL))·ln(4W/L) = {:.4e} 1/m² < 0 at a_L = 1 (negative for every a_L > 4W/L = {:.4}): α̂3 = iβ, β = {beta:.4e} 1/m (βL = {:.4}); the printed z-factor c3(sinh + cosh) continues to a complex φ; the corner-consistent one continues to Z = cos βz + tan(βL/2)·sin βz, which peaks at {peak:.6} (sec(βL/2) = {:.6}) at z = {:.4} L — the 'perfect conductor' raises mid-strip φ {:.1} % above the clamp value",
        w.alpha3_sq,
        Wavenumbers::a_l_threshold(p),
        beta * p.l,
        1.0 / (0.5 * beta * p.l).cos(),
        at / p.l,
        100.0 * (peak - 1.0)
    )))
}
