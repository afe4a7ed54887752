//! The physical family of the `fd` stage: blocking electrodes at ±V_I(t)/2
//! on the paper's (stiff) parameters, compared with the model, and the
//! FD field's bending moment driving the elastica.

use ndarray::Array3;
use serde::Serialize;

use super::common::{error_maps as fd_error_maps, fd_probes, record_c_plus};
use super::config::{FdElectrode, FdSideFaces};
use super::plan::FdLevel;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::moments::{fd_moments, model_moments};
use crate::stages::{Ctx, Scene};
use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, Tabulated, Tolerance};
use ipmc3d::fd::{diagnostics, integrate_cancellable, BoundaryFamily, ElectrodeProfile, Solution};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;
use ipmc3d::signal::VoltageInput;

#[derive(Serialize)]
struct TipRow {
    input: String,
    t: f64,
    v: f64,
    charge: f64,
    tip_fd: Option<f64>,
    tip_model: Option<f64>,
}

/// M_zy(z_k) \[N·m\] of the FD field (the library's [`ipmc3d::fd::diagnostics::fd_moment`]).
pub fn fd_moment(model: &Model, grid: &Grid, psi: &Array3<f64>) -> Result<Vec<f64>> {
    Ok(diagnostics::fd_moment(model.params(), grid, psi)?)
}

/// The elastica tip for a tabulated moment, or `None` (with the reason recorded) if refused.
pub(super) fn tip(
    ctx: &mut Ctx,
    beam: &Beam,
    zs: &[f64],
    m: Vec<f64>,
    what: &str,
    t: f64,
) -> Option<f64> {
    ctx.record_tip_table(what, &m, beam, Some(ctx.scene.params.h));
    let tol = Tolerance::new(ctx.scene.beam.tolerance).ok()?;
    let r = Tabulated::new(zs.to_vec(), m, Interpolation::CubicNatural)
        .and_then(|table| solve_arc_length(beam, &table, ctx.scene.beam.coordinate, &tol));
    match r {
        Ok(shape) => Some(shape.tip_x),
        Err(e) => {
            ctx.report
                .push_error(&format!("fd.tip_{what} at t = {t} s"), &e.into());
            None
        }
    }
}

/// What every input runs on: the plan's finest level, its grid and the beam.
struct Setup<'s> {
    scene: &'s Scene,
    level: &'s FdLevel,
    grid: Grid,
    /// The grid's z nodes (the moment's and the elastica's table).
    zs: Vec<f64>,
    beam: Beam,
}

/// The comparison of φ at the output time of largest |V_I| (scene input only).
struct PeakGap {
    t_peak: f64,
    /// max |φ_FD − φ_model| / (|V_I|/2).
    error: f64,
    phi_fd: Array3<f64>,
    phi_model: Array3<f64>,
}

/// One input's run: its tip rows, the charge drift, and for the scene's
/// input the field comparison.
struct InputRun {
    name: String,
    rows: Vec<TipRow>,
    /// max over the output times of |Σ V ψ| / Σ V |ψ|.
    drift: f64,
    peak: Option<PeakGap>,
    /// Linear solves and the iterations summed over them (`RunStats`).
    solves: (usize, usize),
}

/// Runs the physical family, once per input (`fd.inputs`, default the
/// scene's): compute, checks, plot.
pub(super) fn run(ctx: &mut Ctx, scene_model: &Model) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    // The plan built at load: the finest level only.
    let Some(level) = s.fd_levels.last() else {
        return Ok(());
    };
    if fd.t_end == 0.0 {
        // Nothing to integrate: the field at t = 0 is the start state.
        return Ok(());
    }
    let grid = Grid::new(p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let inputs = if fd.inputs.is_empty() {
        vec![s.input]
    } else {
        fd.inputs.clone()
    };
    let beam = Beam::from_params(p, s.beam.inertia)?;
    let zs = grid.z.nodes().to_vec();
    let setup = Setup {
        scene: s,
        level,
        grid,
        zs,
        beam,
    };
    let mut runs = Vec::with_capacity(inputs.len());
    for (which, input) in inputs.iter().enumerate() {
        let model = if which == 0 && *input == s.input {
            scene_model.clone()
        } else {
            Model::new(p, *input, s.model)?
        };
        runs.push(run_input(ctx, &setup, &model, input, which == 0)?);
    }
    emit_checks(ctx, &setup, &runs);
    plot(ctx, &setup, &runs)?;
    let rows: Vec<&TipRow> = runs.iter().flat_map(|r| &r.rows).collect();
    ctx.series("fd", "tip_fd_vs_model", &rows)
}

