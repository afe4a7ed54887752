//! Levenberg–Marquardt for small dense problems: minimise ½‖r(θ)‖² with
//! Marquardt's scaled damping \[Marquardt1963\],
//!
//! ```text
//! (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr,   accept θ + δ when the cost drops (λ ← λ/3),
//! else λ ← 4λ; converged when the relative drop ≤ ftol or |δ|∞ ≤ xtol.
//! ```
//!
//! Written here rather than taken from the `levenberg-marquardt` crate: its
//! newest release (0.15) is built on nalgebra 0.34 while this workspace is
//! on nalgebra 0.35, so its matrices are a different type from ours; the
//! algorithm is forty lines and its stopping rule (and the history a failed
//! run must carry) is then ours to state.

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};

/// The residual vector r(θ) of a problem.
pub type Residuals<'a> = dyn Fn(&DVector<f64>) -> Result<DVector<f64>> + 'a;

/// The Jacobian ∂r/∂θ at θ, given r(θ).
pub type Jacobian<'a> = dyn Fn(&DVector<f64>, &DVector<f64>) -> Result<DMatrix<f64>> + 'a;

/// Stopping rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Most iterations (Jacobian evaluations).
    pub max_iterations: usize,
    /// Converged when an accepted step lowers the cost by ≤ `ftol` relative.
    pub ftol: f64,
    /// Converged when |δ|∞ ≤ `xtol` (θ are log-parameters: a relative step).
    pub xtol: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 100,
            ftol: 1e-12,
            xtol: 1e-10,
        }
    }
}

/// The outcome of a converged run.
#[derive(Debug, Clone, PartialEq)]
pub struct LmOutcome {
    /// The minimiser.
    pub theta: DVector<f64>,
    /// Residuals there.
    pub residuals: DVector<f64>,
    /// Jacobian there.
    pub jacobian: DMatrix<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// Cost after each accepted step (first = start).
    pub history: Vec<f64>,
}

/// Minimises ½‖r(θ)‖² from `theta0`. `residuals` may fail at a trial point
/// (the step is then rejected); at the start a failure is returned as is.
/// Not converging within the options is [`Error::FitFailed`] with the history.
pub fn minimise(
    solver: &str,
    theta0: DVector<f64>,
    residuals: &Residuals<'_>,
    jacobian: &Jacobian<'_>,
    opts: LmOptions,
) -> Result<LmOutcome> {
    let mut theta = theta0;
    let mut r = residuals(&theta)?;
    let mut cost = 0.5 * r.norm_squared();
    let mut history = vec![cost];
    let mut lambda = 1e-3;
    let fail = |reason: String, iterations: usize, history: Vec<f64>| Error::FitFailed {
        solver: solver.to_string(),
        reason,
        iterations,
        history,
    };
    for it in 1..=opts.max_iterations {
        let j = jacobian(&theta, &r)?;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        loop {
            let mut a = jtj.clone();
            for i in 0..a.nrows() {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-300);
            }
            let step = a.cholesky().map(|c| c.solve(&(-&g)));
            let Some(delta) = step.filter(|d| d.iter().all(|v| v.is_finite())) else {
                lambda *= 4.0;
                if lambda > 1e16 {
                    return Err(fail(
                        "damping exhausted (singular normal equations)".into(),
                        it,
                        history,
                    ));
                }
                continue;
            };
            if delta.amax() <= opts.xtol {
                return Ok(LmOutcome {
                    theta,
                    residuals: r,
                    jacobian: j,
                    iterations: it,
                    history,
                });
            }
            let trial = &theta + &delta;
            let accepted = match residuals(&trial) {
                Ok(rt) => {
                    let ct = 0.5 * rt.norm_squared();
                    (ct.is_finite() && ct < cost).then_some((rt, ct))
                }
                Err(_) => None,
            };
            match accepted {
                Some((rt, ct)) => {
                    let drop = (cost - ct) / cost.max(f64::MIN_POSITIVE);
                    theta = trial;
                    r = rt;
                    cost = ct;
                    history.push(cost);
                    lambda = (lambda / 3.0).max(1e-12);
                    if drop <= opts.ftol {
                        let j = jacobian(&theta, &r)?;
                        return Ok(LmOutcome {
                            theta,
                            residuals: r,
                            jacobian: j,
                            iterations: it,
                            history,
                        });
                    }
                    break;
                }
                None => {
                    lambda *= 4.0;
                    if lambda > 1e16 {
                        return Err(fail(
                            "damping exhausted: no step lowers the cost".into(),
                            it,
                            history,
                        ));
                    }
                }
            }
        }
    }
    Err(fail(
        format!("iteration limit {} reached", opts.max_iterations),
        opts.max_iterations,
        history,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rosenbrock(t: &DVector<f64>) -> Result<DVector<f64>> {
        Ok(DVector::from_vec(vec![
            10.0 * (t[1] - t[0] * t[0]),
            1.0 - t[0],
        ]))
    }

    fn rosenbrock_jac(t: &DVector<f64>, _r: &DVector<f64>) -> Result<DMatrix<f64>> {
        Ok(DMatrix::from_row_slice(
            2,
            2,
            &[-20.0 * t[0], 10.0, -1.0, 0.0],
        ))
    }

    /// Rosenbrock's valley from (−1.2, 1): the minimum (1, 1) to 1e-8.
    #[test]
    fn lm_minimises_rosenbrock() {
        let out = minimise(
            "test",
            DVector::from_vec(vec![-1.2, 1.0]),
            &rosenbrock,
            &rosenbrock_jac,
            LmOptions::default(),
        )
        .unwrap();
        assert!((out.theta[0] - 1.0).abs() < 1e-8 && (out.theta[1] - 1.0).abs() < 1e-8);
        assert!(out.history.windows(2).all(|w| w[1] < w[0]));
    }

    /// Too few iterations: a typed error carrying the decreasing history, no guess.
    #[test]
    fn lm_iteration_limit_is_a_typed_error_with_history() {
        let e = minimise(
            "test",
            DVector::from_vec(vec![-1.2, 1.0]),
            &rosenbrock,
            &rosenbrock_jac,
            LmOptions {
                max_iterations: 3,
                ..LmOptions::default()
            },
        )
        .unwrap_err();
        match e {
            Error::FitFailed {
                iterations,
                history,
                ..
            } => {
                assert_eq!(iterations, 3);
                assert!(history.len() >= 2 && history.iter().all(|c| c.is_finite()));
            }
            other => panic!("expected FitFailed, got {other}"),
        }
    }
}
