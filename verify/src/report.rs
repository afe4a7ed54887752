//! The per-scene report (`results/<scene>/report.json`) and its writer.
//!
//! The JSON layout is part of the interface contract (`shared/DESIGN.md`):
//! `scene`, `checks` (each `name`, `value`, `limit`, `pass`), per-stage
//! wall `seconds`, the plot file names, the numbers behind every plot
//! (`series`), the probe values keyed `<quantity>_<source>`, the stage errors,
//! and the parameters used.
//!
//! ## Non-finite numbers
//!
//! `serde_json` writes NaN and ±inf as `null`, which would turn a broken
//! number into a silent gap. So:
//!
//! - **Checks**: a non-finite measured value (or limit) still produces a
//!   check — it is a real outcome that belongs in the ledger — but a
//!   *failing* one, with `value: null` and a note saying what the number was
//!   (`"value is NaN"`). A check can never pass on a non-finite number.
//! - **Everything else** (`seconds`, `series`, `probes`, `params`): a
//!   non-finite number is refused at insert time with
//!   [`Error::NonFinite`] naming the stage and the quantity (for series and
//!   params, the JSON path of the first offending number).
//!
//! Reports are written atomically ([`crate::atomic`]).

// Units in brackets (`[m]`, `[V]`) and reference keys are text, not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod captions;
mod finite;
pub mod html;
pub mod regime;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::error::{finite, Error, Result};

/// How a check compares its value with its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Comparison {
    /// Pass when value ≤ limit (residuals, errors).
    LessEq,
    /// Pass when value ≥ limit (orders of accuracy, margins).
    GreaterEq,
    /// Recorded for information; passes unless the value is non-finite.
    Info,
}

impl Comparison {
    /// Every comparison.
    pub const ALL: [Comparison; 3] = [Comparison::LessEq, Comparison::GreaterEq, Comparison::Info];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Comparison::LessEq => "less_eq",
            Comparison::GreaterEq => "greater_eq",
            Comparison::Info => "info",
        }
    }
}

/// One named check: a measured value, its limit and the verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Check name, e.g. `eq16_residual_printed`.
    pub name: String,
    /// Measured value; `None` if the measurement was non-finite or absent.
    pub value: Option<f64>,
    /// Limit; `None` for [`Comparison::Info`] checks.
    pub limit: Option<f64>,
    /// How value and limit are compared.
    pub comparison: Comparison,
    /// The verdict.
    pub pass: bool,
    /// Free text: what was measured, or why the check failed.
    pub note: String,
}

fn describe_non_finite(v: f64) -> &'static str {
    if v.is_nan() {
        "NaN"
    } else if v > 0.0 {
        "+inf"
    } else {
        "-inf"
    }
}

impl Check {
    fn compare(name: &str, value: f64, limit: f64, comparison: Comparison) -> Check {
        let mut notes = Vec::new();
        let v = if value.is_finite() {
            Some(value)
        } else {
            notes.push(format!("value is {}", describe_non_finite(value)));
            None
        };
        let l = if limit.is_finite() {
            Some(limit)
        } else {
            notes.push(format!("limit is {}", describe_non_finite(limit)));
            None
        };
        let pass = match (v, l) {
            (Some(v), Some(l)) => match comparison {
                Comparison::LessEq => v <= l,
                Comparison::GreaterEq => v >= l,
                Comparison::Info => true,
            },
            _ => false,
        };
        Check {
            name: name.to_string(),
            value: v,
            limit: l,
            comparison,
            pass,
            note: notes.join("; "),
        }
    }

    /// Passes when `value ≤ limit` (both finite).
    ///
    /// ```
    /// use ipmc3d_verify::report::Check;
    /// assert!(Check::at_most("residual", 1e-9, 1e-8).pass);
    /// let c = Check::at_most("residual", f64::NAN, 1e-8);
    /// assert!(!c.pass && c.value.is_none() && c.note == "value is NaN");
    /// ```
    pub fn at_most(name: &str, value: f64, limit: f64) -> Check {
        Check::compare(name, value, limit, Comparison::LessEq)
    }

