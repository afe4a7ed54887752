//! The physical FD family in the frequency domain, 1D in x (uniform
//! electrodes): the complex-shifted solve of the DISCRETE operator at one
//! Laplace variable s — not time stepping.
//!
//! With E = 1 nothing varies along y or z, so the semi-discrete physical
//! family of [`crate::fd`] reduces to its x-discretisation. In Laplace
//! space (zero initial state, V̂ = 1) the rows are
//!
//! ```text
//! interior i:   (s + K) ψ̂_i − d (L ψ̂)_i = 0,          (L φ̂)_i = ψ̂_i
//! electrodes:   (s − (d a² − K)) ψ̂ − d L_N ψ̂ + d a² L_N φ̂ = 0,
//!               φ̂_0 = −1/2 (x = −h),   φ̂_n = +1/2 (x = +h)
//! ```
//!
//! i.e. (s I − f) ψ̂ = 0 with the electrode values as forcing, f the right-hand
//! side of the time-domain family. In the unknowns (ψ̂, a²φ̂) (the scaling the
//! time stepper uses) this is one complex 2×2-block tridiagonal system,
//! solved directly by block elimination.
//!
//! The electrode charge per area on x = +h is read off the half-cell Poisson
//! balance at the last node, κe ∂xφ̂(h) = κe V_n \[ψ̂_n − (L_N φ̂)_n\] — the
//! same discrete flux the family's blocking condition uses.

use nalgebra::Complex;

use crate::error::{Error, Result};
use crate::mesh::Axis;
use crate::params::Params;

/// Complex f64.
pub type C64 = Complex<f64>;

/// The discrete response of the 1D physical family at one s, per volt.
#[derive(Debug, Clone, PartialEq)]
pub struct Response1d {
    /// The Laplace variable s \[1/s\].
    pub s: C64,
    /// q̂_e/V̂ = κe ∂xφ̂(h)/V̂: electrode charge per area on x = +h \[C/(m²·V)\].
    pub charge_per_area: C64,
    /// Σ V_i x_i ψ̂_i/V̂ ≈ ∫ x ψ̂ dx/V̂ \[1/m\] (the moment of ρ is −κe times it).
    pub x_moment: C64,
    /// ψ̂_i/V̂ at the nodes \[1/m²\].
    pub psi: Vec<C64>,
    /// φ̂_i/V̂ at the nodes \[1\].
    pub phi: Vec<C64>,
}

impl Response1d {
    /// Z = V̂/Î of a strip of electrode area `area` \[m²\], Î = s Q̂ \[Ω\].
    pub fn impedance(&self, area: f64) -> C64 {
        1.0 / (self.s * self.charge_per_area * area)
    }
}

type Block = [[C64; 2]; 2];

fn inv(m: &Block) -> Option<Block> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if det.norm() == 0.0 || !det.re.is_finite() || !det.im.is_finite() {
        return None;
    }
    Some([
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ])
}

