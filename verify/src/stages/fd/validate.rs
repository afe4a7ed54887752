//! The `fd` section: checked once, at load, by building what the stage runs
//! with — the cells and [`RunOptions`] of every level. The plan is kept in
//! the loaded [`Scene`] and the stage runs exactly it; nothing is checked twice.

use std::path::Path;

use super::config::{FdBoundary, FdElectrode, FdSideFaces};
use super::plan::FdLevel;
use super::steps::{on_step, MAX_STEPS};
use super::validate_studies::{gap_checks, series_gap, side_faces_checks, validate_exact};
use crate::error::{scene_error, Error, Result};
use crate::stages::ranges::under;
use crate::stages::{Scene, StageId};
use ipmc3d::fd::{RunOptions, SolverChoice};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Attenuation;
use ipmc3d::Error as LibError;

/// Re-keys a grid error of level `i`: a cell count under `fd.grids[i][axis]`,
/// a grading problem under `fd.spacing.<axis>` (naming the level).
fn grid_error(file: &Path, i: usize, cells: [usize; 3], e: LibError) -> Error {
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

/// The dt refinement factor of level `i`: the level's x cells over the
/// coarsest level's (≥ 1), when `refine_dt`.
fn refinement(s: &Scene, i: usize) -> f64 {
    let fd = &s.fd;
    if fd.refine_dt {
        (fd.grids[i][0] as f64 / fd.grids[0][0] as f64).max(1.0)
    } else {
        1.0
    }
}

/// Output times of the stage: the probe times up to t_end, t_end, and for
/// the physical family also `fd.output_times`.
fn output_times(s: &Scene) -> Vec<f64> {
    let fd = &s.fd;
    let mut t: Vec<f64> = s
        .probes
        .iter()
        .map(|p| p.t)
        .filter(|&t| t <= fd.t_end)
        .collect();
    if fd.boundary == FdBoundary::Physical {
        t.extend_from_slice(&fd.output_times);
    }
    t.push(fd.t_end);
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// The levels the `fd` stage runs (the physical family runs the finest
/// only), each with the options it runs with; every range checked here.
pub(crate) fn fd_plan(file: &Path, s: &Scene) -> Result<Vec<FdLevel>> {
    check_section(file, s)?;
    if !s.stages.contains(&StageId::Fd) {
        return Ok(Vec::new());
    }
    check_stage(file, s)?;
    // Against the exact solution the physical family runs every level.
    let fd = &s.fd;
    let all_levels = fd.boundary == FdBoundary::Verification || fd.exact.is_some();
    check_step_budget(file, s, all_levels)?;
    levels(file, s, all_levels)
}

/// What is checked whether or not the stage runs: dt, t_end, the output
/// times, the inputs and the PCG parameters.
fn check_section(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let fd = &s.fd;
    if !(fd.dt.is_finite() && fd.dt > 0.0) {
        return Err(err(
            "fd.dt",
            format!("{} is out of range: allowed finite and > 0 s", fd.dt),
        ));
    }
    if !(fd.t_end.is_finite() && fd.t_end >= 0.0) {
        return Err(err(
            "fd.t_end",
            format!("{} is out of range: allowed finite and >= 0 s", fd.t_end),
        ));
    }
    for (i, &t) in fd.output_times.iter().enumerate() {
        if !(t.is_finite() && (0.0..=fd.t_end).contains(&t) && on_step(t, fd.dt)) {
            return Err(err(
                &format!("fd.output_times[{i}]"),
                format!(
                    "{t} is out of range: allowed multiples of dt = {} s in [0, t_end = {}] s",
                    fd.dt, fd.t_end
                ),
            ));
        }
    }
    for (i, inp) in fd.inputs.iter().enumerate() {
        inp.validate()
            .map_err(|e| under(file, &format!("fd.inputs[{i}]."), e))?;
    }
    if let SolverChoice::Pcg(pcg) = fd.solver {
        // The library's one check of the PCG parameters, re-keyed under `fd.`.
        pcg.validate().map_err(|e| under(file, "fd.", e))?;
    }
    Ok(())
}

/// What the stage needs to run: t_end a whole number of steps, grids that
/// build, the family's solver, and each study's own rules.
fn check_stage(file: &Path, s: &Scene) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let fd = &s.fd;
    if !on_step(fd.t_end, fd.dt) {
        return Err(err(
            "fd.t_end",
            format!("{} is not a multiple of dt = {} s", fd.t_end, fd.dt),
        ));
    }
    if fd.grids.is_empty() {
        return Err(err(
            "fd.grids",
            "empty: give at least one [nx, ny, nz]".into(),
        ));
    }
    if fd.boundary == FdBoundary::Physical && fd.solver != SolverChoice::Separable {
        return Err(err(
            "fd.solver",
            "the physical family solves each stage with the monolithic separable block solver: allowed \"separable\"".into(),
        ));
    }
    if fd.side_faces == FdSideFaces::Model {
        side_faces_checks(file, s)?;
    }
    if fd.gap_decomposition {
        gap_checks(file, s)?;
    }
    super::gap::config::validate(file, s)?;
    if fd.boundary == FdBoundary::Physical
        && fd.electrode == FdElectrode::Linear
        && !matches!(s.params.a_l, Attenuation::Constant(_))
    {
        return Err(err(
            "fd.electrode",
            "\"linear\" holds a fixed a_L, but params.a_L is voltage-dependent: allowed with a constant a_L (or use \"model\", whose trace follows a_L(V_I))".into(),
        ));
    }
    if let Some(sg) = &fd.series_gap {
        series_gap(file, s, sg)?;
    }
    for (i, g) in fd.grids.iter().enumerate() {
        Grid::new(&s.params, *g, [fd.spacing.x, fd.spacing.y, fd.spacing.z])
            .map_err(|e| grid_error(file, i, *g, e))?;
    }
    if let Some(ex) = &fd.exact {
        validate_exact(file, s, ex)?;
    }
    Ok(())
}

/// At most [`MAX_STEPS`] steps on the finest level run.
fn check_step_budget(file: &Path, s: &Scene, all_levels: bool) -> Result<()> {
    let fd = &s.fd;
    let finest_refinement = match all_levels {
        true => (0..fd.grids.len())
            .map(|i| refinement(s, i))
            .fold(1.0, f64::max),
        false => 1.0,
    };
    let steps = fd.t_end / fd.dt * finest_refinement;
    if steps > MAX_STEPS {
        return Err(scene_error(
            file,
            "fd.dt",
            format!("t_end / dt = {steps:e} steps on the finest level: allowed <= {MAX_STEPS:e} (raise dt or lower t_end)"),
        ));
    }
    Ok(())
}

/// The levels run (every level, or the finest only), each with its dt and
/// the output times, every one of which must be a whole number of its steps.
fn levels(file: &Path, s: &Scene, all_levels: bool) -> Result<Vec<FdLevel>> {
    let fd = &s.fd;
    let times = output_times(s);
    let levels: Vec<usize> = match all_levels {
        true => (0..fd.grids.len()).collect(),
        false => vec![fd.grids.len() - 1],
    };
    let mut plan = Vec::with_capacity(levels.len());
    for i in levels {
        let dt = match all_levels {
            true => fd.dt / refinement(s, i),
            false => fd.dt,
        };
        // Every output time must be a whole number of this level's steps.
        if let Some(&t) = times.iter().find(|&&t| !on_step(t, dt)) {
            let key = if s.probes.iter().any(|p| p.t == t) {
                let k = s.probes.iter().position(|p| p.t == t).unwrap_or(0);
                format!("probes[{k}].t")
            } else {
                "fd.dt".to_string()
            };
            return Err(scene_error(
                file,
                &key,
                format!(
                    "output time {t} s is not a multiple of level {i}'s dt = {dt:e} s (fd.dt / refinement {}): allowed multiples of every level's dt",
                    refinement(s, i)
                ),
            ));
        }
        plan.push(FdLevel {
            cells: fd.grids[i],
            options: RunOptions::new(fd.scheme, dt, times.clone()).with_solver(fd.solver),
        });
    }
    Ok(plan)
}
