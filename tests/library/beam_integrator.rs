//! The Dormand–Prince integrator: declared order with fixed steps, and error
//! falling with the requested tolerance on the beam problems.

use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::ode::dopri5::{integrate, integrate_fixed, Control, ORDER};
use ipmc3d::Error;

/// The rotation y″ = −y as (y₁, y₂)′ = (y₂, −y₁) on [0, 10], n = 25 … 400
/// equal steps; error = |y(10) − (cos 10, −sin 10)|. Linear, so the error is
/// n·|R(ih) − e^{ih}| with no pre-asymptotic mixing. Rates seen: 5.056, 5.015,
/// 5.004, 5.001 (errors 3.0e-5 … 2.7e-11). (Nonlinear problems settle slower:
/// y′ = y cos t gave 5.26, 5.16, 5.09, 5.09 at n = 10 … 160.)
#[test]
fn dopri_fixed_step_observed_order_five() {
    let errs: Vec<f64> = [25, 50, 100, 200, 400]
        .iter()
        .map(|&n| {
            let y = integrate_fixed(|_, y: &[f64; 2]| [y[1], -y[0]], 0.0, [1.0, 0.0], 10.0, n);
            ((y[0] - 10f64.cos()).powi(2) + (y[1] + 10f64.sin()).powi(2)).sqrt()
        })
        .collect();
    let steps = [25.0, 50.0, 100.0, 200.0, 400.0];
    let t =
        ConvergenceTable::from_column("steps", "error", RateFormula::Log2, &steps, &errs).unwrap();
    eprintln!("{t}");
    assert!(t.is_monotone_decreasing(0), "{errs:?}");
    let last = t.last_order(0).unwrap();
    assert!((last - ORDER as f64).abs() <= 0.1, "observed {last}");
}

/// Tip error against the exact arc (κL = 3, past vertical) falls monotonically as
/// the tolerance tightens 1e-4 … 1e-12, for the arc-length form; the z form
/// (κL = 1.2, below vertical) too. Errors seen (arc length): see the eprintln.
#[test]
fn tip_error_falls_with_tolerance_both_forms() {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let tols = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12];
    for (form, kl) in [("arc", 3.0), ("z", 1.2)] {
        let (x, _, _) = circular_arc_tip(kl, 1.0);
        let errs: Vec<f64> = tols
            .iter()
            .map(|&rel| {
                let tol = Tolerance::new(rel).unwrap();
                let u = Uniform::new(kl).unwrap();
                let tip = if form == "arc" {
                    solve_arc_length(&beam, &u, MomentCoordinate::DeformedZ, &tol)
                        .unwrap()
                        .tip_x
                } else {
                    solve_z_form(&beam, &u, MomentCoordinate::DeformedZ, &tol)
                        .unwrap()
                        .tip_x
                };
                (tip - x).abs()
            })
            .collect();
        eprintln!("{form} form, kL = {kl}: tip errors {errs:?}");
        assert!(errs.windows(2).all(|w| w[1] < w[0]), "{form}: {errs:?}");
        // Global error within 100× the requested tolerance at every level.
        for (e, t) in errs.iter().zip(tols) {
            assert!(*e < 100.0 * t, "{form}: {e} at {t}");
        }
    }
}

/// y′ = y, y(0) = 1 on [0, 1]: the endpoint error falls with the tolerance and
/// the 4th-order dense output stays close between mesh points. Seen (rel: end,
/// dense max, steps): 1e-4: 2.9e-6, 4.4e-6, 4; 1e-8: 4.7e-9, 9.3e-9, 13;
/// 1e-12: 6.4e-13, 1.2e-12, 67.
#[test]
fn dopri_exponential_end_and_dense_error() {
    let mut prev = f64::INFINITY;
    for rel in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] {
        let tol = Tolerance::new(rel).unwrap();
        let tr = integrate(
            ("exp", "t"),
            |_, y: &[f64; 1]| [y[0]],
            0.0,
            [1.0],
            1.0,
            &tol,
            |_, _| Ok(Control::Continue),
        )
        .unwrap();
        let err = (tr.y_last[0] - 1f64.exp()).abs();
        // DOPRI5's global error tracks the requested tolerance within a small factor.
        assert!(err < 50.0 * rel, "rel {rel}: err {err}");
        assert!(err < prev, "rel {rel}: err {err} not below {prev}");
        prev = err;
        let dense = (0..=40)
            .map(|i| (tr.at(i as f64 / 40.0)[0] - (i as f64 / 40.0).exp()).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "rel {rel:e}: end error {err:.2e}, dense max error {dense:.2e}, steps {}",
            tr.stats.steps
        );
        assert!(dense < 200.0 * rel, "rel {rel}: dense err {dense}");
    }
}

/// y′ = 1/(1 − t)², y = t/(1 − t), blows up at t = 1: the integrator stops with
/// a typed error at t ≈ 1, never an inf (seen: step 3.4e-15 at t = 1 − 1.6e-12).
#[test]
fn dopri_singular_rhs_step_too_small() {
    let tol = Tolerance::new(1e-8).unwrap();
    let err = integrate(
        ("blowup", "t"),
        |t, _: &[f64; 1]| [1.0 / (1.0 - t).powi(2)],
        0.0,
        [0.0],
        2.0,
        &tol,
        |_, _| Ok(Control::Continue),
    )
    .unwrap_err();
    eprintln!("{err}");
    match err {
        Error::StepSizeTooSmall { at, variable, .. } => {
            assert!((at - 1.0).abs() < 1e-3, "at {at}");
            assert_eq!(variable, "t");
        }
        e => panic!("unexpected {e}"),
    }
}
