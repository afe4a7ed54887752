//! Claims about stress, moment and inertia \[paper Eqs (39)–(60)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
use ipmc3d::model::reading::{StressReading, ZFactorReading};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::quadrature::Rule;
use ipmc3d::signal::VoltageInput;

/// M_zx (Eq 48) and M_zy (Eq 49 over the strip, = Eq 51) at (z, t) by the
/// same graded Gauss rule over the cross section (16 points per panel).
fn mzx_mzy(m: &Model, z: f64, t: f64) -> Result<(f64, f64)> {
    let p = m.params();
    let a1 = m.u1(t)?.wavenumbers().alpha1_sq.abs().sqrt();
    let rx = Rule::graded_both_ends(-p.h, p.h, (1.0 / a1).min(p.h), 16);
    let ry = Rule::composite(0.0, p.w, (p.harmonics / 4).max(2), 16);
    // σ on the tensor grid of the two rules (separable, O(N³ + N²·G)).
    let sigma = super::tensor::sigma_grid(m, &rx.nodes, &ry.nodes, z, t)?;
    let (mut mzx, mut mzy) = (0.0, 0.0);
    for (j, (&y, &wy)) in ry.nodes.iter().zip(&ry.weights).enumerate() {
        for (i, (&x, &wx)) in rx.nodes.iter().zip(&rx.weights).enumerate() {
            let s = sigma[[i, j]];
            mzx += wx * wy * y * s; // Eq (48)
            mzy += wx * wy * x * s; // Eq (49), (51)
        }
    }
    Ok((mzx, mzy))
}

/// max relative difference of −(κeσ0/F r̂)·M1zy (Eq 52–53) from Eq (51) over z.
fn eq53_error(p: &Params, v: f64, z_factor: ZFactorReading, reading: Eq53Reading) -> Result<f64> {
    let m = Model::new(
        p,
        VoltageInput::Constant { value: v },
        ModelOptions {
            z_factor,
            ..ModelOptions::default()
        },
    )?;
    let pm = PrintedMoment::new(p, m.derived(), reading);
    let mut worst: f64 = 0.0;
    for z in [0.05 * p.l, 0.3 * p.l, 0.6 * p.l, 0.95 * p.l] {
        let exact = m.moment_separable(z, 0.0)?;
        let printed = -pm.prefactor() * pm.m1(z, v)?;
        worst = worst.max((printed - exact).abs() / exact.abs());
    }
    Ok(worst)
}

const EQ53: &str = "§II.E, Eq (52)–(53): \"by combination of (51) and (41) to (45) and solving integration terms … we can find M_zy as (52)\"";
const EQ41_VS_EQ39: &str = "σ of Eq (41) is σ0·∇_A C⁺ of Eqs (39)–(40) with φ of Eq (20)";
const EQ53_VS_EQ51: &str = "M1zy of Eq (53) is Eq (51) integrated with σ of Eq (41)";

