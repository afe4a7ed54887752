//! The matrix-free x-line solver against the exact separable solver, and the
//! `Auto` choice between them: on the graded Table 1 box (off-line coupling
//! ~1e−8, the line solver is chosen and converges in a few passes) and on a
//! uniform grid where the coupling is of order one (Auto keeps the separable
//! solver; the line solver either converges to the same answer given enough
//! passes or stops with an error — never a wrong answer).

use ipmc3d::fd::manufactured::Mms;
use ipmc3d::fd::{integrate, BoundaryFamily, RunOptions, Scheme, SolverChoice};
use ipmc3d::field::Field;
use ipmc3d::linalg::{
    AxisBc, Line, LineParams, LinearSolver, Separable, SolverDecision, AUTO_MAX_BOUND,
};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::params::Params;
use ndarray::Array3;

use super::fd_solvers::noise;

/// max |a − b| / max |b|.
fn rel(a: &Array3<f64>, b: &Array3<f64>) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()));
    d / b.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

fn unknowns(g: &Grid, bc: [AxisBc; 3]) -> (usize, usize, usize) {
    let (nx, ny, nz) = g.shape();
    (
        bc[0].unknowns(nx).len(),
        bc[1].unknowns(ny).len(),
        bc[2].unknowns(nz).len(),
    )
}

/// The TR stage of TR-BDF2 at dt = 1 ms on the graded box (the bench's operator).
fn graded(cells: [usize; 3]) -> (Grid, f64, f64) {
    let p = Params::default();
    let g = Grid::electrode_graded(&p, cells, 5e-9).unwrap();
    let k = p.derived().unwrap().k;
    let th = 1e-3 * ipmc3d::ode::trbdf2::TR_THETA;
    (g, 1.0 + th * k, th * p.d)
}

#[test]
fn graded_line_agrees_with_separable_and_auto_picks_it() {
    let (g, a, b) = graded([96, 16, 150]);
    for bc in [
        [AxisBc::Dirichlet; 3],
        [AxisBc::Dirichlet, AxisBc::Neumann, AxisBc::Neumann],
    ] {
        let r = noise(unknowns(&g, bc), 7);
        let (us, _) = Separable::new(&g, bc, a, b).unwrap().solve(&r).unwrap();
        let line = Line::new(&g, bc, a, b, LineParams::default()).unwrap();
        let (ul, info) = line.solve(&r).unwrap();
        let e = rel(&ul, &us);
        eprintln!(
            "{bc:?}: line vs separable {e:e}, {info:?}, {:?}",
            line.coupling()
        );
        // tol 1e-12 on the residual bound; the error is below it times ‖A⁻¹‖·‖r‖/‖u‖ ~ 1.
        assert!(e <= 1e-10, "{bc:?}: line vs separable {e:e}");
        assert!(
            info.residual <= 1e-12 && info.iterations <= 4,
            "{bc:?}: {info:?}"
        );
        // Every line shares one factorisation: uniform in y and z, and a
        // Neumann face row has half the dual cell and one face, the same
        // c = 2/Δ² as an interior row.
        assert_eq!(line.factorisations(), 1, "{bc:?}");
        // q ≈ 1e−7: q² ≤ 1e−12, so the a priori bound promises two passes.
        assert_eq!(line.passes_bound(), Some(2), "{bc:?}");
        let d = SolverDecision::decide(&g, bc, a, b).unwrap();
        assert_eq!(d.solver, "line", "{}", d.reason);
        assert!(
            d.coupling.ratio < 1e-6 && d.coupling.bound <= AUTO_MAX_BOUND,
            "{d:?}"
        );
    }
}

#[test]
fn line_is_deterministic_across_thread_counts() {
    let (g, a, b) = graded([48, 8, 140]);
    let bc = [AxisBc::Dirichlet; 3];
    let r = noise(unknowns(&g, bc), 3);
    let line = Line::new(&g, bc, a, b, LineParams::default()).unwrap();
    let run = |n: usize| {
        let tp = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        tp.install(|| line.solve(&r).unwrap().0)
    };
    assert_eq!(run(1), run(3));
}

