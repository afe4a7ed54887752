//! Dormand–Prince 5(4) with its 4th-order dense output and a PI step-size
//! controller, for a fixed-size state `[f64; N]`.
//!
//! The tableau, the error weights and the dense-output coefficients are those
//! of \[Dormand1980\] as printed in \[Hairer1993\] Table II.5.2 and the code
//! `DOPRI5` (`contd5`); the PI controller is \[Hairer1993\] §IV.2 (β = 0.04,
//! safety 0.9, factor bounds \[0.2, 10\]). The solution is advanced in the 5th-order
//! value (local extrapolation); the error estimate is the difference to the
//! embedded 4th-order value.

use crate::error::{Error, Result};

use super::Tolerance;

// Dormand–Prince nodes and coupling coefficients [Dormand1980], [Hairer1993] Table II.5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights b_i = a_7i (FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error weights b_i − b̂_i [Hairer1993] (DOPRI5: E1 … E7).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output, 4th order [Hairer1993] (DOPRI5 `contd5`: D1 … D7).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// PI controller constants [Hairer1993] §IV.2 (DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejections: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// One accepted step with its dense-output polynomial.
#[derive(Debug, Clone, Copy)]
struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// y(t0 + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5))) \[Hairer1993\] `contd5`.
    fn eval(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let r = &self.r;
        std::array::from_fn(|i| {
            r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])))
        })
    }
}

/// A trajectory: every accepted step with its 4th-order interpolant.
#[derive(Debug, Clone)]
pub struct Trajectory<const N: usize> {
    steps: Vec<DenseStep<N>>,
    /// Where the integration stopped (t_end, or earlier if the observer stopped it).
    pub t_last: f64,
    /// The state at `t_last`.
    pub y_last: [f64; N],
    /// Work counters.
    pub stats: Stats,
}

impl<const N: usize> Trajectory<N> {
    /// The dense-output state at `t`, clamped into the integrated interval.
    pub fn at(&self, t: f64) -> [f64; N] {
        let (Some(first), Some(last)) = (self.steps.first(), self.steps.last()) else {
            return self.y_last;
        };
        let k = self.steps.partition_point(|st| st.t0 + st.h < t);
        let st = self.steps.get(k).unwrap_or(last);
        st.eval(t.clamp(first.t0, self.t_last))
    }

    /// Start points of the accepted steps and the last point (the step mesh).
    pub fn mesh(&self) -> Vec<f64> {
        let mut m: Vec<f64> = self.steps.iter().map(|s| s.t0).collect();
        m.push(self.t_last);
        m
    }
}

/// What an observer tells the integrator after an accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Keep going.
    Continue,
    /// Stop after this step (the step is kept).
    Stop,
}

fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    std::array::from_fn(|i| y[i] + h * terms.iter().map(|(c, k)| c * k[i]).sum::<f64>())
}

fn rms_norm<const N: usize>(v: &[f64; N], y0: &[f64; N], y1: &[f64; N], tol: &Tolerance) -> f64 {
    let s: f64 = (0..N)
        .map(|i| {
            let sk = tol.abs + tol.rel * y0[i].abs().max(y1[i].abs());
            (v[i] / sk).powi(2)
        })
        .sum();
    (s / N as f64).sqrt()
}

/// Integrates y′ = f(t, y) from (t0, y0) to t_end (> t0) with Dormand–Prince 5(4).
///
/// `(solver, variable)` name the problem and its independent variable in
/// errors. `observe(t, y)` runs after every accepted step; it may stop the run or
/// return an error (used for event and singularity detection). Errors:
/// [`Error::StepSizeTooSmall`] when the step underflows (`variable` names t),
/// [`Error::NoConvergence`] after `tol.max_steps` steps.
///
/// ```
/// use ipmc3d::ode::{dopri5::{integrate, Control}, Tolerance};
/// // y′ = −y on [0, 1]: y(1) = 1/e; the dense output gives y(0.5) = e^{−1/2}.
/// let tr = integrate(("decay", "t"), |_, y: &[f64; 1]| [-y[0]], 0.0, [1.0], 1.0,
///     &Tolerance::new(1e-10).unwrap(), |_, _| Ok(Control::Continue)).unwrap();
/// assert!((tr.y_last[0] - (-1f64).exp()).abs() < 1e-10);
/// assert!((tr.at(0.5)[0] - (-0.5f64).exp()).abs() < 1e-9);
/// ```
pub fn integrate<const N: usize, F, O>(
    (solver, variable): (&str, &str),
    mut f: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    tol: &Tolerance,
    mut observe: O,
) -> Result<Trajectory<N>>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
    O: FnMut(f64, &[f64; N]) -> Result<Control>,
{
    let span = t_end - t0;
    let mut stats = Stats::default();
    let mut t = t0;
    let mut y = y0;
    let mut k1 = f(t, &y);
    stats.evaluations += 1;
    let mut h = initial_step(&mut f, t, &y, &k1, span, tol, &mut stats);
    let mut fac_old: f64 = 1e-4;
    let mut steps = Vec::new();
    let mut last_rejected = false;
    while t < t_end {
        if stats.steps + stats.rejections >= tol.max_steps {
            return Err(Error::NoConvergence {
                solver: format!("{solver} (Dormand–Prince 5(4))"),
                iterations: tol.max_steps,
                residual: (t_end - t) / span,
                tolerance: tol.rel,
            });
        }
        let last = t + h >= t_end;
        if last {
            h = t_end - t;
        }
        if h <= 8.0 * f64::EPSILON * t.abs().max(span) {
            return Err(Error::StepSizeTooSmall {
                solver: solver.to_string(),
                variable: variable.to_string(),
                at: t,
                step: h,
            });
        }
        let (y1, [_, _, k3, k4, k5, k6, k7]) = stages(&mut f, t, &y, &k1, h);
        stats.evaluations += 6;
        let e: [f64; N] = std::array::from_fn(|i| {
            h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
        });
        let err = rms_norm(&e, &y, &y1, tol);
        if !err.is_finite() {
            // A non-finite stage (e.g. a slope blowing up): shrink hard and retry.
            stats.rejections += 1;
            h *= FAC_MIN;
            last_rejected = true;
            continue;
        }
        let fac11 = err.powf(0.2 - BETA * 0.75);
        if err <= 1.0 {
            // Accept. Dense output [Hairer1993] `contd5`.
            let ydiff: [f64; N] = std::array::from_fn(|i| y1[i] - y[i]);
            let bspl: [f64; N] = std::array::from_fn(|i| h * k1[i] - ydiff[i]);
            let r4: [f64; N] = std::array::from_fn(|i| ydiff[i] - h * k7[i] - bspl[i]);
            let r5: [f64; N] = std::array::from_fn(|i| {
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])
            });
            steps.push(DenseStep {
                t0: t,
                h,
                r: [y, ydiff, bspl, r4, r5],
            });
            stats.steps += 1;
            t = if last { t_end } else { t + h };
            y = y1;
            k1 = k7;
            let mut fac = fac11 / fac_old.powf(BETA) / SAFETY;
            fac = fac.clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            if last_rejected {
                fac = fac.max(1.0);
            }
            fac_old = err.max(1e-4);
            h /= fac;
            last_rejected = false;
            if observe(t, &y)? == Control::Stop {
                break;
            }
        } else {
            stats.rejections += 1;
            h /= (fac11 / SAFETY).min(1.0 / FAC_MIN);
            last_rejected = true;
        }
    }
    Ok(Trajectory {
        steps,
        t_last: t,
        y_last: y,
        stats,
    })
}

