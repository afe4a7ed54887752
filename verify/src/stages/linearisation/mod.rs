//! The `linearisation` stage: the nonlinear PNP, the nonlinear reference of
//! the dilute blocking model ([`ipmc3d::pnp`]), against the linearised
//! transport of \[paper Eq (12)\]
//! over the electrode voltage, steady and in time.
//!
//! - **Sweep.** Steady nonlinear and linear states at each voltage
//!   ([`ipmc3d::pnp::linearisation_sweep`]); the rows go to the report's top-level
//!   `linearisation` key, the extra columns to the series
//!   `linearisation_extra`.
//! - **Moment columns.** With `alpha0` given: the charge-eigenstress
//!   coupling σ = α0·ρ, M = α0 W ∫xρ dx, on both sides. Without it: the
//!   paper's coupling σ = σ0∇_A C⁺ \[paper Eq (39), (51)\] via
//!   [`Pnp1d::moment_eq39`](ipmc3d::pnp::Pnp1d::moment_eq39), which
//!   vanishes identically for the linear solution (C⁺ − C⁻ odd in x), so
//!   `moment_linear` and `tip_linear_m` are exactly 0 there and the moment
//!   ratio is not plotted.
//! - **Step.** The voltage step in time: the nonlinear electrode charge from
//!   [`Pnp1d::run`](ipmc3d::pnp::Pnp1d::run), the linear one from the exact
//!   1D blocking-electrode solution
//!   ([`ExactSolution`](ipmc3d::exact::ExactSolution), uniform electrodes,
//!   one mode, Talbot inversion with 24 nodes); and the scene's input (the
//!   paper's 2.3 V, 0.16 Hz sine by default) over `sine_periods` periods.

pub mod config;
mod validate;

mod step;
mod sweep;

use std::path::Path;

use super::cost::pnp1d;
use super::{Ctx, Memory, Scene, Stage, Work, PAPER_VOLTS};
use crate::error::Result;
use sweep::Sweep;
use validate::index_of;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "linearisation_q_ratio_at_2_3v",
    "linearisation_small_v_rate",
    "linearisation_c_plus_min_positive",
    "linearisation_equilibrium_rel",
    "linearisation_linear_c_plus_negative_above_v",
];

/// The `linearisation` stage.
pub struct LinearisationStage;

