//! Which nodes of a mesh axis are unknowns of a linear system.

use serde::{Deserialize, Serialize};

/// Which nodes of an axis are unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisBc {
    /// Boundary values given: interior nodes only.
    Dirichlet,
    /// Zero normal flux: every node, half cells at the ends.
    Neumann,
}

impl AxisBc {
    /// Every closure.
    pub const ALL: [AxisBc; 2] = [AxisBc::Dirichlet, AxisBc::Neumann];

    /// Stable name.
    pub fn name(self) -> &'static str {
        match self {
            AxisBc::Dirichlet => "dirichlet",
            AxisBc::Neumann => "neumann",
        }
    }

    /// Range of unknown node indices for an axis with `nodes` nodes.
    pub fn unknowns(self, nodes: usize) -> std::ops::Range<usize> {
        match self {
            AxisBc::Dirichlet => 1..nodes - 1,
            AxisBc::Neumann => 0..nodes,
        }
    }
}
