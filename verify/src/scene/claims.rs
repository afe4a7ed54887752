//! The `claims` stage: the paper-claims ledger ([`crate::ledger`]).
//!
//! Each claim becomes a check `claim_<id>` whose value is the residual and
//! whose limit is the pinned residual (`claims_expected` in the scene): it
//! passes when the verdict and the residual are as pinned, and fails naming
//! what changed ("verdict changed: expected fails, got holds"). A claim
//! without a pin fails ("no pin"), as does a pin naming no claim. The
//! `claims` series is the ledger table; `claims_by_verdict` counts it.

use super::ctx::Ctx;
use crate::error::Result;
use crate::ledger::pin::compare;
use crate::ledger::{ledger, LedgerInputs, VerdictCounts};
use crate::report::{Check, Comparison};
use ipmc3d::model::potential::Model;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["claim_*", "claims_counted"];

/// Runs the ledger.
pub fn run(ctx: &mut Ctx) -> Result<()> {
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
