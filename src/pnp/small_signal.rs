//! Bias-dependent small-signal response of the 1D PNP: the impedance Z(iω)
//! per area and the charging time τ(V_bias) of the nonlinear steady state,
//! linearised (with any double-layer options of [`super::DoubleLayer`]).
//!
//! # Linearisation
//!
//! The discrete problem is the DAE of `operator.rs`: for the c rows
//! V ċ = −D(c, ϕ, v) (D the flux divergence, electrode faces blocking or
//! leaking), for the ϕ rows 0 = P(c, ϕ, v) (Poisson, Dirichlet or Stern
//! rows). Its residual with mass m and θk = 1 is R_m = m V(c − r) + D, P,
//! affine in v for fixed (c, ϕ). Around the steady state (c̄, ϕ̄) at v_b
//! ([`Pnp1d::steady`]) a perturbation v = v_b + v̂e^{s̃τ} gives
//!
//! ```text
//! (s̃ M + J) x̂ = −(∂R/∂v) v̂,     M = diag(Vᵢ, 0),   J = ∂R₀/∂(c, ϕ) at (c̄, ϕ̄)
//! ∂R/∂v = R(c̄, ϕ̄, v_b + 1) − R(c̄, ϕ̄, v_b)      (exact: R is affine in v)
//! ```
//!
//! J is the exact block-tridiagonal stage Jacobian; for complex s̃ = iωτ_K
//! (τ_K = 1/K) the system is solved by a complex 2×2-block Thomas sweep.
//! At v_b = 0 without options the steady state is c = 1, ϕ = 0 and the
//! linearised Scharfetter–Gummel flux is −(Δc + Δϕ)/Δξ: the system is the
//! vertex-centred FV discretisation of the linear blocking-electrode problem
//! that [`crate::exact`] solves exactly, so Z and τ converge to the exact
//! engine's at the grid's order (2, tested).
//!
//! # Outputs
//!
//! With q̃₊ the electrode charge of x = +h (the half-cell Poisson balance) and
//! η₊ = v/2 − μₙ the Faradaic overpotential there (see [`super::double_layer`]):
//!
//! ```text
//! î/V̂ = Y(s) = (K q₀/(RT/F)) · [s̃ q̂̃₊ + g η̂₊]      [S/m²],  s = K s̃
//! Z(s) = 1/Y(s)                                    [Ω·m²]
//! ```
//!
//! the external current into the electrode x = +h per area (charging plus
//! Faradaic current), the convention of
//! [`crate::exact::ExactSolution::admittance_per_area`] (î = s q̂ for blocking
//! electrodes; the geometric capacitance included).
//!
//! # Charging time
//!
//! τ(V_bias) = −1/s₁, s₁ the slowest pole of the linearised response: the
//! real negative s̃ nearest 0 at which s̃M + J is singular on the modes the
//! voltage excites, i.e. the dominant (slowest) relaxation time of the
//! linearised system. (Without a leak the pencil also has s̃ = 0, the
//! neighbouring steady states of another cation number; the voltage does not
//! excite it — the c rows of ∂R/∂v sum to zero — and it is not a pole of Y.
//! Rounding does, amplified by 1/|s̃|, and at a bias the Jacobian entries of
//! the accumulation layer are ~C⁺/C⁻ ≈ e^{v/2}: every response is therefore
//! deflated, x ← x − αz₀ with z₀ = d(steady state)/dμ, the exact null vector,
//! and α restoring Σ Vᵢ x_c,ᵢ = 0, which the forcing conserves.)
//! At V_bias = 0 this is the exact engine's pole
//! ([`crate::exact::ExactSolution::charging_time`], τ ≈ R_bulk C). It is found
//! on the real axis as the first zero of 1/q̂̃₊(s̃) below 0: for a relaxation
//! system the charge response Σ rₖ/(s̃ + λₖ) grows from its static value to
//! +∞ as s̃ ↓ −λ₁, so 1/q̂̃₊ falls from a positive value through 0 there. It is
//! bracketed by a geometric scan (ratio 1.1, from 0.05 of the RC estimate
//! 1/(2 a h C̃), C̃ the static differential capacitance) and bisected to 1e-14
//! relative.

use super::driver::{Field, Pnp1d};
use super::operator::{Block, Stage};
use crate::error::{Error, Result};
use crate::exact::C64;
use crate::linalg::solve_block2;

/// The linearisation of a [`Pnp1d`] steady state.
#[derive(Debug, Clone)]
pub struct SmallSignal {
    pnp: Pnp1d,
    bias: Field,
    /// Jacobian blocks (sub, diag, sup) of the zero-mass residual.
    jac: (Vec<Block>, Vec<Block>, Vec<Block>),
    /// −∂R/∂v per node.
    forcing: Vec<[f64; 2]>,
    /// The zero mode d(steady state)/dμ without a leak (`None` with one).
    zero_mode: Option<Vec<[f64; 2]>>,
}

