//! Contracts and convergence of the PNP solver. Problems are defined once
//! here and shared by the tests.

use super::newton::{self, NewtonOptions};
use super::operator::Stage;
use super::scales::Mesh;
use super::stepper::{Forcing, Integrator, TauOptions};
use super::*;
use crate::convergence::{ConvergenceTable, RateFormula};
use crate::error::Error;
use crate::mesh::{Axis, Side, Spacing, Stretch};
use crate::params::Params;
use crate::signal::VoltageInput;
use approx::assert_abs_diff_eq;
use std::f64::consts::PI;

/// Observed rates log2(e_k/e_{k+1}) of a halving sequence (one
/// [`ConvergenceTable`] row per level); asserts monotone.
fn rates(e: &[f64]) -> Vec<f64> {
    let levels: Vec<f64> = (0..e.len()).map(|k| k as f64).collect();
    let t = ConvergenceTable::from_column("level", "error", RateFormula::Log2, &levels, e).unwrap();
    assert!(t.is_monotone_decreasing(0), "not monotone: {e:?}");
    t.orders(0)
}

/// Manufactured problem on ξ ∈ [−1, 1]: c = 1 + β(τ)cos(πξ),
/// ϕ = (v(τ)/2) sin(πξ/2); zero flux and ϕ = ±v/2 at ξ = ±1 hold exactly.
struct Manufactured {
    steady: bool,
}

impl Manufactured {
    fn beta(&self, t: f64) -> (f64, f64) {
        if self.steady {
            (0.5, 0.0)
        } else {
            (0.3 * (1.0 + t.sin()), 0.3 * t.cos())
        }
    }
    fn v(&self, t: f64) -> f64 {
        if self.steady {
            2.0
        } else {
            2.0 + (2.0 * t).sin()
        }
    }
    fn c(&self, t: f64, x: f64) -> f64 {
        1.0 + self.beta(t).0 * (PI * x).cos()
    }
    fn phi(&self, t: f64, x: f64) -> f64 {
        0.5 * self.v(t) * (0.5 * PI * x).sin()
    }
    /// F = −(c′ + cϕ′) (zero at ±1).
    fn flux(&self, t: f64, x: f64) -> f64 {
        if x.abs() == 1.0 {
            return 0.0;
        }
        let dc = -self.beta(t).0 * PI * (PI * x).sin();
        let dphi = 0.25 * self.v(t) * PI * (0.5 * PI * x).cos();
        -(dc + self.c(t, x) * dphi)
    }
}

impl Forcing for Manufactured {
    fn voltage(&self, t: f64) -> f64 {
        self.v(t)
    }
    fn source(&self, t: f64, m: &Mesh) -> Option<(Vec<f64>, Vec<f64>)> {
        let x = m.nodes();
        let n = x.len() - 1;
        let face = |i: isize| -> f64 {
            if i < 0 {
                x[0]
            } else if i as usize >= n {
                x[n]
            } else {
                0.5 * (x[i as usize] + x[i as usize + 1])
            }
        };
        let (b, db) = self.beta(t);
        let mut sc = vec![0.0; n + 1];
        let mut sp = vec![0.0; n + 1];
        for i in 0..=n {
            let (lo, hi) = (face(i as isize - 1), face(i as isize));
            let int_cos = ((PI * hi).sin() - (PI * lo).sin()) / PI;
            sc[i] = db * int_cos + self.flux(t, hi) - self.flux(t, lo);
            let dphi = |y: f64| 0.25 * self.v(t) * PI * (0.5 * PI * y).cos();
            sp[i] = -(dphi(hi) - dphi(lo)) - b * int_cos;
        }
        Some((sc, sp))
    }
}

fn mms_mesh(n: usize, graded: bool) -> Mesh {
    let d: f64 = 2.0;
    Mesh::from_nodes(
        (0..=n)
            .map(|i| {
                let s = -1.0 + 2.0 * i as f64 / n as f64;
                if graded {
                    (d * s).tanh() / d.tanh()
                } else {
                    s
                }
            })
            .collect(),
    )
}

fn tight() -> NewtonOptions {
    NewtonOptions {
        max_iter: 30,
        tol: 1.0,
        atol_c: 1e-12,
        atol_phi: 1e-12,
        rtol: 0.0,
    }
}

