//! The runs behind the gap decomposition's rows: the fit window, the
//! model's tip, the quasi-static FD rows (grid, side faces) and the FD runs
//! in time (dynamics, uniform, linear). Numbers only: no checks, no plots.

use ndarray::Array3;

use super::super::physical::{fd_moment, tip};
use super::super::plan::FdLevel;
use crate::error::Result;
use crate::stages::{Ctx, Scene};
use ipmc3d::beam::Beam;
use ipmc3d::fd::{
    integrate, steady_state_traces, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme,
};
use ipmc3d::field::{Field, Point};
use ipmc3d::fit::{fit_sinusoid, Sinusoid};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;
use ipmc3d::signal::VoltageInput;

/// The fit window: the whole periods of the sine input after the first,
/// sampled about 64 times a period on the FD's steps.
pub(super) struct Window {
    /// Amplitude V of the sine input [V].
    pub(super) amplitude: f64,
    /// Frequency of the sine input [Hz].
    pub(super) frequency: f64,
    /// Whole periods in the window.
    pub(super) periods: f64,
    /// Start of the window [s].
    pub(super) t_a: f64,
    /// The output times of every row [s].
    pub(super) times: Vec<f64>,
}

impl Window {
    /// The window of the scene's sine input and `fd.dt`, or `None` for
    /// another input (refused at load).
    fn new(s: &Scene) -> Option<Window> {
        let VoltageInput::Sine {
            amplitude,
            frequency,
            ..
        } = s.input
        else {
            return None;
        };
        let fd = &s.fd;
        let dt = fd.dt;
        let period = 1.0 / frequency;
        let n_end = (fd.t_end / dt).round() as usize;
        let periods = ((fd.t_end / period) * (1.0 + 1e-12)).floor() - 1.0;
        let t_a = fd.t_end - periods * period;
        let n_a = (t_a / dt - 1e-9).ceil() as usize;
        let stride = ((period / dt) / 64.0).floor().max(1.0) as usize;
        let times = (n_a..=n_end)
            .filter(|n| (n - n_a) % stride == 0)
            .map(|n| n as f64 * dt)
            .collect();
        Some(Window {
            amplitude,
            frequency,
            periods,
            t_a,
            times,
        })
    }
}

/// What every row runs on: the plan's finest level, its grid and the beam.
pub(super) struct Setup<'s> {
    pub(super) scene: &'s Scene,
    pub(super) level: &'s FdLevel,
    pub(super) grid: Grid,
    /// The grid's z nodes (the moment's and the elastica's table).
    pub(super) zs: Vec<f64>,
    pub(super) beam: Beam,
    pub(super) window: Window,
    /// The model under the constant input V0 = amplitude: the quasi-static
    /// rows' electrode data and the estimate's trace.
    pub(super) model_c: Model,
}

