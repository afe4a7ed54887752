//! The `fd` section: checked once, at load, by building what the stage runs
//! with — the cells and [`RunOptions`] of every level. The plan is kept in
//! the loaded [`Scene`] and the stage runs exactly it; nothing is checked twice.

use std::path::Path;

use super::{grid_error, under, MAX_STEPS};
use crate::error::Result;
use crate::scene::load::scene_error;
use crate::scene::plan::FdLevel;
use crate::scene::schema::{FdBoundary, FdExactConfig, Scene, Stage};
use ipmc3d::fd::{Grid, RunOptions, SolverChoice};
use ipmc3d::params::Attenuation;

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

/// Output times of the stage: the verification family outputs at the probe
/// times up to t_end and t_end; the physical family at `fd.output_times` and t_end.
fn output_times(s: &Scene) -> Vec<f64> {
    let fd = &s.fd;
    let mut t: Vec<f64> = match fd.boundary {
        FdBoundary::Verification => s
            .probes
            .iter()
            .map(|p| p.t)
            .filter(|&t| t <= fd.t_end)
            .collect(),
        FdBoundary::Physical => fd.output_times.clone(),
    };
    t.push(fd.t_end);
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// Is `t` a whole number of steps `dt`?
fn on_step(t: f64, dt: f64) -> bool {
    let k = t / dt;
    (k - k.round()).abs() <= 1e-9 * k.max(1.0)
}

/// The levels the `fd` stage runs (the physical family runs the finest
/// only), each with the options it runs with; every range checked here.
pub(crate) fn fd_plan(file: &Path, s: &Scene) -> Result<Vec<FdLevel>> {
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
    if !s.stages.contains(&Stage::Fd) {
        return Ok(Vec::new());
    }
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
    for (i, g) in fd.grids.iter().enumerate() {
        Grid::new(&s.params, *g, [fd.spacing.x, fd.spacing.y, fd.spacing.z])
            .map_err(|e| grid_error(file, i, *g, e))?;
    }
    if let Some(ex) = &fd.exact {
        validate_exact(file, s, ex)?;
    }
    // Against the exact solution the physical family runs every level.
    let all_levels = fd.boundary == FdBoundary::Verification || fd.exact.is_some();
    let finest_refinement = match all_levels {
        true => (0..fd.grids.len())
            .map(|i| refinement(s, i))
            .fold(1.0, f64::max),
        false => 1.0,
    };
    let steps = fd.t_end / fd.dt * finest_refinement;
    if steps > MAX_STEPS {
        return Err(err(
            "fd.dt",
            format!("t_end / dt = {steps:e} steps on the finest level: allowed <= {MAX_STEPS:e} (raise dt or lower t_end)"),
        ));
    }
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
            return Err(err(
                &key,
                format!(
                    "output time {t} s is not a multiple of level {i}'s dt = {dt:e} s (fd.dt / refinement {}): allowed multiples of every level's dt",
                    refinement(s, i)
                ),
            ));
        }
        plan.push(FdLevel {
            cells: fd.grids[i],
            options: RunOptions {
                scheme: fd.scheme,
                dt,
                output_times: times.clone(),
                probes: vec![],
                solver: fd.solver,
            },
        });
    }
    Ok(plan)
}

/// `fd.exact`: the physical family only, a constant a_L (the FD takes
/// a_L(V_I(t)) at every step; the exact solution is linear in V_I), mode and
/// node counts in range, and a temporal sequence whose times every dt divides.
fn validate_exact(file: &Path, s: &Scene, ex: &FdExactConfig) -> Result<()> {
    let err = |key: &str, msg: String| scene_error(file, key, msg);
    let fd = &s.fd;
    if fd.boundary != FdBoundary::Physical {
        return Err(err(
            "fd.exact",
            "the exact solution has blocking electrodes: allowed only with fd.boundary = \"physical\"".into(),
        ));
    }
    if fd.attenuate && !matches!(s.params.a_l, Attenuation::Constant(_)) {
        return Err(err(
            "params.a_L",
            "fd.exact with attenuate needs a constant a_L (the FD's a_L(V_I(t)) makes the problem nonlinear in V_I): allowed a number in (0, 1]".into(),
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

/// Most z modes `fd.exact.modes_z` may ask for (memory: one kernel per mode
/// and Talbot node).
pub(crate) const MAX_EXACT_MODES: usize = 20_001;
