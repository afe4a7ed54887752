//! GMRES(m) (`ipmc3d::linalg::gmres`) on a nonsymmetric system with a known
//! solution: 2D upwind convection–diffusion on an n×n grid, b = A x*.

use ipmc3d::linalg::{dot, gmres, GmresParams};

/// −Δu + c·∂x u (first-order upwind), Dirichlet 0 outside, h = 1/(n+1).
/// Nonsymmetric; cell Péclet c·h/2 = 0.25 at n = 79, c = 40.
struct ConvDiff {
    n: usize,
    c: f64,
}

impl ConvDiff {
    fn h(&self) -> f64 {
        1.0 / (self.n as f64 + 1.0)
    }
    fn diag(&self) -> f64 {
        let h = self.h();
        4.0 / (h * h) + self.c / h
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let (n, h) = (self.n, self.h());
        let (d, o, w) = (self.diag(), -1.0 / (h * h), -self.c / h);
        for j in 0..n {
            for i in 0..n {
                let k = j * n + i;
                let mut s = d * x[k];
                if i > 0 {
                    s += (o + w) * x[k - 1];
                }
                if i + 1 < n {
                    s += o * x[k + 1];
                }
                if j > 0 {
                    s += o * x[k - n];
                }
                if j + 1 < n {
                    s += o * x[k + n];
                }
                y[k] = s;
            }
        }
    }
}

fn exact(n: usize) -> Vec<f64> {
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            (0.37 * i).sin() * (0.21 * j).cos() + 0.1 * (i - j) / n as f64
        })
        .collect()
}

/// The test system (n = 79, c = 40) and GMRES(restart) settings.
fn case(restart: usize, tol: f64, max_iter: usize) -> (ConvDiff, GmresParams) {
    let p = GmresParams {
        restart,
        tol,
        max_iter,
    };
    (ConvDiff { n: 79, c: 40.0 }, p)
}

fn solve(op: &ConvDiff, p: &GmresParams) -> (Vec<f64>, ipmc3d::linalg::GmresInfo, Vec<f64>) {
    let xs = exact(op.n);
    let mut b = vec![0.0; xs.len()];
    op.apply(&xs, &mut b);
    let dinv = 1.0 / op.diag();
    let mut x = vec![0.0; xs.len()];
    let info = gmres(
        &|u, v| op.apply(u, v),
        &|u, v| v.iter_mut().zip(u).for_each(|(v, u)| *v = dinv * u),
        &b,
        &mut x,
        p,
    )
    .unwrap();
    (x, info, xs)
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(a, b)| a - b).collect();
    (dot(&d, &d) / dot(b, b)).sqrt()
}

/// Converges to the true residual target and to x*: the error bound is
/// cond(A)·tol; cond(A) ≲ 4/(π²h²)·(1 + Pe) ≈ 4e3 here, so tol = 1e-11 gives
/// ≤ 4e-8, asserted as 1e-7.
#[test]
fn gmres_solves_nonsymmetric_system_to_its_residual_target() {
    let (op, p) = case(40, 1e-11, 4000);
    let (x, info, xs) = solve(&op, &p);
    assert!(info.converged, "{info:?}");
    assert!(info.residual <= 1e-11, "{info:?}");
    // The reported residual is the true one: recompute it.
    let mut ax = vec![0.0; x.len()];
    op.apply(&x, &mut ax);
    let mut b = vec![0.0; x.len()];
    op.apply(&xs, &mut b);
    let true_res = rel_diff(&ax, &b);
    assert!(
        (true_res - info.residual).abs() <= 1e-3 * info.residual + 1e-15,
        "reported {} vs recomputed {true_res}",
        info.residual
    );
    assert!(rel_diff(&x, &xs) < 1e-7, "error {}", rel_diff(&x, &xs));
}

/// An iteration cap below what the system needs is reported, not hidden.
#[test]
fn gmres_reports_non_convergence_honestly() {
    let (op, p) = case(10, 1e-12, 20);
    let (_, info, _) = solve(&op, &p);
    assert!(!info.converged);
    assert!(info.residual > 1e-12 && info.residual.is_finite());
    assert!(info.iterations <= 20, "{info:?}");
}

/// Bitwise the same iterate on 1 and 2 threads (6241 unknowns > one dot chunk).
#[test]
fn gmres_is_bitwise_deterministic_across_threads() {
    let (op, p) = case(20, 1e-9, 500);
    let run = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| solve(&op, &p).0)
    };
    let (a, b) = (run(1), run(2));
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}
