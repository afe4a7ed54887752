//! The model–FD gap taken apart (issue 10): a chain of comparisons from the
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
//! over the model's, phase lag behind the model's. Shares are telescoping:
//! share_phi = phi_step/Σ phi_step; share_amplitude = Δratio/(ratio_final − 1);
//! share_phase = Δlag/lag_final (a step can have a negative share or one
//! above 1 — the uniform detour of the electrode steps does).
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

use ndarray::Array3;
use serde::Serialize;

use super::physical::{fd_moment, tip};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::scene::ctx::Ctx;
use crate::scene::schema::FdElectrode;
use ipmc3d::beam::Beam;
use ipmc3d::exact::{ElectrodeProfile as ExactProfile, ExactSolution, ModeCounts};
use ipmc3d::fd::diagnostics::electrode_charge_density;
use ipmc3d::fd::frequency::slowest_pole_1d;
use ipmc3d::fd::{
    integrate, steady_state_traces, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme,
};
use ipmc3d::field::{Field, Point};
use ipmc3d::fit::{decay_time_backward_euler, fit_sinusoid, phase_lag_deg, Sinusoid};
use ipmc3d::mesh::{Grid, Side};
use ipmc3d::model::potential::Model;
use ipmc3d::signal::VoltageInput;

/// One row of the chain (report key `gap_decomposition`).
#[derive(Serialize)]
struct GapRow {
    step: String,
    changed: String,
    phi_diff_max: f64,
    phi_step_max: f64,
    share_phi: f64,
    tip_amplitude_ratio: f64,
    tip_amplitude_ratio_predicted: f64,
    share_amplitude: f64,
    tip_phase_lag_deg: Option<f64>,
    tip_phase_lag_deg_predicted: Option<f64>,
    share_phase: Option<f64>,
}

/// A row's field and tip at the window's output times.
struct Trace {
    phi: Vec<Array3<f64>>,
    tip: Vec<f64>,
}

/// Below this FD/model tip amplitude ratio the FD tip is zero to the
/// precision of the moment and its phase undefined. The x-term of σ
/// (r_M ∂xψ across the 17 nm layers) is ~aL ≈ 1e6 times the z-term that
/// bends the strip and cancels between the two layers only to the grid's
/// round-off: with uniform electrodes (exactly zero bending under Eq 39) the
/// residue is 7e-5 of the model tip.
const ZERO_TIP: f64 = 1e-3;

fn tips(
    ctx: &mut Ctx,
    beam: &Beam,
    zs: &[f64],
    m: Vec<Vec<f64>>,
    what: &str,
    t: &[f64],
) -> Vec<f64> {
    m.into_iter()
        .zip(t)
        .map(|(m, &t)| tip(ctx, beam, zs, m, what, t).unwrap_or(0.0))
        .collect()
}

