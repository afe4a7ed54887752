//! A manufactured solution of the 3D PNP problem, for the observed orders
//! of the discretisation of [`super::Pnp3d`] in space and in time.
//!
//! In Debye units (ξ = a·x, τ = K·t) on \[−H, H\] × \[0, W\] × \[0, L\]:
//!
//! ```text
//! ϕ = v₀ s(τ) X(ξ) (1 + b Y(η) Z(ζ)),       X = sin(πξ/(2H))        (odd in ξ)
//! g = 1 + ε r(τ) P(ξ) Y(η) Z(ζ),            P = cos(π(ξ + H)/(2H)),  Y = cos(πη/W), Z = cos(πζ/L)
//! c = g·e^{−ϕ}
//! ```
//!
//! The flux is F = −(∇c + c∇ϕ) = −e^{−ϕ}∇g, and every factor of g has a zero
//! normal derivative on its faces: the exact solution is blocking at the
//! electrodes and insulating at the side faces, as the discrete problem. ϕ
//! is odd in ξ, so its electrode values are ±ϕ(H, η, ζ) as the driver's
//! electrode rows require. The forcing adds the sources
//!
//! ```text
//! S_c = ∂τc − ∇·(∇c + c∇ϕ) = e^{−ϕ}[∂τg − g ∂τϕ − ∇²g + ∇ϕ·∇g]
//! S_ϕ = −∇²ϕ − (c − 1)
//! ```
//!
//! to the rate and to Poisson's right-hand side, as the point values times
//! the x-dual length in the rows of `grid3d.rs` (second order on the
//! vertex-centred cells: the half cells at the faces carry an O(Δ²) error
//! of the integral). Two time dependences ([`Mms3dCase`]): `Sine`,
//! s = r = sin(ωτ), starts from the driver's own start state (c = 1, ϕ = 0);
//! `Constant`, s = 1 and r = e^{−τ}, has a non-zero electrode potential
//! from t = 0 (a constant input switched on at t = 0) and starts from the
//! exact c(0) with ϕ consistent ([`super::Pnp3d::consistent`]).
//!
//! Parameters: [`crate::fd::manufactured::Mms::unit_params`] (a = 1 m⁻¹,
//! K = 1 s⁻¹ on the 1 × 1 × 1 m box: the Debye length is the box), so that
//! every term of both equations is of order one; x tanh-graded toward both
//! electrodes with a fixed map parameter (the refinement keeps the map, as
//! an order study must), y and z uniform.

use super::adaptive3d::{Forcing3, Integrator3, State3, StepOptions3d};
use super::driver3d::{Field3d, Options3d, Pnp3d};
use super::newton3d::KrylovStats;
use super::stepper::StepStats;
use crate::electrode::ElectrodeProfile;
use crate::error::Result;
use crate::fd::manufactured::Mms;
use crate::mesh::{Grid, Side, Spacing, Stretch};
use std::f64::consts::PI;

/// The time dependence of the manufactured solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mms3dCase {
    /// s = r = sin(ωτ): zero electrode potential and c = 1 at t = 0.
    Sine,
    /// s = 1, r = e^{−τ}: the electrode potential is v₀ from t = 0.
    Constant,
}

/// Max-norm errors of a field against the manufactured solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mms3dError {
    /// max |c − c_exact| over the nodes.
    pub c: f64,
    /// max |ϕ − ϕ_exact| over the nodes.
    pub phi: f64,
}

/// The manufactured 3D problem on one grid.
pub struct Mms3d {
    pnp: Pnp3d,
    case: Mms3dCase,
    /// Node coordinates in Debye units per axis.
    xi: [Vec<f64>; 3],
    /// Half-width H, width W, length L (Debye units).
    box_: [f64; 3],
    /// K \[1/s\].
    k: f64,
}

/// ϕ amplitude v₀, lateral modulation b, g amplitude ε, ω (rad per unit τ).
const V0: f64 = 2.0;
const B: f64 = 0.3;
const EPS: f64 = 0.3;
const OMEGA: f64 = PI;

/// The tanh map parameter of the x axis (first cell ≈ 0.4 of a uniform one).
const TANH_DELTA: f64 = 1.5;