/// Max nodal errors (c, ϕ) of the discrete steady manufactured problem: five
/// backward-Euler solves with θk = 1e4 from the exact nodal c (each divides
/// the distance to the discrete steady state by ≥ 1 + 1e4·λ_min).
fn mms_steady_errors(n: usize, graded: bool) -> (f64, f64) {
    let p = Manufactured { steady: true };
    let m = mms_mesh(n, graded);
    let src = p.source(0.0, &m).unwrap();
    let mut c: Vec<f64> = m.nodes().iter().map(|&x| p.c(0.0, x)).collect();
    let mut phi: Vec<f64> = m.nodes().iter().map(|&x| p.phi(0.0, x)).collect();
    for _ in 0..5 {
        let rhs = c.clone();
        let st = Stage {
            mesh: &m,
            mass: 1.0,
            theta_k: 1e4,
            rhs: &rhs,
            v: 2.0,
            source: Some(&src),
            layer: DoubleLayer::default(),
            leak: 0.0,
        };
        newton::solve(&st, &mut c, &mut phi, &tight()).unwrap();
    }
    let ec = m
        .nodes()
        .iter()
        .zip(&c)
        .fold(0.0f64, |e, (&x, c)| e.max((c - p.c(0.0, x)).abs()));
    let ep = m
        .nodes()
        .iter()
        .zip(&phi)
        .fold(0.0f64, |e, (&x, f)| e.max((f - p.phi(0.0, x)).abs()));
    (ec, ep)
}

/// Seen (n = 40, 80, 160, 320): uniform c 1.07e-3 2.67e-4 6.69e-5 1.67e-5,
/// rates 2.000 2.000 2.000; ϕ 2.53e-4 … 3.95e-6, rates 2.000 2.000 2.000.
/// Graded (tanh δ = 2): c 4.21e-3 1.05e-3 2.64e-4 6.59e-5, rates 1.996 1.999
/// 2.000; ϕ rates 2.001 2.000 2.000.
#[test]
fn operator_space_order_two_uniform_and_graded() {
    for graded in [false, true] {
        let e: Vec<(f64, f64)> = [40, 80, 160, 320]
            .iter()
            .map(|&n| mms_steady_errors(n, graded))
            .collect();
        let (rc, rp) = (
            rates(&e.iter().map(|x| x.0).collect::<Vec<_>>()),
            rates(&e.iter().map(|x| x.1).collect::<Vec<_>>()),
        );
        println!("graded {graded}: errors {e:?} rates c {rc:?} phi {rp:?}");
        for r in [rc.last().unwrap(), rp.last().unwrap()] {
            assert!((r - 2.0).abs() <= 0.1, "graded {graded}: rate {r}: {e:?}");
        }
    }
}

/// Fixed-step TR-BDF2 on the time-dependent manufactured problem (n = 40,
/// τ ∈ \[0, 1\]) against a k/64 reference on the same mesh: only the time error.
/// Seen (k = 0.1, 0.05, 0.025): 8.75e-6 2.13e-6 5.23e-7, rates 2.04 2.02.
#[test]
fn stepper_time_order_matches_declared_two() {
    let p = Manufactured { steady: false };
    let m = mms_mesh(40, true);
    let run = |k: f64| -> Vec<f64> {
        let o = TauOptions {
            rtol: 1e-12,
            atol: 1e-12,
            first_step: k,
            max_step: k,
            max_steps: 100_000,
            fixed_step: Some(k),
            newton: tight(),
            seconds: 1.0,
        };
        let mut it = Integrator::new(&m, &p, o);
        let c0 = m.nodes().iter().map(|&x| p.c(0.0, x)).collect();
        let mut s = it.consistent(0.0, c0);
        it.advance(&mut s, 1.0).unwrap();
        s.c
    };
    let reference = run(0.1 / 64.0);
    let e: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&k| {
            run(k)
                .iter()
                .zip(&reference)
                .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
        })
        .collect();
    let r = rates(&e);
    println!("time errors {e:?} rates {r:?}");
    assert!((r.last().unwrap() - 2.0).abs() <= 0.1, "{r:?}");
}

fn table1_axis(cells: usize) -> (Params, Pnp1d) {
    let p = Params::default();
    let ax = sweep_axis(&p, cells).unwrap();
    let s = Pnp1d::new(&p, &ax).unwrap();
    (p, s)
}

