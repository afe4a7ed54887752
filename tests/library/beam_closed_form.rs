//! The paper's closed form Eqs (64)–(69) checked against what it claims:
//! a solution of Eq (63) with the clamp ω(0) = ω′(0) = 0.

use approx::assert_abs_diff_eq;
use ipmc3d::beam::closed_form::{real_s_from, MReading, PaperOmega};
use ipmc3d::beam::{MomentProfile, Polynomial, Uniform};
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::Error;

/// M(z) = a·e^{z/ℓ} (ℓ [m]): the one family for which Eq (64) can solve Eq (63).
struct Exponential {
    a: f64,
    ell: f64,
}

impl MomentProfile for Exponential {
    fn moment(&self, z: f64) -> f64 {
        self.a * (z / self.ell).exp()
    }
    fn derivative(&self, z: f64) -> f64 {
        self.moment(z) / self.ell
    }
    fn integral(&self, z: f64) -> f64 {
        self.a * self.ell * ((z / self.ell).exp() - 1.0)
    }
}

fn yi_of(reading: InertiaReading) -> f64 {
    let p = Params::default();
    p.young * reading.inertia(p.h, p.w, p.l)
}

/// With Table 2 (k_f = 0.5, τ_f = 44 s) S² = (YI − f)(YI + f) < 0 until
/// t* = τ_f ln(k_f/YI): 556.57 s (standard YI = 1.605e-6 N·m²), 713.90 s
/// (Eq 60 printed, 4.49e-8), 207.68 s (Eq 60 integral, 4.46e-3). The error
/// names Eq (66), the time and S².
#[test]
fn closed_form_s_imaginary_until_t_star_table2() {
    let p = Params::default();
    let m = Uniform::new(-1e-9).unwrap();
    for (reading, t_star) in [
        (InertiaReading::Standard, 556.57),
        (InertiaReading::Eq60Printed, 713.90),
        (InertiaReading::Eq60Integral, 207.68),
    ] {
        let yi = yi_of(reading);
        let t = real_s_from(p.k_f, p.tau_f, yi);
        eprintln!(
            "{}: YI = {yi:.4e}, S real from t = {t:.3} s",
            reading.name()
        );
        assert!((t - t_star).abs() < 0.01, "{}: {t}", reading.name());
        let before = PaperOmega::new(&p, yi, &m, MReading::Printed, t - 0.5);
        match before {
            Err(Error::Domain {
                equation,
                detail,
                value,
            }) => {
                assert_eq!(equation, "66");
                assert!(detail.contains(&format!("t = {} s", t - 0.5)), "{detail}");
                assert!(value < 0.0);
            }
            _ => panic!("expected Eq (66) domain error before t*"),
        }
        assert!(PaperOmega::new(&p, yi, &m, MReading::Printed, t + 0.5).is_ok());
    }
}

/// Once S is real (t > t*), g = k_g e^{−t/0.07 s} has underflowed to 0, so
/// Eq (64) gives ω ≡ 0: the clamp holds trivially, but the Eq (63) residual
/// equals the whole curvature term M/YI (relative residual 1).
#[test]
fn closed_form_table2_collapses_to_zero_when_defined() {
    let p = Params::default();
    let yi = yi_of(InertiaReading::Standard);
    let t = real_s_from(p.k_f, p.tau_f, yi) + 1.0;
    let m = Polynomial::new(vec![-1e-8, -1e-7]).unwrap();
    let w = PaperOmega::new(&p, yi, &m, MReading::Printed, t).unwrap();
    assert_eq!(w.g, 0.0);
    let c = w.check(p.l, 32).unwrap();
    eprintln!("Table 2 at t = {t:.1} s: {c:?}");
    assert_eq!((c.omega0, c.slope0), (0.0, 0.0));
    assert_abs_diff_eq!(c.max_residual / c.curvature_scale, 1.0, epsilon = 1e-12);
}

