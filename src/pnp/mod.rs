//! Nonlinear Poisson–Nernst–Planck ground truth, cations mobile, anions fixed,
//! in 1D across the thickness and in 3D on the box (see
//! [3D driver](#3d-driver) below).
//!
//! ```text
//! ∂tC⁺ = −∂xJ,   J = −d(∂xC⁺ + (F/RT) C⁺ ∂xφ)          [paper Eqs (5)–(9), ΔV = 0]
//! −κe ∂x²φ = F(C⁺ − C⁻)                                  [paper Eqs (1)–(4)]
//! φ(±h) = ±V_I(t)/2,   J(±h) = 0,   C⁺(x, 0) = C⁻
//! ```
//!
//! # Scaling
//!
//! c = C⁺/C⁻, ϕ = φF/(RT), ξ = a·x, τ = K·t with a (Debye) and K = d a² from
//! \[paper Eqs (14), (18)\] — see [`scales`]. Then ∂τc = ∂ξ(∂ξc + c∂ξϕ),
//! −∂ξ²ϕ = c − 1 on \[−a h, a h\] (a h ≈ 5.2e3 for Table 1). Charge per area
//! q = q₀ q̃ with q₀ = κe a RT/F.
//!
//! # Discretisation
//!
//! Vertex-centred finite volumes on the graded axis ([`crate::mesh::Axis`]):
//! nodes ξᵢ, dual cells of volume Vᵢ (half cells at the electrodes),
//! Scharfetter–Gummel fluxes at the cell faces (`operator.rs`), lumped mass.
//! Poisson: the conservative three-point operator with Dirichlet ϕ at the
//! electrode nodes. Unknowns (cᵢ, ϕᵢ) per node: every implicit stage is one
//! 2×2-block tridiagonal Newton system ([`newton`]).
//!
//! **Conservation.** The electrode faces carry zero flux (blocking; a
//! Faradaic leak, [`double_layer`], replaces them by reaction fluxes), so Σᵢ Vᵢ ċᵢ = 0
//! telescopes exactly, and because the Newton Jacobian's c-rows sum to the
//! mass term, every full Newton update preserves Σ Vᵢ cᵢ (= the trapezoid
//! integral of C⁺) to rounding, converged or not.
//!
//! **Positivity.** For frozen ϕ the c-block of a backward-Euler stage,
//! Vᵢ + k\[B(δᵢ)/Δᵢ + B(−δᵢ₋₁)/Δᵢ₋₁\] on the diagonal and −kB(·)/Δ ≤ 0 off it
//! (B > 0), has column sums Vᵢ > 0: it is a strictly column-diagonally
//! dominant M-matrix, its inverse is ≥ 0 and c_new = A⁻¹(V c_old) > 0 (the
//! Gummel map of an implicit step preserves positivity for any k). TR-BDF2
//! stages have right-hand sides that are not sign-definite, so for them
//! positivity is enforced, not proven: Newton never lets cᵢ drop below a
//! tenth of its value per iteration, and a step with any cᵢ ≤ 0 is rejected
//! and retried smaller. The tests check min C⁺ > 0 at 3 V on Table 1.
//!
//! # Double layer
//!
//! [`DoubleLayer`] adds, each off by default, a Stern layer (Robin electrode
//! rows ϕ ± δ∂ξϕ = ±v/2), a Bikerman steric limit (the modified
//! Scharfetter–Gummel flux whose zero-flux state is the Bikerman profile) and
//! a linear Faradaic leak (reaction fluxes through the electrode faces) —
//! derivations in [`double_layer`], the independent equilibrium in
//! [`equilibrium_layer`], the bias-dependent small-signal response in
//! [`small_signal`]. In 1D every solver takes all three
//! ([`Pnp1d::with_double_layer`]; the leak: 1D only);
//! so does the 3D driver ([`Pnp3d::with_double_layer`]: the modified flux
//! face by face, the Robin rows on the electrode planes, and the same rows in
//! the separable preconditioner, so P stays exact for a 1D state). With every
//! option off the operators, steady solver and steppers run their historical
//! expressions.
//!
//! # Time stepping
//!
//! Adaptive TR-BDF2 ([`stepper`]); the response spans 1/K ≈ 28 µs to the
//! charging time and beyond.
//!
//! # Electrode charge
//!
//! q = κe ∂xφ(h) (the charge on the electrode at x = +h, positive for V > 0),
//! read discretely from the half-cell Poisson balance at the electrode node,
//! q̃₊ = (ϕₙ − ϕₙ₋₁)/Δₙ₋₁ − Vₙ(cₙ − 1). Summing the Poisson rows gives
//! q̃₊ + q̃₋ = −Σ Vᵢ(cᵢ − 1), which is 0 by conservation: the two electrode
//! charges are opposite exactly, and at steady state (no bulk field) q equals
//! minus the ionic charge of the upper half (both tested).
//!
//! # Small-voltage limit
//!
//! Under V ↦ −V, x ↦ −x the problem maps to itself with c(x) ↦ c(−x), so
//! q(V) is odd: q = q_lin·(1 + O(V²)), and the relative difference to the
//! linear (Eq 12) charge vanishes at rate 2 in V (tested).
//!
//! # 3D driver
//!
//! [`Pnp3d`] solves the same problem on \[−h, h\] × \[0, W\] × \[0, L\]:
//!
//! ```text
//! ∂tC⁺ = −∇·J,   J = −d(∇C⁺ + (F/RT) C⁺ ∇φ)                [paper Eq (9), ΔV = 0]
//! −κe ∇²φ = F(C⁺ − C⁻)                                    [paper Eqs (4)–(5)]
//! x = ±h:  φ = ±V_I(t)/2·A(y, z),  J·n = 0    A = 1, 1 + (a_L − 1) z/L [paper Eq (19)],
//!                                            Y·Z of U1 [paper Eq (21)] or a table (FaceProfile)
//! y, z faces:  J·n = 0,  ∂nφ = 0;          C⁺(·, 0) = C⁻
//! ```
//!
//! **Discretisation** (`grid3d.rs`). The tensor grid of [`crate::mesh::Grid`]
//! (graded x, uniform or graded y, z) scaled by a, vertex-centred dual cells
//! of volume V^x_i V^y_j V^z_k, a Scharfetter–Gummel flux through each of the
//! six faces (area × the 1D flux of the face's axis), zero flux through the
//! box faces, the conservative seven-point Poisson operator with Dirichlet
//! rows on the electrode planes, lumped mass. The rows are divided by the
//! in-plane area V^y_j V^z_k, so that a state constant in (y, z) has exactly
//! the rows of the 1D operator: with uniform electrodes the 3D solution *is*
//! the 1D one (tested: 3.6e-12 in c). Conservation: the face fluxes
//! telescope; positivity: the M-matrix argument of the 1D scheme holds face
//! by face (B > 0 on every axis).
//!
//! **Time stepping** (`driver3d.rs`). Given step sequences (fixed or e.g.
//! geometric) with [`SCHEMES_3D`] of [`crate::fd::Scheme`]: backward Euler (order 1) or TR-BDF2,
//! γ = 2 − √2 (order 2), both L-stable, the stage formulas of the 1D
//! stepper; a step whose Newton solve fails is split in halves, recursively
//! (at most 2¹⁰ pieces). No error-controlled step size in 3D yet.
//!
//! **Newton–Krylov** (`newton3d.rs`, `precond3d.rs`). Each stage is the 2N
//! system R(c, ϕ) = 0, solved by the damped Newton of the 1D driver (the
//! positivity cap and the natural monotonicity test \[Deuflhard2004\]). The
//! correction J δ = −R is solved by restarted GMRES ([`crate::linalg::gmres`],
//! right-preconditioned, to 1e-10 relative) with the exact Jacobian–vector
//! product (face derivatives of B computed once per Newton iteration). The
//! preconditioner P is the linearised operator with (y, z)-independent
//! coefficients: the exact x-Jacobian averaged over each x-plane plus the
//! lateral part linearised at a small lateral potential difference
//! (dF ≈ −∇dc − c̄∇dϕ, c̄ the plane mean). P separates: the in-plane
//! eigen-transforms of [`crate::linalg`] (the Neumann [`crate::linalg::Eigen1d`]
//! of y and z that [`crate::linalg::Separable`] uses) turn it into one
//! 2×2-block tridiagonal system in x per in-plane mode, the structure of the
//! linear physical family's blocking-electrode stage (`fd/physical.rs`); at
//! c = 1, ϕ = 0 it *is* that operator. Measured GMRES iterations per Newton
//! iteration: 1 with uniform electrodes (P = J), 4–6 near the small-voltage
//! limit with a_L = 0.5, 3 (max 3) in the first 2.3 V step on the physical
//! 256×64×180 grid, 4–9 at 3 V early (t < 3 ms), up to 15 by 10 ms and up
//! to 36 by 30 ms once the 3 V Debye layers are deep (the plane averages
//! then miss the z-variation of the layers).
//!
//! Conservation under inexact solves: the Krylov residual η breaks Σ V δc = 0
//! at order η, so each Newton update is followed by c ← c·N₀/Σ V c (exact to
//! rounding; tested 3e-16 at 3 V). Updates below the Newton resolution
//! tol·atol_c are clipped per node at c/10 instead of shortening the whole
//! step (the Krylov error is absolute, and a depleted c is ~1e-33).
//! Deterministic: node-local stencil sums and chunked dot products (bitwise
//! identical for any thread count).
//!
//! # References
//!
//! - `[ScharfetterGummel1969]` D. L. Scharfetter, H. K. Gummel, *Large-signal
//!   analysis of a silicon Read diode oscillator*, IEEE Trans. Electron Devices
//!   16 (1969) 64–77.
//! - `[Bank1985]` R. E. Bank, W. M. Coughran, W. Fichtner, E. H. Grosse,
//!   D. J. Rose, R. K. Smith, *Transient simulation of silicon devices and
//!   circuits*, IEEE Trans. CAD 4 (1985) 436–451.
//! - `[Deuflhard2004]` P. Deuflhard, *Newton Methods for Nonlinear Problems*,
//!   Springer (2004), §3.3 (natural monotonicity test).
//! - `[HoseaShampine1996]` M. E. Hosea, L. F. Shampine, *Analysis and
//!   implementation of TR-BDF2*, Appl. Numer. Math. 20 (1996) 21–37.

