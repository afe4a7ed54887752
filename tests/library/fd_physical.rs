//! Physical boundary family at Table 1 values: the 1D Debye steady state
//! and discrete charge conservation.

use approx::assert_abs_diff_eq;
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::laplacian::integral;
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// (V/2)·sinh(a x)/sinh(a h), overflow-safe for a·h ≈ 5e3.
fn debye(v: f64, a: f64, h: f64, x: f64) -> f64 {
    0.5 * v * ((a * (x - h)).exp() - (-a * (x + h)).exp()) / (1.0 - (-2.0 * a * h).exp())
}

fn steady_errors(nx: usize, delta: f64) -> (f64, f64, f64) {
    let p = Params::default();
    let dv = p.derived().unwrap();
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(delta),
        },
        Spacing::Uniform,
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [nx, 3, 3], sp).unwrap();
    let v = 1.0;
    // Backward Euler with dt = 10 s ≫ the charging time h/(a d) ≈ 0.15 s: after
    // 10 steps the slowest mode is down by (1 + 68)^−10; the BE fixed point is
    // the discrete steady state itself.
    let o = RunOptions::new(Scheme::BackwardEuler, 10.0, vec![100.0]);
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: v },
        electrodes: ElectrodeProfile::Uniform,
        electrode_field: None,
    };
    let s = integrate(&g, &p, fam, &o).unwrap();
    let (mut ephi, mut epsi) = (0.0f64, 0.0f64);
    for ((i, _, _), &ph) in s.phi[0].indexed_iter() {
        let x = g.x.nodes()[i];
        let ex = debye(v, dv.a, p.h, x);
        ephi = ephi.max((ph - ex).abs());
        epsi = epsi.max((s.psi[0][[i, 1, 1]] - dv.a * dv.a * ex).abs());
    }
    (
        ephi / (0.5 * v),
        epsi / (0.5 * v * dv.a * dv.a),
        g.x.min_cell(),
    )
}

/// Seen (tanh δ = 4, nx = 100, 200, 400, 800; first cell 10.3, 5.0, 2.4, 1.2 nm
/// vs Debye length 17 nm): max |φ − φ_D|/(V/2) = 1.62e-3, 4.03e-4, 1.01e-4, 2.52e-5,
/// rates 2.00 2.00 2.00; the ψ errors relative to a²V/2 agree to 4 digits.
#[test]
fn physical_debye_steady_state_order() {
    let levels = [100, 200, 400, 800];
    let rows: Vec<(f64, f64, f64)> = levels.iter().map(|&n| steady_errors(n, 4.0)).collect();
    for (n, r) in levels.iter().zip(&rows) {
        println!(
            "nx = {n}: first cell {:e} m, phi err {:e}, psi err {:e}",
            r.2, r.0, r.1
        );
    }
    for q in 0..2 {
        let e: Vec<f64> = rows
            .iter()
            .map(|r| if q == 0 { r.0 } else { r.1 })
            .collect();
        let nx: Vec<f64> = levels.iter().map(|&n| n as f64).collect();
        let t = ConvergenceTable::from_column("nx", "error", RateFormula::Log2, &nx, &e).unwrap();
        assert!(t.is_monotone_decreasing(0), "not monotone: {e:?}");
        let rate = t.last_order(0).unwrap();
        assert!((rate - 2.0).abs() <= 0.1, "rate {rate}: {e:?}");
    }
    // At the resolution of the graded physical grid (a few hundred cells)
    // the Debye layer is resolved to 1e-4 relative.
    assert!(rows[2].0 < 2e-4, "nx = 400 error {}", rows[2].0);
}

