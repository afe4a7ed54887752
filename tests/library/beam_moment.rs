//! Moment profiles and their coordinate: material arc length vs deformed z;
//! tabulated input convergence; the blocking force.

use approx::assert_abs_diff_eq;
use ipmc3d::beam::{
    blocking_force, solve_arc_length, solve_z_form, Beam, Interpolation, MomentCoordinate,
    MomentProfile, Polynomial, Tabulated, Tolerance, Uniform,
};
use ipmc3d::convergence::{ConvergenceTable, RateFormula};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::Error;

fn tol() -> Tolerance {
    Tolerance::new(1e-12).unwrap()
}

/// M(c) = M0 (1 − c/L) (the shape of a tip-load moment). The two readings
/// differ because z(s) < s: the deflection gap |Δx|/L grows with the load as
/// (M0L/YI)³ at small loads (z − s = O(θ²)). Seen (M0L/YI: x/L material,
/// deformed, gap): 0.0125: 9.3e-9; 0.1: 0.033324, 0.033329, 4.8e-6; 0.5: 0.16548,
/// 0.16606, 5.8e-4; 1: 0.32391, 0.32813, 4.2e-3; 2: 0.59349, 0.61418, 2.1e-2.
/// Rates on 0.0125 … 0.1: 2.9999, 2.9997, 2.9988.
#[test]
fn moment_coordinate_gap_grows_cubically() {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let loads = [0.0125, 0.025, 0.05, 0.1, 0.5, 1.0, 2.0];
    let mut gaps = Vec::new();
    for a in loads {
        let p = Polynomial::new(vec![a, -a]).unwrap();
        let s = solve_arc_length(&beam, &p, MomentCoordinate::MaterialArcLength, &tol()).unwrap();
        let z = solve_arc_length(&beam, &p, MomentCoordinate::DeformedZ, &tol()).unwrap();
        let gap = (z.tip_x - s.tip_x).abs();
        eprintln!(
            "M0L/YI = {a}: x/L material {:.6}, deformed {:.6}, gap {gap:.3e}",
            s.tip_x, z.tip_x
        );
        gaps.push(gap);
    }
    assert!(gaps.windows(2).all(|w| w[1] > w[0]), "{gaps:?}");
    // The gap grows as load³: the order of the reciprocal gap per doubling of the load.
    let inv: Vec<f64> = gaps[..4].iter().map(|g| 1.0 / g).collect();
    let rates =
        ConvergenceTable::from_column("load", "1/gap", RateFormula::Log2, &loads[..4], &inv)
            .unwrap()
            .orders(0);
    eprintln!("small-load rates {rates:?}");
    assert!((rates[2] - 3.0).abs() <= 0.1, "{rates:?}");
    // Uniform moment: no difference at all.
    let u = Uniform::new(1.0).unwrap();
    let a = solve_arc_length(&beam, &u, MomentCoordinate::MaterialArcLength, &tol()).unwrap();
    let b = solve_arc_length(&beam, &u, MomentCoordinate::DeformedZ, &tol()).unwrap();
    assert_eq!(a.tip_x, b.tip_x);
}

/// A tabulated moment sampled from M = 1 + s − 2s² on n nodes: tip error vs
/// the exact profile falls at order 2 with linear interpolation (n = 8 … 64).
/// Errors seen 2.0e-3 … 3.2e-5, rates 2.0013, 2.0003, 2.0001.
#[test]
fn tabulated_linear_moment_tip_converges_order_two() {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let exact_p = Polynomial::new(vec![1.0, 1.0, -2.0]).unwrap();
    let exact =
        solve_arc_length(&beam, &exact_p, MomentCoordinate::MaterialArcLength, &tol()).unwrap();
    let errs: Vec<f64> = [8, 16, 32, 64]
        .iter()
        .map(|&n| {
            let c: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
            let m: Vec<f64> = c.iter().map(|&x| exact_p.moment(x)).collect();
            let t = Tabulated::new(c, m, Interpolation::Linear).unwrap();
            let sh =
                solve_arc_length(&beam, &t, MomentCoordinate::MaterialArcLength, &tol()).unwrap();
            (sh.tip_x - exact.tip_x).abs()
        })
        .collect();
    let n = [8.0, 16.0, 32.0, 64.0];
    let t = ConvergenceTable::from_column("n", "tip error", RateFormula::Log2, &n, &errs).unwrap();
    eprintln!("tabulated linear:\n{t}");
    assert!(t.is_monotone_decreasing(0));
    let last = t.last_order(0).unwrap();
    assert!((last - 2.0).abs() <= 0.1, "{:?}", t.orders(0));
}