/// What the mechanics claims share.
pub(super) struct Ctx {
    inp: LedgerInputs,
    /// The input's peak voltage, held constant.
    v: f64,
    /// The model at k1 = 2, λ = 1/s, so that the factor k1·e^{−λt} shows.
    shown: Model,
    /// The point where σ is compared.
    pt: Point,
    /// The parameters with Ψ = 0 (the U1 part of the moment).
    no_psi: Params,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let v = inp.input.peak().max(1e-3);
    let q = Params {
        k1: 2.0,
        lambda: Some(1.0),
        ..p.clone()
    };
    Ok(Ctx {
        shown: Model::new(&q, VoltageInput::Constant { value: v }, inp.options)?,
        pt: Point::new(0.5 * p.h, 0.4 * p.w, 0.5 * p.l, 0.5),
        no_psi: Params {
            upsilon: [0.0; 8],
            gamma: [0.0; 3],
            ..p.clone()
        },
        inp: inp.clone(),
        v,
    })
}

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "mechanics",
    context,
    claims: &[
        ClaimDecl {
            id: "eq41_vs_eq39",
            equations: "39, 40, 41",
            statement: EQ41_VS_EQ39,
            paper: "§II.D, Eq (41): \"Now we can calculate ∇_A C⁺ using (37) and finally σ will be obtained by (41)\"",
            regime: "φ of Eq (20) with the constants k1, λ that Eqs (16) and (19) allow",
            judgement: OutOfScope("k1 = 2, λ = 1/s: values Eqs (19) (k1 = 1) and (16) (λ = K − dK̂) exclude; shows Eq (41) drops k1·e^{−λt}"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::OutOfScope, 0.175639),
            eval: eq41_vs_eq39,
        },
        ClaimDecl {
            id: "eq41_vs_eq39_forced_constants",
            equations: "16, 19, 20, 39, 40, 41",
            statement: EQ41_VS_EQ39,
            paper: "§II.D, Eq (41), as above",
            regime: "k1 = 1, λ = K − dK̂ (forced by Eqs 19, 16)",
            judgement: HoldsIf("k1·e^{−λt} = 1, i.e. k1 = 1 and λ = 0 — the values Eqs (16) and (19) force at K̂ = a²"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: eq41_vs_eq39_forced_constants,
        },
        ClaimDecl {
            id: "eq48_mzx_is_zero",
            equations: "41, 48, 49, 51",
            statement: "M_zx = ∫∫ y·σ_zz dx dy of Eq (48) vanishes (only M_zy bends the strip)",
            paper: "§II.E, after Eq (50): \"As has been depicted in Fig 3, M_zx is absolute zero\"",
            regime: "σ_zz = σ of Eq (41), over the strip [−h, h] × [0, W], any V",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 33603000.0),
            eval: eq48_mzx_is_zero,
        },
        ClaimDecl {
            id: "eq53_vs_eq51_printed_zfactor_eq53_consistent",
            equations: "21, 51, 52, 53",
            statement: EQ53_VS_EQ51,
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V; Eq (53) as printed",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 11249.8),
            eval: |c| eq53_vs_eq51(c, ZFactorReading::Eq53Consistent, Eq53Reading::Printed),
        },
        ClaimDecl {
            id: "eq53_vs_eq51_with_h_zfactor_eq53_consistent",
            equations: "21, 51, 52, 53",
            statement: EQ53_VS_EQ51,
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V",
            judgement: HoldsIf("an h restored in Eq (53) (1 − α̂1h·coth α̂1h) and Eq (21)'s z-factor read c3·sinh α̂3z"),
            threshold: 1e-9,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: |c| eq53_vs_eq51(c, ZFactorReading::Eq53Consistent, Eq53Reading::WithH),
        },
        ClaimDecl {
            id: "eq53_vs_eq51_with_h_zfactor_printed",
            equations: "21, 51, 52, 53",
            statement: EQ53_VS_EQ51,
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V; Eq (21) as printed, h restored in Eq (53)",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 0.49295),
            eval: |c| eq53_vs_eq51(c, ZFactorReading::Printed, Eq53Reading::WithH),
        },
        ClaimDecl {
            id: "eq53_vs_eq51_with_h_zfactor_corner_consistent",
            equations: "21, 51, 52, 53",
            statement: EQ53_VS_EQ51,
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V; Eq (21) read as meeting Eq (19), h restored in Eq (53)",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 20.5965),
            eval: |c| eq53_vs_eq51(c, ZFactorReading::CornerConsistent, Eq53Reading::WithH),
        },
        ClaimDecl {
            id: "corrected_eq53_vs_eq51",
            equations: "20, 21, 39, 40, 51, 52, 53",
            statement: "the corrected M1zy — (1 − α̂1h coth α̂1h)·[c3 cosh α̂3z + sinh α̂3z] with k1e^{−λt} — is Eq (51) for the corner-consistent Eq (21) and σ of Eqs (39)–(40)",
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V, k1 = 2, λ = 1/s so that k1e^{−λt} shows",
            judgement: HoldsIf("the corrected Eq (53): h restored, the sinh α̂3z term of the corner-consistent z-factor kept, k1e^{−λt} of Eq (20) carried (ipmc3d::model::corrected)"),
            threshold: 1e-12,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: corrected_eq53_vs_eq51,
        },
        ClaimDecl {
            id: "corrected_eq53_vs_eq51_quadrature",
            equations: "20, 21, 39, 40, 51, 52, 53",
            statement: "the corrected M1zy equals Eq (51) evaluated by quadrature of σ over the cross section",
            paper: EQ53,
            regime: "U1 part (Ψ = 0), constant V, k1 = 2, λ = 1/s; Eq (51) by quadrature",
            judgement: HoldsIf("the corrected Eq (53) (ipmc3d::model::corrected)"),
            threshold: 1e-10,
            pin: pin(Verdict::HoldsIf, 3.4699e-11),
            eval: corrected_eq53_vs_eq51_quadrature,
        },
        ClaimDecl {
            id: "corrected_eq41_time_factor",
            equations: "20, 39, 40, 41",
            statement: "Eq (41) with the factor k1e^{−λt} of Eq (20) restored is σ0·∇_A C⁺ of Eqs (39)–(40)",
            paper: "§II.D, Eq (41): σ = −(κeσ0/(F r̂))(A1 + A2 + A3 + A4) \"by combination of (37), (39) and (40)\"",
            regime: "k1 = 2, λ = 1/s, t = 0.5 s",
            judgement: HoldsIf("the corrected Eq (41): the factor k1e^{−λt} of Eq (20) restored"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: corrected_eq41_time_factor,
        },
        ClaimDecl {
            id: "eq55_vs_eq52",
            equations: "52, 55, 56, 57, 58",
            statement: "Eq (55) with Eqs (56)–(58) restates M_zy of Eq (52)",
            paper: "§II.E, Eq (55): \"if we want to show M_zy by a unit equation we can use the following\"",
            regime: "any t > 0",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 1.0),
            eval: eq55_vs_eq52,
        },
        ClaimDecl {
            id: "eq60_integral_vs_result",
            equations: "60",
            statement: "∫∫∫(x² + z²) dx dy dz = (2/3)h³WL",
            paper: "§II.F, Eq (60): I = ∫∫∫(x² + z²) dx dy dz ⇒ I = (2/3)h³WL",
            regime: "the box [−h, h] × [0, W] × [0, L]",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 99200.2),
            eval: eq60_integral_vs_result,
        },
    ],
};

