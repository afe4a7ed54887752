//! Claims about φ \[paper Eqs (16), (19)–(26)\].

use super::{sample_points, Claim, LedgerInputs, IDENTITY_TOL};
use crate::error::Result;
use ipmc3d::field::Point;
use ipmc3d::model::face_limit::representation_factor;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::model::u1::U1;
use ipmc3d::model::wavenumbers::Wavenumbers;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// max over the sample points of |R|/scale for Eq (16); `None` when the
/// field vanishes at every point (nothing to measure).
fn eq16_max(m: &Model, t: f64) -> Result<Option<f64>> {
    let p = m.params();
    let mut worst: Option<f64> = None;
    for (x, y, z) in sample_points(p, m.derived().debye_length()) {
        let r = m.eq16_residual(Point::new(x, y, z, t))?;
        if r.scale > 0.0 {
            worst = Some(worst.unwrap_or(0.0).max(r.residual.abs() / r.scale));
        }
    }
    Ok(worst)
}

/// A claim from an optional residual.
fn eq16_claim(id: &str, eq: &str, st: &str, r: Option<f64>, detail: String) -> Claim {
    match r {
        Some(r) => Claim::measured(id, eq, st, r, IDENTITY_TOL, detail),
        None => Claim::undefined(
            id,
            eq,
            st,
            format!("the field vanishes at every sample point; {detail}"),
        ),
    }
}

