//! Claims about the triple sine series \[paper Eqs (22), (27)–(29)\].

use ndarray::linalg::general_mat_mul;
use ndarray::{Array1, Array2, Array3, Axis};
use rayon::prelude::*;

use super::{Claim, LedgerInputs, IDENTITY_TOL};
use crate::error::{Error, Result};
use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::Psi;
use ipmc3d::params::Params;
use ipmc3d::quadrature::Rule;

/// One axis of the tensor quadrature: the basis table X\[i, m\] at the
/// nodes, the weights and the nodes.
struct AxisQuad {
    table: Array2<f64>,
    rule: Rule,
}

impl AxisQuad {
    fn new(basis: &SineBasis, rule: Rule) -> Self {
        AxisQuad {
            table: basis.table(&rule.nodes, 0),
            rule,
        }
    }

    /// The quadrature Gram matrix Q\[m, m'\] = Σ_i w_i X\[i, m\] X\[i, m'\].
    fn gram(&self) -> Array2<f64> {
        let mut wx = self.table.clone();
        for (mut row, w) in wx.axis_iter_mut(Axis(0)).zip(&self.rule.weights) {
            row *= *w;
        }
        self.table.t().dot(&wx)
    }

    /// u\[m\] = Σ_i w_i X\[i, m\] s_i^power.
    fn moments(&self, power: u8) -> Array1<f64> {
        let ws: Array1<f64> = self
            .rule
            .nodes
            .iter()
            .zip(&self.rule.weights)
            .map(|(s, w)| w * s.powi(power as i32))
            .collect();
        self.table.t().dot(&ws)
    }

    /// Σ_i w_i s_i^power.
    fn monomial(&self, power: u8) -> f64 {
        self.rule
            .nodes
            .iter()
            .zip(&self.rule.weights)
            .map(|(s, w)| w * s.powi(power as i32))
            .sum()
    }
}

/// ‖S_N − target‖_L2 / ‖target‖_L2 over the box, S_N the truncated source
/// of `psi` with N harmonics, by tensor Gauss quadrature (16 points on
/// max(N/4, 2) panels per axis).
///
/// S_N = Σ c_mnp X_m Y_n Z_p and the target (a polynomial) are both
/// separable, so the quadrature of (S_N − target)² = S_N² − 2 S_N·target +
/// target² is a contraction of 1D sums, never a G³ grid:
///
/// ```text
/// Σ w S_N²       = Σ c_mnp c_m'n'p' Qx[m,m'] Qy[n,n'] Qz[p,p']   O(N⁴ + N²G)
/// Σ w S_N·target = Σ_t coef_t Σ c_mnp ux_t[m] uy_t[n] uz_t[p]    O(N³) per term
/// Σ w target²    = Σ_t Σ_t' coef_t coef_t' Π_axes Σ w s^(p_t + p_t')
/// ```
///
/// with Q the quadrature Gram matrices and u the quadrature moments. Same
/// nodes and weights as the point-wise sum it replaces (issue 15): the
/// default ledger (N = 8, 16) agrees with it to rounding; memory is three
/// N³ arrays (the coefficients, and two contraction temporaries), time
/// O(N⁴), instead of (8N)³ points.
pub fn source_error(
    p: &Params,
    psi: &Psi,
    target: &Psi,
    n: usize,
    reading: CoefficientReading,
) -> Result<f64> {
    let d = p.derived()?;
    let coef = Coefficients::from_psi(p.h, p.w, p.l, n, d.k_hat, psi, reading)?;
    let panels = (n / 4).max(2);
    let [bx, by, bz] = coef.bases();
    let q = [
        AxisQuad::new(bx, Rule::composite(-p.h, p.h, panels, 16)),
        AxisQuad::new(by, Rule::composite(0.0, p.w, panels, 16)),
        AxisQuad::new(bz, Rule::composite(0.0, p.l, panels, 16)),
    ];
    let c = coef.c();
    let ss = quadratic_form(c, [&q[0].gram(), &q[1].gram(), &q[2].gram()])?;
    let mut st = 0.0;
    for t in target.terms() {
        let u = [q[0].moments(t.px), q[1].moments(t.py), q[2].moments(t.pz)];
        st += t.coef * trilinear_form(c, &u);
    }
    let mut tt = 0.0;
    for a in target.terms() {
        for b in target.terms() {
            tt += a.coef
                * b.coef
                * q[0].monomial(a.px + b.px)
                * q[1].monomial(a.py + b.py)
                * q[2].monomial(a.pz + b.pz);
        }
    }
    // Rounding can leave a tiny negative where S_N = target.
    let num = (ss - 2.0 * st + tt).max(0.0);
    let den = tt;
    Ok(if den > 0.0 {
        (num / den).sqrt()
    } else {
        num.sqrt()
    })
}