impl Mms3d {
    /// The problem on `cells` (x tanh-graded toward both electrodes).
    pub fn new(cells: [usize; 3], case: Mms3dCase) -> Result<Mms3d> {
        let p = Mms::unit_params(1.0, 1.0);
        let x = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::Factor(TANH_DELTA),
        };
        let g = Grid::new(&p, cells, [x, Spacing::Uniform, Spacing::Uniform])?;
        let pnp = Pnp3d::new(&p, &g, ElectrodeProfile::Uniform)?;
        let a = pnp.scales.a;
        let scale = |v: &[f64]| v.iter().map(|x| x * a).collect::<Vec<f64>>();
        Ok(Mms3d {
            xi: [scale(g.x.nodes()), scale(g.y.nodes()), scale(g.z.nodes())],
            box_: [a * p.h, a * p.w, a * p.l],
            k: pnp.scales.k,
            pnp,
            case,
        })
    }

    /// The 3D problem (its shape, scales and samples).
    pub fn problem(&self) -> &Pnp3d {
        &self.pnp
    }

    /// (s, ṡ, r, ṙ) at τ.
    fn time(&self, tau: f64) -> [f64; 4] {
        match self.case {
            Mms3dCase::Sine => {
                let (s, c) = (OMEGA * tau).sin_cos();
                [s, OMEGA * c, s, OMEGA * c]
            }
            Mms3dCase::Constant => {
                let e = (-tau).exp();
                [1.0, 0.0, e, -e]
            }
        }
    }

    /// Exact (c, ϕ) and the sources (S_c, S_ϕ) at node (ξ, η, ζ), time τ.
    fn point(&self, x: f64, y: f64, z: f64, tau: f64) -> [f64; 4] {
        let [h, w, l] = self.box_;
        let [s, sd, r, rd] = self.time(tau);
        let (kx, ky, kz) = (PI / (2.0 * h), PI / w, PI / l);
        let (xs, xc) = (kx * x).sin_cos();
        let (ps, pc) = (kx * (x + h)).sin_cos();
        let (ys, yc) = (ky * y).sin_cos();
        let (zs, zc) = (kz * z).sin_cos();
        let yz = yc * zc;
        // ϕ and its derivatives.
        let phi = V0 * s * xs * (1.0 + B * yz);
        let phi_t = V0 * sd * xs * (1.0 + B * yz);
        let gphi = [
            V0 * s * kx * xc * (1.0 + B * yz),
            V0 * s * xs * B * (-ky * ys) * zc,
            V0 * s * xs * B * yc * (-kz * zs),
        ];
        let lap_phi = V0 * s * (-kx * kx * xs * (1.0 + B * yz) - xs * B * yz * (ky * ky + kz * kz));
        // g and its derivatives.
        let g = 1.0 + EPS * r * pc * yz;
        let g_t = EPS * rd * pc * yz;
        let gg = [
            EPS * r * (-kx * ps) * yz,
            EPS * r * pc * (-ky * ys) * zc,
            EPS * r * pc * yc * (-kz * zs),
        ];
        let lap_g = -EPS * r * pc * yz * (kx * kx + ky * ky + kz * kz);
        let e = (-phi).exp();
        let c = g * e;
        let dot = gphi[0] * gg[0] + gphi[1] * gg[1] + gphi[2] * gg[2];
        let sc = e * (g_t - g * phi_t - lap_g + dot);
        let sp = -lap_phi - (c - 1.0);
        [c, phi, sc, sp]
    }

    /// Applies `f` to every node (i, j, k), k fastest.
    fn nodes(&self, tau: f64, mut f: impl FnMut(usize, [f64; 4])) {
        let [x, y, z] = &self.xi;
        let mut p = 0;
        for (i, &xv) in x.iter().enumerate() {
            for &yv in y {
                for &zv in z {
                    f(i, self.point(xv, yv, zv, tau));
                    p += 1;
                }
            }
        }
        debug_assert_eq!(p, x.len() * y.len() * z.len());
    }

    /// The exact (c, ϕ) at the nodes at time t \[s\].
    pub fn exact(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let (mut c, mut phi) = (vec![], vec![]);
        self.nodes(t * self.k, |_, v| {
            c.push(v[0]);
            phi.push(v[1]);
        });
        (c, phi)
    }

    /// Max-norm errors of `f` against the exact solution at f.t.
    pub fn error(&self, f: &Field3d) -> Mms3dError {
        let (c, phi) = self.exact(f.t);
        let max = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        };
        Mms3dError {
            c: max(&f.c, &c),
            phi: max(&f.phi, &phi),
        }
    }

    /// Newton and GMRES settings tight enough that the solver error is far
    /// below the discretisation error of the finest level (1e-10 weighted
    /// updates, GMRES 1e-12).
    pub fn solver_options() -> Options3d {
        let mut o = Options3d::default();
        o.newton.tol = 1e-4;
        o.newton.atol_c = 1e-8;
        o.newton.atol_phi = 1e-8;
        o.newton.rtol = 1e-8;
        o.newton.max_iter = 20;
        o.krylov.tol = 1e-12;
        o
    }

    /// Integrates from t = 0 (exact c, ϕ consistent) to `t_end` \[s\] with
    /// `o` (fixed steps when `o.fixed_step` is set); the field at t_end and
    /// the work counters.
    pub fn run(&self, t_end: f64, o: &StepOptions3d) -> Result<(Field3d, StepStats, KrylovStats)> {
        o.validate()?;
        let mut it = Integrator3 {
            pnp: &self.pnp,
            forcing: self,
            o: *o,
            total: None,
            steps: StepStats::default(),
            krylov: KrylovStats::default(),
            dt: o.first_step,
        };
        let mut st: State3 = it.consistent(0.0, self.exact(0.0).0);
        it.advance(&mut st, t_end)?;
        Ok((st.field, it.steps, it.krylov))
    }
}

impl Forcing3 for Mms3d {
    fn volts(&self, t: f64) -> f64 {
        V0 * self.time(t * self.k)[0] * self.pnp.scales.thermal_voltage
    }

    fn phi_e(&self, t: f64) -> Vec<f64> {
        let [x, y, z] = &self.xi;
        let h = x[x.len() - 1];
        let tau = t * self.k;
        let mut out = Vec::with_capacity(y.len() * z.len());
        for &yv in y {
            for &zv in z {
                out.push(self.point(h, yv, zv, tau)[1]);
            }
        }
        out
    }

    fn sources(&self, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let vol = &self.pnp.mesh.x.vol;
        let (mut sc, mut sp) = (vec![], vec![]);
        self.nodes(t * self.k, |i, v| {
            sc.push(vol[i] * v[2]);
            sp.push(vol[i] * v[3]);
        });
        Some((sc, sp))
    }
}
