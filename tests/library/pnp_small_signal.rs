//! The bias-dependent small-signal response of the 1D PNP
//! ([`ipmc3d::pnp::SmallSignal`]) and the Faradaic leak: at V_bias = 0 the
//! charging time and the impedance converge at order 2 to the exact engine's
//! linear blocking-electrode pole and impedance; τ(V) → τ(0) at rate 2 in
//! V; with a leak the steady current and the pole match the closed-form
//! linear solution with the leak (derived in `ipmc3d::pnp::double_layer`).

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts, C64};
use ipmc3d::params::Params;
use ipmc3d::pnp::{linear_leak_pole, DoubleLayer, Faradaic, Pnp1d, Scales, Stern};

use super::pnp_double_layer::graded;

fn exact() -> ExactSolution {
    ExactSolution::new(
        &Params::default(),
        ElectrodeProfile::Uniform,
        ModeCounts { ny: 1, nz: 1 },
    )
    .unwrap()
}

fn leak(delta: f64, r_f: f64) -> DoubleLayer {
    DoubleLayer {
        stern: (delta > 0.0).then_some(Stern { delta }),
        steric: None,
        faradaic: Some(Faradaic { r_f_ohm_m2: r_f }),
    }
}

/// R_bulk per area 2h/σ \[Ω·m²\], σ = κe K.
fn r_bulk_area() -> f64 {
    let sc = Scales::new(&Params::default()).unwrap();
    2.0 * sc.h / (sc.kappa_e * sc.k)
}

/// τ(0) of the linearised dilute state → the exact engine's pole at order 2.
/// Seen (n = 500, 1000, 2000): 3.24e-4, 8.11e-5, 2.23e-5 (orders 2.00,
/// 1.86; at n = 4000 the difference was −4.2e-6, below a floor of a few
/// 1e-6 of the real-axis solves, so the table stops at 2000).
#[test]
fn pnp_small_signal_tau0_converges_to_exact_pole() {
    let tau = exact().charging_time(0.0).unwrap().tau;
    let mut t = ConvergenceTable::new("n", &["tau"], RateFormula::CountRatio);
    for n in [500, 1000, 2000] {
        let ss = graded(n, DoubleLayer::default()).small_signal(0.0).unwrap();
        let p = ss.charging_time().unwrap();
        t.add_row(n as f64, &[(p.tau / tau - 1.0).abs()]).unwrap();
    }
    println!("τ(0) vs exact pole {tau:.10e} s:\n{t}");
    assert!(t.is_monotone_decreasing(0), "{t}");
    let p = t.last_order(0).unwrap();
    assert!((1.7..=2.3).contains(&p), "order {p}\n{t}");
    assert!(t.column(0)[2] < 4e-5, "{t}");
}

/// Z(iω) at V_bias = 0 against the exact impedance per area, ω = 1 … 1e5
/// rad/s (through the corner 1/τ ≈ 6.8 and up to 3K). Seen: max relative
/// 3.2e-4 (n = 500), 8.0e-5 (1000), 2.2e-5 (2000), at ω = 1.
#[test]
fn pnp_small_signal_impedance_at_zero_bias_matches_exact() {
    let ex = exact();
    let mut errs = Vec::new();
    for n in [500, 1000, 2000] {
        let ss = graded(n, DoubleLayer::default()).small_signal(0.0).unwrap();
        let mut e = 0.0f64;
        for k in 0..=25 {
            let s = C64::new(0.0, 10f64.powf(0.2 * k as f64));
            let z = ss.impedance_per_area(s).unwrap();
            e = e.max((z * ex.admittance_per_area(s) - 1.0).norm());
        }
        errs.push(e);
    }
    println!(
        "max |Z/Z_exact − 1| (n = 500, 1000, 2000): {:.3e} {:.3e} {:.3e}",
        errs[0], errs[1], errs[2]
    );
    assert!(
        errs[0] / errs[1] > 3.0 && errs[1] / errs[2] > 2.5,
        "{errs:?}"
    );
    assert!(errs[2] < 5e-5, "{errs:?}");
}

