//! Error-controlled TR-BDF2 for the 3D PNP problem: the 1D method of
//! [`super::stepper`] on the 3D stages of (`newton3d.rs`).
//!
//! ```text
//! TR:    c_γ − (γk/2) f_γ = cₙ + (γk/2) fₙ                     at t + γk
//! BDF2:  c₁ − w k f₁ = [c_γ − (1−γ)² cₙ]/(γ(2−γ))              at t + k
//! est = 2kC·(fₙ/γ − f_γ/(γ(1−γ)) + f₁/(1−γ)),  C = (−3γ² + 4γ − 2)/(12(2−γ))
//! e   = P⁻¹ [V^x·est; 0]
//! ```
//!
//! k = K·Δt (nondimensional), f = dc/dτ, γ = 2 − √2, w = γ/2 ([`crate::ode::trbdf2`]).
//! `est` ≈ C k³ c‴ is the embedded estimate of \[HoseaShampine1996\]; the 1D
//! stepper filters it by one solve with the BDF2 stage matrix (M − θkJ); in
//! 3D the filter is one application of the separable stage preconditioner
//! (`precond3d.rs`) built at (c₁, ϕ₁) — the exact stage matrix of a
//! state constant in (y, z), a close one otherwise (it only scales the
//! estimate's stiff components, as in 1D).
//!
//! Same tolerance semantics as the 1D driver ([`super::StepOptions`]): the
//! step is accepted when the RMS of e/(atol + rtol·max(|cₙ|, |c₁|)) ≤ 1 and
//! every stage has c > 0 (and νc < 1); the next step is
//! k·min(5, max(0.2, 0.9·err^{−1/3})) (at most 0.9k after a rejection). A
//! Newton failure quarters the step. A step below `min_step` ends the run
//! with [`Error::StepSizeTooSmall`], more than `max_steps` attempts with
//! [`Error::NoConvergence`]: no hang.
//!
//! Every stage is one Newton–Krylov solve (`newton3d.rs`) that may
//! also stop on its contraction estimate (two successive full steps with
//! contraction θ and θ/(1 − θ)·‖Δ‖ ≤ tol), from a predictor: the first
//! stage extrapolates the last step linearly in time, the second the first
//! stage (c kept within a factor 2).
//!
//! Start: C⁺ = C⁻ and ϕ consistent with V_I(0) (a constant or a sine input:
//! whatever its value at t = 0). A [`VoltageInput::Step`] with t0 > 0 is two
//! constant segments (0 V, then the value) with ϕ re-projected at t0 and the
//! step restarted at `first_step`, as in 1D.

use super::driver3d::{extrapolate, Field3d, Options3d, Pnp3d, Sample3d};
use super::grid3d::in_pool;
use super::newton3d::KrylovStats;
use super::precond3d::Precond;
use super::stepper::StepStats;
use crate::error::{Error, Result};
use crate::linalg::GmresParams;
use crate::ode::trbdf2::{step_factor, BDF2_HISTORY, BDF2_SCALE, BDF2_THETA, GAMMA, TR_THETA};
use crate::signal::VoltageInput;

/// Time-dependent data of a 3D problem: electrode potential and optional sources.
pub(crate) trait Forcing3 {
    /// V_I(t) \[V\] (reported in the fields).
    fn volts(&self, t: f64) -> f64;
    /// ϕ on the upper electrode plane at t \[s\] (the lower holds −ϕ).
    fn phi_e(&self, t: f64) -> Vec<f64>;
    /// Sources per in-plane area (c rows, ϕ rows) at t, if any.
    fn sources(&self, _t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        None
    }
}

/// The electrode data of a [`VoltageInput`], optionally held at a value.
struct InputForcing<'a> {
    pnp: &'a Pnp3d,
    input: VoltageInput,
    hold: Option<f64>,
}

impl Forcing3 for InputForcing<'_> {
    fn volts(&self, t: f64) -> f64 {
        self.hold.unwrap_or_else(|| self.input.at(t))
    }
    fn phi_e(&self, t: f64) -> Vec<f64> {
        self.pnp.phi_electrode(self.volts(t))
    }
}

