//! The large-deflection cantilever: the curvature equation \[paper Eq (63)\],
//! the paper's tip formula \[paper Eqs (64)–(72)\], and exact references.
//!
//! A strip of length L, clamped at s = 0 along the z axis, bends in x under a
//! bending moment M \[N·m\] with bending stiffness YI \[N·m²\]. Three forms of
//! the same physics:
//!
//! ```text
//! arc length (ground truth, no singularity):
//!     θ′(s) = M/(YI),  x′(s) = sin θ,  z′(s) = cos θ,  θ = x = z = 0 at s = 0
//! the paper's z form [paper Eq (63)], tip by [paper Eqs (71)–(72)]:
//!     ω″(z) = (M/(YI)) (1 + ω′²)^{3/2},  ω(0) = ω′(0) = 0,
//!     ∫₀^{z_L} √(1 + ω′²) dz = L,  δ_tip = ω(z_L)    (Eq 70: δ_tip = ω(L))
//! tip point load P along +x (shooting on the unknown tip abscissa z_L):
//!     M(s) = M_a(s) + P (z_L − z(s))
//! ```
//!
//! Solvers: [`solve_arc_length`] ([`arc_length`]), [`solve_z_form`] and
//! [`z_form::omega_at_length`] (Eq 70)
//! ([`z_form`]), [`shoot_tip_load`] and [`blocking_force`] ([`shooting`]), all
//! on the Dormand–Prince 5(4) integrator of [`crate::ode::dopri5`]. The paper's closed form is
//! [`closed_form::PaperOmega`]; exact references are in [`mod@reference`].
//! M is a [`MomentProfile`], read at the material arc length or at the
//! deformed z ([`MomentCoordinate`]).
//!
//! # References
//!
//! - `[Carlson1995]` B. C. Carlson, *Numerical computation of real or complex
//!   elliptic integrals*, Numer. Algorithms 10 (1995) 13–26.
//! - `[Bisshopp1945]` K. E. Bisshopp, D. C. Drucker, *Large deflection of
//!   cantilever beams*, Quart. Appl. Math. 3 (1945) 272–275.

pub mod arc_length;
pub mod closed_form;
pub mod moment_profile;
pub mod reference;
pub mod shooting;
pub mod tabulated;
pub mod z_form;

pub use crate::ode::{Stats, Tolerance};
pub use arc_length::{solve_arc_length, Shape, ShapeSample};
pub use moment_profile::{MomentCoordinate, MomentProfile, Polynomial, Uniform};
pub use shooting::{blocking_force, shoot_tip_load, BlockingForce, TipLoad};
pub use tabulated::{Interpolation, Tabulated};
pub use z_form::{solve_z_form, ZShape};

use crate::error::{Error, Result};

/// A cantilever: bending stiffness and length, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beam {
    /// Bending stiffness Y·I \[N·m²\] (see [`crate::params::InertiaReading`]).
    pub yi: f64,
    /// Length L \[m\] (the arc length of the strip).
    pub length: f64,
}

impl Beam {
    /// A beam with stiffness `yi` \[N·m²\] and length `length` \[m\], both finite and > 0.
    ///
    /// ```
    /// let b = ipmc3d::beam::Beam::new(1.6e-6, 0.028).unwrap();
    /// assert_eq!(b.length, 0.028);
    /// ```
    pub fn new(yi: f64, length: f64) -> Result<Self> {
        let b = Beam { yi, length };
        b.validate()?;
        Ok(b)
    }

    /// Checks YI and L (the fields are public, so the solvers re-check).
    pub fn validate(&self) -> Result<()> {
        if !(self.yi.is_finite() && self.yi > 0.0) {
            return Err(Error::invalid("YI", self.yi, "finite and > 0 N·m²"));
        }
        if !(self.length.is_finite() && self.length > 0.0) {
            return Err(Error::invalid("L", self.length, "finite and > 0 m"));
        }
        Ok(())
    }

    /// The beam of [`crate::params::Params`] with the chosen reading of I [paper Eq (60)]:
    /// YI = Y·I(h, W, L). Eq60Printed gives m⁵·Pa, which the type cannot refuse —
    /// it is offered to show the effect of the printed formula.
    ///
    /// ```
    /// use ipmc3d::{beam::Beam, params::{InertiaReading, Params}};
    /// let b = Beam::from_params(&Params::default(), InertiaReading::Standard).unwrap();
    /// assert!((b.yi - 1.604_727_8e-6).abs() < 1e-12); // 5.71e8 · 6e-3 · (1.778e-4)³/12
    /// ```
    pub fn from_params(
        p: &crate::params::Params,
        reading: crate::params::InertiaReading,
    ) -> Result<Self> {
        p.validate()?;
        Beam::new(p.young * reading.inertia(p.h, p.w, p.l), p.l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bad input is refused at the boundary with the key, the value and the range.
    #[test]
    fn beam_inputs_rejected_with_key_and_range() {
        let cases = [
            (Beam::new(-1.0, 1.0).map(|_| ()), "`YI`", "> 0"),
            (Beam::new(1.0, f64::NAN).map(|_| ()), "`L`", "> 0"),
            (
                Tolerance::new(1e-14).map(|_| ()),
                "tolerance.rel",
                "[1e-13, 0.1]",
            ),
            (
                Tolerance::new(0.5).map(|_| ()),
                "tolerance.rel",
                "[1e-13, 0.1]",
            ),
            (
                Uniform::new(f64::INFINITY).map(|_| ()),
                "`moment`",
                "finite",
            ),
            (
                Polynomial::new(vec![]).map(|_| ()),
                "`polynomial`",
                "at least one",
            ),
        ];
        for (r, key, range) in cases {
            let msg = r.unwrap_err().to_string();
            assert!(msg.contains(key) && msg.contains(range), "{msg}");
        }
        // Public fields: a beam built by hand is re-checked by the solvers.
        let bad = Beam {
            yi: 0.0,
            length: 1.0,
        };
        let tol = Tolerance::new(1e-8).unwrap();
        let u = Uniform::new(1.0).unwrap();
        let e = solve_arc_length(&bad, &u, MomentCoordinate::DeformedZ, &tol).unwrap_err();
        assert!(e.to_string().contains("`YI`"), "{e}");
        let e = shoot_tip_load(&Beam::new(1.0, 1.0).unwrap(), None, f64::NAN, &tol).unwrap_err();
        assert!(e.to_string().contains("tip load P"), "{e}");
    }
}