/// Blocking force of a uniform moment: linear theory F_b = 3M/(2L) at small
/// κL; the nonlinear F_b rises above it as κL grows. Seen (κL: F_b L/M, outer
/// solves, |x(L)|/L): 1e-3: 1.500000008, 10, 8e-20; 0.3: 1.500684, 12, 8e-16;
/// 1: 1.507668, 13, 2e-13; 2: 1.531668, 14, 5e-13 (tip θ = 0.507, z/L = 0.983).
/// Without continuation a cold-started shooting at κL = 2 jumped to a looped
/// equilibrium (F_b L/M = 4.93, z_L = −0.29 L): the continuation is what this guards.
#[test]
fn blocking_force_uniform_moment_linear_limit_and_growth() {
    let beam = Beam::new(1.0, 1.0).unwrap();
    let mut prev = 1.5 - 1e-6;
    for kl in [1e-3, 0.3, 1.0, 2.0] {
        let u = Uniform::new(kl).unwrap();
        let b = blocking_force(&beam, &u, MomentCoordinate::MaterialArcLength, &tol()).unwrap();
        eprintln!("kL = {kl}: F_b L/M = {:.9}, linear 1.5, iterations {}, inner {}, |x(L)|/L = {:.1e}, tip z/L {:.6}, theta {:.6}",
            b.force / kl, b.iterations, b.tip.iterations, b.residual, b.tip.shape.tip_z, b.tip.shape.tip_theta);
        assert!(b.residual < 1e-10, "kL {kl}: residual {}", b.residual);
        if kl < 0.01 {
            assert_abs_diff_eq!(b.force / kl / 1.5, 1.0, epsilon = 1e-5);
        }
        assert!(
            b.force / kl > prev && b.tip.shape.tip_z > 0.9,
            "kL {kl}: {}",
            b.force / kl
        );
        prev = b.force / kl;
    }
}

/// M_zy(z, t) = Υ̃1 + Υ̃2 z + Υ̃3 cosh(α̂3 z) [paper Eq (55)], exact derivative and integral.
struct Eq55 {
    c1: f64,
    c2: f64,
    c3: f64,
    alpha3: f64,
}

impl MomentProfile for Eq55 {
    fn moment(&self, z: f64) -> f64 {
        self.c1 + self.c2 * z + self.c3 * (self.alpha3 * z).cosh()
    }
    fn derivative(&self, z: f64) -> f64 {
        self.c2 + self.c3 * self.alpha3 * (self.alpha3 * z).sinh()
    }
    fn integral(&self, z: f64) -> f64 {
        self.c1 * z + self.c2 * z * z / 2.0 + self.c3 * (self.alpha3 * z).sinh() / self.alpha3
    }
}

/// Stand-in for the model stage (src/model is another branch): Υ̃1..Υ̃3 of
/// [paper Eqs (56)–(58)] as printed (with their factor t), α̂1..α̂3 of Eqs (23)–(25),
/// K̂ = a², a_L = 0.5 (the crate defaults), at input voltage `v` and time `t`.
fn eq55_as_printed(p: &Params, v: f64, t: f64) -> Eq55 {
    let dv = p.derived().unwrap();
    let a_l = p.a_l.at(v);
    let theta = 1.0 / p.w;
    let alpha2 = p.mu / p.w * (1.0 - 1.0 / (p.mu * p.mu)).ln(); // Eq (24)
    let alpha3 = (2.0 * theta / p.l * (4.0 / (a_l * p.l * theta)).ln()).sqrt(); // Eq (25)
    let alpha1 = (dv.k_hat - alpha2 * alpha2 - alpha3 * alpha3).sqrt(); // Eq (23)
    let pref = p.kappa_e * p.sigma_0 * t / (p.faraday * dv.r_hat);
    let geo = 2.0 * p.h.powi(3) * p.w / 3.0;
    Eq55 {
        c1: pref * geo * (p.upsilon_hat_2 + p.upsilon_hat_5 * p.w / 2.0) * p.b_mnp, // Eq (56)
        c2: pref * geo * (p.upsilon_hat_6 * p.w) * p.b_mnp,                         // Eq (57)
        c3: pref * (2.0 * dv.k_hat * alpha3 * p.r_el / (alpha1 * alpha1 * alpha2))   // Eq (58)
            * (1.0 - alpha1 / (alpha1 * p.h).tanh())
            * (alpha2 * p.w / 2.0).tanh()
            * (a_l / (alpha3 * p.l).sinh() - 1.0 / (alpha3 * p.l).tanh())
            * v,
        alpha3,
    }
}