/// Eq (41) vs Eqs (39)–(40), at k1 = 2, λ = 1/s so the factor k1·e^{−λt} shows.
fn eq41_vs_eq39(c: &Ctx) -> Result<Outcome> {
    let m = &c.shown;
    let printed = m.sigma_with(c.pt, StressReading::Printed)?;
    let from39 = m.sigma_with(c.pt, StressReading::FromEq39)?;
    Ok(Outcome::measured(
        (printed - from39).abs() / from39.abs(),
        format!(
            "at k1 = 2, λ = 1/s, t = 0.5 s: Eq (41) omits k1·e^{{−λt}} = {:.4}; the two agree only when k1·e^{{−λt}} = 1",
            m.time_factor(0.5)
        ),
    ))
}

/// The same at the constants Eqs (16) and (19) force: k1 = 1, λ = K − dK̂.
fn eq41_vs_eq39_forced_constants(c: &Ctx) -> Result<Outcome> {
    let forced = Params {
        k1: 1.0,
        lambda: None,
        ..c.inp.params.clone()
    };
    let m1 = Model::new(
        &forced,
        VoltageInput::Constant { value: c.v },
        c.inp.options,
    )?;
    let printed = m1.sigma_with(c.pt, StressReading::Printed)?;
    let from39 = m1.sigma_with(c.pt, StressReading::FromEq39)?;
    Ok(Outcome::measured(
        (printed - from39).abs() / from39.abs(),
        format!(
            "k1 = 1, λ = K − dK̂ = {:.4e} 1/s, t = 0.5 s: k1·e^{{−λt}} = {:.4}",
            m1.derived().lambda,
            m1.time_factor(0.5)
        ),
    ))
}

/// Eq (48): "M_zx is absolute zero" (Fig 3a), σ of Eq (41) as printed.
fn eq48_mzx_is_zero(c: &Ctx) -> Result<Outcome> {
    let (p, v) = (&c.inp.params, c.v);
    let m48 = Model::new(p, VoltageInput::Constant { value: v }, c.inp.options)?;
    let (mzx, mzy) = mzx_mzy(&m48, 0.5 * p.l, 0.0)?;
    Ok(Outcome::measured(
        (mzx / mzy).abs(),
        format!(
            "|M_zx/M_zy| at z = L/2, t = 0, V = {v} V over the strip [−h, h] × [0, W] (graded Gauss, 16/panel, ≲ 1e-12): M_zx = {mzx:.4e}, M_zy = {mzy:.4e} N·m; y runs over [0, W], not a symmetric interval, and the r_M·∂xU1 term of σ is even in x"
        ),
    ))
}

/// Eq (53) vs Eq (51): U1 part only (Ψ = 0).
fn eq53_vs_eq51(c: &Ctx, z_factor: ZFactorReading, reading: Eq53Reading) -> Result<Outcome> {
    let v = c.v;
    Ok(Outcome::measured(
        eq53_error(&c.no_psi, v, z_factor, reading)?,
        format!(
            "max relative difference over 4 z of Eq (52)'s M1 term ({} x-factor) from the exact Eq (51) for the {} z-factor of Eq (21), V = {v} V",
            reading.name(),
            z_factor.name()
        ),
    ))
}

