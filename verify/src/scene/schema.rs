//! The scene file schema (documented for users in `verify/scenes/README.md`).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use ipmc3d::beam::closed_form::MReading;
use ipmc3d::beam::MomentCoordinate;
use ipmc3d::fd::{Scheme, SolverChoice, Spacing};
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;

use super::plan::FdLevel;

/// A stage of a scene. Only the listed stages run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The paper-claims ledger (model and beam claims).
    Claims,
    /// Truncation vs accuracy of the series U2 (Eq 22).
    Series,
    /// The FD ground truth of Eq (16) against the model.
    Fd,
    /// The beam: references, the paper's tip formula, tip trajectories.
    Beam,
    /// Per-step amplification of every scheme over K·dt.
    Stability,
    /// Extreme and singular inputs: finite numbers or typed refusals.
    Extremes,
    /// Error against run time for every method (Pareto plot).
    Pareto,
    /// Nonlinear PNP against the linearised transport of Eq (12) over V.
    Linearisation,
    /// Frequency response (impedance, tip): exact, FD, model (issue 11).
    Frequency,
}

impl Stage {
    /// Every stage, in run order.
    pub const ALL: [Stage; 9] = [
        Stage::Claims,
        Stage::Series,
        Stage::Fd,
        Stage::Beam,
        Stage::Stability,
        Stage::Extremes,
        Stage::Pareto,
        Stage::Linearisation,
        Stage::Frequency,
    ];

    /// Stable name (the JSON spelling).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Claims => "claims",
            Stage::Series => "series",
            Stage::Fd => "fd",
            Stage::Beam => "beam",
            Stage::Stability => "stability",
            Stage::Extremes => "extremes",
            Stage::Pareto => "pareto",
            Stage::Linearisation => "linearisation",
            Stage::Frequency => "frequency",
        }
    }
}

/// A tolerance on a named check: `{"max": 1e-8}` or `{"min": 1.9}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// The value must be ≤ max.
    pub max: Option<f64>,
    /// The value must be ≥ min.
    pub min: Option<f64>,
}

/// A named probe point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Name (a report key).
    pub name: String,
    /// x \[m\] in \[−h, h\].
    pub x: f64,
    /// y \[m\] in \[0, W\].
    pub y: f64,
    /// z \[m\] in \[0, L\].
    pub z: f64,
    /// t \[s\] ≥ 0.
    pub t: f64,
}

/// The `series` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SeriesConfig {
    /// Harmonics per axis to evaluate (truncation levels).
    pub harmonics: Vec<usize>,
    /// The converged reference truncation.
    pub reference_harmonics: usize,
    /// Evaluation grid points per axis.
    pub grid: [usize; 3],
}

impl Default for SeriesConfig {
    fn default() -> Self {
        SeriesConfig {
            harmonics: vec![1, 2, 4, 8, 16, 32],
            reference_harmonics: 64,
            grid: [48, 24, 24],
        }
    }
}

/// Which boundary family the FD stage uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FdBoundary {
    /// φ, ψ on the faces and at t = 0 from the model.
    #[default]
    Verification,
    /// Blocking electrodes at ±V_I/2, insulating elsewhere.
    Physical,
}

/// Per-axis node distribution of the FD grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacingConfig {
    /// Across the thickness.
    pub x: Spacing,
    /// Across the width.
    pub y: Spacing,
    /// Along the length.
    pub z: Spacing,
}

impl Default for SpacingConfig {
    fn default() -> Self {
        SpacingConfig {
            x: Spacing::Uniform,
            y: Spacing::Uniform,
            z: Spacing::Uniform,
        }
    }
}

