//! Claims about the large-deflection beam \[paper Eqs (59)–(72)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic, UNDEFINED,
};
use super::{LedgerInputs, Verdict};
use crate::error::Result;
use ipmc3d::beam::closed_form::{real_s_from, MReading, PaperOmega};
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::z_form::omega_at_length;
use ipmc3d::beam::{
    solve_arc_length, solve_z_form, Beam, Interpolation, MomentCoordinate, MomentProfile, Shape,
    Tabulated, Tolerance, Uniform,
};
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::model::wavenumbers::Wavenumbers;
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;
use ipmc3d::units::{Dim, UnitSystem};

/// Surface strain h·κ above which the small-strain elastica (and Y of
/// Table 1) no longer holds: a tip beyond it is `out_of_scope`, not a
/// number. Every tip claim below reports M, κL and h·κ; the test
/// `every_tip_claim_is_below_the_strain_gate` keeps them under it.
pub const STRAIN_GATE: f64 = 0.02;

/// "M = …, κL = …, h·κ = …" for a peak moment `m` on the beam.
fn strain_note(c: &Ctx, m: f64) -> String {
    let kappa = m / c.beam.yi;
    format!(
        "peak M = {m:.4e} N·m, κL = {:.4}, h·κ = {:.3e} (gate {STRAIN_GATE})",
        kappa * c.p.l,
        c.p.h * kappa.abs()
    )
}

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

