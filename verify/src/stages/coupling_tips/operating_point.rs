//! What the nonlinear PNP gives at the paper's operating point (2.3 V ≈
//! 91 RT/F), beyond the tips of [`super::engines`]:
//!
//! - **Eq (39) with the nonlinear C⁺.** The 1D PNP's uniform moment M(t),
//!   its largest κL = |M|L/(YI) and surface strain h·κ, and its content at
//!   f and 2f under the sine: the Fourier amplitudes
//!   |2/N Σ M(tₙ) e^{−2πi k f tₙ}| over the whole periods sampled (k = 1, 2;
//!   and the mean). Eq (39)'s r_M term is h(C⁺(h) + C⁺(−h) − 2C⁻) — even
//!   in V for the symmetric cell — so the moment has no f content and
//!   follows |V|: the bend does not follow the sign of V. The charge
//!   eigenstress (odd, ∝ the dipole) is the contrast.
//! - **The 3D PNP** ([`crate::stages::pnp3d`]) on the sine, twice: with the
//!   linear A(z) electrodes and with the model's Y·Z trace of U1 (the exact
//!   engine's electrode data), each beside the linear FD holding the same
//!   data on the same grid and steps: the measured counterpart of the
//!   estimate PNP/model = (1D PNP/linear) × (uniform/profiled electrodes)
//!   ≈ 0.29 × 1.65 ≈ 0.48, which assumes that the nonlinearity factor does
//!   not depend on the electrode profile.

use serde::Serialize;

use super::engines::InputRun;
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::pnp3d::{dt_halving_rel, run_pair, Bend, Nonlinear3d, Pair3d, Spec3d};
use crate::stages::Ctx;
use ipmc3d::beam::Beam;
use ipmc3d::exact::Coupling;
use ipmc3d::fd::ElectrodeProfile;
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::pnp::DoubleLayer;
use ipmc3d::signal::VoltageInput;

/// Fourier content of a moment series under a sine of frequency `f`.
#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct Harmonics {
    /// Mean over the whole periods \[N·m\].
    pub mean: f64,
    /// Amplitude at f \[N·m\].
    pub a_f: f64,
    /// Amplitude at 2f \[N·m\].
    pub a_2f: f64,
}

/// The harmonics of `m` at times `t` (uniform step) over the largest whole
/// number of periods from t = 0 (the last sample of a period excluded).
fn harmonics(t: &[f64], m: &[f64], f: f64) -> Option<Harmonics> {
    let dt = t.get(1)? - t[0];
    let per_period = (1.0 / (f * dt)).round() as usize;
    let periods = (m.len() - 1) / per_period.max(1);
    let n = periods * per_period;
    if n == 0 {
        return None;
    }
    let amp = |k: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (tn, mn) in t.iter().zip(m).take(n) {
            let w = 2.0 * std::f64::consts::PI * k * f * tn;
            re += mn * w.cos();
            im -= mn * w.sin();
        }
        2.0 / n as f64 * (re * re + im * im).sqrt()
    };
    Some(Harmonics {
        mean: m.iter().take(n).sum::<f64>() / n as f64,
        a_f: amp(1.0),
        a_2f: amp(2.0),
    })
}

/// One row of report series `coupling_tips/pnp_moments`.
#[derive(Serialize)]
struct MomentRow {
    input: &'static str,
    coupling: &'static str,
    bend: Bend,
    harmonics: Option<Harmonics>,
}

