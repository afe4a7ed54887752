//! The 3D time-dependent driver on the box \[−h, h\] × \[0, W\] × \[0, L\]:
//! electrodes x = ±h at ±V_I(t)/2·A(y, z) (a [`FaceProfile`]: uniform,
//! linear attenuation, the model's Y·Z trace of [`ElectrodeProfile`], or any
//! table on the face nodes), blocking; insulating y and z faces; C⁺ = C⁻ at
//! t = 0 with ϕ solving Poisson for the electrode data at t = 0.
//!
//! Fixed-step time stepping with the schemes of [`SCHEMES_3D`]: backward
//! Euler (order 1) or TR-BDF2 with γ = 2 − √2 (order 2, both L-stable; the
//! stage formulas of the 1D [`super::stepper`]). Every stage is one
//! Newton–Krylov solve ([`super::newton3d`]).

use super::double_layer::DoubleLayer;
use super::electrode3d::FaceProfile;
use super::grid3d::{in_pool, Mesh3};
use super::newton::NewtonOptions;
use super::newton3d::{self, KrylovStats, Stage3};
use super::precond3d::{Modes, Precond};
use super::scales::Scales;
use crate::electrode::ElectrodeProfile;
use crate::error::{Error, Result};
use crate::fd::Scheme;
use crate::linalg::GmresParams;
use crate::mesh::Grid;
use crate::params::Params;
use crate::signal::VoltageInput;

use crate::ode::trbdf2::{BDF2_HISTORY, BDF2_SCALE, BDF2_THETA, GAMMA, TR_THETA};

/// Levels of step halving after a Newton failure (a step may end as 2¹⁰ pieces).
pub(crate) const MAX_SPLITS: usize = 10;

/// The schemes of [`Scheme`] the 3D driver implements (backward Euler,
/// TR-BDF2: both one-step and L-stable); [`Pnp3d::run`] refuses the others
/// with [`Error::UnsupportedScheme`].
pub const SCHEMES_3D: [Scheme; 2] = [Scheme::BackwardEuler, Scheme::TrBdf2];

/// The typed refusal of a scheme outside [`SCHEMES_3D`].
fn unsupported(scheme: Scheme) -> Error {
    Error::UnsupportedScheme {
        solver: "pnp3d".into(),
        scheme: scheme.name().into(),
        supported: SCHEMES_3D.map(Scheme::name).join(", "),
    }
}

/// Solver settings of the 3D driver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options3d {
    /// Newton settings per stage (as in 1D).
    pub newton: NewtonOptions,
    /// GMRES settings of each Newton correction.
    pub krylov: GmresParams,
}

impl Default for Options3d {
    /// The 1D Newton defaults; GMRES(30) to 1e-10 relative, 300 iterations.
    fn default() -> Self {
        Options3d {
            newton: NewtonOptions::default(),
            krylov: GmresParams::default(),
        }
    }
}

/// A 3D solution at one time, nondimensional, node order (i, j, k) with k fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Field3d {
    /// Time \[s\].
    pub t: f64,
    /// V_I(t) \[V\].
    pub voltage: f64,
    /// c = C⁺/C⁻.
    pub c: Vec<f64>,
    /// ϕ = φ/(RT/F).
    pub phi: Vec<f64>,
}

/// Scalar outputs at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample3d {
    /// Time \[s\].
    pub t: f64,
    /// Total charge on the electrode x = +h \[C\].
    pub q_upper: f64,
    /// min C⁺ \[mol/m³\].
    pub c_plus_min: f64,
    /// max C⁺ \[mol/m³\].
    pub c_plus_max: f64,
    /// Total cation number ∫C⁺ dV \[mol\] (trapezoid).
    pub cation_number: f64,
}

/// A fixed-step run: one sample per step (the first at t = 0), the final field.
#[derive(Debug, Clone)]
pub struct Run3d {
    /// Samples at t = 0, dt, 2dt, ….
    pub samples: Vec<Sample3d>,
    /// The field at the last time.
    pub field: Field3d,
    /// Newton–Krylov work.
    pub stats: KrylovStats,
}