/// The Integrated reading m = ∫₀^z M has m(0) = 0 for every moment, and
/// there f tan(q/2) = YI − S exactly, so P(0) = 0 and Ln(1/P(0)) = ∞ in the
/// denominator of Eq (64): refused as a domain error of Eq (65), for any t.
#[test]
fn closed_form_integrated_reading_singular_at_clamp() {
    let coeffs = (0.1, 1e9, 0.5, 1e9);
    for m in [0.2, -0.05] {
        let u = Uniform::new(m).unwrap();
        match PaperOmega::with_coefficients(coeffs, 1.0, &u, MReading::Integrated, 0.0) {
            Err(Error::Domain {
                equation, value, ..
            }) => {
                assert_eq!(equation, "65");
                assert!(value.abs() < 1e-15, "P(0) = {value}");
            }
            other => panic!("expected Eq (65) error, got ok = {}", other.is_ok()),
        }
    }
}

/// Differentiating Eq (64) gives ω′ = G S q′ (m + f)/m with G = g/(f Ln(1/P(0)) − g S q(0)),
/// while Eq (63) needs ω′ = tan q with (YI sin q)′ = M. Both hold only if
/// m′ = M and G S m′ = m: an exponential moment with rate 1/(GS). With the
/// Printed reading (m = M) that needs GS = 1 [1/m], i.e. g = f Ln(1/P(0))/(S(1 + q(0))),
/// and the clamp needs m(0) = −f. Then Eq (64) solves Eq (63): residual/scale
/// seen 2.2e-10 (the Richardson difference's rounding floor), clamp (0, 2e-16).
/// Change the rate by 10% or use a uniform moment and the relative residual is
/// O(0.1–1) (seen 0.17 and 1.00).
#[test]
fn closed_form_solves_eq63_only_for_tuned_exponential_moment() {
    let (yi, f, l): (f64, f64, f64) = (1.0, 0.1, 1.0);
    let s: f64 = ((yi - f) * (yi + f)).sqrt();
    let p0 = (yi - s) / (yi + s); // q(0) = 0
    let g = f * (1.0 / p0).ln() / s;
    let coeffs = (f, 1e300, g, 1e300); // t = 0: f(0) = k_f, g(0) = k_g
    let exact = Exponential { a: -f, ell: 1.0 };
    let w = PaperOmega::with_coefficients(coeffs, yi, &exact, MReading::Printed, 0.0).unwrap();
    let c = w.check(l, 32).unwrap();
    let rel = c.max_residual / c.curvature_scale;
    eprintln!("tuned exponential: {c:?}, relative residual {rel:.2e}");
    assert!(rel < 1e-8, "{rel}");
    assert!(c.omega0.abs() < 1e-15 && c.slope0.abs() < 1e-15);
    let detuned = Exponential { a: -f, ell: 1.1 };
    let uniform = Uniform::new(-f).unwrap();
    for (name, prof) in [
        ("detuned", &detuned as &dyn MomentProfile),
        ("uniform", &uniform),
    ] {
        let w = PaperOmega::with_coefficients(coeffs, yi, prof, MReading::Printed, 0.0).unwrap();
        let c = w.check(l, 32).unwrap();
        let rel = c.max_residual / c.curvature_scale;
        eprintln!("{name}: {c:?}, relative residual {rel:.2e}");
        assert!(rel > 0.05, "{name}: {rel}");
    }
}

/// A generic live case (f, g not underflowed, S real, Printed reading, linear
/// moment): neither the clamp nor Eq (63) holds. Seen: ω(0) = 0.203 m,
/// ω′(0) = 0.628, relative residual 1.37.
#[test]
fn closed_form_generic_moment_fails_clamp_and_eq63() {
    let m = Polynomial::new(vec![0.2, 0.3]).unwrap();
    let w =
        PaperOmega::with_coefficients((0.1, 1e300, 0.5, 1e300), 1.0, &m, MReading::Printed, 0.0)
            .unwrap();
    let c = w.check(1.0, 32).unwrap();
    eprintln!(
        "generic: {c:?}, relative residual {:.2e}",
        c.max_residual / c.curvature_scale
    );
    assert!(c.omega0.abs() > 1e-3 && c.slope0.abs() > 1e-3);
    assert!(c.max_residual / c.curvature_scale > 0.1);
}

