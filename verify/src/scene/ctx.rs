//! What a stage writes into: the report under construction, the scene's
//! tolerances, probe values and the output directory.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::schema::Scene;
use crate::error::Result;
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
}

impl<'a> Ctx<'a> {
    /// A context writing to `dir`.
    pub fn new(scene: &'a Scene, dir: &Path) -> Self {
        Ctx {
            scene,
            dir: dir.to_path_buf(),
            report: Report::new(scene.name.clone(), scene.description.clone()),
            probes: BTreeMap::new(),
        }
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
        self.report.push_check(c.with_note(note));
    }

    /// Records a yes/no outcome.
    pub fn check_holds(&mut self, name: &str, pass: bool, note: impl Into<String>) {
        self.report.push_check(Check::holds(name, pass, note));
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
