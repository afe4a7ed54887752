//! The tensor-product mesh of the box \[−h, h\] × \[0, W\] × [0, L]: 1D node sets
//! (uniform or graded toward chosen faces) and the closure of each axis.
//!
//! A leaf module: the FD operator ([`crate::fd`]) and the linear solvers
//! ([`crate::linalg`]) both build on it, and it imports neither.

mod closure;
mod grid;

pub use closure::AxisBc;
pub use grid::{Axis, Grid, Side, Spacing, Stretch};
