//! Linear solvers for the implicit stages and the Poisson problem of the FD
//! integrator (`fd`, which builds on this module; this module does not import it).
//!
//! Every scalar system has the form
//!
//! ```text
//! (α I − β L) u = r        α ≥ 0, β ≥ 0, α + β > 0
//! ```
//!
//! on the *unknown* nodes of a grid: all nodes of an axis with
//! [`AxisBc::Neumann`] closure, the interior nodes of an axis with
//! [`AxisBc::Dirichlet`] closure (boundary values lifted into r by the caller).
//! Three implementations of [`LinearSolver`]: the exact separable direct solver
//! [`Separable`], preconditioned CG [`Pcg`] on the `sprs`-assembled,
//! volume-weighted (hence symmetric) operator, and the matrix-free x-line
//! Jacobi iteration [`Line`] for grids whose off-line coupling is small
//! ([`SolverDecision`] measures it and picks between `Line` and `Separable`). Beside them, restarted
//! right-preconditioned [`gmres`] on closures, for the nonsymmetric Newton
//! systems of the 3D PNP driver.

pub mod assemble;
mod eigen1d;
mod gmres;
mod line;
mod parity;
mod pcg;
mod reduce;
mod separable;
pub(crate) mod tridiag;

pub use eigen1d::{Direction, Eigen1d};
pub use gmres::{gmres, GmresInfo, GmresParams};
pub use line::{Coupling, Line, LineParams, SolverDecision, AUTO_MAX_BOUND};
pub use pcg::{Pcg, PcgParams, Preconditioner};
pub use reduce::dot;
pub use separable::{
    prolong_into, restrict, transform_plane, transform_x, transform_yz, Separable,
};
pub use tridiag::{solve_block2, thomas};

pub use crate::mesh::AxisBc;

use ndarray::Array3;
use serde::{Deserialize, Serialize};

use crate::error::Result;

/// What a solve cost and reached.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SolveInfo {
    /// Iterations (0 for a direct solve).
    pub iterations: usize,
    /// Final relative residual ‖r − Au‖/‖r‖ (0 when not measured).
    pub residual: f64,
}

/// A solver for (α I − β L) u = r on the unknown nodes (arrays of the
/// restricted shape, see [`restrict`]).
pub trait LinearSolver: Send + Sync {
    /// Solves for u.
    fn solve(&self, rhs: &Array3<f64>) -> Result<(Array3<f64>, SolveInfo)>;
    /// Stable name for reports.
    fn name(&self) -> &'static str;
}
