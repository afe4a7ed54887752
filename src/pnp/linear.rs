//! The linear (Eq 12 linearisation) steady state with blocking electrodes.
//!
//! Linearising the drift term (C⁺∇φ ≈ C⁻∇φ) gives J = (dκe/F)∂x(ψ − a²φ)
//! with ψ = ∂x²φ = −ρ/κe \[paper Eqs (12), (13)\]. At steady state the 1D flux
//! is uniform and zero at the blocking electrodes, so ψ − a²φ = const; both
//! ψ and φ are odd in x (odd boundary data, ±V/2), so const = 0:
//!
//! ```text
//! φ″ = a²φ,  φ(±h) = ±V/2   ⇒   φ = (V/2)·sinh(a x)/sinh(a h)
//! q = κe φ′(h) = κe a (V/2) coth(a h)
//! C⁺ = C⁻ + ρ/F = C⁻(1 − (F/RT)φ)   ∈ [C⁻(1 − v/2), C⁻(1 + v/2)],  v = V F/(RT)
//! ∫x ρ dx = −κe V (a h coth(a h) − 1)
//! ```
//!
//! C⁺ goes negative for |V| > 2RT/F ≈ 51 mV: reported, not clipped. The same
//! φ is what `tests/fd_physical.rs` verifies the linear FD of [`crate::fd`]
//! against at Table 1 values (observed order 2).

use super::scales::Scales;

/// Linear steady charge per area on the electrode x = +h \[C/m²\].
pub fn linear_charge(s: &Scales, volts: f64) -> f64 {
    s.kappa_e * s.a * 0.5 * volts / s.half_width().tanh()
}

/// Linear steady (min, max) of C⁺ \[mol/m³\]; min < 0 when |V| > 2RT/F.
pub fn linear_c_plus_extremes(s: &Scales, volts: f64) -> (f64, f64) {
    let v = (volts / s.thermal_voltage).abs();
    (s.c_minus * (1.0 - 0.5 * v), s.c_minus * (1.0 + 0.5 * v))
}

/// Linear steady potential φ(x) \[V\], overflow-safe for a h ≈ 5e3.
pub fn linear_phi(s: &Scales, volts: f64, x: f64) -> f64 {
    let (a, h) = (s.a, s.h);
    0.5 * volts * ((a * (x - h)).exp() - (-a * (x + h)).exp()) / (1.0 - (-2.0 * a * h).exp())
}

/// ∫ x ρ dx of the linear steady state \[C/m\].
pub fn linear_dipole(s: &Scales, volts: f64) -> f64 {
    let ah = s.half_width();
    -s.kappa_e * volts * (ah / ah.tanh() - 1.0)
}

/// Charge-centroid distance of the linear layer from its electrode \[m\]:
/// ∫₀ʰ(h − x)ρ dx / ∫₀ʰρ dx = (tanh(ah)/a − h·sech(ah))/(1 − sech(ah)) → 1/a.
pub fn linear_layer_thickness(s: &Scales) -> f64 {
    let ah = s.half_width();
    let sech = 1.0 / ah.cosh();
    (ah.tanh() / s.a - s.h * sech) / (1.0 - sech)
}
