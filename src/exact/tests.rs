//! Contracts and limits of the exact solution (numbers seen are recorded in
//! each test's doc comment). FD cross-checks are in `tests_fd.rs`.

use super::*;
use crate::beam::Beam;
use crate::fd::manufactured::Mms;
use crate::params::{InertiaReading, Params};
use crate::signal::VoltageInput;
use approx::assert_abs_diff_eq;

fn table1(profile: ElectrodeProfile, nz: usize) -> (Params, ExactSolution) {
    let p = Params::default();
    let ex = ExactSolution::new(&p, profile, ModeCounts { ny: 1, nz }).unwrap();
    (p, ex)
}

const TALBOT: Inversion = Inversion::Talbot { nodes: 24 };
const DEHOOG: Inversion = Inversion::DeHoog {
    terms: 24,
    tol: 1e-15,
};

/// (V/2) sinh(ax)/sinh(ah), overflow-safe.
fn debye(v: f64, a: f64, h: f64, x: f64) -> f64 {
    0.5 * v * ((a * (x - h)).exp() - (-a * (x + h)).exp()) / (1.0 - (-2.0 * a * h).exp())
}

/// Talbot vs de Hoog on the Table 1 step response: φ inside and at the edge of
/// the Debye layer, and the electrode charge, from 1e-4 s to 1 s (τ ≈ 0.148 s).
/// Seen: max |Δφ|/(V/2) = 1.0e-12, max |Δq|/|q| = 2.1e-13.
#[test]
fn inversion_talbot_vs_de_hoog_step_table1() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let a = ex.physics().a();
    let v = VoltageInput::Constant { value: 1.0 };
    let (mut ephi, mut eq) = (0.0f64, 0.0f64);
    for &t in &[1e-4, 1e-2, 0.05, 0.15, 0.5, 1.0] {
        for &x in &[0.5 * p.h, 0.99 * p.h, p.h - 2.0 / a] {
            let q = Quantity::Phi { x, y: 0.0, z: 0.0 };
            let (f1, f2) = (
                ex.response(&q, &v, t, TALBOT).unwrap(),
                ex.response(&q, &v, t, DEHOOG).unwrap(),
            );
            ephi = ephi.max((f1 - f2).abs() / 0.5);
        }
        let q = Quantity::ElectrodeCharge { y: 0.0, z: 0.0 };
        let (f1, f2) = (
            ex.response(&q, &v, t, TALBOT).unwrap(),
            ex.response(&q, &v, t, DEHOOG).unwrap(),
        );
        eq = eq.max((f1 - f2).abs() / f1.abs());
    }
    println!("talbot vs de Hoog: phi {ephi:e}, charge {eq:e}");
    assert!(ephi <= 1e-8 && eq <= 1e-8, "{ephi:e} {eq:e}");
}

/// t → 0⁺: the pure dielectric φ = V x/(2h). At t = 1e-7 s (K t = 3.5e-3) the
/// layers hold a charge of order σ E t, whose potential is ≲ K t/(a h) ≈ 1e-6 of V/2.
/// Seen: max deviation 2.9e-8 of V/2 (bound 6.8e-7; x outside the layers).
#[test]
fn exact_dielectric_limit_early_time() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let v = VoltageInput::Step {
        value: 2.0,
        t0: 0.0,
    };
    let t = 1e-7;
    let bound = ex.physics().k * t / (ex.physics().a() * p.h);
    let mut worst = 0.0f64;
    for &x in &[-0.9 * p.h, -0.3 * p.h, 0.0, 0.4 * p.h, 0.95 * p.h] {
        let phi = ex
            .response(&Quantity::Phi { x, y: 0.0, z: 0.0 }, &v, t, TALBOT)
            .unwrap();
        worst = worst.max((phi - x / p.h).abs());
    }
    println!("dielectric limit: {worst:e} (bound {bound:e})");
    assert!(worst <= bound, "{worst:e} > {bound:e}");
    // The Laplace-domain limit itself: s φ̂ → V S_q = V x/h... per volt x/(2h)·2g.
    let big = ex
        .field_hat(0.4 * p.h, 0.0, 0.0, C64::new(1e30, 0.0))
        .unwrap()
        .phi;
    assert!((big.re - 0.2).abs() < 1e-12, "{big}");
}

