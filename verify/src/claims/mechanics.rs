//! Claims about stress, moment and inertia \[paper Eqs (39)–(60)\].

use super::{Claim, LedgerInputs, IDENTITY_TOL};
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
    let (mut mzx, mut mzy) = (0.0, 0.0);
    for (&y, &wy) in ry.nodes.iter().zip(&ry.weights) {
        for (&x, &wx) in rx.nodes.iter().zip(&rx.weights) {
            let s = m.sigma(Point::new(x, y, z, t))?;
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

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let v = inp.input.peak().max(1e-3);
    let mut out = Vec::new();

    // Eq (41) vs Eqs (39)–(40), at k1 = 2, λ = 1/s so the factor k1·e^{−λt} shows.
    let q = Params {
        k1: 2.0,
        lambda: Some(1.0),
        ..p.clone()
    };
    let m = Model::new(&q, VoltageInput::Constant { value: v }, inp.options)?;
    let pt = Point::new(0.5 * p.h, 0.4 * p.w, 0.5 * p.l, 0.5);
    let printed = m.sigma_with(pt, StressReading::Printed)?;
    let from39 = m.sigma_with(pt, StressReading::FromEq39)?;
    out.push(Claim::measured(
        "eq41_vs_eq39",
        "39, 40, 41",
        "σ of Eq (41) is σ0·∇_A C⁺ of Eqs (39)–(40) with φ of Eq (20)",
        (printed - from39).abs() / from39.abs(),
        IDENTITY_TOL,
        format!(
            "at k1 = 2, λ = 1/s, t = 0.5 s: Eq (41) omits k1·e^{{−λt}} = {:.4}; the two agree only when k1·e^{{−λt}} = 1",
            m.time_factor(0.5)
        ),
    ));

    // The same at the constants Eqs (16) and (19) force: k1 = 1, λ = K − dK̂.
    let forced = Params {
        k1: 1.0,
        lambda: None,
        ..p.clone()
    };
    let m1 = Model::new(&forced, VoltageInput::Constant { value: v }, inp.options)?;
    let printed = m1.sigma_with(pt, StressReading::Printed)?;
    let from39 = m1.sigma_with(pt, StressReading::FromEq39)?;
    out.push(Claim::measured(
        "eq41_vs_eq39_forced_constants",
        "16, 19, 20, 39, 40, 41",
        "σ of Eq (41) is σ0·∇_A C⁺ of Eqs (39)–(40) with φ of Eq (20)",
        (printed - from39).abs() / from39.abs(),
        IDENTITY_TOL,
        format!(
            "k1 = 1, λ = K − dK̂ = {:.4e} 1/s, t = 0.5 s: k1·e^{{−λt}} = {:.4}",
            m1.derived().lambda,
            m1.time_factor(0.5)
        ),
    ));

    // Eq (48): "M_zx is absolute zero" (Fig 3a), σ of Eq (41) as printed.
    let m48 = Model::new(p, VoltageInput::Constant { value: v }, inp.options)?;
    let (mzx, mzy) = mzx_mzy(&m48, 0.5 * p.l, 0.0)?;
    out.push(Claim::measured(
        "eq48_mzx_is_zero",
        "41, 48, 49, 51",
        "M_zx = ∫∫ y·σ_zz dx dy of Eq (48) vanishes (only M_zy bends the strip)",
        (mzx / mzy).abs(),
        1e-9,
        format!(
            "|M_zx/M_zy| at z = L/2, t = 0, V = {v} V over the strip [−h, h] × [0, W] (graded Gauss, 16/panel, ≲ 1e-12): M_zx = {mzx:.4e}, M_zy = {mzy:.4e} N·m; y runs over [0, W], not a symmetric interval, and the r_M·∂xU1 term of σ is even in x"
        ),
    ));

    // Eq (53) vs Eq (51): U1 part only (Ψ = 0).
    let no_psi = Params {
        upsilon: [0.0; 8],
        gamma: [0.0; 3],
        ..p.clone()
    };
    for (z_factor, reading) in [
        (ZFactorReading::Eq53Consistent, Eq53Reading::Printed),
        (ZFactorReading::Eq53Consistent, Eq53Reading::WithH),
        (ZFactorReading::Printed, Eq53Reading::WithH),
        (ZFactorReading::CornerConsistent, Eq53Reading::WithH),
    ] {
        out.push(Claim::measured(
            &format!("eq53_vs_eq51_{}_zfactor_{}", reading.name(), z_factor.name()),
            "21, 51, 52, 53",
            "M1zy of Eq (53) is Eq (51) integrated with σ of Eq (41)",
            eq53_error(&no_psi, v, z_factor, reading)?,
            1e-9,
            format!(
                "max relative difference over 4 z of Eq (52)'s M1 term ({} x-factor) from the exact Eq (51) for the {} z-factor of Eq (21), V = {v} V",
                reading.name(),
                z_factor.name()
            ),
        ));
    }

    // The corrected Eq (53) (module ipmc3d::model::corrected): exact, with the
    // factor k1e^{−λt} showing (k1 = 2, λ = 1/s, t = 0.5 s).
    let shown = Params {
        k1: 2.0,
        lambda: Some(1.0),
        harmonics: 1,
        ..no_psi.clone()
    };
    let mc = Model::new(
        &shown,
        VoltageInput::Constant { value: v },
        ModelOptions::corrected(),
    )?;
    let pc = PrintedMoment::new(&shown, mc.derived(), Eq53Reading::Corrected);
    let (mut worst_sep, mut worst_quad): (f64, f64) = (0.0, 0.0);
    let zs = [0.05 * p.l, 0.3 * p.l, 0.6 * p.l, 0.95 * p.l];
    for (i, z) in zs.into_iter().enumerate() {
        let closed = pc.with_time_factor(z, 0.5, v)?;
        let exact = mc.moment_separable(z, 0.5)?;
        worst_sep = worst_sep.max((closed - exact).abs() / exact.abs());
        if i % 2 == 1 {
            let quad = mc.moment_quadrature(z, 0.5, 16)?;
            worst_quad = worst_quad.max((closed - quad).abs() / quad.abs());
        }
    }
    out.push(Claim::measured(
        "corrected_eq53_vs_eq51",
        "20, 21, 39, 40, 51, 52, 53",
        "the corrected M1zy — (1 − α̂1h coth α̂1h)·[c3 cosh α̂3z + sinh α̂3z] with k1e^{−λt} — is Eq (51) for the corner-consistent Eq (21) and σ of Eqs (39)–(40)",
        worst_sep,
        1e-12,
        format!("max relative difference over 4 z from the exact separable Eq (51), V = {v} V, k1 = 2, λ = 1/s, t = 0.5 s"),
    ));
    out.push(Claim::measured(
        "corrected_eq53_vs_eq51_quadrature",
        "20, 21, 39, 40, 51, 52, 53",
        "the corrected M1zy equals Eq (51) evaluated by quadrature of σ over the cross section",
        worst_quad,
        1e-10,
        format!("max relative difference at z = 0.3L, 0.95L from graded Gauss quadrature of x·σ (16 points per panel; its rounding floor is ≈ 4e-11, tests/library/corrected.rs), V = {v} V, k1 = 2, λ = 1/s, t = 0.5 s"),
    ));

    // The corrected Eq (41): k1e^{−λt}·(Eq 41 as printed) = σ0∇_A C⁺.
    let with_factor = m.time_factor(0.5) * m.sigma_with(pt, StressReading::Printed)?;
    let from39 = m.sigma_with(pt, StressReading::FromEq39)?;
    out.push(Claim::measured(
        "corrected_eq41_time_factor",
        "20, 39, 40, 41",
        "Eq (41) with the factor k1e^{−λt} of Eq (20) restored is σ0·∇_A C⁺ of Eqs (39)–(40)",
        (with_factor - from39).abs() / from39.abs(),
        IDENTITY_TOL,
        format!(
            "at k1 = 2, λ = 1/s, t = 0.5 s (k1e^{{−λt}} = {:.4})",
            m.time_factor(0.5)
        ),
    ));

    // Eq (55)–(58) vs Eq (52).
    let pm = PrintedMoment::new(p, &p.derived()?, Eq53Reading::Printed);
    let t = 2.0;
    let (a, b) = (pm.eq55(0.5 * p.l, t, v)?, pm.eq52(0.5 * p.l, v)?);
    out.push(Claim::measured(
        "eq55_vs_eq52",
        "52, 55, 56, 57, 58",
        "Eq (55) with Eqs (56)–(58) restates M_zy of Eq (52)",
        (a - b).abs() / b.abs(),
        IDENTITY_TOL,
        format!(
            "at t = {t} s: Eq (55)/Eq (52) = {:.6}; Eqs (56)–(58) carry an extra factor t",
            a / b
        ),
    ));

    // Eq (60).
    let printed = InertiaReading::Eq60Printed.inertia(p.h, p.w, p.l);
    let integral = InertiaReading::Eq60Integral.inertia(p.h, p.w, p.l);
    let standard = InertiaReading::Standard.inertia(p.h, p.w, p.l);
    out.push(Claim::measured(
        "eq60_integral_vs_result",
        "60",
        "∫∫∫(x² + z²) dx dy dz = (2/3)h³WL",
        (integral - printed).abs() / printed,
        IDENTITY_TOL,
        format!(
            "the z² term contributes (2/3)hWL³ = (L/h)² ≈ {:.3e} times the stated result; the stated result (units m⁵) is L × the section's W(2h)³/12 = {standard:.4e} m⁴",
            (p.l / p.h).powi(2)
        ),
    ));
    Ok(out)
}
