//! Claims about the transport equations \[paper Eqs (10)–(18)\].

use super::{Claim, LedgerInputs, IDENTITY_TOL};
use crate::error::Result;

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let d = p.derived()?;
    let mut out = Vec::new();

    // Eq (14) from Eq (12)–(13): K = d·F·(F C⁻ K̃/κe).
    let from_eq12 = p.d * p.faraday * (p.faraday * p.c_minus * d.k_tilde / p.kappa_e);
    out.push(Claim::measured(
        "eq14_from_eq12",
        "12, 13, 14",
        "K = F²C⁻dK̃/κe follows from Eq (12) with Eqs (4), (5)",
        (from_eq12 - d.k).abs() / d.k,
        IDENTITY_TOL,
        "relative difference of d·F·(FC⁻K̃/κe) and Eq (14)",
    ));

    // Evidence 1: Eq (16) in 1D is Eq (17) with a² = K/d.
    out.push(Claim::measured(
        "evidence1_eq17",
        "16, 17, 18",
        "Eq (16) restricted to x is Nemat-Nasser's Eq (17) with a of Eq (18)",
        (d.k / p.d - d.a * d.a).abs() / (d.a * d.a),
        IDENTITY_TOL,
        "relative difference |K/d − a²|/a²",
    ));

    // Eq (10): the paper drops term 2 as 5e-10 of term 1, yet Eq (12) keeps
    // term 2 and drops term 1. On the 1D Debye profile φ = (V/2)sinh(ax)/sinh(ah)
    // at the electrode, |term 2 / term 1| = F C⁻ a²(V/2) / (κe a⁴ V²/2) = RT/(F V).
    let v = inp.input.peak().max(1e-3);
    let phi = 0.5 * v;
    let e = -0.5 * v * d.a / (d.a * p.h).tanh(); // −φ′(h)
    let rho = -p.kappa_e * d.a * d.a * phi; // Eq (15) on the Debye profile
    let grad_rho = -p.kappa_e * d.a * d.a * (-e);
    let term1 = d.k_tilde * (grad_rho * e + rho * rho / p.kappa_e);
    let term2 = p.faraday * p.c_minus / p.kappa_e * d.k_tilde * rho;
    let ratio = (term2 / term1).abs();
    out.push(Claim::measured(
        "eq10_term2_over_term1",
        "10, 12",
        "term 2 / term 1 of Eq (10) is of order 5e-10, so term 2 is dropped",
        ratio,
        1e-6,
        format!(
            "|term2/term1| = {ratio:.3e} at x = h on the linear Debye profile, V = {v} V \
             (= RT/(FV) = {:.3e}): term 1 — the nonlinear one Eq (12) drops — dominates \
             for V ≫ RT/F = {:.1} mV, and Eq (12) keeps the term the text says is dropped",
            p.gas_constant * p.temperature / (p.faraday * v),
            1e3 * p.gas_constant * p.temperature / p.faraday
        ),
    ));
    Ok(out)
}
