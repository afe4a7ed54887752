//! Claims about the triple sine series \[paper Eqs (22), (27)–(29)\].

use ndarray::linalg::general_mat_mul;
use ndarray::{Array1, Array2, Array3, Axis};
use rayon::prelude::*;

use super::decl::{
    pin, ClaimDecl,
    Judgement::{HoldsIf, InScope},
    Outcome, Topic,
};
use super::{LedgerInputs, Verdict, IDENTITY_TOL};
use crate::error::{Error, Result};
use ipmc3d::model::basis::{gram_matrix, max_off_diagonal_ratio, SineBasis};
use ipmc3d::model::coefficients::{CoefficientReading, Coefficients};
use ipmc3d::model::psi::{Monomial, Psi};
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
/// nodes and weights as the point-wise sum over the (8N)³ grid: the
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

/// What the series claims share: the parameters and Ψ with its two parities.
pub(super) struct Ctx {
    p: Params,
    psi: Psi,
    odd: Psi,
    even: Psi,
}

fn context(inp: &LedgerInputs) -> Result<Ctx> {
    let p = &inp.params;
    let psi = Psi::from_constants(&p.upsilon, &p.gamma, inp.options.psi);
    Ok(Ctx {
        p: p.clone(),
        odd: psi.odd_in_x(),
        even: psi.even_in_x(),
        psi,
    })
}

/// Whether `q` has a non-zero term.
fn nonzero(q: &Psi) -> bool {
    q.terms().iter().any(|t| t.coef != 0.0)
}

const SOURCE_CONVERGES: &str = "with a_mnp of Eq (27), ∇²U2 − K̂U2 = −K̂Ψ: the truncated source S_N converges to (the odd part of) Ψ";
const N_TO_INF: &str = "N → ∞ (measured as the convergence factor N → 2N)";

pub(super) const TOPIC: Topic<Ctx> = Topic {
    name: "series",
    context,
    claims: &[
        ClaimDecl {
            id: "eq22_x_basis_orthogonal",
            equations: "22, 27",
            statement: "the basis sin((m+1)πx/2h) of Eq (22) is orthogonal on [−h, h], as the normalisation 8/(2hWL) of Eq (27) assumes",
            paper: "§II.B, Eqs (22), (27): the normalisation 8/(2hWL) of a_mnp presumes an orthogonal basis",
            regime: "every N (a property of the basis)",
            judgement: InScope,
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::Fails, 0.848826),
            eval: eq22_x_basis_orthogonal,
        },
        ClaimDecl {
            id: "eq22_even_part_of_psi",
            equations: "22, 29",
            statement: "U2 of Eq (22) can represent Ψ of Eq (29)",
            paper: "§II.B, Eqs (22), (27)–(29): U2 with a_mnp of Eq (27) carries the source Ψ of Eq (29)",
            regime: "every N, hence N → ∞ (each projection is exactly 0)",
            judgement: InScope,
            threshold: 0.05,
            pin: pin(Verdict::Fails, 1.0),
            eval: eq22_even_part_of_psi,
        },
        ClaimDecl {
            id: "eq27_source_converges_eq27",
            equations: "22, 27, 28",
            statement: SOURCE_CONVERGES,
            paper: "§II.B, Eq (27): a_mnp as printed",
            regime: N_TO_INF,
            judgement: InScope,
            threshold: 0.9,
            pin: pin(Verdict::Fails, 1.02642),
            eval: |c| source_converges(c, CoefficientReading::Eq27),
        },
        ClaimDecl {
            id: "eq27_source_converges_to_2psi_odd",
            equations: "22, 27, 28",
            statement: "with a_mnp of Eq (27) as printed, the truncated source S_N converges to 2Ψ_odd (the printed normalisation counts the half-interval twice)",
            paper: "§II.B, Eq (27): a_mnp as printed",
            regime: N_TO_INF,
            judgement: HoldsIf("the limit read as 2Ψ_odd, not Ψ: the printed a_mnp converge, to twice the odd-in-x part of Ψ"),
            threshold: 0.9,
            pin: pin(Verdict::HoldsIf, 0.718294),
            eval: source_converges_to_2psi_odd,
        },
        ClaimDecl {
            id: "eq27_source_converges_gram_projection",
            equations: "22, 27, 28",
            statement: SOURCE_CONVERGES,
            paper: "§II.B, Eq (27): a_mnp",
            regime: N_TO_INF,
            judgement: HoldsIf("a_mnp read as the true L² projection in x (the printed normalisation does not converge), to the odd-in-x part of Ψ"),
            threshold: 0.9,
            pin: pin(Verdict::HoldsIf, 0.713004),
            eval: |c| source_converges(c, CoefficientReading::GramProjection),
        },
        ClaimDecl {
            id: "corrected_x_basis_orthogonal",
            equations: "22, 27",
            statement: "the corrected x-basis sin((m+1)π(x + h)/2h) is orthogonal on [−h, h] with the norm h that the normalisation 8/(2hWL) of Eq (27) assumes",
            paper: "§II.B, Eqs (22), (27): a_mnp = (8K̂/(2hWL))∫∫∫ΨΞ/(…) — the normalisation of an orthogonal basis with norms h, W/2, L/2",
            regime: "the corrected x-basis sin((m+1)π(x + h)/2h), any N",
            judgement: HoldsIf("the corrected x-basis of Eq (22): the argument shifted by h (ipmc3d::model::basis::SineBasis::x_complete)"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: corrected_x_basis_orthogonal,
        },
        ClaimDecl {
            id: "corrected_series_converges_to_psi",
            equations: "22, 27, 28, 29",
            statement: "with the corrected x-basis and a_mnp of Eq (27) as printed, the truncated source S_N converges to Ψ itself (both parities)",
            paper: "§II.B, Eqs (22), (27)–(29): U2 is the series whose source is Ψ of Eq (29)",
            regime: "the ledger's Ψ (Υ1 = 1000 V/m, Υ8 = 1 V), N = 8 → 16",
            judgement: HoldsIf("the corrected x-basis of Eq (22) with Eq (27) as printed"),
            threshold: 0.9,
            pin: pin(Verdict::HoldsIf, 0.717581),
            eval: corrected_series_converges_to_psi,
        },
        ClaimDecl {
            id: "corrected_u2_blocking",
            equations: "6, 12, 22, 27",
            statement: "the corrected U2 (K̂ = a², complete x-basis) carries no ion flux through the electrodes x = ±h, the blocking condition of the exact, FD and PNP engines",
            paper: "§II.A–B: the electrodes are metal (no cation crosses them); U2 with a_mnp of Eq (27) carries the source Ψ of Eq (29)",
            regime: "the corrected model in its N → ∞ limit, linearised flux J = (dκe/F)∇(∇²φ − a²φ); the x-free part of the scene's Ψ",
            judgement: HoldsIf("∂ₙΨ = 0 on the electrodes (∂xΨ = 0 at x = ±h): with K̂ = a², ∇²U2 − a²U2 = −a²Ψ makes J = −(σ/F)∇Ψ, σ = F²dC⁻/(RT), so any Ψ with ∂xΨ ≠ 0 there drives a steady ion current through a blocking electrode"),
            threshold: IDENTITY_TOL,
            pin: pin(Verdict::HoldsIf, 0.0),
            eval: corrected_u2_blocking,
        },
    ],
};