/// Settings of [`Pnp3d::run_adaptive`] (times in seconds; the tolerance
/// semantics of the 1D [`super::StepOptions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOptions3d {
    /// Relative tolerance of the local error estimate on c = C⁺/C⁻.
    pub rtol: f64,
    /// Absolute tolerance on c.
    pub atol: f64,
    /// First step \[s\] (also after the jump of a delayed step input).
    pub first_step: f64,
    /// Largest step \[s\].
    pub max_step: f64,
    /// Smallest step \[s\]: a step that must go below it is a typed error.
    pub min_step: f64,
    /// Cap on attempted steps (accepted, rejected and failed).
    pub max_steps: usize,
    /// Constant step \[s\] without error control (for order studies; the
    /// output times should be multiples of it).
    pub fixed_step: Option<f64>,
    /// Newton–Krylov settings of every stage.
    pub solver: Options3d,
}

impl Default for StepOptions3d {
    /// The 1D defaults (rtol 1e-4, atol 1e-6, first step 1e-10 s, unbounded
    /// steps), min step 1e-15 s, 100 000 attempts; the Newton defaults of
    /// [`Options3d`] with GMRES to 1e-6 relative (an inexact Newton
    /// correction: its error, 1e-6 of an update that is itself below the
    /// Newton tolerance at the end, is far below that tolerance).
    fn default() -> Self {
        StepOptions3d {
            rtol: 1e-4,
            atol: 1e-6,
            first_step: 1e-10,
            max_step: f64::INFINITY,
            min_step: 1e-15,
            max_steps: 100_000,
            fixed_step: None,
            solver: Options3d {
                krylov: GmresParams {
                    tol: 1e-6,
                    ..GmresParams::default()
                },
                ..Options3d::default()
            },
        }
    }
}

impl StepOptions3d {
    /// Checks the ranges (key names `pnp3d.step.*`).
    pub fn validate(&self) -> Result<()> {
        for (k, v) in [
            ("pnp3d.step.rtol", self.rtol),
            ("pnp3d.step.atol", self.atol),
            ("pnp3d.step.first_step", self.first_step),
            ("pnp3d.step.min_step", self.min_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(k, v, "finite and > 0"));
            }
        }
        if self.max_step.is_nan() || self.max_step < self.min_step {
            return Err(Error::invalid(
                "pnp3d.step.max_step",
                self.max_step,
                "≥ min_step",
            ));
        }
        if self.max_steps == 0 {
            return Err(Error::invalid("pnp3d.step.max_steps", 0, "≥ 1"));
        }
        if let Some(k) = self.fixed_step {
            if !(k.is_finite() && k > 0.0) {
                return Err(Error::invalid("pnp3d.step.fixed_step", k, "finite and > 0"));
            }
        }
        self.solver.newton.validate()?;
        self.solver.krylov.validate()
    }
}

/// An adaptive run: one sample and one field per output time.
#[derive(Debug, Clone)]
pub struct AdaptiveRun3d {
    /// One sample per output time.
    pub samples: Vec<Sample3d>,
    /// One field per output time.
    pub fields: Vec<Field3d>,
    /// Steps, rejections, Newton failures and Newton iterations.
    pub steps: StepStats,
    /// Newton–Krylov work.
    pub krylov: KrylovStats,
}

/// The state between steps: the field and f = dc/dτ at its time, and the
/// previous step's (t, \[c; ϕ\]) for the first stage's predictor.
pub(crate) struct State3 {
    pub field: Field3d,
    pub f: Vec<f64>,
    pub previous: Option<(f64, Vec<f64>)>,
}

/// One adaptive integration over a forcing.
pub(crate) struct Integrator3<'a> {
    pub pnp: &'a Pnp3d,
    pub forcing: &'a dyn Forcing3,
    pub o: StepOptions3d,
    /// `Some(N₀)`: the conserved Σ V c (no sources).
    pub total: Option<f64>,
    pub steps: StepStats,
    pub krylov: KrylovStats,
    /// Proposed next step \[s\].
    pub dt: f64,
}

