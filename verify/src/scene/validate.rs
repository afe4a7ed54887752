//! Range checks of a parsed scene, beyond what the types enforce: the keys
//! every scene has here, each stage's section in its room
//! ([`crate::stages::Stage::validate`]). Every error names the file, the
//! JSON path and the allowed range.

use std::collections::BTreeSet;
use std::path::Path;

use super::probe_keys;
use super::resources::check_memory;
use crate::error::{scene_error, Result};
use crate::stages::ranges::under;
use crate::stages::{Scene, StageId};
use ipmc3d::exact::Coupling;

/// Longest scene name (it names a directory; file systems allow 255 bytes).
pub const MAX_NAME_LEN: usize = 100;

/// Largest |α0| accepted \[Pa·m³/C\] (as `linearisation.alpha0`).
pub const MAX_ALPHA0: f64 = 1e12;

/// Checks every range; each stage's validation may store in `s` what its
/// run needs (the `fd` plan). `check_names` are the names the scene's
/// stages can produce.
pub fn validate(file: &Path, s: &mut Scene, check_names: &dyn Fn(&str) -> bool) -> Result<()> {
    common_keys(file, s)?;
    check_memory(file, s)?;
    for id in StageId::ALL {
        id.stage().validate(file, s)?;
    }
    probes(file, s)?;
    probe_keys::validate(file, s)?;
    checks(file, s, check_names)
}

/// The name, the stage list, the parameters, the input, the coupling and
/// the declared regime.
fn common_keys(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    if s.name.is_empty()
        || s.name.len() > MAX_NAME_LEN
        || !s
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(err("name", format!("{:?}: must be 1 ..= {MAX_NAME_LEN} letters, digits, '-' or '_' (it names the results directory)", s.name)));
    }
    if s.stages.is_empty() {
        let names: Vec<&str> = StageId::ALL.iter().map(|st| st.name()).collect();
        return Err(err(
            "stages",
            format!("empty: list at least one of {names:?}"),
        ));
    }
    let mut seen = BTreeSet::new();
    for (i, st) in s.stages.iter().enumerate() {
        if !seen.insert(st) {
            return Err(err(
                &format!("stages[{i}]"),
                format!("`{}` is listed twice", st.name()),
            ));
        }
    }
    s.params.validate().map_err(|e| under(file, "params.", e))?;
    s.input.validate().map_err(|e| under(file, "", e))?;
    if let Coupling::ChargeEigenstress { alpha0 } = s.coupling {
        if !(alpha0.is_finite() && alpha0 != 0.0 && alpha0.abs() <= MAX_ALPHA0) {
            return Err(err(
                "coupling.alpha0",
                format!("{alpha0} is out of range: allowed finite, 0 < |alpha0| <= {MAX_ALPHA0:e} Pa·m³/C (required: no default is taken from the literature)"),
            ));
        }
    }
    if s.validity.expect_invalid && s.validity.reason.trim().is_empty() {
        return Err(err(
            "validity.reason",
            "empty: a scene that declares `expect_invalid` must say why (a non-empty string)"
                .into(),
        ));
    }
    if s.validity.expect_mechanically_invalid && s.validity.mechanical_reason.trim().is_empty() {
        return Err(err(
            "validity.mechanical_reason",
            "empty: a scene that declares `expect_mechanically_invalid` must say why (a non-empty string)"
                .into(),
        ));
    }
    Ok(())
}

/// Probe names once each, every probe inside the box at t ≥ 0.
fn probes(file: &Path, s: &Scene) -> Result<()> {
    let p = &s.params;
    let mut names = BTreeSet::new();
    for (i, pr) in s.probes.iter().enumerate() {
        let key = |k: &str| format!("probes[{i}].{k}");
        if !names.insert(pr.name.clone()) {
            return Err(scene_error(
                file,
                key("name"),
                format!("{:?} is used twice", pr.name),
            ));
        }
        for (k, v, lo, hi) in [
            ("x", pr.x, -p.h, p.h),
            ("y", pr.y, 0.0, p.w),
            ("z", pr.z, 0.0, p.l),
            ("t", pr.t, 0.0, f64::INFINITY),
        ] {
            if !(v.is_finite() && v >= lo && v <= hi) {
                let allowed = if k == "t" {
                    "finite and >= 0 s".to_string()
                } else {
                    format!("[{lo:e}, {hi:e}] m (inside the box)")
                };
                return Err(scene_error(
                    file,
                    key(k),
                    format!("{v} is out of range: allowed {allowed}"),
                ));
            }
        }
    }
    Ok(())
}

/// Every limit names a check a listed stage produces and gives a finite
/// bound.
fn checks(file: &Path, s: &Scene, check_names: &dyn Fn(&str) -> bool) -> Result<()> {
    for (name, lim) in &s.checks {
        if !check_names(name) {
            return Err(scene_error(
                file,
                format!("checks.{name}"),
                "no listed stage produces a check of this name (see verify/scenes/README.md)",
            ));
        }
        if lim.max.is_none() && lim.min.is_none()
            || lim.max.into_iter().chain(lim.min).any(|v| !v.is_finite())
        {
            return Err(scene_error(
                file,
                format!("checks.{name}"),
                "give a finite \"max\" or \"min\"",
            ));
        }
    }
    Ok(())
}
