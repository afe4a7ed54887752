//! Shooting for the variants whose conditions sit at both ends.
//!
//! A dead tip load P [N] along +x adds the moment P (z_L − z(s)) at s, with the
//! tip abscissa z_L unknown until the shape is known. Shooting parameter
//! ζ = z_L/L ∈ [−1, 1]; end-condition residual r(ζ) = z(L)/L − ζ. Since
//! |z(L)| ≤ L, r(−1) ≥ 0 ≥ r(1): a bracket exists before any solve, so the
//! secant iteration falls back to bisection whenever it would leave it.
//!
//! ```text
//! θ′(s) = [M_a(s or z) + P (z_L − z(s))]/(YI),  x′ = sin θ,  z′ = cos θ,
//! find z_L with z(L) = z_L                       (tip load)
//! find P with x(L) = 0                           (blocking force, nested)
//! ```

use crate::error::{Error, Result};

use super::elastica::{integrate_with, Shape};
use super::moment::{MomentCoordinate, MomentProfile};
use super::rk::Stats;
use super::{Beam, Tolerance};

/// Iteration cap of each root finder (bisection on [−1, 1] alone reaches 1e-15 in ~50).
const MAX_ITER: usize = 200;

/// A solved tip-load problem.
#[derive(Debug, Clone, PartialEq)]
pub struct TipLoad {
    /// The converged shape.
    pub shape: Shape,
    /// The load [N].
    pub load: f64,
    /// Load parameter α = PL²/(YI).
    pub load_parameter: f64,
    /// Shooting iterations (integrations).
    pub iterations: usize,
    /// End-condition residual |z(L) − z_L|/L.
    pub residual: f64,
    /// Integrator work summed over all iterations.
    pub total: Stats,
}

/// A solved blocking-force problem.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockingForce {
    /// The blocking force F_b = −P [N]: the force against the free deflection
    /// that holds the tip at x = 0 (positive when the free tip moves to +x).
    pub force: f64,
    /// The tip-load solution at P = −F_b.
    pub tip: TipLoad,
    /// Outer iterations on P.
    pub iterations: usize,
    /// End-condition residual |x(L)|/L.
    pub residual: f64,
    /// The linear-theory estimate 3∫₀^L m(s) ds / L³ that started the iteration [N].
    pub linear_estimate: f64,
}

struct Root {
    x: f64,
    iterations: usize,
}

/// Secant on f with bisection fallback. `lo`, `hi` bracket a root with
/// sign(f(lo)) = `sign_lo`; `x0` is the first guess.
fn secant_bracketed<F>(
    mut f: F,
    x0: f64,
    mut lo: f64,
    mut hi: f64,
    sign_lo: f64,
    target: f64,
    name: &str,
) -> Result<Root>
where
    F: FnMut(f64) -> Result<f64>,
{
    let mut prev: Option<(f64, f64)> = None;
    let mut x = x0;
    let mut best = f64::INFINITY;
    for it in 1..=MAX_ITER {
        let fx = f(x)?;
        best = best.min(fx.abs());
        if fx.abs() <= target || (hi - lo).abs() <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
            return Ok(Root { x, iterations: it });
        }
        if fx * sign_lo > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let mid = 0.5 * (lo + hi);
        let next = match prev {
            Some((xp, fp)) if fp != fx => x - fx * (x - xp) / (fx - fp),
            _ => mid,
        };
        let inside = next > lo.min(hi) && next < lo.max(hi);
        prev = Some((x, fx));
        x = if inside && next.is_finite() {
            next
        } else {
            mid
        };
    }
    Err(Error::NoConvergence {
        solver: name.to_string(),
        iterations: MAX_ITER,
        residual: best,
        tolerance: target,
    })
}

