//! Profiles, moment, tip, grid evaluation and input checks.

use std::f64::consts::PI;

use super::*;
use crate::beam::Beam;
use crate::fd::manufactured::Mms;
use crate::model::reading::ZFactorReading;
use crate::params::{InertiaReading, Params};
use crate::quadrature::Rule;
use crate::signal::VoltageInput;

const TALBOT: Inversion = Inversion::Talbot { nodes: 24 };

fn unit10() -> Params {
    Mms::unit_params(1.0, 400.0) // h = 0.5, a = 20
}

/// Linear profile: the analytic cosine coefficients equal the quadrature ones.
#[test]
fn profile_linear_coefficients_analytic() {
    let p = unit10();
    let (a_l, n) = (0.3, 40);
    let q = profile::cosine_coefficients(|z| Ok(1.0 + (a_l - 1.0) * z / p.l), p.l, n).unwrap();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l },
        ModeCounts { ny: 1, nz: n },
    )
    .unwrap();
    let c = ex.modes.coefficients(&ex.ph, C64::new(1.0, 0.0));
    for (m, &k) in ex.modes.k.iter().enumerate() {
        assert!(
            (c[m].re - q[k]).abs() < 1e-13,
            "k = {k}: {} vs {}",
            c[m].re,
            q[k]
        );
    }
    // Even k > 0 vanish (dropped from the mode list).
    for k in (2..n).step_by(2) {
        assert!(q[k].abs() < 1e-13);
    }
}

/// Every profile: the electrode trace of the series converges to E(y, z) at an
/// interior point (cosine series of data with ∂nE ≠ 0: O(1/N²) there).
/// Seen errors at N = 16 → 128: uniform 0, linear 3.2e-4 → 5.0e-6, model 1.9e-4 → 3.0e-6.
#[test]
fn profile_series_converges_to_trace_every_profile() {
    let p = Params::default();
    let (y, z) = (0.37 * p.w, 0.61 * p.l);
    let s = C64::new(0.0, 2.0 * PI * 0.1);
    for prof in ElectrodeProfile::ALL {
        let want = match prof {
            ElectrodeProfile::Uniform => C64::new(1.0, 0.0),
            ElectrodeProfile::Linear { a_l } => C64::new(1.0 + (a_l - 1.0) * z / p.l, 0.0),
            ElectrodeProfile::Model { reading, volts } => {
                let u1 =
                    crate::model::u1::U1::new(&p, &p.derived().unwrap(), reading, volts).unwrap();
                C64::new(u1.y_factor(y).unwrap().0 * u1.z_factor(z).unwrap().0, 0.0)
            }
            ElectrodeProfile::SheetResistance { .. } => {
                let ex = ExactSolution::new(&p, prof, ModeCounts { ny: 1, nz: 1 }).unwrap();
                ex.sheet_profile_hat(z, s).unwrap().unwrap()
            }
        };
        let err = |n: usize| {
            let ex = ExactSolution::new(&p, prof, ModeCounts { ny: n, nz: n }).unwrap();
            (ex.field_hat(p.h, y, z, s).unwrap().phi * 2.0 - want).norm()
        };
        let (e1, e2) = (err(16), err(128));
        println!("{}: {e1:e} -> {e2:e}", prof.name());
        assert!(
            e2 <= 1e-12 || e2 < e1 / 16.0,
            "{}: {e1:e} -> {e2:e}",
            prof.name()
        );
        assert!(e2 < 1e-4, "{}: {e2:e}", prof.name());
    }
}

