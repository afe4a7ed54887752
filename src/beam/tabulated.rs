//! A moment given at nodes and interpolated: linear or natural cubic spline,
//! with exact derivative and integral of the interpolant.

use crate::error::{Error, Result};

use super::moment_profile::MomentProfile;

/// How a [`Tabulated`] profile interpolates between its nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Piecewise linear (2nd order).
    Linear,
    /// Natural cubic spline, M″ = 0 at both ends (4th order inside).
    CubicNatural,
}

impl Interpolation {
    /// Every interpolation, for tests to iterate.
    pub const ALL: [Interpolation; 2] = [Interpolation::Linear, Interpolation::CubicNatural];

    /// Stable name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::CubicNatural => "cubic_natural",
        }
    }
}

/// M given at nodes c_0 < c_1 < … (from a scene, the closed-form model or an
/// FD field), interpolated; extended as the end value's tangent line outside.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    c: Vec<f64>,
    m: Vec<f64>,
    /// Spline second derivatives at the nodes (all 0 for linear).
    m2: Vec<f64>,
    /// ∫ from c_0 to node i.
    cumulative: Vec<f64>,
}

impl Tabulated {
    /// Builds the table. Nodes strictly increasing, c_0 = 0, ≥ 2 (linear) or ≥ 3
    /// (cubic) points, all values finite.
    ///
    /// ```
    /// use ipmc3d::beam::{Interpolation, MomentProfile, Tabulated};
    /// let t = Tabulated::new(vec![0.0, 1.0, 2.0], vec![0.0, 2.0, 2.0], Interpolation::Linear).unwrap();
    /// assert_eq!(t.moment(0.5), 1.0);
    /// assert_eq!(t.integral(2.0), 3.0);
    /// ```
    pub fn new(c: Vec<f64>, m: Vec<f64>, interpolation: Interpolation) -> Result<Self> {
        let min = match interpolation {
            Interpolation::Linear => 2,
            Interpolation::CubicNatural => 3,
        };
        if c.len() != m.len() || c.len() < min {
            return Err(Error::invalid(
                "tabulated moment",
                format!("{} nodes, {} values", c.len(), m.len()),
                &format!("equal lengths, at least {min} for {}", interpolation.name()),
            ));
        }
        if c[0] != 0.0 {
            return Err(Error::invalid(
                "tabulated moment c[0]",
                c[0],
                "0 (the clamp)",
            ));
        }
        for i in 0..c.len() {
            if !c[i].is_finite() || !m[i].is_finite() {
                return Err(Error::invalid(
                    &format!("tabulated moment [{i}]"),
                    m[i],
                    "finite node and value",
                ));
            }
            if i > 0 && c[i] <= c[i - 1] {
                return Err(Error::invalid(
                    &format!("tabulated moment c[{i}]"),
                    c[i],
                    "strictly increasing nodes",
                ));
            }
        }
        let m2 = match interpolation {
            Interpolation::Linear => vec![0.0; c.len()],
            Interpolation::CubicNatural => natural_spline(&c, &m),
        };
        let mut cumulative = vec![0.0; c.len()];
        for i in 1..c.len() {
            let h = c[i] - c[i - 1];
            // Exact integral of the cubic piece.
            cumulative[i] = cumulative[i - 1] + h * (m[i - 1] + m[i]) / 2.0
                - h.powi(3) * (m2[i - 1] + m2[i]) / 24.0;
        }
        Ok(Tabulated {
            c,
            m,
            m2,
            cumulative,
        })
    }

    fn interval(&self, x: f64) -> usize {
        let n = self.c.len();
        self.c.partition_point(|&ci| ci <= x).clamp(1, n - 1) - 1
    }

    /// Value, derivative and integral from c_i on piece i at x ∈ \[c_i, c_{i+1}\].
    fn piece(&self, i: usize, x: f64) -> (f64, f64, f64) {
        let h = self.c[i + 1] - self.c[i];
        let (a, b) = ((self.c[i + 1] - x) / h, (x - self.c[i]) / h);
        let (m0, m1, s0, s1) = (self.m[i], self.m[i + 1], self.m2[i], self.m2[i + 1]);
        let v = a * m0 + b * m1 + ((a.powi(3) - a) * s0 + (b.powi(3) - b) * s1) * h * h / 6.0;
        let d = (m1 - m0) / h + ((1.0 - 3.0 * a * a) * s0 + (3.0 * b * b - 1.0) * s1) * h / 6.0;
        // ∫ from c_i: with u = b·h, a = 1 − b.
        let int_lin = h * (m0 * (b - b * b / 2.0) + m1 * b * b / 2.0);
        let int_a = h * ((1.0 - a.powi(4)) / 4.0 - (1.0 - a * a) / 2.0); // ∫ (a³ − a) du
        let int_b = h * (b.powi(4) / 4.0 - b * b / 2.0); // ∫ (b³ − b) du
        (v, d, int_lin + (int_a * s0 + int_b * s1) * h * h / 6.0)
    }
}