    /// Passes when `value ≥ limit` (both finite).
    ///
    /// ```
    /// use ipmc3d_verify::report::Check;
    /// assert!(Check::at_least("order", 1.98, 1.9).pass);
    /// assert!(!Check::at_least("order", 1.5, 1.9).pass);
    /// ```
    pub fn at_least(name: &str, value: f64, limit: f64) -> Check {
        Check::compare(name, value, limit, Comparison::GreaterEq)
    }

    /// A value recorded for information (no limit); fails only if non-finite.
    ///
    /// ```
    /// use ipmc3d_verify::report::Check;
    /// assert_eq!(Check::info("cn_ringing", 0.99).value, Some(0.99));
    /// assert!(!Check::info("cn_ringing", f64::INFINITY).pass);
    /// ```
    pub fn info(name: &str, value: f64) -> Check {
        let mut c = Check::compare(name, value, 0.0, Comparison::Info);
        c.limit = None;
        c
    }

    /// A yes/no check without a number (e.g. "refused with a typed error").
    pub fn holds(name: &str, pass: bool, note: impl Into<String>) -> Check {
        Check {
            name: name.to_string(),
            value: None,
            limit: None,
            comparison: Comparison::Info,
            pass,
            note: note.into(),
        }
    }

    /// A failing check whose measurement raised `err` (the message is the note).
    pub fn failed(name: &str, comparison: Comparison, limit: Option<f64>, err: &Error) -> Check {
        Check {
            name: name.to_string(),
            value: None,
            limit: limit.filter(|l| l.is_finite()),
            comparison,
            pass: false,
            note: err.to_string(),
        }
    }

    /// Appends `note` to the check's note.
    pub fn with_note(mut self, note: impl AsRef<str>) -> Check {
        if !self.note.is_empty() {
            self.note.push_str("; ");
        }
        self.note.push_str(note.as_ref());
        self
    }
}

/// Every quantity a scene computed at one probe point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeResult {
    /// Probe name from the scene.
    pub name: String,
    /// Position x \[m\] (thickness, −h … h).
    pub x: f64,
    /// Position y \[m\] (width, 0 … W).
    pub y: f64,
    /// Position z \[m\] (length, 0 … L).
    pub z: f64,
    /// Time t \[s\].
    pub t: f64,
    /// Values keyed `<quantity>_<source>`, e.g. `phi_model`, `phi_fd` (SI units).
    pub values: BTreeMap<String, f64>,
}

/// A stage that failed with an error; the run continues with the next stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageError {
    /// Stage name.
    pub stage: String,
    /// The error's message.
    pub message: String,
}

/// One row of `frequency_response` (keys fixed by the interface contract
/// in `shared/DESIGN.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyRow {
    /// `exact`, `fd` or `model`.
    pub source: String,
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// |Z| \[Ω\].
    pub z_abs_ohm: f64,
    /// arg Z \[deg\].
    pub z_phase_deg: f64,
    /// |Q̂/V̂|/(WL) \[C/(m²·V)\].
    pub q_abs: f64,
    /// |tip/V̂| \[m/V\].
    pub tip_abs_m: f64,
    /// arg(tip/V̂) \[deg\].
    pub tip_phase_deg: f64,
}

