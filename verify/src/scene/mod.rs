//! Scenes: JSON files naming the stages to run, their parameters and the
//! checks with tolerances (schema: `verify/scenes/README.md`). Only the
//! listed stages run: a beam-only scene builds no 3D grid.

mod beam;
mod claims;
mod coupling_tips;
mod ctx;
mod extremes;
mod fd;
mod frequency;
pub mod json_schema;
pub mod linearisation;
pub mod load;
pub mod moments;
pub mod outputs;
mod pareto;
pub mod plan;
mod probes;
pub mod resources;
mod run;
pub mod schema;
mod series;
mod stability;
pub mod validate;
pub mod validity;

pub use run::{load_scene, produces_check, run_scene, stage_checks, stage_emits, SceneOutcome};
pub use schema::{Scene, Stage};
