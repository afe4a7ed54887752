//! Time integrators and nonlinear solvers shared by several engines.
//!
//! - [`dopri5`]: the adaptive Dormand–Prince 5(4) with dense output that the
//!   elastica ([`crate::beam`]) and the PNP Boltzmann equilibrium
//!   ([`crate::pnp`]) integrate with; its error control is [`Tolerance`].
//! - [`trbdf2`]: the TR-BDF2 constants γ and the stage weights derived from it,
//!   used by the FD schemes ([`crate::fd`]) and by the 1D and 3D PNP steppers.
//! - [`newton`]: one damped Newton iteration generic over its linear solve
//!   (the 1D PNP's block-tridiagonal Jacobian and the 3D PNP's GMRES).
//!
//! A leaf of the numerics: it names only [`crate::error`].
//!
//! # References
//!
//! - `[Dormand1980]` J. R. Dormand, P. J. Prince, *A family of embedded
//!   Runge–Kutta formulae*, J. Comput. Appl. Math. 6 (1980) 19–26.
//! - `[Hairer1993]` E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary
//!   Differential Equations I*, 2nd ed., Springer 1993 (§II.4–II.6, code DOPRI5).
//! - `[Hairer1996]` E. Hairer, G. Wanner, *Solving Ordinary Differential
//!   Equations II*, 2nd ed., Springer 1996 (§IV.8: the contraction estimate
//!   of a Newton iteration).
//! - `[Bank1985]` R. E. Bank, W. M. Coughran, W. Fichtner, E. H. Grosse,
//!   D. J. Rose, R. K. Smith, *Transient simulation of silicon devices and
//!   circuits*, IEEE Trans. CAD 4 (1985) 436–451.
//! - `[Hosea1996]` M. E. Hosea, L. F. Shampine, *Analysis and implementation
//!   of TR-BDF2*, Appl. Numer. Math. 20 (1996) 21–37, Eq (2.1)–(2.2).
//! - `[Deuflhard2004]` P. Deuflhard, *Newton Methods for Nonlinear Problems*,
//!   Springer 2004 (§3.3: the natural monotonicity test).

pub mod dopri5;
pub mod newton;
pub mod trbdf2;

pub use dopri5::{Control, Stats, Trajectory};

use crate::error::{Error, Result};

/// Smallest relative tolerance accepted (f64 round-off dominates below).
const MIN_REL_TOL: f64 = 1e-13;

/// Error control of [`dopri5::integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance per step, in \[1e-13, 0.1\].
    pub rel: f64,
    /// Absolute tolerance per step, in the units of the state (the beam solvers
    /// scale positions by L, so there it is in units of L and radians); > 0.
    pub abs: f64,
    /// Maximum number of steps (accepted + rejected) before giving up.
    pub max_steps: usize,
}

impl Tolerance {
    /// rel = abs = `rel`, at most 1e6 steps.
    ///
    /// ```
    /// let t = ipmc3d::ode::Tolerance::new(1e-10).unwrap();
    /// assert_eq!(t.abs, 1e-10);
    /// assert!(ipmc3d::ode::Tolerance::new(1e-16).is_err());
    /// ```
    pub fn new(rel: f64) -> Result<Self> {
        let t = Tolerance {
            rel,
            abs: rel,
            max_steps: 1_000_000,
        };
        t.validate()?;
        Ok(t)
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.rel.is_finite() && (MIN_REL_TOL..=0.1).contains(&self.rel)) {
            return Err(Error::invalid("tolerance.rel", self.rel, "[1e-13, 0.1]"));
        }
        if !(self.abs.is_finite() && self.abs > 0.0) {
            return Err(Error::invalid("tolerance.abs", self.abs, "finite and > 0"));
        }
        if self.max_steps == 0 {
            return Err(Error::invalid("tolerance.max_steps", 0, ">= 1"));
        }
        Ok(())
    }
}
