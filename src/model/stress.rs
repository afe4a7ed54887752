//! The stress σ_zz \[paper Eqs (37)–(45)\].
//!
//! ```text
//! σ = σ0 ∇_A C⁺ = (σ0/r̂)(r_M ∂x + r_ew ∂y + r_el ∂z) C⁺                (37), (39)
//! σ = −(κe σ0/(F r̂)) (A1 + A2 + A3 + A4)                                 (41)
//! A1 = K̂ (r_M ∂xU1 + r_ew ∂yU1 + r_el ∂zU1)                              (42)
//! A2 + A3 + A4 = (r_M ∂x + r_ew ∂y + r_el ∂z) ∇²U2                        (43)–(45)
//! ```
//!
//! Printed reading: Eq (41) as above. Alternative [`StressReading::FromEq39`]:
//! σ0∇_A C⁺ with C⁺ of Eq (40) and φ of Eq (20), which carries k1·e^{−λt}
//! and ∇²U1 from its own modes — check `eq41_vs_eq39`.

use super::potential::Model;
use super::reading::StressReading;
use crate::error::{finite, Result};
use crate::field::Point;

impl Model {
    /// σ(x, y, z, t) \[Pa·(σ0 units)\] per the model's stress reading.
    ///
    /// ```
    /// use ipmc3d::field::Point;
    /// use ipmc3d::model::potential::{Model, ModelOptions};
    /// use ipmc3d::params::Params;
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let m = Model::new(&p, VoltageInput::Constant { value: 1.0 }, ModelOptions::default()).unwrap();
    /// // Mid-plane x = 0: U1 ∝ sinh(α̂1·0) = 0 and U2 = 0 (Ψ = 0 by default) → σ = 0.
    /// assert_eq!(m.sigma(Point::new(0.0, 0.003, 0.01, 0.0)).unwrap(), 0.0);
    /// ```
    pub fn sigma(&self, pt: Point) -> Result<f64> {
        self.sigma_with(pt, self.options().stress)
    }

    /// σ with an explicit reading (for the check comparing them).
    pub fn sigma_with(&self, pt: Point, reading: StressReading) -> Result<f64> {
        let p = self.params();
        let d = self.derived();
        let r = [p.r_m, p.r_ew, p.r_el];
        let dot = |g: [f64; 3]| r[0] * g[0] + r[1] * g[1] + r[2] * g[2];
        let pre = -p.kappa_e * p.sigma_0 / (p.faraday * d.r_hat);
        let sigma = match reading {
            StressReading::Printed => {
                let a = self.u1(pt.t)?.eval(pt.x, pt.y, pt.z)?;
                let b = self.series().point(pt.x, pt.y, pt.z)?;
                pre * (d.k_hat * dot(a.grad) + dot(b.grad_laplacian)) // Eqs (41)–(45)
            }
            StressReading::FromEq39 => pre * dot(self.eval(pt)?.grad_psi), // Eqs (37), (39), (40)
        };
        finite("model.stress", "sigma", sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::potential::ModelOptions;
    use crate::params::Params;
    use crate::signal::VoltageInput;
    use approx::assert_abs_diff_eq;

    /// With k1 = 1 and λ = 0 the two readings agree to rounding; with k1 = 2
    /// the printed one is off by exactly the factor k1·e^{−λt}.
    #[test]
    fn stress_readings_differ_by_time_factor() {
        let mut p = Params {
            h: 1e-3,
            w: 2e-3,
            l: 3e-3,
            k_hat: Some(4e6),
            harmonics: 4,
            ..Params::default()
        };
        p.upsilon[0] = 0.3;
        let pt = Point::new(0.4e-3, 0.9e-3, 1.3e-3, 0.0);
        let input = VoltageInput::Constant { value: 1.5 };
        let m = Model::new(&p, input, ModelOptions::default()).unwrap();
        let (a, b) = (
            m.sigma_with(pt, StressReading::Printed).unwrap(),
            m.sigma_with(pt, StressReading::FromEq39).unwrap(),
        );
        assert!((a - b).abs() < 1e-12 * a.abs(), "{a} vs {b}");
        p.k1 = 2.0;
        let m2 = Model::new(&p, input, ModelOptions::default()).unwrap();
        let ratio = m2.sigma_with(pt, StressReading::FromEq39).unwrap()
            / m2.sigma_with(pt, StressReading::Printed).unwrap();
        assert_abs_diff_eq!(ratio, 2.0, epsilon = 1e-12);
    }
}