/// The charging time of a linearised state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmallSignalPole {
    /// The slowest pole s₁ \[1/s\] (negative).
    pub pole: f64,
    /// τ = −1/s₁ \[s\].
    pub tau: f64,
    /// Linear solves taken (scan and bisection).
    pub solves: usize,
}

impl Pnp1d {
    /// The small-signal linearisation at the steady state of `v_bias` \[V\]
    /// (with this problem's double-layer options).
    pub fn small_signal(&self, v_bias: f64) -> Result<SmallSignal> {
        let bias = self.steady(v_bias, None)?;
        SmallSignal::at(self, bias)
    }
}

fn stage<'a>(p: &'a Pnp1d, rhs: &'a [f64], v: f64) -> Stage<'a> {
    Stage {
        mesh: p.mesh(),
        mass: 0.0,
        theta_k: 1.0,
        rhs,
        v,
        source: None,
        layer: *p.double_layer(),
        leak: p.leak(),
    }
}

impl SmallSignal {
    /// The linearisation of `pnp` at its steady state `bias`.
    pub fn at(pnp: &Pnp1d, bias: Field) -> Result<SmallSignal> {
        let n = pnp.mesh().len();
        if bias.c.len() != n || bias.phi.len() != n {
            return Err(Error::invalid(
                "small_signal.bias",
                bias.c.len(),
                &format!("a field on the problem's {n} nodes"),
            ));
        }
        let v = bias.voltage / pnp.scales().thermal_voltage;
        let zero = vec![0.0; n];
        let (mut a, mut b, mut c) = (vec![], vec![], vec![]);
        stage(pnp, &zero, v).jacobian(&bias.c, &bias.phi, &mut a, &mut b, &mut c);
        let (mut r0, mut r1) = (Vec::new(), Vec::new());
        stage(pnp, &zero, v).residual(&bias.c, &bias.phi, &mut r0);
        stage(pnp, &zero, v + 1.0).residual(&bias.c, &bias.phi, &mut r1);
        let forcing = r0
            .iter()
            .zip(&r1)
            .map(|(x0, x1)| [x0[0] - x1[0], x0[1] - x1[1]])
            .collect();
        let zero_mode = (pnp.leak() == 0.0).then(|| zero_mode(pnp, &bias));
        Ok(SmallSignal {
            pnp: pnp.clone(),
            bias,
            jac: (a, b, c),
            forcing,
            zero_mode,
        })
    }

    /// Removes the zero-mode component of a response: x ← x − α z₀ with α
    /// such that Σ Vᵢ x_c,ᵢ = 0 (the cation number the forcing conserves).
    fn deflate<T>(&self, x: &mut [[T; 2]])
    where
        T: Copy
            + std::ops::Add<Output = T>
            + std::ops::Sub<Output = T>
            + std::ops::Mul<f64, Output = T>
            + std::ops::Div<f64, Output = T>
            + From<f64>,
    {
        let Some(z) = &self.zero_mode else {
            return;
        };
        let vol = &self.pnp.mesh().vol;
        let (mut num, mut den) = (T::from(0.0), 0.0);
        for ((xi, zi), v) in x.iter().zip(z).zip(vol) {
            num = num + xi[0] * *v;
            den += zi[0] * v;
        }
        let alpha = num / den;
        for (xi, zi) in x.iter_mut().zip(z) {
            xi[0] = xi[0] - alpha * zi[0];
            xi[1] = xi[1] - alpha * zi[1];
        }
    }

    /// The bias state.
    pub fn bias(&self) -> &Field {
        &self.bias
    }

    /// (q̂̃₊, η̂₊) per unit scaled voltage from the response x̂ (real or complex parts).
    fn outputs<T>(&self, x: &[[T; 2]]) -> (T, T)
    where
        T: Copy
            + std::ops::Sub<Output = T>
            + std::ops::Mul<f64, Output = T>
            + std::ops::Neg<Output = T>
            + std::ops::Add<Output = T>
            + From<f64>,
    {
        let m = self.pnp.mesh();
        let n = x.len() - 1;
        let q = (x[n][1] - x[n - 1][1]) * (1.0 / m.dx[n - 1]) - x[n][0] * m.vol[n];
        let (c, nu) = (self.bias.c[n], self.pnp.double_layer().nu());
        let dmu = 1.0 / (c * (1.0 - nu * c));
        let eta = T::from(0.5) - (x[n][1] + x[n][0] * dmu);
        (q, eta)
    }