impl MomentProfile for Tabulated {
    fn moment(&self, x: f64) -> f64 {
        let n = self.c.len();
        if x < self.c[0] || x > self.c[n - 1] {
            let (i, e) = if x < self.c[0] {
                (0, 0)
            } else {
                (n - 2, n - 1)
            };
            let (_, d, _) = self.piece(i, self.c[e]);
            return self.m[e] + d * (x - self.c[e]);
        }
        self.piece(self.interval(x), x).0
    }
    fn derivative(&self, x: f64) -> f64 {
        let n = self.c.len();
        let xc = x.clamp(self.c[0], self.c[n - 1]);
        self.piece(self.interval(xc), xc).1
    }
    fn integral(&self, x: f64) -> f64 {
        let n = self.c.len();
        if x < self.c[0] || x > self.c[n - 1] {
            let e = if x < self.c[0] { 0 } else { n - 1 };
            let d = self.derivative(self.c[e]);
            let u = x - self.c[e];
            return self.cumulative[e] + self.m[e] * u + d * u * u / 2.0;
        }
        let i = self.interval(x);
        self.cumulative[i] + self.piece(i, x).2
    }
}

/// Second derivatives of the natural cubic spline (Thomas algorithm).
fn natural_spline(c: &[f64], m: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut m2 = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        let (h0, h1) = (c[i] - c[i - 1], c[i + 1] - c[i]);
        let d = 2.0 * (h0 + h1);
        let r = 6.0 * ((m[i + 1] - m[i]) / h1 - (m[i] - m[i - 1]) / h0);
        if i == 1 {
            diag[i] = d;
            rhs[i] = r;
        } else {
            let w = h0 / diag[i - 1];
            diag[i] = d - w * h0;
            rhs[i] = r - w * rhs[i - 1];
        }
    }
    for i in (1..n - 1).rev() {
        let h1 = c[i + 1] - c[i];
        m2[i] = (rhs[i] - h1 * m2[i + 1]) / diag[i];
    }
    m2
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic spline reproduces a quadratic only approximately (natural ends),
    /// but linear data exactly; integral and derivative are consistent.
    #[test]
    fn tabulated_linear_data_exact_both_interpolations() {
        let c: Vec<f64> = (0..6).map(|i| i as f64 * 0.2).collect();
        let m: Vec<f64> = c.iter().map(|x| 3.0 - 2.0 * x).collect();
        for interp in Interpolation::ALL {
            let t = Tabulated::new(c.clone(), m.clone(), interp).unwrap();
            for x in [0.0, 0.13, 0.5, 0.99, 1.0, 1.2] {
                assert!(
                    (t.moment(x) - (3.0 - 2.0 * x)).abs() < 1e-14,
                    "{}",
                    interp.name()
                );
                assert!((t.derivative(x) + 2.0).abs() < 1e-13);
                assert!(
                    (t.integral(x) - (3.0 * x - x * x)).abs() < 1e-14,
                    "{} {x}",
                    interp.name()
                );
            }
        }
    }

    /// sin on 41 nodes at a mid-panel point: linear error h²/8·sin ≈ 3.8e-5, cubic
    /// (5/384)h⁴·sin ≈ 5e-10 (the spline is 4th order away from the ends).
    #[test]
    fn tabulated_cubic_beats_linear_on_smooth_data() {
        let c: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        let m: Vec<f64> = c.iter().map(|x| x.sin()).collect();
        let lin = Tabulated::new(c.clone(), m.clone(), Interpolation::Linear).unwrap();
        let cub = Tabulated::new(c, m, Interpolation::CubicNatural).unwrap();
        let x = 0.5 + 1.0 / 80.0;
        assert!(
            (lin.moment(x) - x.sin()).abs() < 1e-4,
            "{}",
            lin.moment(x) - x.sin()
        );
        assert!(
            (cub.moment(x) - x.sin()).abs() < 2e-9,
            "{}",
            cub.moment(x) - x.sin()
        );
        // The natural end condition M″ = 0 is wrong for sin at c = 1 (sin″(1) ≈ −0.84): its
        // O(h³) end error dominates the integral (measured −3.2e-7).
        let int_err = cub.integral(1.0) - (1.0 - 1f64.cos());
        assert!(int_err.abs() < 1e-6, "{int_err}");
    }

    #[test]
    fn tabulated_rejects_bad_tables() {
        let bad = [
            (vec![0.0], vec![1.0], Interpolation::Linear, "at least 2"),
            (
                vec![0.0, 1.0],
                vec![1.0, 1.0],
                Interpolation::CubicNatural,
                "at least 3",
            ),
            (
                vec![0.1, 1.0],
                vec![1.0, 1.0],
                Interpolation::Linear,
                "the clamp",
            ),
            (
                vec![0.0, 1.0, 1.0],
                vec![1.0, 1.0, 2.0],
                Interpolation::Linear,
                "increasing",
            ),
            (
                vec![0.0, 1.0],
                vec![1.0, f64::NAN],
                Interpolation::Linear,
                "finite",
            ),
        ];
        for (c, m, i, msg) in bad {
            let e = Tabulated::new(c, m, i).unwrap_err().to_string();
            assert!(e.contains(msg), "{e}");
        }
    }
}
