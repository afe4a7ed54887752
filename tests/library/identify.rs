//! Parameter identification on the exact engine: recovery, coverage of the
//! 1σ intervals, the non-identifiable combination below the geometric
//! corner, the typed failure, and the reduced-order rational fits.

use std::f64::consts::PI;

use ipmc3d::beam::Beam;
use ipmc3d::error::Error;
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, ModeCounts, Quantity, C64};
use ipmc3d::identify::rational::fit_rational;
use ipmc3d::identify::{
    fit, log_frequencies, synthetic_impedance, DataKind, Dataset, FitSetup, ForwardOptions,
    LmOptions,
};
use ipmc3d::params::{InertiaReading, Params};

const FREE: [&str; 3] = ["d", "kappa_e", "C_minus"];

/// Free d, κe, C⁻, started a factor ~2 off the truth.
fn setup(noise: Option<f64>) -> FitSetup {
    FitSetup {
        base: Params::default(),
        free: FREE.map(String::from).to_vec(),
        start: vec![
            ("d".into(), 2.0e-11),
            ("kappa_e".into(), 0.7e-6),
            ("C_minus".into(), 2000.0),
        ],
        noise,
        forward: ForwardOptions::default(),
        lm: LmOptions::default(),
    }
}

fn truth(key: &str) -> f64 {
    ipmc3d::identify::keys::get(&Params::default(), key).unwrap()
}

/// 1 % noise on 25 frequencies 10 mHz … 100 kHz (through K/2π ≈ 5.6 kHz):
/// every estimate within 3σ of the truth, χ²/dof within 1 ± 0.5 (48 dof:
/// its 1σ is √(2/47) = 0.21), the weakest direction identifiable.
#[test]
fn identify_recovers_synthetic_impedance_within_3_sigma() {
    let p = Params::default();
    let data = synthetic_impedance(
        &p,
        &ForwardOptions::default(),
        &log_frequencies(1e-2, 1e5, 25),
        0.01,
        2024,
    )
    .unwrap();
    let r = fit(&setup(Some(0.01)), &[data]).unwrap();
    for (i, k) in FREE.iter().enumerate() {
        let dev = (r.values[i] - truth(k)).abs() / r.std[i];
        assert!(
            dev < 3.0,
            "{k}: {} ± {} vs {}",
            r.values[i],
            r.std[i],
            truth(k)
        );
        assert!(
            r.std[i] / r.values[i] < 0.1,
            "{k} relative std {}",
            r.std[i] / r.values[i]
        );
    }
    assert!(
        (r.chi2_per_dof - 1.0).abs() < 0.5,
        "χ²/dof {}",
        r.chi2_per_dof
    );
    assert!(r.weakest.identifiable, "{}", r.weakest.sentence);
    assert!(r.history.windows(2).all(|w| w[1] <= w[0]));
}

/// Over 200 seeds (8 frequencies 10 mHz … 100 kHz, 1 % noise, 600
/// intervals), the 1σ intervals of ln p cover the truth in 60–76 % of the
/// cases (68.3 % expected; the binomial 1σ of 600 is 1.9 %, so the band is
/// ±4σ). Without `noise` the weights come from the residuals and the
/// coverage stays in the band too (Student-t with 13 dof: 66 % expected).
#[test]
fn identify_one_sigma_coverage_over_200_seeds() {
    let p = Params::default();
    let fs = log_frequencies(1e-2, 1e5, 8);
    for noise in [Some(0.01), None] {
        let (mut hit, mut total) = (0usize, 0usize);
        for seed in 0..200u64 {
            let d = synthetic_impedance(&p, &ForwardOptions::default(), &fs, 0.01, seed).unwrap();
            let r = fit(&setup(noise), &[d]).unwrap();
            for (i, k) in FREE.iter().enumerate() {
                let s_log = r.std[i] / r.values[i];
                hit += usize::from((r.values[i] / truth(k)).ln().abs() <= s_log);
                total += 1;
            }
        }
        let frac = hit as f64 / total as f64;
        eprintln!("1σ coverage (noise {noise:?}): {frac:.4} of {total}");
        assert!((0.60..=0.76).contains(&frac), "coverage {frac}");
    }
}

/// Below the geometric corner (10 mHz … 100 Hz ≪ K/2π ≈ 5.6 kHz) the
/// impedance fixes d·C⁻ and κe·C⁻ only: the weakest direction is
/// d·κe/C⁻ (exponents ±(1, 1, −1) to 0.05), flagged not identifiable.
#[test]
fn identify_flags_kappa_and_c_minus_below_the_geometric_corner() {
    let p = Params::default();
    let d = synthetic_impedance(
        &p,
        &ForwardOptions::default(),
        &log_frequencies(1e-2, 1e2, 25),
        0.01,
        5,
    )
    .unwrap();
    let r = fit(&setup(Some(0.01)), &[d]).unwrap();
    let e = &r.weakest.exponents;
    eprintln!(
        "band-limited weakest direction {e:?}, relative std {:e}",
        r.weakest.relative_std
    );
    assert!(!r.weakest.identifiable);
    assert!(r.weakest.relative_std > 0.3);
    for (got, want) in e.iter().zip([1.0, 1.0, -1.0]) {
        assert!((got.abs() - 1.0).abs() < 0.05, "{e:?}");
        assert!((got * want * e[0].signum()).signum() > 0.0, "{e:?}");
    }
    assert!(
        r.weakest.sentence.contains("kappa_e") && r.weakest.sentence.contains("not identifiable")
    );
}

