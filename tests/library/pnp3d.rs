//! The 3D nonlinear PNP driver against the 1D driver (uniform electrodes),
//! the linear physical FD (small V, attenuated electrodes), and its
//! conservation and positivity at 3 V.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::ElectrodeProfile;
use ipmc3d::fd::Scheme;
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::pnp::{DoubleLayer, Options3d, Pnp1d, Pnp3d, StepOptions, SCHEMES_3D};
use ipmc3d::signal::VoltageInput;

pub(crate) fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

/// How far the 3D driver with uniform electrodes is from the 1D driver with
/// the same options, after `steps` fixed TR-BDF2 steps of `dt` at `volts`:
/// the worst relative c and ϕ over every column, the relative charge
/// difference, and the 3D solver's Krylov counts. Shared with the
/// double-layer tests.
pub(crate) struct Agreement3d1d {
    pub c: f64,
    pub phi: f64,
    pub q: f64,
    pub newton_iterations: usize,
    pub krylov_iterations: usize,
    pub max_krylov_per_newton: usize,
}

pub(crate) fn agreement_3d_1d(dl: DoubleLayer, volts: f64, dt: f64, steps: usize) -> Agreement3d1d {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [200, 3, 4], 2e-9).unwrap();
    let input = VoltageInput::Constant { value: volts };
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Uniform)
        .unwrap()
        .with_double_layer(dl)
        .unwrap();
    let run3 = s3
        .run(&input, dt, steps, Scheme::TrBdf2, &Options3d::default())
        .unwrap();
    let s1 = Pnp1d::new(&p, &g.x).unwrap().with_double_layer(dl).unwrap();
    let o1 = StepOptions {
        fixed_step: Some(dt),
        ..StepOptions::default()
    };
    let run1 = s1.run(&input, &[steps as f64 * dt], &o1).unwrap();
    let f1 = &run1.fields[0];
    let (nx, ny, nz) = s3.shape();
    let (mut c, mut phi): (f64, f64) = (0.0, 0.0);
    for j in 0..ny {
        for k in 0..nz {
            let col =
                |u: &[f64]| -> Vec<f64> { (0..nx).map(|i| u[(i * ny + j) * nz + k]).collect() };
            c = c.max(max_rel(&col(&run3.field.c), &f1.c));
            phi = phi.max(max_rel(&col(&run3.field.phi), &f1.phi));
        }
    }
    let q3 = run3.samples.last().unwrap().q_upper / (p.w * p.l);
    let q1 = run1.samples[0].q_upper;
    Agreement3d1d {
        c,
        phi,
        q: (q3 / q1 - 1.0).abs(),
        newton_iterations: run3.stats.newton_iterations,
        krylov_iterations: run3.stats.krylov_iterations,
        max_krylov_per_newton: run3.stats.max_krylov_per_newton,
    }
}

#[test]
fn pnp3d_uniform_electrodes_equal_1d_driver() {
    let a = agreement_3d_1d(DoubleLayer::default(), 2.3, 2e-5, 4);
    println!(
        "3D vs 1D: c {:.3e}, phi {:.3e}, q {:.3e}; newton {}, krylov {} (max {} per newton)",
        a.c, a.phi, a.q, a.newton_iterations, a.krylov_iterations, a.max_krylov_per_newton
    );
    // Seen: c 3.6e-12, ϕ 2.7e-11, q 8.6e-11; one GMRES iteration per Newton
    // iteration (the preconditioner is the exact Jacobian of a 1D state).
    assert!(a.c < 1e-9 && a.phi < 1e-9);
    assert_eq!(a.max_krylov_per_newton, 1);
}

