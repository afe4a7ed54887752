//! The beam solvers against exact references: the circular arc of a uniform
//! moment and the tip-loaded elastica [Bisshopp1945] by elliptic integrals.

use approx::assert_abs_diff_eq;
use ipmc3d::beam::reference::{circular_arc_tip, tip_load_elastica};
use ipmc3d::beam::{shoot_tip_load, solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};

/// κL from 1e-3 through 5 (curled past vertical at π/2 and past the clamp line at π).
const KAPPA_L: [f64; 8] = [1e-3, 0.1, 1.0, 1.5, 2.5, 3.0, 3.6, 5.0];

/// Uniform moment: θ = κs exactly, and the tip (x, z) agrees with the exact arc.
/// The error is measured relative to the chord 2 sin(κL/2)/κ, the size of the
/// tip vector; ≤ 1e-10 asked (measured ≤ ~3e-13 at rel = 1e-12).
#[test]
fn arc_length_uniform_moment_matches_circular_arc() {
    let l = 0.028;
    let yi = 1.6e-6;
    let beam = Beam::new(yi, l).unwrap();
    let tol = Tolerance::new(1e-12).unwrap();
    for kl in KAPPA_L {
        let kappa = kl / l;
        let shape = solve_arc_length(
            &beam,
            &Uniform::new(kappa * yi).unwrap(),
            MomentCoordinate::MaterialArcLength,
            &tol,
        )
        .unwrap();
        let (x, z, th) = circular_arc_tip(kappa, l);
        let chord = 2.0 * (kl / 2.0).sin().abs() / kappa;
        let ex = (shape.tip_x - x).abs() / chord;
        let ez = (shape.tip_z - z).abs() / chord;
        eprintln!(
            "kL = {kl}: rel err x {ex:.2e}, z {ez:.2e}, theta {:.2e}, steps {}",
            (shape.tip_theta - th).abs(),
            shape.stats.steps
        );
        assert!(ex <= 1e-10 && ez <= 1e-10, "kL = {kl}: {ex:e} {ez:e}");
        assert_abs_diff_eq!(shape.tip_theta, th, epsilon = 1e-12 * th.max(1.0));
    }
}

/// Tip load: shooting vs the elliptic-integral reference for α = PL²/(YI) ∈ [0.1, 10].
#[test]
fn shooting_tip_load_matches_elliptic_reference() {
    let beam = Beam::new(2.0, 0.5).unwrap();
    let tol = Tolerance::new(1e-12).unwrap();
    for alpha in [0.1, 0.5, 1.0, 2.0, 5.0, 10.0] {
        let p = alpha * beam.yi / beam.length.powi(2);
        let sol = shoot_tip_load(&beam, None, p, &tol).unwrap();
        let r = tip_load_elastica(alpha).unwrap();
        let ex = (sol.shape.tip_x / beam.length - r.x_over_l).abs();
        let ez = (sol.shape.tip_z / beam.length - r.z_over_l).abs();
        let et = (sol.shape.tip_theta - r.theta).abs();
        eprintln!("alpha {alpha}: x/L {:.12} err {ex:.2e}, z err {ez:.2e}, theta err {et:.2e}, iters {}, residual {:.1e}", r.x_over_l, sol.iterations, sol.residual);
        assert!(ex < 1e-10 && ez < 1e-10 && et < 1e-10, "alpha {alpha}");
    }
}

/// Independent checks of the elliptic-integral reference itself:
/// [Bisshopp1945]'s table (α = 1: δ/L ≈ 0.302; α = 10: δ/L ≈ 0.81, 3 digits) and
/// 30-digit values from mpmath (ellipk/ellipf/ellipe with findroot on the same
/// equations, run once by hand: `python3 -c "import mpmath"` …), to 1e-13.
#[test]
fn tip_load_reference_matches_bisshopp_and_mpmath() {
    let mp = [
        (0.1, 0.033_295_319_268_174_33, 0.049_954_255_754_753_14),
        (1.0, 0.301_720_773_799_813_5, 0.461_351_949_711_879),
        (2.0, 0.493_457_480_396_711_8, 0.781_749_831_556_543),
        (5.0, 0.713_791_523_611_912_7, 1.215_368_117_611_681),
        (10.0, 0.810_609_024_880_296_5, 1.430_285_538_803_857),
    ];
    for (alpha, x, th) in mp {
        let r = tip_load_elastica(alpha).unwrap();
        assert!(
            (r.x_over_l - x).abs() < 1e-13,
            "alpha {alpha}: {} vs {x}",
            r.x_over_l
        );
        assert!(
            (r.theta - th).abs() < 1e-13,
            "alpha {alpha}: theta {} vs {th}",
            r.theta
        );
    }
    assert_abs_diff_eq!(
        tip_load_elastica(1.0).unwrap().x_over_l,
        0.302,
        epsilon = 5e-4
    );
    assert_abs_diff_eq!(
        tip_load_elastica(10.0).unwrap().x_over_l,
        0.81,
        epsilon = 5e-3
    );
}
