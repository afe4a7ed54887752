//! The crate's one error type.
//!
//! Every variant carries the context a user needs to fix the input: the
//! parameter or key, the offending value, and the allowed range. Numerical
//! outcomes (a solver that did not converge, a formula whose domain was left)
//! are errors too, never NaN in a report.

/// Errors raised by ipmc3d.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter is outside its physical or mathematical range.
    #[error("parameter `{name}` = {value} is out of range: allowed {allowed}")]
    InvalidParameter {
        /// JSON key of the parameter (the paper's symbol).
        name: String,
        /// The value that was given, as text.
        value: String,
        /// The allowed range or rule.
        allowed: String,
    },
    /// A formula of the paper cannot be evaluated at these inputs
    /// (arcsin argument outside \[−1, 1\], square root of a negative, …).
    #[error("[paper Eq ({equation})] domain left: {detail} (value {value:e})")]
    Domain {
        /// The paper's equation number, e.g. "67".
        equation: String,
        /// What left its domain, at which point or time.
        detail: String,
        /// The offending value.
        value: f64,
    },
    /// A non-finite number reached a result.
    #[error("non-finite {quantity} in stage `{stage}`: {value}")]
    NonFinite {
        /// The stage that produced it.
        stage: String,
        /// The quantity that is not finite.
        quantity: String,
        /// The value (NaN or ±inf).
        value: f64,
    },
    /// An iterative solver stopped before meeting its tolerance.
    #[error("{solver} did not converge: {iterations} iterations, residual {residual:e} > tolerance {tolerance:e}")]
    NoConvergence {
        /// Which solver.
        solver: String,
        /// Iterations taken.
        iterations: usize,
        /// Final residual (relative).
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// An adaptive integrator needed a step below what f64 can resolve.
    #[error("{solver}: step size {step:e} too small at {variable} = {at:e} (tolerance too tight or singular right-hand side)")]
    StepSizeTooSmall {
        /// Which integrator or problem.
        solver: String,
        /// Name of the independent variable (s, z, t).
        variable: String,
        /// Where the step underflowed.
        at: f64,
        /// The rejected step size.
        step: f64,
    },
    /// A time step or grid the scheme cannot take.
    #[error("{what}: {value:e} is not allowed: {allowed}")]
    Unsupported {
        /// What was asked for.
        what: String,
        /// The value.
        value: f64,
        /// The rule it breaks.
        allowed: String,
    },
    /// Newton's method failed on an implicit stage; carries the residual history.
    #[error("{solver}: Newton failed at t = {time:e} s (step {step:e} s) after {} iterations; residual history {residuals:?}", residuals.len())]
    NewtonFailed {
        /// Which solver and stage.
        solver: String,
        /// Start time of the failed step \[s\].
        time: f64,
        /// The step size that failed \[s\].
        step: f64,
        /// Scaled residual norm after each Newton iteration (first = initial).
        residuals: Vec<f64>,
    },
    /// A solver was asked for a time scheme it does not implement.
    #[error("{solver} does not support the time scheme `{scheme}`: supported {supported}")]
    UnsupportedScheme {
        /// Which solver.
        solver: String,
        /// The scheme asked for ([`crate::fd::Scheme::name`]).
        scheme: String,
        /// The schemes it supports, by name.
        supported: String,
    },
    /// A data file breaks its contract (see [`crate::identify::Dataset`]).
    #[error("data file {file}, line {line}, column {column}: {message}")]
    DataFile {
        /// The file as given.
        file: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// 1-based column (0: the line as a whole).
        column: usize,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A parameter fit ended without converging; carries its cost history.
    #[error("{solver} did not converge after {iterations} iterations: {reason}; cost history {history:?}")]
    FitFailed {
        /// Which fit.
        solver: String,
        /// Why it stopped.
        reason: String,
        /// Iterations taken.
        iterations: usize,
        /// Cost ½‖r‖² after each accepted step (first = start).
        history: Vec<f64>,
    },
    /// The caller's cancellation hook asked a long computation to stop (see
    /// [`crate::fd::integrate_cancellable`]); nothing half-done is returned.
    #[error("interrupted in {during} before step {step}")]
    Interrupted {
        /// The computation that stopped (and where, e.g. the time reached).
        during: String,
        /// Steps (or items) completed before the stop.
        step: usize,
    },
}

/// Crate-wide result alias.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        Error::InvalidParameter {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// Shorthand for [`Error::Domain`].
    pub fn domain(equation: &str, detail: impl Into<String>, value: f64) -> Self {
        Error::Domain {
            equation: equation.to_string(),
            detail: detail.into(),
            value,
        }
    }
}

/// Returns `value` if finite, else a [`Error::NonFinite`] naming stage and quantity.
pub fn finite(stage: &str, quantity: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite {
            stage: stage.to_string(),
            quantity: quantity.to_string(),
            value,
        })
    }
}
