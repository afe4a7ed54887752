//! The curvature equation in the paper's variable z \[paper Eq (63)\], with the
//! tip by \[paper Eqs (71)–(72)\] and, for comparison, \[paper Eq (70)\].
//!
//! ```text
//! ω″ = (M/(YI)) (1 + ω′²)^{3/2},  ω(0) = ω′(0) = 0          Eq (63)
//! s(z) = ∫₀^z √(1 + ω′²) dz′,  z_L: s(z_L) = L             Eq (72)
//! δ_tip = ω(z_L)                                            Eq (71)
//! δ_tip ≈ ω(L)                                              Eq (70)
//! ```
//!
//! Integrated in ẑ = z/L with states (ω/L, ω′, s/L); z_L is found by bisection
//! on the dense output of s. The form is singular where the slope reaches
//! 90° (ω′ → ∞): that is detected and reported with its z as
//! [`Error::Domain`] for Eq (63), never returned as a number.

use crate::error::{finite, Error, Result};

use super::moment_profile::{MomentCoordinate, MomentProfile};
use super::Beam;
use crate::ode::dopri5::{self, Control, Stats, Trajectory};
use crate::ode::Tolerance;

/// |ω′| above which the slope counts as vertical (within 1e-7 rad of 90°).
pub(crate) const SLOPE_LIMIT: f64 = 1e7;

/// A solved z form.
#[derive(Debug, Clone, PartialEq)]
pub struct ZShape {
    /// z_L \[m\], the abscissa where the arc length reaches L \[paper Eq (72)\].
    pub z_tip: f64,
    /// δ_tip = ω(z_L) \[m\] \[paper Eq (71)\].
    pub tip_x: f64,
    /// Tip slope angle atan ω′(z_L) \[rad\].
    pub tip_theta: f64,
    /// Integrator work up to z_L.
    pub stats: Stats,
}

/// What stopped an integration in z.
enum Outcome {
    Reached,
    Vertical { z: f64, s: f64 },
}

/// Integrates Eq (63) with the arc length from ẑ = 0, stopping where the arc
/// length reaches L (`stop_at_length`) or the slope turns vertical.
fn integrate_z(
    beam: &Beam,
    profile: &dyn MomentProfile,
    coordinate: MomentCoordinate,
    tol: &Tolerance,
    stop_at_length: bool,
) -> Result<(Trajectory<3>, Outcome)> {
    beam.validate()?;
    tol.validate()?;
    let l = beam.length;
    let scale = l / beam.yi;
    let rhs = |zh: f64, y: &[f64; 3]| {
        let m = profile.moment(coordinate.pick(y[2] * l, zh * l));
        let w = 1.0 + y[1] * y[1];
        [y[1], scale * m * w * w.sqrt(), w.sqrt()] // Eq (63), Eq (72)
    };
    let mut outcome = Outcome::Reached;
    let tr = dopri5::integrate(
        ("z form of Eq (63)", "z/L"),
        rhs,
        0.0,
        [0.0; 3],
        1.0,
        tol,
        |zh, y| {
            if y[1].abs() > SLOPE_LIMIT || !y[1].is_finite() {
                outcome = Outcome::Vertical {
                    z: zh * l,
                    s: y[2] * l,
                };
                return Ok(Control::Stop);
            }
            if stop_at_length && y[2] >= 1.0 {
                return Ok(Control::Stop);
            }
            Ok(Control::Continue)
        },
    )
    .map_err(|e| vertical_from_underflow(e, l))?;
    Ok((tr, outcome))
}

/// Solves Eq (63) in z from the clamp, with the tip by Eqs (71)–(72).
///
/// Errors: [`Error::Domain`] (equation "63") when ω′ → ∞ before the arc length
/// reaches L, naming z and s there.
///
/// ```
/// use ipmc3d::beam::{solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
/// let beam = Beam::new(1e-6, 0.02).unwrap(); // κ = 50 1/m, κL = 1
/// let z = solve_z_form(&beam, &Uniform::new(5e-5).unwrap(),
///     MomentCoordinate::DeformedZ, &Tolerance::new(1e-12).unwrap()).unwrap();
/// assert!((z.tip_x - (1.0 - 1f64.cos()) / 50.0).abs() < 1e-12);
/// assert!((z.z_tip - 1f64.sin() / 50.0).abs() < 1e-12);
/// ```
pub fn solve_z_form(
    beam: &Beam,
    profile: &dyn MomentProfile,
    coordinate: MomentCoordinate,
    tol: &Tolerance,
) -> Result<ZShape> {
    let l = beam.length;
    let (tr, outcome) = integrate_z(beam, profile, coordinate, tol, true)?;
    if let Outcome::Vertical { z, s } = outcome {
        return Err(vertical_error(z, s));
    }
    if tr.y_last[2] < 1.0 {
        // z reached L with arc length < L: impossible since s ≥ z, kept as a guard.
        return Err(Error::domain(
            "72",
            format!("arc length {:e} m < L at z = L", tr.y_last[2] * l),
            tr.y_last[2] * l,
        ));
    }
    // Eq (72): bisection for s(ẑ) = 1 on the dense output (s is increasing).
    let (mut lo, mut hi) = (0.0, tr.t_last);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if tr.at(mid)[2] < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let zl = 0.5 * (lo + hi);
    let y = tr.at(zl);
    Ok(ZShape {
        z_tip: finite("beam z form", "z_L", zl * l)?,
        tip_x: finite("beam z form", "ω(z_L)", y[0] * l)?,
        tip_theta: finite("beam z form", "tip slope", y[1].atan())?,
        stats: tr.stats,
    })
}

