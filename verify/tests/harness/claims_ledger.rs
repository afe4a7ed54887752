//! The paper-claims ledger at Table 1 values: the verdicts it reaches, with
//! the residuals that decide them. Numbers seen (N = 8, V = 2.3 V):
//! eq10 term ratio 1.10e-2 (= RT/FV); Eq 16 with λ = 1/s 1.4e-5 (= λ/2K);
//! sine input 3.9e-6; with U2 1.0; printed Eq 19 corners 18.2; Gram
//! off-diagonal 0.85; Eq 27 source error 0.94 → 0.97 (N → 2N), Gram 0.31 →
//! 0.22; Eq 53 printed vs Eq 51 1.1e4, with h 2.6e-16; Eq 55/52 = t;
//! Eq 60 integral/result − 1 = 9.9e4; units: Eq 53 printed and Eq 60 change.

use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;
use ipmc3d_verify::claims::{ledger, Claim, LedgerInputs, Verdict};

fn table1_ledger() -> Vec<Claim> {
    let mut params = Params {
        harmonics: 8,
        ..Params::default()
    };
    params.upsilon[0] = 1e3; // Ψ = 1e3 V/m·x + 1 V: an odd and an even part
    params.upsilon[7] = 1.0;
    ledger(&LedgerInputs {
        params,
        input: VoltageInput::default(),
        options: ModelOptions::default(),
    })
    .unwrap()
}

fn find<'a>(l: &'a [Claim], id: &str) -> &'a Claim {
    l.iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

fn residual(l: &[Claim], id: &str) -> f64 {
    find(l, id).residual.unwrap_or(f64::NAN)
}

#[test]
fn ledger_residuals_are_finite_and_verdicts_consistent() {
    let l = table1_ledger();
    assert!(l.len() >= 30, "{} claims", l.len());
    for c in &l {
        match c.verdict {
            Verdict::Undefined => assert!(c.residual.is_none(), "{}", c.id),
            v => {
                let r = c.residual.unwrap();
                assert!(r.is_finite(), "{}", c.id);
                assert_eq!(v == Verdict::Holds, r <= c.threshold, "{}", c.id);
            }
        }
    }
}

#[test]
fn ledger_identities_hold_to_rounding() {
    let l = table1_ledger();
    for id in [
        "eq14_from_eq12",
        "evidence1_eq17",
        "eq16_by_eq20_u1_lambda_model",
        "eq19_corners_corner_consistent",
        "eq26_identity",
        "eq53_vs_eq51_with_h_zfactor_eq53_consistent",
        "units_k_eq14",
        "units_phi_eq20",
        "units_m_eq52_with_h",
        "units_m_eq51",
        "units_i_standard",
    ] {
        assert!(residual(&l, id) < 1e-13, "{id}: {}", residual(&l, id));
    }
}

#[test]
fn ledger_measures_the_papers_inconsistencies() {
    let l = table1_ledger();
    let rt_over_fv = 8.3143 * 293.0 / (96458.0 * 2.3);
    assert!((residual(&l, "eq10_term2_over_term1") / rt_over_fv - 1.0).abs() < 1e-3);
    // λ ≠ K − dK̂ leaves a residual λ/(λ + 2K) (ψ_t = −λψ, d∇²ψ = Kψ).
    let k = Params::default().derived().unwrap().k;
    assert!(
        (residual(&l, "eq16_by_eq20_u1_lambda_one_per_s") / (1.0 / (1.0 + 2.0 * k)) - 1.0).abs()
            < 1e-6
    );
    assert!(residual(&l, "eq16_by_eq20_time_varying_input") > 1e-7);
    assert!(residual(&l, "eq16_by_eq20_with_u2") > 0.1);
    assert!(residual(&l, "eq19_corners_printed") > 1.0);
    assert!(residual(&l, "eq22_x_basis_orthogonal") > 0.1);
    assert!((residual(&l, "eq22_even_part_of_psi") - 1.0).abs() < 1e-12);
    // Printed Eq 27: S_N → 2Ψ_odd, so the error does not fall with N.
    assert!(residual(&l, "eq27_source_converges_eq27") > 0.95);
    assert!(residual(&l, "eq27_source_converges_gram_projection") < 0.9);
    let h = Params::default().h;
    assert!((residual(&l, "eq53_vs_eq51_printed_zfactor_eq53_consistent") * h - 1.0).abs() < 1e-2);
    assert!((residual(&l, "eq55_vs_eq52") - 1.0).abs() < 1e-12); // t − 1 at t = 2 s
    assert!((residual(&l, "units_i_eq60_printed") - 999.0).abs() < 1e-9); // m⁵ vs m⁴: 1e3
    assert!(residual(&l, "units_m_eq52_printed") > 0.5);
    assert_eq!(find(&l, "eq41_vs_eq39").verdict, Verdict::Fails);
}

/// Evidence 2: the 1D limit of Eq (20) has Eq (30)'s form only at V = 0, and
/// Eq (30)'s own ρ(h) is −ρ0 (misfit 0.85 at 2.3 V; 0 to rounding at 0 V).
#[test]
fn ledger_evidence2_holds_only_for_zero_voltage() {
    let mut params = Params::default();
    params.upsilon[0] = 1e3;
    let run = |v: f64| {
        ledger(&LedgerInputs {
            params: params.clone(),
            input: VoltageInput::Constant { value: v },
            options: ModelOptions::default(),
        })
        .unwrap()
    };
    let driven = run(2.3);
    let shorted = run(0.0);
    assert!(residual(&driven, "evidence2_eq30_form") > 0.5);
    assert!(residual(&shorted, "evidence2_eq30_form") < 1e-12);
    assert!((residual(&driven, "eq30_rho0_is_boundary_value") - 2.0).abs() < 1e-12);
}
