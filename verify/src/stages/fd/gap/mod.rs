//! The model–FD gap taken apart: a chain of comparisons from the
//! closed form to the physical FD family, each step changing one thing.
//!
//! ```text
//! model           the closed form φ_model, its moment (Eq 51) and tip (reference)
//! grid            + the FD of the model's own problem on the grid, no charging: the FD
//!                   steady state with the model's trace on all six faces at V0 = amplitude
//!                   (`BoundaryFamily::PhysicalTraces`), scaled by V_I(t)/V0 (the trace is
//!                   ∝ V_I for a constant a_L and λ = 0)
//! side_faces      + insulating side faces (∂nφ = 0 on y = 0, W, z = 0, L; the model's
//!                   trace on the electrodes only): the physical family's steady state
//! dynamics        + the double-layer charging: the FD run in time with the same electrode data
//! start_state     + the FD's consistent start instead of the model's state at t = 0
//!                   (identical, φ = ψ = 0, when V_I(0) = 0: nothing to run)
//! uniform         electrode data: the model's trace → ±V_I/2
//! linear          electrode data: ±V_I/2 → ±V_I/2·A(z) (table1-physical's configuration)
//! ```
//!
//! Per row: `phi_diff_max` = max over the fit window and the nodes of
//! |φ_row − φ_model|/(V/2) (V the amplitude), `phi_step_max` the same for
//! |φ_row − φ_previous row|, and a least-squares sinusoid fit of the tip
//! series over the whole periods after the first (`ipmc3d::fit`): amplitude
//! over the model's, phase lag behind the model's.
//!
//! Shares. The *direct path* is the chain without the `uniform` detour
//! (model → grid → side_faces → dynamics → start_state → linear: the
//! electrode data changed once, model trace → A(z)); `uniform` is reported
//! but is on no path.
//! - `log_share_amplitude` = ln(r_step/r_prev)/ln(r_final) on the direct
//!   path: the factors multiply to r_final exactly, so the log shares sum to
//!   1 in any order of the steps (an order changes a step's factor only as
//!   far as the steps do not commute: `fd_gap_log_share_dynamics_order_diff`
//!   measures the charging's share both ways);
//! - `share_amplitude` = Δratio/(r_final − 1) along the chain as listed: an
//!   additive share that depends on the order of the rows (the charging
//!   applied after the electrode change has about half the share:
//!   `fd_gap_share_amplitude_dynamics_electrodes_first`); kept with that caveat;
//! - `share_phi` = phi_step/Σ phi_step on the direct path (the `linear` row's
//!   step measured from `start_state`, `phi_step_direct`): shares of the
//!   path's length in the max norm, which exceeds the net phi_diff of the
//!   `linear` row (triangle inequality), not of the net;
//! - `share_phase` = Δlag/lag_final.
//!
//! The rows `nonlinear` and `nonlinear_double_layer` ([`nonlinear`]) follow
//! the chain: the 3D nonlinear PNP against the linear FD, each difference
//! from the `linear` row named in the row.
//!
//! Linear-beam estimate. With the Eq (39) coupling the x and y terms of σ
//! integrate to 0 (ψ odd in x, Y symmetric), so M(z) ∝ ∂zĒ(z) with
//! Ē(z) = (1/W)∫E(y, z) dy (every profile has the same layer shape across x
//! to q²/a² ≈ 1e-13), and the small-deflection tip ∫₀ᴸ(L − z)M dz/(YI) is
//! ∝ P(E) = ∫₀ᴸ (Ē(z) − Ē(0)) dz. The charging multiplies the layer charge
//! by 1/(1 + iωτ). Predicted: ratio = |P(E)/P(E_model)|/√(1 + (ωτ)²),
//! lag = atan(ωτ), τ the FD's own charging time (slowest eigenvalue).
//!
//! The charging time is measured two ways: the relaxation of the electrode
//! charge after a step (backward Euler, whose step error is inverted
//! exactly: `ipmc3d::fit::decay_time_backward_euler`) and the slowest
//! eigenvalue of the discrete operator (`ipmc3d::fd::frequency::slowest_pole_1d`),
//! both on the scene's x axis, against `ipmc3d::exact` (`charging_time`).
//!
//! The stage runs [`runs`] (the numbers of every row), [`charging`] and
//! [`estimate`], then builds the rows and their shares, emits the checks and
//! plots the tips.

