//! What S_N = Σ c_mnp Ξ converges to, under both readings of Eq (27)
//! [paper Eq (22), (27)–(29)]. Feeds the paper-claims ledger.
//!
//! Findings (numbers from these tests):
//! - every X_m is odd in x, so the even-in-x part of Ψ projects to exactly 0;
//! - Eq (27) as printed normalises by the diagonal 1/h of a non-orthogonal
//!   basis: the odd j and the even j of sin(jπx/(2h)) are each a complete
//!   orthogonal basis of the odd functions on [−h, h] with norm² h, so the
//!   printed S_N counts Ψ_odd twice: S_N → 2Ψ_odd, ‖S_N − Ψ_odd‖/‖Ψ_odd‖ → 1;
//! - the Gram projection converges to Ψ_odd: in x super-algebraically to a
//!   ≈ 1e-8 floor (the frame's ill-conditioning [Adcock2014]), in 3D at the
//!   N^(-1/2) rate that the y and z sine series of non-vanishing polynomials
//!   allow.

use crate::series_common;

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::model::basis::SineBasis;
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients, GramSolve};
use ipmc3d::model::psi::{Psi, PsiReading};
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use series_common::*;

/// ‖Σ c_m X_m − t·x‖ / ‖t·x‖ on [−h, h] by 400 panels × 20 Gauss points
/// (resolves k ≤ 128π/(2h) with > 4 points per wavelength per panel order:
/// quadrature error far below the 1e-9 errors measured).
fn x_error(c: &Coefficients, t: f64) -> f64 {
    let cx = c.x_projection(1).unwrap();
    let b = SineBasis::x(H, c.harmonics());
    let e2 = integrate(
        |x| {
            let s: f64 = cx
                .iter()
                .enumerate()
                .map(|(j, cj)| cj * b.derivative(j, x, 0))
                .sum();
            (s - t * x).powi(2)
        },
        -H,
        H,
        400,
        20,
    );
    (e2 / (t * t * 2.0 * H.powi(3) / 3.0)).sqrt()
}

/// ‖S_N − t·Ψ_odd‖ / ‖t·Ψ_odd‖ in 3D. Every odd-in-x term of Eq (29) is
/// x·g(y, z), and the y, z coefficients are the orthogonal projection P in
/// both readings, so S_N = (A x)⊗(P g) and exactly
/// ‖S_N − tΨ_odd‖² = ‖Ax − t x‖²‖Pg‖² + t²‖x‖²(‖g‖² − ‖Pg‖²).
fn error_3d(c: &Coefficients, psi: &Psi, t: f64) -> f64 {
    let odd = psi.odd_in_x();
    assert!(odd.terms().iter().all(|m| m.px == 1));
    let n = c.harmonics();
    let (by, bz) = (SineBasis::y(W, n), SineBasis::z(L, n));
    let mut pg2 = 0.0;
    for q in 0..n {
        for p in 0..n {
            let c_np: f64 = odd
                .terms()
                .iter()
                .map(|m| {
                    m.coef * 2.0 / W * by.moment(q, m.py).unwrap() * 2.0 / L
                        * bz.moment(p, m.pz).unwrap()
                })
                .sum();
            pg2 += c_np * c_np * 0.25 * W * L;
        }
    }
    let mut g2 = 0.0;
    for a in odd.terms() {
        for b in odd.terms() {
            g2 += a.coef
                * b.coef
                * by.monomial_integral((a.py + b.py) as u32)
                * bz.monomial_integral((a.pz + b.pz) as u32);
        }
    }
    let x2 = 2.0 * H.powi(3) / 3.0;
    let ex = x_error(c, t) * t; // ‖Ax − t x‖/‖x‖
    ((ex * ex * x2 * pg2 + t * t * x2 * (g2 - pg2)) / (t * t * x2 * g2)).sqrt()
}

fn rate(e: &[f64], n: &[usize]) -> Vec<f64> {
    let n: Vec<f64> = n.iter().map(|&n| n as f64).collect();
    ConvergenceTable::from_column("n", "error", RateFormula::CountRatio, &n, e)
        .unwrap()
        .orders(0)
}

