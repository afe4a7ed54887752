//! The `pareto` section: range checks (only when the stage is listed).

use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::ranges::tolerance_list;
use crate::stages::ranges::MAX_EXACT_MODES;
use crate::stages::{Scene, StageId};
use ipmc3d::params::MAX_HARMONICS;

/// The `pareto` sweeps: non-empty, harmonics 1 ..= MAX_HARMONICS/2 (the
/// reference uses twice the largest), cubic FD grids of >= 3 cells, tolerances.
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    if !s.stages.contains(&StageId::Pareto) {
        return Ok(());
    }
    let pa = &s.pareto;
    let max_n = MAX_HARMONICS / 2;
    for (key, empty) in [
        ("pareto.harmonics", pa.harmonics.is_empty()),
        ("pareto.fd_cells", pa.fd_cells.is_empty()),
        ("pareto.beam_tolerances", pa.beam_tolerances.is_empty()),
    ] {
        if empty {
            return Err(scene_error(file, key, "empty: give at least one value"));
        }
    }
    for (i, &n) in pa.harmonics.iter().enumerate() {
        if n == 0 || n > max_n {
            return Err(scene_error(
                file,
                format!("pareto.harmonics[{i}]"),
                format!("{n} is out of range: allowed 1 ..= {max_n}"),
            ));
        }
    }
    for (i, &c) in pa.fd_cells.iter().enumerate() {
        if c < 3 {
            return Err(scene_error(
                file,
                format!("pareto.fd_cells[{i}]"),
                format!("{c} is out of range: allowed >= 3"),
            ));
        }
    }
    for (i, &c) in pa.physical_cells.iter().enumerate() {
        if !(3..=256).contains(&c) {
            return Err(scene_error(
                file,
                format!("pareto.physical_cells[{i}]"),
                format!("{c} is out of range: allowed 3 ..= 256"),
            ));
        }
    }
    let max_modes = MAX_EXACT_MODES / 2;
    for (i, &m) in pa.exact_modes.iter().enumerate() {
        if !(1..=max_modes).contains(&m) {
            return Err(scene_error(
                file,
                format!("pareto.exact_modes[{i}]"),
                format!("{m} is out of range: allowed 1 ..= {max_modes}"),
            ));
        }
    }
    if !pa.exact_modes.is_empty() && pa.physical_cells.is_empty() {
        return Err(scene_error(
            file,
            "pareto.exact_modes",
            "the exact engine is timed on the finest physical grid: give pareto.physical_cells too",
        ));
    }
    tolerance_list(file, "pareto.beam_tolerances", &pa.beam_tolerances)
}