    /// The scaled charge response q̂̃₊ at real s̃ (a real solve).
    fn charge_real(&self, s: f64) -> f64 {
        let (a, b, c) = &self.jac;
        let vol = &self.pnp.mesh().vol;
        let bb: Vec<Block> = b
            .iter()
            .zip(vol)
            .map(|(blk, v)| [blk[0] + s * v, blk[1], blk[2], blk[3]])
            .collect();
        let mut x = self.forcing.clone();
        solve_block2(a, &bb, c, &mut x);
        self.deflate(&mut x);
        self.outputs(&x).0
    }

    /// Y(s) = î/V̂ per area \[S/m²\] at complex s \[1/s\] (see the module doc).
    pub fn admittance_per_area(&self, s: C64) -> Result<C64> {
        let sc = self.pnp.scales();
        let st = s / sc.k;
        let (a, b, c) = &self.jac;
        let vol = &self.pnp.mesh().vol;
        let cplx = |blk: &Block| blk.map(|x| C64::new(x, 0.0));
        let aa: Vec<[C64; 4]> = a.iter().map(cplx).collect();
        let cc: Vec<[C64; 4]> = c.iter().map(cplx).collect();
        let bb: Vec<[C64; 4]> = b
            .iter()
            .zip(vol)
            .map(|(blk, v)| {
                let mut z = cplx(blk);
                z[0] += st * *v;
                z
            })
            .collect();
        let mut x: Vec<[C64; 2]> = self
            .forcing
            .iter()
            .map(|f| [C64::new(f[0], 0.0), C64::new(f[1], 0.0)])
            .collect();
        solve_block2_complex(&aa, &bb, &cc, &mut x);
        self.deflate(&mut x);
        let (q, eta) = self.outputs(&x);
        let y = (st * q + eta * self.pnp.leak()) * (sc.k * sc.q0 / sc.thermal_voltage);
        if y.re.is_finite() && y.im.is_finite() {
            Ok(y)
        } else {
            Err(Error::NonFinite {
                stage: "pnp small-signal admittance".into(),
                quantity: format!("Y(s = {s})"),
                value: y.norm(),
            })
        }
    }

    /// Z(s) = 1/Y(s) per area \[Ω·m²\].
    pub fn impedance_per_area(&self, s: C64) -> Result<C64> {
        Ok(1.0 / self.admittance_per_area(s)?)
    }

    /// The static charge response q̂̃₊(0): Richardson from s̃ = −ε, −2ε with
    /// ε = 1e-4 of the RC rate 1/(2 a h) (error O(ε²) ≈ 1e-8). s̃ = 0 itself is
    /// singular without a leak, and much closer to it the rounding the sweep
    /// leaves along the unforced zero mode is amplified by 1/|s̃| (at ε =
    /// 1e-12 it is O(1)); at 1e-4 it is ~1e-8.
    fn static_charge(&self) -> f64 {
        let sc = self.pnp.scales();
        let eps = 1e-4 / (2.0 * sc.a * sc.h);
        2.0 * self.charge_real(-eps) - self.charge_real(-2.0 * eps)
    }

    /// The static differential capacitance dq₊/dV per area \[F/m²\] at the
    /// bias (the charge response at s → 0; with a leak, of the steady states).
    pub fn capacitance_per_area(&self) -> f64 {
        let sc = self.pnp.scales();
        self.static_charge() * sc.q0 / sc.thermal_voltage
    }