/// ω(L) \[m\], the tip by [paper Eq (70)]: Eq (63) integrated in z to z = L,
/// ignoring that the arc length reaches L earlier. `None` when the slope turns
/// vertical before z = L (the continuation of the beam past its length would
/// curl over). A profile is read beyond its length as its type documents.
///
/// ```
/// use ipmc3d::beam::{z_form::omega_at_length, Beam, MomentCoordinate, Tolerance, Uniform};
/// let beam = Beam::new(1.0, 1.0).unwrap(); // κL = 0.6: ω(L) = (1 − √(1 − 0.36))/0.6 = 1/3
/// let w = omega_at_length(&beam, &Uniform::new(0.6).unwrap(), MomentCoordinate::DeformedZ,
///     &Tolerance::new(1e-12).unwrap()).unwrap();
/// assert!((w.unwrap() - 1.0 / 3.0).abs() < 1e-11);
/// ```
pub fn omega_at_length(
    beam: &Beam,
    profile: &dyn MomentProfile,
    coordinate: MomentCoordinate,
    tol: &Tolerance,
) -> Result<Option<f64>> {
    match integrate_z(beam, profile, coordinate, tol, false) {
        Ok((tr, Outcome::Reached)) => Ok(Some(finite(
            "beam z form",
            "ω(L)",
            tr.y_last[0] * beam.length,
        )?)),
        Ok((_, Outcome::Vertical { .. })) | Err(Error::Domain { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

fn vertical_error(z: f64, s: f64) -> Error {
    Error::domain(
        "63",
        format!("slope ω′ → ∞ (beam vertical) at z = {z:e} m, arc length s = {s:e} m < L; use the arc-length form"),
        z,
    )
}

fn vertical_from_underflow(e: Error, l: f64) -> Error {
    match e {
        Error::StepSizeTooSmall { at, .. } => Error::domain(
            "63",
            format!(
                "step size underflow as ω′ → ∞ at z = {:e} m; use the arc-length form",
                at * l
            ),
            at * l,
        ),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::Uniform;
    use approx::assert_abs_diff_eq;

    /// κL = 2 > π/2: the arc turns vertical at s = π/(2κ) < L.
    #[test]
    fn z_form_vertical_slope_is_domain_error_naming_z() {
        let beam = Beam::new(1.0, 1.0).unwrap();
        let tol = Tolerance::new(1e-10).unwrap();
        let err = solve_z_form(
            &beam,
            &Uniform::new(2.0).unwrap(),
            MomentCoordinate::DeformedZ,
            &tol,
        )
        .unwrap_err();
        match err {
            // Vertical at z = 1/κ = 0.5 (arc radius).
            Error::Domain {
                equation, value, ..
            } => {
                assert_eq!(equation, "63");
                assert!((value - 0.5).abs() < 1e-6, "z = {value}");
            }
            e => panic!("unexpected {e}"),
        }
    }

    /// κL = 1.2: z_L = sin(1.2)/κ < 1/κ, so Eq (71) exists, but ω(L) (Eq 70)
    /// does not: z = L = 1 > 1/κ ≈ 0.833 lies beyond the vertical point.
    #[test]
    fn z_form_eq70_absent_when_continuation_turns_vertical() {
        let beam = Beam::new(1.0, 1.0).unwrap();
        let tol = Tolerance::new(1e-10).unwrap();
        let z = solve_z_form(
            &beam,
            &Uniform::new(1.2).unwrap(),
            MomentCoordinate::DeformedZ,
            &tol,
        )
        .unwrap();
        let w = omega_at_length(
            &beam,
            &Uniform::new(1.2).unwrap(),
            MomentCoordinate::DeformedZ,
            &tol,
        );
        assert!(w.unwrap().is_none());
        assert_abs_diff_eq!(z.tip_x, (1.0 - 1.2f64.cos()) / 1.2, epsilon = 1e-9);
    }
}
