//! The double-layer options of the 1D PNP (Stern layer, Bikerman steric
//! limit) against their independent semi-analytic equilibrium
//! ([`equilibrium_double_layer`]): the discrete steady state converges at
//! order 2 in the grid, the small-V charge has the series capacitance, the
//! options off are bit-identical to the dilute model, and the 2.3 V charge
//! ratios q_nonlinear/q_linear of every model.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::error::Error;
use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
use ipmc3d::params::Params;
use ipmc3d::pnp::{
    equilibrium_double_layer, linear_charge, DoubleLayer, Faradaic, Pnp1d, Scales, Steric, Stern,
};

/// The Table 1 problem on `n` tanh-graded cells (stretch 9 at both
/// electrodes, as the dilute equilibrium test) with the options `dl`.
pub(crate) fn graded(n: usize, dl: DoubleLayer) -> Pnp1d {
    let p = Params::default();
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::Factor(9.0),
    };
    let ax = Axis::new("x", -p.h, p.h, n, sp).unwrap();
    Pnp1d::new(&p, &ax).unwrap().with_double_layer(dl).unwrap()
}

fn stern(delta: f64) -> DoubleLayer {
    DoubleLayer {
        stern: Some(Stern { delta }),
        ..DoubleLayer::default()
    }
}

fn steric(nu: f64) -> DoubleLayer {
    DoubleLayer {
        steric: Some(Steric { nu }),
        ..DoubleLayer::default()
    }
}

/// The convergence table (relative errors of q and of the surface potential
/// u_s = ϕ_s − μ at x = −h; the crowded C⁺ there is 1/ν to rounding) of the
/// FV steady state against the layer equilibrium, n = 1000 … 8000. The
/// discrete μ is read at the mid node: μ = ϕⱼ − u(cⱼ), u(c) = ln((1/c − ν)/(1 − ν)).
fn table(dl: DoubleLayer, volts: f64) -> ConvergenceTable {
    let sc = Scales::new(&Params::default()).unwrap();
    let eq = equilibrium_double_layer(&sc, volts, &dl).unwrap();
    let nu = dl.nu();
    let mut t = ConvergenceTable::new("n", &["q", "u_lower"], RateFormula::CountRatio);
    for n in [1000, 2000, 4000, 8000] {
        let s = graded(n, dl);
        let f = s.steady(volts, None).unwrap();
        let m = s.sample(&f);
        let j = n / 2;
        let mu = f.phi[j] - ((1.0 / f.c[j] - nu) / (1.0 - nu)).ln();
        let u_lower = f.phi[0] - mu;
        t.add_row(
            n as f64,
            &[
                (m.q_upper / eq.q - 1.0).abs(),
                (u_lower / eq.u_surface[1] - 1.0).abs(),
            ],
        )
        .unwrap();
    }
    t
}

fn assert_order_two(dl: DoubleLayer, volts: f64) {
    let t = table(dl, volts);
    println!("{dl:?} at {volts} V:\n{t}");
    for col in 0..2 {
        assert!(
            t.is_monotone_decreasing(col),
            "{dl:?} {volts} V col {col}:\n{t}"
        );
        let p = t.last_order(col).unwrap();
        assert!(
            (p - 2.0).abs() <= 0.1,
            "{dl:?} {volts} V col {col}: order {p}\n{t}"
        );
    }
}

/// Stern δ = 1: FV steady → layer equilibrium at order 2.
/// Seen (n = 1000 … 8000): 2.3 V q 5.19e-5 … 8.12e-7, rates 2.000 2.000 2.000,
/// u_s 1.61e-5 … 2.51e-7, rates 2.000; 10 mV q 4.05e-5 … 6.33e-7, rates 2.000,
/// u_s 4.00e-5 … 6.25e-7, rates 2.000.
#[test]
fn pnp_stern_steady_converges_to_layer_equilibrium_order_two() {
    for volts in [2.3, 0.01] {
        assert_order_two(stern(1.0), volts);
    }
}

/// Bikerman ν = 0.25: FV steady → layer equilibrium at order 2.
/// Seen: 2.3 V q 6.25e-5 … 9.76e-7, rates 2.000 2.000 2.000, u_s 8.94e-6 …
/// 1.40e-7, rates 2.001 2.000 2.000; 10 mV q 8.10e-5 … 1.27e-6, rates 2.000,
/// u_s 2.03e-7 … 3.18e-9, rates 2.001 1.993 2.000.
#[test]
fn pnp_steric_steady_converges_to_layer_equilibrium_order_two() {
    for volts in [2.3, 0.01] {
        assert_order_two(steric(0.25), volts);
    }
}