/// ∫₀ᴸ (Ē(z) − Ē(0)) dz of the electrode trace E(y, z) = φ(h, y, z, t)/(V_I(t)/2),
/// composite Simpson on 200 × 200 panels.
fn profile_integral(e: &dyn Fn(f64, f64) -> ipmc3d::Result<f64>, w: f64, l: f64) -> Result<f64> {
    let n = 200;
    let simpson = |i: usize| {
        if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    let ebar = |z: f64| -> Result<f64> {
        let mut s = 0.0;
        for j in 0..=n {
            s += simpson(j) * e(w * j as f64 / n as f64, z)?;
        }
        Ok(s / (3.0 * n as f64))
    };
    let e0 = ebar(0.0)?;
    let mut s = 0.0;
    for k in 0..=n {
        s += simpson(k) * (ebar(l * k as f64 / n as f64)? - e0);
    }
    Ok(s * l / (3.0 * n as f64))
}

/// Runs the chain on the finest level of the plan, then the charging time.
pub(super) fn run(ctx: &mut Ctx, model: &Model) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    let Some(level) = s.fd_levels.last() else {
        return Ok(());
    };
    let VoltageInput::Sine {
        amplitude,
        frequency,
        ..
    } = s.input
    else {
        return Ok(()); // refused at load
    };
    let grid = Grid::new(p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let (xs, ys, zs) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes().to_vec());
    let dt = fd.dt;
    let period = 1.0 / frequency;
    let n_end = (fd.t_end / dt).round() as usize;
    let periods = ((fd.t_end / period) * (1.0 + 1e-12)).floor() - 1.0;
    let t_a = fd.t_end - periods * period;
    let n_a = (t_a / dt - 1e-9).ceil() as usize;
    let stride = ((period / dt) / 64.0).floor().max(1.0) as usize;
    let out_n: Vec<usize> = (n_a..=n_end).filter(|n| (n - n_a) % stride == 0).collect();
    let times: Vec<f64> = out_n.iter().map(|&n| n as f64 * dt).collect();
    let opts = RunOptions {
        output_times: times.clone(),
        ..level.options.clone()
    };
    let beam = Beam::from_params(p, s.beam.inertia)?;
    let half = 0.5 * amplitude;

    // Row 0: the model.
    let mut model_phi = Vec::with_capacity(times.len());
    let mut model_m = Vec::with_capacity(times.len());
    for &t in &times {
        model_phi.push(model.grid(xs, ys, &zs, t, false)?);
        model_m.push(
            zs.iter()
                .map(|&z| model.moment_separable(z, t))
                .collect::<ipmc3d::Result<Vec<f64>>>()?,
        );
    }
    let model_tip = tips(ctx, &beam, &zs, model_m, "model", &times);
    let model_fit = fit_sinusoid(&times, &model_tip, frequency)?;

    // The model's trace is held through the field (`electrode_field`).
    let model_profile = ElectrodeProfile::Model {
        reading: s.model.z_factor,
        volts: amplitude,
    };
    // Row 2: the quasi-static FD (steady state with the model's trace at V0 on
    // the electrodes, insulating side faces, scaled).
    let v0 = amplitude;
    let model_c = Model::new(p, VoltageInput::Constant { value: v0 }, s.model)?;
    let t_probe = times[times.len() / 3];
    let (pa, pb) = (
        model.phi(Point::new(p.h, ys[0], zs[zs.len() / 3], t_probe))?,
        model_c.phi(Point::new(p.h, ys[0], zs[zs.len() / 3], 0.0))?,
    );
    let scale = s.input.at(t_probe) / v0;
    if (pa - scale * pb).abs() > 1e-9 * pb.abs() {
        return Err(ipmc3d::Error::invalid(
            "fd.gap_decomposition",
            format!("trace {pa:e} vs {:e}", scale * pb),
            "a model trace proportional to V_I(t) (λ = 0, constant a_L) for the quasi-static row",
        )
        .into());
    }
    let steady = integrate(
        &grid,
        p,
        BoundaryFamily::Physical {
            input: VoltageInput::Constant { value: v0 },
            electrodes: model_profile,
            electrode_field: Some(&model_c),
        },
        // Backward Euler with dt = 0.5 s ≈ 3.4τ: each step leaves 1/(1 + dt/τ)
        // ≈ 0.23 of the slowest mode; after 40 steps the steady state to
        // round-off. (A much larger dt conditions the stage badly: dt = 1e3 s
        // left ~1e-7 of non-odd noise in ψ, which the x-term of σ, ~aL ≈ 1e6
        // times the z-term, turned into a 10 % tip error.)
        &RunOptions {
            scheme: Scheme::BackwardEuler,
            dt: 0.5,
            output_times: vec![20.0],
            probes: vec![],
            solver: level.options.solver,
        },
    )?;
    // Row 1: the discrete steady state with the model's trace on all six faces
    // (the FD of the model's own problem), solved directly: by time stepping
    // the face nodes, where φ is held, relax by diffusion alone (~2e5 s on
    // this grid; ipmc3d::fd::steady_state_traces).
    let steady_traces = steady_state_traces(&grid, p, &model_c, 0.0)?;
    let quasi_static =
        |ctx: &mut Ctx, (phi, psi): (&Array3<f64>, &Array3<f64>), what: &str| -> Result<Trace> {
            let m_steady = fd_moment(model, &grid, psi)?;
            Ok(Trace {
                phi: times.iter().map(|&t| phi * (s.input.at(t) / v0)).collect(),
                tip: {
                    let m: Vec<Vec<f64>> = times
                        .iter()
                        .map(|&t| m_steady.iter().map(|m| m * s.input.at(t) / v0).collect())
                        .collect();
                    tips(ctx, &beam, &zs, m, what, &times)
                },
            })
        };
    let qs_grid = quasi_static(ctx, (&steady_traces.0, &steady_traces.1), "fd_grid")?;
    let qs = quasi_static(ctx, (&steady.phi[0], &steady.psi[0]), "fd_side_faces")?;

    // Rows 3, 5, 6: the FD in time.
    let run_fd = |ctx: &mut Ctx, e: ElectrodeProfile, what: &str| -> Result<Trace> {
        let sol = integrate(
            &grid,
            p,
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
            .map(|psi| fd_moment(model, &grid, psi))
            .collect::<Result<Vec<_>>>()?;
        let tip = tips(ctx, &beam, &zs, m, what, &times);
        Ok(Trace { phi: sol.phi, tip })
    };
    let dynamic = run_fd(ctx, model_profile, "fd_model")?;
    let uniform = run_fd(ctx, ElectrodeProfile::Uniform, "fd_uniform")?;
    let linear = run_fd(
        ctx,
        ElectrodeProfile::Linear {
            a_l: p.a_l.at(amplitude),
        },
        "fd_linear",
    )?;

    // The charging time, two ways, and the exact engine's.
    let tau = charging_time(ctx, &grid)?;

    // Linear-beam estimate.
    let wt = 2.0 * std::f64::consts::PI * frequency * tau;
    let dyn_amp = 1.0 / (1.0 + wt * wt).sqrt();
    let dyn_lag = wt.atan().to_degrees();
    let trace_model = |y: f64, z: f64| -> ipmc3d::Result<f64> {
        Ok(model_c.phi(Point::new(p.h, y, z, 0.0))? / (0.5 * v0))
    };
    let a_l = p.a_l.at(v0);
    let trace_linear = |_y: f64, z: f64| -> ipmc3d::Result<f64> { Ok(1.0 + (a_l - 1.0) * z / p.l) };
    let p_model = profile_integral(&trace_model, p.w, p.l)?;
    let p_linear = profile_integral(&trace_linear, p.w, p.l)?;
    let predicted = |pe: f64| (pe / p_model).abs() * dyn_amp;
    ctx.check(
        "fd_gap_profile_integral_ratio_linear",
        p_linear / p_model,
        format!("P(linear)/P(model), P(E) = ∫₀ᴸ(Ē(z) − Ē(0))dz: the linear-beam estimate of the tip ratio without charging (P(model) = {p_model:e} m, P(linear) = {p_linear:e} m; P(uniform) = 0)"),
    );

    // The chain.
    let fits = |tr: &Trace| fit_sinusoid(&times, &tr.tip, frequency);
    struct Link<'t> {
        step: &'static str,
        changed: &'static str,
        trace: Option<&'t Trace>,
        predicted_ratio: f64,
        predicted_lag: Option<f64>,
    }
    let chain = [
        Link {
            step: "grid",
            changed: "closed form → the FD of the model's own problem on the grid, no charging: the FD steady state with the model's trace φ_model on all six faces (ions blocking), scaled by V_I(t)",
            trace: Some(&qs_grid),
            predicted_ratio: 1.0,
            predicted_lag: Some(0.0),
        },
        Link {
            step: "side_faces",
            changed: "side faces y = 0, W, z = 0, L: the model's trace → insulating (∂nφ = 0; the model's trace on the electrodes only): the physical family's steady state, scaled by V_I(t)",
            trace: Some(&qs),
            predicted_ratio: 1.0,
            predicted_lag: Some(0.0),
        },
        Link {
            step: "dynamics",
            changed: "+ the double-layer charging (the FD run in time, same electrode data); the closed form has none",
            trace: Some(&dynamic),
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
            trace: Some(&uniform),
            predicted_ratio: 0.0,
            predicted_lag: None,
        },
        Link {
            step: "linear",
            changed: "electrode data: ±V_I/2 → ±V_I/2·A(z), A linear to a_L at z = L (table1-physical's configuration)",
            trace: Some(&linear),
            predicted_ratio: predicted(p_linear),
            predicted_lag: Some(dyn_lag),
        },
    ];
    if s.input.at(0.0) != 0.0 {
        return Err(ipmc3d::Error::invalid(
            "input.phase",
            s.input.at(0.0),
            "V_I(0) = 0 for the start-state row of the gap decomposition",
        )
        .into());
    }
    let max_diff = |a: &[Array3<f64>], b: &[Array3<f64>]| {
        a.iter()
            .zip(b)
            .map(|(u, v)| {
                u.iter()
                    .zip(v)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            })
            .fold(0.0f64, f64::max)
            / half
    };
    let mut rows = vec![GapRow {
        step: "model".into(),
        changed: "reference: the closed form (quasi-static: φ follows V_I(t) at once)".into(),
        phi_diff_max: 0.0,
        phi_step_max: 0.0,
        share_phi: 0.0,
        tip_amplitude_ratio: 1.0,
        tip_amplitude_ratio_predicted: 1.0,
        share_amplitude: 0.0,
        tip_phase_lag_deg: Some(0.0),
        tip_phase_lag_deg_predicted: Some(0.0),
        share_phase: Some(0.0),
    }];
    let mut prev_phi: &[Array3<f64>] = &model_phi;
    let mut prev_fit: Sinusoid = model_fit;
    for st in &chain {
        let (diff, step, fit) = match st.trace {
            Some(tr) => (
                max_diff(&tr.phi, &model_phi),
                max_diff(&tr.phi, prev_phi),
                fits(tr)?,
            ),
            None => (rows.last().map_or(0.0, |r| r.phi_diff_max), 0.0, prev_fit),
        };
        let ratio = fit.amplitude / model_fit.amplitude;
        let lag = (ratio > ZERO_TIP).then(|| phase_lag_deg(&model_fit, &fit));
        rows.push(GapRow {
            step: st.step.into(),
            changed: st.changed.into(),
            phi_diff_max: diff,
            phi_step_max: step,
            share_phi: 0.0,
            tip_amplitude_ratio: ratio,
            tip_amplitude_ratio_predicted: st.predicted_ratio,
            share_amplitude: 0.0,
            tip_phase_lag_deg: lag,
            tip_phase_lag_deg_predicted: st.predicted_lag,
            share_phase: None,
        });
        if let Some(tr) = st.trace {
            prev_phi = &tr.phi;
        }
        prev_fit = fit;
    }
    // Telescoping shares.
    let total_step: f64 = rows.iter().map(|r| r.phi_step_max).sum();
    let final_ratio = rows.last().map_or(1.0, |r| r.tip_amplitude_ratio);
    let final_lag = rows.last().and_then(|r| r.tip_phase_lag_deg).unwrap_or(0.0);
    let (mut prev_ratio, mut prev_lag) = (1.0, 0.0);
    for r in rows.iter_mut().skip(1) {
        r.share_phi = r.phi_step_max / total_step.max(f64::MIN_POSITIVE);
        r.share_amplitude = (r.tip_amplitude_ratio - prev_ratio) / (final_ratio - 1.0);
        prev_ratio = r.tip_amplitude_ratio;
        if let Some(l) = r.tip_phase_lag_deg {
            r.share_phase = (final_lag != 0.0).then(|| (l - prev_lag) / final_lag);
            prev_lag = l;
        }
    }
    let row = |step: &str| {
        rows.iter()
            .find(|r| r.step == step)
            .expect("every step of the chain has its row")
    };
    for (step, what) in [
        ("grid", "model trace on all six faces, no charging: the grid and its moment quadrature alone"),
        ("side_faces", "model trace on the electrodes, insulating side faces, no charging: the grid and the side faces"),
    ] {
        let r = row(step);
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
    for (e, r) in [
        (FdElectrode::Model, row("dynamics")),
        (FdElectrode::Uniform, row("uniform")),
        (FdElectrode::Linear, row("linear")),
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
                format!("undefined: the FD tip with {name} electrodes is zero to round-off (amplitude ratio {:e} < {ZERO_TIP:e}; the Eq 39 coupling bends only through ∂zĒ, and Ē is constant)", r.tip_amplitude_ratio),
            ),
        }
    }
    // The tip series behind the fits.
    let mut series = vec![LineSeries::new(
        "model (closed form)",
        times.clone(),
        model_tip.clone(),
    )];
    for (label, tr) in [
        ("FD quasi-static, model trace on all faces", &qs_grid),
        ("FD quasi-static, model trace, insulating sides", &qs),
        ("FD, model trace", &dynamic),
        ("FD, uniform", &uniform),
        ("FD, linear A(z)", &linear),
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
    ctx.series("fd", "gap_decomposition_tips", &spec)?;
    ctx.report.set_gap_decomposition(&rows)?;
    Ok(())
}