/// Exact zeros (the even moments are exact zeros, see series_integrals).
#[test]
fn projection_even_part_of_psi_is_zero_both_readings() {
    for reading in CoefficientReading::ODD_X_BASIS {
        for psi_reading in PsiReading::ALL {
            let psi = test_psi(psi_reading);
            assert!(psi.even_in_x().terms().len() >= 6); // Υ2, Υ3, Υ6, Υ8, γ1, γ2 (and γ3 when symmetric)
            let even = moderate(16, &psi.even_in_x(), reading);
            assert!(
                even.c().iter().chain(even.a().iter()).all(|v| *v == 0.0),
                "{}",
                reading.name()
            );
            let (full, odd) = (
                moderate(16, &psi, reading),
                moderate(16, &psi.odd_in_x(), reading),
            );
            assert_eq!(full.c(), odd.c());
            // and Ψ_even itself is far from zero: U2 cannot represent it
            let [x, y, z] = [0.3 * H, 0.4 * W, 0.6 * L];
            let (even_v, odd_v) = (
                psi.even_in_x().value(x, y, z),
                psi.odd_in_x().value(x, y, z),
            );
            assert!(even_v.abs() > 0.1 * odd_v.abs(), "{even_v} vs {odd_v}");
        }
    }
    // under the symmetric reading the γ3 term is even in x and invisible to U2
    let g3 = Psi::from_constants(&[0.0; 8], &[0.0, 0.0, 1.0], PsiReading::SymmetricGamma3);
    assert!(moderate(8, &g3, CoefficientReading::Eq27)
        .c()
        .iter()
        .all(|v| *v == 0.0));
    let g3p = Psi::from_constants(&[0.0; 8], &[0.0, 0.0, 1.0], PsiReading::Printed);
    assert!(moderate(8, &g3p, CoefficientReading::Eq27)
        .c()
        .iter()
        .any(|v| *v != 0.0));
}

/// 1D, Ψ = x. Seen (relative L² errors):
///   N:            2        4        8        16       32       64       128
///   Eq27 vs x:    0.849    0.891    0.935    0.965    0.982    0.991    0.995   (→ 1)
///   Eq27 vs 2x:                              0.136    0.0967   0.0686   0.0486  (rates 0.49, 0.50, 0.50)
///   Gram vs x:    1.7e-2   3.8e-4   2.4e-7   3.9e-9   6.5e-9   7.3e-9   7.2e-9  (floor ~1e-8)
#[test]
fn projection_x_eq27_doubles_gram_converges() {
    let psi = psi_x();
    let ns = [16usize, 32, 64, 128];
    let (mut to_x, mut to_2x) = (vec![], vec![]);
    for n in ns {
        let c = moderate(n, &psi, CoefficientReading::Eq27);
        to_x.push(x_error(&c, 1.0));
        to_2x.push(x_error(&c, 2.0));
    }
    assert!(
        to_x.windows(2).all(|w| w[1] > w[0]) && to_x[3] > 0.99,
        "{to_x:?}"
    );
    assert!(to_2x.windows(2).all(|w| w[1] < w[0]), "{to_2x:?}");
    let r = rate(&to_2x, &ns);
    // declared 0.5: the even-j (half-wave) family sees x(h) = h ≠ 0, coefficients ~ 1/j
    assert!((r[2] - 0.5).abs() <= 0.1, "rates {r:?}");

    let gram: Vec<f64> = [2usize, 4, 8]
        .iter()
        .map(|&n| x_error(&moderate(n, &psi, CoefficientReading::GramProjection), 1.0))
        .collect();
    let r = rate(&gram, &[2, 4, 8]);
    // super-algebraic: the local rate itself grows (seen 5.5, 10.6)
    assert!(
        r[0] > 4.0 && r[1] > 1.5 * r[0],
        "rates {r:?} errors {gram:?}"
    );
    for n in [12usize, 16, 32, 64, 128] {
        let e = x_error(&moderate(n, &psi, CoefficientReading::GramProjection), 1.0);
        assert!(e < 1e-7, "N {n}: {e:e}");
    }
}

