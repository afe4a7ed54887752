//! Non-finite values: for valid parameters anywhere in their
//! ranges — including the paper's stiff Table 1 values (a·h ≈ 5.2e3),
//! α̂3² < 0 (a_L > 4W/L), small K̂ (α̂1² < 0), μ → 1⁺, and lengths from
//! 0.1 µm to 1 m — the model's fields (`Model::eval`, `moment_separable`)
//! and the elastica tip (`solve_arc_length`, uniform moment) are finite, or
//! the call returns a typed `Err`. A NaN or inf inside `Ok` fails.
//!
//! Fixed seeds; the case count defaults to the value in code and can be
//! raised for a longer run:
//! `PROPTEST_CASES=20000 cargo test --release --test reliability_finite -- --nocapture`.

use crate::reliability_common;

use std::cell::Cell;

use ipmc3d::beam::{solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::field::Point;
use ipmc3d::model::coefficients::CoefficientReading;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::printed_moment::Eq53Reading;
use ipmc3d::model::psi::PsiReading;
use ipmc3d::model::reading::{StressReading, ZFactorReading};
use ipmc3d::params::{Attenuation, InertiaReading, Params};
use ipmc3d::signal::VoltageInput;
use ipmc3d::Error;
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// Cases per property unless `PROPTEST_CASES` says otherwise.
const DEFAULT_CASES: u32 = 1000;

fn runner(seed: u8) -> TestRunner {
    reliability_common::runner(seed, DEFAULT_CASES)
}

/// 10^u for u uniform in [lo, hi]: log-uniform magnitudes.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..=hi).prop_map(|u| 10f64.powf(u))
}

fn pick<T: Copy + std::fmt::Debug + 'static>(all: &'static [T]) -> impl Strategy<Value = T> {
    (0..all.len()).prop_map(move |i| all[i])
}

/// Valid parameters across their ranges, around Table 1 (the default).
fn params() -> impl Strategy<Value = Params> {
    (
        (
            log_uniform(-7.0, -2.0), // h: 0.1 µm … 1 cm (Table 1: 8.9e-5)
            log_uniform(-5.0, -1.0), // W
            log_uniform(-5.0, 0.0),  // L
            log_uniform(-6.0, 1.0),  // μ − 1
            0.001f64..=1.0,          // a_L: often > 4W/L (α̂3² < 0)
            prop::option::of(log_uniform(-3.0, 16.0)), // K̂ (None = a²)
        ),
        (
            log_uniform(-3.0, 4.0),              // C⁻ (Table 1: 1200, stiff)
            log_uniform(-13.0, -6.0),            // d
            1usize..=6,                          // harmonics per axis
            prop::array::uniform8(-1e3f64..1e3), // Υ (scaled below)
            prop::array::uniform3(-2.0f64..2.0), // γ
            log_uniform(6.0, 10.0),              // Y
        ),
    )
        .prop_map(
            |((h, w, l, mu1, a_l, k_hat), (c, d, n, ups, gamma, y))| Params {
                h,
                w,
                l,
                mu: 1.0 + mu1,
                a_l: Attenuation::Constant(a_l),
                k_hat,
                c_minus: c,
                d,
                harmonics: n,
                upsilon: ups.map(|u| u * 1e3),
                gamma,
                young: y,
                ..Params::default()
            },
        )
}

fn options() -> impl Strategy<Value = ModelOptions> {
    (
        pick(&ZFactorReading::ALL),
        pick(&CoefficientReading::ALL),
        pick(&PsiReading::ALL),
        pick(&StressReading::ALL),
        pick(&Eq53Reading::ALL),
    )
        .prop_map(|(z_factor, coefficients, psi, stress, eq53)| ModelOptions {
            z_factor,
            coefficients,
            psi,
            stress,
            eq53,
        })
}

fn input() -> impl Strategy<Value = VoltageInput> {
    prop_oneof![
        (-50.0f64..50.0).prop_map(|value| VoltageInput::Constant { value }),
        (0.01f64..10.0, log_uniform(-3.0, 2.0)).prop_map(|(amplitude, frequency)| {
            VoltageInput::Sine {
                amplitude,
                frequency,
                phase: 0.0,
            }
        }),
    ]
}

/// A point as fractions of the box, and a time [s] from 0 to 1e4.
fn point() -> impl Strategy<Value = ([f64; 3], f64)> {
    (
        prop::array::uniform3(0.0f64..=1.0),
        prop_oneof![Just(0.0), log_uniform(-8.0, 4.0)],
    )
}

fn check_model(
    p: &Params,
    opts: ModelOptions,
    inp: VoltageInput,
    frac: [f64; 3],
    t: f64,
) -> Result<bool, TestCaseError> {
    let model = match Model::new(p, inp, opts) {
        Ok(m) => m,
        Err(_) => return Ok(false), // a typed refusal is allowed
    };
    let pt = Point::new(-p.h + 2.0 * p.h * frac[0], p.w * frac[1], p.l * frac[2], t);
    if let Ok(v) = model.eval(pt) {
        let all = [
            v.phi,
            v.psi,
            v.rho,
            v.c_plus,
            v.grad_phi[0],
            v.grad_phi[1],
            v.grad_phi[2],
            v.grad_psi[0],
            v.grad_psi[1],
            v.grad_psi[2],
        ];
        prop_assert!(all.iter().all(|x| x.is_finite()), "eval {pt:?}: {v:?}");
    }
    if let Ok(m) = model.moment_separable(pt.z, t) {
        prop_assert!(m.is_finite(), "moment_separable z = {}, t = {t}: {m}", pt.z);
    }
    Ok(true)
}