/// τ(V_bias)/τ(0) of the dilute model falls with the bias, and τ(V) → τ(0)
/// at rate 2 in V (τ is even in V). Seen (2000 cells): 0.575 V 0.3132,
/// 1.15 V 0.2168, 2.3 V 0.1512.
#[test]
fn pnp_small_signal_tau_falls_with_bias_even_in_v() {
    let s = graded(2000, DoubleLayer::default());
    let tau = |v: f64| s.small_signal(v).unwrap().charging_time().unwrap().tau;
    let t0 = tau(0.0);
    let r: Vec<f64> = [0.575, 1.15, 2.3].iter().map(|&v| tau(v) / t0).collect();
    println!("τ(V)/τ(0) at 0.575, 1.15, 2.3 V: {r:.5?}");
    assert!(r[0] < 1.0 && r[1] < r[0] && r[2] < r[1], "{r:?}");
    let (d1, d2) = (tau(2e-3) / t0 - 1.0, tau(4e-3) / t0 - 1.0);
    let rate = (d2 / d1).abs().log2();
    println!("τ(V)/τ(0) − 1 at 2, 4 mV: {d1:.3e}, {d2:.3e}; rate {rate:.3}");
    assert!((rate - 2.0).abs() < 0.1, "rate {rate}");
    // The graded mesh is symmetric: τ(−V) = τ(V) up to rounding (seen 3.1e-8:
    // the mirror images round differently in the accumulation layer).
    let mirror = tau(-1.15) / t0 / r[1] - 1.0;
    assert!(mirror.abs() < 1e-6, "τ(−1.15 V)/τ(1.15 V) − 1 = {mirror:e}");
}

/// The pole with a Stern layer and/or a leak at V = 0 against the closed-form
/// linear dispersion relation ([`linear_leak_pole`]), which itself is the
/// exact engine's pole without either. Seen (2000 cells): relative 2e-5
/// (the grid error of the blocking case).
#[test]
fn pnp_small_signal_pole_with_stern_and_leak_matches_dispersion_relation() {
    let sc = Scales::new(&Params::default()).unwrap();
    let blocking = linear_leak_pole(&sc, 0.0, f64::INFINITY).unwrap();
    let ex = exact().charging_time(0.0).unwrap().pole;
    assert!((blocking / ex - 1.0).abs() < 1e-10, "{blocking} vs {ex}");
    let rb = r_bulk_area();
    for (delta, r_f) in [
        (1.0, f64::INFINITY),
        (0.0, 0.1 * rb),
        (0.0, rb),
        (1.0, rb),
        (0.0, 10.0 * rb),
    ] {
        let dl = if r_f.is_infinite() {
            DoubleLayer {
                stern: Some(Stern { delta }),
                ..DoubleLayer::default()
            }
        } else {
            leak(delta, r_f)
        };
        let p = graded(2000, dl)
            .small_signal(0.0)
            .unwrap()
            .charging_time()
            .unwrap()
            .pole;
        let want = linear_leak_pole(&sc, delta, r_f).unwrap();
        let circuit = 2.0 * r_f / (2.0 * r_f + rb);
        println!(
            "δ = {delta}, R_F/R_bulk = {:.3}: τ = {:.6e} s, closed form {:.6e} s, rel {:.2e}; τ/τ_blocking {:.5} (circuit 2R_F/(2R_F + R_bulk) = {circuit:.5})",
            r_f / rb,
            -1.0 / p,
            -1.0 / want,
            p / want - 1.0,
            blocking / p
        );
        assert!((p / want - 1.0).abs() < 5e-5, "δ = {delta}, R_F = {r_f}");
    }
}