/// 3D, full Ψ (printed reading), relative L² errors. Seen:
///   N:              8       16      32      64
///   Gram vs Ψ_odd:  0.370   0.266   0.190   0.135   (rates 0.474, 0.487, 0.494)
///   Eq27 vs Ψ_odd:  0.944   0.967   0.982   0.991   (→ 1: no convergence)
///   Eq27 vs 2Ψ_odd: 0.410   0.296   0.212   0.151   (rates 0.466, 0.483, 0.491)
/// Declared order 0.5: the y, z sine series of y^j, z^k (not zero at y = W,
/// z = 0, L) have coefficients ~ 1/n, so the L² tail is ~ N^(-1/2).
#[test]
fn projection_3d_error_vs_harmonics_both_readings() {
    let psi = test_psi(PsiReading::Printed);
    let ns = [8usize, 16, 32, 64];
    let mut gram = vec![];
    let mut eq27 = vec![];
    let mut eq27_2 = vec![];
    for n in ns {
        gram.push(error_3d(
            &moderate(n, &psi, CoefficientReading::GramProjection),
            &psi,
            1.0,
        ));
        let c = moderate(n, &psi, CoefficientReading::Eq27);
        eq27.push(error_3d(&c, &psi, 1.0));
        eq27_2.push(error_3d(&c, &psi, 2.0));
    }
    let (rg, r2) = (rate(&gram, &ns), rate(&eq27_2, &ns));
    let msg =
        format!("gram {gram:?} rates {rg:?}; eq27 {eq27:?}; eq27 vs 2Ψ {eq27_2:?} rates {r2:?}");
    assert!(gram.windows(2).all(|w| w[1] < w[0]), "{msg}");
    assert!((rg[2] - 0.5).abs() <= 0.1, "{msg}");
    assert!(eq27.iter().all(|e| *e > 0.9) && eq27[3] > eq27[0], "{msg}");
    assert!(
        eq27_2.windows(2).all(|w| w[1] < w[0]) && (r2[2] - 0.5).abs() <= 0.1,
        "{msg}"
    );
}

/// The exact decomposition used above against direct 3D Gauss quadrature of
/// (S_N − Ψ_odd)² with S_N from the grid evaluator on Gauss nodes, N = 4:
/// both are exact up to quadrature/rounding, so 1e-10 relative.
#[test]
fn projection_3d_error_decomposition_matches_quadrature() {
    let psi = test_psi(PsiReading::Printed);
    let odd = psi.odd_in_x();
    for reading in CoefficientReading::ODD_X_BASIS {
        let c = moderate(4, &psi, reading);
        let want = error_3d(&c, &psi, 1.0);
        let s = U2Series::new(c);
        let (xs, wx) = composite_rule(-H, H, 6, 10);
        let (ys, wy) = composite_rule(0.0, W, 6, 10);
        let (zs, wz) = composite_rule(0.0, L, 6, 10);
        let sn = s.grid(&xs, &ys, &zs, SeriesQuantity::Source).unwrap();
        let (mut e2, mut f2) = (0.0, 0.0);
        for ((i, j, l), v) in sn.indexed_iter() {
            let w = wx[i] * wy[j] * wz[l];
            let f = odd.value(xs[i], ys[j], zs[l]);
            e2 += w * (v - f).powi(2);
            f2 += w * f * f;
        }
        let got = (e2 / f2).sqrt();
        assert!(
            (got - want).abs() < 1e-10 * want,
            "{}: quad {got:e} vs {want:e}",
            reading.name()
        );
    }
}

/// The solve path and the condition numbers it reports. Seen: cond(G) =
/// 12.2 (N=2), 4.08e3 (N=4), 1.79e9 (N=8), ≥ 1/ε from N = 12 on: roughly
/// e^{2.6N}, the exponential ill-conditioning of a Fourier-extension frame.
#[test]
fn projection_gram_condition_and_solve_path() {
    let psi = psi_x();
    let c4 = moderate(4, &psi, CoefficientReading::GramProjection);
    assert_eq!(c4.gram_solve(), GramSolve::Cholesky);
    assert!(
        (c4.gram_condition() / 4.0849e3 - 1.0).abs() < 1e-3,
        "{}",
        c4.gram_condition()
    );
    let c8 = moderate(8, &psi, CoefficientReading::GramProjection);
    assert_eq!(c8.gram_solve(), GramSolve::Cholesky);
    assert!(
        (c8.gram_condition() / 1.7925e9 - 1.0).abs() < 1e-2,
        "{}",
        c8.gram_condition()
    );
    let c64 = moderate(64, &psi, CoefficientReading::GramProjection);
    match c64.gram_solve() {
        GramSolve::TruncatedEigen { kept } => assert!(kept > 20 && kept < 64, "kept {kept}"),
        other => panic!("expected a truncated solve, got {other:?}"),
    }
    assert_eq!(
        moderate(64, &psi, CoefficientReading::Eq27).gram_solve(),
        GramSolve::Diagonal
    );
}