/// t → ∞: the Debye state φ = (V/2) sinh(ax)/sinh(ah), ψ = a²φ, at t = 40τ.
/// Seen: max |φ − φ_D|/(V/2) = 1.7e-13, max |ψ − a²φ_D|/(a²V/2) = 7.7e-14.
#[test]
fn exact_debye_steady_state_late_time() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let a = ex.physics().a();
    let tau = ex.charging_time(0.0).unwrap().tau;
    let v = VoltageInput::Constant { value: 1.5 };
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for &x in &[
        0.0,
        0.3 * p.h,
        p.h - 5.0 / a,
        p.h - 1.0 / a,
        p.h - 0.1 / a,
        p.h,
        -p.h + 0.5 / a,
    ] {
        let phi = ex
            .response(&Quantity::Phi { x, y: 0.0, z: 0.0 }, &v, 40.0 * tau, TALBOT)
            .unwrap();
        let rho = ex
            .response(&Quantity::Rho { x, y: 0.0, z: 0.0 }, &v, 40.0 * tau, TALBOT)
            .unwrap();
        let psi = -rho / p.kappa_e;
        let want = debye(1.5, a, p.h, x);
        e1 = e1.max((phi - want).abs() / 0.75);
        e2 = e2.max((psi - a * a * want).abs() / (a * a * 0.75));
    }
    println!("Debye state: phi {e1:e}, psi {e2:e}");
    assert!(e1 < 1e-9 && e2 < 1e-9, "{e1:e} {e2:e}");
}

/// Z(iω) = 1/(iωC) + R0 + O(ω) at ω ≪ 1/τ; R0 = R_bulk(1 − 3/(2ah) + O((ah)⁻²)).
/// Seen (Table 1): R_bulk = 22.4192 Ω, R0 = 22.4128 Ω, C = 6.5828e-3 F,
/// τ_RC = 0.147582 s; |Z − (R0 + 1/(iωC))|/|Z| = 1.9e-10 and |Re Z/R0 − 1| =
/// 3.7e-14 at ω = 1e-3/τ_RC; R0/R_bulk − 1 + 3/(2ah) = −1.7e-16 (coth(ah) = 1 in f64).
#[test]
fn impedance_low_frequency_rc_limit() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let lf = ex.low_frequency();
    let ah = ex.physics().a() * p.h;
    let om = 1e-3 / lf.tau_rc;
    let z = ex.impedance(C64::new(0.0, om)).unwrap();
    let model = C64::new(lf.r0, -1.0 / (om * lf.c));
    let rel = (z - model).norm() / z.norm();
    let rel_re = (z.re / lf.r0 - 1.0).abs();
    let r0_rel = lf.r0 / lf.r_bulk - 1.0 + 1.5 / ah;
    println!(
        "R_bulk {:e} R0 {:e} C {:e} tau_rc {:e}: rel {rel:e}, Re {rel_re:e}, R0 {r0_rel:e}",
        lf.r_bulk, lf.r0, lf.c, lf.tau_rc
    );
    assert!(rel <= 1e-6 && rel_re <= 1e-6, "{rel:e} {rel_re:e}");
    assert!(r0_rel.abs() <= 2.0 / (ah * ah), "{r0_rel:e}");
    // C is κe·a·coth(ah)/2 per area: two Debye capacitors κe·a in series.
    assert_abs_diff_eq!(
        lf.c / (p.kappa_e * ex.physics().a() * p.w * p.l / 2.0),
        1.0,
        epsilon = 1e-12
    );
}

