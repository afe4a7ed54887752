//! U2 [paper Eq (22), (27)] solves ∇²U2 − K̂U2 = −K̂·S_N: checked with the
//! analytic derivatives of the point evaluator (to rounding) and,
//! independently, with 4th-order central differences of its values; plus
//! grid == point == naive, and finiteness at the paper's own (stiff) values.

use crate::series_common;

use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::Params;
use series_common::*;

fn moderate_series(n: usize, reading: CoefficientReading) -> U2Series {
    U2Series::new(moderate(n, &test_psi(PsiReading::Printed), reading))
}

/// Σ|a_mnp|·|k|^e_total weight helper: Σ |a| kx^ex ky^ey kz^ez (|k|²)^lap.
fn weighted_abs(s: &U2Series, e: [i32; 3], lap: i32) -> f64 {
    let [bx, by, bz] = s.coefficients().bases();
    let (kx, ky, kz) = (bx.wavenumbers(), by.wavenumbers(), bz.wavenumbers());
    s.coefficients()
        .a()
        .indexed_iter()
        .map(|((m, n, p), a)| {
            let k2 = kx[m] * kx[m] + ky[n] * ky[n] + kz[p] * kz[p];
            a.abs() * kx[m].powi(e[0]) * ky[n].powi(e[1]) * kz[p].powi(e[2]) * k2.powi(lap)
        })
        .sum()
}

/// The residual ∇²U2 − K̂U2 + K̂S_N from the analytic second partials is
/// rounding: the three terms are each O(Σ|a|(k² + K̂)) and cancel; 1e-12 of
/// that scale leaves room for N³ ≈ 2e5 (stiff, N = 64) summed roundings at ε.
#[test]
fn series_helmholtz_residual_analytic_both_regimes() {
    let mut stiff = Params {
        harmonics: 64,
        ..Params::default()
    };
    (stiff.upsilon, stiff.gamma) = test_constants();
    let d = stiff.derived().unwrap();
    for reading in CoefficientReading::ALL {
        let cases = [
            ("moderate", moderate_series(12, reading), H, W, L),
            (
                "table1",
                U2Series::new(Coefficients::new(&stiff, &d, reading, PsiReading::Printed).unwrap()),
                stiff.h,
                stiff.w,
                stiff.l,
            ),
        ];
        for (label, s, h, w, l) in cases {
            let k_hat = s.coefficients().k_hat();
            let scale = weighted_abs(&s, [0, 0, 0], 1) + k_hat * weighted_abs(&s, [0, 0, 0], 0);
            let mut worst: f64 = 0.0;
            for [x, y, z] in box_points(20, h, w, l) {
                let v = s.point(x, y, z).unwrap();
                let res = v.laplacian - k_hat * v.value + k_hat * v.source;
                worst = worst.max(res.abs() / scale);
            }
            // seen: moderate ≤ 3.4e-16, table1 ≤ 8.9e-16 (relative to the scale)
            assert!(worst < 1e-12, "{label} {}: {worst:e}", reading.name());
        }
    }
}

