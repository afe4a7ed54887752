//! Scenes: JSON files naming the stages to run, their parameters and the
//! checks with tolerances (schema: `verify/scenes/README.md`). Only the
//! listed stages run: a beam-only scene builds no 3D grid.
//!
//! This module is the machinery around the stages: reading and validating
//! a file ([`load`], [`validate`]: the common keys here, each section in its
//! stage's room), the runner ([`run_scene`]), the linear-regime assessment
//! after the stages ([`regime`]), the cost estimates and budgets
//! ([`resources`]) and `verify --list` ([`outputs`]). The scene type itself
//! and the stages are in [`crate::stages`].

pub mod json_schema;
pub mod load;
pub mod outputs;
pub mod probe_keys;
pub mod regime;
pub mod resources;
mod run;
pub mod validate;

pub use crate::stages::{Scene, StageId};
pub use run::{load_scene, produces_check, run_scene, stage_emits, SceneOutcome};