/// Relative charge difference nonlinear − linear: (a) FV nonlinear vs the
/// FV linear state on the same mesh (grid error cancels); (b) the exact
/// equilibrium vs the closed-form linear charge. q is odd in V ⇒ rate 2.
/// Seen (a) at 40, 20, 10, 5 mV: errors 1.66e-2 4.30e-3 1.09e-3 2.72e-4, rates
/// 1.95 1.99 2.00; (b) at 4, 2, 1 mV: see the printout.
#[test]
fn charge_linearisation_error_rate_two_small_voltage() {
    let (_, s) = table1_axis(2000);
    let a: Vec<f64> = [0.04, 0.02, 0.01, 0.005]
        .iter()
        .map(|&v| {
            let q = s.sample(&s.steady(v, None).unwrap()).q_upper;
            let ql = s.sample(&s.steady_linear(v)).q_upper;
            (q / ql - 1.0).abs()
        })
        .collect();
    let sc = *s.scales();
    let b: Vec<f64> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&v| (equilibrium(&sc, v).unwrap().q / linear_charge(&sc, v) - 1.0).abs())
        .collect();
    let (ra, rb) = (rates(&a), rates(&b));
    println!("FV: {a:?} rates {ra:?}; exact: {b:?} rates {rb:?}");
    assert!(
        (ra[0] - 2.0).abs() <= 0.1 && (rb.last().unwrap() - 2.0).abs() <= 0.1,
        "{ra:?} {rb:?}"
    );
}

/// The FV steady state converges at order 2 to the independent equilibrium
/// (tanh δ fixed while n doubles, so the layers are refined uniformly).
/// Seen (n = 1000 … 8000): 2.3 V q 6.01e-5 1.50e-5 3.75e-6 9.39e-7, rates
/// 2.000 2.000 2.000; c_max rates 2.000; 3 V q 5.93e-5 … 9.26e-7, rates 2.000.
/// The 1e-6 bound on the finest level is what order 2 from 6e-5 at n = 1000 gives.
#[test]
fn steady_converges_to_equilibrium_order_two() {
    let p = Params::default();
    let sc = Scales::new(&p).unwrap();
    for volts in [2.3, 3.0] {
        let eq = equilibrium(&sc, volts).unwrap();
        let mut eq_err = Vec::new();
        let mut ec = Vec::new();
        for n in [1000, 2000, 4000, 8000] {
            let sp = Spacing::Tanh {
                toward: Side::Both,
                stretch: Stretch::Factor(9.0),
            };
            let ax = Axis::new("x", -p.h, p.h, n, sp).unwrap();
            let s = Pnp1d::new(&p, &ax).unwrap();
            let f = s.steady(volts, None).unwrap();
            let m = s.sample(&f);
            eq_err.push((m.q_upper / eq.q - 1.0).abs());
            ec.push((m.c_plus_max / eq.c_plus_lower - 1.0).abs());
            // Discrete identity at steady state: q = −(ionic charge of the upper half).
            // Up to the steady Newton's conservation residual (≤ 1e-11 in μ) over the
            // bulk volume a·h ≈ 5e3: ~1e-9 relative.
            assert!((s.ionic_charge_upper(&f) / m.q_upper + 1.0).abs() <= 1e-8);
        }
        let (rq, rc) = (rates(&eq_err), rates(&ec));
        println!("V = {volts}: q err {eq_err:?} rates {rq:?}; c_max err {ec:?} rates {rc:?}");
        assert!((rq.last().unwrap() - 2.0).abs() <= 0.1 && (rc.last().unwrap() - 2.0).abs() <= 0.1);
        assert!(eq_err[3] < 1e-6, "finest q error {}", eq_err[3]);
    }
}

/// Time stepping to steady state reaches the direct steady solution.
#[test]
fn run_to_steady_matches_direct_steady_at_2v3() {
    let (_, s) = table1_axis(2000);
    let t = std::time::Instant::now();
    let (f, st) = s.run_to_steady(2.3, 1e-8, &StepOptions::default()).unwrap();
    let el = t.elapsed();
    let d = s.steady(2.3, None).unwrap();
    let (a, b) = (s.sample(&f), s.sample(&d));
    println!(
        "run_to_steady: t = {} s, {st:?}, {el:?}; q {} vs {}",
        f.t, a.q_upper, b.q_upper
    );
    assert_abs_diff_eq!(a.q_upper / b.q_upper, 1.0, epsilon = 1e-6);
    assert_abs_diff_eq!(a.c_plus_max / b.c_plus_max, 1.0, epsilon = 1e-6);
}

/// Step of 3 V on Table 1 (first cell 0.05 nm): the trapezoid cation
/// number is conserved to rounding and C⁺ stays positive (min ≈ 4e-47 mol/m³ at steady state).
#[test]
fn run_conserves_cations_and_positivity_at_3v() {
    let (_, s) = table1_axis(2000);
    let times = [1e-6, 1e-4, 1e-2, 1.0, 30.0];
    let r = s
        .run(
            &VoltageInput::Step {
                value: 3.0,
                t0: 0.0,
            },
            &times,
            &StepOptions::default(),
        )
        .unwrap();
    let n0 = 2.0 * s.scales().h * s.scales().c_minus;
    for m in &r.samples {
        assert!((m.cation_number / n0 - 1.0).abs() <= 1e-12, "{m:?}");
        assert!(m.c_plus_min > 0.0, "{m:?}");
        assert!(
            (m.q_upper + m.q_lower).abs() <= 1e-10 * s.scales().q0,
            "{m:?}"
        );
    }
    println!("{:?}\n{:?}", r.samples.last(), r.stats);
    let last = r.samples.last().unwrap();
    let eq = equilibrium(s.scales(), 3.0).unwrap();
    assert_abs_diff_eq!(last.q_upper / eq.q, 1.0, epsilon = 1e-4);
}

