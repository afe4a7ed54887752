//! The stages, one room (folder) each, behind the [`Stage`] trait, and the
//! registry that lists them.
//!
//! A room owns everything about its stage: its section of the scene file
//! (`config.rs`, serde + schemars), the range checks of that section, its
//! memory and work estimate, the names of the checks it emits, the files it
//! writes, and its run (compute → checks → plots). The scene machinery in
//! [`crate::scene`] (loading, validation of the common keys, the runner,
//! `verify --list`) reaches a stage only through [`StageId::stage`].
//!
//! # Adding a stage
//!
//! 1. A folder `stages/<name>/` with a `mod.rs` that defines a unit struct
//!    implementing [`Stage`] and, if the stage has a section, a `config.rs`
//!    with its type (`Default` gives the values a scene may omit).
//! 2. One line in the `registry!` invocation below:
//!    `Name = "name" => name::NameStage, section name: name::config::NameConfig;`
//!    (and `mod name;` above it).
//!
//! Its check names, refusals, estimates and plots are then picked up by the
//! validation, `verify --list`, the runner and the tests that iterate
//! [`StageId::ALL`].

use std::collections::BTreeMap;
use std::path::Path;

use ipmc3d::exact::Coupling;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

use crate::error::Result;

mod beam;
mod claims;
pub mod cost;
mod coupling_tips;
pub mod ctx;
mod double_layer;
mod extremes;
mod fd;
mod frequency;
mod identify;
pub mod keys;
pub mod linearisation;
pub mod moments;
mod pareto;
pub mod pnp3d;
pub mod probes;
pub mod ranges;
mod registry;
mod series;
mod stability;

pub use beam::config::BeamCase;
pub use ctx::Ctx;
pub use fd::config::{FdBoundary, FdConfig, FdElectrode};
pub use fd::plan::FdLevel;
pub use frequency::config::{FrequencyElectrode, FrequencySource};
pub use keys::{Limit, ProbeSpec, ValidityExpectation, PAPER_VOLTS};

/// Predicted peak memory of a stage above the process baseline.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Memory {
    /// Bytes (its data, plus [`cost::PLOT_BYTES`] when it plots).
    pub bytes: f64,
    /// The JSON path of the setting that needs it (empty if none).
    pub key: String,
}

impl Memory {
    /// `bytes` needed by the setting at `key`.
    pub fn new(bytes: f64, key: impl Into<String>) -> Memory {
        Memory {
            bytes,
            key: key.into(),
        }
    }

    /// Keeps the larger of `self` and `bytes` at `key` (stages run their
    /// cases one after another: the peak is the largest single need).
    pub fn consider(&mut self, bytes: f64, key: impl Into<String>) {
        if bytes > self.bytes {
            *self = Memory::new(bytes, key);
        }
    }

    /// Adds the plotting memory when `plots`.
    pub fn with_plots(mut self, plots: bool) -> Memory {
        if plots {
            self.bytes += cost::PLOT_BYTES;
        }
        self
    }
}

/// Predicted work of a stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Work {
    /// Work in the stage's own unit.
    pub units: f64,
    /// What one unit is (e.g. "cell-steps").
    pub unit: &'static str,
    /// Predicted wall time \[s\] (the unit's cost is measured on this
    /// machine; see [`cost`]).
    pub seconds: f64,
}

/// One stage of a scene: everything the scene machinery needs to know of it.
pub trait Stage: Sync {
    /// The names of the checks it emits (a trailing `*` is a prefix
    /// pattern); `<name>_completed` is implied. [`Ctx::check`] fails a
    /// check outside this list, and a scene's limits are validated against it.
    fn checks(&self) -> &'static [&'static str];

    /// Range checks of the stage's section, beyond what its types enforce,
    /// each error naming the file, the JSON path and the allowed range; it
    /// may store in `scene` what the run needs (built once, here). Called
    /// for every scene, listed or not: a section whose keys are always
    /// checked says so, the others return early unless the stage is listed.
    fn validate(&self, file: &Path, scene: &mut Scene) -> Result<()>;

    /// Predicted peak memory above the baseline.
    fn memory(&self, scene: &Scene) -> Memory;

    /// Predicted work.
    fn work(&self, scene: &Scene) -> Work;

    /// The files it writes into `results/<scene>/` (the report excluded).
    fn files(&self, _scene: &Scene) -> Vec<String> {
        Vec::new()
    }

    /// The probe keys (`<quantity>_<source>`) it fills at `probe`.
    fn probe_keys(&self, _scene: &Scene, _probe: &ProbeSpec) -> Vec<&'static str> {
        Vec::new()
    }

    /// Runs the stage: numbers, checks, plots, into `ctx`.
    fn run(&self, ctx: &mut Ctx) -> Result<()>;
}

/// Does a stage with check names `names` (a trailing `*` is a prefix
/// pattern) and JSON name `stage` emit a check called `name`? Every stage
/// also emits `<stage>_completed`.
pub fn emits(stage: &str, names: &[&str], name: &str) -> bool {
    names.iter().any(|p| match p.strip_suffix('*') {
        Some(prefix) => name.starts_with(prefix),
        None => name == *p,
    }) || name.strip_suffix("_completed") == Some(stage)
}

