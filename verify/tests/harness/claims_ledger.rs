//! The paper-claims ledger at the scene's values (Table 1/2, V = 2.3 V,
//! Ψ = 1e3·x + 1 V, N = 8): every verdict and residual as pinned in
//! `verify/scenes/paper-claims.json`, the judgement rules, the generated
//! files (pins, `docs/ledger.md`) current with the declarations, and the
//! `verify` run failing when a pin changes. Numbers seen: eq10 term ratio 1.10e-2
//! (= RT/FV); Eq 16 with λ = 1/s 1.4e-5 (= λ/(λ + 2K)); sine input 3.9e-6;
//! with U2 (N = 8) 1.0, N → 2N factor 1.32; printed Eq 19 corners 18.2;
//! Gram off-diagonal 0.85; Eq 27 factors 1.03 (printed), 0.71 (projection);
//! Eq 53 printed vs Eq 51 1.1e4, with h 2.6e-16; Eq 55/52 = t; Eq 60
//! 9.9e4; M_zx/M_zy 3.4e7.

use std::collections::BTreeSet;

use approx::assert_relative_eq;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::reliability_common::check;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;
use ipmc3d_verify::ledger::generate::generated;
use ipmc3d_verify::ledger::pin::compare;
use ipmc3d_verify::ledger::{
    declarations, ledger, Claim, Declared, Judgement, LedgerInputs, Outcome, Verdict, VerdictCounts,
};
use ipmc3d_verify::scene::load_scene;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scene_file() -> PathBuf {
    root().join("verify/scenes/paper-claims.json")
}