/// Sheet resistance: Z equals the open transmission line Z_c coth(γL) with
/// Z_c = 2R_s/(Wγ); as R_s → 0 it tends to the uniform strip's Z.
#[test]
fn sheet_resistance_line_impedance() {
    let p = Params::default();
    let uni =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    for f in [0.01, 1.0, 100.0] {
        let s = C64::new(0.0, 2.0 * PI * f);
        for r_s in [1e-6, 1.0, 30.0] {
            let ex = ExactSolution::new(
                &p,
                ElectrodeProfile::SheetResistance {
                    ohm_per_square: r_s,
                },
                ModeCounts { ny: 1, nz: 8 },
            )
            .unwrap();
            let g = (ex.admittance_per_area(s) * (2.0 * r_s)).sqrt();
            let line = g * (2.0 * r_s / p.w) / g.powi(2) / ratios::tanhc(g * p.l);
            let z = ex.impedance(s).unwrap();
            assert!(
                (z - line).norm() < 1e-10 * z.norm(),
                "f {f} R_s {r_s}: {z} vs {line}"
            );
            if r_s < 1e-3 {
                let zu = uni.impedance(s).unwrap();
                assert!((z - zu).norm() < 1e-6 * zu.norm(), "{z} vs {zu}");
            }
        }
    }
}

/// M̂ by the exact separable route vs Gauss–Legendre quadrature of the field
/// (x graded on the Debye scale, ∂zψ by central differences, O(δz²) ≈ 1e-9):
/// both couplings, linear profile; E = 1 gives M ≡ 0 with the paper coupling.
#[test]
fn moment_separable_matches_quadrature() {
    let p = unit10();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.4 },
        ModeCounts { ny: 1, nz: 9 },
    )
    .unwrap();
    let s = C64::new(0.0, 3.0);
    let rule = Rule::graded_both_ends(-p.h, p.h, 0.05, 16);
    let z = 0.37;
    let dz = 1e-5;
    let xint = |f: &dyn Fn(f64) -> C64| {
        rule.nodes
            .iter()
            .zip(&rule.weights)
            .fold(C64::default(), |a, (&x, &w)| a + f(x) * (w * x))
    };
    let psi = |x: f64, z: f64| ex.field_hat(x, 0.0, z, s).unwrap().psi;
    let alpha0 = 2.5e3;
    let eig = xint(&|x| ex.field_hat(x, 0.0, z, s).unwrap().rho) * (alpha0 * p.w);
    let got = ex
        .moment_hat(z, s, Coupling::ChargeEigenstress { alpha0 })
        .unwrap();
    assert!((got - eig).norm() < 1e-9 * eig.norm(), "{got} vs {eig}");
    let dv = p.derived().unwrap();
    let pre = -p.kappa_e * p.sigma_0 / (p.faraday * dv.r_hat);
    let paper = xint(&|x| (psi(x, z + dz) - psi(x, z - dz)) / (2.0 * dz)) * (pre * p.r_el * p.w);
    let got = ex.moment_hat(z, s, Coupling::PaperEq39).unwrap();
    assert!(
        (got - paper).norm() < 1e-7 * paper.norm(),
        "{got} vs {paper}"
    );
    let uni =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 4, nz: 4 }).unwrap();
    assert_eq!(
        uni.moment_hat(z, s, Coupling::PaperEq39).unwrap(),
        C64::default()
    );
}

