//! # ipmc3d-verify — the verification harness of the `ipmc3d` library
//!
//! Scenes (JSON files naming the stages to run, their parameters and the
//! checks with their limits), the claims ledger of the paper, reports (JSON,
//! written atomically), plots (PNG through plotters' bitmap backend) and the
//! `verify` binary. The numerics — parameters, signals, the closed-form model,
//! the FD with its solvers, the beam — live in the [`ipmc3d`] library; this
//! crate only calls them.

pub mod atomic;
pub mod docs_numbers;
pub mod error;
pub mod interrupt;
pub mod json_patch;
pub mod ledger;
pub mod plot;
pub mod report;
pub mod scene;
pub mod stages;

pub use error::{Error, Result};