/// 4th-order central differences of the point evaluator at moderate
/// parameters (h = 1 mm, W = 2 mm, L = 3 mm, K̂ = 1e6, N = 6). Tolerance =
/// truncation estimate + rounding estimate, both from the coefficients:
/// second derivative: δ⁴/90·Σ|a|k⁶ + (64/12)·ε·Σ|a|/δ²·4 (4 = slack for the
/// N³ summation); first derivative: δ⁴/30·Σ|a|k⁵ + (18/12)·ε·Σ|a|/δ·4.
#[test]
fn series_derivatives_match_finite_differences_moderate() {
    let s = moderate_series(6, CoefficientReading::GramProjection);
    let k_hat = s.coefficients().k_hat();
    // near the truncation/rounding balance for k ≈ 1e4 1/m. Seen: |FD − analytic|
    // ∇² ≤ 1.5e-3 against a bound of 1.2e-2 and |∇²U2| ~ 1e5–1e6 (1e-9 relative).
    let delta = 1e-6;
    let eps = f64::EPSILON;
    let sum_a = weighted_abs(&s, [0, 0, 0], 0);
    let sum_lap = weighted_abs(&s, [0, 0, 0], 1);
    for [x, y, z] in box_points(8, H, W, L) {
        let v = s.point(x, y, z).unwrap();
        let at = |dx: f64, dy: f64, dz: f64| s.point(x + dx, y + dy, z + dz).unwrap();
        let unit = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut lap_fd = 0.0;
        let mut lap_tol = 0.0;
        for (ax, u) in unit.iter().enumerate() {
            let f = |t: f64| at(u[0] * t * delta, u[1] * t * delta, u[2] * t * delta);
            let (m2, m1, p1, p2) = (f(-2.0), f(-1.0), f(1.0), f(2.0));
            let d2 = (-p2.value + 16.0 * p1.value - 30.0 * v.value + 16.0 * m1.value - m2.value)
                / (12.0 * delta * delta);
            let d1 = (m2.value - 8.0 * m1.value + 8.0 * p1.value - p2.value) / (12.0 * delta);
            let dl = (m2.laplacian - 8.0 * m1.laplacian + 8.0 * p1.laplacian - p2.laplacian)
                / (12.0 * delta);
            let mut e = [0; 3];
            e[ax] = 6;
            lap_fd += d2;
            lap_tol += delta.powi(4) / 90.0 * weighted_abs(&s, e, 0)
                + 64.0 / 12.0 * eps * sum_a / (delta * delta) * 4.0;
            e[ax] = 5;
            let tol1 =
                delta.powi(4) / 30.0 * weighted_abs(&s, e, 0) + 1.5 * eps * sum_a / delta * 4.0;
            assert!(
                (d1 - v.grad[ax]).abs() < tol1,
                "grad[{ax}]: fd {d1:e} vs {:e} (tol {tol1:e})",
                v.grad[ax]
            );
            let toll =
                delta.powi(4) / 30.0 * weighted_abs(&s, e, 1) + 1.5 * eps * sum_lap / delta * 4.0;
            let gl = v.grad_laplacian[ax];
            assert!(
                (dl - gl).abs() < toll,
                "grad_lap[{ax}]: fd {dl:e} vs {gl:e} (tol {toll:e})"
            );
        }
        assert!(
            (lap_fd - v.laplacian).abs() < lap_tol,
            "lap: fd {lap_fd:e} vs {:e} (tol {lap_tol:e})",
            v.laplacian
        );
        // the PDE itself, from finite differences only (plus S_N)
        let res = lap_fd - k_hat * v.value + k_hat * v.source;
        assert!(
            res.abs() < lap_tol + 1e-12 * sum_lap,
            "FD residual {res:e} vs tol {lap_tol:e}"
        );
        // and the check can fail: the residual is small against |∇²U2| itself
        assert!(
            res.abs() < 1e-6 * v.laplacian.abs(),
            "residual {res:e} vs lap {:e}",
            v.laplacian
        );
    }
}

