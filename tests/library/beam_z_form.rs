//! The paper's z form of Eq (63) with the tip by Eqs (71)–(72), against the
//! arc-length elastica; Eq (70) against Eq (71).

use approx::assert_abs_diff_eq;
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::z_form::omega_at_length;
use ipmc3d::beam::{
    solve_arc_length, solve_z_form, Beam, MomentCoordinate, Polynomial, Tolerance, Uniform,
};

/// A varying moment M(c) = M0 (1 + 2c/L − 3(c/L)²) (tip slope below 90°),
/// both coordinate readings: z form + Eq (71)–(72) vs arc length.
/// Agreement seen ~1e-12·L; asserted 1e-10·L (both integrate to rel 1e-12,
/// the z_L bisection sits on the 4th-order dense output).
#[test]
fn z_form_agrees_with_arc_length_varying_moment() {
    let (yi, l) = (1.6e-6, 0.028);
    let beam = Beam::new(yi, l).unwrap();
    let tol = Tolerance::new(1e-12).unwrap();
    for m0_kl in [0.1, 0.5, 0.9] {
        let m0 = m0_kl * yi / l;
        let p = Polynomial::new(vec![m0, 2.0 * m0 / l, -3.0 * m0 / (l * l)]).unwrap();
        for coord in MomentCoordinate::ALL {
            let a = solve_arc_length(&beam, &p, coord, &tol).unwrap();
            let z = solve_z_form(&beam, &p, coord, &tol).unwrap();
            let (dx, dz) = ((a.tip_x - z.tip_x).abs() / l, (a.tip_z - z.z_tip).abs() / l);
            eprintln!(
                "M0L/YI = {m0_kl}, {}: tip x/L {:.6}, |Δx|/L {dx:.1e}, |Δz|/L {dz:.1e}, θ {:.4}",
                coord.name(),
                a.tip_x / l,
                a.tip_theta
            );
            assert!(
                dx < 1e-10 && dz < 1e-10,
                "{} {m0_kl}: {dx:e} {dz:e}",
                coord.name()
            );
            assert_abs_diff_eq!(a.tip_theta, z.tip_theta, epsilon = 1e-9);
        }
    }
}

/// Uniform moment, κL = 0.05 … 0.95: Eq (71) gives the exact arc tip;
/// Eq (70) gives ω(L) = (1 − √(1 − (κL)²))/κ, which over-predicts, and the
/// relative gap (Eq70 − Eq71)/Eq71 grows monotonically with the deflection.
/// Seen (κL: δ/L by Eq 71, gap): 0.05: 0.0250, 8.3e-4; 0.1: 0.0500, 3.3e-3;
/// 0.3: 0.149, 3.1e-2; 0.6: 0.291, 0.145; 0.8: 0.379, 0.319; 0.95: 0.440, 0.644.
/// κL ≥ 1: ω(L) does not exist (the continuation turns vertical at z = 1/κ ≤ L).
#[test]
fn eq70_vs_eq71_gap_grows_with_deflection() {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let tol = Tolerance::new(1e-12).unwrap();
    let mut prev = 0.0;
    for kl in [0.05, 0.1, 0.3, 0.6, 0.8, 0.95] {
        let z = solve_z_form(
            &beam,
            &Uniform::new(kl).unwrap(),
            MomentCoordinate::DeformedZ,
            &tol,
        )
        .unwrap();
        let (x71, _, _) = circular_arc_tip(kl, 1.0);
        let w70 = omega_at_length(
            &beam,
            &Uniform::new(kl).unwrap(),
            MomentCoordinate::DeformedZ,
            &tol,
        )
        .unwrap()
        .unwrap();
        let exact70 = (1.0 - (1.0 - kl * kl).sqrt()) / kl;
        let gap = (w70 - z.tip_x) / z.tip_x;
        eprintln!("kL = {kl}: Eq71 δ/L = {:.6} (exact {x71:.6}), Eq70 ω(L)/L = {w70:.6}, relative gap {gap:.3e}", z.tip_x);
        assert_abs_diff_eq!(z.tip_x, x71, epsilon = 1e-11);
        assert!(
            (w70 - exact70).abs() < 1e-9 * exact70.max(1e-3),
            "kL {kl}: {w70} vs {exact70}"
        );
        assert!(gap > prev, "gap {gap} not above {prev}");
        prev = gap;
    }
    // Small-deflection limit of the gap: (κ³L³/8 + κ³L³/24)/(κL/2) = (κL)²/3 → 8.33e-4 at κL = 0.05.
    let z = solve_z_form(
        &beam,
        &Uniform::new(0.05).unwrap(),
        MomentCoordinate::DeformedZ,
        &tol,
    )
    .unwrap();
    let w70 = omega_at_length(
        &beam,
        &Uniform::new(0.05).unwrap(),
        MomentCoordinate::DeformedZ,
        &tol,
    )
    .unwrap();
    let gap = (w70.unwrap() - z.tip_x) / z.tip_x;
    assert!((gap / (0.05f64.powi(2) / 3.0) - 1.0).abs() < 0.01, "{gap}");
    let past = omega_at_length(
        &beam,
        &Uniform::new(1.2).unwrap(),
        MomentCoordinate::DeformedZ,
        &tol,
    );
    assert!(past.unwrap().is_none());
}