registry::registry! {
    /// A scene file.
    #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
    #[serde(deny_unknown_fields)]
    pub struct Scene {
        /// Name: the report directory `results/<name>/`.
        pub name: String,
        /// One-paragraph description.
        #[serde(default)]
        pub description: String,
        /// Stages to run (only these run).
        pub stages: Vec<StageId>,
        /// Parameters (defaults: Tables 1–2).
        #[serde(default)]
        pub params: Params,
        /// Input voltage V_I(t).
        #[serde(default)]
        pub input: VoltageInput,
        /// Readings of the ambiguous formulas: an optional `preset` (`printed`,
        /// `corrected`) with per-reading overrides (see `model_section`).
        #[serde(default, deserialize_with = "keys::model_section")]
        #[schemars(with = "keys::ModelSection")]
        pub model: ModelOptions,
        /// The stress–charge coupling of the bending moment: `{"kind":
        /// "paper_eq39"}` (default, σ ∝ ∇C⁺ of Eq 39) or `{"kind":
        /// "charge_eigenstress", "alpha0": …}` (σ = α0ρ; α0 \[Pa·m³/C\] required,
        /// finite, 0 < |α0| ≤ 1e12 — no default is taken from the literature).
        /// Used by the `beam` trajectory case and the `fd` physical tips; the
        /// `coupling_tips` stage needs `charge_eigenstress` (it runs both).
        #[serde(default)]
        pub coupling: Coupling,
        /// Tolerances by check name; checks without one are recorded for information.
        #[serde(default)]
        pub checks: BTreeMap<String, Limit>,
        /// Probe points.
        #[serde(default)]
        pub probes: Vec<ProbeSpec>,
        /// What the `fd` stage runs, built by the validation at load (not a key).
        #[serde(skip)]
        pub fd_levels: Vec<FdLevel>,
        /// A JSON merge patch applied under `--quick` (coarser grids, fewer harmonics).
        #[serde(default)]
        pub quick: Option<serde_json::Value>,
        /// The expected regime of the scene's linear results (check `linear_validity`).
        #[serde(default)]
        pub validity: ValidityExpectation,
    }
    stages {
        /// The paper-claims ledger (model and beam claims).
        Claims = "claims" => claims::ClaimsStage, section
            /// `claims` stage: the expected verdict (and residual) per claim id; a
            /// claim without one, or a change, fails the run.
            claims_expected: BTreeMap<String, crate::ledger::ClaimPin>;
        /// Truncation vs accuracy of the series U2 (Eq 22).
        Series = "series" => series::SeriesStage, section
            /// `series` stage.
            series: series::config::SeriesConfig;
        /// The FD ground truth of Eq (16) against the model.
        Fd = "fd" => fd::FdStage, section
            /// `fd` stage.
            fd: fd::config::FdConfig;
        /// The beam: references, the paper's tip formula, tip trajectories.
        Beam = "beam" => beam::BeamStage, section
            /// `beam` stage.
            beam: beam::config::BeamConfig;
        /// Per-step amplification of every scheme over K·dt.
        Stability = "stability" => stability::StabilityStage, section
            /// `stability` stage.
            stability: stability::config::StabilityConfig;
        /// Extreme and singular inputs: finite numbers or typed refusals.
        Extremes = "extremes" => extremes::ExtremesStage, section
            /// `extremes` stage.
            extremes: extremes::config::ExtremesConfig;
        /// Error against run time for every method (Pareto plot).
        Pareto = "pareto" => pareto::ParetoStage, section
            /// `pareto` stage.
            pareto: pareto::config::ParetoConfig;
        /// Nonlinear PNP against the linearised transport of Eq (12) over V.
        Linearisation = "linearisation" => linearisation::LinearisationStage, section
            /// `linearisation` stage.
            linearisation: linearisation::config::LinearisationConfig;
        /// Frequency response (impedance, tip): exact, FD, model.
        Frequency = "frequency" => frequency::FrequencyStage, section
            /// `frequency` stage.
            frequency: frequency::config::FrequencyConfig;
        /// The 1D PNP double layer (Stern, steric, Faradaic leak) and its
        /// bias-dependent small-signal charging time.
        DoubleLayer = "double_layer" => double_layer::DoubleLayerStage, section
            /// `double_layer` stage.
            double_layer: double_layer::config::DoubleLayerConfig;
        /// Tip trajectories of both couplings from the model, FD, exact and
        /// nonlinear PNP engines.
        CouplingTips = "coupling_tips" => coupling_tips::CouplingTipsStage, section
            /// `coupling_tips` stage.
            coupling_tips: coupling_tips::config::CouplingTipsConfig;
        /// Parameters fitted to measured data with the exact engine.
        Identify = "identify" => identify::IdentifyStage, section
            /// `identify` stage.
            identify: identify::config::IdentifyConfig;
    }
}