/// Stern δ = 1 with Bikerman ν = 0.25 together.
/// Seen: 2.3 V q 5.53e-5 … 8.64e-7, u_s 2.43e-5 … 3.80e-7, rates 2.000.
#[test]
fn pnp_stern_steric_steady_converges_to_layer_equilibrium_order_two() {
    let dl = DoubleLayer {
        stern: Some(Stern { delta: 1.0 }),
        steric: Some(Steric { nu: 0.25 }),
        faradaic: None,
    };
    assert_order_two(dl, 2.3);
}

/// Small V: the exact charge with a Stern layer is q_lin/(1 + δ) (series
/// capacitance C_D/(1 + δ)), and the discrete linear counterpart with the
/// same Stern layer has the same ratio to the dilute one.
#[test]
fn pnp_stern_small_voltage_charge_is_series_capacitance() {
    let sc = Scales::new(&Params::default()).unwrap();
    let dilute = graded(2000, DoubleLayer::default());
    for delta in [0.1, 1.0, 10.0] {
        let e = equilibrium_double_layer(&sc, 1e-5, &stern(delta)).unwrap();
        let exact = e.q / linear_charge(&sc, 1e-5) * (1.0 + delta);
        assert!((exact - 1.0).abs() < 1e-6, "δ = {delta}: {exact}");
        let s = graded(2000, stern(delta));
        let ql = s.sample(&s.steady_linear(0.01)).q_upper;
        let ql0 = dilute.sample(&dilute.steady_linear(0.01)).q_upper;
        let r = ql / ql0 * (1.0 + delta);
        assert!((r - 1.0).abs() < 1e-4, "δ = {delta}: discrete {r}");
    }
}

/// Small V with a steric limit: the lattice susceptibility dc/dμ = 1 − ν at
/// c = 1 makes the diffuse charge √(1 − ν) times the dilute one, exactly
/// (equilibrium) and on the grid (FV steady, 2000 cells, vs the dilute FV).
#[test]
fn pnp_steric_small_voltage_charge_scales_with_free_fraction() {
    let sc = Scales::new(&Params::default()).unwrap();
    let dilute = graded(2000, DoubleLayer::default());
    let q0 = dilute.sample(&dilute.steady(1e-4, None).unwrap()).q_upper;
    for nu in [0.05, 0.25, 0.5] {
        let e = equilibrium_double_layer(&sc, 1e-5, &steric(nu)).unwrap();
        let exact = e.q / linear_charge(&sc, 1e-5) / (1.0 - nu).sqrt();
        assert!((exact - 1.0).abs() < 1e-6, "ν = {nu}: {exact}");
        let s = graded(2000, steric(nu));
        let r = s.sample(&s.steady(1e-4, None).unwrap()).q_upper / q0 / (1.0 - nu).sqrt();
        assert!((r - 1.0).abs() < 1e-4, "ν = {nu}: discrete {r}");
    }
}

/// Options present but zero (δ = 0, ν = 0) give the dilute numbers exactly.
#[test]
fn pnp_double_layer_zero_options_bit_identical_to_dilute() {
    let dilute = graded(1000, DoubleLayer::default());
    let zero = DoubleLayer {
        stern: Some(Stern { delta: 0.0 }),
        steric: Some(Steric { nu: 0.0 }),
        faradaic: None,
    };
    let z = graded(1000, zero);
    let (a, b) = (
        dilute.steady(2.3, None).unwrap(),
        z.steady(2.3, None).unwrap(),
    );
    assert_eq!(a.c, b.c);
    assert_eq!(a.phi, b.phi);
}

/// Every range is checked with the parameter's name.
#[test]
fn pnp_double_layer_rejects_out_of_range_options() {
    let bad = [
        stern(-1.0),
        stern(2e3),
        steric(1.0),
        steric(f64::NAN),
        DoubleLayer {
            faradaic: Some(Faradaic { r_f_ohm_m2: 0.0 }),
            ..DoubleLayer::default()
        },
    ];
    for dl in bad {
        match dl.validate() {
            Err(Error::InvalidParameter { .. }) => {}
            other => panic!("{dl:?}: {other:?}"),
        }
    }
}