mod charging;
pub(super) mod config;
mod estimate;
mod nonlinear;
mod runs;

use ndarray::Array3;
use serde::Serialize;

use super::config::FdElectrode;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::Ctx;
use estimate::Estimate;
use ipmc3d::fit::{fit_sinusoid, phase_lag_deg, Sinusoid};
use ipmc3d::model::potential::Model;
use runs::{Setup, Trace, Traces, Window};

/// One row of the chain (report key `gap_decomposition`).
#[derive(Serialize)]
struct GapRow {
    step: String,
    changed: String,
    phi_diff_max: f64,
    phi_step_max: f64,
    /// The step on the direct path (`linear` from `start_state`; None for `uniform`).
    phi_step_direct: Option<f64>,
    share_phi: Option<f64>,
    tip_amplitude_ratio: f64,
    tip_amplitude_ratio_predicted: f64,
    /// Order-dependent additive share (module doc).
    share_amplitude: f64,
    /// ln(r_step/r_prev)/ln(r_final) on the direct path (None for `uniform`).
    log_share_amplitude: Option<f64>,
    tip_phase_lag_deg: Option<f64>,
    tip_phase_lag_deg_predicted: Option<f64>,
    share_phase: Option<f64>,
}

/// A row of the report key: the chain's or a nonlinear one.
#[derive(Serialize)]
#[serde(untagged)]
enum AnyRow<'r> {
    Chain(&'r GapRow),
    Nonlinear(&'r nonlinear::NonlinearRow),
}

/// Below this FD/model tip amplitude ratio the FD tip is taken as zero and
/// its phase undefined. With uniform electrodes Eq (39) bends the strip
/// only through the x-even part of ψ (the r_M term h(ψ(h) + ψ(−h)) − ∫ψ dx
/// of each column; the z-term needs ∂zĒ ≠ 0): the residual tip is measured
/// against that even part, the (y, z) variation and a halved step
/// (`fd_gap_uniform_*`).
const ZERO_TIP: f64 = 1e-3;

/// Runs the chain on the finest level of the plan, then the charging time:
/// compute, checks, plot.
pub(super) fn run(ctx: &mut Ctx, model: &Model) -> Result<()> {
    let Some(setup) = Setup::new(ctx.scene)? else {
        return Ok(());
    };
    let traces = Traces::compute(ctx, &setup, model)?;
    let tau = charging::measure(setup.scene, &setup.grid)?;
    let estimate = Estimate::new(&setup, tau.pole.tau)?;
    let rows = chain_rows(&setup.window, &traces, &estimate)?;
    let nl_rows = nonlinear::rows(&setup)?;
    charging::emit_checks(ctx, &tau);
    estimate.emit_check(ctx);
    emit_checks(ctx, &rows, &setup.window, &estimate);
    emit_arithmetic_checks(ctx, &rows, &traces, &setup.window, &estimate)?;
    nonlinear::emit_checks(ctx, &nl_rows, &setup.beam);
    plot(ctx, &setup.window, &traces)?;
    let all: Vec<AnyRow> = (rows.iter().map(AnyRow::Chain))
        .chain(nl_rows.iter().map(AnyRow::Nonlinear))
        .collect();
    ctx.report.set_gap_decomposition(&all)?;
    Ok(())
}

/// One step of the chain: what it changes, its run (none for a step that
/// changes nothing the FD sees) and the linear-beam estimate after it.
struct Link<'t> {
    step: &'static str,
    changed: &'static str,
    trace: Option<&'t Trace>,
    predicted_ratio: f64,
    predicted_lag: Option<f64>,
}

