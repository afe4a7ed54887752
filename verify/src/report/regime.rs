//! The report's `validity` block: in which regime the scene's linear
//! results were computed.
//!
//! Every engine but the nonlinear PNP is linear (Eq 12, the linearisation of
//! Eq 10 about C⁺ = C⁻): the closed form, the FD ground truth and the exact
//! blocking-electrode solution. Their C⁺ = C⁻ − κe∇²φ/F (Eq 40) is a
//! concentration only while it stays ≥ 0; a negative value means the scene
//! ran the linear theory outside its validity. The block is filled by the
//! scene runner (`verify/src/scene/validity.rs`) from what the stages
//! sampled; this file only holds the types.

use serde::{Deserialize, Serialize};

/// Where a C⁺ value was sampled: scene, stage, source (`model`, `fd`, …)
/// and the point (x, y, z \[m\], t \[s\]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleAt {
    /// Scene name.
    pub scene: String,
    /// Stage that computed the field (`fd`, `series`, `probes`, …).
    pub stage: String,
    /// Which field: `model`, `fd`, `exact`, `pnp`, …
    pub source: String,
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// z \[m\].
    pub z: f64,
    /// t \[s\].
    pub t: f64,
}

/// The smallest C⁺ one source of one stage produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldMinimum {
    /// min C⁺ \[mol/m³\] over what the stage sampled.
    pub c_plus_min: f64,
    /// Where.
    pub at: SampleAt,
    /// What was sampled (e.g. "every node of the finest grid at every output time").
    pub sampled: String,
}

/// How finely one axis across the thickness resolves the Debye length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DebyeResolution {
    /// Stage.
    pub stage: String,
    /// Source (`fd`, …).
    pub source: String,
    /// First cell at the electrode \[m\].
    pub first_cell_m: f64,
    /// First cell × a (a = 1/Debye length, Eq 18); ≤ 1 resolves the layer.
    pub first_cell_times_a: f64,
}

/// `validity` of a report.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validity {
    /// Peak |V_I| of the scene's input over RT/F (the thermal voltage);
    /// the linearisation of Eq 10 assumes ≪ 1.
    pub v_over_vt: f64,
    /// RT/F \[V\] at the scene's parameters.
    pub thermal_voltage: f64,
    /// Smallest C⁺ \[mol/m³\] of any linear field the scene computed
    /// (`None`: no stage of the scene computes one).
    pub c_plus_min: Option<f64>,
    /// Where `c_plus_min` was found.
    pub c_plus_min_at: Option<SampleAt>,
    /// Coarsest first cell × a over the stages that grid the thickness
    /// (`None`: no such stage).
    pub debye_resolution: Option<f64>,
    /// False when a linear field has a negative concentration.
    pub linear_valid: bool,
    /// The scene declares that it runs outside validity on purpose
    /// (`"validity": {"expect_invalid": true, "reason": …}`).
    pub expect_invalid: bool,
    /// Why the results are outside validity (empty when valid).
    pub reasons: Vec<String>,
    /// Warnings that do not make the results invalid (an unresolved Debye
    /// layer, a model that could not be sampled).
    pub warnings: Vec<String>,
    /// The minimum of each stage and source.
    pub fields: Vec<FieldMinimum>,
    /// The Debye resolution of each stage and source.
    pub resolution: Vec<DebyeResolution>,
}

/// `|V|/(RT/F) = 91, C⁺ min = −7504 mol/m³ at fd/model (x, y, z, t)`.
pub fn describe(v: &Validity) -> String {
    let mut s = format!("|V|/(RT/F) = {:.3}", v.v_over_vt);
    if let (Some(c), Some(at)) = (v.c_plus_min, &v.c_plus_min_at) {
        s += &format!(
            ", C⁺ min = {c:.4e} mol/m³ at {}/{} (x = {:.4e} m, y = {:.4e} m, z = {:.4e} m, t = {:.4e} s)",
            at.stage, at.source, at.x, at.y, at.z, at.t
        );
    }
    s
}

/// The summary line of a report outside the validity of its engine, or `None`.
///
/// ```
/// use ipmc3d_verify::report::regime::Validity;
/// use ipmc3d_verify::report::regime::summary_line;
/// let v = Validity { v_over_vt: 91.0, linear_valid: false, ..Validity::default() };
/// assert!(summary_line("t", &v).unwrap().starts_with("t: linear theory outside validity"));
/// ```
pub fn summary_line(scene: &str, v: &Validity) -> Option<String> {
    (!v.linear_valid).then(|| {
        format!(
            "{scene}: linear theory outside validity{}: {}",
            if v.expect_invalid { " (declared)" } else { "" },
            describe(v)
        )
    })
}
