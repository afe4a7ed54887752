//! The seam between schemes and boundary families: a linear problem
//! u′ = f(t, u) whose implicit stages u − θ f(t, u) = r it solves exactly.

use ndarray::Array3;

use crate::error::Result;
use crate::linalg::SolveInfo;

/// The unknowns at one time: ψ on every node, and φ when the family
/// computes it with ψ (physical family).
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub psi: Array3<f64>,
    pub phi: Option<Array3<f64>>,
}

/// A boundary family's discrete problem. Implemented by the verification
/// and the physical family.
pub(crate) trait Problem {
    /// f(t, u) = d∇²ψ − Kψ + s at the nodes whose ψ is unknown (0 elsewhere).
    fn rhs(&mut self, t: f64, u: &State) -> Result<Array3<f64>>;
    /// Solves u − θ f(t, u) = r with the boundary data of time t.
    fn solve(&mut self, t: f64, theta: f64, r: &Array3<f64>) -> Result<State>;
    /// φ at time t for state u.
    fn phi(&mut self, t: f64, u: &State) -> Result<Array3<f64>>;
    /// The initial state.
    fn initial(&mut self) -> Result<State>;
    /// Accumulated linear-solver statistics (solves, iterations).
    fn solver_stats(&self) -> (usize, usize);
    /// Name of the linear solver in use.
    fn solver_name(&self) -> &'static str;
}

/// Adds one solve's statistics to a (solves, iterations) pair.
pub(crate) fn tally(acc: &mut (usize, usize), info: SolveInfo) {
    acc.0 += 1;
    acc.1 += info.iterations;
}
