//! Which probe keys (`<quantity>_<source>`) the stages of a scene fill — the
//! union of what each listed stage declares ([`crate::stages::Stage::probe_keys`];
//! a harness test compares it with the keys of the reports) — and the
//! refusal at load of a probe that no stage of the scene fills.

use std::path::Path;

use crate::error::{scene_error, Result};
use crate::stages::{ProbeSpec, Scene};

/// The keys the stages of `s` fill at probe `pr`, each once, in stage order.
pub fn probe_keys(s: &Scene, pr: &ProbeSpec) -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = Vec::new();
    for id in &s.stages {
        for k in id.stage().probe_keys(s, pr) {
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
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
