//! Temporal order of every scheme, with the spatial error removed:
//! (1) from a discrete eigenmode on a uniform grid (exact semi-discrete
//! solution e^{σt}); (2) from a non-eigenmode initial state on a graded grid,
//! against the exact-in-time propagator [`ipmc3d::fd::propagator::propagate`].

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::manufactured::{max_error, Mms, SineMode};
use ipmc3d::fd::{integrate, propagator, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::params::Params;

fn opts(scheme: Scheme, dt: f64, t: f64) -> RunOptions {
    RunOptions::new(scheme, dt, vec![t])
}

fn table(errs: &[f64]) -> ConvergenceTable {
    let level: Vec<f64> = (0..errs.len()).map(|i| i as f64).collect();
    ConvergenceTable::from_column("level", "error", RateFormula::Log2, &level, errs).unwrap()
}

fn rates(errs: &[f64]) -> Vec<f64> {
    table(errs).orders(0)
}

fn assert_order(name: &str, errs: &[f64], order: u32) {
    let r = rates(errs);
    println!("{name}: errors {errs:?} rates {r:?}");
    assert!(
        table(errs).is_monotone_decreasing(0),
        "{name}: not monotone {errs:?}"
    );
    let last = r[r.len() - 1];
    assert!(
        (last - order as f64).abs() <= 0.1,
        "{name}: last rate {last} vs declared {order}"
    );
}

/// Seen (dt = T/8 … T/64): backward_euler 1.01 1.01 1.00; bdf2 2.11 2.05 2.02;
/// tr_bdf2 2.03 2.01 2.01; crank_nicolson 2.00 2.00 2.00.
#[test]
fn scheme_temporal_order_eigenmode() {
    let p = Mms::unit_params(1.0, 1.0);
    let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
    let m = SineMode::new(&g, &p, [1, 1, 1]).unwrap();
    let t_end = 0.1; // σ ≈ −30: three e-folds
    for scheme in Scheme::ALL {
        let errs: Vec<f64> = [8, 16, 32, 64]
            .iter()
            .map(|&n| {
                let s = integrate(
                    &g,
                    &p,
                    BoundaryFamily::Verification { field: &m },
                    &opts(scheme, t_end / n as f64, t_end),
                )
                .unwrap();
                max_error(&g, &s.psi[0], t_end, &|q| m.psi(q)).unwrap()
            })
            .collect();
        assert_order(scheme.name(), &errs, scheme.order());
    }
}

/// ψ₀ = sin·sin·sin vanishing on the boundary, no forcing: not an eigenmode
/// of the graded operator, so every mode is excited.
struct Bump {
    p: Params,
}

impl Field for Bump {
    fn phi(&self, _p: Point) -> ipmc3d::error::Result<f64> {
        Ok(0.0)
    }
    fn psi(&self, q: Point) -> ipmc3d::error::Result<f64> {
        use std::f64::consts::PI;
        Ok(((q.x + self.p.h) * PI / (2.0 * self.p.h)).sin()
            * (q.y * PI / self.p.w).sin()
            * (2.0 * q.z * PI / self.p.l).sin())
    }
}

/// Seen: backward_euler 1.00 1.00 1.00; bdf2 2.10 2.05 2.02;
/// tr_bdf2 2.03 2.01 2.01; crank_nicolson 2.00 2.00 2.00.
#[test]
fn scheme_temporal_order_graded_vs_exact_propagator() {
    let p = Mms::unit_params(1.0, 1.0);
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(2.5),
        },
        Spacing::Geometric {
            toward: Side::High,
            stretch: Stretch::Factor(1.1),
        },
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, [12, 10, 9], sp).unwrap();
    let f = Bump { p: p.clone() };
    let t_end = 0.05;
    let sample = ndarray::Array3::from_shape_fn(g.shape(), |(i, j, k)| {
        f.psi(Point::new(
            g.x.nodes()[i],
            g.y.nodes()[j],
            g.z.nodes()[k],
            0.0,
        ))
        .unwrap()
    });
    let reference = propagator::propagate(&g, &p, &sample, t_end).unwrap();
    for scheme in Scheme::ALL {
        let errs: Vec<f64> = [8, 16, 32, 64]
            .iter()
            .map(|&n| {
                let s = integrate(
                    &g,
                    &p,
                    BoundaryFamily::Verification { field: &f },
                    &opts(scheme, t_end / n as f64, t_end),
                )
                .unwrap();
                (&s.psi[0] - &reference)
                    .iter()
                    .fold(0.0f64, |a, v| a.max(v.abs()))
            })
            .collect();
        assert_order(scheme.name(), &errs, scheme.order());
    }
}

/// Time-dependent Dirichlet data and forcing (MMS with β = 5): temporal order
/// on one fixed grid from successive differences |u_dt − u_dt/2| (dt = T/8 …
/// T/128), so the spatial error cancels. Checks the boundary lifting and the
/// forcing at every stage time.
/// Seen: backward_euler 1.02 1.02 1.01; bdf2 2.09 2.04 2.02; tr_bdf2 2.04 2.02 2.01;
/// crank_nicolson 2.00 2.00 2.00.
#[test]
fn scheme_temporal_order_time_dependent_boundary_data() {
    let p = Mms::unit_params(1.0, 1.0);
    let f = Mms::new(&p, [2.0, 1.5, 1.0], [0.3, 0.5, 0.7], 5.0);
    let g = Grid::uniform(&p, [8, 8, 8]).unwrap();
    let t_end = 0.2;
    let fam = BoundaryFamily::Verification { field: &f };
    for scheme in Scheme::ALL {
        let runs: Vec<ndarray::Array3<f64>> = [8, 16, 32, 64, 128]
            .iter()
            .map(|&n| {
                let s = integrate(&g, &p, fam, &opts(scheme, t_end / n as f64, t_end)).unwrap();
                s.phi[0].clone()
            })
            .collect();
        let diffs: Vec<f64> = runs
            .windows(2)
            .map(|w| (&w[0] - &w[1]).iter().fold(0.0f64, |a, v| a.max(v.abs())))
            .collect();
        assert_order(scheme.name(), &diffs, scheme.order());
    }
}