/// One scene's report.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Report {
    /// Scene name.
    pub scene: String,
    /// One-line description of the scene.
    pub description: String,
    /// The checks, in the order they were made.
    pub checks: Vec<Check>,
    /// Wall time per stage \[s\].
    pub seconds: BTreeMap<String, f64>,
    /// Plot file names (relative to the report's directory).
    pub plots: Vec<String>,
    /// The numbers behind each plot, keyed by plot (or series) name.
    pub series: BTreeMap<String, serde_json::Value>,
    /// Probe values.
    pub probes: Vec<ProbeResult>,
    /// Stages that failed.
    pub errors: Vec<StageError>,
    /// The parameters the scene ran with.
    pub params: serde_json::Value,
    /// Per stage: estimated memory and work, wall time, measured peak RSS
    /// (estimated and measured by the scene runner).
    #[serde(default)]
    pub resources: BTreeMap<String, StageResources>,
    /// The `linearisation` stage's rows `{V, q_nonlinear, q_linear,
    /// c_plus_min, c_plus_max, moment_nonlinear, moment_linear,
    /// tip_nonlinear_m, tip_linear_m}` (SI; interface contract).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub linearisation: Vec<serde_json::Value>,
    /// The `frequency` stage's rows (absent when empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frequency_response: Vec<FrequencyRow>,
    /// The fd stage's gap decomposition rows `{step, changed, phi_diff_max,
    /// tip_amplitude_ratio, tip_phase_lag_deg, share_…}` (absent when empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gap_decomposition: Vec<serde_json::Value>,
    /// The `identify` stage's section `{estimates, correlation,
    /// weakest_direction, chi2_per_dof, iterations, converged, …}` (absent
    /// without the stage).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identify: Option<serde_json::Value>,
    /// The regime of the linear results (filled by the runner).
    #[serde(default)]
    pub validity: regime::Validity,
    /// The `double_layer` stage's section `{rows, small_signal, …}` (absent
    /// when the stage did not run; see that stage's module doc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub double_layer: Option<serde_json::Value>,
}

/// Converts `data` to JSON, refusing any non-finite float in it.
fn checked_value<T: Serialize + ?Sized>(
    stage: &str,
    name: &str,
    data: &T,
) -> Result<serde_json::Value> {
    let invalid = |m: String| Error::invalid(name, m, "a value serde can serialize to JSON");
    match finite::first_non_finite(data).map_err(invalid)? {
        Some(f) => Err(Error::non_finite(
            stage,
            &format!("{name}{}", if f.path == "." { "" } else { &f.path }),
            f.value,
        )),
        None => serde_json::to_value(data).map_err(|e| invalid(e.to_string())),
    }
}

impl Report {
    /// An empty report for `scene`.
    pub fn new(scene: impl Into<String>, description: impl Into<String>) -> Report {
        Report {
            scene: scene.into(),
            description: description.into(),
            params: serde_json::Value::Null,
            ..Report::default()
        }
    }

    /// Appends a check.
    pub fn push_check(&mut self, check: Check) {
        self.checks.push(check);
    }

    /// Records the wall time of `stage` \[s\]; non-finite or negative is refused.
    pub fn set_seconds(&mut self, stage: &str, seconds: f64) -> Result<()> {
        let s = finite(stage, "seconds", seconds)?;
        if s < 0.0 {
            return Err(Error::invalid(&format!("seconds.{stage}"), s, "≥ 0"));
        }
        self.seconds.insert(stage.to_string(), s);
        Ok(())
    }

    /// Records the cost of `stage` (every number must be finite and ≥ 0).
    pub fn set_resources(&mut self, stage: &str, r: StageResources) -> Result<()> {
        for (k, v) in [
            ("memory_estimate_bytes", r.memory_estimate_bytes),
            ("work_estimate", r.work_estimate),
            ("seconds", r.seconds),
            ("peak_rss_bytes", r.peak_rss_bytes),
        ] {
            if finite(stage, &format!("resources.{k}"), v)? < 0.0 {
                return Err(Error::invalid(&format!("resources.{stage}.{k}"), v, "≥ 0"));
            }
        }
        self.resources.insert(stage.to_string(), r);
        Ok(())
    }

    /// Records a plot file name.
    pub fn add_plot(&mut self, file_name: impl Into<String>) {
        self.plots.push(file_name.into());
    }

    /// Records the numbers behind a plot under `name`. Any non-finite float
    /// inside `data` is refused with [`Error::NonFinite`] whose quantity is
    /// `name` plus the JSON path, e.g. `error_xz.values[17]`.
    pub fn add_series<T: Serialize + ?Sized>(
        &mut self,
        stage: &str,
        name: &str,
        data: &T,
    ) -> Result<()> {
        let v = checked_value(stage, name, data)?;
        self.series.insert(name.to_string(), v);
        Ok(())
    }