/// 1/τ ≪ ω ≪ K: Z = R_bulk/(1 + s/K) + 1/(sC) up to the layers' correction
/// ≈ 1.5/(ah)·R_bulk (1/(ah) from K/(s + K) on the layer term, 1/(2ah) from
/// β(s) = a(1 + s/(2K))), and Z → R_bulk within 1/(ωτ) + ω/K + 2/(ah).
/// Seen: model deviation 2.885e-4·R_bulk at 30, 100, 300 Hz (1.5/(ah) = 2.88e-4).
#[test]
fn impedance_high_frequency_bulk_resistance() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let lf = ex.low_frequency();
    let (k, ah) = (ex.physics().k, ex.physics().a() * p.h);
    for f in [30.0, 100.0, 300.0] {
        let om = 2.0 * std::f64::consts::PI * f;
        let s = C64::new(0.0, om);
        let z = ex.impedance(s).unwrap();
        let model = lf.r_bulk / (s / k + 1.0) + 1.0 / (s * lf.c);
        let dev = (z - model).norm() / lf.r_bulk;
        let bulk = (z.norm() / lf.r_bulk - 1.0).abs();
        let bound = 1.0 / (om * lf.tau_rc) + om / k + 2.0 / ah;
        println!("f = {f}: model dev {dev:e}, |Z|/R − 1 = {bulk:e} (bound {bound:e})");
        assert!(dev <= 2.0 / ah, "{dev:e}");
        assert!(bulk <= bound, "{bulk:e} > {bound:e}");
    }
}

/// The slowest pole vs R_bulk·C (agree to O(1/(ah))) and vs the late-time
/// decay rate of the step response's electrode charge (Talbot).
/// Seen (Table 1): τ_pole = 0.1475683 s (52 bisections), τ_RC = 0.1475824 s
/// (rel −9.6e-5 ≈ −1/(2ah)), τ_decay (6τ → 7τ) = τ_pole to −2.6e-10.
#[test]
fn charging_time_pole_matches_decay_and_rc() {
    let (p, ex) = table1(ElectrodeProfile::Uniform, 1);
    let ct = ex.charging_time(0.0).unwrap();
    let lf = ex.low_frequency();
    let ah = ex.physics().a() * p.h;
    let v = VoltageInput::Constant { value: 1.0 };
    let q = Quantity::TotalCharge;
    let q_inf = ex.total_charge_hat(C64::new(1e-12, 0.0)).re;
    let (t1, t2) = (6.0 * ct.tau, 7.0 * ct.tau);
    let d1 = q_inf - ex.response(&q, &v, t1, TALBOT).unwrap();
    let d2 = q_inf - ex.response(&q, &v, t2, TALBOT).unwrap();
    let tau_decay = (t2 - t1) / (d1 / d2).ln();
    let rel_rc = ct.tau / lf.tau_rc - 1.0;
    let rel_decay = tau_decay / ct.tau - 1.0;
    println!("tau pole {:e} rc {:e} decay {tau_decay:e}: rel rc {rel_rc:e} decay {rel_decay:e} ({} iterations)", ct.tau, lf.tau_rc, ct.iterations);
    assert!(rel_rc.abs() <= 2.0 / ah, "{rel_rc:e}");
    assert!(rel_decay.abs() <= 1e-6, "{rel_decay:e}");
}