/// The `fd` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FdConfig {
    /// Boundary family.
    pub boundary: FdBoundary,
    /// Cells per axis at each refinement level (coarse to fine, ≥ 1 level).
    pub grids: Vec<[usize; 3]>,
    /// Node distribution.
    pub spacing: SpacingConfig,
    /// Time-stepping scheme.
    pub scheme: Scheme,
    /// Time step \[s\] on the coarsest level.
    pub dt: f64,
    /// Halve dt with each halving of the cells (keeps the time error of a
    /// 2nd-order scheme in step with the space error).
    pub refine_dt: bool,
    /// End time \[s\].
    pub t_end: f64,
    /// Output times \[s\] for tip trajectories (physical family); empty = t_end only.
    pub output_times: Vec<f64>,
    /// Linear solver of the verification family.
    pub solver: SolverChoice,
    /// Physical family: attenuate the electrode voltage along z to a_L at z = L.
    pub attenuate: bool,
    /// Physical family: the inputs to run (empty = the scene's input).
    pub inputs: Vec<VoltageInput>,
    /// Also run a manufactured solution on the same grids (the FD's own order check).
    pub manufactured: bool,
}

impl Default for FdConfig {
    fn default() -> Self {
        FdConfig {
            boundary: FdBoundary::Verification,
            grids: vec![[8, 8, 8], [16, 16, 16], [32, 32, 32]],
            spacing: SpacingConfig::default(),
            scheme: Scheme::TrBdf2,
            dt: 1e-3,
            refine_dt: true,
            t_end: 1e-2,
            output_times: Vec::new(),
            solver: SolverChoice::Separable,
            attenuate: false,
            inputs: Vec::new(),
            manufactured: true,
        }
    }
}

/// One beam case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BeamCase {
    /// Uniform moments M = κ·YI against the exact circular arc.
    UniformMoment {
        /// κL values.
        kappa_l: Vec<f64>,
    },
    /// Tip point loads against the elliptic-integral elastica.
    TipLoad {
        /// Load parameters α = PL²/(YI).
        alpha: Vec<f64>,
    },
    /// Integrator error against requested tolerance (uniform moment κL = 2).
    ToleranceSweep {
        /// Relative tolerances.
        tolerances: Vec<f64>,
    },
    /// The model's moment (Eq 51) driving the elastica over time, beside the
    /// printed moment (Eq 52) and the paper's tip formula (Eqs 64–72).
    Trajectory {
        /// Sample times \[s\].
        times: Vec<f64>,
        /// Inputs to drive (empty = the scene's input).
        #[serde(default)]
        inputs: Vec<VoltageInput>,
    },
    /// The paper's closed form against Eq (63) at given times.
    ClosedForm {
        /// Times \[s\].
        times: Vec<f64>,
        /// Uniform moment \[N·m\] used as M in Eq (67).
        moment: f64,
    },
}

/// The `beam` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BeamConfig {
    /// Moment of inertia reading (Eq 60).
    pub inertia: InertiaReading,
    /// Where M is read along the deformed strip.
    pub coordinate: MomentCoordinate,
    /// Reading of m in Eq (67).
    pub m_reading: MReading,
    /// Relative tolerance of the integrator.
    pub tolerance: f64,
    /// The cases to run.
    pub cases: Vec<BeamCase>,
}

impl Default for BeamConfig {
    fn default() -> Self {
        BeamConfig {
            inertia: InertiaReading::Standard,
            coordinate: MomentCoordinate::MaterialArcLength,
            m_reading: MReading::Integrated,
            tolerance: 1e-11,
            cases: Vec::new(),
        }
    }
}

/// The `stability` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StabilityConfig {
    /// K·dt values (log-spaced from 1e-2 to 1e6 by default).
    pub k_dt: Vec<f64>,
    /// Cells of the 1D problem used for the measured amplification.
    pub cells: usize,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        StabilityConfig {
            k_dt: (0..=32)
                .map(|i| 10f64.powf(-2.0 + 0.25 * i as f64))
                .collect(),
            cells: 32,
        }
    }
}

