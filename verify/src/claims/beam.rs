//! Claims about the large-deflection beam \[paper Eqs (59)–(72)\].

use super::{Claim, LedgerInputs};
use crate::error::Result;
use ipmc3d::beam::closed_form::{real_s_from, MReading, PaperOmega};
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::z_form::omega_at_length;
use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::params::InertiaReading;

/// Duration of the paper's experiments (Figs 4–6): 80 s.
const EXPERIMENT_SECONDS: f64 = 80.0;

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let beam = Beam::from_params(p, InertiaReading::Standard)?;
    let tol = Tolerance::new(1e-12)?;
    let mut out = Vec::new();

    // Eq (66) at the fitted constants of Table 2.
    let t_star = real_s_from(p.k_f, p.tau_f, beam.yi);
    out.push(Claim::measured(
        "eq66_s_real_during_experiment",
        "64, 66, 68, Table 2",
        "Eq (64) with Table 2's k_f, τ_f gives a real deflection over the 80 s experiments",
        t_star / EXPERIMENT_SECONDS,
        1.0,
        format!(
            "S = √((YI − f)(YI + f)) is real only from t* = τ_f·ln(k_f/YI) = {t_star:.1} s (standard YI = {:.4e} N·m²); residual = t*/80 s",
            beam.yi
        ),
    ));

    // Eq (64) vs Eq (63) with f = 0.3·YI, g = 1 mm and a uniform M: κL = 0.01
    // keeps the printed reading's arcsin argument (M + f)/YI inside [−1, 1].
    for (kl, reading) in MReading::ALL
        .iter()
        .flat_map(|r| [0.01, 0.5].map(|kl| (kl, *r)))
    {
        let m = Uniform::new(kl / p.l * beam.yi)?;
        let id = format!("eq64_solves_eq63_m_{}_kl_{kl}", reading.name());
        let st = "ω of Eq (64) solves Eq (63) with the clamp ω(0) = ω′(0) = 0";
        let coef = (0.3 * beam.yi, 1e9, 1e-3, 1e9); // k_f, τ_f, k_g, τ_g: f, g constant
        match PaperOmega::with_coefficients(coef, beam.yi, &m, reading, 1.0).and_then(|w| w.check(p.l, 64)) {
            Ok(c) => out.push(Claim::measured(
                &id,
                "63, 64, 65, 66, 67",
                st,
                c.max_residual / c.curvature_scale,
                1e-6,
                format!(
                    "f = 0.3·YI, g = 1 mm, uniform M (κL = {kl}): max |ω″ − (M/YI)(1 + ω′²)^{{3/2}}| / (M/YI) on 64 points; clamp ω(0) = {:.3e} m, ω′(0) = {:.3e}",
                    c.omega0, c.slope0
                ),
            )),
            Err(e) => out.push(Claim::undefined(&id, "64, 65, 67", st, e.to_string())),
        }
    }

    // Evidence 3: Eq (63) → Eq (59) when ω′² is dropped (small deflection).
    for kl in [1e-3, 1.0] {
        let k = kl / p.l;
        let (x_exact, _, _) = circular_arc_tip(k, p.l);
        let linear = 0.5 * k * p.l * p.l; // Eq (59) tip for uniform M
        out.push(Claim::measured(
            &format!("evidence3_linear_limit_kl_{kl}"),
            "59, 63",
            "Eq (63) without ω′² is the linear Eq (59): the two agree for small deflection",
            (linear - x_exact).abs() / x_exact,
            1e-3,
            format!("uniform M, κL = {kl}: linear tip κL²/2 against the exact arc (1 − cos κL)/κ"),
        ));
    }

    // Evidence 4: Eq (70) vs Eq (71)–(72) on the z form, and Eq (71) vs the arc-length tip.
    for kl in [1e-2, 1.0] {
        let k = kl / p.l;
        let u = Uniform::new(k * beam.yi)?;
        let z = solve_z_form(&beam, &u, MomentCoordinate::DeformedZ, &tol)?;
        let arc = solve_arc_length(&beam, &u, MomentCoordinate::MaterialArcLength, &tol)?;
        out.push(Claim::measured(
            &format!("eq71_72_vs_exact_tip_kl_{kl}"),
            "63, 71, 72",
            "δ_tip = ω(z_L) with the arc-length condition Eq (72) is the exact tip",
            (z.tip_x - arc.tip_x).abs() / arc.tip_x.abs(),
            1e-8,
            "z form of Eq (63) + Eqs (71)–(72), tolerance 1e-12, against the arc-length elastica",
        ));
        match omega_at_length(&beam, &u, MomentCoordinate::DeformedZ, &tol)? {
            Some(w70) => out.push(Claim::measured(
                &format!("evidence4_eq70_error_kl_{kl}"),
                "70, 71",
                "Eq (70) δ = ω(L) is only a small-deflection approximation of Eq (71)",
                (w70 - z.tip_x).abs() / z.tip_x.abs(),
                1e-3,
                format!("relative gap |ω(L) − ω(z_L)|/ω(z_L) at κL = {kl}: holds for small κL, fails for large (as the paper says)"),
            )),
            None => out.push(Claim::undefined(
                &format!("evidence4_eq70_error_kl_{kl}"),
                "70",
                "Eq (70) is defined",
                "ω′ diverges before z = L",
            )),
        }
    }
    Ok(out)
}
