//! Shared test problems and quadrature for the `series_*` tests.
#![allow(dead_code)]

use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::{Monomial, Psi};

/// Gauss–Legendre nodes and weights on [−1, 1] by Newton on P_n
/// (converged to rounding: |Δx| < 1e-16 or 100 steps).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut xs = Vec::with_capacity(n);
    let mut ws = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        xs.push(x);
        ws.push(2.0 / ((1.0 - x * x) * dp * dp));
    }
    (xs, ws)
}

/// Composite Gauss–Legendre rule on [a, b]: `panels` equal panels of
/// `order` points each.
pub fn composite_rule(a: f64, b: f64, panels: usize, order: usize) -> (Vec<f64>, Vec<f64>) {
    let (gx, gw) = gauss_legendre(order);
    let hp = (b - a) / panels as f64;
    let mut xs = Vec::with_capacity(panels * order);
    let mut ws = Vec::with_capacity(panels * order);
    for k in 0..panels {
        let c = a + (k as f64 + 0.5) * hp;
        for (x, w) in gx.iter().zip(&gw) {
            xs.push(c + 0.5 * hp * x);
            ws.push(0.5 * hp * w);
        }
    }
    (xs, ws)
}

/// ∫_a^b f by the composite rule.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize, order: usize) -> f64 {
    let (xs, ws) = composite_rule(a, b, panels, order);
    xs.iter().zip(&ws).map(|(x, w)| w * f(*x)).sum()
}

/// The moderate (non-stiff) box of the brief: h = 1 mm, W = 2 mm, L = 3 mm,
/// K̂ = 1e6 1/m².
pub const H: f64 = 1e-3;
pub const W: f64 = 2e-3;
pub const L: f64 = 3e-3;
pub const K_HAT: f64 = 1e6;

/// Υ1..Υ8 and γ1..γ3 of the shared test problem: every term of Eq (29)
/// present, each O(1) V at the scale of the box.
pub fn test_constants() -> ([f64; 8], [f64; 3]) {
    (
        [0.7e3, 0.3e3, -0.2e3, 1.1e6, -0.9e6, 0.4e6, 2.0e8, 0.5],
        [3.0e5, -1.5e5, 4.0e8],
    )
}

/// Coefficients of the shared problem on the moderate box.
pub fn moderate(n: usize, psi: &Psi, reading: CoefficientReading) -> Coefficients {
    Coefficients::from_psi(H, W, L, n, K_HAT, psi, reading).unwrap()
}

/// Ψ = x on its own.
pub fn psi_x() -> Psi {
    Psi::from_terms(vec![Monomial {
        coef: 1.0,
        px: 1,
        py: 0,
        pz: 0,
    }])
    .unwrap()
}

/// Full Ψ of the shared problem under a reading.
pub fn test_psi(reading: ipmc3d::model::psi::PsiReading) -> Psi {
    let (u, g) = test_constants();
    Psi::from_constants(&u, &g, reading)
}

/// Deterministic points inside the box (SplitMix64 [Steele2014], seed fixed).
pub fn box_points(count: usize, h: f64, w: f64, l: f64) -> Vec<[f64; 3]> {
    let mut state: u64 = 0x1234_5678_9abc_def0;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| [h * (2.0 * next() - 1.0), w * next(), l * next()])
        .collect()
}
