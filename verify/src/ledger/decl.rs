//! One declaration per claim: what the paper says and where, the regime,
//! the equations, the judgement, the pin and the evaluation, side by side in
//! the claim's topic file.
//!
//! A topic (`transport.rs`, `series.rs`, …) is a [`Topic`]: a context
//! computed once from the ledger's inputs (the models, solves and sums its
//! claims share) and its list of [`ClaimDecl`]s, in report order. Everything
//! of a declaration but its evaluation is pure data ([`Declared`]): the pins
//! of `verify/scenes/paper-claims.json` and the table of `docs/ledger.md` are
//! generated from it ([`super::generate`]).

use rayon::prelude::*;

use super::pin::ClaimPin;
use super::{Claim, LedgerInputs, Verdict};
use crate::error::Result;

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

/// What one evaluation found.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A residual, and how it was measured.
    Measured {
        /// The residual (relative unless the detail says otherwise).
        residual: f64,
        /// How it was measured, and what the number means.
        detail: String,
    },
    /// The formula has no real value at these inputs.
    Undefined {
        /// Why.
        why: String,
        /// The equations and statement of the formula that has no value,
        /// when it is not the claim's own (e.g. "Eq (70) is defined").
        reads: Option<(&'static str, &'static str)>,
    },
    /// Nothing to measure at these inputs (e.g. a series claim at Ψ = 0):
    /// the claim is left out of the ledger.
    Absent,
}

impl Outcome {
    /// A measured residual.
    pub fn measured(residual: f64, detail: impl Into<String>) -> Outcome {
        Outcome::Measured {
            residual,
            detail: detail.into(),
        }
    }

    /// The claim's formula has no value here.
    pub fn undefined(why: impl Into<String>) -> Outcome {
        Outcome::Undefined {
            why: why.into(),
            reads: None,
        }
    }

    /// A formula the claim rests on (`equations`, `statement`) has no value here.
    pub fn undefined_in(
        equations: &'static str,
        statement: &'static str,
        why: impl Into<String>,
    ) -> Outcome {
        Outcome::Undefined {
            why: why.into(),
            reads: Some((equations, statement)),
        }
    }
}

/// One claim of the ledger, with its evaluation against the topic context `C`.
pub struct ClaimDecl<C: 'static> {
    /// Stable identifier, e.g. `eq19_corners_printed`.
    pub id: &'static str,
    /// The paper's equation(s), e.g. "19, 20, 21".
    pub equations: &'static str,
    /// What is tested, in one sentence.
    pub statement: &'static str,
    /// The paper's words (quoted or closely paraphrased) and where they are.
    pub paper: &'static str,
    /// The regime the paper claims.
    pub regime: &'static str,
    /// How the measurement is judged.
    pub judgement: Judgement,
    /// The residual below which the claim holds.
    pub threshold: f64,
    /// The verdict and residual expected at the paper-claims scene's inputs.
    pub pin: ClaimPin,
    /// The measurement.
    pub eval: fn(&C) -> Result<Outcome>,
}

/// A declaration without its evaluation: pure data.
#[derive(Debug, Clone, PartialEq)]
pub struct Declared {
    /// See [`ClaimDecl::id`].
    pub id: &'static str,
    /// See [`ClaimDecl::equations`].
    pub equations: &'static str,
    /// See [`ClaimDecl::statement`].
    pub statement: &'static str,
    /// See [`ClaimDecl::paper`].
    pub paper: &'static str,
    /// See [`ClaimDecl::regime`].
    pub regime: &'static str,
    /// See [`ClaimDecl::judgement`].
    pub judgement: Judgement,
    /// See [`ClaimDecl::threshold`].
    pub threshold: f64,
    /// See [`ClaimDecl::pin`].
    pub pin: ClaimPin,
}

impl<C> ClaimDecl<C> {
    /// The declaration's data.
    pub fn declared(&self) -> Declared {
        Declared {
            id: self.id,
            equations: self.equations,
            statement: self.statement,
            paper: self.paper,
            regime: self.regime,
            judgement: self.judgement,
            threshold: self.threshold,
            pin: self.pin.clone(),
        }
    }
}