#[test]
fn uniform_strong_coupling_auto_keeps_separable_and_line_never_lies() {
    let p = Params {
        h: 0.5,
        w: 1.0,
        l: 1.0,
        ..Params::default()
    };
    let g = Grid::uniform(&p, [24, 24, 24]).unwrap();
    let bc = [AxisBc::Dirichlet; 3];
    let (a, b) = (1.01, 0.01);
    let d = SolverDecision::decide(&g, bc, a, b).unwrap();
    assert_eq!(d.solver, "separable", "{}", d.reason);
    // β·(4/Δ²) against α: the bound is close to 1 here.
    assert!(d.coupling.bound > 0.5, "{d:?}");
    let r = noise(unknowns(&g, bc), 11);
    let (us, _) = Separable::new(&g, bc, a, b).unwrap().solve(&r).unwrap();
    // Few passes: a clear NoConvergence, not a wrong answer.
    let short = Line::new(
        &g,
        bc,
        a,
        b,
        LineParams {
            tol: 1e-12,
            max_iter: 5,
        },
    )
    .unwrap();
    let err = short.solve(&r).unwrap_err().to_string();
    assert!(err.contains("did not converge"), "{err}");
    // Enough passes: line-Jacobi contracts (a regular splitting of an
    // M-matrix) and reaches the separable answer.
    let long = Line::new(
        &g,
        bc,
        a,
        b,
        LineParams {
            tol: 1e-12,
            max_iter: 20_000,
        },
    )
    .unwrap();
    let (ul, info) = long.solve(&r).unwrap();
    let e = rel(&ul, &us);
    assert!(
        e <= 1e-10 && info.iterations > 20,
        "line vs separable {e:e}, {info:?}"
    );
}

#[test]
fn auto_run_matches_separable_run() {
    // Manufactured verification run: Auto (line stages on this anisotropic
    // box, separable Poisson) against the all-separable run.
    let p = Params::default();
    let g = Grid::electrode_graded(&p, [32, 8, 12], 5e-9).unwrap();
    let field = Mms::new(&p, [2e3, 3e2, 2e2], [0.1, 0.2, 0.3], 0.0);
    let run = |s: SolverChoice| {
        let o = RunOptions::new(Scheme::TrBdf2, 1e-3, vec![2e-3]).with_solver(s);
        integrate(
            &g,
            &p,
            BoundaryFamily::Verification {
                field: &field as &dyn Field,
            },
            &o,
        )
        .unwrap()
    };
    let (sa, ss) = (run(SolverChoice::Auto), run(SolverChoice::Separable));
    let e = rel(&sa.psi[0], &ss.psi[0]);
    assert!(e <= 1e-10, "auto vs separable run {e:e}");
    assert_eq!(sa.stats.solver, "auto");
    assert!(sa.stats.linear_iterations > 0, "{:?}", sa.stats);
}

/// The Table 1 box itself, 256×64×181 (the peer bench's graded stage,
/// 2.9 M unknowns): the fused two-pass solve against the separable
/// solution, and Auto's choice on it.
#[test]
fn table1_box_line_agrees_with_separable_to_1e_10() {
    let (g, a, b) = graded([256, 64, 181]);
    let bc = [AxisBc::Dirichlet; 3];
    let r = noise(unknowns(&g, bc), 5);
    let (us, _) = Separable::new(&g, bc, a, b).unwrap().solve(&r).unwrap();
    let line = Line::new(&g, bc, a, b, LineParams::default()).unwrap();
    let (ul, info) = line.solve(&r).unwrap();
    let e = rel(&ul, &us);
    eprintln!(
        "256x64x181: line vs separable {e:e}, {info:?}, {:?}",
        line.coupling()
    );
    assert!(e <= 1e-10, "line vs separable {e:e}");
    // Two passes (the bound q² ≈ 7e−15 ≤ 1e−12), one shared factorisation.
    assert_eq!(info.iterations, 2, "{info:?}");
    assert!(info.residual <= 1e-12, "{info:?}");
    assert_eq!(line.factorisations(), 1);
    let d = SolverDecision::decide(&g, bc, a, b).unwrap();
    assert_eq!(d.solver, "line", "{}", d.reason);
}