/// The consistent state at t with cations `c`: ϕ from Poisson with the
/// forcing's electrode data at t, and the rate f there.
fn consistent_state(pnp: &Pnp3d, forcing: &dyn Forcing3, t: f64, c: Vec<f64>) -> State3 {
    let pe = forcing.phi_e(t);
    let src = forcing.sources(t);
    let field = pnp.consistent_with(
        t,
        forcing.volts(t),
        &pe,
        src.as_ref().map(|s| (&s.0[..], &s.1[..])),
        c,
    );
    let f = pnp.rate_with(&field.c, &field.phi, src.as_ref().map(|s| &s.0[..]));
    State3 {
        field,
        f,
        previous: None,
    }
}

impl Integrator3<'_> {
    /// The consistent state at t with cations `c`.
    pub fn consistent(&self, t: f64, c: Vec<f64>) -> State3 {
        consistent_state(self.pnp, self.forcing, t, c)
    }

    /// One stage at t \[s\] with θk = `tk` from the guess `u`; returns f there.
    fn stage(&mut self, t: f64, tk: f64, rhs: &[f64], u: &mut [f64], dt: f64) -> Result<Vec<f64>> {
        let n = rhs.len();
        let pe = self.forcing.phi_e(t);
        let src = self.forcing.sources(t);
        let srcs = src.as_ref().map(|s| (&s.0[..], &s.1[..]));
        let before = self.krylov.newton_iterations;
        self.pnp.solve_stage(
            t,
            &pe,
            srcs,
            tk,
            rhs,
            u,
            self.total,
            &self.o.solver,
            &mut self.krylov,
            dt,
            true,
        )?;
        let it = self.krylov.newton_iterations - before;
        self.steps.newton_iterations += it;
        self.steps.max_newton_per_stage = self.steps.max_newton_per_stage.max(it);
        Ok(self
            .pnp
            .rate_with(&u[..n], &u[n..], src.as_ref().map(|s| &s.0[..])))
    }

    /// One TR-BDF2 attempt of `dt` seconds: Ok((state, err)).
    fn attempt(&mut self, s: &State3, dt: f64) -> Result<(State3, f64)> {
        let pnp = self.pnp;
        let n = s.field.c.len();
        let (t, k) = (s.field.t, dt * pnp.scales.k);
        let g = GAMMA;
        let th = TR_THETA * k;
        let rhs: Vec<f64> = s
            .field
            .c
            .iter()
            .zip(&s.f)
            .map(|(c, f)| c + th * f)
            .collect();
        let mut un = s.field.c.clone();
        un.extend_from_slice(&s.field.phi);
        let mut ug = match &s.previous {
            Some((tp, up)) if *tp < t => extrapolate(up, &un, g * dt / (t - tp), n, pnp.mesh.nu),
            _ => un,
        };
        let fg = self.stage(t + g * dt, th, &rhs, &mut ug, dt)?;
        let rhs: Vec<f64> = ug[..n]
            .iter()
            .zip(&s.field.c)
            .map(|(a, b)| BDF2_SCALE * (a - BDF2_HISTORY * b))
            .collect();
        let mut un = s.field.c.clone();
        un.extend_from_slice(&s.field.phi);
        let mut u1 = extrapolate(&un, &ug, (1.0 - g) / g, n, pnp.mesh.nu);
        let f1 = self.stage(t + dt, BDF2_THETA * k, &rhs, &mut u1, dt)?;
        let cst = (-3.0 * g * g + 4.0 * g - 2.0) / (12.0 * (2.0 - g));
        let nu = pnp.mesh.nu;
        let positive = ug[..n]
            .iter()
            .chain(&u1[..n])
            .all(|&v| v > 0.0 && nu * v < 1.0);
        let plane = n / pnp.mesh.x.len();
        let mut e = vec![0.0; 2 * n];
        for (p, e) in e[..n].iter_mut().enumerate() {
            let est = 2.0 * k * cst * (s.f[p] / g - fg[p] / (g * (1.0 - g)) + f1[p] / (1.0 - g));
            *e = pnp.mesh.x.vol[p / plane] * est;
        }
        let (c1, phi1) = u1.split_at(n);
        let faces = pnp.mesh.faces(c1, phi1);
        let pc = Precond::new(&pnp.mesh, &pnp.modes, Some(&faces), c1, 1.0, BDF2_THETA * k);
        let mut filtered = vec![0.0; 2 * n];
        pc.apply(&e, &mut filtered);
        let mut sum = 0.0;
        for p in 0..n {
            let sc = self.o.atol + self.o.rtol * s.field.c[p].abs().max(c1[p].abs());
            sum += (filtered[p] / sc).powi(2);
        }
        let mut err = (sum / n as f64).sqrt();
        if !positive || !err.is_finite() {
            err = f64::INFINITY;
        }
        let phi = u1.split_off(n);
        let field = Field3d {
            t: t + dt,
            voltage: self.forcing.volts(t + dt),
            c: u1,
            phi,
        };
        let mut prev = s.field.c.clone();
        prev.extend_from_slice(&s.field.phi);
        let state = State3 {
            field,
            f: f1,
            previous: Some((t, prev)),
        };
        Ok((state, err))
    }

    fn too_small(&self, t: f64, dt: f64) -> Error {
        Error::StepSizeTooSmall {
            solver: "pnp3d adaptive TR-BDF2".into(),
            variable: "t".into(),
            at: t,
            step: dt,
        }
    }

    /// One accepted step, at most up to `t_end` \[s\].
    pub fn step(&mut self, s: &mut State3, t_end: f64) -> Result<()> {
        loop {
            let attempts = self.steps.steps + self.steps.rejections + self.steps.newton_failures;
            if attempts >= self.o.max_steps {
                return Err(Error::NoConvergence {
                    solver: "pnp3d adaptive TR-BDF2 (max_steps)".into(),
                    iterations: self.o.max_steps,
                    residual: t_end - s.field.t,
                    tolerance: 0.0,
                });
            }
            let t = s.field.t;
            let dt = self.o.fixed_step.unwrap_or(self.dt).min(self.o.max_step);
            let last = t + dt >= t_end - 1e-12 * t_end.abs().max(dt);
            let h = if last { t_end - t } else { dt };
            match self.attempt(s, h) {
                Err(e @ Error::NewtonFailed { .. }) => {
                    self.steps.newton_failures += 1;
                    if self.o.fixed_step.is_some() {
                        return Err(e);
                    }
                    self.dt = 0.25 * h;
                    if self.dt < self.o.min_step {
                        return Err(self.too_small(t, self.dt));
                    }
                }
                Err(e) => return Err(e),
                Ok((new, err)) => {
                    if self.o.fixed_step.is_some() {
                        if !err.is_finite() {
                            return Err(Error::NonFinite {
                                stage: "pnp3d fixed-step TR-BDF2".into(),
                                quantity: "c (non-positive or non-finite)".into(),
                                value: err,
                            });
                        }
                        *s = new;
                        self.steps.steps += 1;
                        return Ok(());
                    }
                    if err <= 1.0 {
                        *s = new;
                        self.steps.steps += 1;
                        if !last {
                            self.dt = h * step_factor(err, true);
                        }
                        return Ok(());
                    }
                    self.steps.rejections += 1;
                    self.dt = h * step_factor(err, false);
                    if self.dt < self.o.min_step {
                        return Err(self.too_small(t, self.dt));
                    }
                }
            }
        }
    }

    /// Steps until t = `t_end` (the last step lands on it).
    pub fn advance(&mut self, s: &mut State3, t_end: f64) -> Result<()> {
        while s.field.t < t_end - 1e-12 * t_end.abs() {
            self.step(s, t_end)?;
        }
        Ok(())
    }
}