/// The physical family's charging time on the scene's x axis: step-run
/// relaxation fit and slowest eigenvalue, with checks against each other and
/// the exact engine. Returns the eigenvalue's τ.
fn charging_time(ctx: &mut Ctx, grid: &Grid) -> Result<f64> {
    let p = &ctx.scene.params;
    let fd = &ctx.scene.fd;
    let g1 = Grid::new(
        p,
        [grid.x.cells(), 3, 3],
        [fd.spacing.x, fd.spacing.y, fd.spacing.z],
    )?;
    let dt = 1.0 / 256.0;
    let (a, b) = (26usize, 154usize); // t = 0.1–0.6 s: the fast modes gone, e^{-3.4} of the step left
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
        &RunOptions {
            scheme: Scheme::BackwardEuler,
            dt,
            output_times: (a..=b).map(|n| n as f64 * dt).collect(),
            probes: vec![],
            solver: Default::default(),
        },
    )?;
    let q = sol
        .phi
        .iter()
        .zip(&sol.psi)
        .map(|(phi, psi)| {
            Ok(electrode_charge_density(&g1, phi, psi, p.kappa_e, Side::High)?[[1, 1]])
        })
        .collect::<Result<Vec<f64>>>()?;
    let tau_fit = decay_time_backward_euler(&q, dt)?;
    let pole = slowest_pole_1d(&grid.x, p)?;
    let exact = ExactSolution::new(p, ExactProfile::Uniform, ModeCounts { ny: 1, nz: 1 })?
        .charging_time(0.0)?
        .tau;
    ctx.check(
        "fd_rc_time_s",
        tau_fit,
        format!("double-layer charging time [s] of the physical family: electrode-charge relaxation after a 1 V step (backward Euler, dt = {dt} s, exact inversion of its step factor; fit over t = {}–{} s) on the scene's x axis", a as f64 * dt, b as f64 * dt),
    );
    ctx.check(
        "fd_rc_time_eig_s",
        pole.tau,
        format!("the same from the slowest eigenvalue of the discrete 1D operator (shifted inverse iteration, {} iterations)", pole.iterations),
    );
    ctx.check(
        "fd_rc_time_methods_rel",
        (tau_fit - pole.tau).abs() / pole.tau,
        "|τ_fit − τ_eig|/τ_eig: the two measurements of the same discrete eigenvalue",
    );
    ctx.check(
        "fd_rc_time_vs_exact_rel",
        (pole.tau - exact).abs() / exact,
        format!("|τ_eig − τ_exact|/τ_exact, τ_exact = {exact} s (ipmc3d::exact charging_time: slowest pole of the exact dispersion relation): the x grid's discretisation error"),
    );
    Ok(pole.tau)
}
