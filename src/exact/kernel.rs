//! The exact Laplace-domain solution of one (y, z) cosine mode in x.
//!
//! For wavenumber q and Laplace variable s, with g the electrode value of
//! the mode (φ̂(±h) = ±g):
//!
//! ```text
//! β² = q² + (s + K)/d,   T_β = β coth(βh),   T_q = q coth(qh)  (T_0 = 1/h)
//! s′ = s + K − d a²      (= s: K = d a², [paper Eq (18)])
//! D  = d a² T_q + s′ T_β
//! ψ̂ = g a² (s + K) T_q S_β(x) / D
//! φ̂ = g [d a² T_q S_β(x) + s′ T_β S_q(x)] / D,    S_β(x) = sinh βx / sinh βh
//! ∂xφ̂(h) = g T_β T_q (s + K) / D
//! ∫_{−h}^{h} x ψ̂ dx = 2 g a² (s + K) T_q (h T_β − 1)/(β² D)
//! ```

use super::ratios::{beta_coth, moment_factor, sinh_ratio, C64};
use crate::error::Result;
use crate::params::Params;

/// The constants of the linear problem, from validated parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    /// Ionic diffusivity d \[m²/s\] (Table 1).
    pub d: f64,
    /// K \[1/s\] \[paper Eq (14)\].
    pub k: f64,
    /// a² \[1/m²\] \[paper Eq (18)\].
    pub a2: f64,
    /// Dielectric constant κe \[F/m\] (Table 1).
    pub kappa_e: f64,
    /// Half-thickness h \[m\].
    pub h: f64,
    /// Width W \[m\].
    pub w: f64,
    /// Length L \[m\].
    pub l: f64,
}

impl Physics {
    /// The constants of `p` (validated here).
    pub fn new(p: &Params) -> Result<Self> {
        let dv = p.derived()?;
        Ok(Physics {
            d: p.d,
            k: dv.k,
            a2: dv.a * dv.a,
            kappa_e: p.kappa_e,
            h: p.h,
            w: p.w,
            l: p.l,
        })
    }

    /// a \[1/m\].
    pub fn a(&self) -> f64 {
        self.a2.sqrt()
    }

    /// Ionic conductivity σ_ionic = F²C⁻d/(RT) = κe·K \[S/m\].
    pub fn conductivity(&self) -> f64 {
        self.kappa_e * self.k
    }
}

/// One mode at one s: everything except the x-profiles, which are cheap per x.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel {
    pub beta: C64,
    pub q: f64,
    pub h: f64,
    /// d a² T_q S_β-coefficient / D.
    pub c_beta: C64,
    /// s′ T_β / D: the S_q (dielectric) coefficient.
    pub c_q: C64,
    /// a²(s + K) T_q / D: the ψ̂ coefficient of S_β.
    pub c_psi: C64,
    /// ∂xφ̂(h) per g.
    pub slope_h: C64,
    /// ∫ x ψ̂ dx per g.
    pub x_moment: C64,
}

impl Kernel {
    /// The mode with q² = `q2` at Laplace variable `s`.
    pub fn new(ph: &Physics, q2: f64, s: C64) -> Kernel {
        let h = ph.h;
        let beta = ((s + ph.k) / ph.d + q2).sqrt();
        let q = q2.sqrt();
        let tb = beta_coth(beta, h);
        let tq = beta_coth(C64::new(q, 0.0), h).re;
        let kd = ph.d * ph.a2;
        let sp = s + (ph.k - kd);
        let den = sp * tb + kd * tq;
        let sk = s + ph.k;
        let c_psi = sk * (ph.a2 * tq) / den;
        Kernel {
            beta,
            q,
            h,
            c_beta: C64::new(kd * tq, 0.0) / den,
            c_q: sp * tb / den,
            c_psi,
            slope_h: tb * tq * sk / den,
            x_moment: c_psi * moment_factor(beta, h) * 2.0,
        }
    }

    /// (φ̂, ψ̂) per g at x.
    pub fn profile(&self, x: f64) -> (C64, C64) {
        self.profile_with(x, self.dielectric(x))
    }

    /// S_q(x) = sinh(qx)/sinh(qh): real and independent of s.
    pub fn dielectric(&self, x: f64) -> f64 {
        sinh_ratio(C64::new(self.q, 0.0), x, self.h).re
    }

    /// (φ̂, ψ̂) per g at x, given S_q(x) (hoisted out of loops over s).
    pub(crate) fn profile_with(&self, x: f64, sq: f64) -> (C64, C64) {
        let sb = sinh_ratio(self.beta, x, self.h);
        (self.c_beta * sb + self.c_q * sq, self.c_psi * sb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fd::manufactured::Mms;

    /// The kernel satisfies its ODEs and boundary conditions (finite differences
    /// in x, h = 1e-4 relative step, O(δ²) ≈ 1e-8 truncation).
    #[test]
    fn kernel_satisfies_ode_and_bcs() {
        let p = Mms::unit_params(1.0, 400.0); // h = 0.5, a = 20
        let ph = Physics::new(&p).unwrap();
        for (q2, s) in [(0.0, C64::new(3.0, 40.0)), (30.0, C64::new(-2.0, 0.5))] {
            let kr = Kernel::new(&ph, q2, s);
            let dx = 1e-4;
            let x = 0.21;
            let f = |x: f64| kr.profile(x);
            let d2 = |i: usize| {
                let g = |x: f64| if i == 0 { f(x).0 } else { f(x).1 };
                (g(x + dx) - g(x) * 2.0 + g(x - dx)) / (dx * dx)
            };
            let (phi, psi) = f(x);
            // φ'' − q²φ = ψ̂;  d(ψ'' − q²ψ) = (s + K)ψ
            assert!((d2(0) - phi * q2 - psi).norm() < 1e-6 * psi.norm().max(1.0));
            assert!(
                ((d2(1) - psi * q2) * ph.d - psi * (s + ph.k)).norm() < 1e-6 * (psi * ph.k).norm()
            );
            // φ(h) = 1 (g = 1); ∂x(ψ − a²φ) = 0 at h (one-sided 2nd order).
            let h = ph.h;
            assert!((f(h).0 - 1.0).norm() < 1e-13);
            let e = 1e-5;
            let dd = |i: usize| {
                let g = |x: f64| if i == 0 { f(x).0 } else { f(x).1 };
                (g(h) * 3.0 - g(h - e) * 4.0 + g(h - 2.0 * e)) / (2.0 * e)
            };
            let flux = dd(1) - dd(0) * ph.a2;
            assert!(flux.norm() < 1e-6 * (dd(1)).norm(), "flux {flux}");
            assert!((dd(0) - kr.slope_h).norm() < 1e-6 * kr.slope_h.norm());
        }
    }
}