/// Seen: |Σ Vψ| / Σ V|ψ| ≤ 4.5e-12 at every output for every scheme (rounding of
/// the dense in-plane transforms), while the half x < 0 carries ≈ ∓0.5 of Σ V|ψ|.
#[test]
fn physical_charge_conserved_every_scheme() {
    let p = Params::default();
    // Asymmetric grid (refined toward x = −h only): conservation cannot come from symmetry.
    let sp = [
        Spacing::Tanh {
            toward: Side::Low,
            stretch: Stretch::Factor(4.0),
        },
        Spacing::Tanh {
            toward: Side::High,
            stretch: Stretch::Factor(1.0),
        },
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [60, 5, 8], sp).unwrap();
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 2.0,
        phase: 0.3,
    };
    for scheme in Scheme::ALL {
        let dt = 0.01;
        let o = RunOptions::new(scheme, dt, (1..=5).map(|k| 10.0 * k as f64 * dt).collect());
        let fam = BoundaryFamily::Physical {
            input,
            electrodes: ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) },
            electrode_field: None,
        };
        let s = integrate(&g, &p, fam, &o).unwrap();
        for psi in &s.psi {
            let total = integral(&g, psi);
            let abs = integral(&g, &psi.mapv(f64::abs));
            // Charge of the half x < 0 (the layer at the negative electrode).
            let mut low = 0.0;
            for ((i, j, k), v) in psi.indexed_iter() {
                if g.x.nodes()[i] < 0.0 {
                    low += g.x.volumes()[i] * g.y.volumes()[j] * g.z.volumes()[k] * v;
                }
            }
            println!(
                "{}: total/abs = {:e}, low/abs = {:e}",
                scheme.name(),
                total / abs,
                low / abs
            );
            assert!(
                (low / abs).abs() > 0.4,
                "the layers must carry charge: {low:e} of {abs:e}"
            );
            assert!(
                (total / abs).abs() < 1e-10,
                "{}: charge {total:e} of {abs:e}",
                scheme.name()
            );
        }
    }
}

/// Memory check: one TR-BDF2 step of the physical family on 256×128×128 cells.
/// Run: `/usr/bin/time -v cargo test --release --test fd_physical -- --ignored physical_big_grid`
/// and read "Maximum resident set size".
#[test]
#[ignore]
fn physical_big_grid_one_step_runs() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [256, 128, 128], 5e-9).unwrap();
    let o = RunOptions::new(Scheme::TrBdf2, 1e-3, vec![2e-3]);
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: 1.0 },
        electrodes: ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) },
        electrode_field: None,
    };
    let s = integrate(&g, &p, fam, &o).unwrap();
    println!("stats {:?}", s.stats);
    assert_eq!(s.stats.steps, 2);
    assert!(s.phi[0].iter().all(|v| v.is_finite()));
}

/// The monolithic 2×2-block solve satisfies the discrete coupled equations:
/// one backward-Euler step from rest, ψ − Δt f(ψ, φ) = 0 at every node and
/// L_N φ = ψ off the electrodes, on a 3D graded grid with attenuation.
/// Seen: relative residuals 1.6e-15 (ψ rows) and 1.5e-15 (φ rows).
#[test]
fn physical_block_solve_satisfies_discrete_equations() {
    use ipmc3d::fd::laplacian::apply;
    let p = Params::default();
    let dv = p.derived().unwrap();
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(4.0),
        },
        Spacing::Geometric {
            toward: Side::High,
            stretch: Stretch::Factor(1.1),
        },
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [40, 6, 7], sp).unwrap();
    let dt = 0.05;
    let o = RunOptions::new(Scheme::BackwardEuler, dt, vec![dt]);
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: 2.3 },
        electrodes: ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) },
        electrode_field: None,
    };
    let s = integrate(&g, &p, fam, &o).unwrap();
    let (psi, phi) = (&s.psi[0], &s.phi[0]);
    let (mut lpsi, mut lphi) = (psi.clone(), phi.clone());
    apply(&g, psi, &mut lpsi);
    apply(&g, phi, &mut lphi);
    let a2 = dv.a * dv.a;
    let nx = g.shape().0;
    let max = |a: &ndarray::Array3<f64>| a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = max(psi) * (1.0 + dt * dv.k) + dt * p.d * (max(&lpsi) + a2 * max(&lphi));
    let (mut rpsi, mut rphi) = (0.0f64, 0.0f64);
    for ((i, j, k), &ps) in psi.indexed_iter() {
        let edge = i == 0 || i == nx - 1;
        let f = if edge {
            p.d * (lpsi[[i, j, k]] + a2 * ps - a2 * lphi[[i, j, k]]) - dv.k * ps
        } else {
            p.d * lpsi[[i, j, k]] - dv.k * ps
        };
        rpsi = rpsi.max((ps - dt * f).abs() / scale);
        if !edge {
            rphi = rphi.max((lphi[[i, j, k]] - ps).abs() / max(&lphi).max(max(psi)));
        }
    }
    println!("relative residuals: psi rows {rpsi:e}, phi rows {rphi:e}");
    assert!(max(psi) > 1e10, "the step must charge the layers");
    assert!(rpsi < 1e-11 && rphi < 1e-11, "psi {rpsi:e}, phi {rphi:e}");
    // Electrode values: +V/2·A(z) at x = +h with A(L) = a_L.
    let (_, ny, nz) = g.shape();
    let want = 0.5 * 2.3 * p.a_l.at(2.3);
    assert_abs_diff_eq!(phi[[nx - 1, ny / 2, nz - 1]], want, epsilon = 1e-12);
}

