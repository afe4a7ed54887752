//! One damped Newton iteration, generic over the problem's residual and
//! linear solve ([`NewtonSystem`]): the 1D PNP stage solves its exact
//! block-tridiagonal Jacobian directly, the 3D stage solves it by GMRES.
//!
//! Globalisation \[Deuflhard2004\] §3.3: the correction δ = −J⁻¹R(u) is first
//! shortened to the admissible λ of [`NewtonSystem::max_damping`] (e.g. no
//! concentration below a tenth of its value), then λ is halved (at most 6
//! times) until the natural monotonicity test
//!
//! ```text
//! ‖J⁻¹R(u + λδ)‖ ≤ (1 − λ/4) ‖δ‖        (simplified correction, same J)
//! ```
//!
//! holds in the problem's weighted norm, or at once when ‖δ‖ ≤ tol. A trial
//! whose residual is not finite halves λ too. Convergence is declared only
//! after a full (λ = 1) step whose update is below `tol`.

/// A nonlinear problem R(u) = 0 as the damped Newton iteration sees it: the
/// residual, the linear solve with its Jacobian and the weighted norms.
///
/// The system holds the current iterate u, a trial iterate and the residual
/// of the last evaluated one.
pub trait NewtonSystem {
    /// A Newton correction δ.
    type Correction;

    /// Evaluates R at the current iterate (kept for the next correction) and
    /// returns its Euclidean norm.
    fn residual(&mut self) -> f64;

    /// Linearises at the current iterate and solves J δ = −R(u) with the kept
    /// residual; `None` when the solve fails or δ is not finite.
    fn correction(&mut self) -> Option<Self::Correction>;

    /// The largest λ ∈ (0, 1] for which u + λδ is admissible.
    fn max_damping(&self, dx: &Self::Correction) -> f64;

    /// The weighted norm of δ at the current iterate.
    fn correction_norm(&self, dx: &Self::Correction) -> f64;

    /// Sets the trial iterate to u + λδ, evaluates and keeps R there, and
    /// returns its Euclidean norm.
    fn try_step(&mut self, dx: &Self::Correction, lambda: f64) -> f64;

    /// The weighted norm, at the trial iterate, of the simplified correction
    /// J⁻¹R(trial) with the current J; infinite when the solve fails.
    fn simplified_norm(&mut self) -> f64;

    /// The weighted norm of the update from u to the trial iterate (λδ).
    fn update_norm(&self, dx: &Self::Correction, lambda: f64) -> f64;

    /// Makes the trial iterate the current one.
    fn accept(&mut self);
}

/// Halvings of λ after the admissible one (7 trials in all).
const TRIALS: usize = 7;

/// Runs at most `max_iter` damped Newton iterations on `sys` from its current
/// iterate. Ok(iterations) after a full step with update ≤ `tol`, or
/// Err(residual norms: the initial one, then one per iteration, ending in
/// infinity when a solve failed) — the caller wraps the history in a typed
/// error.
///
/// ```
/// use ipmc3d::ode::newton::{damped_newton, NewtonSystem};
/// // R(u) = u² − 2 from u = 1, J δ = −R solved by division.
/// struct Sqrt2 { u: f64, trial: f64, r: f64 }
/// impl NewtonSystem for Sqrt2 {
///     type Correction = f64;
///     fn residual(&mut self) -> f64 { self.r = self.u * self.u - 2.0; self.r.abs() }
///     fn correction(&mut self) -> Option<f64> { Some(-self.r / (2.0 * self.u)) }
///     fn max_damping(&self, _: &f64) -> f64 { 1.0 }
///     fn correction_norm(&self, d: &f64) -> f64 { d.abs() }
///     fn try_step(&mut self, d: &f64, l: f64) -> f64 {
///         self.trial = self.u + l * d;
///         self.r = self.trial * self.trial - 2.0;
///         self.r.abs()
///     }
///     fn simplified_norm(&mut self) -> f64 { (self.r / (2.0 * self.u)).abs() }
///     fn update_norm(&self, d: &f64, l: f64) -> f64 { (l * d).abs() }
///     fn accept(&mut self) { self.u = self.trial; }
/// }
/// let mut s = Sqrt2 { u: 1.0, trial: 1.0, r: 0.0 };
/// let it = damped_newton(&mut s, 20, 1e-12).unwrap();
/// assert!((s.u - 2f64.sqrt()).abs() < 1e-15 && it <= 6, "{it}");
/// ```
pub fn damped_newton<S: NewtonSystem>(
    sys: &mut S,
    max_iter: usize,
    tol: f64,
) -> std::result::Result<usize, Vec<f64>> {
    damped_newton_with(sys, max_iter, tol, false)
}

/// [`damped_newton`] with, when `contraction_stop`, one more way to stop:
/// after two successive full steps with update norms ‖Δ_{k−1}‖, ‖Δ_k‖ and
/// contraction θ = ‖Δ_k‖/‖Δ_{k−1}‖ < 1, the distance to the solution is
/// estimated by θ/(1 − θ)·‖Δ_k‖ \[Hairer1996\] §IV.8 Eq (8.10); the iteration
/// stops when that is ≤ `tol`, instead of taking one more solve only to see
/// an update below `tol`. The same tolerance in the same norm: the iterate
/// is as close to the solution as the update test asks (the estimate of a
/// quadratically converging iteration is pessimistic). The 3D PNP's
/// adaptive path uses it.
pub fn damped_newton_with<S: NewtonSystem>(
    sys: &mut S,
    max_iter: usize,
    tol: f64,
    contraction_stop: bool,
) -> std::result::Result<usize, Vec<f64>> {
    let mut history = vec![sys.residual()];
    let mut previous: Option<f64> = None;
    for it in 1..=max_iter {
        let Some(dx) = sys.correction() else {
            history.push(f64::INFINITY);
            return Err(history);
        };
        let mut lambda = sys.max_damping(&dx);
        let full = sys.correction_norm(&dx);
        let mut new_res = f64::INFINITY;
        for _ in 0..TRIALS {
            new_res = sys.try_step(&dx, lambda);
            if !new_res.is_finite() {
                lambda *= 0.5;
                continue;
            }
            if full <= tol || sys.simplified_norm() <= (1.0 - 0.25 * lambda) * full {
                break;
            }
            lambda *= 0.5;
        }
        if !new_res.is_finite() {
            history.push(new_res);
            return Err(history);
        }
        let upd = sys.update_norm(&dx, lambda);
        sys.accept();
        history.push(new_res);
        if lambda == 1.0 {
            if upd <= tol {
                return Ok(it);
            }
            if let Some(p) = previous.filter(|_| contraction_stop) {
                let theta = upd / p;
                if theta < 1.0 && theta / (1.0 - theta) * upd <= tol {
                    return Ok(it);
                }
            }
            previous = Some(upd);
        } else {
            previous = None;
        }
    }
    Err(history)
}