impl Stage for LinearisationStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// ~60 vectors of the nodes (fields kept at every output, the
    /// block-tridiagonal Newton system).
    fn memory(&self, s: &Scene) -> Memory {
        let c = &s.linearisation;
        let outputs = c.step.outputs as f64 + 60.0 * c.step.sine_periods;
        let mut m = Memory::default();
        m.consider(
            8.0 * (c.cells as f64 + 1.0) * (60.0 + 2.0 * outputs),
            "linearisation.cells",
        );
        m.with_plots(true)
    }

    /// What the stage solves, in Newton iterations of the 1D PNP per node
    /// ([`pnp1d`]): the continued steady sweep over the voltages (each
    /// beside its linear solve, negligible), the adaptive step run and, when
    /// the scene's input is a sine, `sine_periods` periods of it; plus the
    /// two plots.
    fn work(&self, s: &Scene) -> Work {
        let c = &s.linearisation;
        let n = c.cells as f64 + 1.0;
        let sine = match s.input {
            ipmc3d::signal::VoltageInput::Sine { .. } => c.step.sine_periods,
            _ => 0.0,
        };
        let iterations =
            c.voltages.len() as f64 * pnp1d::STEADY + pnp1d::STEP_RUN + sine * pnp1d::SINE_PERIOD;
        pnp1d::work(n * iterations, self.files(s).len())
    }

    fn files(&self, _s: &Scene) -> Vec<String> {
        vec![
            "linearisation_ratio.png".into(),
            "linearisation_step.png".into(),
        ]
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Observed rate log(e₂/e₁)/log(v₂/v₁), least squares over the points.
///
/// A least-squares slope over every point (three in the default scenes),
/// not a rate between two levels: `ConvergenceTable` has no such formula.
fn log_slope(v: &[f64], e: &[f64]) -> f64 {
    let n = v.len() as f64;
    let (x, y): (Vec<f64>, Vec<f64>) = v.iter().zip(e).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Runs the stage: the steady sweep, its checks, the report rows and the
/// ratio plot, then the time runs and their plot.
fn run(ctx: &mut Ctx) -> Result<()> {
    let sweep = sweep::compute(ctx.scene)?;
    record_regime(ctx, &sweep)?;
    emit_checks(ctx, &sweep);
    ctx.report.set_linearisation(&sweep.rows)?;
    ctx.series("linearisation", "linearisation_extra", &sweep.extra)?;
    sweep::ratio_plot(ctx, &sweep.rows, sweep.vt)?;
    let runs = step::compute(ctx.scene, &sweep.pnp)?;
    step::plot(ctx, &runs)?;
    ctx.series("linearisation", "linearisation_step", &runs)
}

/// What the regime assessment reads: the linear counterpart's smallest C⁺
/// at every voltage (on the face the cations leave, x = h·sign V; steady
/// state, recorded at t = 0), and the PNP's and the linear counterpart's
/// moments as tips.
fn record_regime(ctx: &mut Ctx, sw: &Sweep) -> Result<()> {
    let p = &ctx.scene.params;
    let beam = ipmc3d::beam::Beam::from_params(p, ctx.scene.beam.inertia)?;
    // Without alpha0 the rows' moments are the Eq (39) ones (0 for the linear solution).
    let eigenstress = ctx.scene.linearisation.alpha0.is_some();
    for (r, x) in sw.rows.iter().zip(&sw.extra) {
        ctx.record_tip("pnp_paper_eq39", x.moment_eq39_nonlinear, &beam, Some(p.h));
        if eigenstress {
            ctx.record_tip(
                "pnp_charge_eigenstress",
                r.moment_nonlinear,
                &beam,
                Some(p.h),
            );
            ctx.record_tip(
                "linear_1d_charge_eigenstress",
                r.moment_linear,
                &beam,
                Some(p.h),
            );
        }
    }
    let worst = sw
        .extra
        .iter()
        .min_by(|a, b| a.c_plus_min_linear.total_cmp(&b.c_plus_min_linear));
    if let Some(x) = worst {
        let at = [p.h.copysign(x.v), 0.0, 0.0, 0.0];
        let n = sw.extra.len();
        ctx.c_plus_min(
            "linear_1d",
            x.c_plus_min_linear,
            at,
            &format!("the closed-form linear steady state at every one of the sweep's {n} voltages (its extreme is on the electrode face; steady state, t recorded as 0)"),
        );
    }
    Ok(())
}

/// The stage's checks on the steady sweep.
fn emit_checks(ctx: &mut Ctx, sw: &Sweep) {
    let cfg = &ctx.scene.linearisation;
    let (rows, extra, vt) = (&sw.rows, &sw.extra, sw.vt);
    if let Some(i) = index_of(&cfg.voltages, PAPER_VOLTS) {
        let r = &rows[i];
        ctx.check(
            "linearisation_q_ratio_at_2_3v",
            r.q_nonlinear / r.q_linear,
            format!(
                "q_nonlinear/q_linear at 2.3 V = {:.1} RT/F: {:.4e} / {:.4e} C/m² ({} cells)",
                PAPER_VOLTS / vt,
                r.q_nonlinear,
                r.q_linear,
                cfg.cells
            ),
        );
    }
    let small: Vec<(f64, f64)> = rows
        .iter()
        .zip(extra)
        .take(3)
        .map(|(r, x)| (r.v, (r.q_nonlinear / x.q_linear_same_grid - 1.0).abs()))
        .collect();
    let (sv, se): (Vec<f64>, Vec<f64>) = small.iter().copied().unzip();
    ctx.check(
        "linearisation_small_v_rate",
        log_slope(&sv, &se),
        format!(
            "slope of log|q_nl/q_lin − 1| vs log V over V = {sv:?} V (errors {se:.3?}; linear on the same grid, so the grid error cancels); q odd in V ⇒ 2"
        ),
    );
    let cmin = rows
        .iter()
        .map(|r| r.c_plus_min)
        .fold(f64::INFINITY, f64::min);
    ctx.check(
        "linearisation_c_plus_min_positive",
        cmin,
        format!(
            "min over the sweep of the nonlinear min C⁺ [mol/m³] (linear min C⁺ at the top voltage: {:.3e})",
            extra.last().map_or(0.0, |x| x.c_plus_min_linear)
        ),
    );
    let eq_rel = rows
        .iter()
        .zip(extra)
        .map(|(r, x)| (r.q_nonlinear - x.q_equilibrium).abs() / x.q_equilibrium)
        .fold(0.0, f64::max);
    ctx.check(
        "linearisation_equilibrium_rel",
        eq_rel,
        format!(
            "max over V of |q_nonlinear − q_equilibrium|/q_equilibrium (independent Boltzmann equilibrium; FV grid error, order 2, {} cells)",
            cfg.cells
        ),
    );
    if let Some((k, crossing)) = sweep::linear_c_plus_zero(extra) {
        ctx.check(
            "linearisation_linear_c_plus_negative_above_v",
            crossing,
            format!(
                "V [V] above which the linear min C⁺ < 0 (interpolated between sweep points; linear in V); 2RT/F = {:.4e} V; first negative sweep point {:.4e} V",
                2.0 * vt,
                extra[k].v
            ),
        );
    }
}