fn eq22_x_basis_orthogonal(c: &Ctx) -> Result<Outcome> {
    let n = c.p.harmonics;
    let g = gram_matrix(&SineBasis::x(c.p.h, n.max(2)));
    Ok(Outcome::measured(
        max_off_diagonal_ratio(&g),
        format!("max |G_jk|/√(G_jj G_kk), j ≠ k, of the x Gram matrix, N = {}: non-zero for j, k of different parity", n.max(2)),
    ))
}

fn eq22_even_part_of_psi(c: &Ctx) -> Result<Outcome> {
    if !nonzero(&c.even) {
        return Ok(Outcome::Absent);
    }
    Ok(Outcome::measured(
        source_error(&c.p, &c.even, &c.even, c.p.harmonics, CoefficientReading::Eq27)?,
        "‖S_N − Ψ_even‖/‖Ψ_even‖: every X_m is odd in x, so the even-in-x terms of Ψ (Υ2y, Υ3z, Υ6yz, Υ8, γ1x², γ2y²) project to exactly 0",
    ))
}

/// The convergence factor N → 2N of S_N to Ψ_odd, for one reading of Eq (27).
fn source_converges(c: &Ctx, reading: CoefficientReading) -> Result<Outcome> {
    if !nonzero(&c.odd) {
        return Ok(Outcome::Absent);
    }
    let (p, n) = (&c.p, c.p.harmonics);
    let e1 = source_error(p, &c.psi, &c.odd, n, reading)?;
    let e2 = source_error(p, &c.psi, &c.odd, 2 * n, reading)?;
    Ok(Outcome::measured(
        e2 / e1,
        format!(
            "convergence factor ‖S_2N − Ψ_odd‖/‖S_N − Ψ_odd‖ with N = {n}: errors {e1:.3e} → {e2:.3e} (Eq 27 as printed normalises a frame of two orthogonal bases by one norm and converges to 2Ψ_odd)"
        ),
    ))
}

/// The printed Eq (27) converges too, to 2Ψ_odd: the convergence factor
/// N → 2N against that target.
fn source_converges_to_2psi_odd(c: &Ctx) -> Result<Outcome> {
    if !nonzero(&c.odd) {
        return Ok(Outcome::Absent);
    }
    let (p, n) = (&c.p, c.p.harmonics);
    let twice = Psi::from_terms(
        c.odd
            .terms()
            .iter()
            .map(|t| Monomial {
                coef: 2.0 * t.coef,
                ..*t
            })
            .collect(),
    )?;
    let r = CoefficientReading::Eq27;
    let e1 = source_error(p, &c.psi, &twice, n, r)?;
    let e2 = source_error(p, &c.psi, &twice, 2 * n, r)?;
    Ok(Outcome::measured(
        e2 / e1,
        format!(
            "convergence factor ‖S_2N − 2Ψ_odd‖/‖S_N − 2Ψ_odd‖ with N = {n}: errors {e1:.3e} → {e2:.3e}; the sines sin((m+1)πx/2h) are two complete orthogonal families on [0, h] (odd and even m), each of norm h, so the one-norm coefficients of Eq (27) add the odd part twice; 2^(−1/2) = 0.707 is the N^(−1/2) rate"
        ),
    ))
}

