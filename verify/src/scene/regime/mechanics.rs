//! The check `mechanical_validity`: every tip the stages computed against
//! the small-strain elastica (surface strain h·κ ≤ 2 %, see
//! [`crate::report::regime::mechanics`]).
//!
//! # What is recorded
//!
//! Every room that computes a tip calls `Ctx::record_tip` (or
//! `record_tip_table` with the moment table M(z_k) it hands the elastica):
//! the beam references and trajectories, the physical FD tips (and so the
//! gap decomposition's rows), the `coupling_tips` engines, the `extremes`
//! beam cases, the `linearisation` PNP moments (Eq (39); with `alpha0` also
//! the charge eigenstress of PNP and linear counterpart), the `frequency`
//! tips (the transfer function per volt times the scene's peak |V_I|), the
//! `pareto` elastica. Per stage and source the largest |M|, κL = |M|L/(YI)
//! and h·κ = h|M|/(YI) are kept. Dimensionless reference beams (YI = L = 1:
//! the tip-load elastica, the tolerance sweeps) have no thickness and
//! record κL only.
//!
//! # The check
//!
//! The same rules as `linear_validity`: `mechanical_validity` passes when
//! every strain is within the limit — or, for a scene that declares
//! `"validity": {"expect_mechanically_invalid": true, "mechanical_reason":
//! …}`, when one is beyond it (and a declaration that does not come true
//! fails: stale). A scene that computed no tip with a thickness
//! (`mechanically_valid: null`) emits the check only if it declares an
//! expectation, which then fails.

use crate::report::regime::mechanics::{describe, Mechanics, TipAt, STRAIN_LIMIT};
use crate::stages::Ctx;

/// The check name.
pub const CHECK: &str = "mechanical_validity";

/// The `mechanics` block of what the stages recorded, and the check.
pub fn assess(ctx: &mut Ctx) -> Mechanics {
    let tips = std::mem::take(ctx.tips.get_mut().unwrap_or_else(|e| e.into_inner()));
    let exp = &ctx.scene.validity;
    let m = summarise(tips, exp.expect_mechanically_invalid);
    if let Some((pass, note)) = verdict(&m, &exp.mechanical_reason) {
        ctx.check_holds(CHECK, pass, note);
        // The number behind the verdict: the largest surface strain h·κ.
        if let Some(c) = ctx.report.checks.last_mut() {
            c.value = m.max_surface_strain;
        }
    }
    m
}

/// The block of `tips` (the per-source maxima), with its reasons.
fn summarise(tips: Vec<crate::report::regime::mechanics::TipStrain>, declared: bool) -> Mechanics {
    let strained = tips
        .iter()
        .filter_map(|t| t.surface_strain_max.map(|e| (e, t)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, t)| t);
    let worst = strained.or_else(|| {
        tips.iter()
            .max_by(|a, b| a.kappa_l_max.total_cmp(&b.kappa_l_max))
    });
    let reasons = tips
        .iter()
        .filter(|t| t.surface_strain_max.is_some_and(|e| e > STRAIN_LIMIT))
        .map(|t| {
            format!(
                "{}/{}: {} tips, largest |M| = {:.4e} N·m, κL = {:.4e} rad, surface strain h·κ = {:.4e} > {STRAIN_LIMIT} (h = {:.4e} m, L = {:.4e} m, YI = {:.4e} N·m²): beyond the small-strain elastica of Eq (63), the tip is a number, not the bend of an elastic strip",
                t.stage,
                t.source,
                t.tips,
                t.moment_max,
                t.kappa_l_max,
                t.surface_strain_max.unwrap_or(0.0),
                t.h.unwrap_or(0.0),
                t.length,
                t.yi
            )
        })
        .collect::<Vec<_>>();
    Mechanics {
        max_surface_strain: strained.and_then(|t| t.surface_strain_max),
        max_kappa_l: tips.iter().map(|t| t.kappa_l_max).reduce(f64::max),
        moment_at_max: worst.map(|t| t.moment_max),
        at: worst.map(|t| TipAt {
            scene: t.scene.clone(),
            stage: t.stage.clone(),
            source: t.source.clone(),
        }),
        strain_limit: STRAIN_LIMIT,
        mechanically_valid: strained.map(|_| reasons.is_empty()),
        expect_mechanically_invalid: declared,
        reasons,
        tips,
    }
}