/// The field of a linear physical FD run with the electrode data `profile`
/// (constant `volts`, backward Euler, `steps` steps of `dt`) in the PNP's
/// variables: c = 1 − κe ψ/(F C⁻), ϕ = φ F/(RT).
pub(crate) fn fd_linear_field(
    p: &Params,
    g: &Grid,
    s3: &Pnp3d,
    profile: ElectrodeProfile,
    (volts, dt, steps): (f64, f64, usize),
) -> ipmc3d::pnp::Field3d {
    use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
    let o = RunOptions::new(Scheme::BackwardEuler, dt, vec![steps as f64 * dt]);
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: volts },
        electrodes: profile,
        electrode_field: None,
    };
    let sol = integrate(g, p, fam, &o).unwrap();
    let sc = s3.scales();
    let c: Vec<f64> = sol.psi[0]
        .iter()
        .map(|psi| 1.0 - p.kappa_e * psi / (p.faraday * p.c_minus))
        .collect();
    let phi: Vec<f64> = sol.phi[0].iter().map(|v| v / sc.thermal_voltage).collect();
    ipmc3d::pnp::Field3d {
        t: 0.0,
        voltage: volts,
        c,
        phi,
    }
}

/// Total electrode charge of [`fd_linear_field`], through the same discrete
/// functional as the nonlinear one.
pub(crate) fn fd_linear_charge(
    p: &Params,
    g: &Grid,
    s3: &Pnp3d,
    profile: ElectrodeProfile,
    run: (f64, f64, usize),
) -> f64 {
    s3.sample(&fd_linear_field(p, g, s3, profile, run)).q_upper
}

/// Attenuated electrodes (a_L = 0.5), backward Euler on the same grid and
/// steps as the linear physical FD, whose discrete operator is the
/// linearisation of the SG scheme at c = 1 (identical rows): the relative
/// charge difference is the nonlinearity alone and vanishes at rate 2 in V
/// (q is odd in V).
#[test]
fn pnp3d_small_voltage_limit_rate_two_against_linear_fd() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [60, 4, 8], 5e-9).unwrap();
    let profile = ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) };
    let s3 = Pnp3d::new(&p, &g, profile).unwrap();
    let vt = s3.scales().thermal_voltage;
    let (dt, steps) = (0.5, 2);
    let mut o = Options3d::default();
    o.newton.tol = 1e-4;
    let mut diffs = vec![];
    let mut kry = vec![];
    for v in [0.8, 0.4, 0.2] {
        let volts = v * vt;
        let input = VoltageInput::Constant { value: volts };
        let run = s3
            .run(&input, dt, steps, Scheme::BackwardEuler, &o)
            .unwrap();
        let q = run.samples.last().unwrap().q_upper;
        let ql = fd_linear_charge(&p, &g, &s3, profile, (volts, dt, steps));
        diffs.push((q / ql - 1.0).abs());
        kry.push(run.stats.krylov_iterations as f64 / run.stats.newton_iterations as f64);
    }
    // V halves from level to level.
    let rates =
        ConvergenceTable::from_column("V/V_T", "diff", RateFormula::Log2, &[0.8, 0.4, 0.2], &diffs)
            .unwrap()
            .orders(0);
    println!("small-V: diffs {diffs:?}, rates {rates:.3?}, krylov/newton {kry:.2?}");
    // Seen: 2.24e-3, 5.63e-4, 1.41e-4 (rates 1.993, 1.998); 4–6 GMRES per Newton.
    assert!(diffs.windows(2).all(|w| w[1] < w[0]));
    assert!((rates[rates.len() - 1] - 2.0).abs() < 0.1, "{rates:?}");
}

