//! The `pareto` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The `pareto` stage: accuracy knobs swept per method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ParetoConfig {
    /// Series harmonics.
    pub harmonics: Vec<usize>,
    /// FD cells per axis (cubic grids of a manufactured solution).
    pub fd_cells: Vec<usize>,
    /// Beam tolerances.
    pub beam_tolerances: Vec<f64>,
    /// Physical FD cells n (grids n×3×n, linear attenuation) against the
    /// exact 3D solution; empty = not run.
    pub physical_cells: Vec<usize>,
    /// z-mode counts of the exact engine, each against 2× the largest + 1
    /// (at least 4001) on the finest physical grid; empty = not run.
    pub exact_modes: Vec<usize>,
}

impl Default for ParetoConfig {
    fn default() -> Self {
        ParetoConfig {
            harmonics: vec![2, 4, 8, 16, 32, 64],
            fd_cells: vec![8, 12, 16, 24, 32, 48],
            beam_tolerances: vec![1e-4, 1e-6, 1e-8, 1e-10, 1e-12],
            physical_cells: vec![8, 16, 32, 64],
            exact_modes: vec![17, 65, 257, 1025],
        }
    }
}
