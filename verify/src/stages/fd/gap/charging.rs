//! The physical family's double-layer charging time, measured two ways on
//! the scene's x axis (step-run relaxation fit, slowest eigenvalue) and
//! against the exact engine.

use crate::error::Result;
use crate::stages::{Ctx, Scene};
use ipmc3d::exact::{ElectrodeProfile as ExactProfile, ExactSolution, ModeCounts};
use ipmc3d::fd::diagnostics::electrode_charge_density;
use ipmc3d::fd::frequency::{slowest_pole_1d, ChargingPole};
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::fit::decay_time_backward_euler;
use ipmc3d::mesh::{Grid, Side};
use ipmc3d::signal::VoltageInput;

/// Step of the relaxation run [s].
const DT: f64 = 1.0 / 256.0;
/// First and last step of the relaxation fit: t = 0.1–0.6 s, the fast modes
/// gone, e^{-3.4} of the step left.
const FIT_STEPS: (usize, usize) = (26, 154);

/// The three measurements of the charging time.
pub(super) struct ChargingTime {
    /// τ from the electrode-charge relaxation after a 1 V step [s].
    pub(super) tau_fit: f64,
    /// The slowest eigenvalue of the discrete 1D operator.
    pub(super) pole: ChargingPole,
    /// τ of the exact dispersion relation's slowest pole [s].
    pub(super) tau_exact: f64,
}

/// Measures the charging time on the x axis of `grid` (3 × 3 cells across y, z).
pub(super) fn measure(s: &Scene, grid: &Grid) -> Result<ChargingTime> {
    let p = &s.params;
    let fd = &s.fd;
    let g1 = Grid::new(
        p,
        [grid.x.cells(), 3, 3],
        [fd.spacing.x, fd.spacing.y, fd.spacing.z],
    )?;
    let (a, b) = FIT_STEPS;
    let sol = integrate(
        &g1,
        p,
        BoundaryFamily::Physical {
            input: VoltageInput::Step {
                value: 1.0,
                t0: 0.0,
            },
            electrodes: ElectrodeProfile::Uniform,
            electrode_field: None,
        },
        &RunOptions::new(
            Scheme::BackwardEuler,
            DT,
            (a..=b).map(|n| n as f64 * DT).collect(),
        ),
    )?;
    let q = sol
        .phi
        .iter()
        .zip(&sol.psi)
        .map(|(phi, psi)| {
            Ok(electrode_charge_density(&g1, phi, psi, p.kappa_e, Side::High)?[[1, 1]])
        })
        .collect::<Result<Vec<f64>>>()?;
    let tau_fit = decay_time_backward_euler(&q, DT)?;
    let pole = slowest_pole_1d(&grid.x, p)?;
    let tau_exact = ExactSolution::new(p, ExactProfile::Uniform, ModeCounts { ny: 1, nz: 1 })?
        .charging_time(0.0)?
        .tau;
    Ok(ChargingTime {
        tau_fit,
        pole,
        tau_exact,
    })
}

/// The charging-time checks: each measurement, and how they agree.
pub(super) fn emit_checks(ctx: &mut Ctx, c: &ChargingTime) {
    let (a, b) = FIT_STEPS;
    let (tau_fit, tau_eig, exact) = (c.tau_fit, c.pole.tau, c.tau_exact);
    ctx.check(
        "fd_rc_time_s",
        tau_fit,
        format!("double-layer charging time [s] of the physical family: electrode-charge relaxation after a 1 V step (backward Euler, dt = {DT} s, exact inversion of its step factor; fit over t = {}–{} s) on the scene's x axis", a as f64 * DT, b as f64 * DT),
    );
    ctx.check(
        "fd_rc_time_eig_s",
        tau_eig,
        format!("the same from the slowest eigenvalue of the discrete 1D operator (shifted inverse iteration, {} iterations)", c.pole.iterations),
    );
    ctx.check(
        "fd_rc_time_methods_rel",
        (tau_fit - tau_eig).abs() / tau_eig,
        "|τ_fit − τ_eig|/τ_eig: the two measurements of the same discrete eigenvalue",
    );
    ctx.check(
        "fd_rc_time_vs_exact_rel",
        (tau_eig - exact).abs() / exact,
        format!("|τ_eig − τ_exact|/τ_exact, τ_exact = {exact} s (ipmc3d::exact charging_time: slowest pole of the exact dispersion relation): the x grid's discretisation error"),
    );
}