/// The steps after the model, in order.
fn chain<'t>(traces: &'t Traces, est: &Estimate) -> [Link<'t>; 6] {
    let (dyn_amp, dyn_lag) = (est.dyn_amp, est.dyn_lag);
    [
        Link {
            step: "grid",
            changed: "closed form → the FD of the model's own problem on the grid, no charging: the FD steady state with the model's trace φ_model on all six faces (ions blocking), scaled by V_I(t)",
            trace: Some(&traces.grid),
            predicted_ratio: 1.0,
            predicted_lag: Some(0.0),
        },
        Link {
            step: "side_faces",
            changed: "side faces y = 0, W, z = 0, L: the model's trace → insulating (∂nφ = 0; the model's trace on the electrodes only): the physical family's steady state, scaled by V_I(t)",
            trace: Some(&traces.side_faces),
            predicted_ratio: 1.0,
            predicted_lag: Some(0.0),
        },
        Link {
            step: "dynamics",
            changed: "+ the double-layer charging (the FD run in time, same electrode data); the closed form has none",
            trace: Some(&traces.dynamics),
            predicted_ratio: dyn_amp,
            predicted_lag: Some(dyn_lag),
        },
        Link {
            step: "start_state",
            changed: "the FD's consistent start (ψ = 0, Laplace φ) instead of the model's state at t = 0: identical (φ = ψ = 0) because V_I(0) = 0",
            trace: None,
            predicted_ratio: dyn_amp,
            predicted_lag: Some(dyn_lag),
        },
        Link {
            step: "uniform",
            changed: "electrode data: the model's trace ±V_I/2·Y(y)Z(z) → ±V_I/2",
            trace: Some(&traces.uniform),
            predicted_ratio: 0.0,
            predicted_lag: None,
        },
        Link {
            step: "linear",
            changed: "electrode data: ±V_I/2 → ±V_I/2·A(z), A linear to a_L at z = L (table1-physical's configuration)",
            trace: Some(&traces.linear),
            predicted_ratio: est.ratio(est.p_linear),
            predicted_lag: Some(dyn_lag),
        },
    ]
}

/// max over the times and nodes of |a − b|/(V/2).
fn max_diff(a: &[Array3<f64>], b: &[Array3<f64>], half: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(u, v)| {
            u.iter()
                .zip(v)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        })
        .fold(0.0f64, f64::max)
        / half
}

/// The model's row, one row per step of the chain, and their shares.
fn chain_rows(window: &Window, traces: &Traces, est: &Estimate) -> Result<Vec<GapRow>> {
    let half = 0.5 * window.amplitude;
    let model_phi = &traces.model.phi;
    let model_fit = traces.model_fit;
    let mut rows = vec![GapRow {
        step: "model".into(),
        changed: "reference: the closed form (quasi-static: φ follows V_I(t) at once)".into(),
        phi_diff_max: 0.0,
        phi_step_max: 0.0,
        phi_step_direct: Some(0.0),
        share_phi: Some(0.0),
        tip_amplitude_ratio: 1.0,
        tip_amplitude_ratio_predicted: 1.0,
        share_amplitude: 0.0,
        log_share_amplitude: Some(0.0),
        tip_phase_lag_deg: Some(0.0),
        tip_phase_lag_deg_predicted: Some(0.0),
        share_phase: Some(0.0),
    }];
    let mut prev_phi: &[Array3<f64>] = model_phi;
    // The direct path's previous field (the `uniform` detour skipped).
    let mut prev_direct: &[Array3<f64>] = model_phi;
    let mut prev_fit: Sinusoid = model_fit;
    for st in &chain(traces, est) {
        let detour = st.step == "uniform";
        let (diff, step, direct, fit) = match st.trace {
            Some(tr) => (
                max_diff(&tr.phi, model_phi, half),
                max_diff(&tr.phi, prev_phi, half),
                (!detour).then(|| max_diff(&tr.phi, prev_direct, half)),
                fit_sinusoid(&window.times, &tr.tip, window.frequency)?,
            ),
            None => (
                rows.last().map_or(0.0, |r| r.phi_diff_max),
                0.0,
                Some(0.0),
                prev_fit,
            ),
        };
        let ratio = fit.amplitude / model_fit.amplitude;
        let lag = (ratio > ZERO_TIP).then(|| phase_lag_deg(&model_fit, &fit));
        rows.push(GapRow {
            step: st.step.into(),
            changed: st.changed.into(),
            phi_diff_max: diff,
            phi_step_max: step,
            phi_step_direct: direct,
            share_phi: None,
            tip_amplitude_ratio: ratio,
            tip_amplitude_ratio_predicted: st.predicted_ratio,
            share_amplitude: 0.0,
            log_share_amplitude: None,
            tip_phase_lag_deg: lag,
            tip_phase_lag_deg_predicted: st.predicted_lag,
            share_phase: None,
        });
        if let Some(tr) = st.trace {
            prev_phi = &tr.phi;
            if !detour {
                prev_direct = &tr.phi;
            }
        }
        prev_fit = fit;
    }
    telescope_shares(&mut rows);
    Ok(rows)
}