/// The boundary family of `fd.side_faces` and `fd.electrode` for `input`.
fn family<'m>(s: &Scene, input: &VoltageInput, model: &'m Model) -> BoundaryFamily<'m> {
    let p = &s.params;
    let fd = &s.fd;
    match fd.side_faces {
        // The model's trace on all six faces (electrode = model, checked at load).
        FdSideFaces::Model => BoundaryFamily::PhysicalTraces { field: model },
        FdSideFaces::Insulating => BoundaryFamily::Physical {
            input: *input,
            electrodes: match fd.electrode {
                // a_L constant (checked at load).
                FdElectrode::Linear => ElectrodeProfile::Linear {
                    a_l: p.a_l.at(input.peak()),
                },
                FdElectrode::Uniform => ElectrodeProfile::Uniform,
                // The trace of `model` (its own input, U2 included) is held.
                FdElectrode::Model => ElectrodeProfile::Model {
                    reading: s.model.z_factor,
                    volts: input.peak(),
                },
            },
            electrode_field: Some(model),
        },
    }
}

/// One input: the FD run, its smallest C⁺, for the scene's input (`first`)
/// the field comparison and the FD probes, and the tips of both moments at
/// every output time.
fn run_input(
    ctx: &mut Ctx,
    setup: &Setup,
    model: &Model,
    input: &VoltageInput,
    first: bool,
) -> Result<InputRun> {
    let s = setup.scene;
    let p = &s.params;
    let grid = &setup.grid;
    let family = family(s, input, model);
    let sol = integrate_cancellable(
        grid,
        p,
        family,
        &setup.level.options,
        &crate::interrupt::requested,
    )?;
    let name = input.kind_name().to_string();
    record_c_plus(ctx, grid, &sol, p, "fd");
    let peak = if first {
        let peak = peak_gap(setup, model, input, &sol)?;
        // FD probe values of the scene's input (the probe times are output times).
        fd_probes(ctx, grid, &sol, model)?;
        Some(peak)
    } else {
        None
    };
    let zs = &setup.zs;
    let mut rows = Vec::with_capacity(sol.times.len());
    let mut drift: f64 = 0.0;
    for (n, &t) in sol.times.iter().enumerate() {
        let (q, a) = diagnostics::psi_volume_integrals(grid, &sol.psi[n]);
        if a > 0.0 {
            drift = drift.max(q.abs() / a);
        }
        // The scene's coupling (default the paper's Eq 39).
        let m_fd = fd_moments(p, grid, &sol.psi[n], s.coupling)?;
        let m_model = model_moments(model, s.coupling, zs, t)?;
        let tip_fd = tip(ctx, &setup.beam, zs, m_fd, "fd", t);
        let tip_model = tip(ctx, &setup.beam, zs, m_model, "model", t);
        rows.push(TipRow {
            input: name.clone(),
            t,
            v: input.at(t),
            charge: q,
            tip_fd,
            tip_model,
        });
    }
    Ok(InputRun {
        name,
        rows,
        drift,
        peak,
        solves: (sol.stats.linear_solves, sol.stats.linear_iterations),
    })
}

