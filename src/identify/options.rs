//! How the forward models of the `forward` module are built: the exact
//! engine's electrode, modes, coupling and Talbot nodes, and the engine of
//! the time traces (exact, or the FD on a named grid, `fd_forward`).

use crate::exact::{Coupling, ElectrodeProfile, ModeCounts};
use crate::fd::Scheme;
use crate::mesh::Spacing;
use crate::params::InertiaReading;

/// How the forward model is built from a parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForwardOptions {
    /// Electrode profile of the exact engine (uniform, linear, sheet resistance, …).
    pub electrode: ElectrodeProfile,
    /// Cosine modes kept (in z for the profiles that vary along the strip).
    pub modes: ModeCounts,
    /// Stress–charge coupling of the tip.
    pub coupling: Coupling,
    /// Reading of the second moment of area of the tip's beam.
    pub inertia: InertiaReading,
    /// Fixed-Talbot nodes of the time-domain kinds.
    pub talbot_nodes: usize,
    /// The engine of the `current` and `tip` traces (exact, or the FD on a grid).
    pub traces: TraceEngine,
}

impl Default for ForwardOptions {
    fn default() -> Self {
        ForwardOptions {
            electrode: ElectrodeProfile::Uniform,
            modes: ModeCounts { ny: 1, nz: 1 },
            coupling: Coupling::PaperEq39,
            inertia: InertiaReading::Standard,
            talbot_nodes: 24,
            traces: TraceEngine::Exact,
        }
    }
}

/// Which engine predicts the `current` and `tip` traces (impedance rows
/// always come from the exact engine).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TraceEngine {
    /// The exact engine, Talbot-inverted step and ramp responses.
    #[default]
    Exact,
    /// The 3D FD physical family on the given grid.
    Fd(FdForward),
}

/// The FD grid and step of the trace forward model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdForward {
    /// Cells \[nx, ny, nz\].
    pub cells: [usize; 3],
    /// Node distribution of x, y, z (x graded toward both electrodes to
    /// resolve the Debye layers).
    pub spacing: [Spacing; 3],
    /// Time scheme.
    pub scheme: Scheme,
    /// Step \[s\]: every lag t_i − t_k of the data a multiple of it.
    pub dt: f64,
}
