//! The double-layer charging time of the physical FD family, two ways that
//! check each other, against the exact engine: the relaxation of the
//! electrode charge after a voltage step (backward Euler, inverted exactly
//! for its step error) and the slowest eigenvalue of the discrete 1D operator.

use ipmc3d::exact::{ElectrodeProfile as ExactProfile, ExactSolution, ModeCounts};
use ipmc3d::fd::diagnostics::electrode_charge_density;
use ipmc3d::fd::frequency::slowest_pole_1d;
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::fit::decay_time_backward_euler;
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// Table 1 values, 128 tanh cells with 2 nm first cells (the gap scene's
/// axis). Measured: step fit and eigenvalue agree to ~1e-10 (both are the
/// same discrete eigenvalue; the fit only sees round-off and the faster
/// modes, which decay by 1/(1 + K dt) ≈ 1/140 per step); both are within
/// ~1e-3 of the exact pole 0.1475683 s (the grid's discretisation error).
/// Tolerances: methods 1e-7 relative, exact 1e-2 relative.
#[test]
fn fd_charging_time_step_fit_equals_eigenvalue_and_exact() {
    let p = Params::default();
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(2e-9),
    };
    let g = Grid::new(&p, [128, 3, 3], [sp, Spacing::Uniform, Spacing::Uniform]).unwrap();
    let dt = 1.0 / 256.0;
    let times: Vec<f64> = (0..=200).map(|n| n as f64 * dt).collect();
    let o = RunOptions::new(Scheme::BackwardEuler, dt, times.clone());
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Step {
            value: 1.0,
            t0: 0.0,
        },
        electrodes: ElectrodeProfile::Uniform,
        electrode_field: None,
    };
    let s = integrate(&g, &p, fam, &o).unwrap();
    let q: Vec<f64> = (0..s.times.len())
        .map(|n| {
            electrode_charge_density(&g, &s.phi[n], &s.psi[n], p.kappa_e, Side::High).unwrap()
                [[1, 1]]
        })
        .collect();
    // Window 0.1–0.6 s: after ~10⁴ /K the fast modes are gone; the charge still moves by e^{-4}.
    let (a, b) = ((0.1 / dt) as usize, (0.6 / dt) as usize);
    let tau_fit = decay_time_backward_euler(&q[a..=b], dt).unwrap();
    let tau_eig = slowest_pole_1d(&g.x, &p).unwrap().tau;
    let ex = ExactSolution::new(&p, ExactProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
    let tau_exact = ex.charging_time(0.0).unwrap().tau;
    let methods = (tau_fit - tau_eig).abs() / tau_eig;
    let vs_exact = (tau_eig - tau_exact).abs() / tau_exact;
    assert!(
        methods < 1e-7,
        "fit {tau_fit} vs eigenvalue {tau_eig}: {methods:e}"
    );
    assert!(
        vs_exact < 1e-2,
        "eigenvalue {tau_eig} vs exact {tau_exact}: {vs_exact:e}"
    );
    assert!((tau_exact - 0.1475683).abs() < 1e-6, "{tau_exact}");
    eprintln!("tau fit {tau_fit} eig {tau_eig} exact {tau_exact}: methods {methods:e}, vs exact {vs_exact:e}");
}
