//! Least-squares fits of sampled series: a sinusoid of known frequency and a
//! straight line. Used to read amplitude and phase off tip trajectories and
//! decay rates off relaxations.
//!
//! ```text
//! sinusoid:  y(t) ≈ c + a sin(ωt) + b cos(ωt) = c + A sin(ωt + ϕ),
//!            A = √(a² + b²),  ϕ = atan2(b, a)             (ω = 2πf given)
//! line:      y(t) ≈ y0 + m t
//! ```
//!
//! Both are linear least-squares problems; the normal equations (3×3 and 2×2)
//! are solved with the samples centred (t − t̄) so that they stay well
//! conditioned for late windows. A noise-free sinusoid is recovered to
//! round-off (tested to 1e-12).

use nalgebra::{Matrix3, Vector3};

use crate::error::{Error, Result};

/// The fitted c + A sin(ωt + ϕ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Amplitude A ≥ 0 (the unit of the samples).
    pub amplitude: f64,
    /// Phase ϕ \[rad\] in (−π, π\], of sin(ωt + ϕ) with t the absolute time.
    pub phase: f64,
    /// Offset c.
    pub offset: f64,
    /// Root-mean-square residual of the fit.
    pub rms_residual: f64,
}

fn check_samples(t: &[f64], y: &[f64], need: usize) -> Result<()> {
    if t.len() != y.len() || t.len() < need {
        return Err(Error::invalid(
            "fit samples",
            format!("{} times, {} values", t.len(), y.len()),
            &format!("equal lengths, at least {need} samples"),
        ));
    }
    if let Some(v) = t.iter().chain(y).find(|v| !v.is_finite()) {
        return Err(Error::invalid("fit samples", v, "finite"));
    }
    Ok(())
}

/// Least-squares fit of c + A sin(2πf t + ϕ) to the samples (t_i, y_i), f \[Hz\] given.
///
/// Over whole periods with evenly spaced samples the three basis functions
/// are orthogonal and the fit is the discrete Fourier coefficient; any other
/// sampling works as long as the normal matrix is regular.
///
/// ```
/// use ipmc3d::fit::fit_sinusoid;
/// let f = 0.16;
/// let t: Vec<f64> = (0..64).map(|i| 6.25 * i as f64 / 64.0).collect();
/// let y: Vec<f64> = t.iter().map(|&t| 0.1 + 2.0 * (2.0 * std::f64::consts::PI * f * t - 0.3).sin()).collect();
/// let s = fit_sinusoid(&t, &y, f).unwrap();
/// assert!((s.amplitude - 2.0).abs() < 1e-12 && (s.phase + 0.3).abs() < 1e-12);
/// ```
pub fn fit_sinusoid(t: &[f64], y: &[f64], frequency: f64) -> Result<Sinusoid> {
    check_samples(t, y, 3)?;
    if !(frequency.is_finite() && frequency > 0.0) {
        return Err(Error::invalid(
            "fit frequency",
            frequency,
            "finite and > 0 Hz",
        ));
    }
    let w = 2.0 * std::f64::consts::PI * frequency;
    // Basis at the centred time τ = t − t̄: sin(ωτ), cos(ωτ), 1; shift the phase back at the end.
    let tm = t.iter().sum::<f64>() / t.len() as f64;
    let mut m = Matrix3::<f64>::zeros();
    let mut r = Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let ph = w * (ti - tm);
        let b = Vector3::new(ph.sin(), ph.cos(), 1.0);
        m += b * b.transpose();
        r += b * yi;
    }
    let sol = m.lu().solve(&r).ok_or_else(|| {
        Error::invalid(
            "fit samples",
            format!("{} samples", t.len()),
            "times that separate sin, cos and a constant (not all at one phase)",
        )
    })?;
    let (a, b, c) = (sol[0], sol[1], sol[2]);
    let amplitude = a.hypot(b);
    let mut phase = b.atan2(a) - w * tm;
    phase = (phase + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
        - std::f64::consts::PI;
    if phase <= -std::f64::consts::PI {
        phase += 2.0 * std::f64::consts::PI;
    }
    let ss: f64 = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let ph = w * (ti - tm);
            (yi - (a * ph.sin() + b * ph.cos() + c)).powi(2)
        })
        .sum();
    Ok(Sinusoid {
        amplitude,
        phase,
        offset: c,
        rms_residual: (ss / t.len() as f64).sqrt(),
    })
}

/// Phase lag \[deg\] of `late` behind `early`, wrapped to (−180, 180\]:
/// positive when `late` reaches its peaks after `early`.
pub fn phase_lag_deg(early: &Sinusoid, late: &Sinusoid) -> f64 {
    let mut d = (early.phase - late.phase).to_degrees();
    d = (d + 180.0).rem_euclid(360.0) - 180.0;
    if d <= -180.0 {
        d += 360.0;
    }
    d
}

/// Least-squares line y ≈ y0 + m t: returns (y0, m).
///
/// ```
/// use ipmc3d::fit::fit_line;
/// let (y0, m) = fit_line(&[1.0, 2.0, 3.0], &[3.0, 5.0, 7.0]).unwrap();
/// assert!((y0 - 1.0).abs() < 1e-14 && (m - 2.0).abs() < 1e-14);
/// ```
pub fn fit_line(t: &[f64], y: &[f64]) -> Result<(f64, f64)> {
    check_samples(t, y, 2)?;
    let n = t.len() as f64;
    let tm = t.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut stt, mut sty) = (0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        stt += (ti - tm) * (ti - tm);
        sty += (ti - tm) * (yi - ym);
    }
    if stt <= 0.0 {
        return Err(Error::invalid(
            "fit times",
            "all equal",
            "at least two distinct times",
        ));
    }
    let m = sty / stt;
    Ok((ym - m * tm, m))
}