/// The shares of each step (module doc): direct-path φ and log shares,
/// the additive amplitude share along the chain, the phase share.
fn telescope_shares(rows: &mut [GapRow]) {
    let total_direct: f64 = rows.iter().filter_map(|r| r.phi_step_direct).sum();
    let final_ratio = rows.last().map_or(1.0, |r| r.tip_amplitude_ratio);
    let final_lag = rows.last().and_then(|r| r.tip_phase_lag_deg).unwrap_or(0.0);
    let (mut prev_ratio, mut prev_lag, mut prev_direct) = (1.0, 0.0, 1.0);
    for r in rows.iter_mut().skip(1) {
        r.share_phi = r
            .phi_step_direct
            .map(|d| d / total_direct.max(f64::MIN_POSITIVE));
        if r.phi_step_direct.is_some() {
            r.log_share_amplitude =
                Some((r.tip_amplitude_ratio / prev_direct).ln() / final_ratio.ln());
            prev_direct = r.tip_amplitude_ratio;
        }
        r.share_amplitude = (r.tip_amplitude_ratio - prev_ratio) / (final_ratio - 1.0);
        prev_ratio = r.tip_amplitude_ratio;
        if let Some(l) = r.tip_phase_lag_deg {
            r.share_phase = (final_lag != 0.0).then(|| (l - prev_lag) / final_lag);
            prev_lag = l;
        }
    }
}

/// The row of `step` (every step of the chain has one).
fn row<'r>(rows: &'r [GapRow], step: &str) -> &'r GapRow {
    rows.iter()
        .find(|r| r.step == step)
        .expect("every step of the chain has its row")
}

