//! The `coupling_tips` section of a scene file.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use ipmc3d::signal::VoltageInput;

use crate::stages::pnp3d::Nonlinear3d;
use crate::stages::PAPER_VOLTS;

/// The `coupling_tips` section: tip trajectories of both couplings from the
/// model, the physical FD, the exact engine and the 1D nonlinear PNP, on one
/// time grid (`dt` the FD step and the sampling step), for each input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CouplingTipsConfig {
    /// Inputs (empty = the paper's sine, chirp and PRBS at 2.3 V).
    pub inputs: Vec<VoltageInput>,
    /// End time \[s\] in (0, 100\], a multiple of `dt`.
    pub t_end: f64,
    /// Sampling step and FD time step \[s\] (at most 1/20 of a PRBS bit).
    pub dt: f64,
    /// FD cells \[nx, ny, nz\] (tanh-graded x toward both electrodes).
    pub fd_cells: [usize; 3],
    /// First FD cell at each electrode \[m\] (below the Debye length to resolve the layer).
    pub fd_first_cell_m: f64,
    /// Cosine modes in z of the exact engine, 1 ..= 4096 (one mode in y is
    /// exact for both moments: the U1 y-factor is symmetric about W/2).
    pub exact_modes_z: usize,
    /// Fixed-Talbot nodes of the exact engine's time inversion, 8 ..= 64.
    pub talbot_nodes: usize,
    /// The exact engine is evaluated at every n-th sample of a chirp (its
    /// Duhamel integral costs ~10³ inversions per sample), 1 ..= 100.
    pub chirp_exact_stride: usize,
    /// Cells of the 1D PNP axis ([`ipmc3d::pnp::sweep_axis`]), 50 ..= 20000.
    pub pnp_cells: usize,
    /// The 3D nonlinear PNP beside its linear FD counterpart, twice on this
    /// grid and steps (electrodes with the linear A(z), and with the model's
    /// Y·Z trace of U1), the sine input only; absent = not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pnp_3d: Option<Nonlinear3d>,
}

impl CouplingTipsConfig {
    /// The inputs to run: `inputs`, or if empty the paper's three at 2.3 V
    /// (as scene `table1-physical`): sine 0.16 Hz, chirp 0.05–1 Hz over
    /// 6.25 s, PRBS of 0.5 s bits (seed 7).
    pub fn inputs_or_paper(&self) -> Vec<VoltageInput> {
        if !self.inputs.is_empty() {
            return self.inputs.clone();
        }
        vec![
            VoltageInput::Sine {
                amplitude: PAPER_VOLTS,
                frequency: 0.16,
                phase: 0.0,
            },
            VoltageInput::Chirp {
                amplitude: PAPER_VOLTS,
                f0: 0.05,
                f1: 1.0,
                duration: 6.25,
            },
            VoltageInput::Prbs {
                amplitude: PAPER_VOLTS,
                bit_time: 0.5,
                seed: 7,
            },
        ]
    }
}

impl Default for CouplingTipsConfig {
    fn default() -> Self {
        CouplingTipsConfig {
            inputs: Vec::new(),
            t_end: 6.25,
            dt: 0.025,
            fd_cells: [96, 3, 16],
            fd_first_cell_m: 2e-9,
            exact_modes_z: 64,
            talbot_nodes: 24,
            chirp_exact_stride: 10,
            pnp_cells: 400,
            pnp_3d: None,
        }
    }
}