/// What the beam claims share: the beam, the tolerance, the z-form and
/// arc-length tips under a uniform moment at κL = 0.01, 0.5 and 1 (two
/// claims read each), the input's peak and the readings.
pub(super) struct Ctx {
    p: Params,
    beam: Beam,
    tol: Tolerance,
    /// (κL, z-form tip of Eqs (71)–(72), arc-length tip).
    tips: [(f64, f64, f64); 3],
    /// The input's peak voltage.
    v: f64,
    /// The scene's readings.
    options: ModelOptions,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let beam = Beam::from_params(p, InertiaReading::Standard)?;
    let tol = Tolerance::new(1e-12)?;
    let mut tips = [(1e-2, 0.0, 0.0), (0.5, 0.0, 0.0), (1.0, 0.0, 0.0)];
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
        v: inp.input.peak().max(1e-3),
        options: inp.options,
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
            regime: "Table 2's k_f, τ_f read in SI (Table 2 states no units; the milli reading is in the detail), t ∈ [0, 80 s]",
            judgement: HoldsIf("Table 2 read in SI: k_f = 0.5 N·m² (the unit of YI that Eq 66 subtracts it from), τ_f = 44 s — Table 2 states no units"),
            threshold: 1.0,
            pin: pin(Verdict::Fails, 6.95718),
            eval: eq66_s_real_during_experiment,
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_printed_kl_0.01",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; a cantilever (ω(0) = ω′(0) = 0); m = M_zy as printed, read in SI (the mm reading is in the detail); κL = 0.01",
            judgement: HoldsIf(SI_READING),
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 0.542935),
            eval: |c| eq64_solves_eq63_printed(c, 0.01),
        },
        ClaimDecl {
            id: "eq64_solves_eq63_m_printed_kl_0.5",
            equations: "63, 64, 65, 66, 67",
            statement: SOLVES_EQ63,
            paper: EQ64,
            regime: "any deformation; m = M_zy as printed, read in SI (the mm reading is in the detail); κL = 0.5",
            judgement: HoldsIf(SI_READING),
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 0.982494),
            eval: |c| eq64_solves_eq63_printed(c, 0.5),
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
            eval: |c| eq71_72_vs_exact_tip(c, 2),
        },
        ClaimDecl {
            id: "evidence4_eq70_error_kl_0_5",
            equations: "70, 71",
            statement: EQ70_APPROX,
            paper: "§II.F, Evidence 4 (as above): beyond small deformation Eq (70) is \"absolutely wrong\"",
            regime: "very small deformation",
            judgement: OutOfScope("κL = 0.5 is beyond the very small deformation in which Evidence 4 calls Eq (70) an approximation; the gap shows how wrong it is there, as the paper says (at κL = 1 the z-form graph is vertical at z = L and ω(L) has no finite value)"),
            threshold: 1e-3,
            pin: pin(Verdict::OutOfScope, 0.0944078),
            eval: |c| evidence4_eq70_error(c, 1),
        },
        ClaimDecl {
            id: "eq71_72_vs_exact_tip_kl_2",
            equations: "63, 71, 72",
            statement: EXACT_TIP,
            paper: "§II.F, Eqs (71)–(72), as above: \"in all deformation situations\"",
            regime: ALL_DEFL,
            judgement: InScope,
            threshold: 1e-8,
            pin: pin(Verdict::Fails, 0.293859),
            eval: eq71_72_vs_exact_tip_kl_2,
        },
        ClaimDecl {
            id: "eq63_deformed_vs_material",
            equations: "55, 62, 63",
            statement: "Eq (63) with M_zy read at the deformed z gives the tip of the moment carried by the material (M at the arc length s)",
            paper: "§II.F, Eqs (62)–(63): κ_Mech(z, t) = M_zy(z, t)/(YI) at the point z of the curve ω(z)",
            regime: "large deformation; the Eq-55-shaped moment M = (YI/L)(0.5 + 0.5·c/L + 0.2·cosh α̂3c), α̂3 at the scene's a_L",
            judgement: InScope,
            threshold: 1e-3,
            pin: pin(Verdict::Fails, 0.0520708),
            eval: eq63_deformed_vs_material,
        },
        ClaimDecl {
            id: "eq52_tip_vs_eq51_tip",
            equations: "51, 52, 53, 59, 63",
            statement: "the tip of Eq (52)'s moment as printed is the tip of the moment Eq (51) integrates",
            paper: EQ52,
            regime: "U1 part (Ψ = 0), the input's peak V, the elastica in arc length (material M), the standard YI",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 33888.0),
            eval: |c| tip_gap(c, GapPart::Total),
        },
        ClaimDecl {
            id: "eq52_tip_gap_share_missing_h",
            equations: "51, 52, 53",
            statement: "log share of the missing h of Eq (53) in the tip gap eq52_tip_vs_eq51_tip",
            paper: EQ52,
            regime: "as eq52_tip_vs_eq51_tip",
            judgement: OutOfScope(SHARE),
            threshold: 1e-9,
            pin: pin(Verdict::OutOfScope, 0.894292),
            eval: |c| tip_gap(c, GapPart::MissingH),
        },
        ClaimDecl {
            id: "eq52_tip_gap_share_zfactor",
            equations: "21, 51, 53",
            statement: "log share of the printed z-factor of Eq (21) (against Eq 53's cosh α̂3z) in the tip gap eq52_tip_vs_eq51_tip",
            paper: EQ52,
            regime: "as eq52_tip_vs_eq51_tip",
            judgement: OutOfScope(SHARE),
            threshold: 1e-9,
            pin: pin(Verdict::OutOfScope, 0.11568),
            eval: |c| tip_gap(c, GapPart::ZFactor),
        },
    ],
};

const SI_READING: &str = "Tables 1–2 and M read in SI (lengths in m): with m = M the arcsin argument (M + f)/YI of Eq (67) carries 1/m, so its value — and Eq (64) — depends on the length unit";
const EQ52: &str = "§II.E, Eq (52)–(53): \"by combination of (51) and (41) to (45) and solving integration terms … we can find M_zy as (52)\"";
const SHARE: &str = "a decomposition of the measured gap eq52_tip_vs_eq51_tip, not a claim of the paper: ln(factor)/ln(total), which telescopes whatever the order of the steps";

