//! The `claims` stage: the paper-claims ledger ([`crate::ledger`]).
//!
//! Each claim becomes a check `claim_<id>` whose value is the residual and
//! whose limit is the pinned residual (`claims_expected` in the scene): it
//! passes when the verdict and the residual are as pinned, and fails naming
//! what changed ("verdict changed: expected fails, got holds"). A claim
//! without a pin fails ("no pin"), as does a pin naming no claim. The
//! `claims` series is the ledger table; `claims_by_verdict` counts it.

use std::path::Path;

use super::cost::{LEDGER_POINTS, SECONDS_PER_LEDGER_TERM};
use super::probes::MODEL_KEYS;
use super::{Ctx, Memory, ProbeSpec, Scene, Stage, StageId, Work};
use crate::error::{scene_error, Result};
use crate::ledger::pin::compare;
use crate::ledger::{evaluation_bytes, ledger, LedgerInputs, VerdictCounts, PARALLEL_CLAIMS_BYTES};
use crate::report::{Check, Comparison};
use ipmc3d::model::potential::Model;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["claim_*", "claims_counted"];

/// The `claims` stage.
pub struct ClaimsStage;

/// Does Ψ of these parameters have a part odd (`true`) or even (`false`) in x?
fn psi_parts(s: &Scene) -> (bool, bool) {
    let psi =
        ipmc3d::model::psi::Psi::from_constants(&s.params.upsilon, &s.params.gamma, s.model.psi);
    let nonzero = |q: &ipmc3d::model::psi::Psi| q.terms().iter().any(|t| t.coef != 0.0);
    (nonzero(&psi.odd_in_x()), nonzero(&psi.even_in_x()))
}

impl Stage for ClaimsStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// Refuses an x-odd Ψ at more than MAX_HARMONICS / 2 harmonics: the
    /// Eq (27) convergence claim evaluates the source at 2N, which the model
    /// refuses above MAX_HARMONICS.
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        let max_n = ipmc3d::params::MAX_HARMONICS / 2;
        if s.stages.contains(&StageId::Claims) && psi_parts(s).0 && s.params.harmonics > max_n {
            return Err(scene_error(
                file,
                "params.harmonics",
                format!(
                    "{} is out of range for the claims stage with an x-odd Ψ: allowed 1 ..= {max_n} (the Eq (27) convergence claim doubles N)",
                    s.params.harmonics
                ),
            ));
        }
        Ok(())
    }

    /// One claim evaluation's peak ([`crate::ledger::evaluation_bytes`]):
    /// the claims run in parallel only where that many fit in
    /// [`crate::ledger::PARALLEL_CLAIMS_BYTES`], so the estimate covers the
    /// larger of the two.
    fn memory(&self, s: &Scene) -> Memory {
        let one = evaluation_bytes(&s.params, &s.model);
        let mut m = Memory::default();
        let threads = rayon::current_num_threads() as f64;
        m.consider(
            one.max(PARALLEL_CLAIMS_BYTES.min(threads * one)),
            "params.harmonics",
        );
        m
    }

    /// N³ per point evaluation ([`SECONDS_PER_LEDGER_TERM`]) plus 0.1 s
    /// for the models the claims build whatever N (the default
    /// `paper-claims` at N = 8 takes 0.17 s at load average 10–18).
    fn work(&self, s: &Scene) -> Work {
        let units = LEDGER_POINTS * (s.params.harmonics as f64).powi(3);
        Work {
            units,
            unit: "point-harmonic terms",
            seconds: 0.1 + units * SECONDS_PER_LEDGER_TERM,
        }
    }

    fn probe_keys(&self, _s: &Scene, _probe: &ProbeSpec) -> Vec<&'static str> {
        MODEL_KEYS.to_vec()
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Runs the ledger.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let claims = ledger(&LedgerInputs {
        params: s.params.clone(),
        input: s.input,
        options: s.model,
    })?;
    for c in &claims {
        let pin = s.claims_expected.get(&c.id);
        let (pass, outcome) = match compare(c, pin) {
            Ok(n) => (true, n),
            Err(n) => (false, n),
        };
        let condition = c
            .condition
            .as_deref()
            .map(|w| format!(" ({w})"))
            .unwrap_or_default();
        let note = format!(
            "{outcome} — {}{condition} [Eq {}] {} — {}",
            c.verdict.name().to_uppercase(),
            c.equation,
            c.statement,
            c.detail
        );
        let value = c.residual.filter(|r| r.is_finite());
        ctx.report.push_check(Check {
            name: format!("claim_{}", c.id),
            value,
            limit: pin.and_then(|p| p.residual),
            comparison: Comparison::Info,
            pass: pass && (c.residual.is_none() || value.is_some()),
            note,
        });
    }
    for id in s.claims_expected.keys() {
        if !claims.iter().any(|c| &c.id == id) {
            ctx.check_holds(
                &format!("claim_{id}"),
                false,
                "pinned in claims_expected, but the ledger produced no such claim",
            );
        }
    }
    let counts = VerdictCounts::of(&claims);
    ctx.check_holds("claims_counted", true, counts.to_string());
    let model = Model::new(&s.params, s.input, s.model)?;
    super::probes::model_probes(ctx, &model)?;
    ctx.series("claims", "claims_by_verdict", &counts)?;
    ctx.series("claims", "claims", &claims)
}
