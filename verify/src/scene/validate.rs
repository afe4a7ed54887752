//! Range checks of a parsed scene, beyond what the types enforce. Every
//! error names the file, the JSON path and the allowed range.

use std::collections::BTreeSet;
use std::path::Path;

use super::load::scene_error;
use super::schema::{BeamCase, Scene, Stage};
use crate::error::{Error, Result};
use ipmc3d::params::MAX_HARMONICS;
use ipmc3d::Error as LibError;

mod coupling;
mod fd;
mod linearisation;
mod memory;
pub mod probes;
use super::plan::FdLevel;
pub(crate) use fd::fd_plan;
pub(crate) use linearisation::index_of;
use memory::check_memory;
pub use memory::{memory_estimate, stage_memory, BASELINE_BYTES, MEMORY_BUDGET, PLOT_BYTES};

/// Re-keys a parameter error under `prefix` (e.g. `params.h`).
pub(super) fn under(file: &Path, prefix: &str, e: LibError) -> Error {
    match e {
        LibError::InvalidParameter {
            name,
            value,
            allowed,
        } => scene_error(
            file,
            format!("{prefix}{name}"),
            format!("{value} is out of range: allowed {allowed}"),
        ),
        other => scene_error(file, prefix.trim_end_matches('.'), other.to_string()),
    }
}

/// Most time steps an FD run may take (a run-time guard: 1e8 steps of the
/// smallest grid already take hours).
pub const MAX_STEPS: f64 = 1e8;

/// Longest scene name (it names a directory; file systems allow 255 bytes).
pub const MAX_NAME_LEN: usize = 100;

/// Re-keys a grid error of level `i`: a cell count under `fd.grids[i][axis]`,
/// a grading problem under `fd.spacing.<axis>` (naming the level).
pub(super) fn grid_error(file: &Path, i: usize, cells: [usize; 3], e: LibError) -> Error {
    match e {
        LibError::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let rest = name.strip_prefix("grid.").unwrap_or(&name);
            let (axis, what) = rest.split_once('.').unwrap_or((rest, ""));
            let k = ["x", "y", "z"].iter().position(|a| *a == axis);
            let key = match (k, what) {
                (Some(k), "cells") => format!("fd.grids[{i}][{k}]"),
                (Some(_), _) => format!("fd.spacing.{axis}"),
                _ => format!("fd.grids[{i}]"),
            };
            scene_error(
                file,
                key,
                format!("{what} {value} is out of range on fd.grids[{i}] = {cells:?}: allowed {allowed}"),
            )
        }
        other => scene_error(file, format!("fd.grids[{i}]"), other.to_string()),
    }
}

/// Every entry a relative tolerance in \[1e-13, 0.1\].
fn tolerance_list(file: &Path, key: &str, v: &[f64]) -> Result<()> {
    for (i, t) in v.iter().enumerate() {
        if !(t.is_finite() && (1e-13..=0.1).contains(t)) {
            return Err(scene_error(
                file,
                format!("{key}[{i}]"),
                format!("{t:e} is out of range: allowed [1e-13, 0.1]"),
            ));
        }
    }
    Ok(())
}