/// The predictor u_to + ratio·(u_to − u_from) of a stage's Newton guess
/// (linear extrapolation in time), c = u\[..n\] clamped to \[½, 2\] times
/// its value at u_to (and below the midpoint to 1/ν with a steric limit ν):
/// the guess stays admissible, Newton corrects the rest.
pub(crate) fn extrapolate(from: &[f64], to: &[f64], ratio: f64, n: usize, nu: f64) -> Vec<f64> {
    to.iter()
        .zip(from)
        .enumerate()
        .map(|(q, (t, f))| {
            let v = t + ratio * (t - f);
            if q < n {
                let hi = if nu > 0.0 {
                    (2.0 * t).min(0.5 * (t + 1.0 / nu))
                } else {
                    2.0 * t
                };
                v.clamp(0.5 * t, hi.max(0.5 * t))
            } else {
                v
            }
        })
        .collect()
}

/// The 3D cation-only PNP problem on a graded tensor grid.
pub struct Pnp3d {
    pub(crate) scales: Scales,
    pub(crate) mesh: Mesh3,
    pub(crate) modes: Modes,
    face: FaceProfile,
}

impl Pnp3d {
    /// The problem for `p` on `grid` (the box of `p`) with electrode data
    /// `profile` sampled on the face nodes ([`FaceProfile::from_profile`]:
    /// uniform, linear, or the model's Y·Z trace; sheet resistance refused).
    pub fn new(p: &Params, grid: &Grid, profile: ElectrodeProfile) -> Result<Pnp3d> {
        grid.check_box(p)?;
        let face = FaceProfile::from_profile(p, grid, profile)?;
        Pnp3d::with_face(p, grid, face)
    }

    /// The problem for `p` on `grid` with the electrode amplitude `face`
    /// (ϕ = ±V_I(t)/2·A(y_j, z_k) on the planes x = ±h), whose shape must be
    /// the grid's (y, z) node counts.
    pub fn with_face(p: &Params, grid: &Grid, face: FaceProfile) -> Result<Pnp3d> {
        let scales = Scales::new(p)?;
        grid.check_box(p)?;
        face.check_fits(grid)?;
        Ok(Pnp3d {
            mesh: Mesh3::new(grid, scales.a),
            modes: Modes::new(grid, scales.a),
            scales,
            face,
        })
    }

    /// The electrode amplitude A(y_j, z_k) the problem holds.
    pub fn face(&self) -> &FaceProfile {
        &self.face
    }

    /// The physical scales.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// Node counts (nx, ny, nz).
    pub fn shape(&self) -> (usize, usize, usize) {
        self.mesh.shape()
    }

    /// ϕ on the upper electrode plane at V_I = `volts` (the lower holds −ϕ).
    pub(crate) fn phi_electrode(&self, volts: f64) -> Vec<f64> {
        self.face.scaled(0.5 * volts / self.scales.thermal_voltage)
    }

    /// The consistent field at t with cations `c`: ϕ solves Poisson with the
    /// electrode data (one exact separable solve: P is exact for θk = 0).
    pub fn consistent(&self, t: f64, volts: f64, c: Vec<f64>) -> Field3d {
        let pe = self.phi_electrode(volts);
        self.consistent_with(t, volts, &pe, None, c)
    }

    /// [`Pnp3d::consistent`] with the upper-plane electrode data `pe` and
    /// optional sources (c rows, ϕ rows) of [`Stage3::src`].
    pub(crate) fn consistent_with(
        &self,
        t: f64,
        volts: f64,
        pe: &[f64],
        src: Option<(&[f64], &[f64])>,
        c: Vec<f64>,
    ) -> Field3d {
        let n = self.mesh.nodes();
        let st = Stage3 {
            mesh: &self.mesh,
            mass: 1.0,
            theta_k: 0.0,
            rhs: &c,
            phi_e: pe,
            src,
        };
        let mut u = c.clone();
        u.resize(2 * n, 0.0);
        let mut r = vec![0.0; 2 * n];
        st.residual(&u, &mut r);
        r.iter_mut().for_each(|v| *v = -*v);
        let pc = Precond::new(&self.mesh, &self.modes, None, &c, 1.0, 0.0);
        let mut d = vec![0.0; 2 * n];
        pc.apply(&r, &mut d);
        Field3d {
            t,
            voltage: volts,
            c,
            phi: d[n..].to_vec(),
        }
    }

    /// dc/dτ = −D/V^x at the nodes.
    fn rate(&self, c: &[f64], phi: &[f64]) -> Vec<f64> {
        self.rate_with(c, phi, None)
    }

