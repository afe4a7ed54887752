//! The `double_layer` section: range checks (only when the stage is listed).

use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::{Scene, StageId, PAPER_VOLTS};

/// Checks `list` (key `key`): `len` entries, each in `range` (as `lo`/`hi`
/// with open or closed ends), strictly ascending if `ascending`.
struct ListRule<'a> {
    key: &'a str,
    len: std::ops::RangeInclusive<usize>,
    lo: (f64, bool),
    hi: f64,
    unit: &'a str,
    ascending: bool,
}

fn check_list(file: &Path, rule: &ListRule, list: &[f64]) -> Result<()> {
    let err = |key: String, msg: String| Err(scene_error(file, format!("double_layer.{key}"), msg));
    let (lo, closed) = rule.lo;
    let allowed = format!(
        "{}{lo}, {}] {}",
        if closed { "[" } else { "(" },
        rule.hi,
        rule.unit
    );
    if !rule.len.contains(&list.len()) {
        return err(
            rule.key.into(),
            format!(
                "{} entries: allowed {} ..= {}",
                list.len(),
                rule.len.start(),
                rule.len.end()
            ),
        );
    }
    for (i, &v) in list.iter().enumerate() {
        let above = if closed { v >= lo } else { v > lo };
        if !(v.is_finite() && above && v <= rule.hi) {
            return err(
                format!("{}[{i}]", rule.key),
                format!("{v} is out of range: allowed {allowed}"),
            );
        }
        if rule.ascending && i > 0 && v <= list[i - 1] {
            return err(
                format!("{}[{i}]", rule.key),
                format!(
                    "{v} is out of range: allowed > {}[{}] = {} (strictly ascending)",
                    rule.key,
                    i - 1,
                    list[i - 1]
                ),
            );
        }
    }
    Ok(())
}

/// Range checks of the section (only when the stage is listed).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    if !s.stages.contains(&StageId::DoubleLayer) {
        return Ok(());
    }
    let c = &s.double_layer;
    let err = |key: &str, msg: String| Err(scene_error(file, format!("double_layer.{key}"), msg));
    if !(200..=20_000).contains(&c.cells) {
        return err(
            "cells",
            format!("{} is out of range: allowed 200 ..= 20000", c.cells),
        );
    }
    let rule = |key, len, lo, hi, unit, ascending| ListRule {
        key,
        len,
        lo,
        hi,
        unit,
        ascending,
    };
    check_list(
        file,
        &rule("delta", 1..=16, (0.0, false), 1e3, "", false),
        &c.delta,
    )?;
    check_list(
        file,
        &rule("nu", 1..=16, (0.0, false), 0.9, "", false),
        &c.nu,
    )?;
    if !(1..=16).contains(&c.stern_steric.len()) {
        return err(
            "stern_steric",
            format!("{} pairs: allowed 1 ..= 16", c.stern_steric.len()),
        );
    }
    for (i, &[d, n]) in c.stern_steric.iter().enumerate() {
        if !(d.is_finite() && d > 0.0 && d <= 1e3) {
            return err(
                &format!("stern_steric[{i}][0]"),
                format!("{d} is out of range: allowed (0, 1000] (δ)"),
            );
        }
        if !(n.is_finite() && n > 0.0 && n <= 0.9) {
            return err(
                &format!("stern_steric[{i}][1]"),
                format!("{n} is out of range: allowed (0, 0.9] (ν)"),
            );
        }
    }
    check_list(
        file,
        &rule("voltages", 2..=40, (0.0, false), 5.0, "V", true),
        &c.voltages,
    )?;
    if index_of(&c.voltages, PAPER_VOLTS).is_none() {
        return err(
            "voltages",
            "must include 2.3 V (the rows at the paper's voltage)".into(),
        );
    }
    check_list(
        file,
        &rule("bias", 2..=40, (0.0, true), 5.0, "V", true),
        &c.bias,
    )?;
    if c.bias[0] != 0.0 {
        return err(
            "bias[0]",
            format!(
                "{} is out of range: allowed 0 (τ(0) is the reference of tau_ratio)",
                c.bias[0]
            ),
        );
    }
    if !(c.r_f_ohm_m2.is_finite() && (1e-6..=1e6).contains(&c.r_f_ohm_m2)) {
        return err(
            "r_f_ohm_m2",
            format!("{} is out of range: allowed [1e-6, 1e6] Ω·m²", c.r_f_ohm_m2),
        );
    }
    Ok(())
}

/// Index of `v` in `list` (relative match 1e-9).
pub(super) fn index_of(list: &[f64], v: f64) -> Option<usize> {
    list.iter().position(|&x| (x / v - 1.0).abs() < 1e-9)
}
