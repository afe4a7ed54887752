//! The FD ground truth driven by the closed-form model (verification family:
//! φ, ψ on the faces and at t = 0 from the model). The FD converges to the
//! model under refinement iff the model solves Eq (16).
//!
//! Seen (grids 8×4×4 → 16×8×8 → 32×16×16, moderate parameters a·h ≈ 5.3):
//! U1 alone, every z-factor reading: observed order ≈ 1.9–2.0 (each reading's
//! z-factor is an eigenfunction of ∂z², so ∇²U1 = K̂U1 holds for all three);
//! with U2 (Ψ = 2e3·x + 5e6·xz) the error does not fall at order 2: Eq 27
//! plateaus, the Gram projection 0.036 → 0.0086 → 0.016 (overall rate 0.6):
//! the series part does not solve Eq (16).

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::manufactured::max_error;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::coefficients::CoefficientReading;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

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

/// Max errors |φ_FD − φ_model| at t = 4 s on three grids (dt halves with h).
fn errors(p: &Params, opts: ModelOptions) -> [f64; 3] {
    let m = Model::new(p, VoltageInput::Constant { value: 1.0 }, opts).unwrap();
    let mut out = [0.0; 3];
    for (i, n) in [8usize, 16, 32].into_iter().enumerate() {
        let g = Grid::uniform(p, [n, n / 2, n / 2]).unwrap();
        let o = RunOptions::new(Scheme::TrBdf2, 8.0 / n as f64, vec![4.0]);
        let s = integrate(&g, p, BoundaryFamily::Verification { field: &m }, &o).unwrap();
        out[i] = max_error(&g, &s.phi[0], 4.0, &|q: Point| m.phi(q)).unwrap();
    }
    out
}

fn table(e: [f64; 3]) -> ConvergenceTable {
    ConvergenceTable::from_column("level", "max", RateFormula::Log2, &[0.0, 1.0, 2.0], &e).unwrap()
}

fn order(e: [f64; 3]) -> f64 {
    table(e).order_between(0, 1, 2)
}

#[test]
fn fd_converges_to_u1_for_every_z_reading() {
    let p = moderate();
    for z_factor in ZFactorReading::ALL {
        let e = errors(
            &p,
            ModelOptions {
                z_factor,
                ..ModelOptions::default()
            },
        );
        assert!(e[0] > e[1] && e[1] > e[2], "{}: {e:?}", z_factor.name());
        let q = order(e);
        assert!(
            (q - 2.0).abs() < 0.15,
            "{}: order {q}, errors {e:?}",
            z_factor.name()
        );
    }
}

#[test]
fn fd_does_not_converge_to_the_series_part() {
    let mut p = moderate();
    p.upsilon[0] = 2e3;
    p.upsilon[4] = 5e6;
    for coefficients in CoefficientReading::ALL {
        let opts = ModelOptions {
            z_factor: ZFactorReading::CornerConsistent,
            coefficients,
            ..ModelOptions::default()
        };
        let e = errors(&p, opts);
        // Overall rate over the two refinements: 2 for a solution of Eq (16).
        let q = table(e).order_between(0, 0, 2);
        assert!(q < 1.0, "{}: rate {q}, errors {e:?}", coefficients.name());
        // a plateau far above the U1-only discretisation error (~1e-3)
        assert!(e[2] > 1e-2, "{}: {e:?}", coefficients.name());
    }
}
