//! Gauss–Legendre quadrature, plain and composite with panels graded toward
//! the ends of the interval (for the 17 nm Debye layers of Table 1).
//!
//! # References
//!
//! - `[Press2007]` W. H. Press et al., *Numerical Recipes*, 3rd ed., §4.6
//!   (`gauleg`: Newton iteration on the Legendre recurrence).

/// A quadrature rule: ∫f ≈ Σ wᵢ f(xᵢ).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Nodes.
    pub nodes: Vec<f64>,
    /// Weights.
    pub weights: Vec<f64>,
}

impl Rule {
    /// The n-point Gauss–Legendre rule on \[a, b\] (exact for degree 2n − 1).
    ///
    /// ```
    /// let r = ipmc3d::quadrature::Rule::gauss_legendre(5, 0.0, 2.0);
    /// let i: f64 = r.nodes.iter().zip(&r.weights).map(|(x, w)| w * x.powi(9)).sum();
    /// assert!((i - 2f64.powi(10) / 10.0).abs() < 1e-12);
    /// ```
    pub fn gauss_legendre(n: usize, a: f64, b: f64) -> Rule {
        let (half, mid) = (0.5 * (b - a), 0.5 * (b + a));
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n.div_ceil(2) {
            // Initial guess [Press2007 §4.6], then Newton on P_n.
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p1, mut p2) = (1.0, 0.0);
                for j in 0..n {
                    let p3 = p2;
                    p2 = p1;
                    p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
                }
                dp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
                let dz = p1 / dp;
                z -= dz;
                if dz.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - z * z) * dp * dp);
            nodes[i] = mid - half * z;
            nodes[n - 1 - i] = mid + half * z;
            weights[i] = half * w;
            weights[n - 1 - i] = half * w;
        }
        Rule { nodes, weights }
    }

    /// Composite Gauss–Legendre: `panels` equal panels on \[a, b\], `per_panel` points each.
    ///
    /// ```
    /// let r = ipmc3d::quadrature::Rule::composite(0.0, 3.0, 3, 4);
    /// assert_eq!(r.nodes.len(), 12);
    /// assert!((r.integrate(|x| x.sin()) - (1.0 - 3f64.cos())).abs() < 1e-8);
    /// ```
    pub fn composite(a: f64, b: f64, panels: usize, per_panel: usize) -> Rule {
        let mut rule = Rule {
            nodes: Vec::with_capacity(panels * per_panel),
            weights: Vec::with_capacity(panels * per_panel),
        };
        for k in 0..panels {
            let lo = a + (b - a) * k as f64 / panels as f64;
            let hi = a + (b - a) * (k + 1) as f64 / panels as f64;
            let g = Rule::gauss_legendre(per_panel, lo, hi);
            rule.nodes.extend(g.nodes);
            rule.weights.extend(g.weights);
        }
        rule
    }

    /// Composite Gauss–Legendre on \[a, b\] with panels graded geometrically
    /// (ratio 2) toward both ends, the first panel `scale` wide, `per_panel`
    /// points each: resolves boundary layers exp(−dist/scale) at both ends.
    pub fn graded_both_ends(a: f64, b: f64, scale: f64, per_panel: usize) -> Rule {
        let half = 0.5 * (b - a);
        let mut edges = vec![0.0];
        let mut w = scale.min(half).max(half * 1e-300);
        while *edges.last().unwrap_or(&half) + w < half {
            let next = edges.last().copied().unwrap_or(0.0) + w;
            edges.push(next);
            w *= 2.0;
        }
        edges.push(half);
        let mut rule = Rule {
            nodes: Vec::new(),
            weights: Vec::new(),
        };
        for pair in edges.windows(2) {
            for (lo, hi) in [(a + pair[0], a + pair[1]), (b - pair[1], b - pair[0])] {
                let r = Rule::gauss_legendre(per_panel, lo, hi);
                rule.nodes.extend(r.nodes);
                rule.weights.extend(r.weights);
            }
        }
        rule
    }

    /// Σ wᵢ f(xᵢ).
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(x))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_exact_for_degree_2n_minus_1() {
        for n in [1usize, 2, 7, 16, 40] {
            let r = Rule::gauss_legendre(n, -1.0, 3.0);
            let deg = 2 * n - 1;
            let exact = (3f64.powi(deg as i32 + 1) - 1.0) / (deg + 1) as f64;
            let got = r.integrate(|x| x.powi(deg as i32));
            assert!((got - exact).abs() < 1e-13 * exact.abs(), "n = {n}");
        }
    }

    /// A Debye layer of Table 1: ∫ x·e^{−a(h−|x|)} dx over \[−h, h\], a·h = 5.2e3.
    #[test]
    fn graded_rule_resolves_debye_layer() {
        let (a, h) = (5.85e7, 88.9e-6);
        // 8-point panels of width 8/a leave ~4e-8 of their share; 16 points: < 1e-20.
        let r = Rule::graded_both_ends(-h, h, 1.0 / a, 16);
        let got = r.integrate(|x| x.abs() * (-a * (h - x.abs())).exp());
        // exact: 2[h/a − (1 − e^{−ah})/a²]
        let exact = 2.0 * (h / a - (1.0 - (-a * h).exp()) / (a * a));
        assert!((got / exact - 1.0).abs() < 1e-12, "{got} vs {exact}");
        assert!(r.nodes.len() < 800);
    }
}
