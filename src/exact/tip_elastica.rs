//! Large-deflection tip from the exact moment: M(z, t) sampled on \[0, L\],
//! tabulated (natural cubic spline) and integrated in arc length by
//! [`crate::beam::solve_arc_length`] (θ′ = M/(YI), the moment carried by the material).

use super::inversion::Inversion;
use super::solution::{Coupling, ExactSolution};
use super::time::Quantity;
use crate::beam::{
    solve_arc_length, Beam, Interpolation, MomentCoordinate, Shape, Tabulated, Tolerance,
};
use crate::error::{Error, Result};
use crate::signal::VoltageInput;

impl ExactSolution {
    /// The elastica of `beam` under the exact moment at time `t` for `input`,
    /// with `samples` ≥ 3 equally spaced moment samples and relative tolerance `rel`.
    #[allow(clippy::too_many_arguments)]
    pub fn tip_elastica(
        &self,
        input: &VoltageInput,
        t: f64,
        coupling: Coupling,
        beam: &Beam,
        samples: usize,
        method: Inversion,
        rel: f64,
    ) -> Result<Shape> {
        beam.validate()?;
        if samples < 3 {
            return Err(Error::invalid("samples", samples, ">= 3"));
        }
        let l = self.ph.l;
        let zs: Vec<f64> = (0..samples)
            .map(|i| l * i as f64 / (samples - 1) as f64)
            .collect();
        let ms: Vec<f64> = zs
            .iter()
            .map(|&z| self.response(&Quantity::Moment { z, coupling }, input, t, method))
            .collect::<Result<_>>()?;
        let table = Tabulated::new(zs, ms, Interpolation::CubicNatural)?;
        solve_arc_length(
            beam,
            &table,
            MomentCoordinate::MaterialArcLength,
            &Tolerance::new(rel)?,
        )
    }
}
