//! The `fd` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::fd::{Scheme, SolverChoice};
use ipmc3d::mesh::Spacing;
use ipmc3d::model::face_limit::FaceData;
use ipmc3d::signal::VoltageInput;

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
    /// With `gap_decomposition`: the nonlinear rows (3D PNP); absent = not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_nonlinear: Option<super::gap::config::GapNonlinear>,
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
            gap_nonlinear: None,
            inputs: Vec::new(),
            manufactured: true,
            series_gap: None,
            exact: None,
        }
    }
}
