//! The `identify` section: range checks, and the data files read and
//! checked at load (only when the stage is listed).

use std::collections::BTreeSet;
use std::path::Path;

use ipmc3d::exact::Coupling;
use ipmc3d::identify::{keys, DataKind, Dataset};
use ipmc3d::mesh::{Grid, Spacing};

use super::config::{IdentifyElectrode, IdentifyForward};
use crate::error::{scene_error, Result};
use crate::stages::{Scene, StageId};

/// Most rows of all data files together (run-time guard).
pub const MAX_ROWS: usize = 20_000;

/// Cells per axis of the FD forward: at least 3 (the grid's rule), at most 512.
pub const FD_CELLS: (usize, usize) = (3, 512);

/// Most nodes of the FD forward's grid (each evaluation stores φ and ψ at
/// every step: 2e5 nodes × 2 × 8 B ≈ 3.2 MB a step).
pub const FD_MAX_NODES: usize = 200_000;

/// Most steps of one FD-forward evaluation.
pub const FD_MAX_STEPS: usize = 20_000;

/// Free keys known and unique; start and truth keys freed, finite, > 0;
/// noise in (0, 1]; electrode values in range; every data file read
/// (refusals name its path, line and column); at least as many rows as
/// free keys; tip data not with a tip that is identically 0.
pub(super) fn validate(file: &Path, s: &mut Scene) -> Result<()> {
    if !s.stages.contains(&StageId::Identify) {
        return Ok(());
    }
    let c = &s.identify;
    let err = |key: String, msg: String| Err(scene_error(file, format!("identify.{key}"), msg));
    if c.free.is_empty() {
        return err("free".into(), "empty: name at least one params key".into());
    }
    let mut seen = BTreeSet::new();
    for (i, k) in c.free.iter().enumerate() {
        if keys::check(k).is_err() {
            return err(
                format!("free[{i}]"),
                format!(
                    "unknown key {k:?}: allowed {}",
                    keys::FREE_KEYS.map(|(k, _)| k).join(", ")
                ),
            );
        }
        if !seen.insert(k) {
            return err(format!("free[{i}]"), format!("{k:?} is listed twice"));
        }
    }
    for (what, map) in [("start", &c.start), ("truth", &c.truth)] {
        for (k, v) in map {
            if !c.free.contains(k) {
                return err(
                    format!("{what}.{k}"),
                    format!("unknown key {k:?}: allowed the free keys {:?}", c.free),
                );
            }
            if !(v.is_finite() && *v > 0.0) {
                return err(
                    format!("{what}.{k}"),
                    format!("{v} is out of range: allowed finite and > 0"),
                );
            }
        }
    }
    if let Some(n) = &c.noise {
        if !(n.relative.is_finite() && n.relative > 0.0 && n.relative <= 1.0) {
            return err(
                "noise.relative".into(),
                format!("{} is out of range: allowed (0, 1]", n.relative),
            );
        }
    }
    match c.electrode {
        IdentifyElectrode::Linear { a_l } if !(a_l.is_finite() && a_l > 0.0 && a_l <= 1.0) => {
            return err(
                "electrode.a_l".into(),
                format!("{a_l} is out of range: allowed (0, 1]"),
            );
        }
        IdentifyElectrode::SheetResistance { ohm_per_square }
            if !(ohm_per_square.is_finite() && ohm_per_square > 0.0 && ohm_per_square <= 1e6) =>
        {
            return err(
                "electrode.ohm_per_square".into(),
                format!("{ohm_per_square} is out of range: allowed (0, 1e6] Ω/□"),
            );
        }
        _ => {}
    }
    if c.data.is_empty() {
        return err("data".into(), "empty: list at least one data file".into());
    }
    let dir = file.parent().unwrap_or(Path::new("."));
    let mut loaded = vec![];
    for (i, d) in c.data.iter().enumerate() {
        if d.kind == DataKind::Tip
            && c.electrode == IdentifyElectrode::Uniform
            && s.coupling == Coupling::PaperEq39
        {
            return err(
                format!("data[{i}].kind"),
                "`tip` with uniform electrodes and the paper_eq39 coupling: that tip is identically 0 (ψ has no y/z variation); allowed: a non-uniform electrode or coupling charge_eigenstress".into(),
            );
        }
        let path = dir.join(&d.file);
        let ds = Dataset::read(&path, d.kind)
            .map_err(|e| scene_error(file, format!("identify.data[{i}].file"), e.to_string()))?;
        loaded.push(ds);
    }
    let rows: usize = loaded.iter().map(Dataset::len).sum();
    if rows < c.free.len() {
        return err(
            "data".into(),
            format!(
                "{rows} data points ({}) for {} free parameters: allowed at least as many points as free parameters",
                loaded
                    .iter()
                    .map(|d| format!(
                        "{}: {} rows, last at line {}, column 1",
                        d.file,
                        d.len(),
                        d.lines.last().copied().unwrap_or(0)
                    ))
                    .collect::<Vec<_>>()
                    .join("; "),
                c.free.len()
            ),
        );
    }
    if rows > MAX_ROWS {
        return err(
            "data".into(),
            format!("{rows} rows: allowed at most {MAX_ROWS}"),
        );
    }
    forward(file, s, &loaded)?;
    s.identify.loaded = loaded;
    Ok(())
}