/// The checks of the rows: the quasi-static tips, every row's φ gap, and
/// the FD tips of the three electrode data.
fn emit_checks(ctx: &mut Ctx, rows: &[GapRow], window: &Window, est: &Estimate) {
    for (step, what) in [
        ("grid", "model trace on all six faces, no charging: the grid and its moment quadrature alone"),
        ("side_faces", "model trace on the electrodes, insulating side faces, no charging: the grid and the side faces"),
    ] {
        let r = row(rows, step);
        ctx.check(
            &format!("fd_gap_tip_ratio_{step}"),
            r.tip_amplitude_ratio,
            format!("tip amplitude of the quasi-static FD ({what}) over the model's"),
        );
        if let Some(l) = r.tip_phase_lag_deg {
            ctx.check(
                &format!("fd_gap_tip_phase_lag_deg_{step}"),
                l,
                format!("phase lag [deg] of the quasi-static FD tip ({what}) behind the model's: 0 up to the fit's round-off (both follow V_I(t) at once)"),
            );
        }
    }
    for r in &rows[1..] {
        ctx.check(
            &format!("fd_gap_phi_diff_max_{}", r.step),
            r.phi_diff_max,
            format!(
                "max over the fit window and nodes of |φ − φ_model|/(V/2) after the step `{}`",
                r.step
            ),
        );
    }
    let (periods, t_a, dyn_lag) = (window.periods, window.t_a, est.dyn_lag);
    for (e, r) in [
        (FdElectrode::Model, row(rows, "dynamics")),
        (FdElectrode::Uniform, row(rows, "uniform")),
        (FdElectrode::Linear, row(rows, "linear")),
    ] {
        let name = e.name();
        ctx.check(
            &format!("fd_tip_amplitude_ratio_{name}"),
            r.tip_amplitude_ratio,
            format!("least-squares sinusoid fit of the FD tip ({name} electrodes) over {periods} whole period(s) after t = {t_a} s, amplitude over the model tip's; linear-beam estimate {:.6}", r.tip_amplitude_ratio_predicted),
        );
        let lag_name = format!("fd_tip_phase_lag_deg_{name}");
        match r.tip_phase_lag_deg {
            Some(l) => ctx.check(
                &lag_name,
                l,
                format!("phase lag [deg] of the FD tip ({name} electrodes) behind the model tip, same fit; estimate atan(ωτ) = {dyn_lag:.6}°"),
            ),
            None => ctx.check_holds(
                &lag_name,
                true,
                format!("undefined: the FD tip with {name} electrodes is taken as zero (amplitude ratio {:e} < {ZERO_TIP:e}): Eq 39 bends a strip with uniform electrodes only through the x-even part of ψ, which the linear problem does not have; the residual is the even part the stage solves leave (`fd_gap_uniform_*`)", r.tip_amplitude_ratio),
            ),
        }
    }
}

