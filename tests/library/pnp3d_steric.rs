//! The 3D nonlinear PNP with a Stern layer and the Bikerman steric limit on
//! the 2.3 V sine: near saturation (1 − νc ~ 1e-5 at the electrode) the
//! restarted GMRES of a Newton correction ends just above its 1e-10 target,
//! and the stage must still converge (the correction is an inexact-Newton
//! direction, see `pnp::newton3d`). Before, every split of the step failed
//! the same way and the run ended in `NewtonFailed`.

use ipmc3d::fd::{ElectrodeProfile, Scheme};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::pnp::{DoubleLayer, Options3d, Pnp3d, Run3d, Steric, Stern};
use ipmc3d::signal::VoltageInput;

const NU: f64 = 0.25;

/// The peer case `gap_sine_layer` (benches/peer/pnp3d_ref.rs) on `cells`,
/// `steps` TR-BDF2 steps over `horizon` seconds of the default sine.
fn run(cells: [usize; 3], horizon: f64, steps: usize) -> Run3d {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, cells, 2e-9).unwrap();
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) })
        .unwrap()
        .with_double_layer(DoubleLayer {
            stern: Some(Stern { delta: 1.0 }),
            steric: Some(Steric { nu: NU }),
            faradaic: None,
        })
        .unwrap();
    let mut o = Options3d::default();
    o.newton.tol = 1e-4;
    let dts = vec![horizon / steps as f64; steps];
    s3.run_steps(&VoltageInput::default(), &dts, Scheme::TrBdf2, &o)
        .unwrap()
}

/// About 100 s (two runs of 8 and 16 steps, ~40 step splits each: GMRES
/// also stalls outright on the first trial of a long step). Run with
/// `cargo test --release --test library pnp3d_steric -- --ignored`.
#[test]
#[ignore]
fn pnp3d_stern_steric_sine_completes_near_saturation() {
    let (cells, horizon) = ([32, 3, 4], 0.78125);
    let coarse = run(cells, horizon, 8);
    let fine = run(cells, horizon, 16);
    let free = |r: &Run3d| {
        r.field
            .c
            .iter()
            .fold(f64::INFINITY, |m, c| m.min(1.0 - NU * c))
    };
    let cmin = |r: &Run3d| r.field.c.iter().fold(f64::INFINITY, |m, c| m.min(*c));
    let mut dq: f64 = 0.0;
    let mut qmax: f64 = 0.0;
    for (k, s) in coarse.samples.iter().enumerate() {
        let f = &fine.samples[2 * k];
        assert!((s.t - f.t).abs() < 1e-12);
        dq = dq.max((s.q_upper - f.q_upper).abs());
        qmax = qmax.max(f.q_upper.abs());
    }
    // Completion implies 0 < c < 1/ν at every node after every step (the
    // driver refuses any other state); the final fields, measured:
    // 1 − νc ≥ 1.267e-5 (both runs agree to 4e-6), c ≥ 2e-15.
    for r in [&coarse, &fine] {
        assert!(
            cmin(r) > 0.0 && free(r) > 1e-6,
            "{:e} {:e}",
            cmin(r),
            free(r)
        );
    }
    assert!((free(&coarse) / free(&fine) - 1.0).abs() < 1e-3);
    // Halving the step moves the charge by 4.6e-3 of its peak (measured);
    // for order 2 the coarse run's error is ≈ 4/3 of that, below 1 %.
    assert!(dq / qmax < 1e-2, "{:e}", dq / qmax);
    eprintln!(
        "1 - nu c >= {:e} / {:e}, |dq|/max|q| {:e}, splits {} / {}",
        free(&coarse),
        free(&fine),
        dq / qmax,
        coarse.stats.step_splits,
        fine.stats.step_splits
    );
}
