//! The paper-claims ledger: every checkable statement of the paper,
//! recomputed independently, with its residual and a verdict.
//!
//! A claim that fails is a *result*, not a harness failure. Each claim is
//! one declaration ([`ClaimDecl`]) in its topic file: the paper's statement
//! and where it is, the regime, the equations, the judgement in that regime
//! (beyond it the result is `out_of_scope` information, never a fail), the
//! pinned verdict and residual ([`pin`]; the run fails when one changes) and
//! the evaluation. `docs/ledger.md` and the pins of
//! `verify/scenes/paper-claims.json` are generated from the declarations
//! ([`generate`]).
//!
//! To add a claim: add a [`ClaimDecl`] to its topic's `claims` list (a new
//! topic: a [`Topic`] in a new file, listed in [`TOPICS`]), then run
//! `cargo run --release -p ipmc3d-verify --example write_ledger`.

mod beam;
pub mod decl;
mod derivation;
mod evidence2;
pub mod generate;
mod linearisation;
mod mechanics;
pub mod pin;
mod potential;
mod series;
pub mod tensor;
mod transport;
mod unit_invariance;

pub use decl::{AnyTopic, ClaimDecl, Declared, Judgement, Outcome, Topic};
pub use pin::ClaimPin;

use serde::{Deserialize, Serialize};

use crate::error::Result;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// What the recomputation says about a claim.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The residual is within the threshold, as the paper states it.
    Holds,
    /// The residual is within the threshold under a condition the paper does
    /// not state (a reading of an ambiguous formula, a value of a free
    /// constant); the condition is in [`Claim::condition`].
    HoldsIf,
    /// The residual exceeds the threshold, in the regime the paper claims.
    Fails,
    /// The formula has no real value at these inputs (a typed domain error).
    Undefined,
    /// A test beyond what the paper claims (outside its regime, or of a
    /// truncation the claim is not about): information, never a fail.
    OutOfScope,
}

impl Verdict {
    /// Every verdict, in report order.
    pub const ALL: [Verdict; 5] = [
        Verdict::Holds,
        Verdict::HoldsIf,
        Verdict::Fails,
        Verdict::Undefined,
        Verdict::OutOfScope,
    ];

    /// The JSON spelling.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::HoldsIf => "holds_if",
            Verdict::Fails => "fails",
            Verdict::Undefined => "undefined",
            Verdict::OutOfScope => "out_of_scope",
        }
    }
}

/// How many claims reached each verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct VerdictCounts {
    /// `holds`.
    pub holds: usize,
    /// `holds_if`.
    pub holds_if: usize,
    /// `fails` (never an out-of-scope claim).
    pub fails: usize,
    /// `undefined`.
    pub undefined: usize,
    /// `out_of_scope`.
    pub out_of_scope: usize,
}

impl VerdictCounts {
    /// Counts `claims` by verdict.
    pub fn of(claims: &[Claim]) -> VerdictCounts {
        VerdictCounts::of_verdicts(claims.iter().map(|c| c.verdict))
    }

    /// Counts `verdicts`.
    pub fn of_verdicts(verdicts: impl IntoIterator<Item = Verdict>) -> VerdictCounts {
        let mut n = VerdictCounts::default();
        for v in verdicts {
            *match v {
                Verdict::Holds => &mut n.holds,
                Verdict::HoldsIf => &mut n.holds_if,
                Verdict::Fails => &mut n.fails,
                Verdict::Undefined => &mut n.undefined,
                Verdict::OutOfScope => &mut n.out_of_scope,
            } += 1;
        }
        n
    }

    /// All claims counted.
    pub fn total(&self) -> usize {
        self.holds + self.holds_if + self.fails + self.undefined + self.out_of_scope
    }
}

impl std::fmt::Display for VerdictCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} claims: {} holds, {} holds_if, {} fails, {} undefined, {} out_of_scope",
            self.total(),
            self.holds,
            self.holds_if,
            self.fails,
            self.undefined,
            self.out_of_scope
        )
    }
}