/// Eq (39) and the charge eigenstress of the 1D PNP: checks, the series
/// row and (for the sine) the moment plot.
pub(super) fn eq39_moments(
    ctx: &mut Ctx,
    name: &'static str,
    input: &VoltageInput,
    r: &InputRun,
    beam: &Beam,
) -> Result<serde_json::Value> {
    let h = ctx.scene.params.h;
    let c = &ctx.scene.coupling_tips;
    let ts = super::engines::sample_times(c.t_end, c.dt);
    let f = match input {
        VoltageInput::Sine { frequency, .. } => Some(*frequency),
        _ => None,
    };
    let mut rows = Vec::new();
    for (cp, m) in &r.pnp_moments {
        let bend = Bend::of(m, beam, h);
        let hm = f.and_then(|f| harmonics(&ts, m, f));
        let tag = if *cp == "paper_eq39" {
            "eq39"
        } else {
            "eigenstress"
        };
        if *cp == "paper_eq39" {
            ctx.check(
                &format!("coupling_eq39_pnp_moment_max_{name}"),
                bend.m_max,
                format!("max |M| [N·m] of Eq (39)'s uniform moment of the 1D PNP ({name} input): the r_M term h(C⁺(h) + C⁺(−h) − 2C⁻), 0 for a linear (odd) C⁺"),
            );
            ctx.check(
                &format!("coupling_eq39_pnp_kappa_l_max_{name}"),
                bend.kappa_l,
                format!("max κL = |M|L/(YI) [rad] of that moment ({name} input): the strip would curl {:.1} turns — not a tip", bend.kappa_l / (2.0 * std::f64::consts::PI)),
            );
            ctx.check(
                &format!("coupling_eq39_pnp_h_kappa_max_{name}"),
                bend.h_kappa,
                format!("max surface strain h·κ of that moment ({name} input): beyond ~0.02 the small-strain elastica does not hold"),
            );
        }
        if let Some(hm) = hm {
            ctx.check(
                &format!("coupling_{tag}_pnp_moment_2f_over_f_{name}"),
                hm.a_2f / hm.a_f.max(f64::MIN_POSITIVE),
                format!("Fourier amplitude of the 1D PNP's moment M(t) at 2f over that at f ({cp}, {name} input, whole periods from t = 0; mean {:.4e}, |M_f| {:.4e}, |M_2f| {:.4e} N·m): {}", hm.mean, hm.a_f, hm.a_2f,
                    if *cp == "paper_eq39" { "even in V — the bend does not follow the sign of V, which contradicts experiment (IPMCs reverse their bend with the voltage)" } else { "odd in V (the dipole): the bend follows the sign of V" }),
            );
        }
        rows.push(MomentRow {
            input: name,
            coupling: cp,
            bend,
            harmonics: hm,
        });
    }
    if f.is_some() {
        plot_moments(ctx, name, &ts, r)?;
    }
    serde_json::to_value(rows).map_err(|e| {
        ipmc3d::Error::invalid("coupling_tips.pnp_moments", e.to_string(), "serialisable").into()
    })
}

/// `coupling_tips_pnp_moment_<input>.png`: M(t)/max|M| of both couplings
/// beside V_I(t)/V.
fn plot_moments(ctx: &mut Ctx, name: &str, ts: &[f64], r: &InputRun) -> Result<()> {
    let mut series = Vec::new();
    for (cp, m) in &r.pnp_moments {
        let pk = m
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        series.push(LineSeries::new(
            format!("M(t) ÷ {pk:.3e} N·m, 1D PNP, {cp}"),
            ts.to_vec(),
            m.iter().map(|v| v / pk).collect(),
        ));
    }
    let input = ctx
        .scene
        .coupling_tips
        .inputs_or_paper()
        .into_iter()
        .find(|i| i.kind_name() == name);
    if let Some(i) = input {
        let v = i.peak();
        series.push(LineSeries::new(
            "V_I(t) ÷ V",
            ts.to_vec(),
            ts.iter().map(|&t| i.at(t) / v).collect(),
        ));
    }
    let spec = LinesSpec {
        title: format!("1D nonlinear PNP moment against time ({name}): Eq (39) even in V, charge eigenstress odd"),
        x_label: "t [s]".into(),
        y_label: "normalised".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot(&format!("coupling_tips_pnp_moment_{name}.png"));
    lines(&path, &spec)?;
    ctx.series("coupling_tips", &format!("pnp_moment_{name}"), &spec)
}

/// The 3D PNP on the sine input with the linear A(z) and with the model's
/// Y·Z trace (same grid, steps and input): checks and the report rows.
pub(super) fn pnp_3d(
    ctx: &mut Ctx,
    n3: &Nonlinear3d,
    input: &VoltageInput,
    r: &InputRun,
    beam: &Beam,
    eig: Coupling,
) -> Result<Vec<serde_json::Value>> {
    let s = ctx.scene;
    let p = &s.params;
    let c = &s.coupling_tips;
    let Coupling::ChargeEigenstress { alpha0 } = eig else {
        return Ok(Vec::new());
    };
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(c.fd_first_cell_m),
    };
    let grid = Grid::new(p, n3.cells, [sp, Spacing::Uniform, Spacing::Uniform])?;
    let a_l = p.a_l.at(input.peak());
    let spec = |profile| Spec3d {
        grid: &grid,
        profile,
        input: *input,
        dt: n3.dt,
        steps: n3.steps(),
        double_layer: DoubleLayer::default(),
        alpha0,
    };
    let linear = spec(ElectrodeProfile::Linear { a_l });
    let yz = spec(ElectrodeProfile::Model {
        reading: s.model.z_factor,
        volts: input.peak(),
    });
    let peak = |e: &str| {
        r.get(e, "charge_eigenstress")
            .map_or(0.0, |t| t.peak().0.abs())
    };
    let (pnp1, lin1, exact) = (peak("pnp"), peak("linear_1d"), peak("exact"));
    let base = Row3d {
        n3,
        beam,
        model: peak("model"),
        factor_1d: pnp1 / lin1,
        profile_1d: lin1 / exact,
    };
    let (az_row, az) = base.emit(
        ctx,
        &linear,
        ("pnp_3d", ""),
        &format!("±V_I/2·A(z), a_L = {a_l}"),
    )?;
    let (yz_row, yz_pair) = base.emit(
        ctx,
        &yz,
        ("pnp_3d_yz", "yz_"),
        &format!(
            "the model's trace ±V_I/2·Y(y)·Z(z) of U1 ({:?} z-factor at {} V)",
            s.model.z_factor,
            input.peak()
        ),
    )?;
    let (nl_az, lin_az) = (az.nonlinear.tip_eigenstress, az.linear.tip_eigenstress);
    let (nl_yz, lin_yz) = (
        yz_pair.nonlinear.tip_eigenstress,
        yz_pair.linear.tip_eigenstress,
    );
    let [nx, ny, nz] = n3.cells;
    ctx.check(
        "coupling_pnp3d_yz_over_az_sine",
        nl_yz / nl_az,
        format!("tip of the 3D nonlinear PNP with the model's Y·Z trace over that with the linear A(z) (a_L = {a_l}; {nx}×{ny}×{nz} cells, t_end = {} s, charge eigenstress): the electrode profile's factor under the nonlinearity, against the linear FD's {:.4} on the same grid", n3.t_end, lin_yz / lin_az),
    );
    ctx.check(
        "coupling_pnp3d_dt_halving_rel",
        dt_halving_rel(s, &linear)?,
        format!("max over the common times |q(dt/2) − q(dt)|/max|q| of the 3D PNP on the grid's x axis, 3×3 cells in y, z, uniform electrodes at the full amplitude (the highest-voltage column), over [0, {}] s", n3.t_end),
    );
    Ok(vec![az_row, yz_row])
}