/// Temporal order of every scheme on the stiff physical family (Table 1,
/// K·dt = 440 … 28 at dt = T/8 … T/128), from successive differences
/// |φ_dt − φ_dt/2| on one graded 1D grid: no order reduction.
/// Seen: backward_euler 1.11 1.06 1.03; bdf2 1.96 2.01 2.01; tr_bdf2 2.01 2.01 2.00;
/// crank_nicolson 2.01 2.00 2.00.
#[test]
fn physical_temporal_order_every_scheme() {
    let p = Params::default();
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(4.0),
        },
        Spacing::Uniform,
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [100, 3, 3], sp).unwrap();
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 5.0,
        phase: 0.0,
    };
    let fam = BoundaryFamily::Physical {
        input,
        electrodes: ElectrodeProfile::Uniform,
        electrode_field: None,
    };
    let t_end = 0.1;
    for scheme in Scheme::ALL {
        let runs: Vec<ndarray::Array3<f64>> = [8, 16, 32, 64, 128]
            .iter()
            .map(|&n| {
                let o = RunOptions::new(scheme, t_end / n as f64, vec![t_end]);
                integrate(&g, &p, fam, &o).unwrap().phi[0].clone()
            })
            .collect();
        let d: Vec<f64> = runs
            .windows(2)
            .map(|w| (&w[0] - &w[1]).iter().fold(0.0f64, |a, v| a.max(v.abs())))
            .collect();
        let level: Vec<f64> = (0..d.len()).map(|i| i as f64).collect();
        let t =
            ConvergenceTable::from_column("level", "diff", RateFormula::Log2, &level, &d).unwrap();
        println!("{}:\n{t}", scheme.name());
        assert!(
            t.is_monotone_decreasing(0),
            "{}: not monotone",
            scheme.name()
        );
        let last = t.last_order(0).unwrap();
        assert!(
            (last - scheme.order() as f64).abs() <= 0.1,
            "{}: rate {last}",
            scheme.name()
        );
    }
}

/// ±V/2 as a field (its trace at x = ±h is the uniform electrode data).
struct HalfVoltage(VoltageInput);

impl Field for HalfVoltage {
    fn phi(&self, p: Point) -> ipmc3d::error::Result<f64> {
        let sign = if p.x < 0.0 { -1.0 } else { 1.0 };
        Ok(sign * 0.5 * self.0.at(p.t) * 1.0)
    }
    fn psi(&self, _p: Point) -> ipmc3d::error::Result<f64> {
        Ok(0.0)
    }
}

