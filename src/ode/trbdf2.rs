//! The TR-BDF2 constants, defined once for every TR-BDF2 stepper of the crate
//! (the FD schemes, the 1D and the 3D PNP).
//!
//! ```text
//! u* − (γΔt/2) f(tⁿ + γΔt, u*) = uⁿ + (γΔt/2) f(tⁿ, uⁿ)              (trapezoid)
//! uⁿ⁺¹ − wΔt f(tⁿ⁺¹, uⁿ⁺¹) = (u* − (1 − γ)² uⁿ)/(γ(2 − γ))          (BDF2)
//! γ = 2 − √2,  w = (1 − γ)/(2 − γ)                      [Bank1985], [Hosea1996] Eq (2.1)–(2.2)
//! ```
//!
//! With γ = 2 − √2 both stages share one iteration matrix (γ/2 = w), and the
//! scheme is L-stable.

/// γ = 2 − √2: the trapezoid stage ends at tⁿ + γΔt \[Bank1985\], \[Hosea1996\].
///
/// ```
/// let g = ipmc3d::ode::trbdf2::GAMMA;
/// assert!((g - 0.585_786_437_626_905).abs() < 1e-15);
/// assert!((g / 2.0 - (1.0 - g) / (2.0 - g)).abs() < 1e-15); // one iteration matrix
/// ```
pub const GAMMA: f64 = 2.0 - std::f64::consts::SQRT_2;

/// θ/Δt of the trapezoid stage, γ/2 \[Hosea1996\] Eq (2.1).
pub const TR_THETA: f64 = 0.5 * GAMMA;

/// θ/Δt of the BDF2 stage, w = (1 − γ)/(2 − γ) (= γ/2 up to rounding) \[Hosea1996\] Eq (2.2).
pub const BDF2_THETA: f64 = (1.0 - GAMMA) / (2.0 - GAMMA);

/// 1/(γ(2 − γ)): the scale of the BDF2 stage's right-hand side \[Hosea1996\] Eq (2.2).
pub const BDF2_SCALE: f64 = 1.0 / (GAMMA * (2.0 - GAMMA));

/// (1 − γ)²: the weight of uⁿ in the BDF2 stage's right-hand side \[Hosea1996\] Eq (2.2).
pub const BDF2_HISTORY: f64 = (1.0 - GAMMA) * (1.0 - GAMMA);

/// The next step over the last one, `h_next/h`, from the embedded error
/// estimate `err` of an accepted (`err ≤ 1`) or rejected step, in the norm
/// where 1 is the tolerance: the order-2 method's local error is O(h³), so
/// the elementary controller is 0.9·err^(−1/3) \[Hairer1993\] §II.4, clamped to
/// \[0.2, 5\] after an accepted step and to \[0.2, 0.9\] after a rejection (at
/// most 5 when the estimate is exactly 0). Every adaptive TR-BDF2 of the crate
/// (the 1D and the 3D PNP) uses it.
///
/// ```
/// use ipmc3d::ode::trbdf2::step_factor;
/// assert!((step_factor(1.0, true) - 0.9).abs() < 1e-15);
/// assert_eq!(step_factor(0.0, true), 5.0);
/// assert_eq!(step_factor(1e6, false), 0.2);
/// ```
pub fn step_factor(err: f64, accepted: bool) -> f64 {
    let fac = if err > 0.0 {
        0.9 * err.powf(-1.0 / 3.0)
    } else {
        5.0
    };
    if accepted {
        fac.clamp(0.2, 5.0)
    } else {
        fac.clamp(0.2, 0.9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The BDF2 stage reproduces a linear u exactly: with u* = u(γΔt) and
    /// uⁿ = u(0), (u* − (1 − γ)² uⁿ)/(γ(2 − γ)) + wΔt u′ = u(Δt) for u = 1 + t.
    #[test]
    fn trbdf2_bdf2_stage_exact_on_linear() {
        let dt = 0.37;
        let u = |t: f64| 1.0 + t;
        let lhs = BDF2_SCALE * (u(GAMMA * dt) - BDF2_HISTORY * u(0.0)) + BDF2_THETA * dt;
        assert!((lhs - u(dt)).abs() < 1e-15, "{lhs}");
        assert!((TR_THETA - BDF2_THETA).abs() < 1e-15);
    }
}