/// The arithmetic of the shares and the estimate: the log shares, the
/// order dependence of the additive share, the estimate's factors against
/// the measured ones, and the cause of the uniform row's residual tip.
fn emit_arithmetic_checks(
    ctx: &mut Ctx,
    rows: &[GapRow],
    traces: &Traces,
    window: &Window,
    est: &Estimate,
) -> Result<()> {
    let r = |step: &str| row(rows, step).tip_amplitude_ratio;
    let (side, dynamics, linear) = (r("side_faces"), r("dynamics"), r("linear"));
    for step in ["grid", "side_faces", "dynamics", "linear"] {
        if let Some(v) = row(rows, step).log_share_amplitude {
            ctx.check(
                &format!("fd_gap_log_share_amplitude_{step}"),
                v,
                format!("ln(r_{step}/r_previous)/ln(r_linear) on the direct path (no `uniform` detour): the log shares sum to 1 whatever the order of the steps"),
            );
        }
    }
    // The electrodes first: model trace → A(z) quasi-static, then the charging.
    let fit = |tr: &runs::Trace| fit_sinusoid(&window.times, &tr.tip, window.frequency);
    let lin_qs = fit(&traces.linear_quasi_static)?.amplitude / traces.model_fit.amplitude;
    let additive_first = (linear - lin_qs) / (linear - 1.0);
    ctx.check(
        "fd_gap_share_amplitude_dynamics_electrodes_first",
        additive_first,
        format!("additive share Δratio/(r_linear − 1) of the charging applied after the electrode change (quasi-static FD with A(z): ratio {lin_qs:.6}), against {:.6} in the chain's order: additive shares depend on the order of the rows", row(rows, "dynamics").share_amplitude),
    );
    let ln_t = linear.ln();
    let log_first = (linear / lin_qs).ln() / ln_t;
    let log_chain = (dynamics / side).ln() / ln_t;
    ctx.check(
        "fd_gap_log_share_dynamics_order_diff",
        log_first - log_chain,
        format!("log share of the charging with the electrodes changed first ({log_first:.6}) minus in the chain's order ({log_chain:.6}): log shares telescope in either order; a step's own share moves only as far as the charging factor depends on the electrode data"),
    );
    let estimate = est.ratio(est.p_linear) * side;
    let (charge_m, elec_m) = (dynamics / side, linear / dynamics);
    let (elec_p, charge_p) = (est.p_linear / est.p_model, est.dyn_amp);
    ctx.check(
        "fd_gap_estimate_factor_product",
        estimate,
        format!("P(linear)/P(model) × 1/√(1 + (ωτ)²) × r_side_faces = {elec_p:.6} × {charge_p:.6} × {side:.6}, against the measured r_linear = {linear:.6} = r_side_faces × charging {charge_m:.6} × electrodes {elec_m:.6} (exactly); the difference is the charging factor ({:+.3} %: the FD's charging of the model's trace is not the one-pole 1/√(1 + (ωτ)²) of the 1D operator) and the electrode factor ({:+.3} %: P(E) assumes one layer shape along z and Eq 39's z-term alone)", 100.0 * (charge_m / charge_p - 1.0), 100.0 * (elec_m / elec_p - 1.0)),
    );
    ctx.check(
        "fd_gap_estimate_product_vs_measured_rel",
        linear / estimate - 1.0,
        "r_linear / (the estimate's factor product) − 1 = (charging measured/estimated) × (electrodes measured/estimated) − 1: named in `fd_gap_estimate_factor_product`",
    );
    let (u, u2) = (&traces.uniform, &traces.uniform_half_dt);
    let r_u2 = fit(u2)?.amplitude / traces.model_fit.amplitude;
    ctx.check(
        "fd_gap_uniform_tip_ratio_dt_half",
        r_u2,
        format!("the `uniform` row's residual tip ratio with half the step ({:e} at dt): a ratio that scales with dt² is the time discretisation's", r("uniform")),
    );
    ctx.check(
        "fd_gap_uniform_psi_even_rel",
        u.psi_even_rel,
        format!("max|ψ(x) + ψ(−x)|/max|ψ| of the `uniform` row over the window (dt/2: {:e}; the `linear` row: {:e}): the x-even part of ψ, which alone bends the strip under Eq 39 with uniform electrodes", u2.psi_even_rel, traces.linear.psi_even_rel),
    );
    ctx.check(
        "fd_gap_uniform_psi_even_growth_dt_half",
        u2.psi_even_rel / u.psi_even_rel.max(f64::MIN_POSITIVE),
        "the x-even part of the `uniform` row's ψ with half the step over that at the scene's step: a time-discretisation error would shrink (×1/4 for TR-BDF2); error accumulated over the steps grows with their number (×√2 for independent per-step errors, ×2 for systematic ones)",
    );
    ctx.check(
        "fd_gap_uniform_psi_yz_rel",
        u.psi_yz_rel,
        "max|ψ(x, y, z) − ψ(x, 0, 0)|/max|ψ| of the `uniform` row: its (y, z) variation (the side faces' effect; 0 for a field that is 1D as the data are)",
    );
    Ok(())
}

/// The tip series behind the fits (`gap_decomposition_tips.png`).
fn plot(ctx: &mut Ctx, window: &Window, traces: &Traces) -> Result<()> {
    let times = &window.times;
    let mut series = vec![LineSeries::new(
        "model (closed form)",
        times.clone(),
        traces.model.tip.clone(),
    )];
    for (label, tr) in [
        ("FD quasi-static, model trace on all faces", &traces.grid),
        (
            "FD quasi-static, model trace, insulating sides",
            &traces.side_faces,
        ),
        ("FD, model trace", &traces.dynamics),
        ("FD, uniform", &traces.uniform),
        ("FD, linear A(z)", &traces.linear),
    ] {
        series.push(LineSeries::new(label, times.clone(), tr.tip.clone()));
    }
    let spec = LinesSpec {
        title: "Tip over the fit window: the gap decomposition's rows".into(),
        x_label: "t [s]".into(),
        y_label: "tip deflection x(L) [m]".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot("gap_decomposition_tips.png");
    lines(&path, &spec)?;
    ctx.series("fd", "gap_decomposition_tips", &spec)
}
