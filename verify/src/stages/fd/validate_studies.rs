//! The `fd` section's optional studies, checked at load: the series-limit
//! study (`fd.series_gap`), the model's side-face traces
//! (`fd.side_faces = "model"`), the gap decomposition
//! (`fd.gap_decomposition`) and the exact engine (`fd.exact`). Each check
//! names the key, its value and the rule.

use std::path::Path;

use super::config::{FdBoundary, FdElectrode, FdExactConfig, SeriesGapConfig};
use super::steps::{on_step, MAX_STEPS};
use crate::error::{scene_error, Result};
use crate::stages::ranges::{under, MAX_EXACT_MODES};
use crate::stages::Scene;
use ipmc3d::mesh::Grid;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Attenuation;
use ipmc3d::signal::VoltageInput;

/// Most harmonics per axis of the series-limit study (its cost is the FD,
/// not the series; beyond 128 the face data of a 3D grid no longer resolve
/// the harmonics anyway).
pub const MAX_SERIES_GAP_HARMONICS: usize = 128;

/// `fd.series_gap`: the verification family, a static field (constant
/// input), t_end ≥ 2 dt (the gap is also read one step before t_end to show
/// it has relaxed), harmonics strictly ascending in 1 ..= 128, face-data
/// kinds listed once each.
pub(super) fn series_gap(file: &Path, s: &Scene, sg: &SeriesGapConfig) -> Result<()> {
    let err = |key: &str, msg: String| Err(scene_error(file, key, msg));
    let fd = &s.fd;
    if fd.boundary != FdBoundary::Verification {
        return err(
            "fd.series_gap",
            "applies to the verification family only: allowed with fd.boundary = \"verification\""
                .into(),
        );
    }
    if !matches!(s.input, VoltageInput::Constant { .. }) {
        return err(
            "input.kind",
            format!(
                "`{}` with fd.series_gap: allowed \"constant\" (the study tabulates a static model field)",
                s.input.kind_name()
            ),
        );
    }
    if fd.t_end < 2.0 * fd.dt * (1.0 - 1e-12) {
        return err(
            "fd.t_end",
            format!(
                "{} s with fd.series_gap: allowed >= 2 dt = {} s (the gap is also read at t_end − dt)",
                fd.t_end,
                2.0 * fd.dt
            ),
        );
    }
    if sg.harmonics.is_empty() {
        return err(
            "fd.series_gap.harmonics",
            "empty: give at least one N".into(),
        );
    }
    for (i, &n) in sg.harmonics.iter().enumerate() {
        if n == 0 || n > MAX_SERIES_GAP_HARMONICS {
            return err(
                &format!("fd.series_gap.harmonics[{i}]"),
                format!("{n} is out of range: allowed 1 ..= {MAX_SERIES_GAP_HARMONICS}"),
            );
        }
        if i > 0 && n <= sg.harmonics[i - 1] {
            return err(
                &format!("fd.series_gap.harmonics[{i}]"),
                format!("{n} is not above the entry before it: allowed strictly ascending"),
            );
        }
    }
    if sg.face_data.is_empty() {
        return err(
            "fd.series_gap.face_data",
            "empty: list at least one of [\"termwise\", \"limit\"]".into(),
        );
    }
    for (i, f) in sg.face_data.iter().enumerate() {
        if sg.face_data[..i].contains(f) {
            return err(
                &format!("fd.series_gap.face_data[{i}]"),
                format!("`{}` is listed twice", f.name()),
            );
        }
    }
    if sg.corrected_checks {
        if s.model != ModelOptions::corrected() {
            return err(
                "fd.series_gap.corrected_checks",
                "true with a model that is not the corrected one: allowed with \"model\": {\"preset\": \"corrected\"} and no reading overridden (the checks are named corrected_*)".into(),
            );
        }
        if !sg.face_data.contains(&FaceData::OneSidedLimit) {
            return err(
                "fd.series_gap.corrected_checks",
                "true without \"limit\" in fd.series_gap.face_data: allowed only with it (the limit-data FD field is checked)".into(),
            );
        }
    }
    Ok(())
}

/// `fd.side_faces = "model"`: the physical family (the verification family
/// holds the model on every face already), the model's electrode trace (the
/// model's side traces with other electrode data disagree on the edges),
/// neither the exact engine (its side faces are insulating) nor the gap
/// decomposition (which runs both side-face conditions itself).
pub(super) fn side_faces_checks(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| Err(scene_error(file, key, msg));
    let fd = &s.fd;
    if fd.boundary != FdBoundary::Physical {
        return err(
            "fd.side_faces",
            "\"model\" applies to the physical family only: allowed with fd.boundary = \"physical\" (the verification family holds the model on every face already)".into(),
        );
    }
    if fd.electrode != FdElectrode::Model {
        return err(
            "fd.side_faces",
            format!(
                "\"model\" with fd.electrode = \"{}\": allowed only with fd.electrode = \"model\" (the model's side-face traces and other electrode data disagree on the edges x = ±h)",
                fd.electrode.name()
            ),
        );
    }
    if fd.exact.is_some() {
        return err(
            "fd.side_faces",
            "\"model\" with fd.exact: allowed \"insulating\" (the exact engine's side faces are insulating)".into(),
        );
    }
    if fd.gap_decomposition {
        return err(
            "fd.side_faces",
            "\"model\" with fd.gap_decomposition: allowed \"insulating\" (the decomposition runs both side-face conditions itself, rows grid and side_faces)".into(),
        );
    }
    Ok(())
}

