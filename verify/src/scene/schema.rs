//! The scene file schema (documented for users in `verify/scenes/README.md`).

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::beam::closed_form::MReading;
use ipmc3d::beam::MomentCoordinate;
use ipmc3d::fd::{Scheme, SolverChoice};
use ipmc3d::mesh::Spacing;
use ipmc3d::model::coefficients::CoefficientReading;
use ipmc3d::model::corrected::ModelPreset;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::model::potential::ModelOptions;
use ipmc3d::model::printed_moment::Eq53Reading;
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::reading::{StressReading, ZFactorReading};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;

use super::plan::FdLevel;

/// The `model` section as written: a preset and per-reading overrides.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct ModelSection {
    preset: Option<ModelPreset>,
    z_factor: Option<ZFactorReading>,
    coefficients: Option<CoefficientReading>,
    psi: Option<PsiReading>,
    stress: Option<StressReading>,
    eq53: Option<Eq53Reading>,
}

/// `model`: the readings of `preset` (default `printed`, every formula as
/// printed; `corrected`: [`ModelOptions::corrected`]), each key given beside
/// it overriding that one reading. An unknown preset is refused at
/// `model.preset` with the allowed values.
fn model_section<'de, D: serde::Deserializer<'de>>(d: D) -> Result<ModelOptions, D::Error> {
    let m = ModelSection::deserialize(d)?;
    let base = m.preset.unwrap_or_default().options();
    Ok(ModelOptions {
        z_factor: m.z_factor.unwrap_or(base.z_factor),
        coefficients: m.coefficients.unwrap_or(base.coefficients),
        psi: m.psi.unwrap_or(base.psi),
        stress: m.stress.unwrap_or(base.stress),
        eq53: m.eq53.unwrap_or(base.eq53),
    })
}

/// A stage of a scene. Only the listed stages run.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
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
    /// Tip trajectories of both couplings from the model, FD, exact and
    /// nonlinear PNP engines (issue 13).
    CouplingTips,
}

impl Stage {
    /// Every stage, in run order.
    pub const ALL: [Stage; 10] = [
        Stage::Claims,
        Stage::Series,
        Stage::Fd,
        Stage::Beam,
        Stage::Stability,
        Stage::Extremes,
        Stage::Pareto,
        Stage::Linearisation,
        Stage::Frequency,
        Stage::CouplingTips,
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
            Stage::CouplingTips => "coupling_tips",
        }
    }
}

/// A tolerance on a named check: `{"max": 1e-8}` or `{"min": 1.9}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// The value must be ≤ max.
    pub max: Option<f64>,
    /// The value must be ≥ min.
    pub min: Option<f64>,
}

/// A named probe point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum FdBoundary {
    /// φ, ψ on the faces and at t = 0 from the model.
    #[default]
    Verification,
    /// Blocking electrodes at ±V_I/2, insulating elsewhere.
    Physical,
}

/// The scene key `fd.electrode`: the potential the physical family holds on
/// the electrode planes x = ±h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum FdElectrode {
    /// ±V_I(t)/2·A(z), A linear from 1 at z = 0 to a_L(V_I) at z = L \[paper Eq (19)\].
    Linear,
    /// ±V_I(t)/2.
    #[default]
    Uniform,
    /// The closed form's own electrode trace φ_model(±h, y, z, t) for the
    /// scene's `model` readings and input.
    Model,
}

impl FdElectrode {
    /// Every value, in the order the gap decomposition walks them.
    pub const ALL: [FdElectrode; 3] = [
        FdElectrode::Model,
        FdElectrode::Uniform,
        FdElectrode::Linear,
    ];

    /// The JSON spelling.
    pub fn name(self) -> &'static str {
        match self {
            FdElectrode::Linear => "linear",
            FdElectrode::Uniform => "uniform",
            FdElectrode::Model => "model",
        }
    }
}

/// The scene key `fd.side_faces`: what the physical family holds on the
/// side faces y = 0, W and z = 0, L (ions blocking there either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum FdSideFaces {
    /// ∂nφ = 0 (and no ion flux): the insulating faces of the physical family.
    #[default]
    Insulating,
    /// φ = the closed form's trace φ_model(x, y, z, t) on the side faces too,
    /// for the scene's `model` readings and input (with `fd.electrode =
    /// "model"`: the FD of the model's own problem, `ipmc3d::fd::BoundaryFamily::PhysicalTraces`).
    Model,
}

impl FdSideFaces {
    /// The JSON spelling.
    pub fn name(self) -> &'static str {
        match self {
            FdSideFaces::Insulating => "insulating",
            FdSideFaces::Model => "model",
        }
    }

    /// The default (not serialised, so reports of scenes without the key are unchanged).
    pub fn is_insulating(&self) -> bool {
        *self == FdSideFaces::Insulating
    }
}

