//! The physical family with the model's traces on every face
//! (`BoundaryFamily::PhysicalTraces`): the closed form's U1 is a steady state
//! of that problem's continuum limit exactly (∇²U1 = K̂U1 = a²U1 by Eq 26,
//! so ψ − a²φ = 0: no ion flux anywhere), so the FD steady state converges
//! to it at the order of the operator, 2; the discrete charge is conserved.

use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::fd::{integrate, steady_state_traces, BoundaryFamily, RunOptions, Scheme};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::params::Params;
use ipmc3d::signal::VoltageInput;

/// series-limit's box and C⁻ (a·h ≈ 5.3, the layers resolvable on a uniform
/// grid); Υ = 0, so U2 = 0 and φ_model = U1.
fn params() -> Params {
    Params {
        h: 1e-4,
        w: 2e-4,
        l: 4e-4,
        c_minus: 1e-3,
        harmonics: 1,
        ..Params::default()
    }
}

/// max |φ_FD − U1|/(V/2) over the nodes at the FD steady state, the
/// relative charge |Σ Vψ|/Σ V|ψ|, the CG iterations per stage, and the
/// largest difference of the run's end state from the direct steady state
/// (`steady_state_traces`), φ over V/2 and ψ over max |ψ|.
fn steady_error(cells: [usize; 3]) -> (f64, f64, f64, f64) {
    let p = params();
    let dv = p.derived().unwrap();
    let v = 1.0;
    let model = Model::new(
        &p,
        VoltageInput::Constant { value: v },
        ModelOptions {
            z_factor: ZFactorReading::CornerConsistent,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    let g = Grid::uniform(&p, cells).unwrap();
    // Backward Euler with dt = 20·h/(a d), 20 times the double-layer charging
    // time: after 12 steps the slowest mode is down by 21^−12 ≈ 1e-16; the BE
    // fixed point is the discrete steady state itself.
    let dt = 20.0 * p.h / (dv.a * p.d);
    let o = RunOptions::new(Scheme::BackwardEuler, dt, vec![12.0 * dt]);
    let s = integrate(&g, &p, BoundaryFamily::PhysicalTraces { field: &model }, &o).unwrap();
    let (xs, ys, zs) = (g.x.nodes(), g.y.nodes(), g.z.nodes());
    let mut err = 0.0f64;
    for ((i, j, k), &ph) in s.phi[0].indexed_iter() {
        let ex = model.phi(Point::new(xs[i], ys[j], zs[k], 0.0)).unwrap();
        err = err.max((ph - ex).abs());
    }
    let (vx, vy, vz) = (g.x.volumes(), g.y.volumes(), g.z.volumes());
    let (mut q, mut qa) = (0.0, 0.0);
    for ((i, j, k), &ps) in s.psi[0].indexed_iter() {
        let w = vx[i] * vy[j] * vz[k];
        q += w * ps;
        qa += w * ps.abs();
    }
    let per_stage = s.stats.linear_iterations as f64 / s.stats.linear_solves as f64;
    let (phi_d, psi_d) = steady_state_traces(&g, &p, &model, 0.0).unwrap();
    let psi_max = psi_d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut direct = 0.0f64;
    for (a, b) in phi_d.iter().zip(s.phi[0].iter()) {
        direct = direct.max((a - b).abs() / (0.5 * v));
    }
    for (a, b) in psi_d.iter().zip(s.psi[0].iter()) {
        direct = direct.max((a - b).abs() / psi_max);
    }
    (err / (0.5 * v), q.abs() / qa, per_stage, direct)
}

/// Three levels, h halved each time: observed order 2 of the steady state
/// against the closed form. Measured: errors 7.75e-3, 2.13e-3, 5.47e-4,
/// orders 1.86 then 1.96 (a·Δx = 0.88, 0.44, 0.22 across the layers: the
/// coarsest pair is pre-asymptotic). Asserted: the last order within 0.06 of
/// 2, the first above 1.8, and the order rising toward 2.
#[test]
fn steady_state_converges_to_u1_at_order_2() {
    let levels = [[12, 6, 12], [24, 12, 24], [48, 24, 48]];
    let mut e = Vec::new();
    for c in levels {
        let (err, charge, iters, direct) = steady_error(c);
        eprintln!("cells {c:?}: max|φ_FD − U1|/(V/2) = {err:e}, |ΣVψ|/ΣV|ψ| = {charge:e}, CG iterations/stage {iters:.1}, run vs direct steady state {direct:e}");
        // The run's end state is the direct steady state: both solve the same
        // discrete equations (CG to 1e-12, 21^−12 of the slowest mode left).
        assert!(direct < 1e-9, "{c:?}: run vs direct {direct:e}");
        // Σ V f = (d a² − K) Σ V ψ with K = d a² (Eq 18): the charge stays at its
        // start value 0 up to the CG's and the solves' round-off.
        assert!(charge < 1e-9, "{c:?}: charge {charge:e}");
        e.push(err);
    }
    let levels: Vec<f64> = (0..e.len()).map(|k| k as f64).collect();
    let orders = ConvergenceTable::from_column("level", "error", RateFormula::Log2, &levels, &e)
        .unwrap()
        .orders(0);
    eprintln!("observed orders {orders:?}");
    assert!(orders[0] > 1.8, "{orders:?} from {e:?}");
    assert!(orders[1] > orders[0], "{orders:?} from {e:?}");
    assert!((orders[1] - 2.0).abs() < 0.06, "{orders:?} from {e:?}");
}
