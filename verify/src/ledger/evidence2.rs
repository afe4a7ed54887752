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

use super::decl::{
    pin, ClaimDecl,
    Judgement::{InScope, OutOfScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict, IDENTITY_TOL};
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

/// What the Evidence 2 claims share: h, κe, Υ1, the input's peak and the mode
/// sinh(αx) with α = √K̂.
pub(super) struct Ctx {
    h: f64,
    kappa_e: f64,
    u1: f64,
    peak: f64,
    mode: Mode,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    Ok(Ctx {
        h: p.h,
        kappa_e: p.kappa_e,
        u1: p.upsilon[0],
        peak: inp.input.peak(),
        mode: Mode::Hyperbolic(p.derived()?.k_hat.sqrt()),
    })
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
            id: "evidence2_eq30_form_small_v",
            equations: "20, 21, 22, 30",
            statement: EQ30_FORM,
            paper: "§II.B, Evidence 2: \"If we extend Eq 20 just for small amount of x variable (Means small deformation situation) and ignore y and z variables, it will be changed to\" Eq (30)",
            regime: "small deformation: V = 1 mV ≪ RT/F, 1D (y, z ignored)",
            judgement: InScope,
            threshold: 1e-6,
            pin: pin(Verdict::Fails, 0.000691426),
            eval: |c| eq30_form(c, SMALL_V),
        },
        ClaimDecl {
            id: "evidence2_eq30_form",
            equations: "20, 21, 22, 30",
            statement: EQ30_FORM,
            paper: "§II.B, Evidence 2 (as above)",
            regime: "small deformation",
            judgement: OutOfScope("tested at the scene's peak voltage (2.3 V, the paper's large-deformation operating point); Evidence 2 claims the small-deformation limit — see evidence2_eq30_form_small_v"),
            threshold: 1e-6,
            pin: pin(Verdict::OutOfScope, 0.846542),
            eval: |c| eq30_form(c, c.peak),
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

/// (ii) the 1D limit of Eq (20) against the Eq (30) form, best-fit amplitude
/// A, at voltage `v`.
fn eq30_form(c: &Ctx, v: f64) -> Result<Outcome> {
    let u1 = c.u1;
    Ok(Outcome::measured(
        eq30_misfit(c.h, c.mode, v, u1)?,
        format!(
            "relative L2 misfit of the exact 1D limit of Eq (20) (V = {v} V, Ψ = Υ1x with Υ1 = {u1} V/m, α = √K̂) by the best A·(sinh αx − (x/h) sinh αh); zero only for V = 0"
        ),
    ))
}