/// Graded in all three axes (y and z toward both faces too): the line
/// operators differ from row to row and from z point to z point, so the
/// factors are per (y class, z class) and the hot loop reads them per z. The
/// fused path (default tolerance, two passes) and the multi-pass iteration
/// (a tolerance below q², which the a priori bound cannot promise in two
/// passes) both meet the separable solution.
#[test]
fn fully_graded_line_classes_and_both_paths_agree_with_separable() {
    let p = Params::default();
    let t = |f: f64| Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(f),
    };
    let g = Grid::new(&p, [48, 12, 40], [t(5e-9), t(1e-4), t(1e-4)]).unwrap();
    let k = p.derived().unwrap().k;
    let th = 1e-3 * ipmc3d::ode::trbdf2::TR_THETA;
    let (a, b) = (1.0 + th * k, th * p.d);
    let bc = [AxisBc::Dirichlet; 3];
    let r = noise(unknowns(&g, bc), 9);
    let (us, _) = Separable::new(&g, bc, a, b).unwrap().solve(&r).unwrap();
    let fused = Line::new(&g, bc, a, b, LineParams::default()).unwrap();
    // More than one operator, at most one per (y row, z point).
    let (my, mz) = (unknowns(&g, bc).1, unknowns(&g, bc).2);
    let f = fused.factorisations();
    assert!(f > 1 && f <= my * mz, "{f}");
    let q = fused.coupling().bound;
    assert!(q * q <= 1e-12 && q > 1e-16, "{q:e}");
    let (uf, fi) = fused.solve(&r).unwrap();
    let multi = Line::new(
        &g,
        bc,
        a,
        b,
        LineParams {
            tol: (q * q) / 10.0,
            max_iter: 50,
        },
    )
    .unwrap();
    assert_eq!(multi.passes_bound(), None);
    let (um, mi) = multi.solve(&r).unwrap();
    let (ef, em) = (rel(&uf, &us), rel(&um, &us));
    eprintln!(
        "fully graded: fused {ef:e} {fi:?}, multi-pass {em:e} {mi:?}, q {q:e}, {f} factorisations"
    );
    assert!(
        ef <= 1e-10 && em <= 1e-10,
        "fused {ef:e}, multi-pass {em:e}"
    );
    assert!(fi.iterations <= 2 && mi.iterations >= 3, "{fi:?} {mi:?}");
}

/// Off-line coupling below the tolerance (q ≤ tol): one pass, u = M⁻¹r,
/// written straight from the slab buffer; it still meets the separable
/// solution, and its residual bound is the measured ‖N‖‖δ_0‖/‖r‖.
#[test]
fn one_pass_when_the_bound_is_below_tol() {
    let p = Params {
        h: 0.5,
        w: 1.0,
        l: 1.0,
        ..Params::default()
    };
    let g = Grid::uniform(&p, [16, 12, 10]).unwrap();
    let bc = [AxisBc::Dirichlet; 3];
    // ‖N‖∞ = β·(2/Δy² + 2/Δz²) ≈ 5e-14 against α = 1: q ≈ 5e-14 ≤ 1e-12.
    let (a, b) = (1.0, 1e-16);
    let line = Line::new(&g, bc, a, b, LineParams::default()).unwrap();
    assert_eq!(line.passes_bound(), Some(1), "{:?}", line.coupling());
    let r = noise(unknowns(&g, bc), 13);
    let (us, _) = Separable::new(&g, bc, a, b).unwrap().solve(&r).unwrap();
    let (ul, info) = line.solve(&r).unwrap();
    let e = rel(&ul, &us);
    assert!(e <= 1e-10, "{e:e}");
    assert!(
        info.iterations == 1 && info.residual > 0.0 && info.residual <= 1e-12,
        "{info:?}"
    );
}
