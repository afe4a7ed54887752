//! U1, the hyperbolic part of the potential \[paper Eq (21)\].
//!
//! ```text
//! U1 = (V_I/2) · sinh(α̂1x)/sinh(α̂1h)
//!      · ( ((1 − cosh α̂2W)/sinh α̂2W)·sinh α̂2y + cosh α̂2y )
//!      · Z(z)                                             (21)
//! ```
//!
//! with Z(z) per [`ZFactorReading`]. Every factor is evaluated in ratio form
//! ([`Mode::ratios`]): the y-factor is \[sinh α̂2(W − y) + sinh α̂2y\]/sinh α̂2W, the
//! corner-consistent z-factor \[a_L sinh α̂3z + sinh α̂3(L − z)\]/sinh α̂3L.
//! Each factor f obeys f″ = α²·f, so ∇²U1 = (α̂1² + α̂2² + α̂3²)·U1 = K̂·U1
//! exactly by Eq (26) — the derivatives here are analytic.

use super::hyperbolic::Mode;
use super::reading::ZFactorReading;
use super::wavenumbers::Wavenumbers;
use super::FieldValue;
use crate::error::{finite, Error, Result};
use crate::params::{Derived, Params};

/// U1 at one input voltage V_I (a_L and the α̂'s depend on it).
#[derive(Debug, Clone, Copy)]
pub struct U1 {
    v_half: f64,
    h: f64,
    w: f64,
    l: f64,
    a_l: f64,
    waves: Wavenumbers,
    reading: ZFactorReading,
    /// c3 = (a_L − c(α̂3L))/s(α̂3L), for the printed and Eq-53 readings.
    c3: f64,
}

impl U1 {
    /// U1 for input voltage `v` \[V\]; `p` validated.
    ///
    /// Fails with [`Error::Domain`] (Eq 21) when the reading has no real
    /// value: the printed z-factor c3·e^{α̂3z} is complex for α̂3² < 0 and
    /// singular for α̂3 = 0; a continued mode at a node (sin(βL) = 0).
    ///
    /// ```
    /// use ipmc3d::model::{reading::ZFactorReading, u1::U1};
    /// use ipmc3d::params::Params;
    /// let p = Params::default();
    /// let u1 = U1::new(&p, &p.derived().unwrap(), ZFactorReading::CornerConsistent, 2.0).unwrap();
    /// // Eq (19): φ(+h, 0, L) = a_L·V/2 = 0.5 V for a_L = 0.5.
    /// assert!((u1.eval(p.h, 0.0, p.l).unwrap().value - 0.5).abs() < 1e-12);
    /// ```
    pub fn new(p: &Params, d: &Derived, reading: ZFactorReading, v: f64) -> Result<Self> {
        let a_l = p.a_l.at(v);
        let waves = Wavenumbers::new(p, d, a_l);
        let c3 = match (reading, waves.z) {
            (ZFactorReading::Printed, Mode::Trigonometric(_) | Mode::Linear) => {
                return Err(Error::domain(
                    "21",
                    format!(
                        "printed z-factor c3·(sinh α̂3z + cosh α̂3z) has no real value for α̂3² = {:e} ≤ 0 (a_L = {a_l} ≥ 4W/L = {})",
                        waves.alpha3_sq,
                        Wavenumbers::a_l_threshold(p)
                    ),
                    waves.alpha3_sq,
                ))
            }
            // c3 = a_L·csch(α̂3L) − coth(α̂3L), overflow-safe.
            _ => a_l * waves.z.inv_s(p.l, "21")? - waves.z.c_over_s(p.l, "21")?,
        };
        // Refuse a node of a continued mode up front (the ratios need s(h), s(W), s(L) ≠ 0).
        waves.x.inv_s(p.h, "23")?;
        waves.y.inv_s(p.w, "24")?;
        waves.z.inv_s(p.l, "25")?;
        Ok(U1 {
            v_half: 0.5 * v,
            h: p.h,
            w: p.w,
            l: p.l,
            a_l,
            waves,
            reading,
            c3,
        })
    }

