//! Running a scene: stage by stage, each timed; a failing stage is recorded
//! and the others still run. The report and plots land atomically.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::ctx::{emits, Ctx};
use super::load::{merge_patch, read_json, typed};
use super::schema::{Scene, Stage};
use super::validate::validate;
use super::{
    beam, claims, coupling_tips, extremes, fd, frequency, linearisation, pareto, series, stability,
};
use crate::atomic::remove_stale_temps;
use crate::error::{Error, Result};
use crate::interrupt;
use crate::report::{ProbeResult, Report};

/// The check names (a trailing `*` is a prefix pattern) `stage` emits: the
/// one list that the emitting sites are held to (`Ctx::check`) and that a
/// scene's limits are validated against.
pub fn stage_checks(stage: Stage) -> &'static [&'static str] {
    match stage {
        Stage::Claims => claims::CHECKS,
        Stage::Series => series::CHECKS,
        Stage::Fd => fd::CHECKS,
        Stage::Beam => beam::CHECKS,
        Stage::Stability => stability::CHECKS,
        Stage::Extremes => extremes::CHECKS,
        Stage::Pareto => pareto::CHECKS,
        Stage::Linearisation => linearisation::CHECKS,
        Stage::Frequency => frequency::CHECKS,
        Stage::CouplingTips => coupling_tips::CHECKS,
    }
}

/// Does `stage` emit a check called `name`?
pub fn stage_emits(stage: Stage, name: &str) -> bool {
    emits(stage, stage_checks(stage), name)
}

/// Can a stage of `scene` produce a check called `name`?
pub fn produces_check(scene_stages: &[Stage], name: &str) -> bool {
    scene_stages.iter().any(|&s| stage_emits(s, name))
}

/// Reads, patches (`quick`) and validates a scene file.
pub fn load_scene(file: &Path, quick: bool) -> Result<Scene> {
    let mut value = read_json(file)?;
    super::json_schema::strip_schema_key(&mut value)
        .map_err(|m| super::load::scene_error(file, super::json_schema::SCHEMA_KEY, m))?;
    if quick {
        if let Some(patch) = value.get("quick").cloned() {
            merge_patch(&mut value, &patch);
        }
    }
    let mut scene: Scene = typed(file, value)?;
    scene.fd_levels = validate(file, &scene, &|n| produces_check(&scene.stages, n))?;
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
        ctx.stage = Some((stage, stage_checks(stage)));
        let rss = super::resources::PeakRss::start();
        let t0 = Instant::now();
        let outcome = match stage {
            Stage::Claims => claims::run(&mut ctx),
            Stage::Series => series::run(&mut ctx),
            Stage::Fd => fd::run(&mut ctx),
            Stage::Beam => beam::run(&mut ctx),
            Stage::Stability => stability::run(&mut ctx),
            Stage::Extremes => extremes::run(&mut ctx),
            Stage::Pareto => pareto::run(&mut ctx),
            Stage::Linearisation => linearisation::run(&mut ctx),
            Stage::Frequency => frequency::run(&mut ctx),
            Stage::CouplingTips => coupling_tips::run(&mut ctx),
        };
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
    super::validity::assess(&mut ctx);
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