    /// The charging time τ = −1/s₁ (see the module doc).
    pub fn charging_time(&self) -> Result<SmallSignalPole> {
        let sc = self.pnp.scales();
        let c0 = self.static_charge();
        let mut solves = 2;
        if !(c0.is_finite() && c0 > 0.0) {
            return Err(Error::NonFinite {
                stage: "pnp small-signal charging time".into(),
                quantity: "static charge response (must be > 0)".into(),
                value: c0,
            });
        }
        let lam = 1.0 / (2.0 * sc.a * sc.h * c0);
        let (mut hi, mut lo) = (-0.05 * lam, f64::NAN);
        if 1.0 / self.charge_real(hi) <= 0.0 {
            return Err(Error::NoConvergence {
                solver: "pnp small-signal pole: a pole below 0.05 of the RC estimate".into(),
                iterations: 1,
                residual: hi,
                tolerance: lam,
            });
        }
        for _ in 0..2000 {
            let s = hi * 1.1;
            solves += 1;
            if 1.0 / self.charge_real(s) < 0.0 {
                lo = s;
                break;
            }
            hi = s;
        }
        if lo.is_nan() {
            return Err(Error::NoConvergence {
                solver: "pnp small-signal pole scan".into(),
                iterations: solves,
                residual: hi,
                tolerance: lam,
            });
        }
        while (hi - lo).abs() > 1e-14 * lo.abs() && solves < 400 {
            let mid = 0.5 * (hi + lo);
            solves += 1;
            if 1.0 / self.charge_real(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        // A pole, not a zero of q̂̃ (which also flips the sign of 1/q̂̃): at a
        // pole |q̂̃| is large on both sides of the bracket, at a zero small.
        let at = self.charge_real(hi).abs().min(self.charge_real(lo).abs());
        solves += 2;
        if at.is_nan() || at <= 100.0 * c0 {
            return Err(Error::NoConvergence {
                solver: "pnp small-signal pole: the sign change is not a pole".into(),
                iterations: solves,
                residual: at,
                tolerance: 100.0 * c0,
            });
        }
        let pole = 0.5 * (hi + lo) * sc.k;
        Ok(SmallSignalPole {
            pole,
            tau: -1.0 / pole,
            solves,
        })
    }
}

/// The zero mode z₀ = d(steady state)/dμ of a blocking problem at `bias`:
/// cᵢ = c(ϕᵢ − μ) gives δcᵢ = wᵢ(1 − δϕᵢ), wᵢ = cᵢ(1 − νcᵢ), and Poisson
/// (with the electrode rows at δv = 0, Dirichlet or Stern) gives
/// (−L + V w)δϕ = V w: a null vector of the zero-mass Jacobian, exactly
/// (every cᵢ = c(ϕᵢ − μ) is a zero-flux state).
fn zero_mode(pnp: &Pnp1d, bias: &Field) -> Vec<[f64; 2]> {
    let m = pnp.mesh();
    let n = m.len() - 1;
    let nu = pnp.double_layer().nu();
    let w: Vec<f64> = bias.c.iter().map(|&c| c * (1.0 - nu * c)).collect();
    let (mut sub, mut diag, mut sup) = (vec![0.0; n + 1], vec![1.0; n + 1], vec![0.0; n + 1]);
    let mut y = vec![0.0; n + 1];
    for i in 1..n {
        sub[i] = -1.0 / m.dx[i - 1];
        sup[i] = -1.0 / m.dx[i];
        diag[i] = 1.0 / m.dx[i] + 1.0 / m.dx[i - 1] + m.vol[i] * w[i];
        y[i] = m.vol[i] * w[i];
    }
    if let Some(st) = pnp.double_layer().stern {
        let (d, i0, i1) = (st.delta, 1.0 / m.dx[0], 1.0 / m.dx[n - 1]);
        diag[0] = 1.0 + d * (i0 + m.vol[0] * w[0]);
        sup[0] = -d * i0;
        y[0] = d * m.vol[0] * w[0];
        diag[n] = 1.0 + d * (i1 + m.vol[n] * w[n]);
        sub[n] = -d * i1;
        y[n] = d * m.vol[n] * w[n];
    }
    crate::linalg::thomas(&sub, &diag, &sup, &mut y);
    (0..=n).map(|i| [w[i] * (1.0 - y[i]), y[i]]).collect()
}

type CBlock = [C64; 4];

fn cinv(m: &CBlock) -> CBlock {
    let det = m[0] * m[3] - m[1] * m[2];
    [m[3] / det, -m[1] / det, -m[2] / det, m[0] / det]
}

fn cmul(a: &CBlock, b: &CBlock) -> CBlock {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
    ]
}

fn cmulv(a: &CBlock, v: [C64; 2]) -> [C64; 2] {
    [a[0] * v[0] + a[1] * v[1], a[2] * v[0] + a[3] * v[1]]
}

/// The complex 2×2-block Thomas sweep of [`crate::linalg::solve_block2`].
fn solve_block2_complex(a: &[CBlock], b: &[CBlock], c: &[CBlock], r: &mut [[C64; 2]]) {
    let n = r.len();
    let mut cp: Vec<CBlock> = vec![[C64::default(); 4]; n];
    let mut bi = cinv(&b[0]);
    cp[0] = cmul(&bi, &c[0]);
    r[0] = cmulv(&bi, r[0]);
    for i in 1..n {
        let ac = cmul(&a[i], &cp[i - 1]);
        let bt = [
            b[i][0] - ac[0],
            b[i][1] - ac[1],
            b[i][2] - ac[2],
            b[i][3] - ac[3],
        ];
        bi = cinv(&bt);
        if i + 1 < n {
            cp[i] = cmul(&bi, &c[i]);
        }
        let ar = cmulv(&a[i], r[i - 1]);
        r[i] = cmulv(&bi, [r[i][0] - ar[0], r[i][1] - ar[1]]);
    }
    for i in (0..n - 1).rev() {
        let cx = cmulv(&cp[i], r[i + 1]);
        r[i] = [r[i][0] - cx[0], r[i][1] - cx[1]];
    }
}
