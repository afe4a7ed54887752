//! Options of a run: the time scheme and step, output times, probe points and
//! the linear solver. A leaf of [`crate::fd`]: the driver and the boundary
//! families read it, it imports neither.

use serde::{Deserialize, Serialize};

use super::scheme::Scheme;
use crate::linalg::PcgParams;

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
