//! The implicit time-stepping schemes (a closed set) and the step they take.
//!
//! Each scheme is a sequence of *stages* u − θ f(t, u) = r, which the
//! [`Problem`] solves exactly (linear problem, see [`crate::linalg`]).
//!
//! ```text
//! BackwardEuler  u¹ − Δt f(t¹, u¹) = u⁰
//! CrankNicolson  u¹ − ½Δt f(t¹, u¹) = u⁰ + ½Δt f(t⁰, u⁰)
//! Bdf2           uⁿ⁺¹ − ⅔Δt f(tⁿ⁺¹, uⁿ⁺¹) = (4uⁿ − uⁿ⁻¹)/3    (first step: TrBdf2)
//! TrBdf2         u* − (γΔt/2) f(tⁿ + γΔt, u*) = uⁿ + (γΔt/2) f(tⁿ, uⁿ)
//!                uⁿ⁺¹ − wΔt f(tⁿ⁺¹, uⁿ⁺¹) = (u* − (1 − γ)² uⁿ)/(γ(2 − γ))
//!                γ = 2 − √2, w = (1 − γ)/(2 − γ) = γ/2   [Bank1985], [Hosea1996]
//! ```
//!
//! The TR-BDF2 constants are [`crate::ode::trbdf2`]'s (the PNP steppers use
//! the same); the references are listed in [`crate::ode`].
//!
//! Stability functions on y′ = λy, z = λΔt: R_BE = 1/(1 − z) → 0,
//! R_CN = (1 + z/2)/(1 − z/2) → −1 (A- but not L-stable), TR-BDF2 → 0 (L-stable),
//! BDF2 roots → 0 (L-stable).

use ndarray::{Array3, Zip};
use serde::{Deserialize, Serialize};

use super::stepper::{Problem, State};
use crate::error::Result;
use crate::ode::trbdf2::{self, BDF2_SCALE, BDF2_THETA, TR_THETA};

/// A time-stepping scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Backward Euler: order 1, L-stable.
    BackwardEuler,
    /// Two-step BDF: order 2, L-stable.
    Bdf2,
    /// TR-BDF2 with γ = 2 − √2: one-step, order 2, L-stable (the default).
    #[default]
    TrBdf2,
    /// Crank–Nicolson: order 2, A-stable, not L-stable (rings on stiff modes).
    CrankNicolson,
}

impl Scheme {
    /// Every scheme, for tests, plots and benches to iterate.
    pub const ALL: [Scheme; 4] = [
        Scheme::BackwardEuler,
        Scheme::Bdf2,
        Scheme::TrBdf2,
        Scheme::CrankNicolson,
    ];

    /// Stable name.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::BackwardEuler => "backward_euler",
            Scheme::Bdf2 => "bdf2",
            Scheme::TrBdf2 => "tr_bdf2",
            Scheme::CrankNicolson => "crank_nicolson",
        }
    }

    /// Declared order of accuracy.
    ///
    /// ```
    /// assert_eq!(ipmc3d::fd::Scheme::TrBdf2.order(), 2);
    /// ```
    pub fn order(self) -> u32 {
        match self {
            Scheme::BackwardEuler => 1,
            _ => 2,
        }
    }

    /// Whether the amplification of a mode tends to 0 as λΔt → −∞.
    pub fn l_stable(self) -> bool {
        !matches!(self, Scheme::CrankNicolson)
    }

    /// Stage coefficients θ/Δt the scheme will ask its problem to solve with.
    pub fn stage_thetas(self) -> &'static [f64] {
        match self {
            Scheme::BackwardEuler => &[1.0],
            Scheme::CrankNicolson => &[0.5],
            Scheme::Bdf2 => &[2.0 / 3.0, TR_THETA],
            Scheme::TrBdf2 => &[TR_THETA],
        }
    }
}

fn axpy(a: f64, x: &Array3<f64>, b: f64, y: &Array3<f64>) -> Array3<f64> {
    let mut out = Array3::zeros(x.dim());
    Zip::from(&mut out)
        .and(x)
        .and(y)
        .par_for_each(|o, &x, &y| *o = a * x + b * y);
    out
}

fn trbdf2(p: &mut dyn Problem, t: f64, dt: f64, cur: &State) -> Result<State> {
    let g = trbdf2::GAMMA;
    let th = TR_THETA * dt;
    let f0 = p.rhs(t, cur)?;
    let r1 = axpy(1.0, &cur.psi, th, &f0);
    let mid = p.solve(t + g * dt, th, &r1)?;
    let c = BDF2_SCALE;
    let r2 = axpy(c, &mid.psi, -c * (1.0 - g) * (1.0 - g), &cur.psi);
    p.solve(t + dt, BDF2_THETA * dt, &r2)
}

/// One step of `scheme` from `cur` at time `t` (`prev` is the state one step
/// earlier, used by BDF2 only; `None` on the first step).
pub(crate) fn step(
    scheme: Scheme,
    p: &mut dyn Problem,
    t: f64,
    dt: f64,
    cur: &State,
    prev: Option<&State>,
) -> Result<State> {
    match scheme {
        Scheme::BackwardEuler => p.solve(t + dt, dt, &cur.psi),
        Scheme::CrankNicolson => {
            let f0 = p.rhs(t, cur)?;
            let r = axpy(1.0, &cur.psi, 0.5 * dt, &f0);
            p.solve(t + dt, 0.5 * dt, &r)
        }
        Scheme::TrBdf2 => trbdf2(p, t, dt, cur),
        Scheme::Bdf2 => match prev {
            None => trbdf2(p, t, dt, cur),
            Some(pr) => {
                let r = axpy(4.0 / 3.0, &cur.psi, -1.0 / 3.0, &pr.psi);
                p.solve(t + dt, 2.0 / 3.0 * dt, &r)
            }
        },
    }
}
