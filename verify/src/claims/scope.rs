//! What the paper claims, where, and in which regime: one entry per claim id.
//!
//! The claim modules measure; this table judges. A measurement inside the
//! paper's regime keeps its threshold verdict (`holds` / `fails`); one that
//! holds only under a condition the paper does not state becomes `holds_if`;
//! one beyond what the paper claims becomes `out_of_scope` (information,
//! never a fail). A claim id without an entry is an error of the ledger.

use super::{Claim, Verdict};
use crate::error::{Error, Result};

/// How a measurement relates to the paper's claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judgement {
    /// Tested as the paper states it: the threshold decides.
    InScope,
    /// Holds only under this condition (a reading, a value of a free constant).
    HoldsIf(&'static str),
    /// Beyond the claim, for this reason.
    OutOfScope(&'static str),
}

/// One entry: the paper's statement (quoted or closely paraphrased, with
/// where it is), its regime, and the judgement of the measurement.
#[derive(Debug, Clone, Copy)]
pub struct Scope {
    /// Claim id.
    pub id: &'static str,
    /// The paper's words and where they are.
    pub paper: &'static str,
    /// The regime the paper claims.
    pub regime: &'static str,
    /// How the measurement is judged.
    pub judgement: Judgement,
}

use Judgement::{HoldsIf, InScope, OutOfScope};

const LINEAR: &str = "linearised transport (Eq 12), Table 1 values, ΔV = 0";
const EQ16: &str = "§II.B, Eq (20): \"the calculated φ(x,y,z,t) using this method [separation of variables]\" is \"the answer of Eq (16)\"";
const EQ19: &str = "§II.B, Eq (19): \"the governing boundary conditions of this boundary problem\" — φ = ±V_I/2 at the clamp corners, ±a_L·V_I/2 at z = L";
const EQ53: &str = "§II.E, Eq (52)–(53): \"by combination of (51) and (41) to (45) and solving integration terms … we can find M_zy as (52)\"";
const UNITS: &str = "implicit in every formula: a physical law gives the same physical value in any consistent units";
const ALL_DEFL: &str =
    "\"in all deformation situations (small to large deformation situations)\" (Evidence 4)";
const EQ64: &str = "§II.F, Eq (64): \"Eq (63) is a nonlinear PDE, but it is solvable analytically. If we solve this PDE, ω(z,t) will be obtained as follows\"";

/// Every claim's scope.
pub const SCOPES: &[Scope] = &[
    Scope {
        id: "eq12_linearisation_at_2v3",
        paper: "§II.A, Eqs (10)–(12): term 1 of Eq (10) (the product of ρ and ∇φ) is dropped, leaving the linear Eq (12), and the model is then applied at V_I = 2.3 V (Figs 4–6)",
        regime: "the paper's operating voltage V_I = 2.3 V, Table 1 values, ΔV = 0, steady 1D blocking electrodes",
        judgement: InScope,
    },
    Scope {
        id: "eq14_from_eq12",
        paper: "§II.A, Eqs (13)–(14): \"using a combination of equations (12), (5) and (4) we can find a PDE for … ρ\", K = F²C⁻dκe⁻¹K̃",
        regime: LINEAR,
        judgement: InScope,
    },
    Scope {
        id: "eq9_from_eq6_eq8",
        paper: "§II.A, Eq (9): \"by combination Eq (1) to (4), (6) and (8), we will have the following formula for J\"",
        regime: "v → 0 (Eq 8), any ΔV",
        judgement: InScope,
    },
    Scope {
        id: "eq10_from_eq9",
        paper: "§II.A, Eq (10): \"we apply the divergence operator (∇·) in both sides of Eq (9) …\"",
        regime: "v → 0, any ΔV",
        judgement: HoldsIf("\"∇ρ²\" in Eq (10) read as ∇²ρ (the printed ∇(ρ²) is a vector)"),
    },
    Scope {
        id: "eq13_from_eq12",
        paper: "§II.A, Eq (13): \"using a combination of equations (12), (5) and (4) we can find a PDE for calculation of ρ\"",
        regime: LINEAR,
        judgement: InScope,
    },
    Scope {
        id: "eq37_direction_of_a",
        paper: "§II.C, Eqs (32)–(38): with the ramps Ω = r·t·u(t), \"we can calculate ∇_A C⁺ as (37)\"",
        regime: "t > 0 (A = 0 at t = 0)",
        judgement: InScope,
    },
    Scope {
        id: "eq40_from_eq4_eq15",
        paper: "§II.D, Eq (40): \"It is so simple to find C⁺ by the combination of (1) to (4)\"",
        regime: "any φ",
        judgement: InScope,
    },
    Scope {
        id: "evidence1_eq17",
        paper: "§II.A, Evidence 1: \"If we extend Eq (16) just for x variable, easily it will be changed to (17)\", a of Eq (18)",
        regime: "1D (x only)",
        judgement: InScope,
    },
    Scope {
        id: "eq10_term2_over_term1",
        paper: "§II.A, after Eq (11): \"the ratio between the term 2 and term 1 is on the order of 5×10⁻¹⁰ … so we can ignore term 2\"",
        regime: "stated without condition; tested at the paper's operating point V = 2.3 V (Figs 4–6)",
        judgement: InScope,
    },
    Scope {
        id: "eq16_by_eq20_u1_lambda_model",
        paper: EQ16,
        regime: "constant V, U2 = 0 (Ψ = 0); k1, λ \"constant coefficients\" left free",
        judgement: HoldsIf("λ = K − dK̂ (the paper fixes no λ; with K̂ = a² this is λ = 0)"),
    },
    Scope {
        id: "eq16_by_eq20_u1_lambda_one_per_s",
        paper: EQ16,
        regime: "constant V, U2 = 0",
        judgement: OutOfScope("the paper fixes no λ; λ = 1/s is our choice, showing λ = K − dK̂ is necessary"),
    },
    Scope {
        id: "eq16_by_eq20_u1_lambda_k",
        paper: EQ16,
        regime: "constant V, U2 = 0",
        judgement: OutOfScope("the paper fixes no λ; λ = K is our choice, showing λ = K − dK̂ is necessary"),
    },
    Scope {
        id: "eq16_by_eq20_time_varying_input",
        paper: EQ16,
        regime: "V_I(t) time-varying: U1(x,y,z,t) of Eq (21) carries V_I(t), the paper's sine/chirp/PRBS inputs",
        judgement: InScope,
    },
    Scope {
        id: "eq16_by_eq20_with_u2",
        paper: EQ16,
        regime: "the series U2 of Eq (22) has N → ∞ terms",
        judgement: OutOfScope("a truncation (N = harmonics per axis) is tested; the truncated series is not the series — see eq16_by_eq20_with_u2_n_to_inf (the limit) and eq16_by_eq20_with_u2_termwise_trend"),
    },
    Scope {
        id: "eq16_by_eq20_with_u2_n_to_inf",
        paper: EQ16,
        regime: "N → ∞: the limit S_N → R of the x-series, constant V, interior points",
        judgement: HoldsIf("Ψ_odd harmonic (∇²R = 0): γ3 = 0 under the printed Eq (29), whose γ3·x·z²/2 is its only odd term with ∇² ≠ 0, or the symmetric γ3 reading"),
    },
    Scope {
        id: "eq16_by_eq20_with_u2_termwise_trend",
        paper: EQ16,
        regime: "finite N, N → 2N, the truncated series differentiated term by term",
        judgement: OutOfScope("the paper claims the limit (eq16_by_eq20_with_u2_n_to_inf), not that the termwise-differentiated truncation converges; ∇² of the k-th term grows as k² against its 1/k coefficient"),
    },
    Scope {
        id: "eq19_corners_printed",
        paper: EQ19,
        regime: "t = 0, constant V, Eq (21) as printed",
        judgement: InScope,
    },
    Scope {
        id: "eq19_corners_corner_consistent",
        paper: EQ19,
        regime: "t = 0, constant V",
        judgement: HoldsIf("Eq (21)'s z-factor read c3·sinh α̂3z + cosh α̂3z (not the printed c3(sinh + cosh)), k1 = 1"),
    },
    Scope {
        id: "eq19_corners_eq53_consistent",
        paper: EQ19,
        regime: "t = 0, constant V, Eq (21)'s z-factor as Eq (53) integrates it (c3·sinh α̂3z)",
        judgement: InScope,
    },
    Scope {
        id: "eq26_identity",
        paper: "§II.B, Eq (26): α̂1, α̂2, α̂3 \"have to always satisfy the following condition\"",
        regime: "any a_L",
        judgement: InScope,
    },
    Scope {
        id: "eq22_x_basis_orthogonal",
        paper: "§II.B, Eqs (22), (27): the normalisation 8/(2hWL) of a_mnp presumes an orthogonal basis",
        regime: "every N (a property of the basis)",
        judgement: InScope,
    },
    Scope {
        id: "eq22_even_part_of_psi",
        paper: "§II.B, Eqs (22), (27)–(29): U2 with a_mnp of Eq (27) carries the source Ψ of Eq (29)",
        regime: "every N, hence N → ∞ (each projection is exactly 0)",
        judgement: InScope,
    },
    Scope {
        id: "eq27_source_converges_eq27",
        paper: "§II.B, Eq (27): a_mnp as printed",
        regime: "N → ∞ (measured as the convergence factor N → 2N)",
        judgement: InScope,
    },
    Scope {
        id: "eq27_source_converges_gram_projection",
        paper: "§II.B, Eq (27): a_mnp",
        regime: "N → ∞ (measured as the convergence factor N → 2N)",
        judgement: HoldsIf("a_mnp read as the true L² projection in x (the printed normalisation does not converge), to the odd-in-x part of Ψ"),
    },
    Scope {
        id: "eq30_rho0_is_boundary_value",
        paper: "§II.B, after Eq (30): \"ρ0 is the boundary value of ρ(x,t) in x = h\"",
        regime: "Eq (30) itself, any V",
        judgement: InScope,
    },
    Scope {
        id: "evidence2_eq30_form_small_v",
        paper: "§II.B, Evidence 2: \"If we extend Eq 20 just for small amount of x variable (Means small deformation situation) and ignore y and z variables, it will be changed to\" Eq (30)",
        regime: "small deformation: V = 1 mV ≪ RT/F, 1D (y, z ignored)",
        judgement: InScope,
    },
    Scope {
        id: "evidence2_eq30_form",
        paper: "§II.B, Evidence 2 (as above)",
        regime: "small deformation",
        judgement: OutOfScope("tested at the scene's peak voltage (2.3 V, the paper's large-deformation operating point); Evidence 2 claims the small-deformation limit — see evidence2_eq30_form_small_v"),
    },
    Scope {
        id: "eq41_vs_eq39",
        paper: "§II.D, Eq (41): \"Now we can calculate ∇_A C⁺ using (37) and finally σ will be obtained by (41)\"",
        regime: "φ of Eq (20) with the constants k1, λ that Eqs (16) and (19) allow",
        judgement: OutOfScope("k1 = 2, λ = 1/s: values Eqs (19) (k1 = 1) and (16) (λ = K − dK̂) exclude; shows Eq (41) drops k1·e^{−λt}"),
    },
    Scope {
        id: "eq41_vs_eq39_forced_constants",
        paper: "§II.D, Eq (41), as above",
        regime: "k1 = 1, λ = K − dK̂ (forced by Eqs 19, 16)",
        judgement: HoldsIf("k1·e^{−λt} = 1, i.e. k1 = 1 and λ = 0 — the values Eqs (16) and (19) force at K̂ = a²"),
    },
    Scope {
        id: "eq48_mzx_is_zero",
        paper: "§II.E, after Eq (50): \"As has been depicted in Fig 3, M_zx is absolute zero\"",
        regime: "σ_zz = σ of Eq (41), over the strip [−h, h] × [0, W], any V",
        judgement: InScope,
    },
    Scope {
        id: "eq53_vs_eq51_printed_zfactor_eq53_consistent",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V; Eq (53) as printed",
        judgement: InScope,
    },
    Scope {
        id: "eq53_vs_eq51_with_h_zfactor_eq53_consistent",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V",
        judgement: HoldsIf("an h restored in Eq (53) (1 − α̂1h·coth α̂1h) and Eq (21)'s z-factor read c3·sinh α̂3z"),
    },
    Scope {
        id: "eq53_vs_eq51_with_h_zfactor_printed",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V; Eq (21) as printed, h restored in Eq (53)",
        judgement: InScope,
    },
    Scope {
        id: "eq53_vs_eq51_with_h_zfactor_corner_consistent",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V; Eq (21) read as meeting Eq (19), h restored in Eq (53)",
        judgement: InScope,
    },
    Scope {
        id: "corrected_eq53_vs_eq51",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V, k1 = 2, λ = 1/s so that k1e^{−λt} shows",
        judgement: HoldsIf("the corrected Eq (53): h restored, the sinh α̂3z term of the corner-consistent z-factor kept, k1e^{−λt} of Eq (20) carried (ipmc3d::model::corrected)"),
    },
    Scope {
        id: "corrected_eq53_vs_eq51_quadrature",
        paper: EQ53,
        regime: "U1 part (Ψ = 0), constant V, k1 = 2, λ = 1/s; Eq (51) by quadrature",
        judgement: HoldsIf("the corrected Eq (53) (ipmc3d::model::corrected)"),
    },
    Scope {
        id: "corrected_eq41_time_factor",
        paper: "§II.D, Eq (41): σ = −(κeσ0/(F r̂))(A1 + A2 + A3 + A4) \"by combination of (37), (39) and (40)\"",
        regime: "k1 = 2, λ = 1/s, t = 0.5 s",
        judgement: HoldsIf("the corrected Eq (41): the factor k1e^{−λt} of Eq (20) restored"),
    },
    Scope {
        id: "corrected_x_basis_orthogonal",
        paper: "§II.B, Eqs (22), (27): a_mnp = (8K̂/(2hWL))∫∫∫ΨΞ/(…) — the normalisation of an orthogonal basis with norms h, W/2, L/2",
        regime: "the corrected x-basis sin((m+1)π(x + h)/2h), any N",
        judgement: HoldsIf("the corrected x-basis of Eq (22): the argument shifted by h (ipmc3d::model::basis::SineBasis::x_complete)"),
    },
    Scope {
        id: "corrected_series_converges_to_psi",
        paper: "§II.B, Eqs (22), (27)–(29): U2 is the series whose source is Ψ of Eq (29)",
        regime: "the ledger's Ψ (Υ1 = 1000 V/m, Υ8 = 1 V), N = 8 → 16",
        judgement: HoldsIf("the corrected x-basis of Eq (22) with Eq (27) as printed"),
    },
    Scope {
        id: "eq55_vs_eq52",
        paper: "§II.E, Eq (55): \"if we want to show M_zy by a unit equation we can use the following\"",
        regime: "any t > 0",
        judgement: InScope,
    },
    Scope {
        id: "eq60_integral_vs_result",
        paper: "§II.F, Eq (60): I = ∫∫∫(x² + z²) dx dy dz ⇒ I = (2/3)h³WL",
        regime: "the box [−h, h] × [0, W] × [0, L]",
        judgement: InScope,
    },
    Scope {
        id: "units_k_eq14",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_a_eq18",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_alpha2_eq24",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_alpha3_sq_eq25",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_phi_eq20",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_m_eq52_printed",
        paper: UNITS,
        regime: "any units; Eq (53) as printed",
        judgement: InScope,
    },
    Scope {
        id: "units_m_eq52_with_h",
        paper: UNITS,
        regime: "any units",
        judgement: HoldsIf("an h restored in Eq (53) (1 − α̂1h·coth α̂1h)"),
    },
    Scope {
        id: "units_m_eq51",
        paper: UNITS,
        regime: "any units",
        judgement: InScope,
    },
    Scope {
        id: "units_i_eq60_printed",
        paper: UNITS,
        regime: "any units; Eq (60) as printed",
        judgement: InScope,
    },
    Scope {
        id: "units_i_standard",
        paper: UNITS,
        regime: "any units",
        judgement: OutOfScope("W(2h)³/12 is the textbook second moment, not a formula of the paper: a control for the unit test"),
    },
    Scope {
        id: "eq66_s_real_during_experiment",
        paper: "§III.B, Table 2 with Eqs (64)–(68): the fitted model \"can follow the actual output precisely\" over the 80 s experiments (Figs 4–6)",
        regime: "Table 2's k_f, τ_f, t ∈ [0, 80 s]",
        judgement: InScope,
    },
    Scope {
        id: "eq64_solves_eq63_m_printed_kl_0.01",
        paper: EQ64,
        regime: "any deformation; a cantilever (ω(0) = ω′(0) = 0); m = M_zy as printed; κL = 0.01",
        judgement: InScope,
    },
    Scope {
        id: "eq64_solves_eq63_m_printed_kl_0.5",
        paper: EQ64,
        regime: "any deformation; m = M_zy as printed; κL = 0.5",
        judgement: InScope,
    },
    Scope {
        id: "eq64_solves_eq63_m_integrated_kl_0.01",
        paper: EQ64,
        regime: "any deformation; m = ∫M dz (the undefined m read dimensionless); κL = 0.01",
        judgement: InScope,
    },
    Scope {
        id: "eq64_solves_eq63_m_integrated_kl_0.5",
        paper: EQ64,
        regime: "any deformation; m = ∫M dz; κL = 0.5",
        judgement: InScope,
    },
    Scope {
        id: "evidence3_linear_limit_kl_0.001",
        paper: "§II.F, Evidence 3: \"if we ignore term (∂ω/∂z)², it will be changed to governing PDE of LEB beam theory (Eq 59)\"",
        regime: "small deflection (κL = 1e-3)",
        judgement: InScope,
    },
    Scope {
        id: "evidence3_linear_limit_kl_1",
        paper: "§II.F, Evidence 3 (as above)",
        regime: "small deflection",
        judgement: OutOfScope("κL = 1 is a large deflection; Evidence 3 claims only the small-deflection limit — the gap measures how large deflection departs from it"),
    },
    Scope {
        id: "eq71_72_vs_exact_tip_kl_0.01",
        paper: "§II.F, Eqs (71)–(72): \"using our proposed relation (Eq (71)) we can find accurate tip displacement\"",
        regime: ALL_DEFL,
        judgement: InScope,
    },
    Scope {
        id: "eq71_72_vs_exact_tip_kl_1",
        paper: "§II.F, Eqs (71)–(72), as above",
        regime: ALL_DEFL,
        judgement: InScope,
    },
    Scope {
        id: "evidence4_eq70_error_kl_0.01",
        paper: "§II.F, Evidence 4: Eq (70) \"is just an approximation in the very small deformation situation\"",
        regime: "very small deformation (κL = 0.01)",
        judgement: InScope,
    },
    Scope {
        id: "evidence4_eq70_error_kl_1",
        paper: "§II.F, Evidence 4 (as above): beyond small deformation Eq (70) is \"absolutely wrong\"",
        regime: "large deformation (κL = 1)",
        judgement: InScope,
    },
];

/// The scope entry of `id`, if any.
pub fn scope_of(id: &str) -> Option<&'static Scope> {
    SCOPES.iter().find(|s| s.id == id)
}

/// Judges a measured claim by its scope entry.
pub fn judge(mut c: Claim) -> Result<Claim> {
    let s = scope_of(&c.id).ok_or_else(|| {
        Error::invalid(
            "claims.scope",
            &c.id,
            "a claim id with an entry in claims::scope::SCOPES",
        )
    })?;
    c.paper = s.paper.to_string();
    c.regime = s.regime.to_string();
    match s.judgement {
        InScope => {}
        HoldsIf(cond) => {
            if c.verdict == Verdict::Holds {
                c.verdict = Verdict::HoldsIf;
            }
            c.condition = Some(cond.to_string());
        }
        OutOfScope(why) => {
            c.detail = format!(
                "{}; against its threshold alone it would be `{}`",
                c.detail,
                c.verdict.name()
            );
            c.verdict = Verdict::OutOfScope;
            c.condition = Some(why.to_string());
        }
    }
    Ok(c)
}
