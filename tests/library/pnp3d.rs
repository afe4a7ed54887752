//! The 3D nonlinear PNP driver against the 1D driver (uniform electrodes),
//! the linear physical FD (small V, attenuated electrodes), and its
//! conservation and positivity at 3 V.

use ipmc3d::fd::{ElectrodeProfile, Grid};
use ipmc3d::params::Params;
use ipmc3d::pnp::{Options3d, Pnp1d, Pnp3d, Scheme3d, StepOptions};
use ipmc3d::signal::VoltageInput;

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

#[test]
fn pnp3d_uniform_electrodes_equal_1d_driver() {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [200, 3, 4], 2e-9).unwrap();
    let (dt, steps, volts) = (2e-5, 4, 2.3);
    let input = VoltageInput::Constant { value: volts };
    let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Uniform).unwrap();
    let run3 = s3
        .run(&input, dt, steps, Scheme3d::TrBdf2, &Options3d::default())
        .unwrap();
    let s1 = Pnp1d::new(&p, &g.x).unwrap();
    let o1 = StepOptions {
        fixed_step: Some(dt),
        ..StepOptions::default()
    };
    let run1 = s1.run(&input, &[steps as f64 * dt], &o1).unwrap();
    let f1 = &run1.fields[0];
    let (nx, ny, nz) = s3.shape();
    let mut worst: (f64, f64) = (0.0, 0.0);
    for j in 0..ny {
        for k in 0..nz {
            let col =
                |u: &[f64]| -> Vec<f64> { (0..nx).map(|i| u[(i * ny + j) * nz + k]).collect() };
            worst.0 = worst.0.max(max_rel(&col(&run3.field.c), &f1.c));
            worst.1 = worst.1.max(max_rel(&col(&run3.field.phi), &f1.phi));
        }
    }
    let q3 = run3.samples.last().unwrap().q_upper / (p.w * p.l);
    let q1 = run1.samples[0].q_upper;
    println!(
        "3D vs 1D: c {:.3e}, phi {:.3e}, q {:.3e}; newton {}, krylov {} (max {} per newton)",
        worst.0,
        worst.1,
        (q3 / q1 - 1.0).abs(),
        run3.stats.newton_iterations,
        run3.stats.krylov_iterations,
        run3.stats.max_krylov_per_newton
    );
    // Seen: c 3.6e-12, ϕ 2.7e-11, q 8.6e-11; one GMRES iteration per Newton
    // iteration (the preconditioner is the exact Jacobian of a 1D state).
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9);
    assert_eq!(run3.stats.max_krylov_per_newton, 1);
}