pub mod adaptive3d;
pub(crate) mod bernoulli;
pub mod coupling;
pub mod double_layer;
pub mod driver;
pub(crate) mod driver3d;
pub(crate) mod electrode3d;
pub mod equilibrium;
pub mod equilibrium_layer;
pub(crate) mod grid3d;
pub mod linear;
pub mod mms3d;
pub mod newton;
pub(crate) mod newton3d;
pub(crate) mod operator;
pub(crate) mod precond3d;
pub mod scales;
pub mod small_signal;
pub mod steady;
pub mod stepper;
pub mod sweep;

pub use adaptive3d::{AdaptiveRun3d, StepOptions3d};
pub use bernoulli::{bernoulli, bernoulli_derivative};
pub use coupling::tip_small_deflection;
pub use double_layer::{
    bikerman_c, g_first_integral_steric, linear_leak_pole, DoubleLayer, Faradaic, Steric, Stern,
};
pub use driver::{Field, Pnp1d, Run, Sample, StepOptions};
pub use driver3d::{Field3d, Options3d, Pnp3d, Run3d, Sample3d, SCHEMES_3D};
pub use electrode3d::FaceProfile;
pub use equilibrium::{equilibrium, g_first_integral, Equilibrium};
pub use equilibrium_layer::{equilibrium_double_layer, LayerEquilibrium};
pub use linear::{
    linear_c_plus_extremes, linear_charge, linear_dipole, linear_layer_thickness, linear_phi,
};
pub use newton::NewtonOptions;
pub use newton3d::KrylovStats;
pub use scales::{Mesh, Scales};
pub use small_signal::{SmallSignal, SmallSignalPole};
pub use stepper::StepStats;
pub use sweep::{
    linearisation_sweep, linearisation_sweep_cancellable, sweep_axis, sweep_voltages,
    LinearisationRow, SweepPoint,
};

#[cfg(test)]
mod tests;
