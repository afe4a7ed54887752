//! The `coupling_tips` stage: tip trajectories for both
//! stress–charge couplings — the paper's σ ∝ ∇C⁺ (Eq 39) and the charge
//! eigenstress σ = α0ρ — from the model, the physical FD, the exact engine
//! and the 1D nonlinear PNP, for each input (the paper's sine, chirp, PRBS).
//!
//! What differs between the engines (named in every check's note):
//! - model ↔ FD: same electrode data (the FD holds the model's trace
//!   φ_model(±h, y, z, t)); the FD has the charging dynamics and insulating
//!   side faces the closed form lacks, and its grid error;
//! - model ↔ exact: the exact electrode data are E = Y·Z of U1 only (no U2
//!   trace), the exact tip is small-deflection (Eq 59; the tips here are
//!   ≲ 1e-3 L, so the elastica differs by ~(tip/L)²), and it carries the
//!   charging dynamics (RC ≈ 0.148 s at Table 1);
//! - PNP: nonlinear, but 1D — its field is uniform in y and z, so its
//!   electrodes are uniform (no z-profile): for the paper coupling it has no
//!   z-gradient term, and its moment comes from the nonlinear asymmetry of
//!   the layers alone; `linear_1d` (the exact solution with the same uniform
//!   electrodes) is its linear counterpart;
//! - 3D PNP (`pnp_3d`, sine only, [`operating_point`]): nonlinear in 3D on a
//!   coarse grid, twice — with the linear A(z) electrodes and with the
//!   model's Y·Z trace of U1 (`coupling_pnp3d_yz_*`) — each beside the
//!   linear FD holding the same electrode data on the same grid and steps.
//!
//! Engines: [`engines`]; the plot: [`plot`].

pub mod config;
mod engines;
mod operating_point;
mod plot;
mod validate;

use std::path::Path;

use super::cost::{fd_bytes, PLOT_BYTES, SECONDS_PER_CELL_STEP, SECONDS_PER_SMALL_UNIT};
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use engines::{run_input, InputRun};
use ipmc3d::exact::Coupling;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "coupling_tip_peak_*",
    "coupling_tip_ratio_*",
    "coupling_tip_gap_*",
    "coupling_pnp_linear_ratio_*",
    "coupling_electrode_profile_ratio_*",
    "coupling_volts_over_thermal",
    "coupling_eq39_pnp_*",
    "coupling_eigenstress_pnp_*",
    "coupling_pnp3d_*",
];

/// The `coupling_tips` stage.
pub struct CouplingTipsStage;