/// ∂xΨ on the electrode faces and |∇Ψ| in the box, at 3 × 3 face points and
/// the 45 sample points.
fn face_flux(p: &Params, psi: &Psi) -> (f64, f64) {
    let grad = |x: f64, y: f64, z: f64| -> [f64; 3] {
        let mut g = [0.0; 3];
        for t in psi.terms() {
            let v = |u: f64, k: u8| if k == 0 { 1.0 } else { u.powi(k as i32) };
            let d = |u: f64, k: u8| if k == 0 { 0.0 } else { k as f64 * v(u, k - 1) };
            g[0] += t.coef * d(x, t.px) * v(y, t.py) * v(z, t.pz);
            g[1] += t.coef * v(x, t.px) * d(y, t.py) * v(z, t.pz);
            g[2] += t.coef * v(x, t.px) * v(y, t.py) * d(z, t.pz);
        }
        g
    };
    let mut face: f64 = 0.0;
    for x in [-p.h, p.h] {
        for y in [0.2 * p.w, 0.5 * p.w, 0.85 * p.w] {
            for z in [0.1 * p.l, 0.5 * p.l, 0.9 * p.l] {
                face = face.max(grad(x, y, z)[0].abs());
            }
        }
    }
    let mut bulk: f64 = 0.0;
    let debye = p.derived().map(|d| d.debye_length()).unwrap_or(0.0);
    for (x, y, z) in super::sample_points(p, debye) {
        let g = grad(x, y, z);
        bulk = bulk.max((g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt());
    }
    (face, bulk)
}

/// The corrected U2's ion flux through the electrodes, J·n = −(σ/F)∂xΨ.
fn corrected_u2_blocking(c: &Ctx) -> Result<Outcome> {
    let p = &c.p;
    let x_free = Psi::from_terms(
        c.psi
            .terms()
            .iter()
            .filter(|t| t.px == 0)
            .copied()
            .collect(),
    )?;
    let (face, bulk) = face_flux(p, &x_free);
    let (face_s, bulk_s) = face_flux(p, &c.psi);
    let sigma = p.faraday * p.faraday * p.d * p.c_minus / (p.gas_constant * p.temperature);
    Ok(Outcome::measured(
        if bulk > 0.0 { face / bulk } else { 0.0 },
        format!(
            "max |∂xΨ| on the faces x = ±h / max |∇Ψ| in the box, for the x-free part of the scene's Ψ: {face:.3e} / {bulk:.3e}. The scene's whole Ψ gives {:.4} ({face_s:.3e} / {bulk_s:.3e} V/m): an ion flux J·n = −(σ/F)∂xΨ = {:.4e} mol/(m²·s), a current density {:.4e} A/m² through each electrode (σ = F²dC⁻/(RT) = {sigma:.4e} S/m), steady in time since λ = 0 — what the blocking exact, FD and PNP solutions forbid",
            if bulk_s > 0.0 { face_s / bulk_s } else { 0.0 },
            -sigma / p.faraday * face_s,
            -sigma * face_s
        ),
    ))
}

/// The corrected x-basis (model::basis, `complete_sine`): orthogonal.
fn corrected_x_basis_orthogonal(c: &Ctx) -> Result<Outcome> {
    let n = c.p.harmonics;
    let gc = gram_matrix(&SineBasis::x_complete(c.p.h, n.max(2)));
    Ok(Outcome::measured(
        max_off_diagonal_ratio(&gc),
        format!(
            "max |G_jk|/√(G_jj G_kk), j ≠ k, N = {}; G_jj = {:.6e} = h",
            n.max(2),
            gc[(0, 0)]
        ),
    ))
}

/// On the corrected x-basis S_N → Ψ itself, at the N^(−1/2) rate of sine series.
fn corrected_series_converges_to_psi(c: &Ctx) -> Result<Outcome> {
    if !nonzero(&c.psi) {
        return Ok(Outcome::Absent);
    }
    let (p, n, r) = (&c.p, c.p.harmonics, CoefficientReading::CompleteSine);
    let (e1, e2) = (
        source_error(p, &c.psi, &c.psi, n, r)?,
        source_error(p, &c.psi, &c.psi, 2 * n, r)?,
    );
    Ok(Outcome::measured(
        e2 / e1,
        format!(
            "convergence factor ‖S_2N − Ψ‖/‖S_N − Ψ‖ with N = {n}: errors {e1:.3e} → {e2:.3e}; 2^(−1/2) = 0.707 is the N^(−1/2) rate of sine series of a Ψ that does not vanish on the faces"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipmc3d::model::series::{SeriesQuantity, U2Series};

    /// The point-wise quadrature over the tensor grid, for comparison.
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