/// The ledger with exactly the scene's inputs.
fn scene_ledger() -> Vec<Claim> {
    let s = load_scene(&scene_file(), false).unwrap();
    ledger(&LedgerInputs {
        params: s.params.clone(),
        input: s.input,
        options: s.model,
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

fn within(x: f64, want: f64, rel: f64) -> bool {
    (x - want).abs() <= rel * want.abs()
}

#[test]
fn ledger_every_claim_matches_its_pin() {
    let s = load_scene(&scene_file(), false).unwrap();
    let l = scene_ledger();
    assert!(l.len() >= 55, "{} claims", l.len());
    let ids: BTreeSet<&str> = l.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids.len(), l.len(), "duplicate claim ids");
    let pinned: BTreeSet<&str> = s.claims_expected.keys().map(String::as_str).collect();
    assert_eq!(ids, pinned, "claims and pins differ");
    for c in &l {
        let pin = &s.claims_expected[&c.id];
        // Every pin with a residual: two-sided, 1 % or the floor.
        assert!(
            pin.residual.is_some() == c.residual.is_some(),
            "{}: residual pinned {:?}, measured {:?}",
            c.id,
            pin.residual,
            c.residual
        );
        if let Err(e) = compare(c, Some(pin)) {
            panic!("{}: {e}", c.id);
        }
    }
}

#[test]
fn ledger_verdicts_follow_threshold_and_scope() {
    for c in scene_ledger() {
        assert!(!c.paper.is_empty() && !c.regime.is_empty(), "{}", c.id);
        match c.verdict {
            Verdict::Undefined => assert!(c.residual.is_none(), "{}", c.id),
            Verdict::OutOfScope | Verdict::HoldsIf => {
                assert!(c.condition.is_some(), "{}", c.id)
            }
            v => {
                let r = c.residual.unwrap();
                assert!(r.is_finite(), "{}", c.id);
                assert_eq!(v == Verdict::Holds, r <= c.threshold, "{}", c.id);
            }
        }
        if c.verdict == Verdict::HoldsIf {
            assert!(c.residual.unwrap() <= c.threshold, "{}", c.id);
        }
    }
}

fn declared(id: &str) -> Declared {
    declarations()
        .into_iter()
        .find(|d| d.id == id)
        .unwrap_or_else(|| panic!("no declaration {id}"))
}

/// Every claim the ledger produces at the scene's inputs is declared once,
/// and the scene's pins are the declared ones.
#[test]
fn ledger_every_claim_is_declared_once_and_pinned() {
    let all = declarations();
    let ids: BTreeSet<&str> = all.iter().map(|d| d.id).collect();
    assert_eq!(ids.len(), all.len(), "a claim id is declared twice");
    let produced: Vec<String> = scene_ledger().into_iter().map(|c| c.id).collect();
    let declared: Vec<String> = all.iter().map(|d| d.id.to_string()).collect();
    assert_eq!(produced, declared, "the ledger's claims, in order");
    let s = load_scene(&scene_file(), false).unwrap();
    for d in &all {
        assert_eq!(s.claims_expected.get(d.id), Some(&d.pin), "{}", d.id);
    }
    assert_eq!(s.claims_expected.len(), all.len());
}

/// Pure data: each declared pin agrees with its judgement and threshold.
#[test]
fn ledger_declared_pins_agree_with_judgement_and_threshold() {
    for d in declarations() {
        let v = d.pin.verdict;
        let allowed: &[Verdict] = match d.judgement {
            Judgement::InScope => &[Verdict::Holds, Verdict::Fails, Verdict::Undefined],
            Judgement::HoldsIf(_) => &[Verdict::HoldsIf, Verdict::Fails, Verdict::Undefined],
            Judgement::OutOfScope(_) => &[Verdict::OutOfScope],
        };
        assert!(allowed.contains(&v), "{}: pinned {}", d.id, v.name());
        assert!(!d.paper.is_empty() && !d.regime.is_empty(), "{}", d.id);
        assert_eq!(
            d.pin.residual.is_none(),
            v == Verdict::Undefined,
            "{}",
            d.id
        );
        if let Some(r) = d.pin.residual {
            match v {
                Verdict::Holds | Verdict::HoldsIf => assert!(r <= d.threshold, "{}", d.id),
                Verdict::Fails => assert!(r > d.threshold, "{}", d.id),
                _ => {}
            }
        }
    }
}

/// The pins of paper-claims.json and the tables of docs/ledger.md are what
/// the declarations generate.
#[test]
fn ledger_generated_files_are_current() {
    for (path, want) in generated(&root()).unwrap() {
        let have = std::fs::read_to_string(&path).unwrap();
        if have == want {
            continue;
        }
        let (n, (h, w)) = have
            .lines()
            .chain(std::iter::repeat(""))
            .zip(want.lines().chain(std::iter::repeat("")))
            .enumerate()
            .find(|(_, (h, w))| h != w)
            .unwrap_or((0, ("", "")));
        panic!(
            "{} differs from what the ledger's declarations generate, first at line {}:\n  committed: {h}\n  generated: {w}\nregenerate with `cargo run --release -p ipmc3d-verify --example write_ledger`",
            path.display(),
            n + 1
        );
    }
}

#[test]
fn ledger_out_of_scope_never_counts_as_a_fail() {
    // A measurement far over its threshold, judged beyond the claim.
    let c = declared("evidence3_linear_limit_kl_1")
        .claim(Outcome::measured(0.5, "d"))
        .unwrap();
    assert_eq!(c.verdict, Verdict::OutOfScope);
    assert!(c.detail.contains("would be `fails`"), "{}", c.detail);
    let n = VerdictCounts::of(std::slice::from_ref(&c));
    assert_eq!((n.fails, n.out_of_scope, n.total()), (0, 1, 1));
    // In the ledger: fails counts only in-scope fails; each out-of-scope
    // claim would have failed its threshold or is a control.
    let l = scene_ledger();
    let n = VerdictCounts::of(&l);
    let fails = l.iter().filter(|c| c.verdict == Verdict::Fails).count();
    assert_eq!(n.fails, fails);
    assert_eq!(n.total(), l.len());
    assert_eq!(
        (n.holds, n.holds_if, n.fails, n.undefined, n.out_of_scope),
        (20, 16, 30, 4, 10) // 6 of the holds_if are the corrected formulas
    );
    // The residuals docs/ledger.md quotes for them, to 1 % (each would fail
    // its threshold if it were in scope).
    for (id, quoted) in [
        ("evidence3_linear_limit_kl_1", 0.0877),
        ("eq16_by_eq20_with_u2", 1.0),
        ("evidence4_eq70_error_kl_0_5", 0.0944),
        ("eq41_vs_eq39", 0.176),
        ("eq16_by_eq20_with_u2_termwise_trend", 1.32),
    ] {
        assert_eq!(find(&l, id).verdict, Verdict::OutOfScope, "{id}");
        let r = residual(&l, id);
        assert_relative_eq!(r, quoted, max_relative = 0.01);
        assert!(r > find(&l, id).threshold, "{id}");
    }
}

/// The N → ∞ claim is tested as the limit: Eq (16) leaves d·K̂·∇²R with R
/// the represented function; the scene's Ψ = 1000x + 1 has a harmonic odd
/// part, so the residual is exactly 0 (no rounding: ∇² of a linear
/// polynomial is evaluated in closed form) and the claim holds under its
/// stated condition.
#[test]
fn ledger_series_limit_claim_holds_if_odd_part_harmonic() {
    let l = scene_ledger();
    let c = find(&l, "eq16_by_eq20_with_u2_n_to_inf");
    assert_eq!(c.verdict, Verdict::HoldsIf);
    assert_eq!(residual(&l, "eq16_by_eq20_with_u2_n_to_inf"), 0.0);
}

#[test]
fn ledger_measures_the_papers_inconsistencies() {
    let l = scene_ledger();
    let rt_over_fv = 8.3143 * 293.0 / (96458.0 * 2.3);
    assert!(within(
        residual(&l, "eq10_term2_over_term1"),
        rt_over_fv,
        1e-3
    ));
    // λ ≠ K − dK̂ leaves a residual λ/(λ + 2K) (ψ_t = −λψ, d∇²ψ = Kψ).
    let k = Params::default().derived().unwrap().k;
    let r = residual(&l, "eq16_by_eq20_u1_lambda_one_per_s");
    assert!(within(r, 1.0 / (1.0 + 2.0 * k), 1e-6), "{r}");
    assert!(within(
        residual(&l, "eq16_by_eq20_u1_lambda_k"),
        1.0 / 3.0,
        1e-9
    ));
    assert!(within(residual(&l, "eq22_even_part_of_psi"), 1.0, 1e-12));
    let h = Params::default().h;
    let r = residual(&l, "eq53_vs_eq51_printed_zfactor_eq53_consistent");
    assert!(within(r * h, 1.0, 1e-2), "{r}");
    assert!(within(residual(&l, "eq55_vs_eq52"), 1.0, 1e-12)); // t − 1 at t = 2 s
    assert!(within(residual(&l, "units_i_eq60_printed"), 999.0, 1e-12)); // m⁵ vs m⁴
    let lh = (Params::default().l / h).powi(2);
    assert!(within(residual(&l, "eq60_integral_vs_result"), lh, 1e-9));
    // Evidence 3 at κL = 1e-3: the gap is (κL)²/12 to leading order.
    assert!(within(
        residual(&l, "evidence3_linear_limit_kl_0.001"),
        1e-6 / 12.0,
        1e-3
    ));
}

/// Evidence 2: under the printed Eq (27) the 1D limit of Eq (20) has Eq
/// (30)'s form exactly at Υ1* = −V/(2(h − tanh(αh)/α)), α = √K̂, at any V
/// (Eq 20 is linear in V and Υ1): `holds_if` that Υ1, named in the detail.
/// Eq (30) then meets no electrode value of Eq (19) (φ(±h) = 0), and its own
/// ρ(h) is −ρ0.
#[test]
fn ledger_evidence2_holds_if_upsilon_star() {
    let mut params = Params::default();
    params.upsilon[0] = 1e3;
    let alpha = params.derived().unwrap().k_hat.sqrt();
    for v in [1e-3, 2.3] {
        let l = ledger(&LedgerInputs {
            params: params.clone(),
            input: VoltageInput::Constant { value: v },
            options: ModelOptions::default(),
        })
        .unwrap();
        let c = find(&l, "evidence2_eq30_form");
        assert_eq!(c.verdict, Verdict::HoldsIf, "{}", c.detail);
        assert!(residual(&l, "evidence2_eq30_form") < 1e-12);
        let star = -v / (2.0 * (params.h - (alpha * params.h).tanh() / alpha));
        assert!(
            c.detail.contains(&format!("Υ1* = {star:.6e} V/m")),
            "{}",
            c.detail
        );
        // The scene's Υ1 = 1000 V/m is not Υ1*: the form fails there
        // (|P + Qh|/(|P| + |Q|h) = 0.336 at 1 mV, 1.000 at 2.3 V).
        let want = if v < 0.01 {
            "gives 0.3358 (fails)"
        } else {
            "gives 1.0000 (fails)"
        };
        assert!(c.detail.contains(want), "{}", c.detail);
        assert_eq!(find(&l, "eq30_meets_eq19").verdict, Verdict::Fails);
        assert!(within(residual(&l, "eq30_meets_eq19"), 1.0, 1e-12));
        assert!(within(
            residual(&l, "eq30_rho0_is_boundary_value"),
            2.0,
            1e-12
        ));
    }
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ipmc3d-pins-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `verify` on a copy of paper-claims.json edited by `edit`; returns the
/// exit code and the report.
fn run_edited(tag: &str, edit: impl Fn(&mut serde_json::Value)) -> (i32, serde_json::Value) {
    let dir = temp_dir(tag);
    let mut scene: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(scene_file()).unwrap()).unwrap();
    edit(&mut scene);
    let file = dir.join("paper-claims.json");
    std::fs::write(&file, serde_json::to_string_pretty(&scene).unwrap()).unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_verify"))
        .current_dir(root())
        .arg("--scene")
        .arg(&file)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    let text = std::fs::read_to_string(dir.join("paper-claims/report.json")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (
        st.status.code().unwrap(),
        serde_json::from_str(&text).unwrap(),
    )
}

#[test]
fn verify_paper_claims_passes_as_pinned_and_counts_by_verdict() {
    let (code, r) = run_edited("asis", |_| {});
    assert_eq!(code, 0);
    let n = &r["series"]["claims_by_verdict"];
    assert_eq!(n["fails"], 30);
    assert_eq!(n["out_of_scope"], 10);
    let c = check(&r, "claim_evidence3_linear_limit_kl_1");
    assert_eq!(c["pass"], true);
    assert!(c["note"].as_str().unwrap().contains("OUT_OF_SCOPE"));
    let note = check(&r, "claims_counted")["note"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        note.contains("30 fails") && note.contains("10 out_of_scope"),
        "{note}"
    );
}

#[test]
fn verify_paper_claims_fails_on_a_flipped_pin() {
    let (code, r) = run_edited("flip", |s| {
        s["claims_expected"]["evidence3_linear_limit_kl_1"]["verdict"] = "fails".into();
        s["claims_expected"]["eq19_corners_printed"]["residual"] = 18.7.into();
    });
    assert_eq!(code, 1);
    let c = check(&r, "claim_evidence3_linear_limit_kl_1");
    assert_eq!(c["pass"], false);
    let note = c["note"].as_str().unwrap();
    assert!(
        note.starts_with("verdict changed: expected fails, got out_of_scope"),
        "{note}"
    );
    let c = check(&r, "claim_eq19_corners_printed");
    assert_eq!(c["pass"], false);
    assert!(c["note"].as_str().unwrap().starts_with("residual changed"));
    // Only the two edited pins fail.
    let failed = r["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["pass"] == false)
        .count();
    assert_eq!(failed, 2);
}

#[test]
fn verify_paper_claims_fails_on_a_missing_or_stale_pin() {
    let (code, r) = run_edited("missing", |s| {
        let pins = s["claims_expected"].as_object_mut().unwrap();
        pins.remove("eq26_identity");
        pins.insert(
            "no_such_claim".into(),
            serde_json::json!({"verdict": "holds", "residual": 0.0}),
        );
    });
    assert_eq!(code, 1);
    let c = check(&r, "claim_eq26_identity");
    assert_eq!(c["pass"], false);
    assert!(c["note"].as_str().unwrap().starts_with("no pin"));
    assert_eq!(check(&r, "claim_no_such_claim")["pass"], false);
}

#[test]
fn ledger_doc_lists_every_claim_and_equation() {
    let doc = std::fs::read_to_string(root().join("docs/ledger.md")).unwrap();
    for c in scene_ledger() {
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", c.id)))
            .unwrap_or_else(|| panic!("docs/ledger.md has no row for {}", c.id));
        assert!(row.contains(c.verdict.name()), "{row}");
    }
    // The equation map: one row per equation 1–72.
    for eq in 1..=72 {
        assert!(
            doc.lines().any(|l| l.starts_with(&format!("| {eq} |"))),
            "docs/ledger.md has no equation-map row for Eq {eq}"
        );
    }
    // And it agrees with the run's report, if one is there.
    let report = root().join("results/paper-claims/report.json");
    if let Ok(text) = std::fs::read_to_string(report) {
        let r: serde_json::Value = serde_json::from_str(&text).unwrap();
        for c in r["series"]["claims"].as_array().unwrap() {
            let id = c["id"].as_str().unwrap();
            assert!(doc.contains(&format!("| `{id}` |")), "{id}");
        }
    }
}
