//! Parameter identification from measured data of a strip, with
//! identifiability, on the exact engine ([`crate::exact`]); and the
//! reduced-order rational transfer function control work uses
//! ([`rational`]).
//!
//! # Use
//!
//! ```
//! use ipmc3d::identify::{fit, log_frequencies, synthetic_impedance, FitSetup, ForwardOptions};
//! use ipmc3d::params::Params;
//! let p = Params::default();
//! let opts = ForwardOptions::default();
//! // A sweep through the geometric corner K/2π ≈ 5.6 kHz, 1 % noise.
//! let data = synthetic_impedance(&p, &opts, &log_frequencies(1e-2, 1e5, 15), 0.01, 1).unwrap();
//! let setup = FitSetup {
//!     base: p.clone(),
//!     free: vec!["d".into(), "kappa_e".into(), "C_minus".into()],
//!     start: vec![("d".into(), 2e-11), ("kappa_e".into(), 1e-6), ("C_minus".into(), 1000.0)],
//!     noise: Some(0.01),
//!     forward: opts,
//!     lm: Default::default(),
//! };
//! let r = fit(&setup, &[data]).unwrap();
//! assert!((r.values[0] / p.d - 1.0).abs() < 4.0 * r.std[0] / p.d);
//! assert!(r.weakest.identifiable);
//! ```
//!
//! # Method
//!
//! 1. Data ([`Dataset`]): impedance sweeps, current and tip traces, CSV
//!    with named columns, refused at read with file, line and column.
//! 2. Forward models ([`predict`]): the exact engine with its electrode
//!    profile (sheet resistance included); traces by superposition of
//!    Talbot-inverted step and ramp responses, or ([`TraceEngine::Fd`]) of
//!    the 3D FD's step response on a named grid ([`fd_forward`]).
//! 3. Fit ([`fit()`]): log-parameters θ = ln p, weighted residuals,
//!    Levenberg–Marquardt ([`lm`]); the Gauss–Newton covariance from the
//!    SVD of the weighted Jacobian, the correlation, and the weakest
//!    direction (the last right singular vector), flagged not identifiable
//!    above a 1σ relative uncertainty of 0.3.
//!
//! Why κe and C⁻ separate only above the geometric corner: below K/2π the
//! impedance is Z = R0 + 1/(sC) + … with R_bulk = 2h RT/(F²C⁻d W L) and
//! C = κe W L a coth(ah)/2 ≈ (W L/2)·F√(κe C⁻/(RT)) (a h ≫ 1): the data fix
//! d·C⁻ and κe·C⁻ and nothing else, so d·κe/C⁻ (exponents (1, 1, −1)) is
//! free. Above K/2π the geometric capacitance κe W L/(2h) fixes κe alone.
//!
//! # References
//!
//! - `[Marquardt1963]` D. W. Marquardt, *An algorithm for least-squares
//!   estimation of nonlinear parameters*, J. SIAM 11 (1963) 431–441.
//! - `[Steele2014]` G. L. Steele, D. Lea, C. H. Flood, *Fast splittable
//!   pseudorandom number generators*, OOPSLA 2014 (SplitMix64).

pub mod data;
pub mod fd_forward;
pub mod fit;
pub mod forward;
pub mod keys;
pub mod lm;
pub mod noise;
pub mod options;
pub mod rational;
mod superpose;

pub use data::{DataKind, Dataset};
pub use fd_forward::fd_trace;
pub use fit::{fit, FitResult, FitSetup, WeakestDirection, IDENTIFIABLE_RELATIVE_STD};
pub use forward::{observed, predict};
pub use lm::LmOptions;
pub use noise::{log_frequencies, synthetic_impedance, Gaussian};
pub use options::{FdForward, ForwardOptions, TraceEngine};