    /// Records the `linearisation` rows (non-finite numbers refused, as for series).
    pub fn set_linearisation<T: Serialize>(&mut self, rows: &[T]) -> Result<()> {
        let v = checked_value("linearisation", "linearisation", rows)?;
        self.linearisation = match v {
            serde_json::Value::Array(a) => a,
            other => vec![other],
        };
        Ok(())
    }

    /// Records the `identify` section (non-finite numbers refused).
    pub fn set_identify<T: Serialize + ?Sized>(&mut self, section: &T) -> Result<()> {
        self.identify = Some(checked_value("identify", "identify", section)?);
        Ok(())
    }

    /// Records the `double_layer` section (non-finite numbers refused).
    pub fn set_double_layer<T: Serialize>(&mut self, section: &T) -> Result<()> {
        self.double_layer = Some(checked_value("double_layer", "double_layer", section)?);
        Ok(())
    }

    /// Records the gap decomposition rows (non-finite numbers refused).
    pub fn set_gap_decomposition<T: Serialize>(&mut self, rows: &[T]) -> Result<()> {
        let v = checked_value("fd", "gap_decomposition", rows)?;
        self.gap_decomposition = match v {
            serde_json::Value::Array(a) => a,
            other => vec![other],
        };
        Ok(())
    }

    /// Records a probe; its position, time and every value must be finite
    /// (the quantity named in the error is `probe <name>.<key>`).
    pub fn add_probe(&mut self, stage: &str, probe: ProbeResult) -> Result<()> {
        let q = |k: &str| format!("probe {}.{k}", probe.name);
        for (k, v) in [
            ("x", probe.x),
            ("y", probe.y),
            ("z", probe.z),
            ("t", probe.t),
        ] {
            finite(stage, &q(k), v)?;
        }
        for (k, v) in &probe.values {
            finite(stage, &q(k), *v)?;
        }
        self.probes.push(probe);
        Ok(())
    }

    /// Appends frequency-response rows; every number must be finite.
    pub fn add_frequency_rows(&mut self, stage: &str, rows: Vec<FrequencyRow>) -> Result<()> {
        checked_value(stage, "frequency_response", &rows)?;
        self.frequency_response.extend(rows);
        Ok(())
    }

    /// Records that `stage` failed with `err`.
    pub fn push_error(&mut self, stage: &str, err: &Error) {
        self.errors.push(StageError {
            stage: stage.to_string(),
            message: err.to_string(),
        });
    }

    /// Records the parameters (non-finite numbers refused, as for series).
    pub fn set_params<T: Serialize + ?Sized>(&mut self, params: &T) -> Result<()> {
        self.params = checked_value("params", "params", params)?;
        Ok(())
    }

    /// True when every check passes and no stage failed.
    pub fn all_pass(&self) -> bool {
        self.errors.is_empty() && self.checks.iter().all(|c| c.pass)
    }

    /// Writes `dir/report.json` atomically (creating `dir`), returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let path = dir.join("report.json");
        // Every float was checked at insert time; a failure here is a bug in
        // a hand-edited field, reported as the non-finite error it would be.
        checked_value("report", "report", self)?;
        let mut bytes = serde_json::to_vec_pretty(self)
            .map_err(|e| Error::invalid("report", e, "serializable to JSON"))?;
        bytes.push(b'\n');
        write_atomic(&path, &bytes)?;
        Ok(path)
    }
}

/// One stage's cost in the report: `resources.<stage>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageResources {
    /// Estimated peak resident memory, baseline included \[bytes\].
    pub memory_estimate_bytes: f64,
    /// Estimated work (the unit is the stage's).
    pub work_estimate: f64,
    /// Wall time \[s\].
    pub seconds: f64,
    /// Measured peak resident memory of the process during the stage
    /// \[bytes\] (0 where it cannot be measured).
    pub peak_rss_bytes: f64,
}