/// Graded (cosine-stretched) coordinates, every quantity: the separable
/// contraction and the naive sum differ only in summation order, so
/// agreement to 1e-12 of max|field| is a rounding bound.
#[test]
fn series_grid_matches_naive_and_point_graded() {
    let s = moderate_series(7, CoefficientReading::GramProjection);
    let graded = |lo: f64, hi: f64, g: usize| -> Vec<f64> {
        (0..g)
            .map(|i| {
                lo + (hi - lo)
                    * 0.5
                    * (1.0 - (std::f64::consts::PI * i as f64 / (g - 1) as f64).cos())
            })
            .collect()
    };
    let (xs, ys, zs) = (graded(-H, H, 9), graded(0.0, W, 6), graded(0.0, L, 5));
    for q in SeriesQuantity::ALL {
        let fast = s.grid(&xs, &ys, &zs, q).unwrap();
        let naive = s.grid_naive(&xs, &ys, &zs, q).unwrap();
        let max = naive.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(max > 0.0, "{}: field is not identically zero", q.name());
        let diff = (&fast - &naive).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(diff <= 1e-12 * max, "{}: {diff:e} vs max {max:e}", q.name());
        for (i, j, l) in [(0, 0, 0), (4, 2, 3), (8, 5, 4), (3, 1, 2)] {
            let v = s.point(xs[i], ys[j], zs[l]).unwrap();
            let want = match q {
                SeriesQuantity::Value => v.value,
                SeriesQuantity::Dx => v.grad[0],
                SeriesQuantity::Dy => v.grad[1],
                SeriesQuantity::Dz => v.grad[2],
                SeriesQuantity::Laplacian => v.laplacian,
                SeriesQuantity::DxLaplacian => v.grad_laplacian[0],
                SeriesQuantity::DyLaplacian => v.grad_laplacian[1],
                SeriesQuantity::DzLaplacian => v.grad_laplacian[2],
                SeriesQuantity::Source => v.source,
                SeriesQuantity::SourceLaplacian => v.source_laplacian,
            };
            // grid ∇² uses −|k|² weights, point sums the partials: 1e-12 of max is rounding
            assert!(
                (fast[[i, j, l]] - want).abs() <= 1e-12 * max,
                "{} at {i},{j},{l}",
                q.name()
            );
        }
    }
    let lap = s.grid(&xs, &ys, &zs, SeriesQuantity::Laplacian).unwrap();
    let parts = s.grid_partial(&xs, &ys, &zs, [2, 0, 0]).unwrap()
        + s.grid_partial(&xs, &ys, &zs, [0, 2, 0]).unwrap()
        + s.grid_partial(&xs, &ys, &zs, [0, 0, 2]).unwrap();
    let max = lap.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((&lap - &parts).iter().all(|d| d.abs() <= 1e-12 * max));
}

/// Table 1 values (h·√K̂ ≈ 5.2e3, K̂ ≈ 3.4e15) with N = 64: everything
/// finite, and a_mnp ≈ c_mnp because k² ≤ 1.3e12 ≪ K̂.
#[test]
fn series_table1_n64_finite() {
    let mut p = Params {
        harmonics: 64,
        ..Params::default()
    };
    (p.upsilon, p.gamma) = test_constants();
    let d = p.derived().unwrap();
    for reading in CoefficientReading::ALL {
        let c = Coefficients::new(&p, &d, reading, PsiReading::Printed).unwrap();
        let ratio_min = c
            .a()
            .iter()
            .zip(c.c().iter())
            .filter(|(_, c)| **c != 0.0)
            .map(|(a, c)| a / c)
            .fold(f64::INFINITY, f64::min);
        assert!(ratio_min > 0.999 && ratio_min <= 1.0, "a/c min {ratio_min}");
        let s = U2Series::new(c);
        let xs: Vec<f64> = (0..9).map(|i| -p.h + 2.0 * p.h * i as f64 / 8.0).collect();
        let ys = [0.0, 0.3 * p.w, p.w];
        let zs = [0.0, 0.5 * p.l, p.l];
        for q in SeriesQuantity::ALL {
            let g = s.grid(&xs, &ys, &zs, q).unwrap();
            assert!(
                g.iter().all(|v| v.is_finite()),
                "{} {}",
                reading.name(),
                q.name()
            );
        }
        let v = s.point(0.5 * p.h, 0.3 * p.w, 0.7 * p.l).unwrap();
        assert!(
            v.grad_laplacian
                .iter()
                .chain(&v.grad)
                .all(|x| x.is_finite())
                && v.value != 0.0
        );
    }
}

#[test]
fn series_rejects_bad_input_with_names() {
    let s = moderate_series(3, CoefficientReading::Eq27);
    let e = s.point(f64::NAN, 0.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("point[0]") && e.contains("finite"), "{e}");
    let e = s
        .grid(&[0.0], &[0.0, f64::INFINITY], &[0.0], SeriesQuantity::Value)
        .unwrap_err()
        .to_string();
    assert!(e.contains("ys[1]"), "{e}");
    let psi = test_psi(PsiReading::Printed);
    for (n, kh, key) in [
        (0, 1.0, "harmonics"),
        (3, -1.0, "K_hat"),
        (513, 1.0, "harmonics"),
    ] {
        let e = Coefficients::from_psi(H, W, L, n, kh, &psi, CoefficientReading::Eq27)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{e}");
    }
}
