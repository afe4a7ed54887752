//! What a stage writes into: the report under construction, the scene's
//! tolerances, probe values and the output directory.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::{emits, Scene, StageId};
use crate::error::Result;
use crate::report::regime::{FieldMinimum, SampleAt};
use crate::report::{Check, Report};

/// The running scene.
pub struct Ctx<'a> {
    /// The scene (after the `--quick` patch, if any).
    pub scene: &'a Scene,
    /// `results/<scene>/`.
    pub dir: PathBuf,
    /// The report being built.
    pub report: Report,
    /// Probe values by probe name, then `<quantity>_<source>`.
    pub probes: BTreeMap<String, BTreeMap<String, f64>>,
    /// The stage now running and its check names (enforced by [`Ctx::check`]), if any.
    pub stage: Option<(StageId, &'static [&'static str])>,
    /// The smallest C⁺ of each linear field a stage computed (read by
    /// `validity::assess` after the stages).
    pub c_plus: Vec<FieldMinimum>,
}

impl<'a> Ctx<'a> {
    /// A context writing to `dir`.
    pub fn new(scene: &'a Scene, dir: &Path) -> Self {
        Ctx {
            scene,
            dir: dir.to_path_buf(),
            report: Report::new(scene.name.clone(), scene.description.clone()),
            probes: BTreeMap::new(),
            stage: None,
            c_plus: Vec::new(),
        }
    }

    /// Records the smallest C⁺ \[mol/m³\] of the linear field `source` of
    /// the running stage, found at `(x, y, z, t)`; `sampled` says over what.
    pub fn c_plus_min(&mut self, source: &str, c_plus: f64, at: [f64; 4], sampled: &str) {
        let [x, y, z, t] = at;
        self.c_plus.push(FieldMinimum {
            c_plus_min: c_plus,
            at: SampleAt {
                scene: self.scene.name.clone(),
                stage: self.stage.map_or("", |s| s.0.name()).into(),
                source: source.into(),
                x,
                y,
                z,
                t,
            },
            sampled: sampled.into(),
        });
    }

    /// Records the measurement `name` = `value`, judged by the scene's limit
    /// for that name if it has one, else recorded for information.
    pub fn check(&mut self, name: &str, value: f64, note: impl AsRef<str>) {
        let c = match self.scene.checks.get(name) {
            Some(l) => match (l.max, l.min) {
                (Some(max), None) => Check::at_most(name, value, max),
                (None, Some(min)) => Check::at_least(name, value, min),
                (Some(max), Some(min)) => {
                    let mut c = Check::at_most(name, value, max);
                    c.pass &= value >= min;
                    c.with_note(format!("and ≥ {min:e}"))
                }
                (None, None) => Check::info(name, value),
            },
            None => Check::info(name, value),
        };
        self.push(c.with_note(note));
    }

    /// Adds `c` to the report; a name outside the running stage's check list
    /// (the list scenes' limits are validated against) is an internal error
    /// and fails the check instead of passing unnoticed.
    fn push(&mut self, c: Check) {
        match self.stage {
            Some((stage, names)) if !emits(stage.name(), names, &c.name) => {
                let note = format!(
                    "internal error: `{}` is not in the {} stage's check list",
                    c.name,
                    stage.name()
                );
                let mut c = c.with_note(note);
                c.pass = false;
                self.report.push_check(c);
            }
            _ => self.report.push_check(c),
        }
    }

    /// Records a yes/no outcome.
    pub fn check_holds(&mut self, name: &str, pass: bool, note: impl Into<String>) {
        self.push(Check::holds(name, pass, note));
    }

    /// The path of plot `file` in the scene directory; registers it in the report.
    pub fn plot(&mut self, file: &str) -> PathBuf {
        self.report.add_plot(file);
        self.dir.join(file)
    }

    /// Records `key` = `value` at probe `probe`.
    pub fn probe_value(&mut self, probe: &str, key: &str, value: f64) {
        self.probes
            .entry(probe.to_string())
            .or_default()
            .insert(key.to_string(), value);
    }

    /// Records the numbers behind a plot.
    pub fn series<T: serde::Serialize + ?Sized>(
        &mut self,
        stage: &str,
        name: &str,
        data: &T,
    ) -> Result<()> {
        self.report.add_series(stage, name, data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ctx_check_outside_stage_list_fails() {
        let scene: Scene = serde_json::from_str(r#"{"name": "t", "stages": ["fd"]}"#).unwrap();
        let dir = std::env::temp_dir();
        let mut ctx = Ctx::new(&scene, &dir);
        ctx.stage = Some((StageId::Fd, StageId::Fd.stage().checks()));
        ctx.check("fd_charge_drift", 1e-16, "listed");
        ctx.check("fd_tip_gap_sine", 0.5, "listed by prefix");
        ctx.check("series_error_max", 1.0, "another stage's name");
        let pass: Vec<bool> = ctx.report.checks.iter().map(|c| c.pass).collect();
        assert_eq!(pass, [true, true, false]);
        assert!(ctx.report.checks[2]
            .note
            .contains("not in the fd stage's check list"));
    }
}