    /// The α̂'s in use.
    pub fn wavenumbers(&self) -> &Wavenumbers {
        &self.waves
    }

    /// a_L(V_I) in use.
    pub fn a_l(&self) -> f64 {
        self.a_l
    }

    /// The values of the x-, y- and z-factors of Eq (21) at the nodes `xs`,
    /// `ys`, `zs` (a tensor grid's axes; the field there is their product).
    pub(crate) fn factor_tables(
        &self,
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
    ) -> Result<[Vec<f64>; 3]> {
        let table = |c: &[f64], f: &dyn Fn(f64) -> Result<(f64, f64)>| -> Result<Vec<f64>> {
            c.iter().map(|&v| f(v).map(|r| r.0)).collect()
        };
        Ok([
            table(xs, &|x| self.x_factor(x))?,
            table(ys, &|y| self.y_factor(y))?,
            table(zs, &|z| self.z_factor(z))?,
        ])
    }

    /// X(x) = s(α̂1x)/s(α̂1h) and X′(x).
    pub(crate) fn x_factor(&self, x: f64) -> Result<(f64, f64)> {
        let (s, c) = self.waves.x.ratios(x, self.h, "21")?;
        Ok((s, self.waves.x.slope().0 * c))
    }

    /// Y(y) = \[s(α̂2(W − y)) + s(α̂2y)\]/s(α̂2W) and Y′(y).
    pub(crate) fn y_factor(&self, y: f64) -> Result<(f64, f64)> {
        let m = self.waves.y;
        let (s1, c1) = m.ratios(self.w - y, self.w, "21")?;
        let (s2, c2) = m.ratios(y, self.w, "21")?;
        Ok((s1 + s2, m.slope().0 * (c2 - c1)))
    }

    /// Z(z) and Z′(z) per reading.
    pub(crate) fn z_factor(&self, z: f64) -> Result<(f64, f64)> {
        let m = self.waves.z;
        let ks = m.slope().0;
        let (value, slope) = match self.reading {
            ZFactorReading::Printed => {
                // c3·(s + c); for a hyperbolic mode (s + c)′ = α̂3·(c + s).
                let e = m.s(z) + m.c(z);
                (self.c3 * e, self.c3 * ks * e)
            }
            ZFactorReading::CornerConsistent => {
                let (s1, c1) = m.ratios(z, self.l, "21")?;
                let (s2, c2) = m.ratios(self.l - z, self.l, "21")?;
                (self.a_l * s1 + s2, ks * (self.a_l * c1 - c2))
            }
            ZFactorReading::Eq53Consistent => (self.c3 * m.s(z), self.c3 * ks * m.c(z)),
        };
        Ok((
            finite("model.u1", "z-factor", value)?,
            finite("model.u1", "z-factor slope", slope)?,
        ))
    }

    /// U1 and its analytic derivatives at (x, y, z).
    pub fn eval(&self, x: f64, y: f64, z: f64) -> Result<FieldValue> {
        let (fx, dx) = self.x_factor(x)?;
        let (fy, dy) = self.y_factor(y)?;
        let (fz, dz) = self.z_factor(z)?;
        let v = self.v_half;
        let value = v * fx * fy * fz;
        let grad = [v * dx * fy * fz, v * fx * dy * fz, v * fx * fy * dz];
        // Each factor is an eigenfunction of d²/du²: ∇²U1 = ΣαI²·U1 = K̂·U1 (Eq 26).
        let k = self.laplacian_eigenvalue();
        Ok(FieldValue {
            value,
            grad,
            laplacian: k * value,
            grad_laplacian: [k * grad[0], k * grad[1], k * grad[2]],
        })
    }

    /// α̂1² + α̂2² + α̂3² (= K̂ by Eq 26): ∇²U1 = this·U1.
    pub(crate) fn laplacian_eigenvalue(&self) -> f64 {
        self.waves.x.square() + self.waves.y.square() + self.waves.z.square()
    }