/// The `pareto` sweeps: non-empty, harmonics 1 ..= MAX_HARMONICS/2 (the
/// reference uses twice the largest), cubic FD grids of >= 3 cells, tolerances.
fn validate_pareto(file: &Path, s: &Scene) -> Result<()> {
    if !s.stages.contains(&Stage::Pareto) {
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
    let max_modes = fd::MAX_EXACT_MODES / 2;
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

/// Most frequencies of one sweep.
pub const MAX_FREQUENCY_POINTS: usize = 10_000;

/// The `frequency` section: a frequency range inside (0, 1e9] Hz, 2 ..=
/// [`MAX_FREQUENCY_POINTS`] points, a positive sheet resistance, an FD axis
/// of 8 ..= 10⁶ cells whose first cell fits, listed sources once each, and
/// FD/model only with uniform electrodes (they do not apply otherwise).
fn validate_frequency(file: &Path, s: &Scene) -> Result<()> {
    use super::schema::{FrequencyElectrode, FrequencySource};
    if !s.stages.contains(&Stage::Frequency) {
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

fn positive_list(file: &Path, key: &str, v: &[f64], max: f64) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0 && *x <= max) {
            return Err(scene_error(
                file,
                format!("{key}[{i}]"),
                format!("{x} is out of range: allowed (0, {max:e}]"),
            ));
        }
    }
    Ok(())
}

/// Checks every range and returns the `fd` stage's plan (empty without an
/// `fd` stage); `check_names` are the names the scene's stages can produce.
pub fn validate(
    file: &Path,
    s: &Scene,
    check_names: &dyn Fn(&str) -> bool,
) -> Result<Vec<FdLevel>> {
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
        return Err(err(
            "stages",
            format!(
                "empty: list at least one of {:?}",
                Stage::ALL.map(Stage::name)
            ),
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
    coupling::validate(file, s)?;
    check_memory(file, s)?;
    if s.validity.expect_invalid && s.validity.reason.trim().is_empty() {
        return Err(err(
            "validity.reason",
            "empty: a scene that declares `expect_invalid` must say why (a non-empty string)"
                .into(),
        ));
    }

    let sc = &s.series;
    for (i, &n) in sc.harmonics.iter().enumerate() {
        if n == 0 || n > MAX_HARMONICS {
            return Err(err(
                &format!("series.harmonics[{i}]"),
                format!("{n} is out of range: allowed 1 ..= {MAX_HARMONICS}"),
            ));
        }
    }
    if sc.reference_harmonics == 0 || sc.reference_harmonics > MAX_HARMONICS {
        return Err(err(
            "series.reference_harmonics",
            format!(
                "{} is out of range: allowed 1 ..= {MAX_HARMONICS}",
                sc.reference_harmonics
            ),
        ));
    }
    if let Some(&m) = sc.harmonics.iter().max() {
        if s.stages.contains(&Stage::Series) && m >= sc.reference_harmonics {
            return Err(err(
                "series.reference_harmonics",
                format!(
                    "{} must exceed every entry of series.harmonics (max {m})",
                    sc.reference_harmonics
                ),
            ));
        }
    }
    for (i, &g) in sc.grid.iter().enumerate() {
        if !(2..=1024).contains(&g) {
            return Err(err(
                &format!("series.grid[{i}]"),
                format!("{g} is out of range: allowed 2 ..= 1024"),
            ));
        }
    }

    let fd_levels = fd_plan(file, s)?;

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
    positive_list(file, "stability.k_dt", &s.stability.k_dt, 1e12)?;
    if s.stages.contains(&Stage::Stability) && s.stability.k_dt.is_empty() {
        return Err(err(
            "stability.k_dt",
            "empty: give at least one K·dt in (0, 1e12]".into(),
        ));
    }
    validate_pareto(file, s)?;
    linearisation::validate(file, s)?;
    validate_frequency(file, s)?;
    if s.stability.cells < 3 {
        return Err(err(
            "stability.cells",
            format!("{} is out of range: allowed >= 3", s.stability.cells),
        ));
    }

    let p = &s.params;
    let mut names = BTreeSet::new();
    for (i, pr) in s.probes.iter().enumerate() {
        let key = |k: &str| format!("probes[{i}].{k}");
        if !names.insert(pr.name.clone()) {
            return Err(err(&key("name"), format!("{:?} is used twice", pr.name)));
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
                return Err(err(
                    &key(k),
                    format!("{v} is out of range: allowed {allowed}"),
                ));
            }
        }
    }
    probes::validate(file, s)?;
    for (name, lim) in &s.checks {
        if !check_names(name) {
            return Err(err(
                &format!("checks.{name}"),
                "no listed stage produces a check of this name (see verify/scenes/README.md)"
                    .into(),
            ));
        }
        if lim.max.is_none() && lim.min.is_none()
            || lim.max.into_iter().chain(lim.min).any(|v| !v.is_finite())
        {
            return Err(err(
                &format!("checks.{name}"),
                "give a finite \"max\" or \"min\"".into(),
            ));
        }
    }
    Ok(fd_levels)
}
