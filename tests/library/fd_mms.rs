//! Method of manufactured solutions: spatial order of the FD integrator.
//!
//! The manufactured field is stationary (β = 0) and the run is long enough
//! (T·(K + d·3π²) ≈ 30 e-folds of the slowest mode) that the solution at T is
//! the discrete steady state: the error measured is spatial only.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::manufactured::{l2_error, max_error, Mms};
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::Field;
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};

fn run(cells: usize, graded: bool) -> [f64; 4] {
    let p = Mms::unit_params(1.0, 1.0);
    let f = Mms::new(&p, [3.0, 2.0, 2.5], [0.3, 0.5, 0.7], 0.0);
    let spacing = if graded {
        [
            Spacing::Tanh {
                toward: Side::Both,
                stretch: Stretch::Factor(2.0),
            },
            // Total growth 8 over the axis at every level: a fixed smooth map.
            Spacing::Geometric {
                toward: Side::Low,
                stretch: Stretch::Factor(8f64.powf(1.0 / cells as f64)),
            },
            Spacing::Tanh {
                toward: Side::High,
                stretch: Stretch::Factor(1.5),
            },
        ]
    } else {
        [Spacing::Uniform; 3]
    };
    let g = Grid::new(&p, [cells; 3], spacing).unwrap();
    let o = RunOptions::new(Scheme::TrBdf2, 0.05, vec![1.0]);
    let s = integrate(&g, &p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
    let phi = |q| f.phi(q);
    let psi = |q| f.psi(q);
    [
        l2_error(&g, &s.phi[0], 1.0, &phi).unwrap(),
        max_error(&g, &s.phi[0], 1.0, &phi).unwrap(),
        l2_error(&g, &s.psi[0], 1.0, &psi).unwrap(),
        max_error(&g, &s.psi[0], 1.0, &psi).unwrap(),
    ]
}

fn check_order(graded: bool) -> Vec<[f64; 4]> {
    let levels = [8, 16, 32, 64];
    let errs: Vec<[f64; 4]> = levels.iter().map(|&n| run(n, graded)).collect();
    let names = ["phi L2", "phi Linf", "psi L2", "psi Linf"];
    for q in 0..4 {
        let n: Vec<f64> = levels.iter().map(|&n| n as f64).collect();
        let e: Vec<f64> = errs.iter().map(|e| e[q]).collect();
        let t = ConvergenceTable::from_column("n", names[q], RateFormula::Log2, &n, &e).unwrap();
        let rates = t.orders(0);
        println!(
            "graded={graded} {}: errors {:?} rates {:?}",
            names[q],
            errs.iter().map(|e| e[q]).collect::<Vec<_>>(),
            rates
        );
        assert!(t.is_monotone_decreasing(0), "{}: not monotone", names[q]);
        let last = rates[rates.len() - 1];
        assert!((last - 2.0).abs() <= 0.1, "{}: last rate {last}", names[q]);
    }
    errs
}

/// Seen (levels 8, 16, 32, 64): φ L2 rates 2.00 2.00 2.00, φ L∞ 1.97 2.00 2.00,
/// ψ L2 1.99 2.00 2.00, ψ L∞ 1.96 2.00 2.00.
#[test]
fn mms_spatial_order_uniform() {
    check_order(false);
}

/// Seen on the tanh/geometric/tanh graded grid: φ L2 2.08 2.00 2.00,
/// φ L∞ 1.96 1.93 2.00, ψ L2 2.04 2.00 2.00, ψ L∞ 1.90 1.96 2.00.
#[test]
fn mms_spatial_order_graded() {
    check_order(true);
}
