//! Scenes: JSON files naming the stages to run, their parameters and the
//! checks with tolerances (schema: `verify/scenes/README.md`).

pub mod load;