/// One extreme case: parameter and input overrides on top of the scene's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtremeCase {
    /// Case name.
    pub name: String,
    /// Overrides of `params` (JSON merge patch).
    #[serde(default)]
    pub params: serde_json::Value,
    /// Replacement input, if any.
    pub input: Option<VoltageInput>,
    /// Replacement readings, if any.
    pub model: Option<ModelOptions>,
    /// Uniform moment \[N·m\] for the beam (large values curl the strip).
    pub moment: Option<f64>,
}

/// The `extremes` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ExtremesConfig {
    /// The cases.
    pub cases: Vec<ExtremeCase>,
}

/// The `pareto` stage: accuracy knobs swept per method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParetoConfig {
    /// Series harmonics.
    pub harmonics: Vec<usize>,
    /// FD cells per axis (cubic grids of a manufactured solution).
    pub fd_cells: Vec<usize>,
    /// Beam tolerances.
    pub beam_tolerances: Vec<f64>,
}

impl Default for ParetoConfig {
    fn default() -> Self {
        ParetoConfig {
            harmonics: vec![2, 4, 8, 16, 32, 64],
            fd_cells: vec![8, 12, 16, 24, 32, 48],
            beam_tolerances: vec![1e-4, 1e-6, 1e-8, 1e-10, 1e-12],
        }
    }
}

/// Electrode of the `frequency` stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyElectrode {
    /// E = 1: ideal electrodes (every source applies).
    #[default]
    Uniform,
    /// E = 1 + (a_l − 1) z/L (exact only).
    Linear,
    /// Finite sheet resistance, driven at z = 0 (exact only).
    SheetResistance,
}

/// A source of the frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrequencySource {
    /// `ipmc3d::exact` (any electrode).
    Exact,
    /// The discrete 1D physical FD operator at s = iω (uniform electrodes).
    Fd,
    /// The paper's closed form (no charging dynamics; uniform electrodes).
    Model,
}

impl FrequencySource {
    /// The report spelling.
    pub fn name(self) -> &'static str {
        match self {
            FrequencySource::Exact => "exact",
            FrequencySource::Fd => "fd",
            FrequencySource::Model => "model",
        }
    }
}

/// The `frequency` stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrequencyConfig {
    /// Lowest frequency \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency \[Hz\].
    pub f_max_hz: f64,
    /// Log-spaced frequencies, ends included (decades land exactly on 10^k).
    pub points: usize,
    /// Electrode profile.
    pub electrode: FrequencyElectrode,
    /// Sheet resistance of each electrode \[Ω/□\] (`sheet_resistance` only).
    pub sheet_ohm_per_square: f64,
    /// a_L of the `linear` electrode (fraction of the clamp voltage at z = L).
    pub a_l: f64,
    /// Cells across the thickness of the FD axis.
    pub fd_cells_x: usize,
    /// First cell of the tanh-graded FD axis at each electrode \[m\].
    pub fd_first_cell_m: f64,
    /// Sources to compute.
    pub sources: Vec<FrequencySource>,
    /// Charge-eigenstress coefficient α0 \[Pa·m³/C\] for the tip (σ = α0ρ);
    /// absent: the paper's Eq (39) coupling.
    pub alpha0: Option<f64>,
}

impl Default for FrequencyConfig {
    fn default() -> Self {
        FrequencyConfig {
            f_min_hz: 1e-3,
            f_max_hz: 1e3,
            points: 61,
            electrode: FrequencyElectrode::Uniform,
            sheet_ohm_per_square: 1.0,
            a_l: 0.5,
            fd_cells_x: 2000,
            fd_first_cell_m: 1e-9,
            sources: vec![
                FrequencySource::Exact,
                FrequencySource::Fd,
                FrequencySource::Model,
            ],
            alpha0: None,
        }
    }
}