#[test]
fn run_newton_failure_is_typed_with_history() {
    let (_, s) = table1_axis(400);
    let o = StepOptions {
        fixed_step: Some(1e-3),
        newton: NewtonOptions {
            max_iter: 1,
            ..NewtonOptions::default()
        },
        ..StepOptions::default()
    };
    match s.run(
        &VoltageInput::Step {
            value: 2.3,
            t0: 0.0,
        },
        &[1e-2],
        &o,
    ) {
        Err(Error::NewtonFailed {
            residuals, time, ..
        }) => {
            assert_eq!(residuals.len(), 2);
            assert!(residuals.iter().all(|r| r.is_finite()) && time == 0.0);
        }
        other => panic!("expected NewtonFailed, got {other:?}"),
    }
}

#[test]
fn linear_closed_forms_and_eq39_symmetry() {
    let (p, s) = table1_axis(2000);
    let sc = *s.scales();
    // Grid-matched linear state vs closed form (2nd-order grid error ~1e-5 at 2000 cells).
    let f = s.steady_linear(0.5);
    assert_abs_diff_eq!(
        s.sample(&f).q_upper / linear_charge(&sc, 0.5),
        1.0,
        epsilon = 5e-5
    );
    let x = s.x()[1990];
    assert_abs_diff_eq!(
        f.phi[1990] * sc.thermal_voltage / linear_phi(&sc, 0.5, x),
        1.0,
        epsilon = 1e-4
    );
    // The linear layer is one Debye length thick; Eq 39 gives no moment for it.
    assert_abs_diff_eq!(linear_layer_thickness(&sc) * sc.a, 1.0, epsilon = 1e-12);
    let (lu, ll) = s.layer_thickness(&f);
    assert!(
        (lu * sc.a - 1.0).abs() < 1e-3 && (ll * sc.a - 1.0).abs() < 1e-3,
        "{lu} {ll}"
    );
    assert!(s.moment_eq39(&f, &p).unwrap().abs() < 1e-9 * p.sigma_0.abs().max(1.0));
    assert_abs_diff_eq!(s.dipole(&f) / linear_dipole(&sc, 0.5), 1.0, epsilon = 1e-4);
    let (lo, hi) = linear_c_plus_extremes(&sc, 0.5);
    assert!(lo < 0.0 && hi > sc.c_minus);
    // Nonlinear: the accumulation layer outweighs the depletion one, Eq 39 ≠ 0.
    let nl = s.steady(0.5, None).unwrap();
    assert!(s.moment_eq39(&nl, &p).unwrap().abs() > 0.0);
}

#[test]
fn sweep_rows_cover_range_and_ratio_at_2v3() {
    let p = Params::default();
    let ax = sweep_axis(&p, 2000).unwrap();
    let t = std::time::Instant::now();
    let rows = linearisation_sweep(&p, &ax, &sweep_voltages(), 1.0).unwrap();
    println!("sweep of {} voltages: {:?}", rows.len(), t.elapsed());
    assert_eq!(rows.first().unwrap().row.v, 1e-3);
    assert_eq!(rows.last().unwrap().row.v, 3.0);
    for w in rows.windows(2) {
        assert!(w[1].row.q_nonlinear > w[0].row.q_nonlinear);
        assert!(
            w[1].row.q_nonlinear / w[1].row.q_linear < w[0].row.q_nonlinear / w[0].row.q_linear
        );
    }
    for r in &rows {
        assert!(r.row.c_plus_min > 0.0 && (r.row.q_nonlinear / r.q_equilibrium - 1.0).abs() < 2e-5);
        let tip_ratio = r.row.tip_nonlinear_m / r.row.tip_linear_m;
        assert_abs_diff_eq!(
            tip_ratio,
            r.row.moment_nonlinear / r.row.moment_linear,
            epsilon = 1e-12
        );
    }
    let r23 = rows.iter().find(|r| r.row.v == 2.3).unwrap();
    println!(
        "2.3 V: {r23:?} ratio {}",
        r23.row.q_nonlinear / r23.row.q_linear
    );
    assert_abs_diff_eq!(
        r23.row.q_nonlinear / r23.row.q_linear,
        0.2873,
        epsilon = 1e-3
    );
}