/// Small-deflection tip = ∫(L − z)M dz/(YI) by quadrature of M̂(z); the
/// elastica tip of a small amplitude matches it (geometric nonlinearity
/// O((tip/L)²), spline error O(Δz⁴)).
#[test]
fn tip_matches_moment_quadrature_and_elastica() {
    let p = unit10();
    let beam = Beam::from_params(&p, InertiaReading::Standard).unwrap();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.4 },
        ModeCounts { ny: 1, nz: 9 },
    )
    .unwrap();
    let coupling = Coupling::ChargeEigenstress { alpha0: 1.0 };
    let s = C64::new(0.0, 5.0);
    let r = Rule::composite(0.0, p.l, 32, 16);
    let quad = r
        .nodes
        .iter()
        .zip(&r.weights)
        .fold(C64::default(), |a, (&z, &w)| {
            a + ex.moment_hat(z, s, coupling).unwrap() * (w * (p.l - z))
        })
        / beam.yi;
    let tip = ex.tip_hat(s, coupling, &beam).unwrap();
    assert!((tip - quad).norm() < 1e-12 * tip.norm(), "{tip} vs {quad}");
    // Time domain: the scale of the input keeps tip/L ≈ 1e-4.
    let unit_in = VoltageInput::Constant { value: 1.0 };
    let small = ex
        .response(&Quantity::Tip { coupling, beam }, &unit_in, 0.05, TALBOT)
        .unwrap();
    let v = VoltageInput::Constant {
        value: 1e-4 * p.l / small.abs(),
    };
    let lin = ex
        .response(&Quantity::Tip { coupling, beam }, &v, 0.05, TALBOT)
        .unwrap();
    let shape = ex
        .tip_elastica(&v, 0.05, coupling, &beam, 129, TALBOT, 1e-12)
        .unwrap();
    let rel = (shape.tip_x - lin).abs() / lin.abs();
    println!("elastica {:e} vs linear {lin:e}: rel {rel:e}", shape.tip_x);
    assert!(rel < 1e-6, "{rel:e}");
}

/// The grid route equals the pointwise route (Talbot, sine input, 3D profile).
#[test]
fn grid_matches_pointwise() {
    let p = unit10();
    let prof = ElectrodeProfile::Model {
        reading: ZFactorReading::CornerConsistent,
        volts: 1.0,
    };
    let mut q = p.clone();
    q.w = 0.3; // α̂2, α̂3 from the model stay moderate on the unit box
    let ex = ExactSolution::new(&q, prof, ModeCounts { ny: 6, nz: 7 }).unwrap();
    let v = VoltageInput::Sine {
        amplitude: 1.3,
        frequency: 4.0,
        phase: 0.2,
    };
    let (xs, ys, zs) = ([-0.5, -0.2, 0.1, 0.49], [0.0, 0.11, 0.3], [0.0, 0.4, 1.0]);
    let g = ex.fields_on_nodes(&xs, &ys, &zs, &v, 0.07, 24).unwrap();
    let mut worst = 0.0f64;
    for (i, &x) in xs.iter().enumerate() {
        for (j, &y) in ys.iter().enumerate() {
            for (k, &z) in zs.iter().enumerate() {
                let a = ex
                    .response(&Quantity::Phi { x, y, z }, &v, 0.07, TALBOT)
                    .unwrap();
                let r = ex
                    .response(&Quantity::Rho { x, y, z }, &v, 0.07, TALBOT)
                    .unwrap();
                worst = worst.max((a - g.phi[[i, j, k]]).abs());
                worst = worst.max((-r / q.kappa_e - g.psi[[i, j, k]]).abs() / 400.0);
            }
        }
    }
    assert!(worst < 1e-12, "{worst:e}");
}

/// Bad input is refused with the key, value and rule.
#[test]
fn exact_inputs_rejected_with_key() {
    let p = Params::default();
    let m = ModeCounts { ny: 1, nz: 1 };
    let cases: Vec<(String, &str)> = vec![
        (
            ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 0, nz: 1 })
                .unwrap_err()
                .to_string(),
            "`modes`",
        ),
        (
            ExactSolution::new(&p, ElectrodeProfile::Linear { a_l: f64::NAN }, m)
                .unwrap_err()
                .to_string(),
            "profile.a_l",
        ),
        (
            ExactSolution::new(
                &p,
                ElectrodeProfile::SheetResistance {
                    ohm_per_square: -1.0,
                },
                m,
            )
            .unwrap_err()
            .to_string(),
            "ohm_per_square",
        ),
        (
            ExactSolution::new(
                &Params {
                    h: -1.0,
                    ..p.clone()
                },
                ElectrodeProfile::Uniform,
                m,
            )
            .unwrap_err()
            .to_string(),
            "`h`",
        ),
    ];
    let ex = ExactSolution::new(&p, ElectrodeProfile::Uniform, m).unwrap();
    let v = VoltageInput::Constant { value: 1.0 };
    let more = vec![
        (
            ex.field_hat(2.0 * p.h, 0.0, 0.0, C64::new(1.0, 0.0))
                .unwrap_err()
                .to_string(),
            "`x`",
        ),
        (
            ex.response(&Quantity::TotalCharge, &v, -1.0, TALBOT)
                .unwrap_err()
                .to_string(),
            "`t`",
        ),
        (
            ex.response(
                &Quantity::TotalCharge,
                &v,
                1.0,
                Inversion::Talbot { nodes: 1 },
            )
            .unwrap_err()
            .to_string(),
            "inversion.nodes",
        ),
        (
            ex.frequency_point(0.0, Coupling::PaperEq39, &Beam::new(1.0, 1.0).unwrap())
                .unwrap_err()
                .to_string(),
            "f_hz",
        ),
        (
            ex.moment_hat(
                0.0,
                C64::new(1.0, 0.0),
                Coupling::ChargeEigenstress {
                    alpha0: f64::INFINITY,
                },
            )
            .unwrap_err()
            .to_string(),
            "alpha0",
        ),
    ];
    for (msg, key) in cases.into_iter().chain(more) {
        assert!(msg.contains(key), "expected {key} in: {msg}");
    }
}