/// A scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name: the report directory `results/<name>/`.
    pub name: String,
    /// One-paragraph description.
    #[serde(default)]
    pub description: String,
    /// Stages to run (only these run).
    pub stages: Vec<Stage>,
    /// Parameters (defaults: Tables 1–2).
    #[serde(default)]
    pub params: Params,
    /// Input voltage V_I(t).
    #[serde(default)]
    pub input: VoltageInput,
    /// Readings of the ambiguous formulas.
    #[serde(default)]
    pub model: ModelOptions,
    /// `series` stage.
    #[serde(default)]
    pub series: SeriesConfig,
    /// `fd` stage.
    #[serde(default)]
    pub fd: FdConfig,
    /// `beam` stage.
    #[serde(default)]
    pub beam: BeamConfig,
    /// `stability` stage.
    #[serde(default)]
    pub stability: StabilityConfig,
    /// `extremes` stage.
    #[serde(default)]
    pub extremes: ExtremesConfig,
    /// `pareto` stage.
    #[serde(default)]
    pub pareto: ParetoConfig,
    /// `linearisation` stage.
    #[serde(default)]
    pub linearisation: LinearisationConfig,
    /// `frequency` stage.
    #[serde(default)]
    pub frequency: FrequencyConfig,
    /// Tolerances by check name; checks without one are recorded for information.
    #[serde(default)]
    pub checks: BTreeMap<String, Limit>,
    /// Probe points.
    #[serde(default)]
    pub probes: Vec<ProbeSpec>,
    /// What the `fd` stage runs, built by the validation at load (not a key).
    #[serde(skip)]
    pub fd_levels: Vec<FdLevel>,
    /// `claims` stage: the expected verdict (and residual) per claim id; a
    /// claim without one, or a change, fails the run.
    #[serde(default)]
    pub claims_expected: BTreeMap<String, crate::claims::ClaimPin>,
    /// A JSON merge patch applied under `--quick` (coarser grids, fewer harmonics).
    #[serde(default)]
    pub quick: Option<serde_json::Value>,
    /// The expected regime of the scene's linear results (check `linear_validity`).
    #[serde(default)]
    pub validity: ValidityExpectation,
}

/// `validity`: a scene that runs the linear theory outside its validity on
/// purpose declares it, so that the negative concentration is the expected
/// outcome of `linear_validity` (and a scene that does not declare it fails).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidityExpectation {
    /// The scene's linear fields are expected to have a negative C⁺.
    #[serde(default)]
    pub expect_invalid: bool,
    /// Why (required when `expect_invalid`; printed in the check's note).
    #[serde(default)]
    pub reason: String,
}

/// The paper's operating voltage \[V\] (Figs 4–6).
pub const PAPER_VOLTS: f64 = 2.3;

/// The voltage step in time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearisationStep {
    /// Step height \[V\] in (0, 5\].
    pub volts: f64,
    /// End time \[s\] in (0, 100\] (the linear charging time h/(a d) is ≈ 0.15 s).
    pub t_end: f64,
    /// Output times, log-spaced from t_end·1e-6 to t_end: 2 ..= 1000.
    pub outputs: usize,
    /// Periods of the scene's input (if a sine) to run as well: \[0, 4\]; 0 = none.
    pub sine_periods: f64,
}

impl Default for LinearisationStep {
    fn default() -> Self {
        LinearisationStep {
            volts: PAPER_VOLTS,
            t_end: 1.0,
            outputs: 40,
            sine_periods: 1.0,
        }
    }
}

/// The `linearisation` section of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearisationConfig {
    /// Cells of the graded axis ([`ipmc3d::pnp::sweep_axis`]): 50 ..= 20000.
    pub cells: usize,
    /// Voltages \[V\]: ascending, in (0, 5\], ≥ 3 entries, including 2.3 V.
    pub voltages: Vec<f64>,
    /// Charge-eigenstress coefficient α0 \[Pa·m³/C\]; absent = the paper's
    /// Eq (39) coupling (see the module docs).
    pub alpha0: Option<f64>,
    /// The step in time.
    pub step: LinearisationStep,
}

impl Default for LinearisationConfig {
    fn default() -> Self {
        LinearisationConfig {
            cells: 3200,
            voltages: ipmc3d::pnp::sweep_voltages(),
            alpha0: None,
            step: LinearisationStep::default(),
        }
    }
}
