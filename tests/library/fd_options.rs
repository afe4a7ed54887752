//! Input checks of the FD driver (typed errors naming the key and the rule)
//! and the probe output.

use ipmc3d::fd::manufactured::Mms;
use ipmc3d::fd::{
    integrate, BoundaryFamily, ElectrodeProfile, ProbePoint, RunOptions, Scheme, SolverChoice,
};
use ipmc3d::field::{Field, Point};
use ipmc3d::linalg::{PcgParams, Preconditioner};
use ipmc3d::mesh::Grid;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

fn base() -> RunOptions {
    RunOptions::new(Scheme::TrBdf2, 0.01, vec![0.0, 0.05])
}

#[test]
fn integrate_rejects_bad_options_with_key() {
    let p = Mms::unit_params(1.0, 1.0);
    let f = Mms::new(&p, [1.0, 1.0, 1.0], [0.1, 0.2, 0.3], 0.0);
    let g = Grid::uniform(&p, [6, 6, 6]).unwrap();
    let fam = BoundaryFamily::Verification { field: &f };
    let cases: Vec<(RunOptions, &str)> = vec![
        (
            RunOptions::new(Scheme::TrBdf2, -1.0, base().output_times),
            "`dt`",
        ),
        (
            RunOptions::new(Scheme::TrBdf2, f64::NAN, base().output_times),
            "`dt`",
        ),
        (
            RunOptions::new(Scheme::TrBdf2, base().dt, vec![0.015]),
            "output_times[0]",
        ),
        (
            RunOptions::new(Scheme::TrBdf2, base().dt, vec![0.05, 0.02]),
            "increasing",
        ),
        (
            RunOptions::new(Scheme::TrBdf2, base().dt, vec![]),
            "output_times",
        ),
        (
            base().with_probes(vec![ProbePoint {
                name: "out".into(),
                x: 0.7,
                y: 0.5,
                z: 0.5,
            }]),
            "probes[0] (out)",
        ),
        (
            base().with_solver(SolverChoice::Pcg(PcgParams {
                preconditioner: Preconditioner::Line,
                tol: 0.0,
                max_iter: 10,
            })),
            "solver.pcg.tol",
        ),
    ];
    for (o, key) in cases {
        let e = integrate(&g, &p, fam, &o).unwrap_err().to_string();
        assert!(e.contains(key), "expected {key} in: {e}");
    }
    // A grid on another box is refused.
    let other = Params {
        h: 0.25,
        ..p.clone()
    };
    let g2 = Grid::uniform(&other, [6, 6, 6]).unwrap();
    let e = integrate(&g2, &p, fam, &base()).unwrap_err().to_string();
    assert!(e.contains("grid.x"), "{e}");
    // A bad input signal of the physical family is refused.
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Sine {
            amplitude: 1.0,
            frequency: -1.0,
            phase: 0.0,
        },
        electrodes: ElectrodeProfile::Uniform,
        electrode_field: None,
    };
    let e = integrate(&g, &p, fam, &base()).unwrap_err().to_string();
    assert!(e.contains("input.frequency"), "{e}");
    // PCG is not offered for the coupled physical stage.
    let fam = BoundaryFamily::Physical {
        input: VoltageInput::Constant { value: 1.0 },
        electrodes: ElectrodeProfile::Uniform,
        electrode_field: None,
    };
    let o = base().with_solver(SolverChoice::Pcg(PcgParams {
        preconditioner: Preconditioner::Line,
        tol: 1e-10,
        max_iter: 10,
    }));
    let e = integrate(&g, &p, fam, &o).unwrap_err().to_string();
    assert!(
        e.contains("physical family") && e.contains("separable"),
        "{e}"
    );
}

#[test]
fn integrate_probes_track_the_field() {
    let p = Mms::unit_params(1.0, 1.0);
    let f = Mms::new(&p, [1.0, 1.5, 2.0], [0.1, 0.2, 0.3], 3.0);
    let g = Grid::uniform(&p, [24, 24, 24]).unwrap();
    let o = base().with_probes(vec![ProbePoint {
        name: "a".into(),
        x: 0.123,
        y: 0.456,
        z: 0.789,
    }]);
    let s = integrate(&g, &p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
    assert_eq!(s.times, vec![0.0, 0.05]);
    assert_eq!(s.stats.steps, 5);
    let pr = &s.probes[0];
    for (n, &t) in s.times.iter().enumerate() {
        let want = f.phi(Point::new(0.123, 0.456, 0.789, t)).unwrap();
        // Trilinear interpolation error ≈ Δ²|∇²φ|/8 ≈ (1/24)²·7.5·0.3/8 ≈ 5e-4, plus O(Δ²) FD error.
        assert!(
            (pr.phi[n] - want).abs() < 2e-3,
            "t = {t}: {} vs {want}",
            pr.phi[n]
        );
    }
    let json = serde_json::to_string(&s.stats).unwrap();
    assert!(json.contains("\"steps\":5"), "{json}");
}
