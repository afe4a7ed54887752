//! Seeded Gaussian noise and synthetic data for the fit's tests, scenes
//! and example.
//!
//! SplitMix64 \[Steele2014\] feeds Box–Muller: a dozen lines whose values are
//! fixed by this file, so committed data stay reproducible (the `rand`
//! crate's generators do not promise value stability across releases).

use std::f64::consts::PI;

use super::data::{DataKind, Dataset};
use super::forward::predict;
use super::options::ForwardOptions;
use crate::error::Result;
use crate::params::Params;

/// A seeded stream of standard normal numbers.
#[derive(Debug, Clone)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Gaussian {
        Gaussian {
            state: seed ^ 0x9E37_79B9_7F4A_7C15,
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on (0, 1).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// The next N(0, 1) number.
    pub fn sample(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        self.spare = Some(r * (2.0 * PI * u2).sin());
        r * (2.0 * PI * u2).cos()
    }
}

/// An impedance sweep of the exact engine at `p` on `freqs` \[Hz\] with
/// relative noise σ = `relative`: ln|Z| and arg Z \[rad\] each get σ·N(0, 1)
/// (a complex relative error of σ per component) from the stream of `seed`.
pub fn synthetic_impedance(
    p: &Params,
    opts: &ForwardOptions,
    freqs: &[f64],
    relative: f64,
    seed: u64,
) -> Result<Dataset> {
    let n = freqs.len();
    let mut d = Dataset {
        kind: DataKind::Impedance,
        file: format!("synthetic(seed = {seed})"),
        x: freqs.to_vec(),
        a: vec![0.0; n],
        b: vec![0.0; n],
        lines: (2..n + 2).collect(),
    };
    let y = predict(p, &d, opts)?;
    let mut g = Gaussian::new(seed);
    for i in 0..n {
        d.a[i] = (y[i] + relative * g.sample()).exp();
        d.b[i] = (y[n + i] + relative * g.sample()).to_degrees();
    }
    Ok(d)
}

/// `n` log-spaced frequencies from `f_lo` to `f_hi` \[Hz\], ends included.
pub fn log_frequencies(f_lo: f64, f_hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (f_lo.ln(), f_hi.ln());
    (0..n)
        .map(|i| match i {
            0 => f_lo,
            _ if i + 1 == n => f_hi,
            _ => (a + (b - a) * i as f64 / (n.max(2) - 1) as f64).exp(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean 0 and variance 1 to the sampling error of 10⁵ draws (5σ bounds:
    /// 5/√N = 0.016 for the mean, 5·√(2/N) = 0.022 for the variance).
    #[test]
    fn gaussian_moments_within_sampling_error() {
        let mut g = Gaussian::new(7);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| g.sample()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.016, "mean {mean}");
        assert!((var - 1.0).abs() < 0.022, "variance {var}");
    }
}
