//! The `beam` section: the tolerance and every case's lists, checked in
//! every scene.

use std::path::Path;

use super::config::BeamCase;
use crate::error::{scene_error, Result};
use crate::stages::ranges::{positive_list, tolerance_list, under};
use crate::stages::Scene;

/// The tolerance and the cases (checked in every scene).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let b = &s.beam;
    if !(b.tolerance.is_finite() && (1e-13..=0.1).contains(&b.tolerance)) {
        return Err(err(
            "beam.tolerance",
            format!("{} is out of range: allowed [1e-13, 0.1]", b.tolerance),
        ));
    }
    for (i, c) in b.cases.iter().enumerate() {
        let key = |k: &str| format!("beam.cases[{i}].{k}");
        match c {
            BeamCase::UniformMoment { kappa_l } => {
                positive_list(file, &key("kappa_l"), kappa_l, 1e3)?
            }
            BeamCase::TipLoad { alpha } => positive_list(file, &key("alpha"), alpha, 1e4)?,
            BeamCase::ToleranceSweep { tolerances } => {
                tolerance_list(file, &key("tolerances"), tolerances)?
            }
            BeamCase::Trajectory { times, .. } | BeamCase::ClosedForm { times, .. } => {
                if let Some(t) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
                    return Err(err(
                        &key("times"),
                        format!("{t} is out of range: allowed finite and >= 0 s"),
                    ));
                }
                if let BeamCase::Trajectory { inputs, dt, .. } = c {
                    let t_max = times.iter().copied().fold(0.0, f64::max);
                    if let Some(dt) = *dt {
                        if !(dt.is_finite() && dt > 0.0 && t_max / dt <= 1e5) {
                            return Err(err(
                                &key("dt"),
                                format!("{dt} is out of range: allowed finite, > 0 s and max(times)/dt <= 1e5"),
                            ));
                        }
                    }
                    for (k, inp) in inputs.iter().enumerate() {
                        inp.validate().map_err(|e| {
                            under(file, &format!("beam.cases[{i}].inputs[{k}]."), e)
                        })?;
                    }
                }
            }
        }
    }
    Ok(())
}