/// Where Eq (64) is an exact clamped solution (the tuned exponential moment,
/// read at the deformed z as Eq 63 is written), its tips by Eq (71)–(72) and
/// Eq (70) must match the numerical z form and the arc-length elastica.
/// Seen: |Δδ| ≈ 1e-13 m, |Δz_L| ≈ 1e-13 m on L = 1 m (δ = −0.083 m).
#[test]
fn closed_form_tips_match_numerical_where_exact() {
    use ipmc3d::beam::z_form::omega_at_length;
    use ipmc3d::beam::{solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance};
    let (yi, f, l): (f64, f64, f64) = (1.0, 0.1, 1.0);
    let s = ((yi - f) * (yi + f)).sqrt();
    let g = f * ((yi + s) / (yi - s)).ln() / s;
    let m = Exponential { a: -f, ell: 1.0 };
    let w = PaperOmega::with_coefficients((f, 1e300, g, 1e300), yi, &m, MReading::Printed, 0.0)
        .unwrap();
    let (zl, d71) = w.tip_eq71(l).unwrap();
    let d70 = w.tip_eq70(l).unwrap();
    let beam = Beam::new(yi, l).unwrap();
    let tol = Tolerance::new(1e-12).unwrap();
    let zf = solve_z_form(&beam, &m, MomentCoordinate::DeformedZ, &tol).unwrap();
    let arc = solve_arc_length(&beam, &m, MomentCoordinate::DeformedZ, &tol).unwrap();
    let w70 = omega_at_length(&beam, &m, MomentCoordinate::DeformedZ, &tol)
        .unwrap()
        .unwrap();
    eprintln!(
        "Eq71: z_L {zl:.12} δ {d71:.12}; z form {:.12} {:.12}; arc {:.12} {:.12}; Eq70 {d70:.12} vs {w70:.12}",
        zf.z_tip, zf.tip_x, arc.tip_z, arc.tip_x
    );
    assert!((d71 - zf.tip_x).abs() < 1e-10 && (zl - zf.z_tip).abs() < 1e-10);
    assert!((d71 - arc.tip_x).abs() < 1e-10 && (zl - arc.tip_z).abs() < 1e-10);
    assert_abs_diff_eq!(d70, w70, epsilon = 1e-10);
}

/// Eq (67): at t* + 1 s (Table 2, standard YI) f/YI ≈ 0.977, so a moment of
/// 1e-7 N·m (0.06 YI/m) pushes (m + f)/YI past 1: refused, naming Eq (67), z and t.
#[test]
fn closed_form_arcsin_argument_outside_unit_interval_is_domain_error() {
    let p = Params::default();
    let yi = yi_of(InertiaReading::Standard);
    let t = real_s_from(p.k_f, p.tau_f, yi) + 1.0;
    let m = Polynomial::new(vec![0.0, 1e-5]).unwrap(); // M = 1e-5 z: m = M reaches 2.8e-7 at z = L
    let w = PaperOmega::new(&p, yi, &m, MReading::Printed, t).unwrap();
    match w.omega(p.l) {
        Err(Error::Domain {
            equation,
            detail,
            value,
        }) => {
            assert_eq!(equation, "67");
            assert!(
                detail.contains("z = 2.8e-2 m") && detail.contains(&format!("t = {t} s")),
                "{detail}"
            );
            assert!(value > 1.0, "{value}");
        }
        other => panic!("expected Eq (67) error, got {other:?}"),
    }
    assert!(w.omega(0.0).is_ok());
}