/// Per-axis node distribution of the FD grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
    /// Physical family: the potential held on the electrodes x = ±h.
    pub electrode: FdElectrode,
    /// Physical family: the side faces y = 0, W, z = 0, L — `insulating`
    /// (∂nφ = 0) or `model` (φ held at the closed form's trace; needs
    /// `electrode = "model"`).
    #[serde(skip_serializing_if = "FdSideFaces::is_insulating")]
    pub side_faces: FdSideFaces,
    /// Physical family: run the chain of comparisons that takes the
    /// model–FD gap apart (`scene/fd/gap.rs`) instead of the per-input runs.
    pub gap_decomposition: bool,
    /// Physical family: the inputs to run (empty = the scene's input).
    pub inputs: Vec<VoltageInput>,
    /// Also run a manufactured solution on the same grids (the FD's own order check).
    pub manufactured: bool,
    /// Verification family: the series-limit study (truncation × face data ×
    /// grid) instead of the single model comparison; absent = off.
    pub series_gap: Option<SeriesGapConfig>,
    /// Physical family: compare with the exact 3D solution (`ipmc3d::exact`)
    /// on every level instead of with the model (checks `fd_exact_*`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact: Option<FdExactConfig>,
}

/// `fd.series_gap`: the FD verification family run with the model's series
/// truncated at each N, with each kind of face data for ψ (scene
/// `series-limit`; [`ipmc3d::model::face_limit`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct SeriesGapConfig {
    /// Harmonics per axis N, strictly ascending, each 1 ..= 128.
    pub harmonics: Vec<usize>,
    /// Kinds of face data (`termwise`, `limit`), each once.
    pub face_data: Vec<FaceData>,
    /// The corrected model's like-for-like checks (scene `corrected-vs-fd`):
    /// U1 alone, and the truncated U2 at the first N with the model's own
    /// Eq (16) defect as forcing, on every level (`corrected_u1_fd_*`,
    /// `corrected_u2_fd_*`); needs `"model": {"preset": "corrected"}` and
    /// `limit` among the face data.
    pub corrected_checks: bool,
}

impl Default for SeriesGapConfig {
    fn default() -> Self {
        SeriesGapConfig {
            harmonics: vec![4, 8, 16, 32],
            face_data: FaceData::ALL.to_vec(),
            corrected_checks: false,
        }
    }
}

/// `fd.exact`: the physical FD against the exact solution of the same
/// linear blocking-electrode problem, on every refinement level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FdExactConfig {
    /// Cosine modes in z of the exact solution with attenuated electrodes
    /// (odd modes carry the linear profile; its series decays as 1/k²).
    pub modes_z: usize,
    /// Fixed-Talbot contour nodes of the time inversion.
    pub talbot_nodes: usize,
    /// The temporal order check, if given.
    pub time: Option<FdExactTime>,
}

impl Default for FdExactConfig {
    fn default() -> Self {
        FdExactConfig {
            modes_z: 4001,
            talbot_nodes: 24,
            time: None,
        }
    }
}

/// `fd.exact.time`: one grid, a transient input, a sequence of time steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FdExactTime {
    /// Cells \[nx, ny, nz\] (spacing from `fd.spacing`).
    pub cells: [usize; 3],
    /// The input (its transient is what the steps resolve).
    pub input: VoltageInput,
    /// Time steps \[s\], decreasing, ≥ 2.
    pub dts: Vec<f64>,
    /// Comparison times \[s\], each a multiple of every dt.
    pub times: Vec<f64>,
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
            electrode: FdElectrode::Uniform,
            side_faces: FdSideFaces::Insulating,
            gap_decomposition: false,
            inputs: Vec::new(),
            manufactured: true,
            series_gap: None,
            exact: None,
        }
    }
}

/// One beam case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
        /// Sample step \[s\]: when given, t = 0, dt, 2dt, … up to the largest
        /// of `times` are sampled too (a PRBS needs ≥ 20 samples per bit to
        /// look like steps); (0, ∞), at most 1e5 samples.
        #[serde(default)]
        dt: Option<f64>,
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ExtremesConfig {
    /// The cases.
    pub cases: Vec<ExtremeCase>,
}

/// The `pareto` stage: accuracy knobs swept per method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ParetoConfig {
    /// Series harmonics.
    pub harmonics: Vec<usize>,
    /// FD cells per axis (cubic grids of a manufactured solution).
    pub fd_cells: Vec<usize>,
    /// Beam tolerances.
    pub beam_tolerances: Vec<f64>,
    /// Physical FD cells n (grids n×3×n, linear attenuation) against the
    /// exact 3D solution; empty = not run.
    pub physical_cells: Vec<usize>,
    /// z-mode counts of the exact engine, each against 2× the largest + 1
    /// (at least 4001) on the finest physical grid; empty = not run.
    pub exact_modes: Vec<usize>,
}