/// The paper's 2.3 V (Fig 6 sine peak, t = 1/(4·0.16 Hz) = 1.5625 s) through
/// Eq (55) as printed: the moment is dominated by Υ̃3 cosh(α̂3 z) (Υ̃1, Υ̃2 ~ 1e-29 N·m);
/// tips under both moment readings. Seen: Υ̃1 = 2.9e-30, Υ̃2 = 2.2e-33, Υ̃3 = 5.438e-5 N·m,
/// α̂3 = 80.10 1/m. Standard YI = 1.605e-6: ML/YI from 0.95 (clamp) to 4.52 (tip);
/// material reading tip x = 15.40 mm, z = 18.58 mm, θ = 1.970 rad (past vertical);
/// deformed-z reading x = 15.21 mm, z = 19.90 mm, θ = 1.623 rad: Δx = −0.19 mm,
/// Δθ = −0.35 rad. The z form refuses (slope → 90° before s = L). Eq 60 printed
/// (YI = 4.49e-8): θ(L) = 70.4 rad vs 33.9 rad — the strip coils 11 times.
#[test]
fn moment_readings_at_paper_2_3_volts() {
    let p = Params::default();
    let m = eq55_as_printed(&p, 2.3, 1.5625);
    eprintln!(
        "Upsilon~1..3 = {:.3e}, {:.3e}, {:.3e} N·m, alpha3 = {:.3} 1/m",
        m.c1, m.c2, m.c3, m.alpha3
    );
    assert!((m.c3 / 5.438e-5 - 1.0).abs() < 1e-3, "{}", m.c3);
    assert_abs_diff_eq!(m.alpha3, 80.104, epsilon = 1e-3);
    for reading in [InertiaReading::Standard, InertiaReading::Eq60Printed] {
        let beam = Beam::from_params(&p, reading).unwrap();
        eprintln!(
            "{}: YI = {:.4e}, M(0)L/YI = {:.3}, M(L)L/YI = {:.3}",
            reading.name(),
            beam.yi,
            m.moment(0.0) * p.l / beam.yi,
            m.moment(p.l) * p.l / beam.yi
        );
        let mut tips = Vec::new();
        for coord in MomentCoordinate::ALL {
            let s = solve_arc_length(&beam, &m, coord, &tol()).unwrap();
            eprintln!(
                "  {}: tip x = {:.4} mm, z = {:.4} mm, θ = {:.4} rad",
                coord.name(),
                s.tip_x * 1e3,
                s.tip_z * 1e3,
                s.tip_theta
            );
            tips.push(s);
        }
        eprintln!(
            "  difference deformed − material: Δx = {:.4} mm, Δθ = {:.4} rad",
            (tips[1].tip_x - tips[0].tip_x) * 1e3,
            tips[1].tip_theta - tips[0].tip_theta
        );
        assert!(tips[0].tip_theta > std::f64::consts::FRAC_PI_2);
        assert!(
            tips[0].tip_theta - tips[1].tip_theta > 0.3,
            "{}",
            reading.name()
        );
        let z = solve_z_form(&beam, &m, MomentCoordinate::MaterialArcLength, &tol());
        assert!(
            matches!(z, Err(Error::Domain { ref equation, .. }) if equation == "63"),
            "{}",
            reading.name()
        );
    }
}

/// The paper's closed form fed with the paper's own moment (Eq 55 as printed,
/// 2.3 V, Table 2, standard YI) is not evaluable at any time tried: before
/// t* = 556.6 s S is imaginary (Eq 66); after it the Printed reading's arcsin
/// argument (M + f)/YI is ≈ 2.2e4 at 600 s (Eq 67) and the Integrated reading has
/// P(0) = 0 (Eq 65). Seen: Eq (66) for t = 0.01 … 556 s, then 67 / 65 at 600 and 1000 s.
#[test]
fn closed_form_with_printed_moment_is_never_defined() {
    use ipmc3d::beam::closed_form::{MReading, PaperOmega};
    let p = Params::default();
    let yi = Beam::from_params(&p, InertiaReading::Standard).unwrap().yi;
    for t in [0.01, 0.5, 1.5625, 10.0, 100.0, 556.0, 600.0, 1000.0] {
        let m = eq55_as_printed(&p, 2.3, t);
        for reading in [MReading::Printed, MReading::Integrated] {
            let r = PaperOmega::new(&p, yi, &m, reading, t).and_then(|w| w.omega(p.l / 2.0));
            let eq = match r {
                Err(Error::Domain { equation, .. }) => equation,
                other => panic!(
                    "t = {t}, {}: expected a domain error, got {other:?}",
                    reading.name()
                ),
            };
            eprintln!("t = {t} s, {}: Eq ({eq})", reading.name());
            let expected = match (t < 556.57, reading) {
                (true, _) => "66",
                (false, MReading::Printed) => "67",
                (false, MReading::Integrated) => "65",
            };
            assert_eq!(eq, expected, "t = {t}, {}", reading.name());
        }
    }
}
