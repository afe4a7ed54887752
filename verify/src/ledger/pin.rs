//! Pinned verdicts: the scene's expectation per claim (`claims_expected` in
//! `verify/scenes/paper-claims.json`, generated from each declaration's
//! `pin`), and the comparison that turns a changed verdict or residual into a
//! failing check.
//!
//! A claim the ledger produces without a pin is reported as a failing check
//! (`claim_<id>`, note "no pin"), as is a pin naming no claim: the scene file
//! still loads (the ledger's ids are known only once it has run), but the run
//! exits 1 and says which claim to pin.

use serde::{Deserialize, Serialize};

use super::{Claim, Verdict};

/// Default relative band of a pinned residual: 1 %.
pub const PIN_REL: f64 = 1e-2;

/// Default absolute floor of the band, for residuals at round-off level.
pub const PIN_ABS: f64 = 1e-12;

/// What the scene expects of one claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ClaimPin {
    /// The expected verdict.
    pub verdict: Verdict,
    /// The expected residual (absent: the verdict alone is pinned, e.g. an
    /// undefined claim).
    #[serde(default)]
    pub residual: Option<f64>,
    /// Relative band (default [`PIN_REL`]).
    #[serde(default)]
    pub rel: Option<f64>,
    /// Absolute floor of the band (default [`PIN_ABS`]); raise it for
    /// residuals set by a solver tolerance rather than by rounding.
    #[serde(default)]
    pub abs: Option<f64>,
}

impl ClaimPin {
    /// The allowed |residual − pinned| for this pin.
    pub fn band(&self) -> f64 {
        let r = self.residual.unwrap_or(0.0).abs();
        (self.rel.unwrap_or(PIN_REL) * r).max(self.abs.unwrap_or(PIN_ABS))
    }
}

/// Compares `claim` with its pin: `Ok(note)` when verdict and residual are as
/// pinned, `Err(note)` naming what changed otherwise.
pub fn compare(claim: &Claim, pin: Option<&ClaimPin>) -> Result<String, String> {
    let Some(pin) = pin else {
        return Err(format!(
            "no pin: add \"{}\": {{\"verdict\": \"{}\", \"residual\": …}} to claims_expected",
            claim.id,
            claim.verdict.name()
        ));
    };
    let mut changed = Vec::new();
    if pin.verdict != claim.verdict {
        changed.push(format!(
            "verdict changed: expected {}, got {}",
            pin.verdict.name(),
            claim.verdict.name()
        ));
    }
    match (pin.residual, claim.residual) {
        (Some(want), Some(got)) if !got.is_finite() || (got - want).abs() > pin.band() => changed
            .push(format!(
                "residual changed: expected {want:e} ± {:e}, got {got:e}",
                pin.band()
            )),
        (Some(want), None) => changed.push(format!(
            "residual changed: expected {want:e}, got none (undefined)"
        )),
        (None, Some(got)) if pin.verdict == Verdict::Undefined => changed.push(format!(
            "residual changed: expected none (undefined), got {got:e}"
        )),
        _ => {}
    }
    if changed.is_empty() {
        Ok(format!("as pinned ({})", pin.verdict.name()))
    } else {
        Err(changed.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(residual: f64) -> Claim {
        Claim {
            id: "c".into(),
            equation: "1".into(),
            statement: "s".into(),
            paper: String::new(),
            regime: String::new(),
            condition: None,
            residual: Some(residual),
            threshold: 1.0,
            verdict: if residual <= 1.0 {
                Verdict::Holds
            } else {
                Verdict::Fails
            },
            detail: "d".into(),
        }
    }

    fn pin(verdict: Verdict, residual: f64) -> ClaimPin {
        ClaimPin {
            verdict,
            residual: Some(residual),
            rel: None,
            abs: None,
        }
    }

    #[test]
    fn compare_accepts_one_percent_and_refuses_two() {
        assert!(compare(&claim(2.0), Some(&pin(Verdict::Fails, 2.019))).is_ok());
        let e = compare(&claim(2.0), Some(&pin(Verdict::Fails, 2.05))).unwrap_err();
        assert!(e.starts_with("residual changed"), "{e}");
        // Round-off residuals: the absolute floor.
        assert!(compare(&claim(3e-16), Some(&pin(Verdict::Holds, 0.0))).is_ok());
        assert!(compare(&claim(2e-12), Some(&pin(Verdict::Holds, 0.0))).is_err());
    }

    #[test]
    fn compare_names_a_changed_verdict_and_a_missing_pin() {
        let e = compare(&claim(2.0), Some(&pin(Verdict::Holds, 2.0))).unwrap_err();
        assert_eq!(e, "verdict changed: expected holds, got fails");
        assert!(compare(&claim(2.0), None)
            .unwrap_err()
            .starts_with("no pin"));
    }
}