/// Output times: finite, ≥ 0, non-decreasing.
pub(crate) fn check_times(times: &[f64]) -> Result<()> {
    if !times.windows(2).all(|w| w[1] >= w[0])
        || times.iter().any(|t| !(t.is_finite() && *t >= 0.0))
    {
        return Err(Error::invalid(
            "pnp3d.times",
            format!("{times:?}"),
            "finite, >= 0, non-decreasing",
        ));
    }
    Ok(())
}

impl Pnp3d {
    /// Integrates from t = 0 (C⁺ = C⁻, ϕ consistent with V_I(0)) with
    /// error-controlled TR-BDF2 steps and returns the sample and the field
    /// at each output time `times` \[s\] (finite, ≥ 0, non-decreasing); see
    /// the module doc of `adaptive3d.rs` for the estimate and the control.
    ///
    /// ```no_run
    /// use ipmc3d::fd::ElectrodeProfile;
    /// use ipmc3d::mesh::Grid;
    /// use ipmc3d::params::Params;
    /// use ipmc3d::pnp::{Pnp3d, StepOptions3d};
    /// use ipmc3d::signal::VoltageInput;
    /// let p = Params::default();
    /// let g = Grid::electrode_graded(&p, [128, 4, 16], 2e-9).unwrap();
    /// let s3 = Pnp3d::new(&p, &g, ElectrodeProfile::Linear { a_l: p.a_l.at(1.0) }).unwrap();
    /// let input = VoltageInput::Sine { amplitude: 2.3, frequency: 0.16, phase: 0.0 };
    /// let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.03125).collect();
    /// let run = s3.run_adaptive(&input, &times, &StepOptions3d::default()).unwrap();
    /// println!("{} steps, {} rejected", run.steps.steps, run.steps.rejections);
    /// ```
    pub fn run_adaptive(
        &self,
        input: &VoltageInput,
        times: &[f64],
        o: &StepOptions3d,
    ) -> Result<AdaptiveRun3d> {
        input.validate()?;
        o.validate()?;
        check_times(times)?;
        in_pool(|| {
            let mut segments: Vec<(f64, Option<f64>)> = Vec::new();
            match *input {
                VoltageInput::Step { value, t0 } if t0 > 0.0 => {
                    segments.push((0.0, Some(0.0)));
                    segments.push((t0, Some(value)));
                }
                _ => segments.push((0.0, None)),
            }
            let mut forcing = InputForcing {
                pnp: self,
                input: *input,
                hold: segments[0].1,
            };
            let n = self.mesh.nodes();
            let (mut steps, mut krylov) = (StepStats::default(), KrylovStats::default());
            let mut dt = o.first_step;
            let mut total = None;
            let mut state: Option<State3> = None;
            let (mut samples, mut fields) = (Vec::new(), Vec::new());
            let mut seg = 0;
            for &t_out in times {
                loop {
                    let next_break = segments.get(seg + 1).map(|s| s.0).filter(|&b| b <= t_out);
                    let target = next_break.unwrap_or(t_out);
                    let mut it = Integrator3 {
                        pnp: self,
                        forcing: &forcing,
                        o: *o,
                        total,
                        steps,
                        krylov,
                        dt,
                    };
                    let mut st = match state.take() {
                        Some(st) => st,
                        None => {
                            let st = it.consistent(0.0, vec![1.0; n]);
                            it.total = Some(self.mesh.integral(&st.field.c));
                            st
                        }
                    };
                    it.advance(&mut st, target)?;
                    (steps, krylov, dt, total) = (it.steps, it.krylov, it.dt, it.total);
                    if next_break.is_some() {
                        seg += 1;
                        forcing.hold = segments[seg].1;
                        state = Some(consistent_state(self, &forcing, target, st.field.c));
                        dt = o.first_step;
                    } else {
                        state = Some(st);
                        break;
                    }
                }
                let st = state.as_ref().expect("state after advance");
                let mut f = st.field.clone();
                f.t = t_out;
                samples.push(self.sample(&f));
                fields.push(f);
            }
            Ok(AdaptiveRun3d {
                samples,
                fields,
                steps,
                krylov,
            })
        })
    }
}