/// Σ c\[m,n,p\] c\[m',n',p'\] Qx\[m,m'\] Qy\[n,n'\] Qz\[p,p'\] (Q symmetric):
/// T_m = Qy·c_m·Qz per slab, then ⟨c, Qx ×₁ T⟩.
fn quadratic_form(c: &Array3<f64>, q: [&Array2<f64>; 3]) -> Result<f64> {
    let n = c.dim().0;
    let mut t = Array3::<f64>::zeros((n, n, n));
    t.axis_iter_mut(Axis(0))
        .into_par_iter()
        .zip(c.axis_iter(Axis(0)).into_par_iter())
        .for_each(|(mut o, s)| {
            let ys = q[1].dot(&s);
            general_mat_mul(1.0, &ys, q[2], 0.0, &mut o);
        });
    let t2 = t
        .into_shape_with_order((n, n * n))
        .map_err(|e| Error::invalid("series contraction", e, "a standard-layout array"))?;
    let v = q[0].dot(&t2);
    let c2 = c
        .view()
        .into_shape_with_order((n, n * n))
        .map_err(|e| Error::invalid("series contraction", e, "a standard-layout array"))?;
    Ok(c2.iter().zip(v.iter()).map(|(a, b)| a * b).sum())
}

/// Σ c\[m,n,p\] u0\[m\] u1\[n\] u2\[p\].
fn trilinear_form(c: &Array3<f64>, u: &[Array1<f64>; 3]) -> f64 {
    c.outer_iter()
        .zip(&u[0])
        .map(|(s, um)| um * u[1].dot(&s.dot(&u[2])))
        .sum()
}

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let n = p.harmonics;
    let mut out = Vec::new();
    let g = gram_matrix(&SineBasis::x(p.h, n.max(2)));
    out.push(Claim::measured(
        "eq22_x_basis_orthogonal",
        "22, 27",
        "the basis sin((m+1)πx/2h) of Eq (22) is orthogonal on [−h, h], as the normalisation 8/(2hWL) of Eq (27) assumes",
        max_off_diagonal_ratio(&g),
        IDENTITY_TOL,
        format!("max |G_jk|/√(G_jj G_kk), j ≠ k, of the x Gram matrix, N = {}: non-zero for j, k of different parity", n.max(2)),
    ));

    let psi = Psi::from_constants(&p.upsilon, &p.gamma, inp.options.psi);
    let (odd, even) = (psi.odd_in_x(), psi.even_in_x());
    let nonzero = |q: &Psi| q.terms().iter().any(|t| t.coef != 0.0);
    if nonzero(&even) {
        out.push(Claim::measured(
            "eq22_even_part_of_psi",
            "22, 29",
            "U2 of Eq (22) can represent Ψ of Eq (29)",
            source_error(p, &even, &even, n, CoefficientReading::Eq27)?,
            0.05,
            "‖S_N − Ψ_even‖/‖Ψ_even‖: every X_m is odd in x, so the even-in-x terms of Ψ (Υ2y, Υ3z, Υ6yz, Υ8, γ1x², γ2y²) project to exactly 0",
        ));
    }
    if nonzero(&odd) {
        for reading in CoefficientReading::ODD_X_BASIS {
            let e1 = source_error(p, &psi, &odd, n, reading)?;
            let e2 = source_error(p, &psi, &odd, 2 * n, reading)?;
            out.push(Claim::measured(
                &format!("eq27_source_converges_{}", reading.name()),
                "22, 27, 28",
                "with a_mnp of Eq (27), ∇²U2 − K̂U2 = −K̂Ψ: the truncated source S_N converges to (the odd part of) Ψ",
                e2 / e1,
                0.9,
                format!(
                    "convergence factor ‖S_2N − Ψ_odd‖/‖S_N − Ψ_odd‖ with N = {n}: errors {e1:.3e} → {e2:.3e} (Eq 27 as printed normalises a frame of two orthogonal bases by one norm and converges to 2Ψ_odd)"
                ),
            ));
        }
    }

    // The corrected x-basis (model::basis, `complete_sine`): orthogonal, and
    // S_N → Ψ itself at the N^(−1/2) rate of sine series.
    let gc = gram_matrix(&SineBasis::x_complete(p.h, n.max(2)));
    out.push(Claim::measured(
        "corrected_x_basis_orthogonal",
        "22, 27",
        "the corrected x-basis sin((m+1)π(x + h)/2h) is orthogonal on [−h, h] with the norm h that the normalisation 8/(2hWL) of Eq (27) assumes",
        max_off_diagonal_ratio(&gc),
        IDENTITY_TOL,
        format!("max |G_jk|/√(G_jj G_kk), j ≠ k, N = {}; G_jj = {:.6e} = h", n.max(2), gc[(0, 0)]),
    ));
    if nonzero(&psi) {
        let r = CoefficientReading::CompleteSine;
        let (e1, e2) = (
            source_error(p, &psi, &psi, n, r)?,
            source_error(p, &psi, &psi, 2 * n, r)?,
        );
        out.push(Claim::measured(
            "corrected_series_converges_to_psi",
            "22, 27, 28, 29",
            "with the corrected x-basis and a_mnp of Eq (27) as printed, the truncated source S_N converges to Ψ itself (both parities)",
            e2 / e1,
            0.9,
            format!(
                "convergence factor ‖S_2N − Ψ‖/‖S_N − Ψ‖ with N = {n}: errors {e1:.3e} → {e2:.3e}; 2^(−1/2) = 0.707 is the N^(−1/2) rate of sine series of a Ψ that does not vanish on the faces"
            ),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipmc3d::model::series::{SeriesQuantity, U2Series};

    /// The point-wise quadrature the separable form replaced (issue 15).
    fn source_error_pointwise(p: &Params, psi: &Psi, target: &Psi, n: usize) -> f64 {
        let d = p.derived().unwrap();
        let coef = Coefficients::from_psi(p.h, p.w, p.l, n, d.k_hat, psi, CoefficientReading::Eq27)
            .unwrap();
        let panels = (n / 4).max(2);
        let (rx, ry, rz) = (
            Rule::composite(-p.h, p.h, panels, 16),
            Rule::composite(0.0, p.w, panels, 16),
            Rule::composite(0.0, p.l, panels, 16),
        );
        let s = U2Series::new(coef)
            .grid(&rx.nodes, &ry.nodes, &rz.nodes, SeriesQuantity::Source)
            .unwrap();
        let (mut num, mut den) = (0.0, 0.0);
        for ((i, j, k), sv) in s.indexed_iter() {
            let w = rx.weights[i] * ry.weights[j] * rz.weights[k];
            let t = target.value(rx.nodes[i], ry.nodes[j], rz.nodes[k]);
            num += w * (sv - t) * (sv - t);
            den += w * t * t;
        }
        (num / den).sqrt()
    }

    #[test]
    fn source_error_separable_matches_pointwise_full_psi() {
        let p = Params {
            upsilon: [1e3, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 1.0],
            gamma: [1e4, 2e3, 3e3],
            ..Params::default()
        };
        let psi = Psi::from_constants(
            &p.upsilon,
            &p.gamma,
            ipmc3d::model::potential::ModelOptions::default().psi,
        );
        for target in [psi.clone(), psi.odd_in_x(), psi.even_in_x()] {
            for n in [2, 5, 8] {
                let fast = source_error(&p, &psi, &target, n, CoefficientReading::Eq27).unwrap();
                let slow = source_error_pointwise(&p, &psi, &target, n);
                assert!(
                    (fast - slow).abs() <= 1e-12 * slow.abs(),
                    "N = {n}: {fast} vs {slow}"
                );
            }
        }
    }
}
