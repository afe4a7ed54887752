//! Dimensions and a second consistent unit system, for the unit-invariance
//! check of the paper-claims ledger.
//!
//! Every parameter gets its dimension as exponents of (length, time, mass,
//! charge, temperature, amount). Evaluating a formula with all inputs
//! converted to another consistent system (mm, ms, mg, mC, K, mmol) and
//! converting the result back must give the same physical value; a formula
//! that mixes dimensions (e.g. "1 − α̂1 coth α̂1h" of Eq 53) does not.
//!
//! The paper gives no units for the fitted constants of Table 2; the
//! dimensions assigned here are the ones that make each formula consistent
//! where that is possible (k_f as YI \[N·m²\] so the arcsin argument of Eq 67
//! is a number; k_g as a length so "+ g" of Eq 64 adds lengths).

use crate::params::{Attenuation, Params};

/// Exponents of (L, T, M, Q, Θ, N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dim(pub [i32; 6]);

impl Dim {
    /// Dimensionless.
    pub const ONE: Dim = Dim([0; 6]);
    /// Length.
    pub const LENGTH: Dim = Dim([1, 0, 0, 0, 0, 0]);
    /// Time.
    pub const TIME: Dim = Dim([0, 1, 0, 0, 0, 0]);
    /// Electric potential V = M L² T⁻² Q⁻¹.
    pub const VOLT: Dim = Dim([2, -2, 1, -1, 0, 0]);
    /// Moment N·m = M L² T⁻².
    pub const NEWTON_METRE: Dim = Dim([2, -2, 1, 0, 0, 0]);
    /// Stiffness YI, N·m² = M L³ T⁻².
    pub const NEWTON_METRE2: Dim = Dim([3, -2, 1, 0, 0, 0]);

    /// Product of dimensions (exponents add).
    pub fn times(self, o: Dim) -> Dim {
        let mut e = self.0;
        for (a, b) in e.iter_mut().zip(o.0) {
            *a += b;
        }
        Dim(e)
    }

    /// Dimension to an integer power.
    pub(crate) fn pow(self, k: i32) -> Dim {
        Dim(self.0.map(|e| e * k))
    }
}

/// A unit system: the size of each base unit in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSystem(pub [f64; 6]);

impl UnitSystem {
    /// SI.
    pub const SI: UnitSystem = UnitSystem([1.0; 6]);
    /// mm, ms, mg, mC, K, mmol.
    pub const MILLI: UnitSystem = UnitSystem([1e-3, 1e-3, 1e-6, 1e-3, 1.0, 1e-3]);

    /// SI value of one unit of dimension `d` in this system.
    pub fn unit(&self, d: Dim) -> f64 {
        self.0.iter().zip(d.0).map(|(u, e)| u.powi(e)).product()
    }

    /// A value in SI, expressed in this system.
    pub fn from_si(&self, value: f64, d: Dim) -> f64 {
        value / self.unit(d)
    }

    /// A value in this system, expressed in SI.
    pub fn to_si(&self, value: f64, d: Dim) -> f64 {
        value * self.unit(d)
    }
}

const L: Dim = Dim::LENGTH;
const T: Dim = Dim::TIME;
const V: Dim = Dim::VOLT;
/// mol/m³.
const CONC: Dim = Dim([-3, 0, 0, 0, 0, 1]);

/// Every parameter converted from SI to `u`.
pub fn convert_params(p: &Params, u: &UnitSystem) -> Params {
    let c = |v: f64, d: Dim| u.from_si(v, d);
    let mut q = p.clone();
    q.faraday = c(p.faraday, Dim([0, 0, 0, 1, 0, -1]));
    q.gas_constant = c(p.gas_constant, Dim([2, -2, 1, 0, -1, -1]));
    q.temperature = c(p.temperature, Dim([0, 0, 0, 0, 1, 0]));
    q.kappa_e = c(p.kappa_e, Dim([-3, 2, -1, 2, 0, 0]));
    q.c_minus = c(p.c_minus, CONC);
    q.d = c(p.d, Dim([2, -1, 0, 0, 0, 0]));
    q.delta_v = c(p.delta_v, CONC.pow(-1));
    q.young = c(p.young, Dim([-1, -2, 1, 0, 0, 0]));
    q.h = c(p.h, L);
    q.w = c(p.w, L);
    q.l = c(p.l, L);
    q.k_hat = p.k_hat.map(|k| c(k, L.pow(-2)));
    q.lambda = p.lambda.map(|l| c(l, T.pow(-1)));
    q.a_l = match p.a_l {
        Attenuation::Saturating { a0, a_inf, v_ref } => Attenuation::Saturating {
            a0,
            a_inf,
            v_ref: c(v_ref, V),
        },
        a => a,
    };
    // Ψ is a potential: each Υ/γ carries V over the length powers of its monomial (Eq 29).
    let up_len = [1, 1, 1, 2, 2, 2, 3, 0];
    for (v, k) in q.upsilon.iter_mut().zip(up_len) {
        *v = c(*v, V.times(L.pow(-k)));
    }
    for (v, k) in q.gamma.iter_mut().zip([2, 2, 3]) {
        *v = c(*v, V.times(L.pow(-k)));
    }
    // σ = σ0·∇C⁺ (Eq 39) is a stress: σ0 in Pa/(mol/m⁴).
    q.sigma_0 = c(p.sigma_0, Dim([3, -2, 1, 0, 0, -1]));
    // Eq (54): (κeσ0/F)·h³W·b·Υ̂ must be N·m; κeσ0/F is a charge, so b·Υ̂2 is V/m⁴.
    q.upsilon_hat_2 = c(p.upsilon_hat_2, V.times(L.pow(-4)));
    q.upsilon_hat_5 = c(p.upsilon_hat_5, V.times(L.pow(-5)));
    q.upsilon_hat_6 = c(p.upsilon_hat_6, V.times(L.pow(-6)));
    q.k_f = c(p.k_f, Dim::NEWTON_METRE2);
    q.tau_f = c(p.tau_f, T);
    q.k_g = c(p.k_g, L);
    q.tau_g = c(p.tau_g, T);
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Derived scales are physical: K \[1/s\] and a \[1/m\] convert back exactly.
    #[test]
    fn units_derived_scales_invariant() {
        let p = Params::default();
        let q = convert_params(&p, &UnitSystem::MILLI);
        let (dp, dq) = (p.derived().unwrap(), q.derived().unwrap());
        let u = UnitSystem::MILLI;
        assert_abs_diff_eq!(u.to_si(dq.k, T.pow(-1)) / dp.k, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(u.to_si(dq.a, L.pow(-1)) / dp.a, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn units_round_trip() {
        let u = UnitSystem::MILLI;
        let d = Dim::NEWTON_METRE2;
        assert_abs_diff_eq!(u.to_si(u.from_si(1.6e-6, d), d), 1.6e-6, epsilon = 1e-20);
        // 1 N·m² = 1e3 mN · 1e6 mm² … in (mm, ms, mg): kg·m³/s² = 1e6 mg·1e9 mm³/1e6 ms² = 1e9.
        assert_abs_diff_eq!(u.from_si(1.0, d), 1e9, epsilon = 1e-3);
    }
}