/// Small V with a leak: the steady cell current is V/(2R_F + R_bulk) (exact
/// in the linear limit for any δ, on the grid too), the nonlinear departure
/// is O(V²), and the two electrodes carry opposite currents. Seen (R_F =
/// R_bulk, 2000 cells): relative departure 2.8e-5 at 1 mV, 1.1e-4 at 2 mV.
#[test]
fn pnp_faradaic_small_v_steady_current_is_the_series_resistance() {
    let rb = r_bulk_area();
    for delta in [0.0, 1.0] {
        let s = graded(2000, leak(delta, rb));
        let mut dev = Vec::new();
        for v in [1e-3, 2e-3] {
            let f = s.steady(v, None).unwrap();
            let (ip, im) = s.faradaic_current(&f);
            assert!((ip + im).abs() < 1e-9 * ip.abs(), "{ip} {im}");
            dev.push(ip / (v / (2.0 * rb + rb)) - 1.0);
        }
        let rate = (dev[1] / dev[0]).abs().log2();
        println!(
            "δ = {delta}: i/(V/(2R_F + R_bulk)) − 1 = {:.3e}, {:.3e}; rate {rate:.3}",
            dev[0], dev[1]
        );
        assert!(dev[0].abs() < 1e-3, "{dev:?}");
        assert!((rate - 2.0).abs() < 0.1, "rate {rate}");
    }
}

/// With a leak, time stepping to steady state reaches the direct leaky
/// steady state at 2.3 V (currents and charge). Seen (2000 cells, R_F =
/// R_bulk): relative 1e-9 or better.
#[test]
fn pnp_faradaic_run_to_steady_matches_direct_steady_at_2v3() {
    let p = Params::default();
    let ax = ipmc3d::pnp::sweep_axis(&p, 2000).unwrap();
    let s = Pnp1d::new(&p, &ax)
        .unwrap()
        .with_double_layer(leak(1.0, r_bulk_area()))
        .unwrap();
    let (f, st) = s
        .run_to_steady(2.3, 1e-8, &ipmc3d::pnp::StepOptions::default())
        .unwrap();
    let d = s.steady(2.3, None).unwrap();
    let (i_run, i_dir) = (s.faradaic_current(&f).0, s.faradaic_current(&d).0);
    let (q_run, q_dir) = (s.sample(&f).q_upper, s.sample(&d).q_upper);
    println!(
        "t = {:.3e} s, {st:?}: i₊ {i_run:.9e} vs {i_dir:.9e} A/m², q {q_run:.9e} vs {q_dir:.9e} C/m², V/(2R_F + R_bulk) = {:.6e}",
        f.t,
        2.3 / (3.0 * r_bulk_area())
    );
    assert!((i_run / i_dir - 1.0).abs() < 1e-6);
    assert!((q_run / q_dir - 1.0).abs() < 1e-6);
}

/// The direct leaky steady state at 2.3 V without a Stern layer against time
/// stepping, and against the blocking state it starts from (it must move:
/// the leak current changes the layers). Seen (2000 cells, R_F = 0.01 Ω·m²):
/// q = 24.364 C/m² both ways (blocking 25.890), i₊ = −i₋ = 26.24 A/m² (the
/// linear circuit V/(2R_F + R_bulk) would give 96.8): here Newton from the
/// blocking state stalls and the time-stepping fallback delivers the state.
#[test]
fn pnp_faradaic_direct_steady_without_stern_at_2v3() {
    let p = Params::default();
    let ax = ipmc3d::pnp::sweep_axis(&p, 2000).unwrap();
    let s = Pnp1d::new(&p, &ax)
        .unwrap()
        .with_double_layer(leak(0.0, 0.01))
        .unwrap();
    let blocking = Pnp1d::new(&p, &ax).unwrap();
    let d = s.steady(2.3, None).unwrap();
    let b = blocking.steady(2.3, None).unwrap();
    let (f, st) = s
        .run_to_steady(2.3, 1e-8, &ipmc3d::pnp::StepOptions::default())
        .unwrap();
    let (qd, qb, qf) = (
        s.sample(&d).q_upper,
        blocking.sample(&b).q_upper,
        s.sample(&f).q_upper,
    );
    let (id, i_f) = (s.faradaic_current(&d), s.faradaic_current(&f));
    println!("direct q {qd:.9e} i {id:?}; blocking q {qb:.9e}; run q {qf:.9e} i {i_f:?} ({st:?})");
    assert!((qd / qf - 1.0).abs() < 1e-6);
    assert!((id.0 / i_f.0 - 1.0).abs() < 1e-6);
    assert!((id.0 + id.1).abs() < 1e-8 * id.0);
    assert!((qd / qb - 1.0).abs() > 1e-3);
}