/// Attenuated electrodes at 3 V (≈ 117 RT/F), TR-BDF2: the total cation
/// number is conserved to rounding and C⁺ stays positive on the 2 nm cells.
#[test]
fn pnp3d_conserves_cations_and_positivity_at_3v_attenuated() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [80, 3, 6], 2e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).unwrap();
    let input = VoltageInput::Constant { value: 3.0 };
    // 1 µs … 6.6 ms (factor 3): 9.8 ms ≈ 350/K, deep depletion layers.
    let dts: Vec<f64> = (0..9).map(|k| 1e-6 * 3f64.powi(k)).collect();
    let run = s3
        .run_steps(&input, &dts, Scheme::TrBdf2, &Options3d::default())
        .unwrap();
    let n0 = run.samples[0].cation_number;
    let drift = run
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max((s.cation_number / n0 - 1.0).abs()));
    let cmin = run
        .samples
        .iter()
        .fold(f64::INFINITY, |m, s| m.min(s.c_plus_min));
    let st = run.stats;
    println!(
        "3 V attenuated: drift {drift:.3e}, min C+ {cmin:.3e}, max C+ {:.3e}; newton {}, krylov {} (+{} simplified), max {} per newton",
        run.samples.last().unwrap().c_plus_max,
        st.newton_iterations,
        st.krylov_iterations,
        st.krylov_iterations_simplified,
        st.max_krylov_per_newton
    );
    // Seen: drift 3.3e-16, min C⁺ 0.33 mol/m³ (2.7e-4 C⁻), max 1.23e4;
    // 86 Newton iterations, 636 GMRES (+616 simplified), max 15 per Newton.
    assert!(drift <= 1e-12, "{drift:e}");
    assert!(cmin > 0.0);
}

/// The same run on 1 and 2 threads is bitwise identical (node-local stencil
/// sums, chunked GMRES dot products).
#[test]
fn pnp3d_bitwise_identical_across_thread_counts() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [60, 3, 5], 5e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).unwrap();
    let input = VoltageInput::Constant { value: 2.3 };
    let dts = [1e-6, 3e-6, 9e-6];
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                s3.run_steps(&input, &dts, Scheme::TrBdf2, &Options3d::default())
                    .unwrap()
            })
    };
    let (a, b) = (run(1), run(2));
    assert!(a
        .field
        .c
        .iter()
        .zip(&b.field.c)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a
        .field
        .phi
        .iter()
        .zip(&b.field.phi)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(a.stats, b.stats);
}

/// A Newton solve that cannot converge (one iteration allowed) ends, after
/// the step halvings, in the typed error with its residual history.
#[test]
fn pnp3d_newton_failure_is_typed_with_history() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [40, 3, 4], 5e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).unwrap();
    let mut o = Options3d::default();
    o.newton.max_iter = 1;
    let input = VoltageInput::Constant { value: 3.0 };
    match s3.run(&input, 1e-3, 1, Scheme::BackwardEuler, &o) {
        Err(ipmc3d::Error::NewtonFailed {
            residuals, step, ..
        }) => {
            assert_eq!(residuals.len(), 2);
            assert!(residuals.iter().all(|r| r.is_finite()));
            // The last attempt is the tenth halving of the step.
            assert!((step / (1e-3 / 1024.0) - 1.0).abs() < 1e-12, "{step:e}");
        }
        other => panic!("expected NewtonFailed, got {other:?}"),
    }
}

/// The 3D driver refuses a scheme of [`Scheme::ALL`] it does not implement
/// with the typed error naming the scheme and the supported ones, and runs
/// the others.
#[test]
fn pnp3d_unsupported_scheme_refused_typed() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [20, 3, 3], 5e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Uniform).unwrap();
    let input = VoltageInput::Constant { value: 0.01 };
    for scheme in Scheme::ALL {
        let r = s3.run(&input, 1e-4, 1, scheme, &Options3d::default());
        if SCHEMES_3D.contains(&scheme) {
            assert!(r.is_ok(), "{scheme:?}: {r:?}");
        } else {
            match r {
                Err(ipmc3d::Error::UnsupportedScheme {
                    scheme: name,
                    supported,
                    ..
                }) => {
                    assert_eq!(name, scheme.name());
                    assert_eq!(supported, "backward_euler, tr_bdf2");
                }
                other => panic!("{scheme:?}: expected UnsupportedScheme, got {other:?}"),
            }
        }
    }
}

