//! The FD forward model of the fit ([`ipmc3d::identify::fd_forward`]) against
//! the exact forward on the same parameters (observed order under
//! refinement), and end-to-end fits of a tip trace by both forwards.
//!
//! The test problem (shared by the three tests): Table 1, uniform electrodes,
//! the charge-eigenstress coupling σ = α0ρ with α0 = 1e-3 Pa·m³/C (the
//! coupling-tips scene's illustrative scale; with uniform electrodes the
//! paper's Eq (39) coupling gives a tip ≡ 0), driven by a voltage ramping
//! 0 → 0.1 V over 0.1 s and then held, sampled every 25 ms for 1 s (41 samples,
//! ≈ 7 charging times τ = 0.148 s). The FD runs on a tanh grid toward both
//! electrodes with a fixed stretch δ = 5 (a fixed map, so halving every cell
//! is a true refinement; 64 cells put the first node 0.5 nm … 2 nm from the
//! electrode, inside the 17 nm Debye layer), 3 × 3 cells in y, z (the
//! solution is uniform there), TR-BDF2 at one step per sample (dt = 25 ms).

use std::time::Instant;

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::exact::{Coupling, ElectrodeProfile, ModeCounts};
use ipmc3d::fd::Scheme;
use ipmc3d::identify::fit::noise_sigmas;
use ipmc3d::identify::{
    fit, keys, predict, DataKind, Dataset, FdForward, FitResult, FitSetup, ForwardOptions,
    Gaussian, LmOptions, TraceEngine,
};
use ipmc3d::mesh::{Side, Spacing, Stretch};
use ipmc3d::params::Params;

/// Samples every 25 ms of the 0 → 0.1 V ramp over 0.1 s, then held.
fn ramp_hold(kind: DataKind) -> Dataset {
    let ts: Vec<f64> = (0..41).map(|i| 0.025 * i as f64).collect();
    Dataset {
        kind,
        file: "ramp-hold".into(),
        a: ts.iter().map(|t| 0.1 * (t / 0.1).min(1.0)).collect(),
        b: vec![0.0; ts.len()],
        lines: (2..43).collect(),
        x: ts,
    }
}

/// The exact forward of the test problem (uniform electrodes, charge eigenstress).
fn exact_forward() -> ForwardOptions {
    ForwardOptions {
        electrode: ElectrodeProfile::Uniform,
        modes: ModeCounts { ny: 1, nz: 1 },
        coupling: Coupling::ChargeEigenstress { alpha0: 1e-3 },
        ..ForwardOptions::default()
    }
}

/// The same forward with the traces from the FD on `nx` × 3 × 3 cells, step `dt` [s].
fn fd_forward(nx: usize, dt: f64) -> ForwardOptions {
    ForwardOptions {
        traces: TraceEngine::Fd(FdForward {
            cells: [nx, 3, 3],
            spacing: [
                Spacing::Tanh {
                    toward: Side::Both,
                    stretch: Stretch::Factor(5.0),
                },
                Spacing::Uniform,
                Spacing::Uniform,
            ],
            scheme: Scheme::TrBdf2,
            dt,
        }),
        ..exact_forward()
    }
}

