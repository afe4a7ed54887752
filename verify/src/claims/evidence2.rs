//! Evidence 2 [paper Eq (30)]: "Eq (20) for small x, ignoring y and z, is
//! Farinholt's φ(x, t) = ρ0/(κe α̂1² sinh α̂1h)·(sinh α̂1x − (x/h) sinh α̂1h)·e^{−λt},
//! with ρ0 the boundary value of ρ at x = h".
//!
//! Two measurable statements: (i) Eq (30)'s own ρ(h) = −κe φ″(h) equals ρ0;
//! (ii) the 1D limit of Eq (20) has the form of Eq (30). In 1D, ψ″ = K̂ψ with
//! U1 = (V/2) sinh(αx)/sinh(αh) and U2 solving U2″ − K̂U2 = −K̂Ψ(x), Ψ = Υ1x:
//! U2 = Υ1(x − h sinh(αx)/sinh(αh)), so φ = (V/2 − Υ1h) sinh(αx)/sinh(αh) + Υ1x,
//! which has the form A(sinh αx − (x/h) sinh αh) only when V = 0 (φ(±h) = 0:
//! a short circuit, not the driven actuator).

use super::{Claim, LedgerInputs, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::model::hyperbolic::Mode;

/// A voltage of the small-deformation regime: 1 mV ≪ RT/F ≈ 25 mV.
const SMALL_V: f64 = 1e-3;

/// Relative L2 misfit of φ = (V/2 − Υ1h) sinh(αx)/sinh(αh) + Υ1x by the best
/// A·(sinh αx − (x/h) sinh αh)/sinh αh on 401 points of [−h, h].
fn eq30_misfit(h: f64, mode: Mode, v: f64, u1: f64) -> Result<f64> {
    let n = 400;
    let (mut saa, mut sab, mut sbb) = (0.0, 0.0, 0.0);
    let mut samples = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let x = -h + 2.0 * h * i as f64 / n as f64;
        let (r, _) = mode.ratios(x, h, "30")?; // sinh(αx)/sinh(αh)
        let phi = (0.5 * v - u1 * h) * r + u1 * x;
        let shape = r - x / h;
        saa += shape * shape;
        sab += shape * phi;
        sbb += phi * phi;
        samples.push((phi, shape));
    }
    let a = if saa > 0.0 { sab / saa } else { 0.0 };
    let res: f64 = samples.iter().map(|(f, s)| (f - a * s).powi(2)).sum();
    Ok(if sbb > 0.0 { (res / sbb).sqrt() } else { 0.0 })
}

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let d = p.derived()?;
    let alpha = d.k_hat.sqrt();
    let mode = Mode::Hyperbolic(alpha);
    let mut out = Vec::new();

    // (i) ρ(h) of Eq (30) in units of ρ0 (take ρ0 = 1): φ″ = ρ0 α² sinh(αx)/(κe α² sinh αh).
    let (s_h, _) = mode.ratios(p.h, p.h, "30")?;
    let rho_h = -p.kappa_e * (1.0 / p.kappa_e) * s_h; // −κe φ″(h)
    out.push(Claim::measured(
        "eq30_rho0_is_boundary_value",
        "15, 30",
        "ρ0 in Eq (30) is the boundary value of ρ at x = h",
        (rho_h - 1.0).abs(),
        IDENTITY_TOL,
        "|ρ(h)/ρ0 − 1| with ρ = −κe ∂²φ/∂x² of Eq (30): the sign makes ρ(h) = −ρ0",
    ));

    // (ii) the 1D limit of Eq (20) against the Eq (30) form, best-fit amplitude
    // A: at the small-deformation voltage the evidence is about (|V| ≪ RT/F),
    // and at the paper's 2.3 V (beyond it).
    let u1 = p.upsilon[0];
    for (id, v) in [
        ("evidence2_eq30_form_small_v", SMALL_V),
        ("evidence2_eq30_form", inp.input.peak()),
    ] {
        let rel = eq30_misfit(p.h, mode, v, u1)?;
        out.push(Claim::measured(
            id,
            "20, 21, 22, 30",
            "Eq (20) reduced to x is Farinholt's Eq (30)",
            rel,
            1e-6,
            format!(
                "relative L2 misfit of the exact 1D limit of Eq (20) (V = {v} V, Ψ = Υ1x with Υ1 = {u1} V/m, α = √K̂) by the best A·(sinh αx − (x/h) sinh αh); zero only for V = 0"
            ),
        ));
    }
    Ok(out)
}