/// Table 1 frequency response: |Z| falls monotonically from the capacitive
/// limit (phase → −90°) to the bulk resistance (phase → 0) and the geometric
/// capacitance beyond K; higher modes charge faster than the 1D one.
#[test]
fn frequency_response_table1_shape() {
    let p = Params::default();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.5 },
        ModeCounts { ny: 1, nz: 65 },
    )
    .unwrap();
    let beam = Beam::from_params(&p, InertiaReading::Standard).unwrap();
    let rows = ex
        .frequency_sweep(1e-3, 1e6, 61, Coupling::PaperEq39, &beam)
        .unwrap();
    assert!(rows.windows(2).all(|w| w[1].z_abs_ohm < w[0].z_abs_ohm));
    assert!(rows[0].z_phase_deg < -89.0);
    let uni =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let eig = Coupling::ChargeEigenstress { alpha0: 1.0 };
    for f in [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0] {
        let u = uni.frequency_point(f, eig, &beam).unwrap();
        println!("uniform f = {f} Hz: |Z| = {:.6e} Ω, phase {:.4}°, q {:.4e} C/(m²V), tip(α0 = 1) {:.4e} m/V", u.z_abs_ohm, u.z_phase_deg, u.q_abs, u.tip_abs_m);
        let r = ex.frequency_point(f, Coupling::PaperEq39, &beam).unwrap();
        println!(
            "f = {f} Hz: |Z| = {:.6e} Ω, phase {:.4}°, q {:.4e} C/(m²V), tip {:.4e} m/V, {:.2}°",
            r.z_abs_ohm, r.z_phase_deg, r.q_abs, r.tip_abs_m, r.tip_phase_deg
        );
    }
    let t0 = ex.charging_time(0.0).unwrap().tau;
    let t1 = ex.charging_time((PI / p.l).powi(2)).unwrap().tau;
    assert!(t1 < t0, "{t1} vs {t0}");
}

/// ∬ î dA over the electrode (quadrature in z) = s·Q̂ (only mode (0, 0) carries net current).
#[test]
fn current_density_integrates_to_total_current() {
    let p = unit10();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::Linear { a_l: 0.4 },
        ModeCounts { ny: 1, nz: 9 },
    )
    .unwrap();
    let s = C64::new(0.0, 2.0);
    let r = Rule::composite(0.0, p.l, 16, 16);
    let total = r
        .nodes
        .iter()
        .zip(&r.weights)
        .fold(C64::default(), |a, (&z, &w)| {
            a + ex.current_density_hat(0.3, z, s).unwrap() * (w * p.w)
        });
    let want = ex.total_charge_hat(s) * s;
    assert!(
        (total - want).norm() < 1e-12 * want.norm(),
        "{total} vs {want}"
    );
}