/// What the gap decomposition (`stages/fd/gap/`) needs: the physical
/// family, a sine input (it fits sinusoids) run over at least two periods
/// (the fit uses the whole periods after the first), and a constant a_L (the
/// quasi-static row scales one steady state with V_I(t)).
pub(super) fn gap_checks(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let fd = &s.fd;
    if fd.boundary != FdBoundary::Physical {
        return Err(err(
            "fd.gap_decomposition",
            "true needs the physical family: allowed with boundary = \"physical\"".into(),
        ));
    }
    let VoltageInput::Sine { frequency, .. } = s.input else {
        return Err(err(
            "input.kind",
            format!(
                "\"{}\" with fd.gap_decomposition: allowed \"sine\" (the decomposition fits sinusoids to the tip)",
                s.input.kind_name()
            ),
        ));
    };
    if fd.t_end < 2.0 / frequency * (1.0 - 1e-12) {
        return Err(err(
            "fd.t_end",
            format!(
                "{} s with fd.gap_decomposition: allowed >= 2 periods of the input = {} s (the fit uses the whole periods after the first)",
                fd.t_end,
                2.0 / frequency
            ),
        ));
    }
    if !matches!(s.params.a_l, Attenuation::Constant(_)) {
        return Err(err(
            "params.a_L",
            "a voltage-dependent a_L with fd.gap_decomposition: allowed a constant a_L (the quasi-static row scales one steady state with V_I(t))".into(),
        ));
    }
    Ok(())
}

/// `fd.exact`: the physical family only, a constant a_L (the FD takes
/// a_L(V_I(t)) at every step; the exact solution is linear in V_I), mode and
/// node counts in range, and a temporal sequence whose times every dt divides.
pub(super) fn validate_exact(file: &Path, s: &Scene, ex: &FdExactConfig) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let fd = &s.fd;
    if fd.boundary != FdBoundary::Physical {
        return Err(err(
            "fd.exact",
            "the exact solution has blocking electrodes: allowed only with fd.boundary = \"physical\"".into(),
        ));
    }
    if fd.electrode == FdElectrode::Model {
        return Err(err(
            "fd.electrode",
            "\"model\" with fd.exact: allowed \"uniform\" or \"linear\" (the exact engine is compared on electrode data it shares with the FD)".into(),
        ));
    }
    if fd.electrode == FdElectrode::Linear && !matches!(s.params.a_l, Attenuation::Constant(_)) {
        return Err(err(
            "params.a_L",
            "fd.exact with fd.electrode = \"linear\" needs a constant a_L (the FD's a_L(V_I(t)) makes the problem nonlinear in V_I): allowed a number in (0, 1]".into(),
        ));
    }
    if !(1..=MAX_EXACT_MODES).contains(&ex.modes_z) {
        return Err(err(
            "fd.exact.modes_z",
            format!(
                "{} is out of range: allowed 1..={MAX_EXACT_MODES}",
                ex.modes_z
            ),
        ));
    }
    if !(8..=64).contains(&ex.talbot_nodes) {
        return Err(err(
            "fd.exact.talbot_nodes",
            format!("{} is out of range: allowed 8..=64", ex.talbot_nodes),
        ));
    }
    let Some(tm) = &ex.time else {
        return Ok(());
    };
    tm.input
        .validate()
        .map_err(|e| under(file, "fd.exact.time.input.", e))?;
    Grid::new(
        &s.params,
        tm.cells,
        [fd.spacing.x, fd.spacing.y, fd.spacing.z],
    )
    .map_err(|e| under(file, "fd.exact.time.", e))?;
    if tm.dts.len() < 2 {
        return Err(err(
            "fd.exact.time.dts",
            format!(
                "{} steps: allowed at least 2 (an order needs two)",
                tm.dts.len()
            ),
        ));
    }
    for (i, &dt) in tm.dts.iter().enumerate() {
        if !(dt.is_finite() && dt > 0.0) || (i > 0 && dt >= tm.dts[i - 1]) {
            return Err(err(
                &format!("fd.exact.time.dts[{i}]"),
                format!("{dt} is out of range: allowed finite, > 0 and decreasing"),
            ));
        }
    }
    if tm.times.is_empty() {
        return Err(err(
            "fd.exact.time.times",
            "empty: give at least one comparison time".into(),
        ));
    }
    let finest = tm.dts[tm.dts.len() - 1];
    for (i, &t) in tm.times.iter().enumerate() {
        let ok = t.is_finite() && t > 0.0 && tm.dts.iter().all(|&dt| on_step(t, dt));
        if !ok || t / finest > MAX_STEPS {
            return Err(err(
                &format!("fd.exact.time.times[{i}]"),
                format!("{t} is out of range: allowed > 0, a multiple of every dt, at most {MAX_STEPS:e} finest steps"),
            ));
        }
    }
    Ok(())
}