/// max |y_FD − y_exact| over the samples, relative to the exact full scale.
fn forward_gap(p: &Params, data: &Dataset, nx: usize, dt: f64) -> f64 {
    let ex = predict(p, data, &exact_forward()).unwrap();
    let fd = predict(p, data, &fd_forward(nx, dt)).unwrap();
    let full = ex.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(full > 0.0);
    ex.iter()
        .zip(&fd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / full
}

/// The FD forward approaches the exact forward at the FD's order 2 for both
/// traces: x refined 32 → 128 cells under the fixed tanh map and dt with it
/// (25 → 6.25 ms; TR-BDF2 is order 2 too). The space error dominates: at
/// 128 cells quartering dt moves the tip gap by 8e-6 of full scale, and the
/// gap at dt = 25 ms (the FD-forward fit below) is 3.62e-3.
/// Seen: tip 5.85e-2 1.45e-2 3.61e-3 (orders 2.01 2.00);
/// current 2.86e-2 7.23e-3 1.81e-3 (orders 1.99 2.00).
#[test]
fn fd_forward_traces_converge_to_exact_forward_at_order_2() {
    let p = Params::default();
    for kind in [DataKind::Tip, DataKind::Current] {
        let data = ramp_hold(kind);
        let mut t = ConvergenceTable::new("nx", &["max gap / full scale"], RateFormula::CountRatio);
        for (nx, dt) in [(32usize, 0.025), (64, 0.0125), (128, 0.00625)] {
            t.add_row(nx as f64, &[forward_gap(&p, &data, nx, dt)])
                .unwrap();
        }
        let e = t.column(0);
        let order = t.last_order(0).unwrap();
        println!("{kind:?}: gaps {e:?}, orders {:?}", t.orders(0));
        assert!(t.is_monotone_decreasing(0), "{kind:?}: {e:?}");
        assert!((order - 2.0).abs() <= 0.1, "{kind:?}: order {order}, {e:?}");
        assert!(e[2] < 5e-3, "{kind:?}: 128 cells {e:?}");
    }
}

/// Synthetic tip trace of the exact engine at Table 1 with 1 % noise (of full
/// scale, seed 2026), and a fit of d and C⁻ started a factor ~2 off.
fn tip_fit(forward: ForwardOptions) -> (FitResult, Dataset) {
    let p = Params::default();
    let mut data = ramp_hold(DataKind::Tip);
    let clean = predict(&p, &data, &exact_forward()).unwrap();
    let full = clean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut g = Gaussian::new(2026);
    data.b = clean.iter().map(|y| y + 0.01 * full * g.sample()).collect();
    let setup = FitSetup {
        base: p.clone(),
        free: vec!["d".into(), "C_minus".into()],
        start: vec![("d".into(), 2.0e-11), ("C_minus".into(), 600.0)],
        noise: Some(0.01),
        forward,
        lm: LmOptions::default(),
    };
    (fit(&setup, &[data.clone()]).unwrap(), data)
}

/// The tip kind end to end on the exact forward: d and C⁻ from a tip trace
/// alone (the rise time fixes d·√(C⁻/κe), the held amplitude √(κe C⁻)),
/// each within 3σ of the truth, χ²/dof within 1 ± 0.6 (39 dof: 1σ = 0.23),
/// the weakest combination identifiable.
#[test]
fn identify_recovers_d_and_c_minus_from_a_tip_trace_within_3_sigma() {
    let (r, _) = tip_fit(exact_forward());
    let p = Params::default();
    let truth = [p.d, p.c_minus];
    for (i, &truth_i) in truth.iter().enumerate() {
        println!(
            "{}: {:e} ± {:e} (truth {:e}, {:.2}σ)",
            r.keys[i],
            r.values[i],
            r.std[i],
            truth_i,
            (r.values[i] - truth_i) / r.std[i]
        );
        assert!(
            (r.values[i] - truth_i).abs() < 3.0 * r.std[i],
            "{}: {} ± {} vs {}",
            r.keys[i],
            r.values[i],
            r.std[i],
            truth_i
        );
        assert!(r.std[i] / truth_i < 0.05, "{}: σ {}", r.keys[i], r.std[i]);
    }
    assert!(
        (r.chi2_per_dof - 1.0).abs() < 0.6,
        "χ²/dof {}",
        r.chi2_per_dof
    );
    assert!(r.weakest.identifiable, "{}", r.weakest.sentence);
}

/// The same data fitted with the FD forward on 128 × 3 × 3 cells at
/// dt = 25 ms: its estimates move from the exact-forward ones by the FD's
/// discretisation bias, and that bias is the Gauss–Newton projection of the
/// FD's forward gap δy = y_FD − y_exact at the truth:
/// Δθ ≈ −Cov(θ) J_wᵀ (δy/σ), J_w the weighted Jacobian of the exact forward
/// (central differences in ln p). Required: each observed ln-shift within
/// 15 % of the predicted one (what is left is the fit's nonlinearity and
/// the gap's own parameter dependence), and the FD estimates within 3σ of
/// the truth.
/// Seen: d 1.0658e-11 ± 1.38e-13 (truth +2.59σ, exact-forward fit +1.89σ),
/// C⁻ 1185.0 ± 5.8 (−2.60σ vs −1.01σ): ln-shifts +9.32e-3 (predicted
/// 8.85e-3; 0.72σ) and −7.65e-3 (predicted −7.53e-3; 1.57σ); 8 iterations,
/// 9–10 s on a loaded 2-core machine.
#[test]
fn identify_tip_trace_fd_forward_bias_is_the_projection_of_its_forward_gap() {
    let t = Instant::now();
    let (fd, data) = tip_fit(fd_forward(128, 0.025));
    let seconds = t.elapsed().as_secs_f64();
    let (ex, _) = tip_fit(exact_forward());
    let p = Params::default();
    let truth = [p.d, p.c_minus];
    // The predicted shift from the forward gap at the truth.
    let sig = noise_sigmas(&data, 0.01);
    let gap: Vec<f64> = predict(&p, &data, &fd_forward(128, 0.025))
        .unwrap()
        .iter()
        .zip(predict(&p, &data, &exact_forward()).unwrap())
        .zip(&sig)
        .map(|((a, b), s)| (a - b) / s)
        .collect();
    let h: f64 = 1e-5;
    let jw: Vec<Vec<f64>> = ex
        .keys
        .iter()
        .map(|k| {
            let at = |f: f64| {
                let mut q = p.clone();
                keys::set(&mut q, k, keys::get(&p, k).unwrap() * f).unwrap();
                predict(&q, &data, &exact_forward()).unwrap()
            };
            let (up, down) = (at(h.exp()), at((-h).exp()));
            up.iter()
                .zip(&down)
                .zip(&sig)
                .map(|((a, b), s)| (a - b) / (2.0 * h * s))
                .collect()
        })
        .collect();
    let jtg: Vec<f64> = jw
        .iter()
        .map(|col| col.iter().zip(&gap).map(|(a, b)| a * b).sum())
        .collect();
    for (i, &truth_i) in truth.iter().enumerate() {
        let predicted: f64 = -(0..2).map(|j| ex.cov_log[i][j] * jtg[j]).sum::<f64>();
        let observed = (fd.values[i] / ex.values[i]).ln();
        println!(
            "{}: fd {:e} ± {:e}, exact {:e} ± {:e}: ln-shift {observed:.4e} (predicted {predicted:.4e}) = {:.2}σ; truth {:.2}σ ({seconds:.1} s, {} iterations)",
            fd.keys[i],
            fd.values[i],
            fd.std[i],
            ex.values[i],
            ex.std[i],
            observed * ex.values[i] / ex.std[i],
            (fd.values[i] - truth_i) / fd.std[i],
            fd.iterations
        );
        assert!(
            (observed - predicted).abs() <= 0.15 * predicted.abs(),
            "{}: shift {observed} vs predicted {predicted}",
            fd.keys[i]
        );
        assert!(
            (fd.values[i] - truth_i).abs() < 3.0 * fd.std[i],
            "{}: {} ± {} vs {}",
            fd.keys[i],
            fd.values[i],
            fd.std[i],
            truth_i
        );
    }
}
