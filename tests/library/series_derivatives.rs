//! Do the derivatives of U2 that Eqs (41)–(45) need converge with N at the
//! paper's own values? [paper Eqs (22), (27), (43)–(45)]
//!
//! At Table 1, K̂ = a² ≈ 3.4e15 1/m² dwarfs every k² the series can afford
//! (k² ≤ 1.3e12 at N = 64), so a_mnp ≈ c_mnp and U2 ≈ S_N, the projection of
//! Ψ. The interior limit of the true Helmholtz solution is U2 ≈ Ψ_odd with
//! ∇²U2 ≈ ∇²Ψ_odd = γ3·x and ∂x∇²U2 ≈ γ3 (printed Eq 29). But Ψ_odd does not
//! vanish on the faces y = 0, W and z = 0, L, so the sine coefficients decay
//! only like 1/n and the differentiated series Σ c k² Ξ grows with N: the
//! derivatives converge only once k_N ≫ √K̂, i.e. N ≫ W√K̂/π ≈ 1.1e5 (y) and
//! L√K̂/π ≈ 5.2e5 (z) harmonics. For every affordable N they are dominated by
//! truncation, and Eqs (43)–(45) with them.

use crate::series_common;

use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::Params;
use series_common::{test_constants, test_psi};

/// RMS over an interior 16³ grid (10 %–90 % of each axis, away from the
/// faces) of the relative errors of U2, ∇²U2 and ∂x∇²U2 against the
/// interior limit, Gram reading, Table 1. Seen:
///   N:           16       32       64       128
///   U2:          6.7e-2   5.9e-2   2.2e-2   1.3e-2    (converges, ~1/N)
///   ∇²U2:        4.3e2    1.2e3    1.8e3    4.3e3     (grows ~N)
///   ∂x∇²U2:      4.3e2    1.2e3    1.8e3    4.3e3
/// (Eq 27 as printed: U2 error ≈ 1 (it tends to 2Ψ_odd), ∇²U2 error 1e6–1e7.)
#[test]
fn series_derivatives_grow_with_n_table1_interior() {
    let mut p = Params::default();
    (p.upsilon, p.gamma) = test_constants();
    let g3 = p.gamma[2];
    let interior = |lo: f64, hi: f64| -> Vec<f64> {
        (0..16)
            .map(|i| lo + (hi - lo) * (0.1 + 0.8 * i as f64 / 15.0))
            .collect()
    };
    let (xs, ys, zs) = (interior(-p.h, p.h), interior(0.0, p.w), interior(0.0, p.l));
    let psi_odd = test_psi(PsiReading::Printed).odd_in_x();
    let ns = [16usize, 32, 64, 128];
    let (mut val, mut lap, mut dxlap) = (vec![], vec![], vec![]);
    for n in ns {
        p.harmonics = n;
        let d = p.derived().unwrap();
        let c = Coefficients::new(
            &p,
            &d,
            CoefficientReading::GramProjection,
            PsiReading::Printed,
        );
        let s = U2Series::new(c.unwrap());
        let u = s.grid(&xs, &ys, &zs, SeriesQuantity::Value).unwrap();
        let l = s.grid(&xs, &ys, &zs, SeriesQuantity::Laplacian).unwrap();
        let gl = s.grid(&xs, &ys, &zs, SeriesQuantity::DxLaplacian).unwrap();
        let (mut e, mut f, mut el, mut fl, mut eg) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for ((i, j, k), v) in u.indexed_iter() {
            let want = psi_odd.value(xs[i], ys[j], zs[k]);
            e += (v - want).powi(2);
            f += want * want;
            el += (l[[i, j, k]] - g3 * xs[i]).powi(2); // ∇²Ψ_odd = γ3 x
            fl += (g3 * xs[i]).powi(2);
            eg += (gl[[i, j, k]] - g3).powi(2); // ∂x∇²Ψ_odd = γ3
        }
        val.push((e / f).sqrt());
        lap.push((el / fl).sqrt());
        dxlap.push((eg / (u.len() as f64 * g3 * g3)).sqrt());
    }
    let msg = format!("U2 {val:?}; lap {lap:?}; dxlap {dxlap:?}");
    assert!(
        val.windows(2).all(|w| w[1] < w[0]) && val[3] < 0.02,
        "{msg}"
    );
    // the derivatives: wrong by > 100× at every N and worse at N = 128 than at N = 16
    assert!(lap.iter().chain(&dxlap).all(|e| *e > 100.0), "{msg}");
    assert!(lap[3] > 3.0 * lap[0] && dxlap[3] > 3.0 * dxlap[0], "{msg}");
}