/// A run that cannot converge in its iteration budget is a typed error with
/// its (finite, non-increasing) cost history — no estimate returned.
#[test]
fn identify_non_converging_run_is_a_typed_error_with_history() {
    let p = Params::default();
    let d = synthetic_impedance(
        &p,
        &ForwardOptions::default(),
        &log_frequencies(1e-2, 1e5, 12),
        0.01,
        3,
    )
    .unwrap();
    let mut s = setup(Some(0.01));
    s.lm.max_iterations = 2;
    match fit(&s, &[d]) {
        Err(Error::FitFailed {
            history,
            iterations,
            ..
        }) => {
            assert_eq!(iterations, 2);
            assert!(!history.is_empty() && history.iter().all(|c| c.is_finite()));
            assert!(history.windows(2).all(|w| w[1] <= w[0]));
        }
        other => panic!("expected FitFailed, got {other:?}"),
    }
}

/// A current trace (a 0.2 s ramp to 0.5 V, then held; 40 samples to 1 s)
/// from the exact engine with 1 % full-scale noise: d alone recovered within 3σ.
#[test]
fn identify_recovers_d_from_a_current_trace() {
    let p = Params::default();
    let opts = ForwardOptions::default();
    let ts: Vec<f64> = (0..40).map(|i| 0.025 * i as f64).collect();
    let vs: Vec<f64> = ts.iter().map(|t| 0.5 * (t / 0.2).min(1.0)).collect();
    let mut d = Dataset {
        kind: DataKind::Current,
        file: "ramp".into(),
        x: ts.clone(),
        a: vs,
        b: vec![0.0; ts.len()],
        lines: (2..42).collect(),
    };
    let clean = ipmc3d::identify::predict(&p, &d, &opts).unwrap();
    let full = clean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut g = ipmc3d::identify::Gaussian::new(11);
    d.b = clean.iter().map(|y| y + 0.01 * full * g.sample()).collect();
    let s = FitSetup {
        free: vec!["d".into()],
        start: vec![("d".into(), 3e-11)],
        ..setup(Some(0.01))
    };
    let r = fit(&s, &[d]).unwrap();
    assert!(
        (r.values[0] - p.d).abs() < 3.0 * r.std[0],
        "{} ± {}",
        r.values[0],
        r.std[0]
    );
}

fn band() -> (Vec<C64>, Vec<C64>) {
    let fs = log_frequencies(1e-3, 10.0, 41);
    let dense = log_frequencies(1e-3, 10.0, 401);
    let to_s = |f: &Vec<f64>| f.iter().map(|f| C64::new(0.0, 2.0 * PI * f)).collect();
    (to_s(&fs), to_s(&dense))
}

/// The exact impedance (uniform electrodes) by 3 poles (0 and two real):
/// max relative error over 1 mHz … 10 Hz (401 points) ≤ 1 %.
#[test]
fn reduced_order_impedance_within_one_percent() {
    let p = Params::default();
    let ex =
        ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let (s, dense) = band();
    let z = |s: &Vec<C64>| {
        s.iter()
            .map(|&v| ex.impedance(v).unwrap())
            .collect::<Vec<_>>()
    };
    let m = fit_rational(&s, &z(&s), 2, true).unwrap();
    let e = m.max_relative_error(&dense, &z(&dense));
    eprintln!("reduced-order Z: poles {:?}, error {e:e}", m.poles);
    assert!(e <= 0.01, "{e}");
}

/// The tip with the sheet-resistance electrode (1 Ω/□, Eq (39) coupling,
/// 64 modes) by 4 real poles: max relative error over 1 mHz … 10 Hz ≤ 1 %.
#[test]
fn reduced_order_sheet_tip_within_one_percent() {
    let p = Params::default();
    let ex = ExactSolution::new(
        &p,
        ElectrodeProfile::SheetResistance {
            ohm_per_square: 1.0,
        },
        ModeCounts { ny: 1, nz: 64 },
    )
    .unwrap();
    let beam = Beam::from_params(&p, InertiaReading::Standard).unwrap();
    let q = Quantity::Tip {
        coupling: Coupling::PaperEq39,
        beam,
    };
    let (s, dense) = band();
    let h = |s: &Vec<C64>| {
        s.iter()
            .map(|&v| ex.transfer(&q, v).unwrap())
            .collect::<Vec<_>>()
    };
    let m = fit_rational(&s, &h(&s), 4, false).unwrap();
    let e = m.max_relative_error(&dense, &h(&dense));
    eprintln!("reduced-order tip: poles {:?}, error {e:e}", m.poles);
    assert!(e <= 0.01, "{e}");
}
