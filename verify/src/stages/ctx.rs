//! What a stage writes into: the report under construction, the scene's
//! tolerances, probe values, the output directory, and what the regime
//! assessment after the stages reads (C⁺ minima, tip bends, double-layer
//! settings).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use ipmc3d::beam::Beam;
use ipmc3d::pnp::DoubleLayer;

use super::{emits, Scene, StageId};
use crate::error::Result;
use crate::report::regime::mechanics::TipStrain;
use crate::report::regime::{FieldMinimum, RegimeStatement, SampleAt};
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
    /// `regime::assess` after the stages).
    pub c_plus: Vec<FieldMinimum>,
    /// The largest bend of each stage's and source's tips (behind a mutex so
    /// that engines holding `&Ctx` record too; see [`Ctx::record_tip`]).
    pub tips: Mutex<Vec<TipStrain>>,
    /// The double-layer settings the stages ran (see [`Ctx::record_double_layer`]).
    pub double_layer: RegimeStatement,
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
            tips: Mutex::new(Vec::new()),
            double_layer: RegimeStatement::default(),
        }
    }

    /// Records a tip of the running stage: the strip `beam`, of half
    /// thickness `h` \[m\] (`None` for a dimensionless reference beam),
    /// bent by a moment of largest magnitude `moment` \[N·m\] along it.
    /// Keeps, per stage and `source`, the largest |M|, κL = |M|L/(YI) and
    /// surface strain h·κ (read by `regime::assess`, check
    /// `mechanical_validity`). A non-finite moment is not a bend and is
    /// left to the stage's own error.
    pub fn record_tip(&self, source: &str, moment: f64, beam: &Beam, h: Option<f64>) {
        let m = moment.abs();
        if !m.is_finite() {
            return;
        }
        let kappa = m / beam.yi;
        let kappa_l = kappa * beam.length;
        let strain = h.map(|h| h * kappa);
        let stage = self.stage.map_or("", |s| s.0.name());
        let mut tips = self.tips.lock().unwrap_or_else(|e| e.into_inner());
        let found = tips
            .iter_mut()
            .find(|t| t.stage == stage && t.source == source && t.h == h);
        match found {
            Some(t) => {
                t.tips += 1;
                if kappa_l > t.kappa_l_max {
                    // The strip of the largest bend.
                    (t.length, t.yi) = (beam.length, beam.yi);
                }
                t.moment_max = t.moment_max.max(m);
                t.kappa_l_max = t.kappa_l_max.max(kappa_l);
                t.surface_strain_max = match (t.surface_strain_max, strain) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                };
            }
            None => tips.push(TipStrain {
                scene: self.scene.name.clone(),
                stage: stage.into(),
                source: source.into(),
                tips: 1,
                moment_max: m,
                kappa_l_max: kappa_l,
                surface_strain_max: strain,
                h,
                length: beam.length,
                yi: beam.yi,
            }),
        }
    }

    /// [`Ctx::record_tip`] for a moment table M(z_k) along the strip: its
    /// largest |M|.
    pub fn record_tip_table(&self, source: &str, moments: &[f64], beam: &Beam, h: Option<f64>) {
        let m = moments.iter().fold(0.0f64, |a, m| a.max(m.abs()));
        self.record_tip(source, m, beam, h);
    }

    /// Records that the running stage ran the double-layer options `dl`
    /// (stated in the report's `validity.regime`; all off is the dilute
    /// blocking model and records nothing).
    pub fn record_double_layer(&mut self, dl: &DoubleLayer) {
        let r = &mut self.double_layer;
        if let Some(s) = dl.stern {
            let v = r.stern.get_or_insert_with(Vec::new);
            if !v.contains(&s) {
                v.push(s);
            }
        }
        if let Some(s) = dl.steric {
            let v = r.steric.get_or_insert_with(Vec::new);
            if !v.contains(&s) {
                v.push(s);
            }
        }
        if let Some(f) = dl.faradaic {
            let v = r.faradaic.get_or_insert_with(Vec::new);
            if !v.contains(&f) {
                v.push(f);
            }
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

    #[test]
    fn ctx_record_tip_keeps_largest_bend_per_source() {
        let scene: Scene = serde_json::from_str(r#"{"name": "t", "stages": ["beam"]}"#).unwrap();
        let dir = std::env::temp_dir();
        let mut ctx = Ctx::new(&scene, &dir);
        ctx.stage = Some((StageId::Beam, StageId::Beam.stage().checks()));
        let beam = Beam::new(2.0, 0.5).unwrap();
        ctx.record_tip_table("model", &[0.1, -0.4, 0.2], &beam, Some(1e-3));
        ctx.record_tip("model", 0.3, &beam, Some(1e-3));
        ctx.record_tip("model", f64::NAN, &beam, Some(1e-3));
        ctx.record_tip("reference", 2.0, &Beam::new(1.0, 1.0).unwrap(), None);
        let tips = ctx.tips.lock().unwrap();
        assert_eq!(tips.len(), 2);
        let m = &tips[0];
        assert_eq!(
            (m.stage.as_str(), m.source.as_str(), m.tips),
            ("beam", "model", 2)
        );
        // |M| = 0.4, κ = 0.4/2 = 0.2 /m: κL = 0.1, h·κ = 2e-4.
        assert_eq!(m.moment_max, 0.4);
        approx::assert_relative_eq!(m.kappa_l_max, 0.1, max_relative = 1e-15);
        approx::assert_relative_eq!(m.surface_strain_max.unwrap(), 2e-4, max_relative = 1e-15);
        assert_eq!(
            (tips[1].kappa_l_max, tips[1].surface_strain_max),
            (2.0, None)
        );
    }

    #[test]
    fn ctx_record_double_layer_lists_each_setting_once() {
        use ipmc3d::pnp::{Steric, Stern};
        let scene: Scene = serde_json::from_str(r#"{"name": "t", "stages": ["beam"]}"#).unwrap();
        let dir = std::env::temp_dir();
        let mut ctx = Ctx::new(&scene, &dir);
        ctx.record_double_layer(&DoubleLayer::default());
        assert_eq!(ctx.double_layer, RegimeStatement::default());
        let dl = DoubleLayer {
            stern: Some(Stern { delta: 1.0 }),
            steric: Some(Steric { nu: 0.1 }),
            ..DoubleLayer::default()
        };
        ctx.record_double_layer(&dl);
        ctx.record_double_layer(&dl);
        let r = std::mem::take(&mut ctx.double_layer).stated();
        assert_eq!(r.stern, Some(vec![Stern { delta: 1.0 }]));
        assert!(r.faradaic.is_none());
        assert_eq!(
            r.statement,
            "double layer as set: Stern layer δ = 1, steric limit ν = 0.1, no electrolysis (Faradaic leak)"
        );
    }
}