#[test]
fn model_fields_finite_or_typed_error_across_ranges() {
    let built = Cell::new(0u32);
    let cases = Cell::new(0u32);
    let strategy = (params(), options(), input(), point());
    runner(7)
        .run(&strategy, |(p, opts, inp, (frac, t))| {
            cases.set(cases.get() + 1);
            prop_assume!(p.validate().is_ok());
            if check_model(&p, opts, inp, frac, t)? {
                built.set(built.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "model: {} cases, {} models built (the rest refused with a typed error)",
        cases.get(),
        built.get()
    );
    // The property must exercise the evaluators, not only refusals.
    assert!(
        built.get() * 4 >= cases.get(),
        "{} of {}",
        built.get(),
        cases.get()
    );
}

#[test]
fn model_fields_finite_table1_stiff_and_alpha3_negative() {
    // Table 1 itself (a·h ≈ 5.2e3) and a_L = 0.95, 1 > 4W/L ≈ 0.857 (α̂3² < 0),
    // with the series switched on, at the electrodes, one Debye length in,
    // and mid-plane, for every reading. The printed z-factor of Eq (21) has
    // no real value when α̂3² < 0 and must refuse with a typed Eq (21)
    // domain error; every other reading must build and stay finite.
    let mut built = 0;
    for a_l in [0.5, 0.95, 1.0] {
        let p = Params {
            a_l: Attenuation::Constant(a_l),
            upsilon: [2000.0, 0.0, 0.0, 0.0, 5e6, 0.0, 0.0, 0.0],
            harmonics: 8,
            ..Params::default()
        };
        let alpha3_negative = a_l > 4.0 * p.w / p.l;
        let debye = 1.0 / p.derived().unwrap().a;
        for z_factor in ZFactorReading::ALL {
            for coefficients in CoefficientReading::ALL {
                let opts = ModelOptions {
                    z_factor,
                    coefficients,
                    ..ModelOptions::default()
                };
                let inp = VoltageInput::Constant { value: 2.3 };
                let refused = z_factor == ZFactorReading::Printed && alpha3_negative;
                match Model::new(&p, inp, opts) {
                    Err(Error::Domain { equation, .. }) if refused => assert_eq!(equation, "21"),
                    Err(e) => panic!("a_L = {a_l}, {z_factor:?}, {coefficients:?}: {e}"),
                    Ok(_) => assert!(!refused, "printed Eq (21) built with α̂3² < 0"),
                }
                for xf in [0.0, debye / (2.0 * p.h), 0.5, 1.0] {
                    for t in [0.0, 1e-5, 1.0, 600.0] {
                        if check_model(&p, opts, inp, [xf, 0.3, 0.6], t).unwrap() {
                            built += 1;
                        }
                    }
                }
            }
        }
    }
    // 16 points × (3 a_L × 3 z-factors − 2 refused) × 3 coefficient readings.
    assert_eq!(built, 16 * (3 * 3 - 2) * 3);
}

#[test]
fn beam_tip_finite_or_typed_error_uniform_moment() {
    let solved = Cell::new(0u32);
    let cases = Cell::new(0u32);
    let strategy = (
        params(),
        pick(&InertiaReading::ALL),
        pick(&MomentCoordinate::ALL),
        log_uniform(-14.0, 2.0), // |M| [N·m]
        any::<bool>(),
        log_uniform(-12.0, -4.0), // tolerance
    );
    runner(11)
        .run(&strategy, |(p, inertia, coord, m, neg, tol)| {
            cases.set(cases.get() + 1);
            let beam = match Beam::from_params(&p, inertia) {
                Ok(b) => b,
                Err(_) => return Ok(()),
            };
            // κL = M·L/(YI) up to 50 (eight turns): beyond that the strip
            // winds and the cost, not finiteness, is the question.
            let m = if neg { -m } else { m };
            let m = m.clamp(-50.0 * beam.yi / beam.length, 50.0 * beam.yi / beam.length);
            let tol = Tolerance::new(tol.max(1e-12)).unwrap();
            if let Ok(s) = solve_arc_length(&beam, &Uniform::new(m).unwrap(), coord, &tol) {
                prop_assert!(
                    s.tip_x.is_finite() && s.tip_z.is_finite() && s.tip_theta.is_finite(),
                    "tip {s:?}"
                );
                prop_assert!(s.samples.iter().all(|q| q.s.is_finite()
                    && q.x.is_finite()
                    && q.z.is_finite()
                    && q.theta.is_finite()));
                // Exact: θ(L) = κL for a uniform moment.
                let kl = m * beam.length / beam.yi;
                prop_assert!(
                    (s.tip_theta - kl).abs() <= 1e-6 * kl.abs().max(1.0),
                    "{} vs {kl}",
                    s.tip_theta
                );
                solved.set(solved.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    eprintln!("beam: {} cases, {} solved", cases.get(), solved.get());
    assert!(
        solved.get() * 2 >= cases.get(),
        "{} of {}",
        solved.get(),
        cases.get()
    );
}