impl Declared {
    /// The ledger line for `outcome`, judged in the paper's regime: a
    /// measurement keeps its threshold verdict in scope, becomes `holds_if`
    /// when it holds only under a condition, and `out_of_scope` (never a
    /// fail) beyond the claim. `None` for [`Outcome::Absent`].
    pub fn claim(&self, outcome: Outcome) -> Option<Claim> {
        let mut c = Claim {
            id: self.id.to_string(),
            equation: self.equations.to_string(),
            statement: self.statement.to_string(),
            paper: self.paper.to_string(),
            regime: self.regime.to_string(),
            condition: None,
            residual: None,
            threshold: 0.0,
            verdict: Verdict::Undefined,
            detail: String::new(),
        };
        match outcome {
            Outcome::Absent => return None,
            Outcome::Measured { residual, detail } => {
                c.residual = Some(residual);
                c.threshold = self.threshold;
                c.verdict = if residual <= self.threshold {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                };
                c.detail = detail;
            }
            Outcome::Undefined { why, reads } => {
                if let Some((equations, statement)) = reads {
                    c.equation = equations.to_string();
                    c.statement = statement.to_string();
                }
                c.detail = why;
            }
        }
        match self.judgement {
            Judgement::InScope => {}
            Judgement::HoldsIf(cond) => {
                if c.verdict == Verdict::Holds {
                    c.verdict = Verdict::HoldsIf;
                }
                c.condition = Some(cond.to_string());
            }
            Judgement::OutOfScope(why) => {
                c.detail = format!(
                    "{}; against its threshold alone it would be `{}`",
                    c.detail,
                    c.verdict.name()
                );
                c.verdict = Verdict::OutOfScope;
                c.condition = Some(why.to_string());
            }
        }
        Some(c)
    }
}

/// A topic: the context its claims share, computed once, and its claims in
/// report order.
pub struct Topic<C: 'static> {
    /// The topic's name (its file), for the interrupt note.
    pub name: &'static str,
    /// Computes the shared context from the ledger's inputs.
    pub context: fn(&LedgerInputs) -> Result<C>,
    /// The claims, in report order.
    pub claims: &'static [ClaimDecl<C>],
}

/// A [`Topic`] with its context type erased, so the ledger can list them.
pub trait AnyTopic: Sync {
    /// The topic's name.
    fn name(&self) -> &'static str;
    /// Its declarations, without their evaluations.
    fn declared(&self) -> Vec<Declared>;
    /// Computes the context once and evaluates every claim against it, in
    /// parallel (rayon) when `parallel`; the lines in report order either way.
    fn evaluate(&self, inputs: &LedgerInputs, parallel: bool) -> Result<Vec<Claim>>;
}

impl<C: Sync> AnyTopic for Topic<C> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn declared(&self) -> Vec<Declared> {
        self.claims.iter().map(ClaimDecl::declared).collect()
    }

    fn evaluate(&self, inputs: &LedgerInputs, parallel: bool) -> Result<Vec<Claim>> {
        let ctx = (self.context)(inputs)?;
        // The claims against the shared context, collected in report order:
        // each evaluation is a pure function of the context, so the ledger
        // is the same for any thread count (the first error in report order
        // is the one returned).
        let line = |c: &ClaimDecl<C>| Ok(c.declared().claim((c.eval)(&ctx)?));
        let lines: Vec<Result<Option<Claim>>> = if parallel {
            self.claims.par_iter().map(line).collect()
        } else {
            self.claims.iter().map(line).collect()
        };
        let mut out = Vec::new();
        for line in lines {
            out.extend(line?);
        }
        Ok(out)
    }
}

/// A pinned verdict and residual (the 1 % band and the 1e-12 floor).
pub const fn pin(verdict: Verdict, residual: f64) -> ClaimPin {
    ClaimPin {
        verdict,
        residual: Some(residual),
        rel: None,
        abs: None,
    }
}

/// A pinned `undefined` verdict (no residual).
pub const UNDEFINED: ClaimPin = ClaimPin {
    verdict: Verdict::Undefined,
    residual: None,
    rel: None,
    abs: None,
};

impl ClaimPin {
    /// The same pin with the absolute floor `abs` (a residual set by a
    /// solver tolerance rather than by rounding).
    pub const fn with_abs(self, abs: f64) -> ClaimPin {
        ClaimPin {
            abs: Some(abs),
            ..self
        }
    }
}
