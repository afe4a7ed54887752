//! Shooting for the variants whose conditions sit at both ends.
//!
//! A dead tip load P \[N\] along +x adds the moment P (z_L − z(s)) at s, with the
//! tip abscissa z_L unknown until the shape is known. Shooting parameter
//! ζ = z_L/L ∈ \[−1, 1\]; end-condition residual r(ζ) = z(L)/L − ζ. Since
//! |z(L)| ≤ L, r(−1) ≥ 0 ≥ r(1): a bracket exists before any solve, so the
//! secant iteration falls back to bisection whenever it would leave it.
//!
//! ```text
//! θ′(s) = [M_a(s or z) + P (z_L − z(s))]/(YI),  x′ = sin θ,  z′ = cos θ,
//! find z_L with z(L) = z_L                       (tip load)
//! find P with x(L) = 0                           (blocking force, nested)
//! ```

use crate::error::{Error, Result};

use super::arc_length::{integrate_with, Shape};
use super::moment_profile::{MomentCoordinate, MomentProfile};
use super::Beam;
use crate::ode::Stats;
use crate::ode::Tolerance;

/// Iteration cap of each root finder (bisection on \[−1, 1\] alone reaches 1e-15 in ~50).
const MAX_ITER: usize = 200;

/// A solved tip-load problem.
#[derive(Debug, Clone, PartialEq)]
pub struct TipLoad {
    /// The converged shape.
    pub shape: Shape,
    /// The load \[N\].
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
    /// The blocking force F_b = −P \[N\]: the force against the free deflection
    /// that holds the tip at x = 0 (positive when the free tip moves to +x).
    pub force: f64,
    /// The tip-load solution at P = −F_b.
    pub tip: TipLoad,
    /// Outer solves on P: continuation steps plus secant/bisection iterations.
    pub iterations: usize,
    /// End-condition residual |x(L)|/L.
    pub residual: f64,
    /// The linear-theory estimate 3∫₀^L m(s) ds / L³ that started the iteration \[N\].
    pub linear_estimate: f64,
}

struct Root {
    x: f64,
    iterations: usize,
}

/// Secant on f with bisection fallback. `lo`, `hi` bracket a root with
/// sign(f(lo)) = `sign_lo`; `x0` is the first guess and `slope` an estimate of
/// f′ for the first (Newton-like) step.
#[allow(clippy::too_many_arguments)]
fn secant_bracketed<F>(
    mut f: F,
    x0: f64,
    slope: f64,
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
    let inside0 = x0 >= lo.min(hi) && x0 <= lo.max(hi);
    let mut x = if inside0 && x0.is_finite() {
        x0
    } else {
        0.5 * (lo + hi)
    };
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
            Some(_) => mid,
            None => x - fx / slope,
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
/// The shooting starts from the undeformed tip ζ = z_L/L = 1. A pure tip load
/// has one equilibrium; with an active moment and a large load several exist
/// (looped shapes), and a cold start may land on any: [`blocking_force`]
/// therefore continues in P from the free shape.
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
    beam.validate()?;
    tol.validate()?;
    if !load.is_finite() {
        return Err(Error::invalid("tip load P", load, "a finite number [N]"));
    }
    shoot_from(beam, active, load, 1.0, tol)
}

/// The tip-load shooting warm-started at ζ0 = z_L/L.
fn shoot_from(
    beam: &Beam,
    active: Option<(&dyn MomentProfile, MomentCoordinate)>,
    load: f64,
    zeta0: f64,
    tol: &Tolerance,
) -> Result<TipLoad> {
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
    // r(ζ) = z(L)/L − ζ: slope −1 makes the first step the fixed-point update ζ + r.
    let root = secant_bracketed(
        &mut solve,
        zeta0,
        -1.0,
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

/// Continuation steps per linear-theory blocking force (ΔP = F_lin/`STEPS_PER_LINEAR`).
const STEPS_PER_LINEAR: f64 = 8.0;

/// The blocking force of an active moment: the tip load that keeps x(L) = 0.
///
/// Continuation in P from the free shape (P = 0) in steps of F_lin/8, each
/// shooting warm-started at the previous z_L, until x(L) changes sign; then a
/// secant/bisection on that step. The equilibrium returned is the one
/// connected to the free shape (large moments admit looped ones too).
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
    beam.validate()?;
    tol.validate()?;
    let l = beam.length;
    let active = Some((profile, coordinate));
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
    let free = shoot_from(beam, active, 0.0, 1.0, tol)?;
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
    // Continuation: P_k = −k·ΔP with ΔP of the sign that pushes against x0.
    let dp = if linear * x0 > 0.0 {
        linear
    } else {
        x0 * beam.yi / (l * l)
    } / STEPS_PER_LINEAR;
    let mut prev = (0.0, free);
    let mut steps = 0;
    let next = loop {
        steps += 1;
        if steps > 100 * STEPS_PER_LINEAR as usize {
            return Err(Error::NoConvergence {
                solver: "blocking-force continuation in P".to_string(),
                iterations: steps,
                residual: (prev.1.shape.tip_x / l).abs(),
                tolerance: tol.rel,
            });
        }
        let p = prev.0 - dp;
        let t = shoot_from(beam, active, p, prev.1.shape.tip_z / l, tol)?;
        if t.shape.tip_x / l * x0 <= 0.0 {
            break (p, t);
        }
        prev = (p, t);
    };
    // Root on [prev.0, next.0], each solve warm-started from the last z_L.
    let mut zeta = prev.1.shape.tip_z / l;
    let mut last: Option<TipLoad> = None;
    let slope = l * l / (3.0 * beam.yi);
    let root = secant_bracketed(
        |p| {
            let t = shoot_from(beam, active, p, zeta, tol)?;
            zeta = t.shape.tip_z / l;
            let x = t.shape.tip_x / l;
            last = Some(t);
            Ok(x)
        },
        prev.0 - (prev.1.shape.tip_x / l) / slope,
        slope,
        prev.0,
        next.0,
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
        iterations: root.iterations + steps,
        residual,
        linear_estimate: linear,
    })
}