/// No inf/NaN at Table 1 for modes up to j = k = 1e4 and 1e-3 … 1e4 Hz
/// (and on the Talbot contour at t = 1e-3 … 1e3 s).
#[test]
fn exact_finite_table1_extreme_modes_and_frequencies() {
    let p = Params::default();
    let ph = Physics::new(&p).unwrap();
    let mut n = 0;
    for &(j, k) in &[
        (0usize, 0usize),
        (1, 0),
        (0, 1),
        (100, 3),
        (10_000, 0),
        (0, 10_000),
        (10_000, 10_000),
    ] {
        let q2 = (j as f64 * std::f64::consts::PI / p.w).powi(2)
            + (k as f64 * std::f64::consts::PI / p.l).powi(2);
        let mut ss: Vec<C64> = (0..=14)
            .map(|e| {
                C64::new(
                    0.0,
                    2.0 * std::f64::consts::PI * 10f64.powf(-3.0 + 0.5 * e as f64),
                )
            })
            .collect();
        for &t in &[1e-3, 1.0, 1e3] {
            ss.extend(inversion::talbot_nodes(t, 24).into_iter().map(|(s, _)| s));
        }
        for s in ss {
            let kr = kernel::Kernel::new(&ph, q2, s);
            for x in [-p.h, -0.5 * p.h, 0.0, p.h * (1.0 - 1e-6), p.h] {
                let (a, b) = kr.profile(x);
                for v in [a.re, a.im, b.re, b.im, kr.slope_h.re, kr.x_moment.im] {
                    assert!(v.is_finite(), "j {j} k {k} s {s} x {x}");
                }
                n += 1;
            }
        }
    }
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.5 },
        ModeCounts { ny: 1, nz: 2001 },
    )
    .unwrap();
    let beam = Beam::from_params(&p, InertiaReading::Standard).unwrap();
    let rows = ex
        .frequency_sweep(1e-3, 1e4, 15, Coupling::PaperEq39, &beam)
        .unwrap();
    assert_eq!(rows.len(), 15);
    assert!(n > 1000);
}

/// Sine input: Talbot (residues + transient) vs de Hoog (direct); a chirp with
/// f0 = f1 (Duhamel route) equals the sine; after many periods the response is
/// the steady state Im(A H(iω) e^{iωt}). Seen: 9.4e-14, 2.9e-13, 5.6e-15 of A.
#[test]
fn time_sine_chirp_routes_agree() {
    let p = Mms::unit_params(1.0, 400.0); // a·h = 10, τ ≈ 0.025 s
    let ex =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let q = Quantity::Phi {
        x: 0.45,
        y: 0.0,
        z: 0.0,
    };
    let (a, f) = (2.0, 7.0);
    let sine = VoltageInput::Sine {
        amplitude: a,
        frequency: f,
        phase: 0.0,
    };
    let chirp = VoltageInput::Chirp {
        amplitude: a,
        f0: f,
        f1: f,
        duration: 10.0,
    };
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for &t in &[0.003, 0.02, 0.1, 0.31] {
        let s1 = ex.response(&q, &sine, t, TALBOT).unwrap();
        let s2 = ex.response(&q, &sine, t, DEHOOG).unwrap();
        let c1 = ex.response(&q, &chirp, t, TALBOT).unwrap();
        e1 = e1.max((s1 - s2).abs() / a);
        e2 = e2.max((s1 - c1).abs() / a);
    }
    let t = 2.0; // 80 τ: the transient is e^{−80}
    let h = ex
        .transfer(&q, C64::new(0.0, 2.0 * std::f64::consts::PI * f))
        .unwrap();
    let ss = (C64::from_polar(a, 2.0 * std::f64::consts::PI * f * t) * h).im;
    let e3 = (ex.response(&q, &sine, t, TALBOT).unwrap() - ss).abs() / a;
    println!("sine talbot/de Hoog {e1:e}, chirp/sine {e2:e}, steady {e3:e}");
    assert!(e1 < 1e-8 && e2 < 1e-6 && e3 < 1e-9, "{e1:e} {e2:e} {e3:e}");
}

/// PRBS by superposition: each method's value equals the sum of its step
/// responses; a bit pattern constant over \[0, t\] gives the constant response.
#[test]
fn time_prbs_superposition_consistent() {
    let p = Mms::unit_params(1.0, 400.0);
    let ex =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let q = Quantity::TotalCharge;
    let prbs = VoltageInput::Prbs {
        amplitude: 1.0,
        bit_time: 0.01,
        seed: 7,
    };
    let t = 0.0837;
    let mut want = 0.0;
    let mut prev = 0.0;
    for n in 0..9 {
        let v = prbs.at(n as f64 * 0.01 + 0.005);
        let step = VoltageInput::Step {
            value: v - prev,
            t0: n as f64 * 0.01,
        };
        want += ex.response(&q, &step, t, TALBOT).unwrap();
        prev = v;
    }
    let got = ex.response(&q, &prbs, t, TALBOT).unwrap();
    let dh = ex.response(&q, &prbs, t, DEHOOG).unwrap();
    println!("prbs talbot {got:e} de Hoog {dh:e} sum {want:e}");
    assert_abs_diff_eq!(got, want, epsilon = 1e-12 * want.abs().max(1e-30));
    assert_abs_diff_eq!(got, dh, epsilon = 1e-8 * got.abs());
    let one_bit = VoltageInput::Prbs {
        amplitude: 1.0,
        bit_time: 1.0,
        seed: 7,
    };
    let c = VoltageInput::Constant {
        value: one_bit.at(0.5),
    };
    let (x, y) = (
        ex.response(&q, &one_bit, 0.03, TALBOT).unwrap(),
        ex.response(&q, &c, 0.03, TALBOT).unwrap(),
    );
    assert_abs_diff_eq!(x, y, epsilon = 1e-14 * y.abs());
}

