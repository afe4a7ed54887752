//! Operators and solvers checked against each other: matrix-free vs `sprs`,
//! separable direct vs PCG (line and Jacobi preconditioners).

use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{integrate, laplacian, BoundaryFamily, RunOptions, Scheme, SolverChoice};
use ipmc3d::field::Field;
use ipmc3d::linalg::{
    assemble, prolong_into, restrict, AxisBc, LinearSolver, Pcg, PcgParams, Preconditioner,
    Separable,
};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::params::Params;
use ndarray::Array3;

/// Deterministic pseudo-random field in [−1, 1] (SplitMix64-style hash).
pub(crate) fn noise(shape: (usize, usize, usize), seed: u64) -> Array3<f64> {
    Array3::from_shape_fn(shape, |(i, j, k)| {
        let mut x = seed ^ ((i as u64) << 40) ^ ((j as u64) << 20) ^ k as u64;
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 31;
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

fn physical_like_grid(cells: [usize; 3]) -> (Params, Grid) {
    let p = Params::default();
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(4.0),
        },
        Spacing::Geometric {
            toward: Side::Low,
            stretch: Stretch::Factor(1.05),
        },
        Spacing::Uniform,
    ];
    let g = Grid::new(&p, cells, sp).unwrap();
    (p, g)
}

fn matvec(a: &sprs::CsMat<f64>, x: &[f64]) -> Vec<f64> {
    a.outer_iterator()
        .map(|row| row.iter().map(|(c, v)| v * x[c]).sum())
        .collect()
}

/// The separable solution of (αI − βL)u = r and its relative residual
/// ‖A u − W r‖/‖W r‖ in the `sprs`-assembled system (W the node volumes).
fn separable_residual(
    g: &Grid,
    bc: [AxisBc; 3],
    alpha: f64,
    beta: f64,
    r: &Array3<f64>,
) -> (Array3<f64>, f64) {
    let (us, _) = Separable::new(g, bc, alpha, beta)
        .unwrap()
        .solve(r)
        .unwrap();
    let a = assemble::assemble(g, bc, alpha, beta);
    let w = assemble::volumes(g, bc);
    let au = matvec(&a, us.as_slice().unwrap());
    let b: Vec<f64> = r.iter().zip(&w).map(|(r, w)| r * w).collect();
    let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let res = au
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
        / bn;
    (us, res)
}

/// Seen: max relative difference 3.2e-16 (Neumann, all nodes) and 2.4e-16
/// (Dirichlet stage operator): rounding only.
#[test]
fn laplacian_matrix_free_equals_sprs_graded() {
    let (_, g) = physical_like_grid([9, 7, 8]);
    let u = noise(g.shape(), 1);
    let mut lu = Array3::zeros(g.shape());
    laplacian::apply(&g, &u, &mut lu);
    let w = assemble::volumes(&g, [AxisBc::Neumann; 3]);
    let mlu: Vec<f64> = lu.iter().zip(&w).map(|(l, w)| l * w).collect();
    // All nodes, zero-flux closure: A = M·L (α = 0, β = −1).
    let a = assemble::assemble(&g, [AxisBc::Neumann; 3], 0.0, -1.0);
    let au = matvec(&a, u.as_slice().unwrap());
    let scale = mlu.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = au
        .iter()
        .zip(&mlu)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    println!(
        "neumann: max |A u − M L u| / max |M L u| = {:e}",
        diff / scale
    );
    assert!(diff <= 1e-12 * scale);
    // Dirichlet closure, stage operator: interior rows of M(αI − βL) on u with zero boundary.
    let bc = [AxisBc::Dirichlet; 3];
    let (alpha, beta) = (2.5, 1e-9);
    let ui = restrict(&u, bc);
    let mut uz = Array3::zeros(g.shape());
    prolong_into(&ui, &mut uz, bc);
    laplacian::apply(&g, &uz, &mut lu);
    let want: Vec<f64> = restrict(&(&uz * alpha - &(&lu * beta)), bc)
        .iter()
        .zip(assemble::volumes(&g, bc))
        .map(|(v, w)| v * w)
        .collect();
    let a = assemble::assemble(&g, bc, alpha, beta);
    let au = matvec(&a, ui.as_slice().unwrap());
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = au
        .iter()
        .zip(&want)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    println!("dirichlet stage: relative difference {:e}", diff / scale);
    assert!(diff <= 1e-12 * scale);
    // Symmetric to the last bit (built from face coefficients).
    let t = a.transpose_view().to_csr();
    assert!(a.iter().all(|(v, (r, c))| t.get(r, c) == Some(v)));
}

/// Seen on the Table 1 box (32×12×11 cells, x tanh δ = 4: cells ~1e4× thinner
/// across than in-plane; z uniform with 11 cells takes the even/odd dense path),
/// tol 1e-13: stage (dt = 1 s, K·θ ≈ 1e4) Jacobi 6 / line 2 iterations;
/// Poisson Jacobi 93 / line 7. Separable residual 1e-15 and 3e-15;
/// PCG solutions within 2.4e-13 of the separable one.
#[test]
fn separable_vs_pcg_agree_physical_box() {
    let (p, g) = physical_like_grid([32, 12, 11]);
    let k = p.derived().unwrap().k;
    let bc = [AxisBc::Dirichlet; 3];
    let th = ipmc3d::ode::trbdf2::TR_THETA; // θ = γΔt/2, dt = 1 s
    let cases = [("stage", 1.0 + th * k, th * p.d), ("poisson", 0.0, 1.0)];
    let r = restrict(&noise(g.shape(), 7), bc);
    for (name, alpha, beta) in cases {
        // The direct solution is exact: residual of the assembled system.
        let (us, res) = separable_residual(&g, bc, alpha, beta, &r);
        println!("{name}: separable residual {res:e}");
        assert!(res < 1e-11, "{name}: separable residual {res:e}");
        let mut iters = vec![];
        for pc in Preconditioner::ALL {
            let pcg = Pcg::new(
                &g,
                bc,
                alpha,
                beta,
                PcgParams {
                    preconditioner: pc,
                    tol: 1e-13,
                    max_iter: 20_000,
                },
            )
            .unwrap();
            let (up, info) = pcg.solve(&r).unwrap();
            let un = us.iter().map(|v| v * v).sum::<f64>().sqrt();
            let diff = (&up - &us).iter().map(|v| v * v).sum::<f64>().sqrt() / un;
            println!(
                "{name}: {} {} iterations, |u − u_sep|/|u_sep| = {diff:e}",
                pc.name(),
                info.iterations
            );
            // The error after a 1e-13 residual is bounded by cond·1e-13; observed ≤ 1e-9.
            assert!(diff < 1e-8, "{name} {}: {diff:e}", pc.name());
            iters.push(info.iterations);
        }
        assert!(
            iters[1] < iters[0],
            "{name}: line {} vs jacobi {}",
            iters[1],
            iters[0]
        );
        if name == "poisson" {
            assert!(
                iters[1] * 3 < iters[0],
                "{name}: line {} vs jacobi {}",
                iters[1],
                iters[0]
            );
        }
    }
}

/// The stale-scratch NaN of `peer_export --grid 8 384 384`: with a DST-I on *both*
/// in-plane axes, rustdct 0.7.1 read two stale scratch entries per line, a
/// residue that grew from line to line of a plane (round trip off by 1e125 on
/// 3×120×120 cells, inf on 8×384×384). Lengths whose FFT is not a power of two
/// showed it, so a small grid suffices: y 105 cells (FFT 210), z 120 (FFT 240),
/// both fast. Seen before the fix: round trip off by 3.4e15; after: round trip
/// 1.4e-15 (both closures), residual 6.3e-15 (Dirichlet), 6.9e-15 (Neumann).
#[test]
fn separable_exact_with_dst_on_both_in_plane_axes() {
    use ipmc3d::linalg::{transform_yz, Direction, Eigen1d};
    let p = Mms::unit_params(1.0, 1.0);
    let g = Grid::uniform(&p, [4, 105, 120]).unwrap();
    let n = AxisBc::Neumann;
    for bc in [[AxisBc::Dirichlet; 3], [AxisBc::Dirichlet, n, n]] {
        let (ey, ez) = (Eigen1d::new(&g.y, bc[1]), Eigen1d::new(&g.z, bc[2]));
        assert!(
            ey.is_fast() && ez.is_fast(),
            "{bc:?}: both axes on the DST/DCT path"
        );
        let r = restrict(&noise(g.shape(), 11), bc);
        let back = transform_yz(
            &transform_yz(&r, &ey, &ez, Direction::Forward),
            &ey,
            &ez,
            Direction::Inverse,
        );
        let trip = (&back - &r).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!("{bc:?}: round trip {trip:e}");
        assert!(trip < 1e-12, "{bc:?}: round trip {trip:e}");
        let (alpha, beta) = (1.0, 0.01);
        let (_, res) = separable_residual(&g, bc, alpha, beta, &r);
        println!("{bc:?}: separable residual {res:e}");
        // A direct solve: rounding only (the other separable tests see ~1e-15).
        assert!(res < 1e-11, "{bc:?}: separable residual {res:e}");
    }
}

/// The PCG path through `integrate` reproduces the separable run's MMS error.
/// Seen: 2.1320165113e-3 both (relative difference 3e-12); PCG-line took 847
/// iterations over 21 solves.
#[test]
fn integrate_pcg_matches_separable_mms() {
    let p = Mms::unit_params(1.0, 1.0);
    let f = Mms::new(&p, [3.0, 2.0, 2.5], [0.3, 0.5, 0.7], 1.0);
    let sp = [
        Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(2.0),
        },
        Spacing::Uniform,
        Spacing::Tanh {
            toward: Side::Low,
            stretch: Stretch::Factor(1.0),
        },
    ];
    let g = Grid::new(&p, [16, 12, 14], sp).unwrap();
    let mut errs = vec![];
    for solver in [
        SolverChoice::Separable,
        SolverChoice::Pcg(PcgParams {
            preconditioner: Preconditioner::Line,
            tol: 1e-13,
            max_iter: 1000,
        }),
    ] {
        let o = RunOptions::new(Scheme::TrBdf2, 0.02, vec![0.2]).with_solver(solver);
        let s = integrate(&g, &p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
        println!("{:?}: stats {:?}", solver, s.stats);
        errs.push(max_error(&g, &s.phi[0], 0.2, &|q| f.phi(q)).unwrap());
    }
    println!("errors {errs:?}");
    assert!(errs[0] > 1e-4);
    assert!((errs[1] / errs[0] - 1.0).abs() < 1e-8, "{errs:?}");
}

/// Separable, PCG-Jacobi and PCG-line give bitwise-equal solutions in 1- and
/// 2-thread rayon pools (every reduction is summed in a fixed chunk order).
/// Poisson problem on the physical-like box, 40×24×24 cells (≈ 2.2e4
/// unknowns, 6 chunks of the dot product); seen: all three bitwise equal.
#[test]
fn solvers_bitwise_equal_across_thread_counts() {
    let (_, g) = physical_like_grid([40, 24, 24]);
    let bc = [AxisBc::Dirichlet; 3];
    let r = restrict(&noise(g.shape(), 11), bc);
    let solve = |threads: usize, which: Option<Preconditioner>| -> (Vec<u64>, usize) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (u, info) = match which {
                None => Separable::new(&g, bc, 0.0, 1.0).unwrap().solve(&r).unwrap(),
                Some(pc) => {
                    let params = PcgParams {
                        preconditioner: pc,
                        tol: 1e-12,
                        max_iter: 20_000,
                    };
                    Pcg::new(&g, bc, 0.0, 1.0, params)
                        .unwrap()
                        .solve(&r)
                        .unwrap()
                }
            };
            (u.iter().map(|v| v.to_bits()).collect(), info.iterations)
        })
    };
    let cases = [
        None,
        Some(Preconditioner::Jacobi),
        Some(Preconditioner::Line),
    ];
    for which in cases {
        let (u1, it1) = solve(1, which);
        let (u2, it2) = solve(2, which);
        println!("{which:?}: iterations {it1} / {it2}");
        assert_eq!(it1, it2, "{which:?}");
        assert!(u1 == u2, "{which:?}: solutions differ across thread counts");
    }
}
