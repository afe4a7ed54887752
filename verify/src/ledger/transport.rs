//! Claims about the transport equations \[paper Eqs (10)–(18)\].

use super::decl::{pin, ClaimDecl, Judgement::InScope, Outcome, Topic};
use super::Verdict;
use super::{LedgerInputs, IDENTITY_TOL, LINEAR};
use crate::error::Result;
use ipmc3d::params::{Derived, Params};

/// What the transport claims share: the parameters, their derived
/// constants and the input's peak voltage.
pub(super) struct Ctx {
    p: Params,
    d: Derived,
    v: f64,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    Ok(Ctx {
        p: inp.params.clone(),
        d: inp.params.derived()?,
        v: inp.input.peak().max(1e-3),
    })
}

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "transport",
    context,
    claims: &[
        ClaimDecl {
            id: "eq14_from_eq12",
            equations: "12, 13, 14",
            statement: "K = F²C⁻dK̃/κe follows from Eq (12) with Eqs (4), (5)",
            paper: "§II.A, Eqs (13)–(14): \"using a combination of equations (12), (5) and (4) we can find a PDE for … ρ\", K = F²C⁻dκe⁻¹K̃",
            regime: LINEAR,
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq14_from_eq12,
        },
        ClaimDecl {
            id: "evidence1_eq17",
            equations: "16, 17, 18",
            statement: "Eq (16) restricted to x is Nemat-Nasser's Eq (17) with a of Eq (18)",
            paper: "§II.A, Evidence 1: \"If we extend Eq (16) just for x variable, easily it will be changed to (17)\", a of Eq (18)",
            regime: "1D (x only)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: evidence1_eq17,
        },
        ClaimDecl {
            id: "eq10_term2_over_term1",
            equations: "10, 12",
            statement: "term 2 / term 1 of Eq (10) is of order 5e-10, so term 2 is dropped",
            paper: "§II.A, after Eq (11): \"the ratio between the term 2 and term 1 is on the order of 5×10⁻¹⁰ … so we can ignore term 2\"",
            regime: "stated without condition; tested at the paper's operating point V = 2.3 V (Figs 4–6)",
            judgement: InScope,
            threshold: 1e-6,
            pin: pin(Verdict::Fails, 0.0109806),
            eval: eq10_term2_over_term1,
        },
    ],
};

/// Eq (14) from Eq (12)–(13): K = d·F·(F C⁻ K̃/κe).
fn eq14_from_eq12(c: &Ctx) -> Result<Outcome> {
    let (p, d) = (&c.p, &c.d);
    let from_eq12 = p.d * p.faraday * (p.faraday * p.c_minus * d.k_tilde / p.kappa_e);
    Ok(Outcome::measured(
        (from_eq12 - d.k).abs() / d.k,
        "relative difference of d·F·(FC⁻K̃/κe) and Eq (14)",
    ))
}

/// Evidence 1: Eq (16) in 1D is Eq (17) with a² = K/d.
fn evidence1_eq17(c: &Ctx) -> Result<Outcome> {
    let (p, d) = (&c.p, &c.d);
    Ok(Outcome::measured(
        (d.k / p.d - d.a * d.a).abs() / (d.a * d.a),
        "relative difference |K/d − a²|/a²",
    ))
}

/// Eq (10): the paper drops term 2 as 5e-10 of term 1, yet Eq (12) keeps
/// term 2 and drops term 1. On the 1D Debye profile φ = (V/2)sinh(ax)/sinh(ah)
/// at the electrode, |term 2 / term 1| = F C⁻ a²(V/2) / (κe a⁴ V²/2) = RT/(F V).
fn eq10_term2_over_term1(c: &Ctx) -> Result<Outcome> {
    let (p, d, v) = (&c.p, &c.d, c.v);
    let phi = 0.5 * v;
    let e = -0.5 * v * d.a / (d.a * p.h).tanh(); // −φ′(h)
    let rho = -p.kappa_e * d.a * d.a * phi; // Eq (15) on the Debye profile
    let grad_rho = -p.kappa_e * d.a * d.a * (-e);
    let term1 = d.k_tilde * (grad_rho * e + rho * rho / p.kappa_e);
    let term2 = p.faraday * p.c_minus / p.kappa_e * d.k_tilde * rho;
    let ratio = (term2 / term1).abs();
    Ok(Outcome::measured(
        ratio,
        format!(
            "|term2/term1| = {ratio:.3e} at x = h on the linear Debye profile, V = {v} V \
             (= RT/(FV) = {:.3e}): term 1 — the nonlinear one Eq (12) drops — dominates \
             for V ≫ RT/F = {:.1} mV, and Eq (12) keeps the term the text says is dropped",
            p.gas_constant * p.temperature / (p.faraday * v),
            1e3 * p.gas_constant * p.temperature / p.faraday
        ),
    ))
}