    /// ∫_{−h}^{h} x·X(x) dx, exact and overflow-safe:
    /// 2\[h·coth(α̂1h)/α̂1 − 1/α̂1²\] (hyperbolic), 2\[−h·cot(βh)/β + 1/β²\]
    /// (continued), 2h²/3 (linear). Needed by M_zy of Eq (51).
    pub(crate) fn x_moment_integral(&self) -> Result<f64> {
        let m = self.waves.x;
        let sq = m.square();
        if sq == 0.0 {
            return Ok(2.0 * self.h * self.h / 3.0);
        }
        let c_over_s = m.c_over_s(self.h, "21")?;
        // ∫x·s dx = x·c/k_c − s/sq with c′ = k_c·s … evaluated between ±h, over s(h).
        Ok(2.0 * (self.h * c_over_s / m.slope().1 - 1.0 / sq))
    }

    /// ∫_0^W Y(y) dy = (2/α̂2)·tanh(α̂2W/2) (hyperbolic), exact.
    pub(crate) fn y_integral(&self) -> f64 {
        match self.waves.y {
            Mode::Hyperbolic(a) => 2.0 / a * (0.5 * a * self.w).tanh(),
            Mode::Trigonometric(b) => 2.0 / b * (0.5 * b * self.w).tan(),
            Mode::Linear => self.w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Attenuation;
    use approx::assert_abs_diff_eq;

    fn moderate() -> Params {
        Params {
            h: 1e-3,
            w: 2e-3,
            l: 3e-3,
            k_hat: Some(4e6),
            ..Params::default()
        }
    }

    /// ∇²U1 = K̂U1 checked by 4th-order central differences of the evaluator.
    #[test]
    fn u1_laplacian_matches_finite_differences() {
        let p = moderate();
        let d = p.derived().unwrap();
        for reading in ZFactorReading::ALL {
            let u = U1::new(&p, &d, reading, 1.3).unwrap();
            let (x, y, z) = (0.3e-3, 0.7e-3, 1.1e-3);
            // 4th-order differences: truncation ≈ hs⁴·α⁴/30 relative ≈ 1e-7 at α ≈ 2e3 1/m.
            let hs = 2e-5;
            let f = |x: f64, y: f64, z: f64| u.eval(x, y, z).unwrap().value;
            let d2 = |g: &dyn Fn(f64) -> f64, c: f64| {
                (-g(c + 2.0 * hs) + 16.0 * g(c + hs) - 30.0 * g(c) + 16.0 * g(c - hs)
                    - g(c - 2.0 * hs))
                    / (12.0 * hs * hs)
            };
            let lap_fd = d2(&|s| f(s, y, z), x) + d2(&|s| f(x, s, z), y) + d2(&|s| f(x, y, s), z);
            let v = u.eval(x, y, z).unwrap();
            assert!(
                (lap_fd - v.laplacian).abs() < 1e-6 * v.laplacian.abs(),
                "{}: {lap_fd} vs {}",
                reading.name(),
                v.laplacian
            );
            assert_abs_diff_eq!(
                v.laplacian,
                d.k_hat * v.value,
                epsilon = 1e-12 * v.laplacian.abs()
            );
            // gradient by 4th-order differences
            let d1 = |g: &dyn Fn(f64) -> f64, c: f64| {
                (-g(c + 2.0 * hs) + 8.0 * g(c + hs) - 8.0 * g(c - hs) + g(c - 2.0 * hs))
                    / (12.0 * hs)
            };
            let g_fd = [
                d1(&|s| f(s, y, z), x),
                d1(&|s| f(x, s, z), y),
                d1(&|s| f(x, y, s), z),
            ];
            for (i, (fd, an)) in g_fd.iter().zip(v.grad).enumerate() {
                assert!(
                    (fd - an).abs() < 1e-6 * an.abs().max(1.0),
                    "grad {i}: {fd} vs {an}"
                );
            }
        }
    }

    /// Eq (19): the corner values are met by the corner-consistent reading only.
    #[test]
    fn u1_eq19_corners_by_reading() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let v = 2.3;
        let a_l = p.a_l.at(v);
        let corners = [
            (p.h, 0.0, 0.0, 0.5 * v),
            (-p.h, 0.0, 0.0, -0.5 * v),
            (p.h, p.w, 0.0, 0.5 * v),
            (p.h, 0.0, p.l, 0.5 * a_l * v),
            (-p.h, p.w, p.l, -0.5 * a_l * v),
        ];
        let worst = |r: ZFactorReading| {
            let u = U1::new(&p, &d, r, v).unwrap();
            corners
                .iter()
                .map(|&(x, y, z, want)| (u.eval(x, y, z).unwrap().value - want).abs() / want.abs())
                .fold(0.0, f64::max)
        };
        assert!(worst(ZFactorReading::CornerConsistent) < 1e-13);
        // Printed: Z(0) = c3 = (a_L − cosh α̂3L)/sinh α̂3L ≈ −0.22 instead of 1.
        assert!(worst(ZFactorReading::Printed) > 0.5);
        assert!(worst(ZFactorReading::Eq53Consistent) > 0.5);
    }

    #[test]
    fn u1_finite_at_table1_stiffness() {
        let p = Params::default();
        let d = p.derived().unwrap();
        let u = U1::new(&p, &d, ZFactorReading::CornerConsistent, 2.3).unwrap();
        for &x in &[-p.h, -p.h + 17e-9, 0.0, p.h - 1e-9, p.h] {
            let v = u.eval(x, 0.5 * p.w, 0.5 * p.l).unwrap();
            assert!(
                v.value.is_finite()
                    && v.laplacian.is_finite()
                    && v.grad.iter().all(|g| g.is_finite())
            );
        }
        // One Debye length inside the electrode the x-factor is e^{-1} of its wall value.
        let wall = u.eval(p.h, 0.5 * p.w, 0.5 * p.l).unwrap().value;
        let inside = u
            .eval(p.h - d.debye_length(), 0.5 * p.w, 0.5 * p.l)
            .unwrap()
            .value;
        assert_abs_diff_eq!(inside / wall, (-1.0f64).exp(), epsilon = 1e-9);
    }

    #[test]
    fn u1_printed_refused_when_alpha3_sq_negative() {
        let p = Params {
            a_l: Attenuation::Constant(0.95),
            ..Params::default()
        };
        let d = p.derived().unwrap();
        let err = U1::new(&p, &d, ZFactorReading::Printed, 1.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("Eq (21)") && err.contains("4W/L"), "{err}");
        // The other readings continue to sin/cos and stay finite and exact at the corners.
        let u = U1::new(&p, &d, ZFactorReading::CornerConsistent, 1.0).unwrap();
        assert_abs_diff_eq!(
            u.eval(p.h, 0.0, p.l).unwrap().value,
            0.5 * 0.95,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(u.laplacian_eigenvalue(), d.k_hat, epsilon = 1e-15 * d.k_hat);
    }

    #[test]
    fn u1_moment_integrals_match_quadrature() {
        let p = moderate();
        let d = p.derived().unwrap();
        let u = U1::new(&p, &d, ZFactorReading::CornerConsistent, 1.0).unwrap();
        let n = 20000;
        let (mut ix, mut iy) = (0.0, 0.0);
        for i in 0..n {
            // midpoint rule, error ~ (Δ²/24)·f″·length ≈ 1e-9 relative here
            let x = -p.h + (i as f64 + 0.5) * 2.0 * p.h / n as f64;
            ix += x * u.x_factor(x).unwrap().0 * 2.0 * p.h / n as f64;
            let y = (i as f64 + 0.5) * p.w / n as f64;
            iy += u.y_factor(y).unwrap().0 * p.w / n as f64;
        }
        assert_abs_diff_eq!(ix / u.x_moment_integral().unwrap(), 1.0, epsilon = 1e-7);
        assert_abs_diff_eq!(iy / u.y_integral(), 1.0, epsilon = 1e-7);
    }
}