/// The corrected Eq (53) (module ipmc3d::model::corrected) against Eq (51)
/// at k1 = 2, λ = 1/s, t = 0.5 s (the factor k1e^{−λt} showing): max
/// relative difference over 4 z from the exact separable Eq (51), or
/// (`quadrature`) at z = 0.3L, 0.95L from its quadrature.
fn corrected_moment_error(c: &Ctx, quadrature: bool) -> Result<f64> {
    let (p, v) = (&c.inp.params, c.v);
    let shown = Params {
        k1: 2.0,
        lambda: Some(1.0),
        harmonics: 1,
        ..c.no_psi.clone()
    };
    let mc = Model::new(
        &shown,
        VoltageInput::Constant { value: v },
        ModelOptions::corrected(),
    )?;
    let pc = PrintedMoment::new(&shown, mc.derived(), Eq53Reading::Corrected);
    let mut worst: f64 = 0.0;
    let zs = [0.05 * p.l, 0.3 * p.l, 0.6 * p.l, 0.95 * p.l];
    for (i, z) in zs.into_iter().enumerate() {
        let closed = pc.with_time_factor(z, 0.5, v)?;
        if !quadrature {
            let exact = mc.moment_separable(z, 0.5)?;
            worst = worst.max((closed - exact).abs() / exact.abs());
        } else if i % 2 == 1 {
            let quad = mc.moment_quadrature(z, 0.5, 16)?;
            worst = worst.max((closed - quad).abs() / quad.abs());
        }
    }
    Ok(worst)
}

fn corrected_eq53_vs_eq51(c: &Ctx) -> Result<Outcome> {
    let v = c.v;
    Ok(Outcome::measured(
        corrected_moment_error(c, false)?,
        format!("max relative difference over 4 z from the exact separable Eq (51), V = {v} V, k1 = 2, λ = 1/s, t = 0.5 s"),
    ))
}

fn corrected_eq53_vs_eq51_quadrature(c: &Ctx) -> Result<Outcome> {
    let v = c.v;
    Ok(Outcome::measured(
        corrected_moment_error(c, true)?,
        format!("max relative difference at z = 0.3L, 0.95L from graded Gauss quadrature of x·σ (16 points per panel; its rounding floor is ≈ 4e-11, tests/library/corrected.rs), V = {v} V, k1 = 2, λ = 1/s, t = 0.5 s"),
    ))
}

/// The corrected Eq (41): k1e^{−λt}·(Eq 41 as printed) = σ0∇_A C⁺.
fn corrected_eq41_time_factor(c: &Ctx) -> Result<Outcome> {
    let m = &c.shown;
    let with_factor = m.time_factor(0.5) * m.sigma_with(c.pt, StressReading::Printed)?;
    let from39 = m.sigma_with(c.pt, StressReading::FromEq39)?;
    Ok(Outcome::measured(
        (with_factor - from39).abs() / from39.abs(),
        format!(
            "at k1 = 2, λ = 1/s, t = 0.5 s (k1e^{{−λt}} = {:.4})",
            m.time_factor(0.5)
        ),
    ))
}

/// Eq (55)–(58) vs Eq (52).
fn eq55_vs_eq52(c: &Ctx) -> Result<Outcome> {
    let (p, v) = (&c.inp.params, c.v);
    let pm = PrintedMoment::new(p, &p.derived()?, Eq53Reading::Printed);
    let t = 2.0;
    let (a, b) = (pm.eq55(0.5 * p.l, t, v)?, pm.eq52(0.5 * p.l, v)?);
    Ok(Outcome::measured(
        (a - b).abs() / b.abs(),
        format!(
            "at t = {t} s: Eq (55)/Eq (52) = {:.6}; Eqs (56)–(58) carry an extra factor t",
            a / b
        ),
    ))
}

/// Eq (60).
fn eq60_integral_vs_result(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let printed = InertiaReading::Eq60Printed.inertia(p.h, p.w, p.l);
    let integral = InertiaReading::Eq60Integral.inertia(p.h, p.w, p.l);
    let standard = InertiaReading::Standard.inertia(p.h, p.w, p.l);
    Ok(Outcome::measured(
        (integral - printed).abs() / printed,
        format!(
            "the z² term contributes (2/3)hWL³ = (L/h)² ≈ {:.3e} times the stated result; the stated result (units m⁵) is L × the section's W(2h)³/12 = {standard:.4e} m⁴",
            (p.l / p.h).powi(2)
        ),
    ))
}
