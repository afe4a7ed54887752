//! Running a scene: stage by stage, each timed; a failing stage is recorded
//! and the others still run. The report and plots land atomically.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::load::{read_json, typed};
use super::validate::validate;
use crate::atomic::remove_stale_temps;
use crate::error::{scene_error, Error, Result};
use crate::interrupt;
use crate::json_patch::merge_patch;
use crate::report::{ProbeResult, Report};
use crate::stages::{emits, Ctx, Scene, StageId};

/// Does `stage` emit a check called `name`?
pub fn stage_emits(stage: StageId, name: &str) -> bool {
    emits(stage.name(), stage.stage().checks(), name)
}

/// Can a stage of `scene` produce a check called `name`?
pub fn produces_check(scene_stages: &[StageId], name: &str) -> bool {
    scene_stages.iter().any(|&s| stage_emits(s, name))
}

/// Reads, patches (`quick`) and validates a scene file.
pub fn load_scene(file: &Path, quick: bool) -> Result<Scene> {
    let mut value = read_json(file)?;
    super::json_schema::strip_schema_key(&mut value)
        .map_err(|m| scene_error(file, super::json_schema::SCHEMA_KEY, m))?;
    if quick {
        if let Some(patch) = value.get("quick").cloned() {
            merge_patch(&mut value, &patch);
        }
    }
    let mut scene: Scene = typed(file, value)?;
    let stages = scene.stages.clone();
    validate(file, &mut scene, &|n| produces_check(&stages, n))?;
    Ok(scene)
}

/// What a finished scene left.
pub struct SceneOutcome {
    /// The report (also written to `dir/report.json`).
    pub report: Report,
    /// `results/<scene>/`.
    pub dir: PathBuf,
    /// Path of the report file.
    pub report_file: PathBuf,
}

/// Runs every stage of `scene` writing into `out/<scene.name>/`; `progress`
/// is told each stage's name as it starts. When an interrupt is requested
/// ([`crate::interrupt`]) the scene stops at the next safe point with the
/// interrupt error and writes no report: the previous `report.json` (if
/// any) stays as it was. Plots of stages that finished before the stop are
/// whole files of this run.
pub fn run_scene(scene: &Scene, out: &Path, progress: &dyn Fn(&str)) -> Result<SceneOutcome> {
    let dir = out.join(&scene.name);
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io {
        path: dir.clone(),
        source,
    })?;
    remove_stale_temps(&dir)?;
    let mut ctx = Ctx::new(scene, &dir);
    ctx.report.set_params(&scene.params)?;
    let total = Instant::now();
    let estimates = super::resources::estimates(scene);
    for (i, (&stage, est)) in scene.stages.iter().zip(&estimates).enumerate() {
        interrupt::check(
            &format!("scene {} (next stage: {})", scene.name, stage.name()),
            i,
        )?;
        progress(stage.name());
        ctx.stage = Some((stage, stage.stage().checks()));
        let rss = super::resources::PeakRss::start();
        let t0 = Instant::now();
        let outcome = stage.stage().run(&mut ctx);
        // Interrupted inside (or at the end of) the stage: the scene stops
        // here and writes no report, so its previous report stays whole.
        let outcome = match outcome {
            Err(e) if interrupt::is_interrupt(&e) => return Err(e),
            o => o,
        };
        interrupt::check(
            &format!("scene {} (after stage {})", scene.name, stage.name()),
            i + 1,
        )?;
        let name = format!("{}_completed", stage.name());
        match outcome {
            Ok(()) => ctx.check_holds(&name, true, ""),
            Err(e) => {
                ctx.report.push_error(stage.name(), &e);
                ctx.check_holds(&name, false, e.to_string());
            }
        }
        let seconds = t0.elapsed().as_secs_f64();
        ctx.report.set_seconds(stage.name(), seconds)?;
        ctx.report.set_resources(
            stage.name(),
            super::resources::StageResources {
                memory_estimate_bytes: est.memory_bytes,
                work_estimate: est.work,
                seconds,
                peak_rss_bytes: rss.peak_bytes(),
            },
        )?;
    }
    ctx.stage = None;
    ctx.report
        .set_seconds("total", total.elapsed().as_secs_f64())?;
    // A tolerance given for a check no stage produced is a failure, not silence.
    let missing: Vec<String> = scene
        .checks
        .keys()
        .filter(|k| !ctx.report.checks.iter().any(|c| &c.name == *k))
        .cloned()
        .collect();
    for k in missing {
        ctx.check_holds(
            &k,
            false,
            "not computed (its stage failed or did not produce it)",
        );
    }
    super::regime::assess(&mut ctx);
    for pr in &scene.probes {
        let values = ctx.probes.remove(&pr.name).unwrap_or_default();
        ctx.report.add_probe(
            "probes",
            ProbeResult {
                name: pr.name.clone(),
                x: pr.x,
                y: pr.y,
                z: pr.z,
                t: pr.t,
                values,
            },
        )?;
    }
    let report_file = ctx.report.write(&dir)?;
    Ok(SceneOutcome {
        report: ctx.report,
        dir,
        report_file,
    })
}
