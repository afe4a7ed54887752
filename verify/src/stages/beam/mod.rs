//! The `beam` stage: the elastica against exact references, the tolerance
//! sweep, the paper's closed form against Eq (63), and tip trajectories
//! driven by the model's moment.

mod closed_form;
pub mod config;
mod references;
mod trajectory;
mod validate;

use std::path::Path;

use super::cost::{SECONDS_PER_ELASTICA_SOLVE, SECONDS_PER_MOMENT_POINT, SECONDS_PER_PLOT};
use super::{Ctx, Memory, Scene, Stage, Work};
use crate::error::Result;
use config::BeamCase;
use ipmc3d::beam::{Beam, Tolerance};

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "beam_arc_*",
    "beam_tip_load_*",
    "beam_tolerance_*",
    "beam_closed_form_*",
    "beam_trajectory_*",
    "beam_yi_*",
];

/// Elastica solves per tip load of the estimate: the shooting of the
/// committed `beam-references` took 4–12 Newton iterations (mean 7.3) for
/// α = 0.1 … 10.
const SHOOTING_SOLVES: f64 = 8.0;

/// The `beam` stage.
pub struct BeamStage;

impl Stage for BeamStage {
    fn checks(&self) -> &'static [&'static str] {
        CHECKS
    }

    /// The tolerance and the cases are checked in every scene.
    fn validate(&self, file: &Path, s: &mut Scene) -> Result<()> {
        validate::validate(file, s)
    }

    /// 1D data only; the tolerance sweep and the trajectories plot.
    fn memory(&self, s: &Scene) -> Memory {
        Memory::default().with_plots(s.beam.cases.iter().any(|c| {
            matches!(
                c,
                BeamCase::ToleranceSweep { .. } | BeamCase::Trajectory { .. }
            )
        }))
    }

    /// Elastica solves and moment-table points, case by case: one solve per
    /// κL and per tolerance, [`SHOOTING_SOLVES`] per tip load; per sample
    /// of a trajectory (every input × [`trajectory::sample_times`]) two
    /// solves (Eq 51, Eq 52) on two moment tables of
    /// [`trajectory::Z_INTERVALS`] + 1 points; plus one plot panel for the
    /// tolerance sweep and three for the trajectories.
    fn work(&self, s: &Scene) -> Work {
        let (mut solves, mut points, mut panels) = (0.0, 0.0, 0.0);
        for case in &s.beam.cases {
            match case {
                BeamCase::UniformMoment { kappa_l } => solves += kappa_l.len() as f64,
                BeamCase::TipLoad { alpha } => solves += SHOOTING_SOLVES * alpha.len() as f64,
                BeamCase::ToleranceSweep { tolerances } => {
                    solves += tolerances.len() as f64;
                    panels += 1.0;
                }
                BeamCase::Trajectory { times, inputs, dt } => {
                    let samples =
                        (inputs.len().max(1) * trajectory::sample_times(times, *dt).len()) as f64;
                    solves += 2.0 * samples;
                    points += 2.0 * samples * (trajectory::Z_INTERVALS + 1) as f64;
                    panels += 3.0;
                }
                BeamCase::ClosedForm { times, .. } => points += times.len() as f64,
            }
        }
        Work {
            units: solves + points,
            unit: "elastica solves + moment-table points",
            seconds: solves * SECONDS_PER_ELASTICA_SOLVE
                + points * SECONDS_PER_MOMENT_POINT
                + panels * SECONDS_PER_PLOT,
        }
    }

    fn files(&self, s: &Scene) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for c in &s.beam.cases {
            let f = match c {
                BeamCase::ToleranceSweep { .. } => "beam_tolerance.png",
                BeamCase::Trajectory { .. } => "tip_trajectories.png",
                _ => continue,
            };
            if !out.iter().any(|o| o == f) {
                out.push(f.to_string());
            }
        }
        out
    }

    fn run(&self, ctx: &mut Ctx) -> Result<()> {
        run(ctx)
    }
}

/// Runs the stage.
fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let beam = Beam::from_params(p, s.beam.inertia)?;
    for r in ipmc3d::params::InertiaReading::ALL {
        ctx.check(
            &format!("beam_yi_{}", r.name()),
            p.young * r.inertia(p.h, p.w, p.l),
            format!(
                "YI with I of Eq (60) read as {} [N·m² for the standard reading]",
                r.name()
            ),
        );
    }
    let tol = Tolerance::new(s.beam.tolerance)?;
    for case in &s.beam.cases {
        match case {
            BeamCase::UniformMoment { kappa_l } => references::uniform(ctx, &beam, kappa_l, &tol)?,
            BeamCase::TipLoad { alpha } => references::tip_load(ctx, alpha, &tol)?,
            BeamCase::ToleranceSweep { tolerances } => {
                references::tolerance_sweep(ctx, tolerances)?
            }
            BeamCase::ClosedForm { times, moment } => closed_form::run(ctx, &beam, times, *moment)?,
            BeamCase::Trajectory { times, inputs, dt } => {
                trajectory::run(ctx, &beam, &trajectory::sample_times(times, *dt), inputs)?
            }
        }
    }
    Ok(())
}