impl Default for ParetoConfig {
    fn default() -> Self {
        ParetoConfig {
            harmonics: vec![2, 4, 8, 16, 32, 64],
            fd_cells: vec![8, 12, 16, 24, 32, 48],
            beam_tolerances: vec![1e-4, 1e-6, 1e-8, 1e-10, 1e-12],
            physical_cells: vec![8, 16, 32, 64],
            exact_modes: vec![17, 65, 257, 1025],
        }
    }
}

/// Electrode of the `frequency` stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, Default)]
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
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
    /// Readings of the ambiguous formulas: an optional `preset` (`printed`,
    /// `corrected`) with per-reading overrides (see `model_section`).
    #[serde(default, deserialize_with = "model_section")]
    #[schemars(with = "ModelSection")]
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
    /// The stress–charge coupling of the bending moment: `{"kind":
    /// "paper_eq39"}` (default, σ ∝ ∇C⁺ of Eq 39) or `{"kind":
    /// "charge_eigenstress", "alpha0": …}` (σ = α0ρ; α0 \[Pa·m³/C\] required,
    /// finite, 0 < |α0| ≤ 1e12 — no default is taken from the literature).
    /// Used by the `beam` trajectory case and the `fd` physical tips; the
    /// `coupling_tips` stage needs `charge_eigenstress` (it runs both).
    #[serde(default)]
    pub coupling: ipmc3d::exact::Coupling,
    /// `coupling_tips` stage.
    #[serde(default)]
    pub coupling_tips: CouplingTipsConfig,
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
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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

/// The `coupling_tips` section: tip trajectories of both couplings from the
/// model, the physical FD, the exact engine and the 1D nonlinear PNP, on one
/// time grid (`dt` the FD step and the sampling step), for each input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CouplingTipsConfig {
    /// Inputs (empty = the paper's sine, chirp and PRBS at 2.3 V).
    pub inputs: Vec<VoltageInput>,
    /// End time \[s\] in (0, 100\], a multiple of `dt`.
    pub t_end: f64,
    /// Sampling step and FD time step \[s\] (at most 1/20 of a PRBS bit).
    pub dt: f64,
    /// FD cells \[nx, ny, nz\] (tanh-graded x toward both electrodes).
    pub fd_cells: [usize; 3],
    /// First FD cell at each electrode \[m\] (below the Debye length to resolve the layer).
    pub fd_first_cell_m: f64,
    /// Cosine modes in z of the exact engine, 1 ..= 4096 (one mode in y is
    /// exact for both moments: the U1 y-factor is symmetric about W/2).
    pub exact_modes_z: usize,
    /// Fixed-Talbot nodes of the exact engine's time inversion, 8 ..= 64.
    pub talbot_nodes: usize,
    /// The exact engine is evaluated at every n-th sample of a chirp (its
    /// Duhamel integral costs ~10³ inversions per sample), 1 ..= 100.
    pub chirp_exact_stride: usize,
    /// Cells of the 1D PNP axis ([`ipmc3d::pnp::sweep_axis`]), 50 ..= 20000.
    pub pnp_cells: usize,
}

impl CouplingTipsConfig {
    /// The inputs to run: `inputs`, or if empty the paper's three at 2.3 V
    /// (as scene `table1-physical`): sine 0.16 Hz, chirp 0.05–1 Hz over
    /// 6.25 s, PRBS of 0.5 s bits (seed 7).
    pub fn inputs_or_paper(&self) -> Vec<VoltageInput> {
        if !self.inputs.is_empty() {
            return self.inputs.clone();
        }
        vec![
            VoltageInput::Sine {
                amplitude: PAPER_VOLTS,
                frequency: 0.16,
                phase: 0.0,
            },
            VoltageInput::Chirp {
                amplitude: PAPER_VOLTS,
                f0: 0.05,
                f1: 1.0,
                duration: 6.25,
            },
            VoltageInput::Prbs {
                amplitude: PAPER_VOLTS,
                bit_time: 0.5,
                seed: 7,
            },
        ]
    }
}

impl Default for CouplingTipsConfig {
    fn default() -> Self {
        CouplingTipsConfig {
            inputs: Vec::new(),
            t_end: 6.25,
            dt: 0.025,
            fd_cells: [96, 3, 16],
            fd_first_cell_m: 2e-9,
            exact_modes_z: 64,
            talbot_nodes: 24,
            chirp_exact_stride: 10,
            pnp_cells: 400,
        }
    }
}
