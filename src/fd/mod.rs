//! Finite-difference ground truth for the potential \[paper Eq (16)\].
//!
//! ```text
//! ∂t ∇²φ = d ∇⁴φ − K ∇²φ            [paper Eq (16)]
//! ⇔  ψ_t = d ∇²ψ − K ψ + s,   ∇²φ = ψ        (s = 0 except for manufactured fields)
//! ```
//!
//! on x ∈ \[−h, h\], y ∈ \[0, W\], z ∈ \[0, L\].
//!
//! ## Discretisation
//!
//! *Grid* ([`crate::mesh::Grid`], [`crate::mesh::Axis`]): a tensor product of 1D node sets x_0 < … < x_n,
//! boundary nodes included, each uniform or stretched (geometric, tanh)
//! toward chosen faces. Node i owns the dual cell between the face midpoints,
//! of length V_i = (x_{i+1} − x_{i−1})/2 (half cells V_0 = (x_1 − x_0)/2 at the ends).
//!
//! *Operator* (vertex-centred finite volume, conservative form):
//!
//! ```text
//! (L_x u)_i = [ c_{i+½}(u_{i+1} − u_i) − c_{i−½}(u_i − u_{i−1}) ] / V_i,   c_{i+½} = 1/(x_{i+1} − x_i)
//! L = L_x + L_y + L_z
//! ```
//!
//! second order on smoothly graded grids; M·L with M = diag(V_x V_y V_z)
//! is symmetric (negative semi-definite), so CG applies to M(αI − βL).
//! At a zero-flux face the missing face term is simply absent (L_N);
//! at a Dirichlet face the boundary node is given and lifted into the right-hand side.
//! Matrix-free: [`laplacian::apply`]; assembled: [`crate::linalg::assemble::assemble`].
//!
//! *Time*: the closed set [`Scheme`] (backward Euler, BDF2, TR-BDF2, Crank–Nicolson);
//! every implicit stage (I − θ(d L − K))ψ = r and the Poisson problem are solved
//! exactly by the separable direct solver [`crate::linalg::Separable`] or by PCG
//! ([`crate::linalg::Pcg`]). [`propagator::propagate`] advances the semi-discrete
//! problem exactly in time.
//!
//! *Boundary families* ([`BoundaryFamily`]):
//!
//! - verification: φ and ψ Dirichlet on all six faces, and ψ at t = 0, from a
//!   [`crate::field::Field`]; the boundary values enter the interior systems
//!   through the lifting θ d (L g). ψ evolves alone; φ is one Poisson solve per
//!   output time.
//! - physical [paper Eq (19)]: φ = ±V_I(t)/2·A(z) at x = ±h (A = 1, or linear
//!   from 1 at z = 0 to a_L(V_I) at z = L), blocking ∂x(ψ − a²φ) = 0 there, zero
//!   flux of φ and ψ on the four other faces; at t = 0 ψ = 0 and φ solves Laplace
//!   with the electrode data (the zero state when V_I(0) = 0). The ψ flux
//!   through an electrode is a² times the φ flux, read off the half-cell
//!   Poisson balance at the electrode node, ∂xφ|₀ = V₀\[(L_Nφ)₀ − ψ₀\]. Hence
//!
//! ```text
//! electrode nodes:  f = d L_N ψ + (d a² − K) ψ − d a² L_N φ
//! other nodes:      f = d L_N ψ − K ψ,         L_N φ = ψ
//! Σ V f = (d a² − K) Σ V ψ = 0                  (K = d a², Eq 18)
//! ```
//!
//!   so the discrete charge Σ V ψ is conserved exactly. Each stage
//!   ψ − θ f(ψ, φ) = r together with the Poisson rows is solved monolithically:
//!   in (y, z)-cosine space one 2×2-block tridiagonal system per mode across x,
//!   in the unknowns (ψ, a²φ).
//! - physical with traces on every face ([`BoundaryFamily::PhysicalTraces`]):
//!   as physical, but φ is held at a field's trace on the side faces
//!   y = 0, W, z = 0, L too (ions still blocking there): the FD of the model's
//!   own problem. Discretisation, conservation and the Schur-complement CG
//!   stage (the coupled stage no longer separates) are derived in the
//!   module doc of `traced`.

pub mod diagnostics;
pub mod frequency;
pub mod propagator;

mod integrate;
pub mod interpolate;
pub mod laplacian;
pub mod manufactured;
mod options;
mod physical;
mod scheme;
mod stepper;
mod traced;
mod verification;

pub use integrate::{
    electrode_amplitude, integrate, integrate_cancellable, BoundaryFamily, ElectrodeProfile,
    ProbeSeries, RunStats, Solution,
};
pub use options::{ProbePoint, RunOptions, SolverChoice};
pub use scheme::Scheme;
pub use traced::steady_state_traces;
