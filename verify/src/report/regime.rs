//! The report's `validity` block: in which regime the scene's results were
//! computed.
//!
//! Every engine but the nonlinear PNP is linear (Eq 12, the linearisation of
//! Eq 10 about C⁺ = C⁻): the closed form, the FD reference and the exact
//! blocking-electrode solution. Their C⁺ = C⁻ − κe∇²φ/F (Eq 40) is a
//! concentration only while it stays ≥ 0; a negative value means the scene
//! ran the linear theory outside its validity. The PNP is the nonlinear
//! reference of the dilute blocking model: no Stern layer, no steric limit,
//! no electrolysis unless the scene sets them ([`RegimeStatement`]). The
//! tips the stages computed are judged against the small-strain elastica
//! ([`mechanics`]). The block is filled by the scene runner
//! (`verify/src/scene/regime.rs`) from what the stages recorded; this file
//! only holds the types.

pub mod mechanics;

use serde::{Deserialize, Serialize};

use ipmc3d::pnp::{Faradaic, Steric, Stern};

pub use mechanics::Mechanics;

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
    /// `Some(false)` when a linear field has a negative concentration,
    /// `Some(true)` when every sampled one is ≥ 0, `None` (JSON `null`)
    /// when the scene computed no linear concentration field.
    pub linear_valid: Option<bool>,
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
    /// The electrochemistry the scene's engines carry.
    pub regime: RegimeStatement,
    /// The bend of every tip against the small-strain elastica.
    pub mechanics: Mechanics,
}

/// `validity.regime`: which double-layer physics the scene's nonlinear
/// engines carry. Each field lists the settings some stage ran (JSON `null`
/// where none did): today's dilute blocking model has all three `null`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegimeStatement {
    /// Stern layers (δ = C_D/C_S) some stage ran.
    pub stern: Option<Vec<Stern>>,
    /// Bikerman steric limits (ν = C⁻/C_max) some stage ran.
    pub steric: Option<Vec<Steric>>,
    /// Faradaic leaks (R_F) some stage ran.
    pub faradaic: Option<Vec<Faradaic>>,
    /// The same in words.
    pub statement: String,
}

impl RegimeStatement {
    /// The statement of the fields as set.
    ///
    /// ```
    /// use ipmc3d_verify::report::regime::RegimeStatement;
    /// let r = RegimeStatement::default().stated();
    /// assert!(r.statement.starts_with("dilute blocking electrodes: no Stern layer, no steric limit, no electrolysis"));
    /// ```
    pub fn stated(mut self) -> Self {
        let part = |name: &str, set: Option<String>, off: &str| match set {
            Some(v) => format!("{name} {v}"),
            None => off.to_string(),
        };
        let list = |v: Vec<String>| v.join(", ");
        let stern = part(
            "Stern layer",
            self.stern
                .as_ref()
                .map(|v| list(v.iter().map(|s| format!("δ = {}", s.delta)).collect())),
            "no Stern layer",
        );
        let steric = part(
            "steric limit",
            self.steric
                .as_ref()
                .map(|v| list(v.iter().map(|s| format!("ν = {}", s.nu)).collect())),
            "no steric limit",
        );
        let faradaic = part(
            "Faradaic leak",
            self.faradaic.as_ref().map(|v| {
                list(
                    v.iter()
                        .map(|f| format!("R_F = {} Ω·m²", f.r_f_ohm_m2))
                        .collect(),
                )
            }),
            "no electrolysis (Faradaic leak)",
        );
        let dilute = self.stern.is_none() && self.steric.is_none() && self.faradaic.is_none();
        self.statement = format!(
            "{}: {stern}, {steric}, {faradaic}",
            if dilute {
                "dilute blocking electrodes"
            } else {
                "double layer as set"
            }
        );
        self
    }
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

/// The summary line of a report outside the validity of its linear engines
/// or of the small-strain elastica, or `None`.
///
/// ```
/// use ipmc3d_verify::report::regime::Validity;
/// use ipmc3d_verify::report::regime::summary_line;
/// let v = Validity { v_over_vt: 91.0, linear_valid: Some(false), ..Validity::default() };
/// assert!(summary_line("t", &v).unwrap().starts_with("t: linear theory outside validity"));
/// assert!(summary_line("t", &Validity::default()).is_none());
/// ```
pub fn summary_line(scene: &str, v: &Validity) -> Option<String> {
    let mut parts = Vec::new();
    if v.linear_valid == Some(false) {
        parts.push(format!(
            "linear theory outside validity{}: {}",
            if v.expect_invalid { " (declared)" } else { "" },
            describe(v)
        ));
    }
    let m = &v.mechanics;
    if m.mechanically_valid == Some(false) {
        parts.push(format!(
            "tips beyond the small-strain elastica{}: {}",
            if m.expect_mechanically_invalid {
                " (declared)"
            } else {
                ""
            },
            mechanics::describe(m)
        ));
    }
    (!parts.is_empty()).then(|| format!("{scene}: {}", parts.join("; ")))
}