fn mul(a: &Block, b: &Block) -> Block {
    let mut c = [[C64::default(); 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn mulv(a: &Block, v: [C64; 2]) -> [C64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

fn c(re: f64) -> C64 {
    C64::new(re, 0.0)
}

/// Solves (s I − f)(ψ̂, φ̂) = (r, 0) of the 1D physical family on `axis`:
/// ψ rows forced by `r_psi` (per node), φ̂ = `g` = (φ̂_0, φ̂_n) on the electrodes.
/// Returns the nodal (ψ̂, a²φ̂) pairs.
fn solve_1d(
    axis: &Axis,
    p: &Params,
    s: C64,
    r_psi: &[C64],
    g: (C64, C64),
) -> Result<Vec<[C64; 2]>> {
    let dv = p.derived()?;
    let n = axis.nodes().len();
    let (d, k, a2) = (p.d, dv.k, dv.a * dv.a);
    let kd = d * a2 - k;
    let (lo, up) = (axis.lower(), axis.upper());
    let zero = C64::default();
    let one = c(1.0);
    // Rows in (ψ, q = a²φ): A_i u_{i−1} + B_i u_i + C_i u_{i+1} = r_i.
    let mut a_blk = vec![[[zero; 2]; 2]; n];
    let mut b_blk = vec![[[zero; 2]; 2]; n];
    let mut c_blk = vec![[[zero; 2]; 2]; n];
    let mut r = vec![[zero; 2]; n];
    for i in 0..n {
        if i == 0 || i == n - 1 {
            let w = if i == 0 { up[0] } else { lo[n - 1] };
            b_blk[i] = [[s + c(d * w - kd), c(-d * w)], [zero, one]];
            let off = [[c(-d * w), c(d * w)], [zero, zero]];
            let gi = if i == 0 { g.0 } else { g.1 };
            r[i] = [r_psi[i], gi * a2];
            if i == 0 {
                c_blk[i] = off;
            } else {
                a_blk[i] = off;
            }
        } else {
            let (l, u) = (lo[i], up[i]);
            b_blk[i] = [[s + c(k + d * (l + u)), zero], [c(-a2), c(-(l + u))]];
            a_blk[i] = [[c(-d * l), zero], [zero, c(l)]];
            c_blk[i] = [[c(-d * u), zero], [zero, c(u)]];
            r[i] = [r_psi[i], zero];
        }
    }
    let singular = || Error::NonFinite {
        stage: "fd.frequency".into(),
        quantity: format!("block pivot at s = {s}"),
        value: f64::NAN,
    };
    let mut cp = vec![[[zero; 2]; 2]; n];
    let mut rp = vec![[zero; 2]; n];
    for i in 0..n {
        let (m, rr) = if i == 0 {
            (b_blk[0], r[0])
        } else {
            let ac = mul(&a_blk[i], &cp[i - 1]);
            let ar = mulv(&a_blk[i], rp[i - 1]);
            let mut m = b_blk[i];
            for (row, acr) in m.iter_mut().zip(&ac) {
                for (x, y) in row.iter_mut().zip(acr) {
                    *x -= *y;
                }
            }
            (m, [r[i][0] - ar[0], r[i][1] - ar[1]])
        };
        let mi = inv(&m).ok_or_else(singular)?;
        cp[i] = mul(&mi, &c_blk[i]);
        rp[i] = mulv(&mi, rr);
    }
    let mut u = vec![[zero; 2]; n];
    u[n - 1] = rp[n - 1];
    for i in (0..n - 1).rev() {
        let cu = mulv(&cp[i], u[i + 1]);
        u[i] = [rp[i][0] - cu[0], rp[i][1] - cu[1]];
    }
    Ok(u)
}

/// The node count of `xs`, an axis that must span the thickness \[−h, h\] of
/// `p` with ≥ 3 nodes (both 1D physical operators below are built on it).
fn check_thickness_axis(xs: &[f64], p: &Params) -> Result<usize> {
    let n = xs.len();
    let eps = 1e-9 * p.h;
    if n < 3 || (xs[0] + p.h).abs() > eps || (xs[n - 1] - p.h).abs() > eps {
        return Err(Error::invalid(
            "axis",
            format!(
                "{} nodes on [{:e}, {:e}]",
                n,
                xs.first().unwrap_or(&f64::NAN),
                xs.last().unwrap_or(&f64::NAN)
            ),
            "≥ 3 nodes spanning [−h, h] of the parameters",
        ));
    }
    Ok(n)
}

/// The discrete frequency response of the 1D physical family on `axis`
/// (nodes on \[−h, h\] of `p`) at Laplace variable `s` (Re s ≥ 0, s ≠ 0).
///
/// ```
/// use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts};
/// use ipmc3d::fd::frequency::physical_1d_response;
/// use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
/// use ipmc3d::params::Params;
/// let p = Params::default();
/// let sp = Spacing::Tanh { toward: Side::Both, stretch: Stretch::FirstCell(1e-9) };
/// let axis = Axis::new("x", -p.h, p.h, 2000, sp).unwrap();
/// let s = nalgebra::Complex::new(0.0, 2.0 * std::f64::consts::PI); // 1 Hz
/// let z_fd = physical_1d_response(&axis, &p, s).unwrap().impedance(p.w * p.l);
/// let ex = ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }).unwrap();
/// let z_ex = ex.impedance(s).unwrap();
/// assert!((z_fd - z_ex).norm() / z_ex.norm() < 1e-3);
/// ```
pub fn physical_1d_response(axis: &Axis, p: &Params, s: C64) -> Result<Response1d> {
    let dv = p.derived()?;
    let xs = axis.nodes();
    let n = check_thickness_axis(xs, p)?;
    if !(s.re.is_finite() && s.im.is_finite() && s.re >= 0.0 && s.norm() > 0.0) {
        return Err(Error::invalid("s", s, "finite, Re s ≥ 0, s ≠ 0"));
    }
    let zero = C64::default();
    let u = solve_1d(axis, p, s, &vec![zero; n], (c(-0.5), c(0.5)))?;
    let a2 = dv.a * dv.a;
    let lo = axis.lower();
    let psi: Vec<C64> = u.iter().map(|v| v[0]).collect();
    let phi: Vec<C64> = u.iter().map(|v| v[1] / a2).collect();
    let last = n - 1;
    let lnphi = (phi[last - 1] - phi[last]) * lo[last];
    let charge = (psi[last] - lnphi) * (axis.volumes()[last] * p.kappa_e);
    let x_moment = psi
        .iter()
        .zip(xs.iter().zip(axis.volumes()))
        .map(|(ps, (x, v))| *ps * (x * v))
        .sum::<C64>();
    for v in [charge, x_moment] {
        if !(v.re.is_finite() && v.im.is_finite()) {
            return Err(Error::NonFinite {
                stage: "fd.frequency".into(),
                quantity: format!("charge/moment at s = {s}"),
                value: v.norm(),
            });
        }
    }
    Ok(Response1d {
        s,
        charge_per_area: charge,
        x_moment,
        psi,
        phi,
    })
}

/// The slowest decaying eigenvalue of the discrete 1D physical family: the
/// double-layer charging pole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargingPole {
    /// The eigenvalue s* < 0 \[1/s\].
    pub s: f64,
    /// The charging time τ = −1/s* \[s\].
    pub tau: f64,
    /// Inverse iterations used.
    pub iterations: usize,
}

/// The slowest decaying eigenvalue of the semi-discrete 1D physical family
/// on `axis` (ψ_t = f(ψ, φ) with the Poisson rows as constraints and φ = 0
/// on the electrodes): the generalized problem s B u = A u, B = diag(1 on
/// the ψ rows, 0 on the Poisson rows), by shifted inverse iteration.
///
/// ```text
/// (σ I − f) w_k = (v_k, 0)         (the block solve of `physical_1d_response` at s = σ)
/// w_k → v/(σ − s*)  ⇒  s* = σ − ⟨v_k, v_k⟩/⟨w_k, v_k⟩,   v_{k+1} = w_k/‖w_k‖
/// ```
///
/// Shift σ = −1/τ_RC with τ_RC = h a coth(a h)/K (= R_bulk·C of the exact
/// solution, within 1/(2ah) of the pole), start vector ψ = x (odd): the
/// family also has the eigenvalue 0 (the conserved total charge, an even
/// mode), which an odd start and a shift next to s* both suppress. The next
/// eigenvalues lie beyond −K (≈ 1/K = 28 µs at Table 1), so each iteration
/// gains a factor |σ − s*|/|σ| ≈ 1e-4: a few iterations reach round-off.
///
/// ```
/// use ipmc3d::fd::frequency::slowest_pole_1d;
/// use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
/// use ipmc3d::params::Params;
/// let p = Params::default();
/// let sp = Spacing::Tanh { toward: Side::Both, stretch: Stretch::FirstCell(1e-9) };
/// let axis = Axis::new("x", -p.h, p.h, 2000, sp).unwrap();
/// let pole = slowest_pole_1d(&axis, &p).unwrap();
/// assert!((pole.tau - 0.1475683).abs() < 1e-4, "{}", pole.tau); // exact::charging_time
/// ```
pub fn slowest_pole_1d(axis: &Axis, p: &Params) -> Result<ChargingPole> {
    let dv = p.derived()?;
    let xs = axis.nodes();
    check_thickness_axis(xs, p)?;
    let ah = dv.a * p.h;
    let tau_rc = ah / ah.tanh() / dv.k;
    let sigma = -1.0 / tau_rc;
    let zero = C64::default();
    let mut v: Vec<C64> = xs.iter().map(|&x| c(x / p.h)).collect();
    let mut s_est = sigma;
    for it in 1..=50 {
        let w = solve_1d(axis, p, c(sigma), &v, (zero, zero))?;
        let wv: f64 = w.iter().zip(&v).map(|(a, b)| a[0].re * b.re).sum();
        let vv: f64 = v.iter().map(|b| b.re * b.re).sum();
        let s_new = sigma - vv / wv;
        let norm = w.iter().map(|a| a[0].re * a[0].re).sum::<f64>().sqrt();
        if !(s_new.is_finite() && norm.is_finite() && norm > 0.0) {
            return Err(Error::NonFinite {
                stage: "fd.frequency".into(),
                quantity: "inverse iteration for the charging pole".into(),
                value: s_new,
            });
        }
        v = w.iter().map(|a| c(a[0].re / norm)).collect();
        let done = (s_new - s_est).abs() <= 1e-14 * s_new.abs();
        s_est = s_new;
        if done && it > 1 {
            return Ok(ChargingPole {
                s: s_est,
                tau: -1.0 / s_est,
                iterations: it,
            });
        }
    }
    Err(Error::NonFinite {
        stage: "fd.frequency".into(),
        quantity: "charging pole: inverse iteration did not settle in 50 iterations".into(),
        value: s_est,
    })
}
