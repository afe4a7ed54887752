//! Claims about stress, moment and inertia \[paper Eqs (39)–(60)\].

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope, OutOfScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::face_limit::representation_factor;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::{Eq53Reading, PrintedMoment};
use ipmc3d::model::reading::{StressReading, ZFactorReading};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::quadrature::Rule;
use ipmc3d::signal::VoltageInput;

/// The cross-section integrals of σ at (z, t) by one graded Gauss rule (16
/// points per panel; the y rule is symmetric about W/2).
struct Section {
    /// ∬ (y − W/2)·σ dA: M_zx of Eq (48) about the centroid \[N·m\].
    mzx_centroid: f64,
    /// ∬ |y − W/2|·|σ| dA, the scale of its integrand \[N·m\].
    abs_mzx_centroid: f64,
    /// ∬ y·σ dA: M_zx of Eq (48) about the edge y = 0 \[N·m\].
    mzx_edge: f64,
    /// ∬ x·σ dA: M_zy of Eqs (49), (51) \[N·m\].
    mzy: f64,
    /// ∬ σ dA: the axial force \[N\].
    force: f64,
    /// ∬ |σ| dA \[N\].
    abs_force: f64,
}

fn section(m: &Model, z: f64, t: f64) -> Result<Section> {
    let p = m.params();
    let a1 = m.u1(t)?.wavenumbers().alpha1_sq.abs().sqrt();
    let rx = Rule::graded_both_ends(-p.h, p.h, (1.0 / a1).min(p.h), 16);
    let ry = Rule::composite(0.0, p.w, (p.harmonics / 4).max(2), 16);
    // σ on the tensor grid of the two rules (separable, O(N³ + N²·G)).
    let sigma = super::tensor::sigma_grid(m, &rx.nodes, &ry.nodes, z, t)?;
    let mut s = Section {
        mzx_centroid: 0.0,
        abs_mzx_centroid: 0.0,
        mzx_edge: 0.0,
        mzy: 0.0,
        force: 0.0,
        abs_force: 0.0,
    };
    for (j, (&y, &wy)) in ry.nodes.iter().zip(&ry.weights).enumerate() {
        for (i, (&x, &wx)) in rx.nodes.iter().zip(&rx.weights).enumerate() {
            let sig = sigma[[i, j]];
            let w = wx * wy;
            s.mzx_centroid += w * (y - 0.5 * p.w) * sig; // Eq (48) about y = W/2
            s.abs_mzx_centroid += w * (y - 0.5 * p.w).abs() * sig.abs();
            s.mzx_edge += w * y * sig; // Eq (48) about y = 0
            s.mzy += w * x * sig; // Eq (49), (51)
            s.force += w * sig;
            s.abs_force += w * sig.abs();
        }
    }
    Ok(s)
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
    /// The cross-section integrals of σ at z = L/2, t = 0 (two claims read them).
    sec: Section,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let v = inp.input.peak().max(1e-3);
    let q = Params {
        k1: 2.0,
        lambda: Some(1.0),
        ..p.clone()
    };
    let at_peak = Model::new(p, VoltageInput::Constant { value: v }, inp.options)?;
    Ok(Ctx {
        sec: section(&at_peak, 0.5 * p.l, 0.0)?,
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
            statement: "M_zx = ∬ (y − W/2)·σ_zz dx dy of Eq (48), taken about the centroid y = W/2, vanishes (only M_zy bends the strip)",
            paper: "§II.E, after Eq (50): \"As has been depicted in Fig 3, M_zx is absolute zero\"",
            regime: "σ_zz = σ of Eq (41), over the strip [−h, h] × [0, W], a Ψ even about y = W/2 (the scene's), any V",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Holds, 0.0).with_abs(1e-12),
            eval: eq48_mzx_is_zero,
        },
        ClaimDecl {
            id: "net_axial_force",
            equations: "41, 46, 51",
            statement: "σ of Eq (41) carries no net axial force N = ∬ σ dA (a cantilever with no axial load, bent by M_zy alone)",
            paper: "§II.E, Eqs (46)–(51): the stress enters only through its moments; \"only the M_zy induces to the IPMC and makes IPMC bend\"",
            regime: "σ of Eq (41) over the strip, the input's peak V, z = L/2",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 1.0),
            eval: net_axial_force,
        },
        ClaimDecl {
            id: "eq54_u2_moment_rew",
            equations: "44, 51, 52, 54",
            statement: "Eq (54) is the size of the U2 moment: it carries the r_ew part ∬ x·A3 dA of Eq (51)",
            paper: "§II.E, Eq (54): M2zy = −(2h³W b_mnp/3)(Υ̂2 + Υ̂5W/2 + Υ̂6Wz), Υ̂ \"created by the combination of Υ1 to Υ8 and γ1 to γ3\"",
            regime: "U2 in its N → ∞ limit (termwise each mode's r_ew part vanishes), Table 2 in SI, Table 2's Υ̂2, Υ̂6 read as Ψ's Υ4 [V/m²], Υ7 [V/m³], z = L/2",
            judgement: InScope,
            threshold: 1e-9,
            pin: pin(Verdict::Fails, 3.98828e+17),
            eval: eq54_u2_moment_rew,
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
            id: "h_vs_sample",
            equations: "Table 1, §III.A",
            statement: "2h of Table 1 is the thickness of the tested sample (\"almost 28 × 6 × 0.2 mm³\")",
            paper: "§III.A: \"its dimension is almost 28 × 6 × 0.2 mm³ … DuPont™ Nafion 117\"; Table 1: \"L × W × h = 28 × 6 × 0.0889 [mm³]\", h \"half the thickness of the Nafion membrane\" (nomenclature)",
            regime: "the sample's one-figure thickness 0.2 mm (± 0.05 mm, half its last digit)",
            judgement: InScope,
            threshold: 0.25,
            pin: pin(Verdict::Holds, 0.111),
            eval: h_vs_sample,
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

/// Eq (48): "M_zx is absolute zero" (Fig 3a), σ of Eq (41) as printed,
/// about the centroid y = W/2. σ's r_ew∂yU1 and r_el∂zU1 terms are odd in
/// x and r_M∂xU1 is even about W/2, so ∬(y − W/2)σ = 0; the U2 terms
/// keep that for a Ψ even about W/2.
fn eq48_mzx_is_zero(c: &Ctx) -> Result<Outcome> {
    let (v, s) = (c.v, &c.sec);
    Ok(Outcome::measured(
        (s.mzx_centroid / s.abs_mzx_centroid).abs(),
        format!(
            "|M_zx| / ∬|y − W/2|·|σ| dA at z = L/2, t = 0, V = {v} V, M_zx about the centroid y = W/2 (graded Gauss, 16/panel, symmetric about W/2; the residual is the rounding of a cancellation): M_zx = {:.4e} N·m against its scale {:.4e} N·m and M_zy = {:.4e} N·m. About the edge y = 0 (Eq 48's y ∈ [0, W] read literally) M_zx = {:.4e} N·m = (W/2)·N, {:.4e} × M_zy: the net axial force of net_axial_force, not a moment of the symmetric section",
            s.mzx_centroid,
            s.abs_mzx_centroid,
            s.mzy,
            s.mzx_edge,
            (s.mzx_edge / s.mzy).abs()
        ),
    ))
}

/// N = ∬σ dA: the r_M·∂xU1 term of σ (Eq 42) is even in x and does not
/// integrate to zero.
fn net_axial_force(c: &Ctx) -> Result<Outcome> {
    let (p, v, s) = (&c.inp.params, c.v, &c.sec);
    let area = 2.0 * p.h * p.w;
    Ok(Outcome::measured(
        (s.force / s.abs_force).abs(),
        format!(
            "|∬σ dA| / ∬|σ| dA at z = L/2, t = 0, V = {v} V: N = {:.4e} N, mean stress N/(2hW) = {:.4e} Pa, against ∬|σ| dA = {:.4e} N; N·h/M_zy = {:.4e}. A free cantilever needs N = 0; the r_M·∂xU1 term of Eq (42) is even in x (∂x sinh α̂1x = α̂1 cosh α̂1x) and carries it",
            s.force,
            s.force / area,
            s.abs_force,
            s.force * p.h / s.mzy
        ),
    ))
}

/// The r_ew part of the U2 moment, exactly. A3 = r_ew·∂y(∇²U2) (Eq 44), so
/// ∬x·A3 dA = r_ew∫x[∇²U2]_{y=0}^{y=W} dx. Termwise every mode has
/// sin((n+1)πy/W) = 0 at y = 0, W: zero. In the limit ∇²U2 = K̂(U2 − R)
/// with U2 = 0 and R = c·Ψ_odd at y = 0, W, so with σ = −P(…), P = κeσ0/(F r̂):
///
/// ```text
/// M_rew = P·r_ew·K̂·c·W·(2h³/3)·(Υ4 + Υ7 z)
/// ```
///
/// against Eq (54)'s P·(2h³W b_mnp/3)(Υ̂2 + Υ̂5W/2 + Υ̂6Wz) in Eq (52).
fn eq54_u2_moment_rew(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let d = p.derived()?;
    let pm = PrintedMoment::new(p, &d, Eq53Reading::Printed);
    let pre = pm.prefactor();
    let cx = representation_factor(c.inp.options.coefficients).unwrap_or(1.0);
    let z = 0.5 * p.l;
    let (u4, u7) = (p.upsilon_hat_2, p.upsilon_hat_6);
    let section = 2.0 * p.h.powi(3) / 3.0;
    let per_u4 = pre * p.r_ew * d.k_hat * cx * p.w * section;
    let m_rew = per_u4 * (u4 + u7 * z);
    let m54 = -pre * pm.m2(z);
    Ok(Outcome::measured(
        (m_rew - m54).abs() / m54.abs(),
        format!(
            "exact r_ew part in the limit: M_rew = P·r_ew·K̂·c·W·(2h³/3)·(Υ4 + Υ7z), P = κeσ0/(F r̂) = {pre:.4e} (SI), c = {cx} (the x-series' representation factor); per unit Υ4 it is {per_u4:.4e} N·m per V/m², so with Υ4 = Υ̂2 = {u4}, Υ7 = Υ̂6 = {u7} at z = L/2: M_rew = {m_rew:.4e} N·m against Eq (54) in Eq (52), {m54:.4e} N·m (b_mnp = {}): Eq (54)'s factor 2h³W b_mnp/3 lacks the K̂·r_ew = {:.4e} 1/m² of the exact part (ratio K̂·r_ew·c/b_mnp = {:.4e} 1/m²); for any finite N the termwise r_ew part is exactly 0",
            p.b_mnp,
            p.r_ew * d.k_hat,
            p.r_ew * d.k_hat * cx / p.b_mnp
        ),
    ))
}

/// 2h of Table 1 against the §III.A sample thickness.
fn h_vs_sample(c: &Ctx) -> Result<Outcome> {
    let p = &c.inp.params;
    let sample = SAMPLE_THICKNESS;
    Ok(Outcome::measured(
        (2.0 * p.h - sample).abs() / sample,
        format!(
            "|2h − 0.2 mm|/0.2 mm with h = {:.4} mm: 2h = {:.4} mm is Nafion 117's nominal 178 µm membrane; the sample's \"almost\" 0.2 mm includes the two Pt layers (t_h each, ≈ {:.0} µm if they make up the difference), within the one-figure precision; h read as the whole thickness (0.0889 mm) would be off by {:.3}",
            1e3 * p.h,
            2e3 * p.h,
            0.5e6 * (sample - 2.0 * p.h),
            (p.h - sample).abs() / sample
        ),
    ))
}

/// The sample thickness §III.A states \[m\] ("almost 28 × 6 × 0.2 mm³").
const SAMPLE_THICKNESS: f64 = 0.2e-3;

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