/// One line of the ledger.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Stable identifier, e.g. `eq19_corners_printed`.
    pub id: String,
    /// The paper's equation(s), e.g. "19, 21".
    pub equation: String,
    /// What is tested, in one sentence.
    pub statement: String,
    /// The paper's statement, quoted or closely paraphrased, with where it is
    /// in the paper.
    pub paper: String,
    /// The regime the paper claims it in (e.g. "small deflection", "N → ∞").
    pub regime: String,
    /// For `holds_if`, the condition; for `out_of_scope`, why the test is
    /// beyond the claim.
    pub condition: Option<String>,
    /// The measured residual (relative unless the detail says otherwise);
    /// `None` when the formula is undefined.
    pub residual: Option<f64>,
    /// The residual below which the claim holds.
    pub threshold: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// How it was measured, and what the number means.
    pub detail: String,
}

/// Relative threshold for identities evaluated in f64 with analytic
/// derivatives: a few hundred ulps of the largest term.
pub const IDENTITY_TOL: f64 = 1e-10;

/// The regime of the claims about the linearised transport.
const LINEAR: &str = "linearised transport (Eq 12), Table 1 values, ΔV = 0";

/// What the ledger needs: parameters, the input, readings.
#[derive(Debug, Clone)]
pub struct LedgerInputs {
    /// Parameters (Ψ non-zero to exercise the series claims).
    pub params: Params,
    /// Input voltage (its peak sets V in the static claims).
    pub input: VoltageInput,
    /// Readings for the claims that take the model as a whole.
    pub options: ModelOptions,
}

/// The topics, in report order.
pub const TOPICS: [&dyn AnyTopic; 9] = [
    &transport::TOPIC,
    &derivation::TOPIC,
    &potential::TOPIC,
    &series::TOPIC,
    &evidence2::TOPIC,
    &mechanics::TOPIC,
    &unit_invariance::TOPIC,
    &beam::TOPIC,
    &linearisation::TOPIC,
];

/// Every declaration, in report order (pure data: no evaluation runs).
pub fn declarations() -> Vec<Declared> {
    TOPICS.iter().flat_map(|t| t.declared()).collect()
}

/// Every claim of the ledger, each judged in the paper's regime: each
/// topic's context is computed once and its claims evaluated against it.
///
/// The claims of a topic run in parallel when that many evaluations fit in
/// [`PARALLEL_CLAIMS_BYTES`] at once ([`parallel_claims`]); above it they run
/// one at a time, so the peak stays that of one evaluation
/// ([`evaluation_bytes`]), and the parallelism is inside the kernels (the
/// separable contractions of the series are rayon-parallel over the grid).
/// Either way the lines are the same, in report order, for any thread count.
pub fn ledger(inputs: &LedgerInputs) -> Result<Vec<Claim>> {
    ledger_with(
        inputs,
        parallel_claims(inputs, rayon::current_num_threads()),
    )
}

/// [`ledger`] with the claims of each topic in parallel or one at a time.
fn ledger_with(inputs: &LedgerInputs, parallel: bool) -> Result<Vec<Claim>> {
    let mut out = Vec::new();
    for (i, topic) in TOPICS.iter().enumerate() {
        // A safe point between topics (the series topic is the long one).
        crate::interrupt::check(
            &format!("the claims ledger (next topic: {})", topic.name()),
            i,
        )?;
        out.extend(topic.evaluate(inputs, parallel)?);
    }
    Ok(out)
}