/// Shoots the tip-load cantilever, optionally with an active moment profile.
///
/// ```
/// use ipmc3d::beam::{reference::tip_load_elastica, shoot_tip_load, Beam, Tolerance};
/// let beam = Beam::new(1.0, 1.0).unwrap();
/// let sol = shoot_tip_load(&beam, None, 1.0, &Tolerance::new(1e-11).unwrap()).unwrap();
/// let exact = tip_load_elastica(1.0).unwrap();
/// assert!((sol.shape.tip_x - exact.x_over_l).abs() < 1e-9);
/// ```
pub fn shoot_tip_load(
    beam: &Beam,
    active: Option<(&dyn MomentProfile, MomentCoordinate)>,
    load: f64,
    tol: &Tolerance,
) -> Result<TipLoad> {
    tol.validate()?;
    if !load.is_finite() {
        return Err(Error::invalid("tip load P", load, "a finite number [N]"));
    }
    let l = beam.length;
    let mut total = Stats::default();
    let mut last: Option<(f64, Shape)> = None;
    let mut solve = |zeta: f64| -> Result<f64> {
        let tr = integrate_with(
            beam,
            |s, z| {
                let m_a = active.map_or(0.0, |(p, c)| p.moment(c.pick(s, z)));
                m_a + load * (zeta * l - z)
            },
            tol,
        )?;
        total.steps += tr.stats.steps;
        total.rejections += tr.stats.rejections;
        total.evaluations += tr.stats.evaluations;
        let shape = Shape::from_trajectory(beam, &tr)?;
        let r = shape.tip_z / l - zeta;
        last = Some((r, shape));
        Ok(r)
    };
    let root = secant_bracketed(
        &mut solve,
        1.0,
        -1.0,
        1.0,
        1.0,
        tol.rel,
        "tip-load shooting on z_L",
    )?;
    let Some((r, shape)) = last else {
        return Err(Error::invalid(
            "tip-load shooting",
            root.x,
            "at least one solve",
        ));
    };
    Ok(TipLoad {
        shape,
        load,
        load_parameter: load * l * l / beam.yi,
        iterations: root.iterations,
        residual: r.abs(),
        total,
    })
}

/// The blocking force of an active moment: the tip load that keeps x(L) = 0.
///
/// ```
/// use ipmc3d::beam::{blocking_force, Beam, MomentCoordinate, Tolerance, Uniform};
/// // Small moment: linear theory F_b = 3M/(2L).
/// let beam = Beam::new(1.0, 1.0).unwrap();
/// let u = Uniform::new(1e-4).unwrap();
/// let b = blocking_force(&beam, &u, MomentCoordinate::MaterialArcLength,
///     &Tolerance::new(1e-11).unwrap()).unwrap();
/// assert!((b.force / 1.5e-4 - 1.0).abs() < 1e-4);
/// ```
pub fn blocking_force(
    beam: &Beam,
    profile: &dyn MomentProfile,
    coordinate: MomentCoordinate,
    tol: &Tolerance,
) -> Result<BlockingForce> {
    tol.validate()?;
    let l = beam.length;
    // Linear theory: x(L) = [∫₀^L m(s) ds + P L³/3]/(YI), m = ∫₀^s M (trapezoid, 64 panels).
    let n = 64;
    let int_m: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * profile.integral(l * i as f64 / n as f64)
        })
        .sum::<f64>()
        * l
        / n as f64;
    let linear = 3.0 * int_m / l.powi(3);
    let free = shoot_tip_load(beam, Some((profile, coordinate)), 0.0, tol)?;
    let x0 = free.shape.tip_x / l;
    if x0 == 0.0 {
        return Ok(BlockingForce {
            force: 0.0,
            tip: free,
            iterations: 0,
            residual: 0.0,
            linear_estimate: linear,
        });
    }
    let tip_at = |p: f64| shoot_tip_load(beam, Some((profile, coordinate)), p, tol);
    // Bracket: P = 0 has sign(x0); step against it from the linear estimate until the sign flips.
    let mut p_far = if linear != 0.0 {
        -linear
    } else {
        -x0.signum() * beam.yi / (l * l)
    };
    let mut expansions = 0;
    let x_far = loop {
        let x = tip_at(p_far)?.shape.tip_x / l;
        if x * x0 <= 0.0 {
            break x;
        }
        expansions += 1;
        if expansions > 60 {
            return Err(Error::NoConvergence {
                solver: "blocking-force bracket".to_string(),
                iterations: expansions,
                residual: x.abs(),
                tolerance: tol.rel,
            });
        }
        p_far *= 2.0;
    };
    let mut last: Option<TipLoad> = None;
    let root = secant_bracketed(
        |p| {
            let t = tip_at(p)?;
            let x = t.shape.tip_x / l;
            last = Some(t);
            Ok(x)
        },
        p_far * x0 / (x0 - x_far),
        0.0,
        p_far,
        x0.signum(),
        10.0 * tol.rel,
        "blocking force on P",
    )?;
    let Some(tip) = last else {
        return Err(Error::invalid(
            "blocking force",
            root.x,
            "at least one solve",
        ));
    };
    let residual = (tip.shape.tip_x / l).abs();
    Ok(BlockingForce {
        force: -tip.load,
        tip,
        iterations: root.iterations + expansions,
        residual,
        linear_estimate: linear,
    })
}
