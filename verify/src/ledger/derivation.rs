//! The derivation steps of §II.A and §II.C–D \[paper Eqs (1)–(13), (32)–(38),
//! (40)\], each recomputed at a point.
//!
//! Eqs (9), (10) and (13) are pointwise algebra in the local values of E,
//! ∇·E, ∇(∇·E) and ∇²(∇·E) (ρ = κe∇·E by Eqs 1, 3), so each is checked at
//! one set of generic values (magnitudes of the Debye layer at 2.3 V), with
//! ΔV ≠ 0 so that the factor 1 − C⁻ΔV of Eq (11) shows.

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope},
    Outcome, Topic,
};
use super::Verdict;
use super::{LedgerInputs, IDENTITY_TOL, LINEAR};
use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::potential::Model;
use ipmc3d::params::{Derived, Params};
use ipmc3d::signal::VoltageInput;

/// Local values of the field at one point: E, q = ∇·E, g = ∇q, l = ∇²q.
struct Local {
    e: [f64; 3],
    q: f64,
    g: [f64; 3],
    l: f64,
}

/// Generic values with the magnitudes of the Debye layer (V·a ≈ 1e8 V/m,
/// ρ/κe ≈ a²V ≈ 1e16 V/m²), no component zero.
const LOCAL: Local = Local {
    e: [6.7e7, -2.1e6, 3.3e5],
    q: 4.1e15,
    g: [-2.4e23, 1.7e21, -5.2e20],
    l: 1.3e31,
};

/// ΔV used to exercise 1 − C⁻ΔV \[m³/mol\]: C⁻ΔV = 0.012 at Table 1's C⁻.
const DELTA_V: f64 = 1e-5;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// max |a_i − b_i| / max(|a_i|, |b_i|).
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale > 0.0 {
        diff / scale
    } else {
        diff
    }
}

/// What the derivation claims share: the parameters with ΔV ≠ 0 (`p`) and
/// as given (`q`), and the quantities of Eqs (9)–(13) at [`LOCAL`].
pub(super) struct Ctx {
    p: Params,
    d: Derived,
    rt: f64,
    one_minus: f64,
    q: Params,
    inp: LedgerInputs,
}

impl Ctx {
    /// ρ = κe q, ∇ρ = κe g, ∇²ρ = κe l at [`LOCAL`].
    fn rho(&self) -> (f64, [f64; 3], f64) {
        let (p, s) = (&self.p, &LOCAL);
        (p.kappa_e * s.q, s.g.map(|g| p.kappa_e * g), p.kappa_e * s.l)
    }
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = Params {
        delta_v: DELTA_V,
        ..inp.params.clone()
    };
    Ok(Ctx {
        d: p.derived()?,
        rt: p.gas_constant * p.temperature,
        one_minus: 1.0 - p.c_minus * p.delta_v,
        p,
        q: inp.params.clone(),
        inp: inp.clone(),
    })
}

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "derivation",
    context,
    claims: &[
        ClaimDecl {
            id: "eq9_from_eq6_eq8",
            equations: "1, 2, 3, 4, 6, 7, 8, 9",
            statement: "J of Eq (9) is Eq (6) with v = 0, ∇p of Eq (8) and C⁺ of Eq (4)",
            paper: "§II.A, Eq (9): \"by combination Eq (1) to (4), (6) and (8), we will have the following formula for J\"",
            regime: "v → 0 (Eq 8), any ΔV",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq9_from_eq6_eq8,
        },
        ClaimDecl {
            id: "eq10_from_eq9",
            equations: "3, 9, 10, 11",
            statement: "∇·J of Eq (10) is the divergence of Eq (9), with K̃ of Eq (11)",
            paper: "§II.A, Eq (10): \"we apply the divergence operator (∇·) in both sides of Eq (9) …\"",
            regime: "v → 0, any ΔV",
            judgement: HoldsIf("\"∇ρ²\" in Eq (10) read as ∇²ρ (the printed ∇(ρ²) is a vector)"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: eq10_from_eq9,
        },
        ClaimDecl {
            id: "eq13_from_eq12",
            equations: "4, 5, 12, 13, 14",
            statement: "∂ρ/∂t = d∇²ρ − Kρ (Eq 13) follows from Eq (12) with Eqs (4), (5)",
            paper: "§II.A, Eq (13): \"using a combination of equations (12), (5) and (4) we can find a PDE for calculation of ρ\"",
            regime: LINEAR,
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq13_from_eq12,
        },
        ClaimDecl {
            id: "eq37_direction_of_a",
            equations: "32, 33, 34, 35, 36, 37, 38",
            statement: "∇_A C⁺ of Eq (37) is a·∇C⁺ with a = A/|A| of Eqs (32)–(36), r̂ of Eq (38)",
            paper: "§II.C, Eqs (32)–(38): with the ramps Ω = r·t·u(t), \"we can calculate ∇_A C⁺ as (37)\"",
            regime: "t > 0 (A = 0 at t = 0)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq37_direction_of_a,
        },
        ClaimDecl {
            id: "eq40_from_eq4_eq15",
            equations: "4, 15, 40",
            statement: "C⁺ = C⁻ − (κe/F)∇²φ (Eq 40) follows from Eqs (4) and (15)",
            paper: "§II.D, Eq (40): \"It is so simple to find C⁺ by the combination of (1) to (4)\"",
            regime: "any φ",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Holds, 0.0),
            eval: eq40_from_eq4_eq15,
        },
    ],
};