/// The cost of the adaptive 3D run on the gap decomposition's grid
/// (128×4×16, 2 nm tanh, linear A(z), 2.3 V 0.16 Hz sine) over its first
/// second, for GMRES tolerances 1e-6 (the default of `StepOptions3d`) and
/// 1e-3 (counts printed; minutes under load): `cargo test --release --test
/// library pnp3d_adaptive_gap_cost -- --ignored --nocapture`. Seen (load
/// 12–15 on 2 cores): 1e-6: 29 s, 61 steps, 3 rejections, 275 Newton, 2008
/// GMRES; 1e-3: 60 s, 95 steps, 573 Newton, 4937 GMRES (the looser
/// corrections cost Newton iterations and make the estimate noisier); the
/// charges at 1 s agree to 5e-7.
#[test]
#[ignore]
fn pnp3d_adaptive_gap_cost() {
    use ipmc3d::pnp::StepOptions3d;
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [128, 4, 16], 2e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).unwrap();
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 0.16,
        phase: 0.0,
    };
    let times: Vec<f64> = (0..=32).map(|i| i as f64 * 0.03125).collect();
    let mut q = vec![];
    for tol in [1e-6, 1e-3] {
        let mut o = StepOptions3d::default();
        o.solver.krylov.tol = tol;
        let t0 = std::time::Instant::now();
        let run = s3.run_adaptive(&input, &times, &o).unwrap();
        let (st, kr) = (run.steps, run.krylov);
        println!(
            "gmres tol {tol:e}: {:.1} s, steps {}, rejections {}, newton {}, gmres {} (max {} per newton), simplified {}",
            t0.elapsed().as_secs_f64(),
            st.steps,
            st.rejections,
            st.newton_iterations,
            kr.krylov_iterations,
            kr.max_krylov_per_newton,
            kr.krylov_iterations_simplified
        );
        q.push(run.samples.last().unwrap().q_upper);
    }
    println!("q(1 s): {q:?}, rel diff {:.2e}", (q[1] / q[0] - 1.0).abs());
    assert!((q[1] / q[0] - 1.0).abs() < 1e-3);
}

/// A step that starts at t0 > 0 runs as two segments (rest, then the held
/// value from a consistent state at t0). The system is time-invariant, so the
/// delayed run must be the undelayed one shifted by t0: it takes the same
/// step sequence from the same state, and only the rounding of t0 + t
/// differs (hence 1e-9 relative, far below the controller's tolerance).
/// Before t0 nothing moves: the electrode charge is zero to round-off (seen:
/// 2.5e-12 of the step's charge; bound 1e-9).
#[test]
fn pnp3d_adaptive_delayed_step_is_the_step_shifted() {
    use ipmc3d::pnp::StepOptions3d;
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [16, 3, 3], 2e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Uniform).unwrap();
    let (value, t0) = (0.05, 0.02);
    let taus = [0.01, 0.05];
    let o = StepOptions3d::default();
    let now = VoltageInput::Step { value, t0: 0.0 };
    let later = VoltageInput::Step { value, t0 };
    let run_now = s3.run_adaptive(&now, &taus, &o).unwrap();
    let times_later = [0.01, t0 + taus[0], t0 + taus[1]];
    let run_later = s3.run_adaptive(&later, &times_later, &o).unwrap();
    let scale = run_now.samples[1].q_upper.abs();
    assert!(scale > 0.0);
    assert!(
        run_later.samples[0].q_upper.abs() <= 1e-9 * scale,
        "{:?}",
        run_later.samples[0]
    );
    for (a, b) in run_now.samples.iter().zip(&run_later.samples[1..]) {
        let rel = (a.q_upper - b.q_upper).abs() / scale;
        assert!(
            rel < 1e-9,
            "q at τ = {}: {} vs {} (rel {rel:e})",
            a.t,
            a.q_upper,
            b.q_upper
        );
    }
}
