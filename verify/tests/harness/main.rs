//! The harness's integration tests: one test binary (scenes, the ledger, reports,
//! plots, the `verify` binary and its reliability).

mod architecture;
mod claims_ledger;
mod cost_estimates;
mod coupling;
mod docs_numbers;
mod fd_nothing_needed;
mod fd_side_faces;
mod frequency;
mod index_html;
mod linearisation;
mod list_outputs;
mod plot_deps;
mod plot_render;
mod probes;
mod regression;
mod reliability_bad_scenes;
mod reliability_common;
mod reliability_finite;
mod reliability_fuzz;
mod reliability_memory;
mod reliability_resources;
mod reliability_runs;
mod report_atomic;
mod report_json;
mod scene_schema;
mod validity;
mod verify_cli;