/// `forward` and `fd`: the FD section present exactly when `forward` is
/// `fd`, its grid buildable on the scene's box, its step dividing every lag
/// of the trace data, the electrode one the FD solves, and trace data to
/// use it on.
fn forward(file: &Path, s: &Scene, loaded: &[Dataset]) -> Result<()> {
    let c = &s.identify;
    let err = |key: &str, msg: String| Err(scene_error(file, format!("identify.{key}"), msg));
    let fd = match (c.forward, &c.fd) {
        (IdentifyForward::Exact, None) => return Ok(()),
        (IdentifyForward::Exact, Some(_)) => {
            return err(
                "fd",
                "given, but identify.forward is \"exact\": allowed only with forward \"fd\"".into(),
            )
        }
        (IdentifyForward::Fd, None) => {
            return err(
                "fd",
                "missing: forward \"fd\" needs the FD grid {cells: [nx, ny, nz], dt}".into(),
            )
        }
        (IdentifyForward::Fd, Some(fd)) => fd,
    };
    if let IdentifyElectrode::SheetResistance { .. } = c.electrode {
        return err(
            "forward",
            "\"fd\" with electrode sheet_resistance: allowed \"exact\" (the FD physical family has no sheet-resistance line), or electrode uniform or linear".into(),
        );
    }
    let traces: Vec<&Dataset> = loaded
        .iter()
        .filter(|d| d.kind != DataKind::Impedance)
        .collect();
    if traces.is_empty() {
        return err(
            "forward",
            "\"fd\" without current or tip data: allowed \"exact\" (impedance rows always use the exact engine)".into(),
        );
    }
    for (i, n) in fd.cells.iter().enumerate() {
        if !(FD_CELLS.0..=FD_CELLS.1).contains(n) {
            return err(
                &format!("fd.cells[{i}]"),
                format!(
                    "{n} is out of range: allowed {} ..= {}",
                    FD_CELLS.0, FD_CELLS.1
                ),
            );
        }
    }
    let nodes: usize = fd.cells.iter().map(|n| n + 1).product();
    if nodes > FD_MAX_NODES {
        return err(
            "fd.cells",
            format!(
                "{:?}: {nodes} nodes, allowed at most {FD_MAX_NODES}",
                fd.cells
            ),
        );
    }
    Grid::new(
        &s.params,
        fd.cells,
        [fd.x_spacing, Spacing::Uniform, Spacing::Uniform],
    )
    .map_err(|e| scene_error(file, "identify.fd.x_spacing", e.to_string()))?;
    if !(fd.dt.is_finite() && fd.dt > 0.0) {
        return err(
            "fd.dt",
            format!("{} is out of range: allowed finite and > 0 s", fd.dt),
        );
    }
    for d in traces {
        let t0 = d.x[0];
        for (t, line) in d.x.iter().zip(&d.lines) {
            let u = t - t0;
            let n = (u / fd.dt).round();
            if (u - n * fd.dt).abs() > 1e-9 * fd.dt.max(u) {
                return err(
                    "fd.dt",
                    format!(
                        "{:e} s does not divide the lag {u:e} s of {} line {line}, column 1 (t − t_first): allowed a step dividing every lag of the trace data",
                        fd.dt, d.file
                    ),
                );
            }
            if n > FD_MAX_STEPS as f64 {
                return err(
                    "fd.dt",
                    format!(
                        "{:e} s: {n} steps to reach {} line {line}, allowed at most {FD_MAX_STEPS}",
                        fd.dt, d.file
                    ),
                );
            }
        }
    }
    Ok(())
}