impl Stage for CouplingTipsStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// The FD fields at every sample time (ψ, φ), the PNP fields, and the
    /// 1600×900 page of panels (twice the default bitmap).
    fn memory(&self, s: &Scene) -> Memory {
        let c = &s.coupling_tips;
        let samples = ((c.t_end / c.dt).round() as usize).saturating_add(1);
        let pnp = 16.0 * (c.pnp_cells as f64 + 1.0) * samples as f64;
        let mut m = Memory::default();
        m.consider(
            fd_bytes(c.fd_cells, samples, false) + pnp + PLOT_BYTES,
            "coupling_tips.fd_cells",
        );
        m.with_plots(true)
    }

    /// FD cell-steps; exact: modes × Talbot nodes per sample (a chirp's
    /// Duhamel sum ~640 pieces per strided sample); PNP and model: a fixed
    /// cost per sample.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.coupling_tips;
        let inputs = c.inputs.len().max(3) as f64;
        let nodes: f64 = c.fd_cells.iter().map(|&n| n as f64 + 1.0).product();
        let steps = (c.t_end / c.dt).round() + 1.0;
        let fd = nodes * steps * inputs;
        let exact = c.exact_modes_z as f64
            * c.talbot_nodes as f64
            * steps
            * (2.0 + 640.0 / c.chirp_exact_stride as f64);
        let other = steps * inputs * (c.pnp_cells as f64 * 40.0 + 2e3);
        // Two pairs (linear A(z), the model's Y·Z trace); the Y·Z run took
        // ~1.5× the GMRES iterations of the A(z) run (11992 against 7763).
        let pnp3 = 2.5
            * c.pnp_3d
                .as_ref()
                .map_or(0.0, crate::stages::pnp3d::node_steps);
        Work {
            units: fd + exact + other + pnp3,
            unit: "cell-steps + mode-inversions + 1D node-steps + 3D PNP node-steps",
            seconds: fd * SECONDS_PER_CELL_STEP
                + (exact + other) * SECONDS_PER_SMALL_UNIT * 0.2
                + pnp3 * crate::stages::pnp3d::SECONDS_PER_NODE_STEP,
        }
    }

    fn files(&self, s: &Scene) -> Vec<String> {
        let inputs = s.coupling_tips.inputs_or_paper();
        let mut v: Vec<String> = inputs
            .iter()
            .map(|i| format!("coupling_tips_{}.png", i.kind_name()))
            .collect();
        if inputs.iter().any(|i| i.kind_name() == "sine") {
            v.push("coupling_tips_pnp_moment_sine.png".into());
        }
        v
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// What each engine is, for the check notes.
fn engine_note(engine: &str) -> &'static str {
    match engine {
        "model" => "closed form, its own electrode trace, elastica (Eq 63 in arc length)",
        "fd" => "physical FD holding the model's electrode trace, elastica",
        "exact" => "exact linear solution, E = Y·Z of U1 (no U2 trace), small-deflection tip (Eq 59), Talbot",
        "pnp" => "1D nonlinear PNP: uniform in y, z — uniform electrodes, no z-profile; uniform moment → exact circular arc (κ = M/(YI))",
        _ => "exact linear 1D solution, uniform electrodes (the PNP's linear counterpart)",
    }
}

/// Runs the stage.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    // Checked at load: the stage needs the charge-eigenstress α0.
    let eig = s.coupling;
    let inputs = s.coupling_tips.inputs_or_paper();
    let vt = ipmc3d::pnp::Pnp1d::new(&s.params, &ipmc3d::pnp::sweep_axis(&s.params, 50)?)?
        .scales()
        .thermal_voltage;
    let vmax = inputs.iter().map(|i| i.peak()).fold(0.0, f64::max);
    ctx.check(
        "coupling_volts_over_thermal",
        vmax / vt,
        format!("largest |V_I| / (RT/F) over the inputs (RT/F = {vt:.5} V): the linear engines (model, FD, exact) are far outside Eq (12)'s validity above ~2; the PNP is the nonlinear reference of the dilute blocking model"),
    );
    let mut rows = Vec::new();
    let mut moments = Vec::new();
    let mut pnp_3d = Vec::new();
    let beam = ipmc3d::beam::Beam::from_params(&s.params, s.beam.inertia)?;
    for input in &inputs {
        let name = input.kind_name();
        let r = run_input(ctx, input, eig)?;
        moments.push(operating_point::eq39_moments(ctx, name, input, &r, &beam)?);
        if let (Some(n3), ipmc3d::signal::VoltageInput::Sine { .. }) =
            (&s.coupling_tips.pnp_3d, input)
        {
            pnp_3d.extend(operating_point::pnp_3d(ctx, n3, input, &r, &beam, eig)?);
        }
        if let Some((c, at)) = r.fd_c_plus_min {
            let [nx, ny, nz] = r.fd_cells;
            ctx.c_plus_min(
                "fd",
                c,
                at,
                &format!("the physical FD ({name} input) at every node ({nx}×{ny}×{nz} cells) and sample time"),
            );
        }
        emit_checks(ctx, name, &r, eig);
        plot::draw(ctx, name, input, &r)?;
        rows.push(serde_json::json!({"input": name, "trajectories": r.trajectories}));
    }
    ctx.series("coupling_tips", "pnp_moments", &moments)?;
    if !pnp_3d.is_empty() {
        ctx.series("coupling_tips", "pnp_3d", &pnp_3d)?;
    }
    ctx.series("coupling_tips", "tip_trajectories", &rows)
}