/// Eq (9) from Eq (6) with v = 0, ∇p from Eq (7) at v = 0 (Eq 8), ∇φ = −E
/// (Eq 2), C⁺ = C⁻ + κe q/F (Eqs 1, 3, 4).
fn eq9_from_eq6_eq8(c: &Ctx) -> Result<Outcome> {
    let (p, rt, one_minus, s) = (&c.p, c.rt, c.one_minus, &LOCAL);
    let c_plus = p.c_minus + p.kappa_e * s.q / p.faraday;
    let grad_p = s.e.map(|e| p.c_minus * p.faraday * e); // Eq (8)
    let mut j6 = [0.0; 3];
    let mut j9 = [0.0; 3];
    for i in 0..3 {
        let grad_c = p.kappa_e / p.faraday * s.g[i];
        j6[i] = -p.d
            * (grad_c + c_plus * p.faraday / rt * (-s.e[i]) + c_plus * p.delta_v / rt * grad_p[i]); // Eq (6)
        j9[i] = -p.d
            * (p.kappa_e / p.faraday * s.g[i]
                - p.kappa_e / rt * one_minus * s.q * s.e[i]
                - p.faraday * p.c_minus / rt * one_minus * s.e[i]); // Eq (9)
    }
    Ok(Outcome::measured(
        rel_diff(&j6, &j9),
        format!("max component |J(Eq 6) − J(Eq 9)| / max |J| at generic local E, ∇·E, ∇(∇·E), ΔV = {DELTA_V:e} m³/mol"),
    ))
}

/// Eq (10) as the divergence of Eq (9): ∇·(qE) = g·E + q² (∇·E = q),
/// ρ = κe q, ∇ρ = κe g, ∇²ρ = κe l; "∇ρ²" read as ∇²ρ.
fn eq10_from_eq9(c: &Ctx) -> Result<Outcome> {
    let (p, rt, one_minus, s) = (&c.p, c.rt, c.one_minus, &LOCAL);
    let k_tilde = c.d.k_tilde;
    let div_j9 = -p.d
        * (p.kappa_e / p.faraday * s.l
            - p.kappa_e / rt * one_minus * (dot(s.g, s.e) + s.q * s.q)
            - p.faraday * p.c_minus / rt * one_minus * s.q);
    let (rho, grad_rho, lap_rho) = c.rho();
    let eq10 = -p.d
        * (lap_rho / p.faraday
            - k_tilde * (dot(grad_rho, s.e) + rho * rho / p.kappa_e)
            - p.faraday * p.c_minus / p.kappa_e * k_tilde * rho); // Eq (10)
    Ok(Outcome::measured(
        rel_diff(&[div_j9], &[eq10]),
        "|∇·J(Eq 9) − Eq (10)| / |∇·J| at generic local values; the printed \"∇ρ²\" read as ∇²ρ (∇(ρ²) would be a vector)",
    ))
}

/// Eq (13) from Eq (12) with Eqs (4), (5): ∂tρ = F∂tC⁺ = −F∇·J.
fn eq13_from_eq12(c: &Ctx) -> Result<Outcome> {
    let (p, d) = (&c.p, &c.d);
    let (rho, _, lap_rho) = c.rho();
    let div_j12 =
        -p.d * (lap_rho / p.faraday - p.faraday * p.c_minus / p.kappa_e * d.k_tilde * rho); // Eq (12)
    let rho_t_from_12 = -p.faraday * div_j12; // Eqs (4), (5)
    let rho_t_eq13 = p.d * lap_rho - d.k * rho; // Eq (13), K of Eq (14)
    Ok(Outcome::measured(
        rel_diff(&[rho_t_from_12], &[rho_t_eq13]),
        "|−F∇·J(Eq 12) − (d∇²ρ − Kρ)| / |∂tρ| at generic local ρ, ∇²ρ",
    ))
}

/// Eq (37)–(38): the unit vector of A (Eqs 32, 34–36) is (r_M, r_ew, r_el)/r̂ for t > 0.
fn eq37_direction_of_a(c: &Ctx) -> Result<Outcome> {
    let q = &c.q;
    let t = 0.7;
    let omega = [q.r_m * t, q.r_ew * t, q.r_el * t]; // Eqs (34)–(36), u(t) = 1
    let norm = dot(omega, omega).sqrt();
    let r_hat = (q.r_m * q.r_m + q.r_ew * q.r_ew + q.r_el * q.r_el).sqrt(); // Eq (38)
    let a_unit = omega.map(|o| o / norm); // Eq (33): a = A/|A|
    let eq37 = [q.r_m / r_hat, q.r_ew / r_hat, q.r_el / r_hat];
    Ok(Outcome::measured(
        rel_diff(&a_unit, &eq37),
        format!("max component |A/|A| − (r_M, r_ew, r_el)/r̂| at t = {t} s (the ramps t·u(t) cancel; at t = 0, A = 0 and a is undefined)"),
    ))
}

/// Eq (40) against Eqs (4), (15) at the model's field.
fn eq40_from_eq4_eq15(c: &Ctx) -> Result<Outcome> {
    let (q, inp) = (&c.q, &c.inp);
    let m = Model::new(
        q,
        VoltageInput::Constant {
            value: inp.input.peak().max(1e-3),
        },
        inp.options,
    )?;
    let debye = m.derived().debye_length();
    let mut worst: f64 = 0.0;
    for (x, y, z) in super::sample_points(q, debye) {
        let v = m.eval(Point::new(x, y, z, 0.0))?;
        let from_eq4 = q.c_minus + v.rho / q.faraday; // Eq (4) with ρ of Eq (15)
        worst = worst.max((v.c_plus - from_eq4).abs() / q.c_minus.max(v.c_plus.abs()));
    }
    Ok(Outcome::measured(
        worst,
        "max over 45 points of |C⁺(Eq 40) − (C⁻ + ρ/F)| / max(C⁻, |C⁺|), ρ = −κe∇²φ of Eq (15), φ of Eq (20)",
    ))
}
