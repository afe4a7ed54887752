//! # ipmc3d — a numerical-verification harness for a closed-form 3D IPMC model
//!
//! The paper (Annabestani, Naghavi, Maymandi Nejad, "Full Analytical 3D Ion
//! Transport Model for Large Deformable IPMC Soft Actuator") gives a triple
//! series potential φ(x, y, z, t) claimed to solve
//!
//! ```text
//! ∂t ∇²φ = d ∇⁴φ − K ∇²φ          [paper Eq (16)]
//! ```
//!
//! on the box \[−h, h\] × \[0, W\] × \[0, L\], then stress, bending moment and a
//! large-deflection tip formula. This crate implements that model as printed
//! (and the alternative readings where the print is ambiguous) and checks it
//! against independent numerical ground truth.
//!
//! ## Paper symbols → identifiers
//!
//! | paper | identifier |
//! |---|---|
//! | F, R, T, κe, C⁻, d, ΔV, Y | [`params::Params`] `faraday`, `gas_constant`, `temperature`, `kappa_e`, `c_minus`, `d`, `delta_v`, `young` |
//! | h, W, L | `Params::h`, `Params::w`, `Params::l` (h is the half-thickness) |
//! | K̃ (Eq 11), K (Eq 14), a (Eq 18), θ, r̂ (Eq 38) | [`params::Derived`] `k_tilde`, `k`, `a`, `theta`, `r_hat` |
//! | K̂, k1, λ, μ | `Params::k_hat`, `k1`, `lambda`, `mu` |
//! | a_L(V_I) (Eq 19) | [`params::Attenuation`] |
//! | Υ1..Υ8, γ1..γ3 (Eq 29) | `Params::upsilon`, `Params::gamma` |
//! | V_I(t) | [`signal::VoltageInput`] |
//! | I (Eq 60) | [`params::InertiaReading`] |
//!
//! # References
//!
//! - `[paper]` M. Annabestani, N. Naghavi, M. Maymandi Nejad, *Full Analytical
//!   3D Ion Transport Model for Large Deformable IPMC Soft Actuator*
//!   (`shared/paper/annabestani-ipmc-3d-model.md`).
//! - `[Steele2014]` G. Steele, D. Lea, C. Flood, *Fast splittable pseudorandom
//!   number generators*, OOPSLA 2014 (SplitMix64).

pub mod beam;
pub mod convergence;
pub mod electrode;
pub mod error;
pub mod exact;
pub mod fd;
pub mod field;
pub mod fit;
pub mod identify;
pub mod linalg;
pub mod mesh;
pub mod model;
pub mod ode;
pub mod params;
pub mod pnp;
pub mod quadrature;
pub mod signal;
pub mod units;

pub use error::{Error, Result};
