//! Exact solution of the linear blocking-electrode problem on the box, and
//! its frequency response (impedance, transfer to charge and moment).
//!
//! # Problem
//!
//! ```text
//! x ∈ [−h, h], y ∈ [0, W], z ∈ [0, L]
//! ψ = ∇²φ,   ψ_t = d∇²ψ − Kψ                       [paper Eq (13), (15), (16)], ΔV = 0
//! x = ±h:    φ = ±V_I(t)/2 · E(y, z)                [paper Eq (19)]
//!            ∂x(ψ − a²φ) = 0                        (blocking: J = (dκe/F)∇(ψ − a²φ))
//! y, z faces: ∂nφ = 0, ∂nψ = 0;    φ = ψ = 0 at t = 0;   ρ = −κe ψ,  K = d a²  [paper Eq (18)]
//! ```
//!
//! # Derivation
//!
//! 1. Cosine modes. E = Σ E_jk cos(jπy/W) cos(kπz/L) satisfies the insulating
//!    conditions term by term, and so does every field below:
//!    ```text
//!    φ = Σ_jk φ_jk(x, t) cos(jπy/W) cos(kπz/L),   q² = (jπ/W)² + (kπ/L)²
//!    ```
//! 2. Laplace transform in t (zero initial state), per mode, g = E_jk V̂(s)/2:
//!    ```text
//!    ψ̂″ − q²ψ̂ = ((s + K)/d) ψ̂   ⇒  ψ̂ = α S_β(x),  β² = q² + (s + K)/d
//!    φ̂″ − q²φ̂ = ψ̂               ⇒  φ̂ = α d/(s + K) S_β(x) + b S_q(x)
//!    S_β(x) = sinh(βx)/sinh(βh)     (odd: the electrode data are antisymmetric)
//!    ```
//! 3. The electrode conditions, with T_β = β coth βh, T_q = q coth qh (T_0 = 1/h):
//!    ```text
//!    Dirichlet:  α d/(s + K) + b = g
//!    blocking:   α T_β (s + K − d a²)/(s + K) = a² b T_q
//!    ⇒ with s′ = s + K − d a² (= s) and D = d a² T_q + s′ T_β:
//!    ψ̂ = g a² (s + K) T_q S_β / D
//!    φ̂ = g [d a² T_q S_β + s′ T_β S_q] / D
//!    ```
//!    Limits: s → ∞ (t → 0⁺): φ̂ → g S_q, the pure dielectric (φ = V x/(2h) for
//!    q = 0). s → 0 (t → ∞ after a step, final value): φ → (V E_jk/2) S_β with
//!    β² = q² + a², ψ = a²φ — the Debye state: zero flux gives ψ − a²φ = const,
//!    and charge conservation (∫ψ dx = 0, ψ and φ odd) makes the constant 0.
//! 4. Electrode charge per area on x = +h (Gauss, conductor's surface charge):
//!    ```text
//!    q̂_e = κe ∂xφ̂(h) = κe g T_β T_q (s + K)/D,     î = s q̂_e
//!    ```
//!    For q = 0, −∫₀ʰ ρ dx = q_e − κe ∂xφ(0): the electrode carries the
//!    layer's image charge less the mid-plane displacement.
//! 5. Impedance of the W×L strip (only mode (0, 0) survives ∬ dA):
//!    ```text
//!    Z = V̂/Î = 1/(W L E_00 Y_a),  Y_a(s) = s κe T_β T_q (s + K)/(2D)|_{q=0}
//!      = (2/(κe W L)) [h/(s + K) + K/(s (s + K) T_β)]      (E = 1)
//!    ```
//!    The first term is the bulk R_bulk = 2h/(σ W L), σ = F²C⁻d/(RT) = κe K,
//!    in parallel with the geometric capacitance κe W L/(2h) (corner K); the
//!    second is the two double layers. Low frequency ([`LowFrequency`]):
//!    Z = 1/(sC) + R0 + O(s), C = κe W L a coth(ah)/2,
//!    R0 = R_bulk(1 − 3/(2ah) + …). For 1/(R_bulk C) ≪ ω ≪ K, Z → R_bulk.
//! 6. Moment \[paper Eq (51)\] with the exact ψ, two couplings ([`Coupling`]):
//!    `paper_eq39` σ = σ0∇_A C⁺ = −(κeσ0/(F r̂))(r_M∂x + r_ew∂y + r_el∂z)ψ
//!    \[paper Eqs (37), (39), (40)\] (the model's `StressReading::FromEq39`),
//!    and `charge_eigenstress` σ = α0ρ. With X1 = ∫x ψ̂ dx =
//!    2α(hT_β − 1)/β² per mode, see [`ExactSolution::moment_hat`]. For E = 1
//!    the paper coupling gives M ≡ 0 (ψ does not vary along z or y).
//!    Tip, small deflection [paper Eq (59)]: ∫₀ᴸ (L − z) M(z) dz/(YI).
//! 7. Time domain ([`mod@time`]): numerical inversion, fixed Talbot and de Hoog
//!    ([`Inversion`]); PRBS by superposition of step responses, chirp by
//!    Duhamel's integral, sine by its residues plus a Talbot transient.
//! 8. Poles: D(s) = 0, real and negative; the slowest is the charging time
//!    ([`ExactSolution::charging_time`]), τ ≈ h a coth(ah)/K = R_bulk C.
//!
//! Every hyperbolic function is evaluated as an overflow-safe ratio
//! ([`mod@ratios`]), so all of this is finite at Table 1's a·h ≈ 5.2e3.
//!
//! # Accuracy (tested in `tests.rs`)
//!
//! - Talbot (M = 24) and de Hoog (M = 24, tol 1e-15) agree on the Table 1
//!   step response from 1e-4 s to 1 s to 1.0e-12 of V/2 (φ) and 2.1e-13
//!   relative (electrode charge); the tests require ≤ 1e-8. Both reproduce
//!   known transform pairs to ≤ 1e-10; sine by both routes agree to 1e-13.
//! - Limits: dielectric at t = 1e-7 s to 2.9e-8 of V/2, Debye state at 40τ to
//!   1.7e-13; Z(iω) = R0 + 1/(iωC) to 1.9e-10 at ω = 1e-3/τ.
//! - Charging time (Table 1): pole 0.1475683 s, late-time decay agrees to
//!   2.6e-10, R_bulk·C = 0.1475824 s (−1/(2ah) apart).
//! - Against the physical FD: order 2 in space (a·h = 10, 50, 1D; 3D linear
//!   attenuation in L2 and away from the z-face corners, where the
//!   Dirichlet–Neumann corner singularity limits the max norm to order 1),
//!   order 2 in time (TR-BDF2, sine input).
//! - Spatial modes are exact per mode; the truncation of a profile's cosine
//!   series (Linear: E_0k ∝ 1/k²) is the caller's choice of [`ModeCounts`].
//!
//! Time-domain current ([`Quantity::CurrentRegular`]): after a step the
//! current has a δ at t = 0, the displacement current that charges the
//! geometric capacitance C_geo = κe W L E_00/(2h) at once
//! ([`ExactSolution::geometric_capacitance`]; Î → s C_geo V̂ as s → ∞). It is
//! split off analytically, I = C_geo dV_I/dt + I_reg with
//! Î_reg = s(Q̂ − C_geo)V̂, and only I_reg is inverted; I_reg(0⁺) = E_00 ΔV/R_bulk.
//! Tested: I_reg(0⁺) to 1.0e-6, I_reg = dQ/dt to 1.7e-7, Talbot vs de Hoog
//! 2.7e-11, Q(0⁺) = C_geo ΔV to 1.0e-6.
//!
//! # References
//!
//! - `[AbateValko2004]` J. Abate, P. P. Valkó, *Multi-precision Laplace
//!   transform inversion*, Int. J. Numer. Meth. Engng 60 (2004) 979–993 (fixed Talbot).
//! - `[deHoog1982]` F. R. de Hoog, J. H. Knight, A. N. Stokes, *An improved
//!   method for numerical inversion of Laplace transforms*, SIAM J. Sci. Stat.
//!   Comput. 3 (1982) 357–366.

pub mod charging;
pub mod distributed_rc;
pub mod grid;
pub mod inversion;
pub mod kernel;
pub mod profile;
pub mod ratios;
pub mod solution;
pub mod time;
pub mod tip_elastica;

#[cfg(test)]
mod tests;

pub use charging::{ChargingTime, LowFrequency};
pub use distributed_rc::DistributedRc;
pub use grid::GridField;
pub use inversion::Inversion;
pub use kernel::Physics;
pub use profile::ElectrodeProfile;
pub use ratios::C64;
pub use solution::{Coupling, ExactSolution, FieldHat, FrequencyPoint, ModeCounts};
pub use time::Quantity;
#[cfg(test)]
mod tests_fd;
#[cfg(test)]
mod tests_modes;