    /// dc/dτ = (−D + s)/V^x with the optional c-row sources `src` (per in-plane area).
    pub(crate) fn rate_with(&self, c: &[f64], phi: &[f64], src: Option<&[f64]>) -> Vec<f64> {
        let (_, ny, nz) = self.mesh.shape();
        let mut d = vec![0.0; c.len()];
        self.mesh.divergence(c, phi, &mut d);
        match src {
            None => d
                .iter()
                .enumerate()
                .map(|(p, d)| -d / self.mesh.x.vol[p / (ny * nz)])
                .collect(),
            Some(s) => d
                .iter()
                .zip(s)
                .enumerate()
                .map(|(p, (d, s))| (s - d) / self.mesh.x.vol[p / (ny * nz)])
                .collect(),
        }
    }

    /// The same problem with the double-layer options `dl` (validated):
    /// Stern and steric; a Faradaic leak is refused ([`Error::Unsupported`]).
    pub fn with_double_layer(mut self, dl: DoubleLayer) -> Result<Pnp3d> {
        dl.validate()?;
        dl.require_solvable("pnp3d")?;
        self.mesh.nu = dl.nu();
        self.mesh.delta = dl.stern.map(|s| s.delta);
        Ok(self)
    }

    /// The scalar outputs of a field.
    pub fn sample(&self, f: &Field3d) -> Sample3d {
        let s = &self.scales;
        let (lo, hi) =
            f.c.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
        Sample3d {
            t: f.t,
            q_upper: s.q0 / (s.a * s.a) * self.mesh.charge_upper(&f.c, &f.phi),
            c_plus_min: s.c_minus * lo,
            c_plus_max: s.c_minus * hi,
            cation_number: s.c_minus / s.a.powi(3) * self.mesh.integral(&f.c),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn stage(
        &self,
        t: f64,
        volts: f64,
        tk: f64,
        rhs: &[f64],
        u: &mut [f64],
        total: f64,
        o: &Options3d,
        stats: &mut KrylovStats,
        step: f64,
    ) -> Result<()> {
        let pe = self.phi_electrode(volts);
        self.solve_stage(t, &pe, None, tk, rhs, u, Some(total), o, stats, step, false)
    }

    /// One implicit stage V(c − rhs) = θk·(rate) at time t \[s\] with the
    /// electrode data `pe` and optional sources, solved in place from the
    /// guess u = \[c; ϕ\]; `step` \[s\] names the step in the error;
    /// `contraction_stop`: Newton may also stop on its contraction estimate
    /// (`ode::newton::damped_newton_with`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve_stage(
        &self,
        t: f64,
        pe: &[f64],
        src: Option<(&[f64], &[f64])>,
        tk: f64,
        rhs: &[f64],
        u: &mut [f64],
        total: Option<f64>,
        o: &Options3d,
        stats: &mut KrylovStats,
        step: f64,
        contraction_stop: bool,
    ) -> Result<()> {
        let st = Stage3 {
            mesh: &self.mesh,
            mass: 1.0,
            theta_k: tk,
            rhs,
            phi_e: pe,
            src,
        };
        newton3d::solve(
            &st,
            &self.modes,
            u,
            total,
            &o.newton,
            &o.krylov,
            stats,
            contraction_stop,
        )
        .map_err(|residuals| Error::NewtonFailed {
            solver: "pnp3d Newton–Krylov stage".into(),
            time: t,
            step,
            residuals,
        })
    }

    /// One step of `dt` from `f`; on a Newton failure (or a non-positive c)
    /// the step is split in two halves, recursively, at most
    /// [`MAX_SPLITS`] levels deep.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        f: &Field3d,
        dt: f64,
        depth: usize,
        scheme: Scheme,
        input: &VoltageInput,
        total: f64,
        o: &Options3d,
        stats: &mut KrylovStats,
    ) -> Result<Field3d> {
        match self.step(f, dt, scheme, input, total, o, stats) {
            Ok(g) => Ok(g),
            Err(e @ (Error::NewtonFailed { .. } | Error::NonFinite { .. })) => {
                if depth >= MAX_SPLITS {
                    return Err(e);
                }
                stats.step_splits += 1;
                let h = self.advance(f, 0.5 * dt, depth + 1, scheme, input, total, o, stats)?;
                self.advance(&h, 0.5 * dt, depth + 1, scheme, input, total, o, stats)
            }
            Err(e) => Err(e),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn step(
        &self,
        f: &Field3d,
        dt: f64,
        scheme: Scheme,
        input: &VoltageInput,
        total: f64,
        o: &Options3d,
        stats: &mut KrylovStats,
    ) -> Result<Field3d> {
        let n = self.mesh.nodes();
        let t = f.t;
        let kk = self.scales.k;
        let stats = &mut *stats;
        let k = dt * kk;
        let mut u = f.c.clone();
        u.extend_from_slice(&f.phi);
        match scheme {
            Scheme::BackwardEuler => {
                let rhs = f.c.clone();
                self.stage(
                    t + dt,
                    input.at(t + dt),
                    k,
                    &rhs,
                    &mut u,
                    total,
                    o,
                    stats,
                    dt,
                )?;
            }
            Scheme::TrBdf2 => {
                let th = TR_THETA * k;
                let f0 = self.rate(&f.c, &f.phi);
                let rhs: Vec<f64> = f.c.iter().zip(&f0).map(|(c, r)| c + th * r).collect();
                let tg = t + GAMMA * dt;
                self.stage(tg, input.at(tg), th, &rhs, &mut u, total, o, stats, dt)?;
                let (w, g1) = (BDF2_SCALE, BDF2_HISTORY);
                let rhs: Vec<f64> = u[..n]
                    .iter()
                    .zip(&f.c)
                    .map(|(a, b)| w * (a - g1 * b))
                    .collect();
                let mut un = f.c.clone();
                un.extend_from_slice(&f.phi);
                u = extrapolate(&un, &u, (1.0 - GAMMA) / GAMMA, n, self.mesh.nu);
                let th = BDF2_THETA * k;
                self.stage(
                    t + dt,
                    input.at(t + dt),
                    th,
                    &rhs,
                    &mut u,
                    total,
                    o,
                    stats,
                    dt,
                )?;
            }
            Scheme::Bdf2 | Scheme::CrankNicolson => return Err(unsupported(scheme)),
        }
        let phi = u.split_off(n);
        let t = t + dt;
        let f = Field3d {
            t,
            voltage: input.at(t),
            c: u,
            phi,
        };
        let nu = self.mesh.nu;
        if let Some(bad) =
            f.c.iter()
                .find(|c| !(c.is_finite() && **c > 0.0 && nu * **c < 1.0))
        {
            return Err(Error::NonFinite {
                stage: "pnp3d step".into(),
                quantity: "c (non-positive or non-finite)".into(),
                value: *bad,
            });
        }
        Ok(f)
    }

    /// Integrates `steps` fixed steps of `dt` seconds with `scheme` from
    /// t = 0 (C⁺ = C⁻), V_I(t) from `input` (a jump between two steps is
    /// taken as given: the stage at the later time sees the new value).
    pub fn run(
        &self,
        input: &VoltageInput,
        dt: f64,
        steps: usize,
        scheme: Scheme,
        o: &Options3d,
    ) -> Result<Run3d> {
        self.run_steps(input, &vec![dt; steps], scheme, o)
    }

    /// As [`Pnp3d::run`] with the step sizes `dts` \[s\] in turn (e.g. a
    /// geometric sequence from 1/K up, for the fast start of a voltage step).
    pub fn run_steps(
        &self,
        input: &VoltageInput,
        dts: &[f64],
        scheme: Scheme,
        o: &Options3d,
    ) -> Result<Run3d> {
        if !SCHEMES_3D.contains(&scheme) {
            return Err(unsupported(scheme));
        }
        input.validate()?;
        o.newton.validate()?;
        o.krylov.validate()?;
        if let Some(dt) = dts.iter().find(|dt| !(dt.is_finite() && **dt > 0.0)) {
            return Err(Error::invalid("pnp3d.dt", dt, "finite and > 0"));
        }
        in_pool(|| {
            let n = self.mesh.nodes();
            let mut f = self.consistent(0.0, input.at(0.0), vec![1.0; n]);
            let total = self.mesh.integral(&f.c);
            let mut samples = vec![self.sample(&f)];
            let mut stats = KrylovStats::default();
            for &dt in dts {
                f = self.advance(&f, dt, 0, scheme, input, total, o, &mut stats)?;
                samples.push(self.sample(&f));
            }
            Ok(Run3d {
                samples,
                field: f,
                stats,
            })
        })
    }
}
