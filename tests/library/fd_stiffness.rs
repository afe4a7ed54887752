//! Stiffness: the per-step amplification of a discrete eigenmode for K·dt
//! from 1e-2 to 1e6. L-stable schemes damp it to 0, Crank–Nicolson's factor
//! tends to −1 (ringing), measured from runs, not assumed.

use ipmc3d::fd::manufactured::{Mms, SineMode};
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;

/// Stability function of the one-step schemes on y′ = λy, z = λdt.
fn r_one_step(s: Scheme, z: f64) -> Option<f64> {
    let g = ipmc3d::ode::trbdf2::GAMMA;
    match s {
        Scheme::BackwardEuler => Some(1.0 / (1.0 - z)),
        Scheme::CrankNicolson => Some((1.0 + z / 2.0) / (1.0 - z / 2.0)),
        Scheme::TrBdf2 => {
            let w = (1.0 - g) / (2.0 - g);
            let stage = (1.0 + g * z / 2.0) / (1.0 - g * z / 2.0);
            let c = 1.0 / (g * (2.0 - g));
            Some((c * stage - c * (1.0 - g).powi(2)) / (1.0 - w * z))
        }
        Scheme::Bdf2 => None,
    }
}

/// Seen (K·dt = 1e-2, 1, 1e2, 1e6): backward_euler 0.990, 0.493, 9.6e-3, 9.7e-7;
/// tr_bdf2 0.990, 0.339, −4.3e-2, −4.7e-6; crank_nicolson 0.990, 0.321, −0.962,
/// −0.999996; bdf2 (mean over 20 steps) 0.990, 0.444, 6.8e-2, 7.0e-4.
#[test]
fn scheme_amplification_stiff_limit() {
    // d small so that the mode's rate is ≈ −K: σ = dλ − K with dλ ≈ −0.03.
    let p = Mms::unit_params(1e-3, 1.0);
    let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
    let m = SineMode::new(&g, &p, [1, 1, 1]).unwrap();
    let probe = |s: &ndarray::Array3<f64>| s[[2, 2, 2]];
    let centre = m.psi(Point::new(0.0, 0.5, 0.5, 0.0)).unwrap();
    for scheme in Scheme::ALL {
        let mut last = f64::NAN;
        for e in -2..=6 {
            let kdt = 10f64.powi(e);
            let dt = kdt; // K = 1
            let z = m.sigma() * dt;
            let steps = if scheme == Scheme::Bdf2 { 20 } else { 1 };
            let o = RunOptions::new(scheme, dt, vec![dt * steps as f64]);
            let s = integrate(&g, &p, BoundaryFamily::Verification { field: &m }, &o).unwrap();
            let total = probe(&s.psi[0]) / centre;
            let factor = if steps == 1 {
                total
            } else {
                total.abs().powf(1.0 / steps as f64)
            };
            println!("{} K·dt = {kdt:e}: factor {factor:e}", scheme.name());
            assert!(
                factor.abs() <= 1.0 + 1e-12,
                "{}: |factor| > 1",
                scheme.name()
            );
            if scheme == Scheme::Bdf2 && z < -5.0 {
                // Complex root pair of (3/2 − z)ρ² − 2ρ + 1/2 = 0: |ρ| = 1/√(3 − 2z);
                // 5 % covers the TR-BDF2 start-up step inside the 20-step mean.
                let rho = 1.0 / (3.0 - 2.0 * z).sqrt();
                assert!(
                    (factor / rho - 1.0).abs() < 0.05,
                    "bdf2: {factor} vs |ρ| = {rho}"
                );
            }
            if let Some(r) = r_one_step(scheme, z) {
                // The mode is exact in space, so only rounding separates them.
                assert!(
                    (factor - r).abs() <= 1e-9 * r.abs().max(1e-6),
                    "{}: {factor} vs R(z) = {r}",
                    scheme.name()
                );
            }
            last = factor;
        }
        if scheme.l_stable() {
            assert!(
                last.abs() < 2e-3,
                "{}: not damped at K·dt = 1e6: {last}",
                scheme.name()
            );
        } else {
            assert!(
                last < -0.9999,
                "{}: expected ringing → −1, got {last}",
                scheme.name()
            );
        }
    }
}
