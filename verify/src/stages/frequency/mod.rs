//! The `frequency` stage: impedance and tip response against
//! frequency from three sources, the Bode plots and the charging corner.
//!
//! - `exact`:
//!   [`ExactSolution::frequency_point`](ipmc3d::exact::ExactSolution::frequency_point)
//!   (any electrode profile).
//! - `fd`: the discrete physical FD operator of the 1D (uniform-electrode)
//!   problem, solved at s = iω
//!   ([`physical_1d_response`](ipmc3d::fd::frequency::physical_1d_response):
//!   the complex-shifted solve, not time stepping), on a tanh-graded x-axis
//!   resolving the Debye layers. Z = V̂/(iω Q̂), Q̂ = q̂_e W L.
//! - `model`: the paper's closed form has no charging dynamics: φ =
//!   k1e^{−λt}\[U1 + U2\] follows V_I(t) instantly (V enters U1 as a factor).
//!   Its electrode charge q = κe ∂xφ(h) is therefore in phase with V, so
//!   Z = V/(iωQ) is a pure capacitance (phase −90° at every f, for q > 0)
//!   and the tip is in phase with V (phase 0°, or 180° by sign). Its charge
//!   per volt is the odd-in-V part (q(+1 V) − q(−1 V))/2 at t = 0 (time
//!   factor k1), averaged over the electrode; its tip per volt is the
//!   model's Eq (51) moment the same way, through Eq (59).
//!
//! With uniform electrodes and the paper's Eq (39) coupling the exact and FD
//! tips are exactly 0 (ψ does not vary along y or z); the charge-eigenstress
//! coupling σ = α0ρ is used instead when the scene gives `alpha0`.

mod bode;
mod circuit;
pub mod config;
mod model;
mod reduced;
mod row;
mod sweep;
mod validate;

use std::f64::consts::PI;

use std::path::Path;

use super::cost::SECONDS_PER_SMALL_UNIT;
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use circuit::Circuit;
use ipmc3d::exact::C64;
use sweep::Sweep;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "frequency_fd_vs_exact_z_rel_max",
    "frequency_low_f_rc_rel",
    "frequency_corner_hz",
    "frequency_rc_time_s",
    "frequency_rc_time_pole_vs_rc_rel",
    "frequency_model_phase_dev_deg_max",
    "frequency_reduced_z_rel_max",
    "frequency_reduced_tip_rel_max",
    "frequency_chen_tan_z_rel_max",
    "frequency_chen_tan_tip_rel_max",
    "frequency_chen_tan_tip_eq39_rel_max",
];

/// The `frequency` stage.
pub struct FrequencyStage;