impl<'s> Setup<'s> {
    /// The set-up of the scene, or `None` without a level or a sine input.
    pub(super) fn new(s: &'s Scene) -> Result<Option<Setup<'s>>> {
        let p = &s.params;
        let fd = &s.fd;
        let Some(level) = s.fd_levels.last() else {
            return Ok(None);
        };
        let Some(window) = Window::new(s) else {
            return Ok(None);
        };
        if s.input.at(0.0) != 0.0 {
            return Err(ipmc3d::Error::invalid(
                "input.phase",
                s.input.at(0.0),
                "V_I(0) = 0 for the start-state row of the gap decomposition",
            )
            .into());
        }
        let grid = Grid::new(p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
        let zs = grid.z.nodes().to_vec();
        let beam = Beam::from_params(p, s.beam.inertia)?;
        let v0 = window.amplitude;
        let model_c = Model::new(p, VoltageInput::Constant { value: v0 }, s.model)?;
        Ok(Some(Setup {
            scene: s,
            level,
            grid,
            zs,
            beam,
            window,
            model_c,
        }))
    }

    /// The elastica tip of each moment table at the window's times (0 where
    /// the elastica refused, the reason recorded under `what`).
    fn tips(&self, ctx: &mut Ctx, m: Vec<Vec<f64>>, what: &str) -> Vec<f64> {
        m.into_iter()
            .zip(&self.window.times)
            .map(|(m, &t)| tip(ctx, &self.beam, &self.zs, m, what, t).unwrap_or(0.0))
            .collect()
    }
}

/// A row's field and tip at the window's output times.
pub(super) struct Trace {
    pub(super) phi: Vec<Array3<f64>>,
    pub(super) tip: Vec<f64>,
    /// The x-even part of ψ over its size: max|ψ(x) + ψ(−x)|/max|ψ| over the
    /// nodes and times (0 for a quasi-static row: not measured).
    pub(super) psi_even_rel: f64,
    /// The (y, z) variation of ψ over its size: max|ψ(x, y, z) − ψ(x, 0, 0)|/max|ψ|.
    pub(super) psi_yz_rel: f64,
}

/// (max|ψ(x) + ψ(−x)|, max|ψ(x, y, z) − ψ(x, 0, 0)|) over max|ψ| of the fields.
fn symmetry(psi: &[Array3<f64>]) -> (f64, f64) {
    let (mut even, mut yz, mut size) = (0.0f64, 0.0f64, 0.0f64);
    for f in psi {
        let n = f.dim().0 - 1;
        for ((i, j, k), &v) in f.indexed_iter() {
            even = even.max((v + f[[n - i, j, k]]).abs());
            yz = yz.max((v - f[[i, 0, 0]]).abs());
            size = size.max(v.abs());
        }
    }
    let size = size.max(f64::MIN_POSITIVE);
    (even / size, yz / size)
}

/// The runs of every row of the chain (the `start_state` row runs nothing).
pub(super) struct Traces {
    pub(super) model: Trace,
    /// The sinusoid fit of the model's tip (the reference of every ratio and lag).
    pub(super) model_fit: Sinusoid,
    pub(super) grid: Trace,
    pub(super) side_faces: Trace,
    pub(super) dynamics: Trace,
    pub(super) uniform: Trace,
    pub(super) linear: Trace,
    /// The `uniform` row again with half the step (the cause of its residual tip).
    pub(super) uniform_half_dt: Trace,
    /// The quasi-static FD with the `linear` row's electrode data: the
    /// electrode change applied before the charging (order dependence of
    /// the additive shares).
    pub(super) linear_quasi_static: Trace,
}

impl Traces {
    /// Runs every row on `setup` (the closed form `model` is the reference).
    pub(super) fn compute(ctx: &mut Ctx, setup: &Setup, model: &Model) -> Result<Traces> {
        let (model_trace, model_fit) = model_row(ctx, setup, model)?;
        check_trace_scales(setup, model)?;
        let side_steady = side_faces_steady(setup, model_electrodes(setup))?;
        let grid_steady = grid_steady(setup)?;
        let grid = quasi_static(ctx, setup, model, grid_steady, "fd_grid")?;
        let side_faces = quasi_static(ctx, setup, model, side_steady, "fd_side_faces")?;
        let a_l = setup.scene.params.a_l.at(setup.window.amplitude);
        let lin_e = ElectrodeProfile::Linear { a_l };
        let lin_steady = side_faces_steady(setup, lin_e)?;
        let linear_quasi_static = quasi_static(ctx, setup, model, lin_steady, "fd_linear_qs")?;
        let dynamics = in_time(ctx, setup, model, model_electrodes(setup), "fd_model", 1.0)?;
        let uniform = in_time(
            ctx,
            setup,
            model,
            ElectrodeProfile::Uniform,
            "fd_uniform",
            1.0,
        )?;
        let uniform_half_dt = in_time(
            ctx,
            setup,
            model,
            ElectrodeProfile::Uniform,
            "fd_uniform_dt2",
            0.5,
        )?;
        let linear = in_time(ctx, setup, model, lin_e, "fd_linear", 1.0)?;
        Ok(Traces {
            model: model_trace,
            model_fit,
            grid,
            side_faces,
            dynamics,
            uniform,
            linear,
            uniform_half_dt,
            linear_quasi_static,
        })
    }
}

/// Row `model`: the closed form's field, its moment (Eq 51) and tip, and
/// the tip's sinusoid fit.
fn model_row(ctx: &mut Ctx, setup: &Setup, model: &Model) -> Result<(Trace, Sinusoid)> {
    let g = &setup.grid;
    let times = &setup.window.times;
    let mut phi = Vec::with_capacity(times.len());
    let mut m = Vec::with_capacity(times.len());
    for &t in times {
        phi.push(model.grid(g.x.nodes(), g.y.nodes(), &setup.zs, t, false)?);
        m.push(
            setup
                .zs
                .iter()
                .map(|&z| model.moment_separable(z, t))
                .collect::<ipmc3d::Result<Vec<f64>>>()?,
        );
    }
    let tip = setup.tips(ctx, m, "model");
    let fit = fit_sinusoid(times, &tip, setup.window.frequency)?;
    let tr = Trace {
        phi,
        tip,
        psi_even_rel: 0.0,
        psi_yz_rel: 0.0,
    };
    Ok((tr, fit))
}

/// The quasi-static rows scale one steady state with V_I(t)/V0: refused
/// unless the model's trace is ∝ V_I (λ = 0, constant a_L).
fn check_trace_scales(setup: &Setup, model: &Model) -> Result<()> {
    let s = setup.scene;
    let p = &s.params;
    let times = &setup.window.times;
    let (y0, z3) = (setup.grid.y.nodes()[0], setup.zs[setup.zs.len() / 3]);
    let t_probe = times[times.len() / 3];
    let (pa, pb) = (
        model.phi(Point::new(p.h, y0, z3, t_probe))?,
        setup.model_c.phi(Point::new(p.h, y0, z3, 0.0))?,
    );
    let scale = s.input.at(t_probe) / setup.window.amplitude;
    if (pa - scale * pb).abs() > 1e-9 * pb.abs() {
        return Err(ipmc3d::Error::invalid(
            "fd.gap_decomposition",
            format!("trace {pa:e} vs {:e}", scale * pb),
            "a model trace proportional to V_I(t) (λ = 0, constant a_L) for the quasi-static row",
        )
        .into());
    }
    Ok(())
}

/// The model's trace as electrode data (held through the field, `electrode_field`).
fn model_electrodes(setup: &Setup) -> ElectrodeProfile {
    ElectrodeProfile::Model {
        reading: setup.scene.model.z_factor,
        volts: setup.window.amplitude,
    }
}

/// A steady state (φ, ψ) at V0.
type Steady = (Array3<f64>, Array3<f64>);

/// Row `side_faces`' steady state: the physical family with the electrode
/// data `e` at V0 (the model's trace for that row) and insulating side faces.
fn side_faces_steady(setup: &Setup, e: ElectrodeProfile) -> Result<Steady> {
    let v0 = setup.window.amplitude;
    let mut sol = integrate(
        &setup.grid,
        &setup.scene.params,
        BoundaryFamily::Physical {
            input: VoltageInput::Constant { value: v0 },
            electrodes: e,
            electrode_field: Some(&setup.model_c),
        },
        // Backward Euler with dt = 0.5 s ≈ 3.4τ: each step leaves 1/(1 + dt/τ)
        // ≈ 0.23 of the slowest mode; after 40 steps the steady state to
        // round-off. (A much larger dt conditions the stage badly: dt = 1e3 s
        // left ~1e-7 of non-odd noise in ψ, which the x-term of σ, ~aL ≈ 1e6
        // times the z-term, turned into a 10 % tip error.)
        &RunOptions::new(Scheme::BackwardEuler, 0.5, vec![20.0])
            .with_solver(setup.level.options.solver),
    )?;
    Ok((sol.phi.swap_remove(0), sol.psi.swap_remove(0)))
}

/// Row `grid`'s steady state: the model's trace on all six faces (the FD of
/// the model's own problem), solved directly: by time stepping the face
/// nodes, where φ is held, relax by diffusion alone (~2e5 s on this grid;
/// `ipmc3d::fd::steady_state_traces`).
fn grid_steady(setup: &Setup) -> Result<Steady> {
    Ok(steady_state_traces(
        &setup.grid,
        &setup.scene.params,
        &setup.model_c,
        0.0,
    )?)
}

/// A quasi-static row: the steady state at V0 scaled by V_I(t)/V0 at the
/// window's times, its FD moment likewise, and the tips.
fn quasi_static(
    ctx: &mut Ctx,
    setup: &Setup,
    model: &Model,
    (phi, psi): Steady,
    what: &str,
) -> Result<Trace> {
    let s = setup.scene;
    let v0 = setup.window.amplitude;
    let times = &setup.window.times;
    let m_steady = fd_moment(model, &setup.grid, &psi)?;
    let phi = times.iter().map(|&t| &phi * (s.input.at(t) / v0)).collect();
    let m: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| m_steady.iter().map(|m| m * s.input.at(t) / v0).collect())
        .collect();
    let tip = setup.tips(ctx, m, what);
    Ok(Trace {
        phi,
        tip,
        psi_even_rel: 0.0,
        psi_yz_rel: 0.0,
    })
}

/// A row run in time: the physical family under the scene's input with
/// electrode data `e` and the level's step times `dt_scale`, its FD moment
/// and tips at the window's times.
fn in_time(
    ctx: &mut Ctx,
    setup: &Setup,
    model: &Model,
    e: ElectrodeProfile,
    what: &str,
    dt_scale: f64,
) -> Result<Trace> {
    let s = setup.scene;
    let level = &setup.level.options;
    let opts = RunOptions {
        output_times: setup.window.times.clone(),
        dt: level.dt * dt_scale,
        ..level.clone()
    };
    let sol = integrate(
        &setup.grid,
        &s.params,
        BoundaryFamily::Physical {
            input: s.input,
            electrodes: e,
            electrode_field: Some(model),
        },
        &opts,
    )?;
    let m = sol
        .psi
        .iter()
        .map(|psi| fd_moment(model, &setup.grid, psi))
        .collect::<Result<Vec<_>>>()?;
    let tip = setup.tips(ctx, m, what);
    let (psi_even_rel, psi_yz_rel) = symmetry(&sol.psi);
    Ok(Trace {
        phi: sol.phi,
        tip,
        psi_even_rel,
        psi_yz_rel,
    })
}