pub(super) fn claims(inp: &LedgerInputs) -> Result<Vec<Claim>> {
    let p = &inp.params;
    let d = p.derived()?;
    let v = inp.input.peak().max(1e-3);
    let constant = VoltageInput::Constant { value: v };
    let opts = ModelOptions {
        z_factor: ZFactorReading::CornerConsistent,
        ..inp.options
    };
    let no_psi = Params {
        upsilon: [0.0; 8],
        gamma: [0.0; 3],
        ..p.clone()
    };
    let mut out = Vec::new();
    let statement = "φ of Eq (20) solves Eq (16)";

    // Per λ: the model's K − dK̂, and two others.
    for (name, lambda) in [("model", None), ("one_per_s", Some(1.0)), ("k", Some(d.k))] {
        let q = Params {
            lambda: lambda.or(p.lambda),
            ..no_psi.clone()
        };
        let m = Model::new(&q, constant, opts)?;
        let lam = m.derived().lambda;
        out.push(eq16_claim(
            &format!("eq16_by_eq20_u1_lambda_{name}"),
            "16, 20, 21",
            statement,
            eq16_max(&m, 0.0)?,
            format!(
                "U2 = 0, constant V = {v} V, t = 0, λ = {lam:.4e} 1/s (K − dK̂ = {:.4e}): max |∂tψ − d∇²ψ + Kψ| / (|∂tψ| + d|∇²ψ| + K|ψ|) over 45 points",
                d.k - p.d * d.k_hat
            ),
        ));
    }

    // A time-varying input: separation of variables assumed V constant.
    let m = Model::new(&no_psi, inp.input, opts)?;
    let t = 1.3;
    out.push(eq16_claim(
        "eq16_by_eq20_time_varying_input",
        "16, 20, 21",
        statement,
        eq16_max(&m, t)?,
        format!(
            "U2 = 0, the scene's input at t = {t} s (V = {:.3} V, dV/dt = {:.3} V/s): U1 ∝ V_I(t) adds K̂·∂tU1 to ∂tψ, which Eq (16) does not balance",
            inp.input.at(t),
            inp.input.derivative(t)
        ),
    ));

    // With the series: ∇⁴U2 ≠ (K − λ)/d ∇²U2 unless ∇²S_N = 0.
    if p.upsilon.iter().chain(&p.gamma).any(|c| *c != 0.0) {
        let m = Model::new(p, constant, opts)?;
        out.push(eq16_claim(
            "eq16_by_eq20_with_u2",
            "16, 20, 22, 27",
            statement,
            eq16_max(&m, 0.0)?,
            format!(
                "constant V, Ψ of the scene, N = {}: the U2 part leaves dK̂·∇²S_N (S_N the truncated source)",
                p.harmonics
            ),
        ));
        // The claim is about the series (N → ∞). Termwise: does the residual
        // dK̂·∇²S_N of the truncated series fall with N? (It cannot: ∇² of
        // the k-th term carries k² against a 1/k decay of its coefficient.)
        let n = p.harmonics;
        let at = |n: usize| -> Result<(f64, Vec<f64>)> {
            let q = Params {
                harmonics: n,
                ..p.clone()
            };
            let m = Model::new(&q, constant, opts)?;
            let mut worst: f64 = 0.0;
            let mut scales = Vec::new();
            for (x, y, z) in sample_points(&q, m.derived().debye_length()) {
                let r = m.eq16_residual(Point::new(x, y, z, 0.0))?;
                worst = worst.max(r.residual.abs());
                scales.push(r.scale);
            }
            Ok((worst, scales))
        };
        let ((r1, _), (r2, scales)) = (at(n)?, at(2 * n)?);
        out.push(Claim::measured(
            "eq16_by_eq20_with_u2_termwise_trend",
            "16, 20, 22, 27",
            "the termwise Eq (16) residual of the truncated series U2_N falls as N grows",
            r2 / r1,
            0.9,
            format!(
                "convergence factor max|R_2N| / max|R_N| of the absolute Eq (16) residual dK̂·∇²S_N over 45 interior points, N = {n}: {r1:.3e} → {r2:.3e}"
            ),
        ));
        // The limit: S_N → R (the function the x-series represents,
        // `ipmc3d::model::face_limit`), so ∇²U2 = K̂(U2 − R) and Eq (16)
        // leaves d·K̂·k1e^{−λt}·∇²R (with λ = K − dK̂; module docs of
        // `claims::potential`). Ψ has powers ≤ 2, so ∇²R is exact.
        let m = Model::new(p, constant, opts)?;
        let k_hat = m.derived().k_hat;
        let tau = m.time_factor(0.0);
        let lap_r = |x: f64, y: f64, z: f64| -> f64 {
            let psi = m.psi_polynomial();
            let (c, terms) = match representation_factor(opts.coefficients) {
                Some(c) => (c, psi.odd_in_x().terms().to_vec()),
                None => (1.0, psi.terms().to_vec()),
            };
            c * terms
                .iter()
                .map(|t| {
                    let v = |u: f64, k: u8| u.powi(k as i32);
                    let mut l = 0.0;
                    if t.px == 2 {
                        l += 2.0 * v(y, t.py) * v(z, t.pz);
                    }
                    if t.py == 2 {
                        l += 2.0 * v(x, t.px) * v(z, t.pz);
                    }
                    if t.pz == 2 {
                        l += 2.0 * v(x, t.px) * v(y, t.py);
                    }
                    t.coef * l
                })
                .sum::<f64>()
        };
        let mut worst: f64 = 0.0;
        for ((x, y, z), scale) in sample_points(p, m.derived().debye_length())
            .into_iter()
            .zip(&scales)
        {
            let r = p.d * k_hat * tau * lap_r(x, y, z);
            if *scale > 0.0 {
                worst = worst.max(r.abs() / scale);
            }
        }
        out.push(Claim::measured(
            "eq16_by_eq20_with_u2_n_to_inf",
            "16, 20, 22, 27, 29",
            "φ of Eq (20) with the series U2 (N → ∞) solves Eq (16)",
            worst,
            IDENTITY_TOL,
            format!(
                "the limit S_N → R = c_x·Ψ_odd (R = Ψ on the complete basis) leaves d·K̂·k1e^{{−λt}}·∇²R in Eq (16); max over 45 interior points of its size relative to the Eq (16) scale at N = {}; the FD confirms it (scene series-limit: with the limit's face data the gap falls as N^−1.7)",
                2 * n
            ),
        ));
    }

    // Eq (19): corner values, per reading of Eq (21).
    for reading in ZFactorReading::ALL {
        let id = format!("eq19_corners_{}", reading.name());
        let st = "φ of Eq (20) meets the corner values of Eq (19)";
        match U1::new(p, &d, reading, v) {
            Ok(u1) => {
                let a_l = u1.a_l();
                let s = p.k1 * (-d.lambda * 0.0f64).exp();
                let mut worst: f64 = 0.0;
                for (x, sign) in [(p.h, 1.0), (-p.h, -1.0)] {
                    for y in [0.0, p.w] {
                        for (z, att) in [(0.0, 1.0), (p.l, a_l)] {
                            let want = sign * att * 0.5 * v;
                            let got = s * u1.eval(x, y, z)?.value;
                            worst = worst.max((got - want).abs() / want.abs());
                        }
                    }
                }
                out.push(Claim::measured(
                    &id,
                    "19, 20, 21",
                    st,
                    worst,
                    IDENTITY_TOL,
                    format!("max relative corner error over the 8 corners at t = 0, V = {v} V, a_L = {a_l}, k1 = {}", p.k1),
                ));
            }
            Err(e) => out.push(Claim::undefined(&id, "19, 21", st, e.to_string())),
        }
    }

    // Eq (26) at the input's a_L.
    let w = Wavenumbers::new(p, &d, p.a_l.at(v));
    out.push(Claim::measured(
        "eq26_identity",
        "23, 24, 25, 26",
        "α̂1² + α̂2² + α̂3² = K̂",
        w.eq26_residual(d.k_hat),
        IDENTITY_TOL,
        format!(
            "holds by construction of Eq (23); α̂3² = {:.4e} 1/m² ({} for a_L > 4W/L = {:.4})",
            w.alpha3_sq,
            if w.alpha3_sq < 0.0 {
                "negative"
            } else {
                "positive; negative"
            },
            Wavenumbers::a_l_threshold(p)
        ),
    ));
    Ok(out)
}