fn emit_checks(ctx: &mut Ctx, input: &str, r: &InputRun, eig: Coupling) {
    let l = ctx.scene.params.l;
    let alpha = match eig {
        Coupling::ChargeEigenstress { alpha0 } => format!(" (α0 = {alpha0:e} Pa·m³/C)"),
        Coupling::PaperEq39 => String::new(),
    };
    for cp in ["paper_eq39", "charge_eigenstress"] {
        let Some(model) = r.get("model", cp) else {
            continue;
        };
        let (m_peak, m_t) = model.peak();
        for engine in ["model", "fd", "exact", "pnp", "linear_1d"] {
            let Some(tr) = r.get(engine, cp) else {
                continue;
            };
            let (peak, tp) = tr.peak();
            let what = if cp == "paper_eq39" {
                "paper coupling σ ∝ ∇C⁺ (Eq 39)".to_string()
            } else {
                format!("charge eigenstress σ = α0ρ{alpha}")
            };
            let kl = r
                .pnp_kappa_l_max
                .iter()
                .find(|(c, _)| *c == cp)
                .map_or(0.0, |(_, k)| *k);
            let range = if engine == "pnp" && kl > 1.0 {
                format!(" — the moment curls the strip: max κL = {kl:.3} rad (L = {l} m), far beyond any IPMC's range and beyond the small-deflection limit (κL ≪ 1); the arc's tip is ≤ 2/κ")
            } else {
                String::new()
            };
            ctx.check(
                &format!("coupling_tip_peak_{input}_{cp}_{engine}"),
                peak.abs(),
                format!("largest |tip| [m] (signed {peak:.4e} at t = {tp} s), {input} input, {what}; {}{range}", engine_note(engine)),
            );
            if engine == "model" || engine == "linear_1d" || m_peak == 0.0 {
                continue;
            }
            ctx.check(
                &format!("coupling_tip_ratio_{input}_{cp}_{engine}"),
                peak.abs() / m_peak.abs(),
                format!("peak |tip| {engine} / model ({input}, {cp}; model peak {m_peak:.4e} m at t = {m_t} s); differences: {}", engine_note(engine)),
            );
            if engine == "pnp" {
                continue;
            }
            // The engine's samples are a subset of the model's (same dt grid).
            let gap =
                tr.t.iter()
                    .zip(&tr.tip_m)
                    .filter_map(|(t, v)| {
                        let k = model.t.iter().position(|mt| (mt - t).abs() < 1e-9)?;
                        Some((v - model.tip_m[k]).abs())
                    })
                    .fold(0.0f64, f64::max);
            ctx.check(
                &format!("coupling_tip_gap_{input}_{cp}_{engine}"),
                gap / m_peak.abs(),
                format!("max over the samples of |tip_{engine} − tip_model| / peak |tip_model| ({input}, {cp}): charging dynamics (RC ≈ 0.15 s) and {}", engine_note(engine)),
            );
        }
    }
    let peak = |e: &str| r.get(e, "charge_eigenstress").map(|t| t.peak().0.abs());
    if let (Some(pnp), Some(lin)) = (peak("pnp"), peak("linear_1d")) {
        if lin > 0.0 {
            ctx.check(
                &format!("coupling_pnp_linear_ratio_{input}"),
                pnp / lin,
                format!("peak |tip| nonlinear PNP / its linear counterpart (same 1D geometry, uniform electrodes), charge eigenstress{alpha}, {input} input: the nonlinearity at the scene's voltage (the paper coupling's linear 1D tip is 0 exactly, so no ratio)"),
            );
        }
    }
    if let (Some(ex), Some(lin)) = (peak("exact"), peak("linear_1d")) {
        if ex > 0.0 {
            ctx.check(
                &format!("coupling_electrode_profile_ratio_{input}"),
                lin / ex,
                format!("peak |tip| exact with uniform electrodes (1D) / exact with the model's E = Y·Z profile, charge eigenstress, {input} input: what the PNP's missing electrode profile changes"),
            );
        }
    }
}