/// What the rows of [`pnp_3d`] share: the model's and the 1D engines' peaks.
struct Row3d<'a> {
    n3: &'a Nonlinear3d,
    beam: &'a Beam,
    /// The model's peak |tip| (charge eigenstress) \[m\].
    model: f64,
    /// 1D PNP / linear 1D (uniform electrodes).
    factor_1d: f64,
    /// Linear 1D (uniform) / exact with the model's Y·Z.
    profile_1d: f64,
}

impl Row3d<'_> {
    /// Runs the pair of `spec`, records its tips under `engine` and emits
    /// the checks `coupling_pnp3d_{tag}…`; `data` names the electrode data.
    fn emit(
        &self,
        ctx: &mut Ctx,
        spec: &Spec3d,
        (engine, tag): (&str, &str),
        data: &str,
    ) -> Result<(serde_json::Value, Pair3d)> {
        let s = ctx.scene;
        let (p, n3, beam) = (&s.params, self.n3, self.beam);
        let pair = run_pair(s, beam, spec)?;
        let (nl, lin) = (&pair.nonlinear, &pair.linear);
        ctx.record_tip_table(
            &format!("{engine}_charge_eigenstress"),
            &nl.m_eigenstress,
            beam,
            Some(p.h),
        );
        ctx.record_tip_table(
            &format!("{engine}_linear_fd_charge_eigenstress"),
            &lin.m_eigenstress,
            beam,
            Some(p.h),
        );
        let (model, factor_1d) = (self.model, self.factor_1d);
        let nl_ratio = nl.tip_eigenstress / lin.tip_eigenstress;
        let to_model = nl.tip_eigenstress.abs() / model;
        let lin_to_model = lin.tip_eigenstress.abs() / model;
        let estimate = factor_1d * lin_to_model;
        let [nx, ny, nz] = n3.cells;
        let what = format!("3D nonlinear PNP (Pnp3d, dilute) with {data}, on {nx}×{ny}×{nz} cells, fixed TR-BDF2 dt = {} s, tip (charge eigenstress, elastica) at t_end = {} s (the first peak), sine input", n3.dt, n3.t_end);
        let name = |k: &str| format!("coupling_pnp3d_{tag}{k}");
        ctx.check(
            &name("tip_sine_charge_eigenstress"),
            nl.tip_eigenstress.abs(),
            format!("|tip| [m] of the {what}"),
        );
        ctx.check(
            &name("linear_ratio_sine"),
            nl_ratio,
            format!("tip of the {what} over the linear FD's on the same grid, steps and electrode data: the nonlinearity with this electrode profile, against the 1D factor {factor_1d:.4} (uniform electrodes, `coupling_pnp_linear_ratio_sine`)"),
        );
        let differ = if tag.is_empty() {
            "electrode data differ: A(z) against the model's own Y·Z trace"
        } else {
            "same Y·Z electrode data as the model's U1 (no U2 trace, charging dynamics and insulating side faces the model lacks)"
        };
        ctx.check(
            &name("ratio_model_sine"),
            to_model,
            format!("|tip| of the {what} over the model's peak |tip| ({model:.4e} m; {differ}; the linear FD with the same data gives {lin_to_model:.4} of the model)"),
        );
        let yz_estimate = factor_1d * self.profile_1d;
        ctx.check(
            &name("vs_estimate_sine"),
            to_model / estimate,
            format!("the measured 3D PNP/model ({to_model:.4}) over its estimate in the way of the 0.48 estimate: 1D nonlinearity factor {factor_1d:.4} × the linear FD/model ratio with the same electrode data {lin_to_model:.4} = {estimate:.4}; the ratio − 1 is how far the estimate's profile-independent nonlinearity is off (the 1D estimate with the exact engine's uniform/Y·Z factor reads {factor_1d:.4} × {:.4} = {yz_estimate:.4})", 1.0 / self.profile_1d),
        );
        let (q, tq) = nl.q_peak(n3.dt);
        let (ql, tql) = lin.q_peak(n3.dt);
        let electrodes = serde_json::to_value(spec.profile).map_err(|e| {
            ipmc3d::Error::invalid("coupling_tips.pnp_3d", e.to_string(), "serialisable")
        })?;
        let row = serde_json::json!({
            "engine": engine,
            "electrodes": electrodes,
            "cells": n3.cells, "dt": n3.dt, "t_end": n3.t_end,
            "tip_m": nl.tip_eigenstress, "tip_linear_m": lin.tip_eigenstress,
            "tip_ratio_linear": nl_ratio, "tip_ratio_model": to_model,
            "estimate_ratio_model": estimate,
            "charge_peak_c": q, "charge_peak_t_s": tq,
            "charge_peak_linear_c": ql, "charge_peak_linear_t_s": tql,
            "bend_charge_eigenstress": Bend::of(&nl.m_eigenstress, beam, p.h),
            "bend_eq39": Bend::of(&nl.m_eq39, beam, p.h),
            "c_plus_min": nl.c_plus_min, "c_plus_min_linear": lin.c_plus_min,
            "newton_iterations": pair.work.0, "gmres_iterations": pair.work.1, "step_splits": pair.work.2,
        });
        Ok((row, pair))
    }
}

