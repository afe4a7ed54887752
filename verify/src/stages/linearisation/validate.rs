//! The `linearisation` section: range checks (only when the stage is listed).

use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::{Scene, StageId, PAPER_VOLTS};

/// Range checks of the section (only when the stage is listed).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    if !s.stages.contains(&StageId::Linearisation) {
        return Ok(());
    }
    let c = &s.linearisation;
    let err = |key: &str, msg: String| Err(scene_error(file, format!("linearisation.{key}"), msg));
    if !(50..=20_000).contains(&c.cells) {
        return err(
            "cells",
            format!("{} is out of range: allowed 50 ..= 20000", c.cells),
        );
    }
    if c.voltages.len() < 3 {
        return err(
            "voltages",
            format!(
                "{} entries: allowed >= 3 (the small-V rate uses the three smallest)",
                c.voltages.len()
            ),
        );
    }
    for (i, &v) in c.voltages.iter().enumerate() {
        if !(v.is_finite() && v > 0.0 && v <= 5.0) {
            return err(
                &format!("voltages[{i}]"),
                format!("{v} is out of range: allowed (0, 5] V"),
            );
        }
        if i > 0 && v <= c.voltages[i - 1] {
            return err(
                &format!("voltages[{i}]"),
                format!(
                    "{v} is out of range: allowed > voltages[{}] = {} (strictly ascending)",
                    i - 1,
                    c.voltages[i - 1]
                ),
            );
        }
    }
    if index_of(&c.voltages, PAPER_VOLTS).is_none() {
        return err(
            "voltages",
            "must include 2.3 V (check linearisation_q_ratio_at_2_3v)".into(),
        );
    }
    if let Some(a) = c.alpha0 {
        if !(a.is_finite() && a != 0.0 && a.abs() <= 1e12) {
            return err(
                "alpha0",
                format!("{a} is out of range: allowed 0 < |alpha0| <= 1e12 Pa·m³/C"),
            );
        }
    }
    let st = &c.step;
    for (k, v, hi) in [("volts", st.volts, 5.0), ("t_end", st.t_end, 100.0)] {
        if !(v.is_finite() && v > 0.0 && v <= hi) {
            return err(
                &format!("step.{k}"),
                format!("{v} is out of range: allowed (0, {hi}]"),
            );
        }
    }
    if !(2..=1000).contains(&st.outputs) {
        return err(
            "step.outputs",
            format!("{} is out of range: allowed 2 ..= 1000", st.outputs),
        );
    }
    if !(st.sine_periods.is_finite() && (0.0..=4.0).contains(&st.sine_periods)) {
        return err(
            "step.sine_periods",
            format!("{} is out of range: allowed [0, 4]", st.sine_periods),
        );
    }
    Ok(())
}

/// Index of `v` in `list` (relative match 1e-9).
pub(crate) fn index_of(list: &[f64], v: f64) -> Option<usize> {
    list.iter().position(|&x| (x / v - 1.0).abs() < 1e-9)
}
