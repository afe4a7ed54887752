//! The paper-claims ledger: every checkable statement of the paper,
//! recomputed independently, with its residual and a verdict.
//!
//! A claim that fails is a *result*, not a harness failure: the verify
//! scene passes when every residual was computed reliably (finite, and
//! within its own accuracy), whatever the verdicts are.

mod beam;
mod evidence2;
mod mechanics;
mod potential;
mod series;
mod transport;
mod unit_invariance;

use serde::Serialize;

use crate::error::Result;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// What the recomputation says about a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The residual is within the threshold.
    Holds,
    /// The residual exceeds the threshold.
    Fails,
    /// The formula has no real value at these inputs (a typed domain error).
    Undefined,
}

/// One line of the ledger.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Stable identifier, e.g. `eq19_corners_printed`.
    pub id: String,
    /// The paper's equation(s), e.g. "19, 21".
    pub equation: String,
    /// What the paper states, in one sentence.
    pub statement: String,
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

impl Claim {
    /// A claim measured by `residual` against `threshold`.
    pub fn measured(
        id: &str,
        equation: &str,
        statement: &str,
        residual: f64,
        threshold: f64,
        detail: impl Into<String>,
    ) -> Claim {
        Claim {
            id: id.to_string(),
            equation: equation.to_string(),
            statement: statement.to_string(),
            residual: Some(residual),
            threshold,
            verdict: if residual <= threshold {
                Verdict::Holds
            } else {
                Verdict::Fails
            },
            detail: detail.into(),
        }
    }

    /// A claim whose formula has no real value here.
    pub fn undefined(id: &str, equation: &str, statement: &str, why: impl Into<String>) -> Claim {
        Claim {
            id: id.to_string(),
            equation: equation.to_string(),
            statement: statement.to_string(),
            residual: None,
            threshold: 0.0,
            verdict: Verdict::Undefined,
            detail: why.into(),
        }
    }
}

/// Relative threshold for identities evaluated in f64 with analytic
/// derivatives: a few hundred ulps of the largest term.
pub const IDENTITY_TOL: f64 = 1e-10;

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

/// Every claim of the ledger.
pub fn ledger(inputs: &LedgerInputs) -> Result<Vec<Claim>> {
    let mut out = Vec::new();
    out.extend(transport::claims(inputs)?);
    out.extend(potential::claims(inputs)?);
    out.extend(series::claims(inputs)?);
    out.extend(evidence2::claims(inputs)?);
    out.extend(mechanics::claims(inputs)?);
    out.extend(unit_invariance::claims(inputs)?);
    out.extend(beam::claims(inputs)?);
    Ok(out)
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