/// One Dormand–Prince step of size h from (t, y) with k1 = f(t, y): the
/// 5th-order value and the stages k1 … k7 (k7 = f(t + h, y1), FSAL).
fn stages<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> ([f64; N], [[f64; N]; 7])
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let k2 = f(t + C2 * h, &axpy(y, h, &[(A21, k1)]));
    let k3 = f(t + C3 * h, &axpy(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(
        t + C4 * h,
        &axpy(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    );
    let k5 = f(
        t + C5 * h,
        &axpy(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    );
    let k6 = f(
        t + h,
        &axpy(
            y,
            h,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
    );
    let y1 = axpy(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = f(t + h, &y1);
    (y1, [*k1, k2, k3, k4, k5, k6, k7])
}

/// Declared order of the propagated (5th-order) Dormand–Prince solution.
pub const ORDER: usize = 5;

/// Integrates with `n` equal steps and no error control (for order checks).
///
/// ```
/// use ipmc3d::ode::dopri5::integrate_fixed;
/// let y = integrate_fixed(|_, y: &[f64; 1]| [y[0]], 0.0, [1.0], 1.0, 20);
/// assert!((y[0] - 1f64.exp()).abs() < 1e-9);
/// ```
pub fn integrate_fixed<const N: usize, F>(
    mut f: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    n: usize,
) -> [f64; N]
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let h = (t_end - t0) / n.max(1) as f64;
    let mut y = y0;
    let mut k1 = f(t0, &y);
    for i in 0..n.max(1) {
        let (y1, k) = stages(&mut f, t0 + i as f64 * h, &y, &k1, h);
        y = y1;
        k1 = k[6];
    }
    y
}

/// Starting step \[Hairer1993\] §II.4 (DOPRI5 `hinit`), capped at the span.
fn initial_step<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    span: f64,
    tol: &Tolerance,
    stats: &mut Stats,
) -> f64
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let dnf = rms_norm(f0, y, y, tol);
    let dny = rms_norm(y, y, y, tol);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6 * span
    } else {
        0.01 * dny / dnf
    };
    h = h.min(span);
    let y1 = axpy(y, h, &[(1.0, f0)]);
    let f1 = f(t + h, &y1);
    stats.evaluations += 1;
    let df: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let der2 = rms_norm(&df, y, y, tol) / h;
    let der12 = dnf.max(der2);
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h * 1e-3).max(1e-6 * span)
    } else {
        (0.01 / der12).powf(0.2)
    };
    (100.0 * h).min(h1).min(span)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tableau is consistent: Σ_j a_ij = c_i, Σ b_i = 1, Σ e_i = 0.
    #[test]
    fn dopri_tableau_row_sums() {
        let rows = [
            (A21, C2),
            (A31 + A32, C3),
            (A41 + A42 + A43, C4),
            (A51 + A52 + A53 + A54, C5),
            (A61 + A62 + A63 + A64 + A65, 1.0),
            (A71 + A73 + A74 + A75 + A76, 1.0),
        ];
        for (sum, c) in rows {
            assert!((sum - c).abs() < 1e-14, "{sum} vs {c}");
        }
        assert!((E1 + E3 + E4 + E5 + E6 + E7).abs() < 1e-15);
        assert!((D1 + D3 + D4 + D5 + D6 + D7).abs() < 1e-12);
    }
}