/// Peak bytes one claim evaluation allocates beyond the process baseline:
/// the model (a, c, −|k|²a: 3 N³ arrays, plus one from_psi temporary); the
/// Eq (27) source check at 2N when Ψ has an odd part (c, a, and two
/// contraction temporaries of (2N)³, plus one in flight), at N for the even
/// part only. Measured at N = 32 (x-odd Ψ): 17.3 MiB peak against 5 such
/// arrays' 17.0 MiB estimate, so 6 (a sixth array is in flight while the
/// contraction temporaries are alive).
pub fn evaluation_bytes(params: &Params, options: &ModelOptions) -> f64 {
    let psi = ipmc3d::model::psi::Psi::from_constants(&params.upsilon, &params.gamma, options.psi);
    let nonzero = |q: &ipmc3d::model::psi::Psi| q.terms().iter().any(|t| t.coef != 0.0);
    let model_n = params.harmonics as f64;
    let n_src = if nonzero(&psi.odd_in_x()) {
        2.0 * model_n
    } else if nonzero(&psi.even_in_x()) {
        model_n
    } else {
        0.0
    };
    8.0 * (4.0 * model_n.powi(3)).max(6.0 * n_src.powi(3))
}

/// The memory the parallel claims may hold at once: `threads` evaluations
/// of [`evaluation_bytes`] run in parallel only when they fit in this
/// (on 2 threads: N ≤ 44 with an x-odd Ψ, N ≤ 88 without), so the
/// stage's peak stays within its one-evaluation estimate above it.
pub const PARALLEL_CLAIMS_BYTES: f64 = 64.0 * 1024.0 * 1024.0;

/// Whether the claims of a topic run in parallel on `threads` threads (see
/// [`ledger`]).
pub fn parallel_claims(inputs: &LedgerInputs, threads: usize) -> bool {
    threads > 1
        && threads as f64 * evaluation_bytes(&inputs.params, &inputs.options)
            <= PARALLEL_CLAIMS_BYTES
}

/// Sample points inside the box for residual maxima: a fixed 5×3×3 set,
/// including one Debye length inside each electrode.
pub fn sample_points(p: &Params, debye: f64) -> Vec<(f64, f64, f64)> {
    let xs = [
        -p.h + debye,
        -0.5 * p.h,
        0.1 * p.h,
        0.7 * p.h,
        p.h - 3.0 * debye,
    ];
    let ys = [0.2 * p.w, 0.5 * p.w, 0.85 * p.w];
    let zs = [0.1 * p.l, 0.5 * p.l, 0.9 * p.l];
    let mut pts = Vec::new();
    for &x in &xs {
        for &y in &ys {
            for &z in &zs {
                pts.push((x, y, z));
            }
        }
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// The ledger of a full Ψ (every constant non-zero, both parities) is
    /// the same, bit for bit, on 1, 2 and 3 threads, with the claims in
    /// parallel or one at a time.
    #[test]
    fn ledger_is_the_same_for_any_thread_count() {
        let inputs = LedgerInputs {
            params: Params {
                harmonics: 6,
                upsilon: [1e3, 2e3, 3e3, 1e6, 2e6, 3e6, 4e6, 1.0],
                gamma: [1e6, 2e6, 3e6],
                ..Params::default()
            },
            input: VoltageInput::Sine {
                amplitude: 2.3,
                frequency: 0.16,
                phase: 0.0,
            },
            options: ModelOptions::default(),
        };
        let reference = ledger_with(&inputs, false).unwrap();
        assert!(reference.len() > 40, "{} claims", reference.len());
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for parallel in [false, true] {
                let got = pool.install(|| ledger_with(&inputs, parallel)).unwrap();
                assert!(got == reference, "{threads} threads, parallel {parallel}");
            }
        }
        // The rule: parallel at this size on 2 threads, never on 1, and not
        // where two evaluations would exceed the bound (N = 64, x-odd Ψ).
        assert!(parallel_claims(&inputs, 2));
        assert!(!parallel_claims(&inputs, 1));
        let big = LedgerInputs {
            params: Params {
                harmonics: 64,
                ..inputs.params.clone()
            },
            ..inputs.clone()
        };
        assert!(!parallel_claims(&big, 2));
    }

    #[test]
    fn every_claim_is_declared_once() {
        let all = declarations();
        let ids: BTreeSet<&str> = all.iter().map(|d| d.id).collect();
        assert_eq!(ids.len(), all.len(), "a claim id is declared twice");
    }
}