/// The 2.3 V charge ratio q_nonlinear/q_linear of every model, FV (n = 4000)
/// against the exact layer equilibrium over the exact linear counterpart
/// q_lin·tanh(a h)/(tanh(a h) + δ).
/// Seen (FV / exact): dilute 0.2872775 / 0.2872778; Stern δ = 0.1 0.3112638 /
/// 0.3112641, δ = 1 0.4943292 / 0.4943288, δ = 10 0.9626562 / 0.9626559;
/// steric ν = 0.05 0.2821933 / 0.2821937, 0.1 0.2755444 / 0.2755447, 0.25
/// 0.2524162 / 0.2524165, 0.5 0.2063618 / 0.2063621.
#[test]
fn pnp_double_layer_charge_ratios_at_2v3() {
    let sc = Scales::new(&Params::default()).unwrap();
    let mut models = vec![("dilute", DoubleLayer::default())];
    for d in [0.1, 1.0, 10.0] {
        models.push(("stern", stern(d)));
    }
    for nu in [0.05, 0.1, 0.25, 0.5] {
        models.push(("steric", steric(nu)));
    }
    let th = (sc.a * sc.h).tanh();
    for (name, dl) in models {
        let s = graded(4000, dl);
        let qn = s.sample(&s.steady(2.3, None).unwrap()).q_upper;
        let ql = s.sample(&s.steady_linear(2.3)).q_upper;
        let e = equilibrium_double_layer(&sc, 2.3, &dl).unwrap();
        let exact = e.q / (linear_charge(&sc, 2.3) * th / (th + dl.delta()));
        println!(
            "{name} δ = {} ν = {}: FV {:.7} exact {:.7}",
            dl.delta(),
            dl.nu(),
            qn / ql,
            exact
        );
        assert!((qn / ql / exact - 1.0).abs() < 1e-5, "{name} {dl:?}");
    }
}

/// Time stepping (adaptive TR-BDF2 with the Stern rows and the modified SG
/// flux) to steady state reaches the direct steady solution, conserves the
/// cation number and keeps 0 < C⁺ < C_max. Seen (2000 cells, tol 1e-8):
/// Stern δ = 1: t = 135 s, 54 steps, q relative difference 6.5e-13; steric
/// ν = 0.25: t = 15.8 s, 57 steps, 2.7e-12, max C⁺ = 4799.99999994 < C_max =
/// 4800; both: t = 51.5 s, 52 steps, 2.2e-12.
#[test]
fn pnp_double_layer_run_to_steady_matches_direct_steady_at_2v3() {
    let p = Params::default();
    let ax = ipmc3d::pnp::sweep_axis(&p, 2000).unwrap();
    for dl in [
        stern(1.0),
        steric(0.25),
        DoubleLayer {
            stern: Some(Stern { delta: 1.0 }),
            steric: Some(Steric { nu: 0.25 }),
            faradaic: None,
        },
    ] {
        let s = Pnp1d::new(&p, &ax).unwrap().with_double_layer(dl).unwrap();
        let (f, st) = s
            .run_to_steady(2.3, 1e-8, &ipmc3d::pnp::StepOptions::default())
            .unwrap();
        let d = s.steady(2.3, None).unwrap();
        let (a, b) = (s.sample(&f), s.sample(&d));
        let c_max = s.scales().c_minus / dl.nu().max(1e-300);
        println!(
            "{dl:?}: t = {:.3e} s, {st:?}; q {} vs {}; C⁺ in [{:e}, {:e}]",
            f.t, a.q_upper, b.q_upper, a.c_plus_min, a.c_plus_max
        );
        assert!((a.q_upper / b.q_upper - 1.0).abs() < 1e-6, "{dl:?}");
        assert!(
            (a.cation_number / b.cation_number - 1.0).abs() < 1e-12,
            "{dl:?}"
        );
        assert!(a.c_plus_min > 0.0 && a.c_plus_max < c_max, "{dl:?}");
    }
}

/// The 3D driver with the Stern rows and/or the steric flux and uniform
/// electrodes reproduces the 1D driver with the same options (five fixed
/// 2 ms TR-BDF2 steps at 2.3 V, the steric cathode layer near crowding).
/// Seen (max relative c difference, q difference, GMRES per Newton): steric
/// ν = 0.25 9.4e-13, 1.7e-12, 1 (max C⁺ = 3.54 C⁻ of 4 allowed); Stern δ = 1
/// 1.7e-12, 1.2e-12, 1; both 1.5e-12, 2.8e-12, 1 — the preconditioner with
/// the Robin rows is the exact Jacobian of a 1D state, as without options.
#[test]
fn pnp3d_double_layer_uniform_electrodes_equal_1d_driver() {
    let both = DoubleLayer {
        stern: Some(Stern { delta: 1.0 }),
        steric: Some(Steric { nu: 0.25 }),
        faradaic: None,
    };
    for dl in [steric(0.25), stern(1.0), both] {
        let a = crate::pnp3d::agreement_3d_1d(dl, 2.3, 2e-3, 5);
        println!(
            "3D vs 1D {dl:?}: c {:.3e}, q {:.3e}; newton {}, krylov {} (max {})",
            a.c, a.q, a.newton_iterations, a.krylov_iterations, a.max_krylov_per_newton
        );
        assert!(a.c < 1e-9 && a.q < 1e-9, "{dl:?}: {}", a.c);
    }
}
