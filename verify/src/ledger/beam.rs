//! Claims about the large-deflection beam \[paper Eqs (59)–(72)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{InScope, OutOfScope},
    Outcome, Topic, UNDEFINED,
};
use super::{LedgerInputs, Verdict};
use crate::error::Result;
use ipmc3d::beam::closed_form::{real_s_from, MReading, PaperOmega};
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::z_form::omega_at_length;
use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::params::{InertiaReading, Params};

/// Duration of the paper's experiments (Figs 4–6): 80 s.
const EXPERIMENT_SECONDS: f64 = 80.0;

const EQ64: &str = "§II.F, Eq (64): \"Eq (63) is a nonlinear PDE, but it is solvable analytically. If we solve this PDE, ω(z,t) will be obtained as follows\"";
const ALL_DEFL: &str =
    "\"in all deformation situations (small to large deformation situations)\" (Evidence 4)";
const SOLVES_EQ63: &str = "ω of Eq (64) solves Eq (63) with the clamp ω(0) = ω′(0) = 0";
const LINEAR_LIMIT: &str =
    "Eq (63) without ω′² is the linear Eq (59): the two agree for small deflection";
const EXACT_TIP: &str = "δ_tip = ω(z_L) with the arc-length condition Eq (72) is the exact tip";
const EQ70_APPROX: &str = "Eq (70) δ = ω(L) is only a small-deflection approximation of Eq (71)";

/// What the beam claims share: the beam, the tolerance, and the z-form and
/// arc-length tips under a uniform moment at κL = 0.01 and 1 (two claims
/// read each).
pub(super) struct Ctx {
    p: Params,
    beam: Beam,
    tol: Tolerance,
    /// (κL, z-form tip of Eqs (71)–(72), arc-length tip).
    tips: [(f64, f64, f64); 2],
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let beam = Beam::from_params(p, InertiaReading::Standard)?;
    let tol = Tolerance::new(1e-12)?;
    let mut tips = [(1e-2, 0.0, 0.0), (1.0, 0.0, 0.0)];
    for (kl, z_tip, arc_tip) in &mut tips {
        let u = Uniform::new(*kl / p.l * beam.yi)?;
        *z_tip = solve_z_form(&beam, &u, MomentCoordinate::DeformedZ, &tol)?.tip_x;
        *arc_tip = solve_arc_length(&beam, &u, MomentCoordinate::MaterialArcLength, &tol)?.tip_x;
    }
    Ok(Ctx {
        p: p.clone(),
        beam,
        tol,
        tips,
    })
}

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "beam",
    context,
    claims: &[
        ClaimDecl {
            id: "eq66_s_real_during_experiment",
            equations: "64, 66, 68, Table 2",
            statement: "Eq (64) with Table 2's k_f, τ_f gives a real deflection over the 80 s experiments",
            paper: "§III.B, Table 2 with Eqs (64)–(68): the fitted model \"can follow the actual output precisely\" over the 80 s experiments (Figs 4–6)",
            regime: "Table 2's k_f, τ_f, t ∈ [0, 80 s]",
            judgement: InScope,
            threshold: 1.0,
            pin: pin(Verdict::Fails, 6.95718),
            eval: eq66_s_real_during_experiment,
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_printed_kl_0.01",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; a cantilever (ω(0) = ω′(0) = 0); m = M_zy as printed; κL = 0.01",
            judgement: InScope,
            threshold: 1e-6,
            pin: pin(Verdict::Fails, 1.0),
            eval: |c| eq64_solves_eq63(c, MReading::Printed, 0.01),
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_printed_kl_0.5",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; m = M_zy as printed; κL = 0.5",
            judgement: InScope,
            threshold: 1e-6,
            pin: UNDEFINED,
            eval: |c| eq64_solves_eq63(c, MReading::Printed, 0.5),
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_integrated_kl_0.01",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; m = ∫M dz (the undefined m read dimensionless); κL = 0.01",
            judgement: InScope,
            threshold: 1e-6,
            pin: UNDEFINED,
            eval: |c| eq64_solves_eq63(c, MReading::Integrated, 0.01),
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_integrated_kl_0.5",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; m = ∫M dz; κL = 0.5",
            judgement: InScope,
            threshold: 1e-6,
            pin: UNDEFINED,
            eval: |c| eq64_solves_eq63(c, MReading::Integrated, 0.5),
        },
        ClaimDecl {
            id: "evidence3_linear_limit_kl_0.001",
            equations: "59, 63",
            statement: LINEAR_LIMIT,
            paper: "§II.F, Evidence 3: \"if we ignore term (∂ω/∂z)², it will be changed to governing PDE of LEB beam theory (Eq 59)\"",
            regime: "small deflection (κL = 1e-3)",
            judgement: InScope,
            threshold: 1e-3,
            pin: pin(Verdict::Holds, 8.33333e-08),
            eval: |c| evidence3_linear_limit(c, 1e-3),
        },
        ClaimDecl {
            id: "evidence3_linear_limit_kl_1",
            equations: "59, 63",
            statement: LINEAR_LIMIT,
            paper: "§II.F, Evidence 3 (as above)",
            regime: "small deflection",
            judgement: OutOfScope("κL = 1 is a large deflection; Evidence 3 claims only the small-deflection limit — the gap measures how large deflection departs from it"),
            threshold: 1e-3,
            pin: pin(Verdict::OutOfScope, 0.0876713),
            eval: |c| evidence3_linear_limit(c, 1.0),
        },
        ClaimDecl {
            id: "eq71_72_vs_exact_tip_kl_0.01",
            equations: "63, 71, 72",
            statement: EXACT_TIP,
            paper: "§II.F, Eqs (71)–(72): \"using our proposed relation (Eq (71)) we can find accurate tip displacement\"",
            regime: ALL_DEFL,
            judgement: InScope,
            threshold: 1e-8,
            pin: pin(Verdict::Holds, 0.0).with_abs(1e-10),
            eval: |c| eq71_72_vs_exact_tip(c, 0),
        },
        ClaimDecl {
            id: "evidence4_eq70_error_kl_0.01",
            equations: "70, 71",
            statement: EQ70_APPROX,
            paper: "§II.F, Evidence 4: Eq (70) \"is just an approximation in the very small deformation situation\"",
            regime: "very small deformation (κL = 0.01)",
            judgement: InScope,
            threshold: 1e-3,
            pin: pin(Verdict::Holds, 3.33348e-05),
            eval: |c| evidence4_eq70_error(c, 0),
        },
        ClaimDecl {
            id: "eq71_72_vs_exact_tip_kl_1",
            equations: "63, 71, 72",
            statement: EXACT_TIP,
            paper: "§II.F, Eqs (71)–(72), as above",
            regime: ALL_DEFL,
            judgement: InScope,
            threshold: 1e-8,
            pin: pin(Verdict::Holds, 0.0).with_abs(1e-10),
            eval: |c| eq71_72_vs_exact_tip(c, 1),
        },
        ClaimDecl {
            id: "evidence4_eq70_error_kl_1",
            equations: "70, 71",
            statement: EQ70_APPROX,
            paper: "§II.F, Evidence 4 (as above): beyond small deformation Eq (70) is \"absolutely wrong\"",
            regime: "large deformation (κL = 1)",
            judgement: InScope,
            threshold: 1e-3,
            pin: UNDEFINED,
            eval: |c| evidence4_eq70_error(c, 1),
        },
    ],
};