#[cfg(test)]
mod tests {
    use super::harmonics;

    /// M = 3 sin(ωt) over two periods: |M_f| = 3, no mean, no 2f; M = |sin ωt|
    /// (even in the sign of sin): mean 2/π, |M_f| = 0, |M_2f| = 4/(3π). The
    /// rectangle rule over whole periods is exact for the sine; for |sin| the
    /// 64 samples a period alias the harmonics 2(32j ± 1) onto f and 2f, whose
    /// amplitudes 4/(π(4m² − 1)) sum to ≈ 1e-3 (seen 1.0e-3): tolerance 2e-3.
    #[test]
    fn harmonics_of_odd_and_even_responses() {
        let f = 0.25;
        let n = 128;
        let t: Vec<f64> = (0..=n).map(|k| k as f64 * 4.0 / 64.0).collect();
        let w = 2.0 * std::f64::consts::PI * f;
        let odd: Vec<f64> = t.iter().map(|t| 3.0 * (w * t).sin()).collect();
        let h = harmonics(&t, &odd, f).unwrap();
        assert!((h.a_f - 3.0).abs() < 1e-12 && h.a_2f < 1e-12 && h.mean.abs() < 1e-12);
        let even: Vec<f64> = t.iter().map(|t| (w * t).sin().abs()).collect();
        let h = harmonics(&t, &even, f).unwrap();
        let pi = std::f64::consts::PI;
        assert!(h.a_f < 1e-12, "{}", h.a_f);
        assert!((h.mean - 2.0 / pi).abs() < 2e-3, "{}", h.mean);
        assert!((h.a_2f - 4.0 / (3.0 * pi)).abs() < 2e-3, "{}", h.a_2f);
    }
}