/// φ_FD against φ_model at the output time of largest |V_I| (the field
/// vanishes with V_I).
fn peak_gap(setup: &Setup, model: &Model, input: &VoltageInput, sol: &Solution) -> Result<PeakGap> {
    let grid = &setup.grid;
    let peak = (0..sol.times.len())
        .max_by(|&a, &b| {
            input
                .at(sol.times[a])
                .abs()
                .total_cmp(&input.at(sol.times[b]).abs())
        })
        .unwrap_or(0);
    let t_peak = sol.times[peak];
    let phi_model = model.grid(grid.x.nodes(), grid.y.nodes(), &setup.zs, t_peak, false)?;
    let scale = (0.5 * input.at(t_peak).abs()).max(f64::MIN_POSITIVE);
    let err = sol.phi[peak]
        .iter()
        .zip(phi_model.iter())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(PeakGap {
        t_peak,
        error: err / scale,
        phi_fd: sol.phi[peak].clone(),
        phi_model,
    })
}

/// The field error of the scene's input, each input's tip gap, the charge drift.
fn emit_checks(ctx: &mut Ctx, setup: &Setup, runs: &[InputRun]) {
    let cells = setup.level.cells;
    for r in runs {
        let name = &r.name;
        if let Some(pk) = &r.peak {
            ctx.check(
                "fd_model_error_max",
                pk.error,
                format!("max |φ_FD − φ_model| / (|V_I|/2) at t = {} s (largest |V_I| among the outputs, {name} input), physical family on {}×{}×{} cells", pk.t_peak, cells[0], cells[1], cells[2]),
            );
        }
        let gap = r
            .rows
            .iter()
            .filter_map(|r| Some((r.tip_fd? - r.tip_model?).abs()))
            .fold(0.0f64, f64::max);
        let peak = r
            .rows
            .iter()
            .filter_map(|r| r.tip_model)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        ctx.check(
            &format!("fd_tip_gap_{name}"),
            gap / peak.max(f64::MIN_POSITIVE),
            "max over time of |tip(FD moment) − tip(model moment)| / peak |tip(model moment)|",
        );
    }
    if setup.scene.fd.side_faces == FdSideFaces::Model {
        // The traced family's Schur-complement CG: one solve per stage.
        let per_stage = runs
            .iter()
            .filter(|r| r.solves.0 > 0)
            .map(|r| r.solves.1 as f64 / r.solves.0 as f64)
            .fold(0.0f64, f64::max);
        ctx.check(
            "fd_traced_cg_iterations_per_stage",
            per_stage,
            "CG iterations per stage on the Schur complement of the traced family (x-line – separable – x-line preconditioner; mean over the run's stages, max over inputs)",
        );
    }
    let drift = runs.iter().map(|r| r.drift).fold(0.0f64, f64::max);
    ctx.check("fd_charge_drift", drift, "max over inputs and output times of |Σ V ψ| / Σ V |ψ| (blocking electrodes conserve the total charge)");
}

/// The error maps of the scene's input and `tip_fd_vs_model.png`.
fn plot(ctx: &mut Ctx, setup: &Setup, runs: &[InputRun]) -> Result<()> {
    let s = setup.scene;
    for pk in runs.iter().filter_map(|r| r.peak.as_ref()) {
        fd_error_maps(
            ctx,
            &setup.grid,
            &pk.phi_fd,
            &pk.phi_model,
            "physical",
            "model",
        )?;
    }
    let mut series = Vec::with_capacity(2 * runs.len());
    for r in runs {
        let name = &r.name;
        let tt: Vec<f64> = r.rows.iter().map(|r| r.t).collect();
        series.push(LineSeries::new(
            format!("{name}: FD moment (Eq 51 on ψ_FD, {})", s.coupling.name()),
            tt.clone(),
            r.rows
                .iter()
                .map(|r| r.tip_fd.unwrap_or(f64::NAN))
                .collect(),
        ));
        let mut m = LineSeries::new(
            format!("{name}: model moment (Eq 51, {})", s.coupling.name()),
            tt,
            r.rows
                .iter()
                .map(|r| r.tip_model.unwrap_or(f64::NAN))
                .collect(),
        );
        m.dashed = true;
        series.push(m);
    }
    let spec = LinesSpec {
        title: format!(
            "Tip deflection from the physical FD field vs the model ({})",
            s.beam.coordinate.name()
        ),
        x_label: "t [s]".into(),
        y_label: "tip deflection x(L) [m]".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot("tip_fd_vs_model.png");
    lines(&path, &spec)
}