/// Eq (66) at the fitted constants of Table 2.
fn eq66_s_real_during_experiment(c: &Ctx) -> Result<Outcome> {
    let (p, yi) = (&c.p, c.beam.yi);
    let t_star = real_s_from(p.k_f, p.tau_f, yi);
    Ok(Outcome::measured(
        t_star / EXPERIMENT_SECONDS,
        format!(
            "S = √((YI − f)(YI + f)) is real only from t* = τ_f·ln(k_f/YI) = {t_star:.1} s (standard YI = {yi:.4e} N·m²); residual = t*/80 s"
        ),
    ))
}

/// Eq (64) vs Eq (63) with f = 0.3·YI, g = 1 mm and a uniform M: κL = 0.01
/// keeps the printed reading's arcsin argument (M + f)/YI inside [−1, 1].
fn eq64_solves_eq63(c: &Ctx, reading: MReading, kl: f64) -> Result<Outcome> {
    let (p, yi) = (&c.p, c.beam.yi);
    let m = Uniform::new(kl / p.l * yi)?;
    let coef = (0.3 * yi, 1e9, 1e-3, 1e9); // k_f, τ_f, k_g, τ_g: f, g constant
    Ok(
        match PaperOmega::with_coefficients(coef, yi, &m, reading, 1.0)
            .and_then(|w| w.check(p.l, 64))
        {
            Ok(r) => Outcome::measured(
                r.max_residual / r.curvature_scale,
                format!(
                    "f = 0.3·YI, g = 1 mm, uniform M (κL = {kl}): max |ω″ − (M/YI)(1 + ω′²)^{{3/2}}| / (M/YI) on 64 points; clamp ω(0) = {:.3e} m, ω′(0) = {:.3e}",
                    r.omega0, r.slope0
                ),
            ),
            Err(e) => Outcome::undefined_in("64, 65, 67", SOLVES_EQ63, e.to_string()),
        },
    )
}

/// Evidence 3: Eq (63) → Eq (59) when ω′² is dropped (small deflection).
fn evidence3_linear_limit(c: &Ctx, kl: f64) -> Result<Outcome> {
    let l = c.p.l;
    let k = kl / l;
    let (x_exact, _, _) = circular_arc_tip(k, l);
    let linear = 0.5 * k * l * l; // Eq (59) tip for uniform M
    Ok(Outcome::measured(
        (linear - x_exact).abs() / x_exact,
        format!("uniform M, κL = {kl}: linear tip κL²/2 against the exact arc (1 − cos κL)/κ"),
    ))
}

/// Eq (71)–(72) on the z form against the arc-length tip, at `tips[i]`.
fn eq71_72_vs_exact_tip(c: &Ctx, i: usize) -> Result<Outcome> {
    let (_, z_tip, arc_tip) = c.tips[i];
    Ok(Outcome::measured(
        (z_tip - arc_tip).abs() / arc_tip.abs(),
        "z form of Eq (63) + Eqs (71)–(72), tolerance 1e-12, against the arc-length elastica",
    ))
}

/// Evidence 4: Eq (70) against Eqs (71)–(72), at `tips[i]`.
fn evidence4_eq70_error(c: &Ctx, i: usize) -> Result<Outcome> {
    let (kl, z_tip, _) = c.tips[i];
    let u = Uniform::new(kl / c.p.l * c.beam.yi)?;
    Ok(
        match omega_at_length(&c.beam, &u, MomentCoordinate::DeformedZ, &c.tol)? {
            Some(w70) => Outcome::measured(
                (w70 - z_tip).abs() / z_tip.abs(),
                format!("relative gap |ω(L) − ω(z_L)|/ω(z_L) at κL = {kl}: holds for small κL, fails for large (as the paper says)"),
            ),
            None => Outcome::undefined_in("70", "Eq (70) is defined", "ω′ diverges before z = L"),
        },
    )
}
