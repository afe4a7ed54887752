//! The `frequency` section: range checks (only when the stage is listed).

use std::collections::BTreeSet;
use std::path::Path;

use super::config::{FrequencyElectrode, FrequencySource};
use crate::error::{scene_error, Result};
use crate::stages::{Scene, StageId};

/// Most frequencies of one sweep.
pub const MAX_FREQUENCY_POINTS: usize = 10_000;

/// The `frequency` section: a frequency range inside (0, 1e9] Hz, 2 ..=
/// [`MAX_FREQUENCY_POINTS`] points, a positive sheet resistance, an FD axis
/// of 8 ..= 10⁶ cells whose first cell fits, listed sources once each, and
/// FD/model only with uniform electrodes (they do not apply otherwise).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    if !s.stages.contains(&StageId::Frequency) {
        return Ok(());
    }
    let f = &s.frequency;
    let err = |key: &str, msg: String| Err(scene_error(file, format!("frequency.{key}"), msg));
    if !(f.f_min_hz.is_finite() && f.f_min_hz > 0.0 && f.f_min_hz < 1e9) {
        return err(
            "f_min_hz",
            format!("{} is out of range: allowed (0, 1e9) Hz", f.f_min_hz),
        );
    }
    if !(f.f_max_hz.is_finite() && f.f_max_hz > f.f_min_hz && f.f_max_hz <= 1e9) {
        return err(
            "f_max_hz",
            format!(
                "{} is out of range: allowed (f_min_hz = {}, 1e9] Hz",
                f.f_max_hz, f.f_min_hz
            ),
        );
    }
    if !(2..=MAX_FREQUENCY_POINTS).contains(&f.points) {
        return err(
            "points",
            format!(
                "{} is out of range: allowed 2 ..= {MAX_FREQUENCY_POINTS}",
                f.points
            ),
        );
    }
    if f.electrode == FrequencyElectrode::SheetResistance
        && !(f.sheet_ohm_per_square.is_finite()
            && f.sheet_ohm_per_square > 0.0
            && f.sheet_ohm_per_square <= 1e6)
    {
        return err(
            "sheet_ohm_per_square",
            format!(
                "{} is out of range: allowed (0, 1e6] Ω/□",
                f.sheet_ohm_per_square
            ),
        );
    }
    if f.electrode == FrequencyElectrode::Linear
        && !(f.a_l.is_finite() && f.a_l > 0.0 && f.a_l <= 1.0)
    {
        return err("a_l", format!("{} is out of range: allowed (0, 1]", f.a_l));
    }
    if !(8..=1_000_000).contains(&f.fd_cells_x) {
        return err(
            "fd_cells_x",
            format!("{} is out of range: allowed 8 ..= 1000000", f.fd_cells_x),
        );
    }
    let uniform_cell = 2.0 * s.params.h / f.fd_cells_x as f64;
    if !(f.fd_first_cell_m.is_finite()
        && f.fd_first_cell_m > 0.0
        && f.fd_first_cell_m < uniform_cell)
    {
        return err(
            "fd_first_cell_m",
            format!(
                "{:e} is out of range: allowed (0, {uniform_cell:e}) m (below the uniform cell 2h/fd_cells_x)",
                f.fd_first_cell_m
            ),
        );
    }
    if let Some(a0) = f.alpha0 {
        if !(a0.is_finite() && a0 != 0.0) {
            return err(
                "alpha0",
                format!("{a0} is out of range: allowed finite and ≠ 0 Pa·m³/C"),
            );
        }
    }
    if let Some(r) = &f.reduced_order {
        if !f.sources.contains(&FrequencySource::Exact) {
            return err(
                "reduced_order",
                "needs the `exact` source in `sources`".into(),
            );
        }
        if !(2..=8).contains(&r.poles) {
            return err(
                "reduced_order.poles",
                format!("{} is out of range: allowed 2 ..= 8", r.poles),
            );
        }
        if !(r.f_min_hz.is_finite()
            && r.f_min_hz > 0.0
            && r.f_max_hz.is_finite()
            && r.f_max_hz > r.f_min_hz
            && r.f_max_hz <= 1e9)
        {
            return err(
                "reduced_order.f_max_hz",
                format!(
                    "band {} … {} Hz is out of range: allowed 0 < f_min_hz < f_max_hz ≤ 1e9",
                    r.f_min_hz, r.f_max_hz
                ),
            );
        }
        if !(8..=2000).contains(&r.fit_points) {
            return err(
                "reduced_order.fit_points",
                format!("{} is out of range: allowed 8 ..= 2000", r.fit_points),
            );
        }
        if !(8..=20_000).contains(&r.check_points) {
            return err(
                "reduced_order.check_points",
                format!("{} is out of range: allowed 8 ..= 20000", r.check_points),
            );
        }
    }
    if f.sources.is_empty() {
        return err(
            "sources",
            "empty: list at least one of [\"exact\", \"fd\", \"model\"]".into(),
        );
    }
    let mut seen = BTreeSet::new();
    for (i, src) in f.sources.iter().enumerate() {
        if !seen.insert(*src) {
            return err(
                &format!("sources[{i}]"),
                format!("`{}` is listed twice", src.name()),
            );
        }
        if *src != FrequencySource::Exact && f.electrode != FrequencyElectrode::Uniform {
            return err(
                &format!("sources[{i}]"),
                format!(
                    "`{}` applies only with electrode \"uniform\" (the FD is the 1D operator, the model has uniform electrodes): allowed [\"exact\"] here",
                    src.name()
                ),
            );
        }
    }
    Ok(())
}
