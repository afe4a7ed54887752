//! Constants derived from [`Params`], computed in one place.

use serde::{Deserialize, Serialize};

use super::Params;

/// Which moment of inertia to use in YI \[paper Eq (60)\].
///
/// Printed reading: I = ∫∫∫(x² + z²) dx dy dz ⇒ I = (2/3)h³WL. The stated
/// result drops the z² term of its own integral and has units m⁵, not m⁴.
/// Alternative: the bending moment of inertia of the h×W cross-section,
/// W(2h)³/12 = (2/3)h³W — check `eq60_integral_vs_result` and the unit-invariance
/// check show which one is dimensionally consistent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum InertiaReading {
    /// (2/3)h³WL — Eq (60)'s stated result.
    Eq60Printed,
    /// (2/3)h³WL + (2/3)hWL³ — Eq (60)'s integral evaluated as written.
    Eq60Integral,
    /// W(2h)³/12 = (2/3)h³W — the standard cross-section second moment.
    Standard,
}

impl InertiaReading {
    /// Every reading, for checks and reports to iterate.
    pub const ALL: [InertiaReading; 3] = [
        InertiaReading::Eq60Printed,
        InertiaReading::Eq60Integral,
        InertiaReading::Standard,
    ];

    /// Stable name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            InertiaReading::Eq60Printed => "eq60_printed",
            InertiaReading::Eq60Integral => "eq60_integral",
            InertiaReading::Standard => "standard",
        }
    }

    /// I for half-thickness `h`, width `w`, length `l`.
    pub fn inertia(self, h: f64, w: f64, l: f64) -> f64 {
        match self {
            InertiaReading::Eq60Printed => 2.0 / 3.0 * h.powi(3) * w * l, // Eq (60), result
            InertiaReading::Eq60Integral => {
                2.0 / 3.0 * h.powi(3) * w * l + 2.0 / 3.0 * h * w * l.powi(3) // Eq (60), integral
            }
            InertiaReading::Standard => w * (2.0 * h).powi(3) / 12.0,
        }
    }
}

/// Constants derived from validated parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// K̃ = (1 − C⁻ΔV)/(RT) \[mol/J\] \[paper Eq (11)\].
    pub k_tilde: f64,
    /// K = F²C⁻d(1 − C⁻ΔV)/(RTκe) \[1/s\] \[paper Eq (14)\].
    pub k: f64,
    /// a = √(F²C⁻(1 − C⁻ΔV)/(RTκe)) \[1/m\] \[paper Eq (18)\].
    pub a: f64,
    /// θ = 1/W \[1/m\] (below Eq 25).
    pub theta: f64,
    /// K̂ [1/m²]: the given value, or a² by default.
    pub k_hat: f64,
    /// λ [1/s]: the given value, or K − d·K̂ by default.
    pub lambda: f64,
    /// r̂ = √(r_M² + r_ew² + r_el²) \[paper Eq (38)\].
    pub r_hat: f64,
}

impl Derived {
    /// Computes the derived constants; `p` must be validated.
    pub fn new(p: &Params) -> Self {
        let k_tilde = (1.0 - p.c_minus * p.delta_v) / (p.gas_constant * p.temperature); // Eq (11)
        let k = p.faraday * p.faraday * p.c_minus * p.d * k_tilde / p.kappa_e; // Eq (14)
        let a = (p.faraday * p.faraday * p.c_minus * k_tilde / p.kappa_e).sqrt(); // Eq (18)
        let k_hat = p.k_hat.unwrap_or(a * a);
        let lambda = p.lambda.unwrap_or(k - p.d * k_hat);
        Derived {
            k_tilde,
            k,
            a,
            theta: 1.0 / p.w,
            k_hat,
            lambda,
            r_hat: (p.r_m * p.r_m + p.r_ew * p.r_ew + p.r_el * p.r_el).sqrt(), // Eq (38)
        }
    }

    /// Debye length 1/a \[m\].
    pub fn debye_length(&self) -> f64 {
        1.0 / self.a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// The scales DESIGN.md quotes for Table 1, recomputed.
    #[test]
    fn derived_table1_scales() {
        let p = Params::default();
        let dv = p.derived().unwrap();
        assert!((dv.k / 3.52e4 - 1.0).abs() < 5e-3, "K = {}", dv.k);
        assert!((dv.a / 5.85e7 - 1.0).abs() < 5e-3, "a = {}", dv.a);
        assert_abs_diff_eq!(dv.debye_length() / 17.1e-9, 1.0, epsilon = 1e-2);
        assert_abs_diff_eq!(p.h * dv.a / 5.2e3, 1.0, epsilon = 1e-2);
        assert_abs_diff_eq!(p.h * p.h / p.d / 767.3, 1.0, epsilon = 1e-3);
        // Default λ = K − dK̂ = K − d a² vanishes to rounding (Evidence 1: K/d = a²).
        assert!(dv.lambda.abs() < 1e-12 * dv.k, "lambda = {}", dv.lambda);
    }

    #[test]
    fn inertia_readings_relations() {
        let (h, w, l) = (0.0889e-3, 6e-3, 28e-3);
        let std = InertiaReading::Standard.inertia(h, w, l);
        let printed = InertiaReading::Eq60Printed.inertia(h, w, l);
        assert_abs_diff_eq!(printed / std, l, epsilon = 1e-15 * l);
        assert_abs_diff_eq!(std, 2.0 / 3.0 * h.powi(3) * w, epsilon = 1e-15 * std);
        assert!(InertiaReading::Eq60Integral.inertia(h, w, l) > printed);
    }
}
