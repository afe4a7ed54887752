//! The closed-form 1D moments and Gram matrices of the sine bases
//! [paper Eq (22), (27)] against composite Gauss–Legendre quadrature, and the
//! exact parity structure of the x Gram matrix.

use crate::series_common;
use approx::assert_abs_diff_eq;

use std::f64::consts::PI;

use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
use series_common::{integrate, H, L, W};

fn bases(n: usize) -> [(&'static str, SineBasis); 3] {
    [
        ("x", SineBasis::x(H, n)),
        ("y", SineBasis::y(W, n)),
        ("z", SineBasis::z(L, n)),
    ]
}

/// Quadrature: 64 panels × 20 Gauss points resolves sin(k s)·s² with
/// k·panel ≤ 16π/64 to rounding (the rule is exact for degree 39; the Taylor
/// remainder of a quarter-wave panel is < 1e-30), so 1e-12 relative is a
/// rounding-level bound, not a fudge.
#[test]
fn basis_moments_match_quadrature_all_axes() {
    let n = 16;
    for (axis, b) in bases(n) {
        let (lo, hi) = b.interval();
        for power in 0..=2u8 {
            for j in 0..n {
                let exact = b.moment(j, power).unwrap();
                let quad = integrate(
                    |s| s.powi(power as i32) * b.derivative(j, s, 0),
                    lo,
                    hi,
                    64,
                    20,
                );
                // scale: ∫|s|^i over the interval, so a vanishing moment is judged absolutely
                let scale = integrate(|s| s.abs().powi(power as i32), lo, hi, 64, 20);
                let rel = (exact - quad).abs() / exact.abs().max(1e-3 * scale);
                assert!(
                    rel < 1e-12,
                    "{axis} power {power} j {j}: {exact:e} vs {quad:e} ({rel:e})"
                );
            }
        }
        assert!(b.moment(0, 3).is_none(), "powers above 2 are refused");
    }
}

/// Even powers against the odd X_m vanish exactly on [−h, h] (no rounding),
/// which is why the even-in-x part of Ψ cannot reach U2.
#[test]
fn basis_even_moments_vanish_exactly_on_symmetric_interval() {
    let b = SineBasis::x(H, 64);
    for power in [0u8, 2] {
        assert!(
            b.moments(power).unwrap().iter().all(|v| *v == 0.0),
            "power {power}"
        );
    }
    assert!(b.moments(1).unwrap().iter().all(|v| *v != 0.0));
}

/// Same 64×20 rule: entries are O(h), so a 1e-12·diag absolute bound is rounding-level.
#[test]
fn gram_matrix_matches_quadrature_all_axes() {
    let n = 12;
    for (axis, b) in bases(n) {
        let (lo, hi) = b.interval();
        let g = gram_matrix(&b);
        let diag = 0.5 * (hi - lo);
        for j in 0..n {
            for k in 0..n {
                let quad = integrate(
                    |s| b.derivative(j, s, 0) * b.derivative(k, s, 0),
                    lo,
                    hi,
                    64,
                    20,
                );
                assert!(
                    (g[(j, k)] - quad).abs() < 1e-12 * diag,
                    "{axis} G[{j},{k}] = {:e} vs {quad:e}",
                    g[(j, k)]
                );
            }
        }
    }
}

/// x basis: G_jj = h; G_jk = 0 exactly for j − k even; for j − k odd
/// G_jk = (2h/π)[sin((j−k)π/2)/(j−k) − sin((j+k)π/2)/(j+k)] ≠ 0.
/// y, z bases: G = (ℓ/2)·I exactly.
#[test]
fn gram_matrix_parity_structure_exact() {
    let n = 10;
    let g = gram_matrix(&SineBasis::x(H, n));
    for r in 0..n {
        for c in 0..n {
            let (j, k) = (r as i64 + 1, c as i64 + 1);
            let v = g[(r, c)];
            if j == k {
                assert_eq!(v, H);
            } else if (j - k) % 2 == 0 {
                assert_eq!(v, 0.0, "same parity j {j} k {k}");
            } else {
                let s = |q: i64| [0.0, 1.0, 0.0, -1.0][q.rem_euclid(4) as usize];
                let want = 2.0 * H / PI * (s(j - k) / (j - k) as f64 - s(j + k) / (j + k) as f64);
                // smallest for n = 10: (2h/π)(1/9 − 1/11) ≈ 0.0129 h
                assert!(
                    want.abs() > 0.01 * H,
                    "mixed parity entries are nonzero: {want:e}"
                );
                assert!(
                    (v - want).abs() <= 4.0 * f64::EPSILON * H,
                    "j {j} k {k}: {v:e} vs {want:e}"
                );
            }
        }
    }
    // the largest coupling, X_1 with X_2: (2h/π)(1 + 1/3) = 8h/(3π) ≈ 0.849 h
    assert_abs_diff_eq!(
        max_off_diagonal_ratio(&g),
        8.0 / (3.0 * PI),
        epsilon = 1e-15
    );
    for (b, half) in [(SineBasis::y(W, n), 0.5 * W), (SineBasis::z(L, n), 0.5 * L)] {
        let g = gram_matrix(&b);
        assert_eq!(max_off_diagonal_ratio(&g), 0.0);
        assert!((0..n).all(|j| g[(j, j)] == half));
    }
}
