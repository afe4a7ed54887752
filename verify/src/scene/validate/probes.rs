//! Which probe keys (`<quantity>_<source>`) the stages of a scene fill — the
//! one declaration the stages are held to (a harness test compares it with
//! the keys of the reports) — and the refusal at load of a probe that no
//! stage of the scene fills.

use std::path::Path;

use crate::error::Result;
use crate::scene::load::scene_error;
use crate::scene::schema::{ProbeSpec, Scene, Stage};

/// The closed-form model's keys: filled by every stage that builds the
/// scene's model (`claims`, `series`, `fd`), at any probe time.
pub const MODEL_KEYS: &[&str] = &[
    "phi_model",
    "lap_phi_model",
    "rho_model",
    "c_plus_model",
    "sigma_model",
    "q_electrode_model",
    "moment_model",
];

/// The FD's keys: filled by the `fd` stage (either family) for a probe at
/// t ≤ t_end (the probe times are output times), when t_end > 0.
pub const FD_KEYS: &[&str] = &[
    "phi_fd",
    "lap_phi_fd",
    "rho_fd",
    "c_plus_fd",
    "q_electrode_fd",
    "moment_fd",
];

/// The stages that fill the model's keys.
pub const MODEL_STAGES: [Stage; 3] = [Stage::Claims, Stage::Series, Stage::Fd];

/// The keys the stages of `s` fill at probe `pr`.
pub fn probe_keys(s: &Scene, pr: &ProbeSpec) -> Vec<&'static str> {
    let mut keys = Vec::new();
    if s.stages.iter().any(|st| MODEL_STAGES.contains(st)) {
        keys.extend_from_slice(MODEL_KEYS);
    }
    if s.stages.contains(&Stage::Fd) && s.fd.t_end > 0.0 && pr.t <= s.fd.t_end {
        keys.extend_from_slice(FD_KEYS);
    }
    keys
}

/// Refuses a probe that no stage of the scene fills (it would come back empty).
pub(super) fn validate(file: &Path, s: &Scene) -> Result<()> {
    for (i, pr) in s.probes.iter().enumerate() {
        if probe_keys(s, pr).is_empty() {
            let stages: Vec<&str> = s.stages.iter().map(|st| st.name()).collect();
            return Err(scene_error(
                file,
                format!("probes[{i}]"),
                format!(
                    "probe {:?}: no stage of this scene computes a field there (stages {stages:?}); allowed: a scene with one of the stages claims, series, fd (model keys), fd with t ≤ fd.t_end (FD keys)",
                    pr.name
                ),
            ));
        }
    }
    Ok(())
}
