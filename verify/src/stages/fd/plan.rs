//! What the validation at load builds for a stage to run (a leaf: the schema
//! holds it, the validation fills it, the stage reads it).

use ipmc3d::fd::RunOptions;

/// One refinement level as the stage runs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FdLevel {
    /// Cells per axis.
    pub cells: [usize; 3],
    /// Scheme, step, output times and solver of this level.
    pub options: RunOptions,
}
