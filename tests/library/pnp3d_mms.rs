//! Observed orders of the 3D PNP discretisation against a manufactured
//! solution (`ipmc3d::pnp::mms3d`): order 2 in space (SG fluxes on the
//! tanh-graded x axis, uniform y and z) and order 2 in time (TR-BDF2), for a
//! sine input starting at zero and a constant input non-zero from t = 0;
//! and the adaptive controller's error against its tolerance.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::pnp::mms3d::{Mms3d, Mms3dCase};
use ipmc3d::pnp::StepOptions3d;

fn fixed(dt: f64) -> StepOptions3d {
    StepOptions3d {
        fixed_step: Some(dt),
        solver: Mms3d::solver_options(),
        ..StepOptions3d::default()
    }
}

/// Space: cells (8, 4, 4)·2^l, l = 0, 1, 2, 64 steps to t = 0.5 (the time
/// error, ≤ 1e-3 by the time study below, is a thirtieth of the finest
/// space error).
fn space_orders(case: Mms3dCase) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t_end = 0.5;
    let mut table = ConvergenceTable::new("cells_x", &["c", "phi"], RateFormula::CountRatio);
    for l in 0..3 {
        let m = 1usize << l;
        let mms = Mms3d::new([8 * m, 4 * m, 4 * m], case).unwrap();
        let (f, _, _) = mms.run(t_end, &fixed(t_end / 64.0)).unwrap();
        let e = mms.error(&f);
        table.add_row((8 * m) as f64, &[e.c, e.phi]).unwrap();
    }
    let (oc, op) = (table.orders(0), table.orders(1));
    println!("{case:?} space:\n{table}");
    (table.column(0), oc, op)
}

/// Time: on (16, 8, 8) cells, 4·2^l steps (l = 0 … 3) to t = 0.5 against
/// 128 steps on the same grid (the time error of the discrete problem; the
/// reference's own is 1/16 of the finest level's).
fn time_orders(case: Mms3dCase) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t_end = 0.5;
    let mms = Mms3d::new([16, 8, 8], case).unwrap();
    let (reference, _, _) = mms.run(t_end, &fixed(t_end / 128.0)).unwrap();
    let mut table = ConvergenceTable::new("steps", &["c", "phi"], RateFormula::CountRatio);
    for l in 0..4 {
        let steps = 4usize << l;
        let (f, _, _) = mms.run(t_end, &fixed(t_end / steps as f64)).unwrap();
        let max = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        };
        table
            .add_row(
                steps as f64,
                &[max(&f.c, &reference.c), max(&f.phi, &reference.phi)],
            )
            .unwrap();
    }
    println!("{case:?} time:\n{table}");
    (table.column(0), table.orders(0), table.orders(1))
}

/// Order 2 within 0.25 on the last refinement, errors decreasing.
fn assert_order_two(what: &str, errors: &[f64], oc: &[f64], op: &[f64]) {
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{what}: {errors:?}");
    let (c, p) = (oc[oc.len() - 1], op[op.len() - 1]);
    assert!((c - 2.0).abs() < 0.25, "{what}: c order {oc:?}");
    assert!((p - 2.0).abs() < 0.25, "{what}: phi order {op:?}");
}

#[test]
fn pnp3d_mms_order_two_in_space_sine_and_constant() {
    for case in [Mms3dCase::Sine, Mms3dCase::Constant] {
        let (e, oc, op) = space_orders(case);
        assert_order_two(&format!("{case:?} space"), &e, &oc, &op);
    }
}

#[test]
fn pnp3d_mms_order_two_in_time_sine_and_constant() {
    for case in [Mms3dCase::Sine, Mms3dCase::Constant] {
        let (e, oc, op) = time_orders(case);
        assert_order_two(&format!("{case:?} time"), &e, &oc, &op);
    }
}

/// The adaptive controller on (16, 8, 8) cells against 128 fixed steps on
/// the same grid (its time error alone): a ten times tighter tolerance takes
/// more steps and shrinks the error by 10^(−2/3) ≈ 0.22 (an order-2 method
/// whose local error per step, ~k³, is held at the tolerance: k ∝ tol^{1/3},
/// global error ∝ k²), asserted within [0.1, 0.4]; the constant case
/// (non-zero potential from t = 0) included. (Seen for the sine: errors
/// 7.9e-2 and 1.7e-2 in the max norm at rtol 1e-3, 1e-4 — the tolerance is
/// on the RMS of the local estimate, the error is global and pointwise.)
#[test]
fn pnp3d_mms_adaptive_error_follows_tolerance() {
    let t_end = 0.5;
    for case in [Mms3dCase::Sine, Mms3dCase::Constant] {
        let mms = Mms3d::new([16, 8, 8], case).unwrap();
        let (reference, _, _) = mms.run(t_end, &fixed(t_end / 128.0)).unwrap();
        let mut out = vec![];
        for rtol in [1e-3, 1e-4] {
            let o = StepOptions3d {
                rtol,
                atol: rtol,
                first_step: 1e-3,
                solver: Mms3d::solver_options(),
                ..StepOptions3d::default()
            };
            let (f, steps, _) = mms.run(t_end, &o).unwrap();
            let err =
                f.c.iter()
                    .zip(&reference.c)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            out.push((rtol, err, steps.steps, steps.rejections));
        }
        println!("{case:?} adaptive (rtol, error c, steps, rejections): {out:?}");
        assert!(out[1].2 > out[0].2, "{out:?}");
        let ratio = out[1].1 / out[0].1;
        assert!((0.1..0.4).contains(&ratio), "{ratio}: {out:?}");
    }
}
