//! Options of a run: the time scheme and step, output times, probe points and
//! the linear solver. A leaf of [`crate::fd`]: the driver and the boundary
//! families read it, it imports neither.

use serde::{Deserialize, Serialize};

use super::scheme::Scheme;
use crate::linalg::{LineParams, PcgParams};

/// Which linear solver the verification family uses (the physical family
/// always uses the monolithic separable block solver).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum SolverChoice {
    /// Exact separable direct solver.
    #[default]
    Separable,
    /// PCG on the assembled operator.
    Pcg(PcgParams),
    /// The matrix-free x-line Jacobi iteration ([`crate::linalg::Line`]).
    Line(LineParams),
    /// Per operator: the line solver when its measured off-line coupling is
    /// small ([`crate::linalg::SolverDecision::decide`]), the separable solver
    /// otherwise.
    Auto,
}

/// A named probe point \[m\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbePoint {
    /// Name used in reports.
    pub name: String,
    /// Coordinates \[m\].
    pub x: f64,
    /// \[m\]
    pub y: f64,
    /// \[m\]
    pub z: f64,
}

/// Options of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOptions {
    /// Time-stepping scheme.
    pub scheme: Scheme,
    /// Time step \[s\].
    pub dt: f64,
    /// Output times \[s\], each a multiple of dt (0 allowed), increasing.
    pub output_times: Vec<f64>,
    /// Probe points; evaluated at every output time.
    pub probes: Vec<ProbePoint>,
    /// Linear solver (verification family).
    pub solver: SolverChoice,
}

impl RunOptions {
    /// A run of `scheme` with step `dt` \[s\] writing at `output_times` \[s\],
    /// no probe points and the default linear solver ([`SolverChoice::Separable`]).
    /// The options are checked when a run starts ([`crate::fd::integrate`]).
    ///
    /// ```
    /// use ipmc3d::fd::{ProbePoint, RunOptions, Scheme};
    /// let o = RunOptions::new(Scheme::TrBdf2, 0.1, vec![1.0]);
    /// assert!(o.probes.is_empty() && o.solver == Default::default());
    /// let p = ProbePoint { name: "centre".into(), x: 0.0, y: 0.5, z: 0.5 };
    /// assert_eq!(o.with_probes(vec![p]).probes.len(), 1);
    /// ```
    pub fn new(scheme: Scheme, dt: f64, output_times: Vec<f64>) -> Self {
        RunOptions {
            scheme,
            dt,
            output_times,
            probes: vec![],
            solver: SolverChoice::default(),
        }
    }

    /// The same options with the probe points `probes` (evaluated at every output time).
    pub fn with_probes(mut self, probes: Vec<ProbePoint>) -> Self {
        self.probes = probes;
        self
    }

    /// The same options with the linear solver `solver` (verification family).
    pub fn with_solver(mut self, solver: SolverChoice) -> Self {
        self.solver = solver;
        self
    }
}
