//! The `claims` stage: the paper-claims ledger ([`crate::claims`]).
//!
//! Each claim becomes a check `claim_<id>` whose value is the residual; it
//! passes when the residual was computed (finite, or a typed refusal where the
//! formula has no real value) — the verdict is in the note and in the
//! `claims` series, not in the pass/fail.

use super::ctx::Ctx;
use crate::claims::{ledger, LedgerInputs, Verdict};
use crate::error::Result;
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
    let (mut holds, mut fails, mut undefined) = (0, 0, 0);
    for c in &claims {
        let verdict = match c.verdict {
            Verdict::Holds => {
                holds += 1;
                "HOLDS"
            }
            Verdict::Fails => {
                fails += 1;
                "FAILS"
            }
            Verdict::Undefined => {
                undefined += 1;
                "UNDEFINED"
            }
        };
        let note = format!(
            "{verdict} [Eq {}] {} — {}",
            c.equation, c.statement, c.detail
        );
        match c.residual {
            Some(r) => ctx.check(&format!("claim_{}", c.id), r, note),
            None => ctx.check_holds(&format!("claim_{}", c.id), true, note),
        }
    }
    ctx.check_holds(
        "claims_counted",
        true,
        format!(
            "{} claims: {holds} hold, {fails} fail, {undefined} undefined",
            claims.len()
        ),
    );
    let model = Model::new(&s.params, s.input, s.model)?;
    super::probes::model_probes(ctx, &model)?;
    ctx.series("claims", "claims", &claims)
}
