//! The `beam` stage: the elastica against exact references, the tolerance
//! sweep, the paper's closed form against Eq (63), and tip trajectories
//! driven by the model's moment.

mod closed_form;
pub mod config;
mod references;
mod trajectory;
mod validate;

use std::path::Path;

use super::cost::SECONDS_PER_SMALL_UNIT;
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

    fn work(&self, s: &Scene) -> Work {
        let units = 1e4 * s.beam.cases.len().max(1) as f64;
        Work {
            units,
            unit: "ODE steps",
            seconds: units * SECONDS_PER_SMALL_UNIT,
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
