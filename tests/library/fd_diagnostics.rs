//! FD diagnostics (`ipmc3d::fd::diagnostics`) against exact references: the
//! moment of a sampled closed-form field, and the electrode charge of the exact
//! 1D blocking (Debye) steady state.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::diagnostics::{electrode_charge_density, fd_moment};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::StressReading;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// h·a ≈ 5 (C⁻ lowered): the Debye layer is resolved by uniform grids.
fn moderate() -> Params {
    Params {
        h: 1e-4,
        w: 2e-4,
        l: 4e-4,
        c_minus: 1e-3,
        harmonics: 6,
        ..Params::default()
    }
}

/// ψ sampled from the model (σ from ∇ψ: the Eq-39 reading, for which
/// `moment_separable` is the exact Eq (51) of that ψ); max over the z nodes of
/// |M_FD − M_exact| / max |M_exact|.
/// Seen (n = 8 … 128): 1.80e-1, 4.94e-2, 1.33e-2, 3.46e-3, 8.82e-4; orders 1.86,
/// 1.89, 1.95, 1.97 (pre-asymptotic from the Debye layer, h·a ≈ 5).
#[test]
fn fd_moment_converges_order_two_sampled_model() {
    let p = moderate();
    let opts = ModelOptions {
        stress: StressReading::FromEq39,
        ..ModelOptions::default()
    };
    let m = Model::new(&p, VoltageInput::Constant { value: 1.0 }, opts).unwrap();
    let t = 0.5;
    let mut table = ConvergenceTable::new("n", &["moment"], RateFormula::Log2);
    for n in [8usize, 16, 32, 64, 128] {
        let g = Grid::uniform(&p, [n, n / 2, n]).unwrap();
        let (xs, ys, zs) = (g.x.nodes(), g.y.nodes(), g.z.nodes());
        let psi = m.grid(xs, ys, zs, t, true).unwrap();
        let got = fd_moment(&p, &g, &psi).unwrap();
        let want: Vec<f64> = zs
            .iter()
            .map(|&z| m.moment_separable(z, t).unwrap())
            .collect();
        let scale = want.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = got
            .iter()
            .zip(&want)
            .fold(0.0f64, |a, (g, w)| a.max((g - w).abs()))
            / scale;
        table.add_row(n as f64, &[err]).unwrap();
    }
    println!("{table}");
    assert!(table.is_monotone_decreasing(0));
    let last = table.last_order(0).unwrap();
    assert!((last - 2.0).abs() <= 0.1, "order {last}");
}

/// Exact blocking steady state at Table 1 values, φ = (V/2) sinh(ax)/sinh(ah),
/// ψ = a²φ, sampled on the tanh-graded (δ = 4) grid; exact electrode charge
/// q(±h) = ±κe (V/2) a coth(ah). Relative error on both electrodes.
/// Seen (nx = 100, 200, 400, 800): 5.28e-2, 1.31e-2, 3.26e-3, 8.13e-4 (both
/// sides equal); orders 2.011, 2.007, 2.003.
#[test]
fn electrode_charge_density_converges_order_two_debye() {
    let p = Params::default();
    let dv = p.derived().unwrap();
    let (a, h, v) = (dv.a, p.h, 2.0);
    // (V/2)·sinh(a x)/sinh(a h), overflow-safe for a·h ≈ 5e3.
    let debye = |x: f64| {
        0.5 * v * ((a * (x - h)).exp() - (-a * (x + h)).exp()) / (1.0 - (-2.0 * a * h).exp())
    };
    let coth = (1.0 + (-2.0 * a * h).exp()) / (1.0 - (-2.0 * a * h).exp());
    let exact = p.kappa_e * 0.5 * v * a * coth;
    let mut table = ConvergenceTable::new("nx", &["low", "high"], RateFormula::Log2);
    for nx in [100usize, 200, 400, 800] {
        let sp = [
            Spacing::Tanh {
                toward: Side::Both,
                stretch: Stretch::Factor(4.0),
            },
            Spacing::Uniform,
            Spacing::Uniform,
        ];
        let g = Grid::new(&p, [nx, 3, 3], sp).unwrap();
        let xs = g.x.nodes();
        let phi = ndarray::Array3::from_shape_fn(g.shape(), |(i, _, _)| debye(xs[i]));
        let psi = phi.mapv(|f| a * a * f);
        let mut row = [0.0; 2];
        for (c, (side, sign)) in [(Side::Low, -1.0), (Side::High, 1.0)].iter().enumerate() {
            let q = electrode_charge_density(&g, &phi, &psi, p.kappa_e, *side).unwrap();
            row[c] = q
                .iter()
                .fold(0.0f64, |m, q| m.max((q - sign * exact).abs()))
                / exact;
        }
        table.add_row(nx as f64, &row).unwrap();
    }
    println!("{table}");
    for c in 0..2 {
        assert!(table.is_monotone_decreasing(c));
        let last = table.last_order(c).unwrap();
        assert!((last - 2.0).abs() <= 0.1, "column {c}: order {last}");
    }
}
