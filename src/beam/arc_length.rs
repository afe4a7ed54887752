//! The elastica in arc length: the ground truth for the tip.
//!
//! ```text
//! θ′(s) = M/(YI),  x′(s) = sin θ,  z′(s) = cos θ,   θ(0) = x(0) = z(0) = 0
//! ```
//!
//! θ is the slope angle from the clamp axis z toward x. Integrated in the
//! scaled variable σ = s/L with states (θ, x/L, z/L), so the tolerances are
//! relative to L. No singularity when the strip curls past 90° or beyond.

use crate::error::{finite, Result};

use super::moment_profile::{MomentCoordinate, MomentProfile};
use super::Beam;
use crate::ode::dopri5::{self, Control, Stats, Trajectory};
use crate::ode::Tolerance;

/// Number of evenly spaced points in [`Shape::samples`].
pub(crate) const SAMPLES: usize = 101;

/// One point of the deformed centre line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeSample {
    /// Arc length s \[m\].
    pub s: f64,
    /// Slope angle θ \[rad\].
    pub theta: f64,
    /// Deflection x \[m\].
    pub x: f64,
    /// Horizontal coordinate z \[m\].
    pub z: f64,
}

/// A solved elastica.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Tip deflection x(L) \[m\].
    pub tip_x: f64,
    /// Tip abscissa z(L) \[m\].
    pub tip_z: f64,
    /// Tip slope θ(L) \[rad\].
    pub tip_theta: f64,
    /// 101 points (`SAMPLES`) evenly spaced in s ∈ \[0, L\], from the dense output.
    pub samples: Vec<ShapeSample>,
    /// Integrator work.
    pub stats: Stats,
}

/// Integrates the arc-length elastica with a moment M(s, z) \[N·m\] given as a
/// closure of the arc length and the deformed z (both in metres).
pub(crate) fn integrate_with<F>(beam: &Beam, moment: F, tol: &Tolerance) -> Result<Trajectory<3>>
where
    F: Fn(f64, f64) -> f64,
{
    let l = beam.length;
    let scale = l / beam.yi;
    dopri5::integrate(
        ("arc-length elastica", "s/L"),
        |sigma, y: &[f64; 3]| {
            let m = moment(sigma * l, y[2] * l);
            [scale * m, y[0].sin(), y[0].cos()]
        },
        0.0,
        [0.0; 3],
        1.0,
        tol,
        |_, _| Ok(Control::Continue),
    )
}

impl Shape {
    pub(crate) fn from_trajectory(beam: &Beam, tr: &Trajectory<3>) -> Result<Self> {
        let l = beam.length;
        let y = tr.y_last;
        let tip_theta = finite("beam", "tip slope θ(L)", y[0])?;
        let tip_x = finite("beam", "tip deflection x(L)", y[1] * l)?;
        let tip_z = finite("beam", "tip abscissa z(L)", y[2] * l)?;
        let samples = (0..SAMPLES)
            .map(|i| {
                let sigma = i as f64 / (SAMPLES - 1) as f64;
                let v = tr.at(sigma);
                ShapeSample {
                    s: sigma * l,
                    theta: v[0],
                    x: v[1] * l,
                    z: v[2] * l,
                }
            })
            .collect();
        Ok(Shape {
            tip_x,
            tip_z,
            tip_theta,
            samples,
            stats: tr.stats,
        })
    }
}

/// Solves θ′ = M/(YI), x′ = sin θ, z′ = cos θ on s ∈ \[0, L\] from the clamp.
///
/// `coordinate` chooses whether the profile is read at s or at the deformed z.
///
/// ```
/// use ipmc3d::beam::{solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};
/// // κ = M/YI = 100 1/m on L = 0.02 m: a circular arc with κL = 2.
/// let beam = Beam::new(1e-6, 0.02).unwrap();
/// let shape = solve_arc_length(&beam, &Uniform::new(1e-4).unwrap(),
///     MomentCoordinate::MaterialArcLength, &Tolerance::new(1e-12).unwrap()).unwrap();
/// let exact_x = (1.0 - 2f64.cos()) / 100.0;
/// assert!((shape.tip_x - exact_x).abs() < 1e-13);
/// assert!((shape.tip_theta - 2.0).abs() < 1e-12);
/// ```
pub fn solve_arc_length(
    beam: &Beam,
    profile: &dyn MomentProfile,
    coordinate: MomentCoordinate,
    tol: &Tolerance,
) -> Result<Shape> {
    beam.validate()?;
    tol.validate()?;
    let tr = integrate_with(beam, |s, z| profile.moment(coordinate.pick(s, z)), tol)?;
    Shape::from_trajectory(beam, &tr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::{Polynomial, Uniform};

    /// A linear moment M = a·s: θ = a s²/(2YI) exactly in the material reading.
    #[test]
    fn elastica_linear_moment_tip_slope_exact() {
        let beam = Beam::new(2e-6, 0.03).unwrap();
        let p = Polynomial::new(vec![0.0, 4e-3]).unwrap();
        let tol = Tolerance::new(1e-12).unwrap();
        let shape = solve_arc_length(&beam, &p, MomentCoordinate::MaterialArcLength, &tol).unwrap();
        let exact = 4e-3 * 0.03f64.powi(2) / (2.0 * 2e-6);
        assert!(
            (shape.tip_theta - exact).abs() < 1e-12 * exact,
            "{} vs {exact}",
            shape.tip_theta
        );
        assert_eq!(shape.samples.len(), SAMPLES);
        assert_eq!(shape.samples[SAMPLES - 1].s, 0.03);
    }

    /// A moment that overflows to inf along the beam ends in a typed error, never in inf/NaN.
    #[test]
    fn elastica_overflowing_moment_is_error_not_nan() {
        let beam = Beam::new(1.0, 10.0).unwrap();
        let p = Polynomial::new(vec![0.0, 0.0, 1e308]).unwrap(); // M = 1e308 s²: inf for s > 1
        let tol = Tolerance::new(1e-8).unwrap();
        let e = solve_arc_length(&beam, &p, MomentCoordinate::MaterialArcLength, &tol).unwrap_err();
        assert!(
            matches!(
                e,
                crate::Error::StepSizeTooSmall { .. } | crate::Error::NoConvergence { .. }
            ),
            "{e}"
        );
    }

    /// Uniform moment: the two moment readings coincide exactly.
    #[test]
    fn elastica_uniform_moment_readings_agree() {
        let beam = Beam::new(1e-6, 0.02).unwrap();
        let u = Uniform::new(2e-4).unwrap();
        let tol = Tolerance::new(1e-10).unwrap();
        let a = solve_arc_length(&beam, &u, MomentCoordinate::MaterialArcLength, &tol).unwrap();
        let b = solve_arc_length(&beam, &u, MomentCoordinate::DeformedZ, &tol).unwrap();
        assert_eq!(a.tip_x, b.tip_x);
    }
}