/// The time-domain current after a 1 V step, Table 1, with its δ split off:
/// I = C_geo·δ(t) + I_reg. (1) I_reg(0⁺) = E_00/R_bulk (uniform and linear
/// a_L = 0.5: E_00 = 0.75), at t = 1e-6/K; (2) I_reg = dQ/dt at t = τ/2, τ,
/// 3τ against a central difference of the charge response (step τ·1e-3);
/// (3) Talbot vs de Hoog; (4) Q(t) − C_geo at t → 0⁺ vanishes (the δ holds
/// the whole initial charge).
/// Seen: (1) 1.0e-6 (= K·t: the bulk current starts to decay), (2) 1.7e-7
/// (the central difference's (1e-3)²/6), (3) ≤ 2.7e-11, (4) 1.0e-6.
#[test]
fn current_step_delta_split_table1() {
    for (profile, e00) in [
        (ElectrodeProfile::Uniform, 1.0),
        (ElectrodeProfile::Linear { a_l: 0.5 }, 0.75),
    ] {
        let (p, ex) = table1(profile, 1);
        let lf = ex.low_frequency();
        let k = crate::params::Derived::new(&p).k;
        let tau = ex.charging_time(0.0).unwrap().tau;
        let v = VoltageInput::Constant { value: 1.0 };
        let c_geo = ex.geometric_capacitance();
        let want_cgeo = p.kappa_e * p.w * p.l * e00 / (2.0 * p.h);
        assert!(
            (c_geo / want_cgeo - 1.0).abs() < 1e-12,
            "{c_geo} {want_cgeo}"
        );
        let t0 = 1e-6 / k;
        let i0 = ex
            .response(&Quantity::CurrentRegular, &v, t0, TALBOT)
            .unwrap();
        let e1 = (i0 * lf.r_bulk / e00 - 1.0).abs();
        let q0 = ex.response(&Quantity::TotalCharge, &v, t0, TALBOT).unwrap();
        let e4 = (q0 / c_geo - 1.0).abs();
        let (mut e2, mut e3) = (0.0f64, 0.0f64);
        for t in [0.5 * tau, tau, 3.0 * tau] {
            let d = 1e-3 * tau;
            let q = |t| ex.response(&Quantity::TotalCharge, &v, t, TALBOT).unwrap();
            let dq = (q(t + d) - q(t - d)) / (2.0 * d);
            let i = ex
                .response(&Quantity::CurrentRegular, &v, t, TALBOT)
                .unwrap();
            let i2 = ex
                .response(&Quantity::CurrentRegular, &v, t, DEHOOG)
                .unwrap();
            e2 = e2.max((i / dq - 1.0).abs());
            e3 = e3.max((i2 / i - 1.0).abs());
        }
        println!("{profile:?}: I_reg(0+) {e1:e}, dQ/dt {e2:e}, Talbot/de Hoog {e3:e}, Q(0+)/C_geo {e4:e}");
        assert!(e1 < 1e-4, "{e1}");
        assert!(e2 < 1e-6, "{e2}");
        assert!(e3 < 1e-8, "{e3}");
        assert!(e4 < 1e-4, "{e4}");
    }
}