/// The decay time τ \[s\] of a one-mode relaxation q_n → q_∞ sampled after
/// every backward-Euler step of size `dt` \[s\]: the differences
/// D_n = q_{n+1} − q_n of a single mode shrink by r = 1/(1 + dt/τ) per
/// step, so a least-squares line through ln|D_n| against n gives ln r and
///
/// ```text
/// τ = dt · r/(1 − r)                 (exact for backward Euler: no time-step error)
/// ```
///
/// (q_∞ is not needed). `q` must be the window where one mode dominates.
///
/// ```
/// use ipmc3d::fit::decay_time_backward_euler;
/// let (dt, tau) = (0.01f64, 0.15f64);
/// let r = 1.0 / (1.0 + dt / tau);
/// let q: Vec<f64> = (0..40).map(|n| 3.0 - 2.0 * r.powi(n)).collect();
/// assert!((decay_time_backward_euler(&q, dt).unwrap() - tau).abs() < 1e-12);
/// ```
pub fn decay_time_backward_euler(q: &[f64], dt: f64) -> Result<f64> {
    if q.len() < 3 {
        return Err(Error::invalid("decay samples", q.len(), "at least 3"));
    }
    let d: Vec<f64> = q.windows(2).map(|w| w[1] - w[0]).collect();
    if d.iter().any(|v| !(v.is_finite() && *v != 0.0))
        || d.iter().any(|v| v.signum() != d[0].signum())
    {
        return Err(Error::invalid(
            "decay samples",
            "differences of mixed sign or zero",
            "a monotone relaxation (one mode dominating)",
        ));
    }
    let n: Vec<f64> = (0..d.len()).map(|i| i as f64).collect();
    let ln: Vec<f64> = d.iter().map(|v| v.abs().ln()).collect();
    let (_, slope) = fit_line(&n, &ln)?;
    let r = slope.exp();
    if !(r > 0.0 && r < 1.0) {
        return Err(Error::invalid(
            "decay ratio per step",
            r,
            "in (0, 1): a decaying relaxation",
        ));
    }
    Ok(dt * r / (1.0 - r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Noise-free sinusoids over whole periods, late windows and uneven
    /// sampling: amplitude and phase to 1e-12 (measured ≤ 3e-15).
    #[test]
    fn fit_sinusoid_exact_noise_free() {
        for &(f, amp, ph, c, t0, n) in &[
            (0.16, 2.3, 0.0, 0.0, 0.0, 200usize),
            (0.16, 3.4e-7, -1.2, 1e-8, 6.25, 50),
            (1.0, 1.0, 3.0, -0.5, 100.0, 7),
            (5.0, 0.01, -3.1, 0.0, 0.3, 33),
        ] {
            let period = 1.0 / f;
            let t: Vec<f64> = (0..n).map(|i| t0 + period * i as f64 / n as f64).collect();
            let y: Vec<f64> = t
                .iter()
                .map(|&t| c + amp * (2.0 * PI * f * t + ph).sin())
                .collect();
            let s = fit_sinusoid(&t, &y, f).unwrap();
            assert!((s.amplitude - amp).abs() <= 1e-12 * amp, "{s:?}");
            assert!((s.phase - ph).abs() <= 1e-12, "{s:?} vs {ph}");
            assert!((s.offset - c).abs() <= 1e-12 * amp.max(c.abs()), "{s:?}");
        }
        // Uneven samples, not whole periods: still exact (a linear least-squares fit of an exact model).
        let t: Vec<f64> = (0..40).map(|i| 0.37 * (i as f64).powf(1.3)).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 1.5 * (2.0 * PI * 0.2 * t + 0.7).sin())
            .collect();
        let s = fit_sinusoid(&t, &y, 0.2).unwrap();
        assert!(
            (s.amplitude - 1.5).abs() < 1e-12 && (s.phase - 0.7).abs() < 1e-12,
            "{s:?}"
        );
    }

    #[test]
    fn phase_lag_sign_and_wrap() {
        let mk = |phase| Sinusoid {
            amplitude: 1.0,
            phase,
            offset: 0.0,
            rms_residual: 0.0,
        };
        // sin(ωt − 0.1) peaks after sin(ωt): a positive lag.
        assert!((phase_lag_deg(&mk(0.0), &mk(-0.1)) - 0.1f64.to_degrees()).abs() < 1e-12);
        assert!((phase_lag_deg(&mk(3.1), &mk(-3.1)) - (6.2 - 2.0 * PI).to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn fit_refuses_bad_samples() {
        assert!(fit_sinusoid(&[0.0, 1.0], &[0.0, 1.0], 1.0).is_err());
        assert!(fit_sinusoid(&[0.0, 1.0, 2.0], &[0.0, 1.0], 1.0).is_err());
        assert!(fit_sinusoid(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 1.0], 1.0).is_err());
        // Samples at one phase of a 1 Hz sine cannot separate sin from cos.
        assert!(fit_sinusoid(&[0.0, 1.0, 2.0, 3.0], &[1.0; 4], 1.0).is_err());
        assert!(fit_line(&[1.0, 1.0], &[0.0, 1.0]).is_err());
    }
}