impl Stage for FrequencyStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// 8 complex 2×2 blocks and vectors per node (16 B per entry).
    fn memory(&self, s: &Scene) -> Memory {
        let mut m = Memory::default();
        m.consider(
            16.0 * 24.0 * (s.frequency.fd_cells_x as f64 + 1.0),
            "frequency.fd_cells_x",
        );
        m.with_plots(true)
    }

    /// Measured 0.28 s for 61 × 2001 node-solves on a loaded machine
    /// (2.3e-6 s each); 1e-6 s each idle.
    fn work(&self, s: &Scene) -> Work {
        let f = &s.frequency;
        let units = (f.points * (f.fd_cells_x + 1)) as f64;
        Work {
            units,
            unit: "1D node-solves",
            seconds: units * SECONDS_PER_SMALL_UNIT,
        }
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        [
            "bode_impedance_abs.png",
            "bode_impedance_phase.png",
            "bode_tip_abs.png",
            "bode_tip_phase.png",
        ]
        .map(String::from)
        .to_vec()
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Runs the stage: the sweep of every source and the equivalent circuit,
/// their checks, the Bode plots, then the circuit and the rows.
fn run(ctx: &mut Ctx) -> Result<()> {
    let sweep = sweep::compute(ctx.scene)?;
    // Each tip per volt at the scene's peak |V_I|, as the uniform moment of that small-deflection tip, 2YI·tip/L².
    let (s, beam) = (
        ctx.scene,
        ipmc3d::beam::Beam::from_params(&ctx.scene.params, ctx.scene.beam.inertia)?,
    );
    for r in &sweep.rows {
        ctx.record_tip(
            &format!("{}_at_peak_input", r.source),
            2.0 * beam.yi * r.tip_abs_m * s.input.peak() / (beam.length * beam.length),
            &beam,
            Some(s.params.h),
        );
    }
    let circuit = circuit::compute(ctx.scene, &sweep)?;
    emit_checks(ctx, &sweep, &circuit);
    bode::plot(ctx, &sweep.rows, circuit.corner_hz, sweep.coupling)?;
    ctx.series("frequency", "frequency_circuit", &circuit)?;
    if let Some(cfg) = &ctx.scene.frequency.reduced_order {
        let beam = ipmc3d::beam::Beam::from_params(&ctx.scene.params, ctx.scene.beam.inertia)?;
        let ro = reduced::compute(ctx.scene, cfg, &sweep.exact, sweep.coupling, &beam)?;
        reduced_checks(ctx, &ro);
        ctx.series("frequency", "frequency_reduced_order", &ro)?;
    }
    ctx.report.add_frequency_rows("frequency", sweep.rows)
}

/// The reduced-order fits' errors and the closed-form line's agreement.
fn reduced_checks(ctx: &mut Ctx, ro: &reduced::ReducedOrder) {
    for f in &ro.fits {
        let name = if f.quantity.starts_with("impedance") {
            "frequency_reduced_z_rel_max"
        } else {
            "frequency_reduced_tip_rel_max"
        };
        ctx.check(
            name,
            f.max_rel_error,
            format!(
                "max |H_fit − H_exact|/|H_exact| of {}, {} … {} Hz; poles {:?} 1/s",
                f.quantity, ro.f_min_hz, ro.f_max_hz, f.poles
            ),
        );
    }
    let band = format!("{} … {} Hz", ro.f_min_hz, ro.f_max_hz);
    if let Some(v) = ro.chen_tan_z_rel_max {
        ctx.check(
            "frequency_chen_tan_z_rel_max",
            v,
            format!("max |Z_exact − γ coth(γL)/(W Y)|/|Z|, {band} (the closed-form distributed RC line)"),
        );
    }
    if let Some(v) = ro.chen_tan_tip_rel_max {
        ctx.check(
            "frequency_chen_tan_tip_rel_max",
            v,
            format!("max |tip_exact − tip_line|/|tip_line|, σ = α0ρ, {band} (cosine-series truncation of E and the in-plane q the line drops)"),
        );
    }
    if let Some(v) = ro.chen_tan_tip_eq39_rel_max {
        ctx.check(
            "frequency_chen_tan_tip_eq39_rel_max",
            v,
            format!("the same for the paper's Eq (39) coupling, {band} (its modal sum converges as 1/nz)"),
        );
    }
}

/// FD against exact, the low-frequency circuit, the charging corner and
/// time, and the model's phase.
fn emit_checks(ctx: &mut Ctx, sweep: &Sweep, circuit: &Circuit) {
    let cfg = &ctx.scene.frequency;
    if let Some(fd_rel_max) = sweep.fd_vs_exact_rel_max {
        ctx.check(
            "frequency_fd_vs_exact_z_rel_max",
            fd_rel_max,
            format!(
                "max over {} f of |Z_fd − Z_exact|/|Z_exact|, {} cells tanh-graded, first cell {:e} m",
                sweep.fs.len(),
                cfg.fd_cells_x,
                cfg.fd_first_cell_m
            ),
        );
    }
    if let (Some(&z0), Some(&f0)) = (sweep.z_exact.first(), sweep.fs.first()) {
        let s0 = C64::new(0.0, 2.0 * PI * f0);
        let zc = circuit.r_series_ohm + 1.0 / (s0 * circuit.c_farad);
        ctx.check(
            "frequency_low_f_rc_rel",
            (z0 - zc).norm() / z0.norm(),
            format!(
                "|Z_exact − (R + 1/(iωC))|/|Z| at f = {f0:e} Hz, R = R0 {}= {:e} Ω, C = {:e} F",
                if circuit.r_line_ohm > 0.0 {
                    "+ 2R_sL/(3W) "
                } else {
                    ""
                },
                circuit.r_series_ohm,
                circuit.c_farad
            ),
        );
    }
    ctx.check(
        "frequency_corner_hz",
        circuit.corner_hz,
        format!(
            "1/(2π R_bulk C), R_bulk = {:e} Ω, C = {:e} F (1D, E = 1)",
            circuit.r_bulk_ohm, circuit.c_farad
        ),
    );
    ctx.check(
        "frequency_rc_time_s",
        circuit.tau_pole_s,
        format!(
            "−1/s₁, slowest pole of D(s) (1D), {} bisections",
            circuit.pole_iterations
        ),
    );
    ctx.check(
        "frequency_rc_time_pole_vs_rc_rel",
        (circuit.tau_pole_s - circuit.tau_rc_s).abs() / circuit.tau_rc_s,
        format!(
            "|τ_pole − R_bulk C|/(R_bulk C), R_bulk C = {:e} s (expected ≈ 1/(2ah))",
            circuit.tau_rc_s
        ),
    );
    if let Some(dev) = sweep.model_phase_dev_deg {
        ctx.check(
            "frequency_model_phase_dev_deg_max",
            dev,
            "max over f of |arg Z_model + 90°| (no charging dynamics: a pure capacitance)",
        );
    }
}
