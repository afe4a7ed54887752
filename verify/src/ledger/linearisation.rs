//! The linearisation of the transport at the paper's operating voltage
//! \[paper Eqs (10)–(12)\], measured against the nonlinear PNP ground truth
//! ([`ipmc3d::pnp`]).

use super::decl::{pin, ClaimDecl, Judgement::InScope, Outcome, Topic};
use super::{LedgerInputs, Verdict};
use crate::error::Result;
use ipmc3d::pnp::{equilibrium, linear_charge, sweep_axis, Pnp1d};

/// Cells of the graded axis: coarse (FV charge error ≈ 2e-4 relative at 3 V
/// scale), far below the 1 % pin band; one direct steady solve ≈ 15 ms.
const CELLS: usize = 600;

/// Relative charge difference below which the linearisation would hold.
const THRESHOLD: f64 = 0.1;

pub(super) const TOPIC: Topic<LedgerInputs> = Topic {
    name: "linearisation",
    context: |inp| Ok(inp.clone()),
    claims: &[ClaimDecl {
        id: "eq12_linearisation_at_2v3",
        equations: "10, 12",
        statement: "Eq 12's linearisation (C⁺∇φ ≈ C⁻∇φ) holds at the paper's operating voltage",
        paper: "§II.A, Eqs (10)–(12): term 1 of Eq (10) (the product of ρ and ∇φ) is dropped, leaving the linear Eq (12), and the model is then applied at V_I = 2.3 V (Figs 4–6)",
        regime: "the paper's operating voltage V_I = 2.3 V, Table 1 values, ΔV = 0, steady 1D blocking electrodes",
        judgement: InScope,
        threshold: THRESHOLD,
        pin: pin(Verdict::Fails, 2.4807),
        eval: eq12_linearisation_at_2v3,
    }],
};

fn eq12_linearisation_at_2v3(inp: &LedgerInputs) -> Result<Outcome> {
    let p = &inp.params;
    let volts = inp.input.peak().max(1e-3);
    let pnp = Pnp1d::new(p, &sweep_axis(p, CELLS)?)?;
    let s = *pnp.scales();
    let q_nl = pnp.sample(&pnp.steady(volts, None)?).q_upper;
    let q_lin = linear_charge(&s, volts);
    let q_eq = equilibrium(&s, volts)?.q;
    let residual = (q_lin - q_nl).abs() / q_nl;
    Ok(Outcome::measured(
        residual,
        format!(
            "|q_lin − q_nl|/q_nl of the steady electrode charge at V = {volts} V = {:.1} RT/F \
             (the input's peak): nonlinear PNP {q_nl:.4e} C/m² ({CELLS} cells; independent \
             Boltzmann equilibrium {q_eq:.4e}), linear {q_lin:.4e} C/m² — the linear charge is \
             {:.2}× the nonlinear one, and the linear C⁺ is negative above 2RT/F = {:.1} mV",
            volts / s.thermal_voltage,
            q_lin / q_nl,
            2e3 * s.thermal_voltage
        ),
    ))
}
