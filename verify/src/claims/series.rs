//! Claims about the triple sine series \[paper Eqs (22), (27)–(29)\].

use super::{Claim, LedgerInputs, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::params::Params;
use ipmc3d::quadrature::Rule;

/// ‖S_N − target‖_L2 / ‖target‖_L2 over the box, S_N the truncated source
/// of `psi` with N harmonics, by tensor Gauss quadrature.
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
    let (rx, ry, rz) = (
        Rule::composite(-p.h, p.h, panels, 16),
        Rule::composite(0.0, p.w, panels, 16),
        Rule::composite(0.0, p.l, panels, 16),
    );
    let s = U2Series::new(coef).grid(&rx.nodes, &ry.nodes, &rz.nodes, SeriesQuantity::Source)?;
    let (mut num, mut den) = (0.0, 0.0);
    for ((i, j, k), sv) in s.indexed_iter() {
        let w = rx.weights[i] * ry.weights[j] * rz.weights[k];
        let t = target.value(rx.nodes[i], ry.nodes[j], rz.nodes[k]);
        num += w * (sv - t) * (sv - t);
        den += w * t * t;
    }
    Ok(if den > 0.0 {
        (num / den).sqrt()
    } else {
        num.sqrt()
    })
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
        for reading in CoefficientReading::ALL {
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
    Ok(out)
}