/// Eq (66) at the fitted constants of Table 2, read in SI; the milli
/// reading (mm, ms, mg) in the detail.
fn eq66_s_real_during_experiment(c: &Ctx) -> Result<Outcome> {
    let (p, yi) = (&c.p, c.beam.yi);
    let t_star = real_s_from(p.k_f, p.tau_f, yi);
    let milli = UnitSystem::MILLI;
    let (k_f_m, tau_f_m) = (
        milli.to_si(p.k_f, Dim::NEWTON_METRE2),
        milli.to_si(p.tau_f, Dim::TIME),
    );
    let t_milli = real_s_from(k_f_m, tau_f_m, yi);
    Ok(Outcome::measured(
        t_star / EXPERIMENT_SECONDS,
        format!(
            "S = √((YI − f)(YI + f)) is real only from t* = τ_f·ln(k_f/YI) = {t_star:.1} s (standard YI = {yi:.4e} N·m²); residual = t*/80 s. Read in (mm, ms, mg) instead, k_f = 0.5 mg·mm³/ms² = {k_f_m:.1e} N·m² < YI and τ_f = {tau_f_m} s: S is real from t* = {t_milli} s, residual 0 — `holds` under that reading"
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

/// Eq (64) with m = M (printed): the arcsin argument (M + f)/YI of Eq (67)
/// is M/YI [1/m] + f/YI, a number that changes with the length unit. The
/// residual is its relative change from SI to (mm, ms, mg) (a
/// dimensionless argument does not change); the detail gives Eq (63)'s
/// residual in each reading.
fn eq64_solves_eq63_printed(c: &Ctx, kl: f64) -> Result<Outcome> {
    let (p, yi) = (&c.p, c.beam.yi);
    let m_si = kl / p.l * yi;
    let milli = UnitSystem::MILLI;
    let (yi_m, m_m, l_m) = (
        milli.from_si(yi, Dim::NEWTON_METRE2),
        milli.from_si(m_si, Dim::NEWTON_METRE),
        milli.from_si(p.l, Dim::LENGTH),
    );
    let arg = |m: f64, yi: f64| (m + 0.3 * yi) / yi;
    let (a_si, a_m) = (arg(m_si, yi), arg(m_m, yi_m));
    let solve = |yi: f64, m: f64, l: f64, g: f64| -> String {
        let u = match Uniform::new(m) {
            Ok(u) => u,
            Err(e) => return e.to_string(),
        };
        match PaperOmega::with_coefficients((0.3 * yi, 1e9, g, 1e9), yi, &u, MReading::Printed, 1.0)
            .and_then(|w| w.check(l, 64))
        {
            Ok(r) => {
                let res = r.max_residual / r.curvature_scale;
                format!(
                    "Eq (63) residual {res:.3e} ({})",
                    if res <= 1e-6 { "holds" } else { "fails" }
                )
            }
            Err(e) => format!("undefined: {e}"),
        }
    };
    let in_si = solve(yi, m_si, p.l, 1e-3);
    let in_milli = solve(yi_m, m_m, l_m, milli.from_si(1e-3, Dim::LENGTH));
    Ok(Outcome::measured(
        (a_m - a_si).abs() / a_si.abs(),
        format!(
            "f = 0.3·YI, g = 1 mm, uniform M (κL = {kl}; {}): the arcsin argument (M + f)/YI is {a_si:.6} in SI and {a_m:.6} in (mm, ms, mg) — its relative change is the residual (fails: dimensions). In SI: {in_si}; in (mm, ms, mg): {in_milli}",
            strain_note(c, m_si)
        ),
    ))
}

/// Evidence 3: Eq (63) → Eq (59) when ω′² is dropped (small deflection).
fn evidence3_linear_limit(c: &Ctx, kl: f64) -> Result<Outcome> {
    let l = c.p.l;
    let k = kl / l;
    let (x_exact, _, _) = circular_arc_tip(k, l);
    let linear = 0.5 * k * l * l; // Eq (59) tip for uniform M
    Ok(Outcome::measured(
        (linear - x_exact).abs() / x_exact,
        format!(
            "uniform M, κL = {kl}: linear tip κL²/2 against the exact arc (1 − cos κL)/κ; {}",
            strain_note(c, k * c.beam.yi)
        ),
    ))
}

/// Eq (71)–(72) on the z form against the arc-length tip, at `tips[i]`.
fn eq71_72_vs_exact_tip(c: &Ctx, i: usize) -> Result<Outcome> {
    let (kl, z_tip, arc_tip) = c.tips[i];
    Ok(Outcome::measured(
        (z_tip - arc_tip).abs() / arc_tip.abs(),
        format!(
            "z form of Eq (63) + Eqs (71)–(72), tolerance 1e-12, against the arc-length elastica: tips {z_tip:.6e} and {arc_tip:.6e} m; uniform M, {}",
            strain_note(c, kl / c.p.l * c.beam.yi)
        ),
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
                format!(
                    "relative gap |ω(L) − ω(z_L)|/ω(z_L) at κL = {kl} (ω(L) = {w70:.6e} m, ω(z_L) = {z_tip:.6e} m): small for small κL, large beyond (as the paper says); uniform M, {}",
                    strain_note(c, u.m)
                ),
            ),
            None => Outcome::undefined_in("70", "Eq (70) is defined", "ω′ diverges before z = L"),
        },
    )
}

/// κL = 2 under a uniform moment: the z form ω′ = κz/√(1 − κ²z²) turns
/// vertical at z = 1/κ, where its graph has used the arc length π/(2κ) <
/// L. Eq (72) has no root z_L, and the largest tip a graph ω(z) can give is
/// ω(1/κ) = 1/κ, against the exact arc's (1 − cos κL)/κ.
fn eq71_72_vs_exact_tip_kl_2(c: &Ctx) -> Result<Outcome> {
    let (l, yi) = (c.p.l, c.beam.yi);
    let kl = 2.0;
    let kappa = kl / l;
    let u = Uniform::new(kappa * yi)?;
    let arc = solve_arc_length(&c.beam, &u, MomentCoordinate::MaterialArcLength, &c.tol)?;
    let z_form = match solve_z_form(&c.beam, &u, MomentCoordinate::DeformedZ, &c.tol) {
        Ok(z) => format!("the z-form solver returned a tip {:.6e} m", z.tip_x),
        Err(e) => format!("the z-form solver refuses: {e}"),
    };
    let best = 1.0 / kappa;
    Ok(Outcome::measured(
        (best - arc.tip_x).abs() / arc.tip_x.abs(),
        format!(
            "uniform M, κL = {kl} > π/2 ({}): the graph ω(z) turns vertical at z = 1/κ after arc length π/(2κ) = {:.4} L < L, so Eq (72) has no root; the largest tip the z form can give is ω(1/κ) = 1/κ = {best:.6e} m = {:.4} L against the exact arc's (1 − cos κL)/κ = {:.6e} m = {:.4} L (tip angle {:.4} rad > π/2: the strip curls back, which no graph over z represents); residual |1/κ − x_tip|/x_tip; {z_form}",
            strain_note(c, u.m),
            std::f64::consts::FRAC_PI_2 / kl,
            best / l,
            arc.tip_x,
            arc.tip_x / l,
            arc.tip_theta
        ),
    ))
}

/// The Eq-55-shaped test moment M(c) = (YI/L)(a + b·c/L + e·cosh αc).
struct CoshMoment {
    scale: f64,
    l: f64,
    alpha: f64,
}

impl CoshMoment {
    const A: f64 = 0.5;
    const B: f64 = 0.5;
    const E: f64 = 0.2;
}

impl MomentProfile for CoshMoment {
    fn moment(&self, c: f64) -> f64 {
        self.scale * (Self::A + Self::B * c / self.l + Self::E * (self.alpha * c).cosh())
    }
    fn derivative(&self, c: f64) -> f64 {
        self.scale * (Self::B / self.l + Self::E * self.alpha * (self.alpha * c).sinh())
    }
    fn integral(&self, c: f64) -> f64 {
        self.scale
            * (Self::A * c
                + 0.5 * Self::B * c * c / self.l
                + Self::E * (self.alpha * c).sinh() / self.alpha)
    }
}

/// Eq (63) reads M at the deformed z; the material carries M at its arc
/// length s. Same moment law, both readings, arc-length elastica.
fn eq63_deformed_vs_material(c: &Ctx) -> Result<Outcome> {
    let p = &c.p;
    let d = p.derived()?;
    let a_l = p.a_l.at(c.v);
    let w = Wavenumbers::new(p, &d, a_l);
    if w.alpha3_sq <= 0.0 {
        return Ok(Outcome::undefined(format!(
            "α̂3² = {:.4e} 1/m² ≤ 0 at a_L = {a_l}: the Eq-55-shaped moment has no real cosh α̂3z",
            w.alpha3_sq
        )));
    }
    let m = CoshMoment {
        scale: c.beam.yi / p.l,
        l: p.l,
        alpha: w.alpha3_sq.sqrt(),
    };
    let material = solve_arc_length(&c.beam, &m, MomentCoordinate::MaterialArcLength, &c.tol)?;
    let deformed = solve_arc_length(&c.beam, &m, MomentCoordinate::DeformedZ, &c.tol)?;
    let dx = (deformed.tip_x - material.tip_x).abs() / material.tip_x.abs();
    let dth = (deformed.tip_theta - material.tip_theta).abs() / material.tip_theta.abs();
    Ok(Outcome::measured(
        dx.max(dth),
        format!(
            "M = (YI/L)(0.5 + 0.5c/L + 0.2 cosh α̂3c), α̂3 = {:.4} 1/m (α̂3L = {:.4}, a_L = {a_l}); {}: tip x {:.6e} m at the material s against {:.6e} m at the deformed z ({:.3e} relative), tip angle {:.6} against {:.6} rad ({:.3e}); residual the larger — the deformed z runs short of s (z_tip = {:.4} L), so Eq (63) reads a smaller moment near the tip",
            m.alpha,
            m.alpha * p.l,
            strain_note(c, m.moment(p.l)),
            material.tip_x,
            deformed.tip_x,
            dx,
            material.tip_theta,
            deformed.tip_theta,
            dth,
            deformed.tip_z / p.l
        ),
    ))
}

/// Which number of the Eq (52) tip gap a claim reports.
#[derive(Clone, Copy)]
enum GapPart {
    Total,
    MissingH,
    ZFactor,
}

/// Small-deflection tip ∫₀^L (L − s)·M(s) ds / YI of a moment table (Simpson, 200 intervals).
fn linear_tip(c: &Ctx, m: &dyn Fn(f64) -> Result<f64>) -> Result<f64> {
    let (l, n) = (c.p.l, 200usize);
    let mut sum = 0.0;
    for i in 0..=n {
        let s = l * i as f64 / n as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * (l - s) * m(s)?;
    }
    Ok(sum * l / (3.0 * n as f64) / c.beam.yi)
}

/// The elastica tip (arc length, material M) of a moment tabulated on 33 z.
fn elastica_tip(c: &Ctx, m: &dyn Fn(f64) -> Result<f64>) -> Result<(Shape, f64)> {
    let zs: Vec<f64> = (0..=32).map(|i| c.p.l * i as f64 / 32.0).collect();
    let ms = zs.iter().map(|&z| m(z)).collect::<Result<Vec<f64>>>()?;
    let peak = ms.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let t = Tabulated::new(zs, ms, Interpolation::CubicNatural)?;
    Ok((
        solve_arc_length(&c.beam, &t, MomentCoordinate::MaterialArcLength, &c.tol)?,
        peak,
    ))
}

/// The tip of Eq (52) as printed against the tip of Eq (51), and the log
/// shares of its factors: the missing h (Eq 53 printed against Eq 53 with
/// h, z-independent), the z-factor (Eq 53's cosh α̂3z, which Eq 51 gives
/// for the Eq-53-consistent Eq 21, against the printed c3(sinh + cosh)),
/// and the large deflection of the 11 mm tip (elastica against linear).
fn tip_gap(c: &Ctx, part: GapPart) -> Result<Outcome> {
    let v = c.v;
    let p0 = Params {
        upsilon: [0.0; 8],
        gamma: [0.0; 3],
        harmonics: 1,
        ..c.p.clone()
    };
    let d = p0.derived()?;
    let printed = PrintedMoment::new(&p0, &d, Eq53Reading::Printed);
    let with_h = PrintedMoment::new(&p0, &d, Eq53Reading::WithH);
    // Eq (51) for the corner-consistent Eq (21), the reading that meets
    // Eq (19) (the tip of the scene table1-physical).
    let opts = ModelOptions {
        z_factor: ZFactorReading::CornerConsistent,
        ..c.options
    };
    let model = Model::new(&p0, VoltageInput::Constant { value: v }, opts)?;
    let m52 = |z: f64| Ok(printed.eq52(z, v)?);
    let m52h = |z: f64| Ok(with_h.eq52(z, v)?);
    let m51 = |z: f64| Ok(model.moment_separable(z, 0.0)?);
    let (tip52, peak52) = elastica_tip(c, &m52)?;
    let (tip51, peak51) = elastica_tip(c, &m51)?;
    let (l52, l52h, l51) = (
        linear_tip(c, &m52)?,
        linear_tip(c, &m52h)?,
        linear_tip(c, &m51)?,
    );
    let total = tip52.tip_x / tip51.tip_x;
    let f_h = l52 / l52h;
    let f_z = l52h / l51;
    let f_nl = (tip52.tip_x / l52) / (tip51.tip_x / l51);
    let share = |f: f64| f.ln() / total.ln();
    let detail = format!(
        "V = {v} V, {} z-factor in Eq (51) (the one meeting Eq 19; Eq 53 as printed keeps only c3·cosh α̂3z of its z-derivative): tip of Eq (52) {:.4e} m ({}), of Eq (51) {:.4e} m ({}); ratio {total:.5e} = missing h {f_h:.5e} (log share {:.4}) × z-factor {f_z:.5e} (log share {:.4}) × large deflection {f_nl:.5} (log share {:.4}); the product {:.5e}",
        opts.z_factor.name(),
        tip52.tip_x,
        strain_note(c, peak52),
        tip51.tip_x,
        strain_note(c, peak51),
        share(f_h),
        share(f_z),
        share(f_nl),
        f_h * f_z * f_nl
    );
    Ok(Outcome::measured(
        match part {
            GapPart::Total => (tip52.tip_x - tip51.tip_x).abs() / tip51.tip_x.abs(),
            GapPart::MissingH => share(f_h),
            GapPart::ZFactor => share(f_z),
        },
        detail,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ledger::{AnyTopic, LedgerInputs};

    /// Every tip claim of the ledger stays below the surface-strain gate:
    /// its peak h·κ (reported in its detail) is under 2 %.
    #[test]
    fn every_tip_claim_is_below_the_strain_gate() {
        let inputs = LedgerInputs {
            params: Params {
                harmonics: 8,
                upsilon: [1000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                ..Params::default()
            },
            input: VoltageInput::Sine {
                amplitude: 2.3,
                frequency: 0.16,
                phase: 0.0,
            },
            options: ModelOptions::default(),
        };
        let claims = TOPIC.evaluate(&inputs, false).unwrap();
        let mut seen = 0;
        for claim in &claims {
            for part in claim.detail.split("h·κ = ").skip(1) {
                let x: f64 = part.split(' ').next().unwrap().parse().unwrap();
                assert!(x < STRAIN_GATE, "{}: h·κ = {x}", claim.id);
                seen += 1;
            }
        }
        assert!(seen >= 10, "only {seen} strain notes found");
    }
}