/// `ElectrodeProfile::Model` with a field reads the electrode data from the
/// field: a field whose trace is ±V_I/2 reproduces the uniform profile
/// bitwise; the linear profile differs (a_L ≠ 1). Without a field, `Model`
/// holds V_I/2·Y(y)Z(z) of U1 — the same profile type the exact engine
/// takes — which equals the closed form's own trace (U2 = 0 here) to
/// round-off (measured 0 to 1e-16 V); a sheet-resistance profile is refused.
#[test]
fn physical_model_electrodes_equal_uniform_for_uniform_trace() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [40, 3, 4], 5e-9).unwrap();
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 5.0,
        phase: 0.3,
    };
    let o = RunOptions::new(Scheme::TrBdf2, 0.01, vec![0.05]);
    let trace = HalfVoltage(input);
    let run = |electrodes, electrode_field: Option<&dyn Field>| {
        let fam = BoundaryFamily::Physical {
            input,
            electrodes,
            electrode_field,
        };
        integrate(&g, &p, fam, &o)
    };
    let model_profile = ElectrodeProfile::Model {
        reading: ZFactorReading::CornerConsistent,
        volts: 2.3,
    };
    let uni = run(ElectrodeProfile::Uniform, None).unwrap();
    let model = run(model_profile, Some(&trace)).unwrap();
    let lin = run(ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }, None).unwrap();
    assert!(uni.phi[0] == model.phi[0] && uni.psi[0] == model.psi[0]);
    let gap = (&uni.phi[0] - &lin.phi[0])
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    println!("max |φ_uniform − φ_linear| = {gap:e} V");
    assert!(gap > 1e-3, "{gap:e}");
    let closed = Model::new(
        &p,
        input,
        ModelOptions {
            z_factor: ZFactorReading::CornerConsistent,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    let by_profile = run(model_profile, None).unwrap();
    let by_trace = run(model_profile, Some(&closed)).unwrap();
    let d = (&by_profile.phi[0] - &by_trace.phi[0])
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    println!("max |φ(Y·Z profile) − φ(closed-form trace)| = {d:e} V");
    assert!(d <= 1e-12, "{d:e}");
    let e = run(
        ElectrodeProfile::SheetResistance {
            ohm_per_square: 1.0,
        },
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sheet_resistance"), "{e}");
}

/// Successive differences max |φ_dt − φ_dt/2| at t_end on a 1D-like physical
/// grid with h·a = 10 (C⁻ lowered), dt = T/8 … T/512, as a table.
fn start_table(scheme: Scheme, input: VoltageInput) -> ConvergenceTable {
    let mut p = Params::default();
    let a = p.derived().unwrap().a;
    p.c_minus *= (10.0 / (a * p.h)).powi(2); // a² ∝ C⁻: h·a = 10
    let dv = p.derived().unwrap();
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(2.0),
        },
        Spacing::Uniform,
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [40, 3, 3], sp).unwrap();
    let t_end = p.h / (dv.a * p.d); // the double-layer charging time
    let runs: Vec<_> = [8usize, 16, 32, 64, 128, 256, 512]
        .iter()
        .map(|&n| {
            let o = RunOptions::new(scheme, t_end / n as f64, vec![t_end]);
            let fam = BoundaryFamily::Physical {
                input,
                electrodes: ElectrodeProfile::Uniform,
                electrode_field: None,
            };
            integrate(&g, &p, fam, &o).unwrap().phi[0].clone()
        })
        .collect();
    let d: Vec<f64> = runs
        .windows(2)
        .map(|w| (&w[0] - &w[1]).iter().fold(0.0f64, |a, v| a.max(v.abs())))
        .collect();
    let level: Vec<f64> = (0..d.len()).map(|i| i as f64).collect();
    ConvergenceTable::from_column("level", "diff", RateFormula::Log2, &level, &d).unwrap()
}

/// The consistent start (ψ = 0, φ Laplace with the electrode data) keeps every
/// scheme at its declared order for a constant and a step input with V_I(0) ≠ 0.
/// Seen (both inputs identical, orders of the 5 successive pairs): backward_euler
/// 0.95 0.97 0.99 0.99 1.00; bdf2 1.93 1.97 1.99 1.99 2.00; tr_bdf2 2.01 2.01
/// 2.00 2.00 2.00; crank_nicolson 2.35 2.14 2.18 2.05 2.00 (pre-asymptotic ringing).
#[test]
fn physical_consistent_start_temporal_order_every_scheme() {
    let inputs = [
        VoltageInput::Constant { value: 1.0 },
        VoltageInput::Step {
            value: 1.0,
            t0: 0.0,
        },
    ];
    for input in inputs {
        for scheme in Scheme::ALL {
            let t = start_table(scheme, input);
            println!("{} {input:?}:\n{t}", scheme.name());
            assert!(
                t.is_monotone_decreasing(0),
                "{}: not monotone",
                scheme.name()
            );
            let last = t.last_order(0).unwrap();
            assert!(
                (last - scheme.order() as f64).abs() <= 0.1,
                "{} {input:?}: order {last}",
                scheme.name()
            );
        }
    }
}

/// The old zero start, reproduced by a step just after t = 0 (V_I(0) = 0, so
/// φ = ψ = 0 at t = 0, and V_I = 1 at every stage time): TR-BDF2 and BDF2 drop
/// to first order. Seen: tr_bdf2 1.04 1.02 1.01 1.01 1.00; bdf2 1.11 1.04 1.02
/// 1.01 1.00.
#[test]
fn physical_zero_start_first_order_step() {
    let input = VoltageInput::Step {
        value: 1.0,
        t0: 1e-300,
    };
    for scheme in [Scheme::TrBdf2, Scheme::Bdf2] {
        let t = start_table(scheme, input);
        println!("{} zero start:\n{t}", scheme.name());
        let last = t.last_order(0).unwrap();
        assert!(
            (last - 1.0).abs() <= 0.15,
            "{}: order {last}",
            scheme.name()
        );
    }
}