/// The outcome of `mechanical_validity` (pass, note), or `None` where there
/// is nothing to judge (no tip with a thickness, no declaration).
fn verdict(m: &Mechanics, reason: &str) -> Option<(bool, String)> {
    Some(match (m.mechanically_valid, m.expect_mechanically_invalid) {
        (None, false) => return None,
        (Some(true), false) => (
            true,
            format!("every tip within the small-strain elastica: {}", describe(m)),
        ),
        (Some(false), true) => (
            true,
            format!(
                "tips beyond the small-strain elastica, as the scene declares ({reason}): {}",
                describe(m)
            ),
        ),
        (Some(false), false) => (
            false,
            format!(
                "tips beyond the small-strain elastica: {}; {}; declare `\"validity\": {{\"expect_mechanically_invalid\": true, \"mechanical_reason\": …}}` if this scene documents that on purpose",
                describe(m),
                m.reasons.join("; ")
            ),
        ),
        (None, true) => (
            false,
            "the scene declares expect_mechanically_invalid, but no stage computed a tip of a strip with a thickness (mechanically_valid: null)".into(),
        ),
        (Some(true), true) => (
            false,
            format!(
                "the scene declares expect_mechanically_invalid, but every tip is within the small-strain elastica (stale declaration): {}",
                describe(m)
            ),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::regime::mechanics::TipStrain;

    /// A 28 mm strip, h = 88.9 µm, YI = 1e-5 N·m², bent by `moment`.
    fn tip(source: &str, moment: f64, h: Option<f64>) -> TipStrain {
        let (yi, l) = (1e-5, 0.028);
        TipStrain {
            scene: "t".into(),
            stage: "s".into(),
            source: source.into(),
            tips: 1,
            moment_max: moment,
            kappa_l_max: moment * l / yi,
            surface_strain_max: h.map(|h| h * moment / yi),
            h,
            length: l,
            yi,
        }
    }

    #[test]
    fn mechanics_strain_beyond_limit_invalid_and_named() {
        // h·κ = 88.9e-6 · 2e-3/1e-5 = 1.778e-2 (valid) and 88.9e-6 · 3e-3/1e-5 = 2.667e-2.
        let m = summarise(
            vec![
                tip("small", 2e-3, Some(88.9e-6)),
                tip("big", 3e-3, Some(88.9e-6)),
            ],
            false,
        );
        assert_eq!(m.mechanically_valid, Some(false));
        approx::assert_relative_eq!(
            m.max_surface_strain.unwrap(),
            2.667e-2,
            max_relative = 1e-12
        );
        approx::assert_relative_eq!(m.max_kappa_l.unwrap(), 8.4, max_relative = 1e-12);
        assert_eq!(m.at.as_ref().unwrap().source, "big");
        assert_eq!(m.reasons.len(), 1);
        assert!(m.reasons[0].starts_with("s/big:"), "{}", m.reasons[0]);
        let (pass, note) = verdict(&m, "").unwrap();
        assert!(
            !pass && note.contains("expect_mechanically_invalid"),
            "{note}"
        );
    }

    #[test]
    fn mechanics_declared_passes_and_stale_fails() {
        let bad = summarise(vec![tip("big", 3e-3, Some(88.9e-6))], true);
        let (pass, note) = verdict(&bad, "why").unwrap();
        assert!(
            pass && note.contains("as the scene declares (why)"),
            "{note}"
        );
        let good = summarise(vec![tip("small", 2e-3, Some(88.9e-6))], true);
        assert_eq!(good.mechanically_valid, Some(true));
        let (pass, note) = verdict(&good, "why").unwrap();
        assert!(!pass && note.contains("stale"), "{note}");
    }

    #[test]
    fn mechanics_dimensionless_only_is_null() {
        // κL = 10 rad of a reference beam with no thickness: no strain, no verdict.
        let m = summarise(vec![tip("tip_load", 10.0 * 1e-5 / 0.028, None)], false);
        assert_eq!(m.mechanically_valid, None);
        assert_eq!(m.max_surface_strain, None);
        approx::assert_relative_eq!(m.max_kappa_l.unwrap(), 10.0, max_relative = 1e-12);
        assert!(verdict(&m, "").is_none());
        let none = summarise(Vec::new(), false);
        assert_eq!((none.mechanically_valid, none.max_kappa_l), (None, None));
        assert!(!verdict(&summarise(Vec::new(), true), "").unwrap().0);
    }
}
