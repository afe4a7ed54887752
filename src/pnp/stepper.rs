//! Adaptive TR-BDF2 (γ = 2 − √2) for the index-1 DAE (c dynamic, ϕ algebraic)
//! \[Bank1985\], with the embedded error estimate of \[HoseaShampine1996\].
//!
//! ```text
//! TR:    V(c_γ − cₙ) = (γk/2) V(fₙ + f_γ)                      at t + γk
//! BDF2:  c₁ − [c_γ − (1−γ)² cₙ]/(γ(2−γ)) = (1−γ)/(2−γ)·k f₁    at t + k
//! est = 2kC·(fₙ/γ − f_γ/(γ(1−γ)) + f₁/(1−γ)),  C = (−3γ² + 4γ − 2)/(12(2−γ))
//! ```
//!
//! Both stages have θ = γ/2 = (1−γ)/(2−γ) ≈ 0.2929: one Jacobian structure.
//! The method is L-stable and of order 2; `est` ≈ C k³ c‴ (the second divided
//! difference of f over the three stage points), filtered by one solve with
//! the stage matrix (M − θkJ) as Hosea and Shampine recommend. Accept when the RMS of
//! est/(atol + rtol|c|) ≤ 1 and every stage has c > 0; next step
//! k·min(5, max(0.2, 0.9·err^{−1/3})). A failed Newton quarters the step.

use super::double_layer::DoubleLayer;
use super::newton::{self, NewtonOptions};
use super::operator::{poisson, rate, Leak, Stage};
use super::scales::Mesh;
use crate::error::{Error, Result};
use crate::linalg::solve_block2;

use crate::ode::trbdf2::{step_factor, BDF2_HISTORY, BDF2_SCALE, BDF2_THETA, GAMMA, TR_THETA};

/// Time-dependent data of a problem: electrode voltage and optional sources.
pub(crate) trait Forcing {
    /// Nondimensional voltage v(τ) (ϕ(±a h) = ±v/2).
    fn voltage(&self, tau: f64) -> f64;
    /// Cell-integrated sources (c rows, ϕ rows) at τ, if any.
    fn source(&self, _tau: f64, _mesh: &Mesh) -> Option<(Vec<f64>, Vec<f64>)> {
        None
    }
}

/// Integrator settings in nondimensional time τ = K t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TauOptions {
    pub rtol: f64,
    pub atol: f64,
    pub first_step: f64,
    pub max_step: f64,
    pub max_steps: usize,
    pub fixed_step: Option<f64>,
    pub newton: NewtonOptions,
    /// Seconds per unit τ (1/K), for error messages.
    pub seconds: f64,
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error estimate or positivity).
    pub rejections: usize,
    /// Steps retried after a Newton failure.
    pub newton_failures: usize,
    /// Newton iterations over all stages.
    pub newton_iterations: usize,
    /// Largest Newton iteration count of one stage.
    pub max_newton_per_stage: usize,
}

/// The DAE state: time, c, ϕ and f = dc/dτ.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub tau: f64,
    pub c: Vec<f64>,
    pub phi: Vec<f64>,
    pub f: Vec<f64>,
}

pub(crate) struct Integrator<'a, F: Forcing> {
    pub mesh: &'a Mesh,
    pub forcing: &'a F,
    pub o: TauOptions,
    pub stats: StepStats,
    /// Proposed next step.
    pub k: f64,
    /// Double-layer options of every stage.
    pub layer: DoubleLayer,
    /// Scaled Faradaic conductance g = 1/r̃ of every stage (0: blocking).
    pub leak: f64,
}

impl<'a, F: Forcing> Integrator<'a, F> {
    pub fn new(mesh: &'a Mesh, forcing: &'a F, o: TauOptions) -> Self {
        let k = o.fixed_step.unwrap_or(o.first_step);
        Integrator {
            mesh,
            forcing,
            o,
            stats: StepStats::default(),
            k,
            layer: DoubleLayer::default(),
            leak: 0.0,
        }
    }

    /// The same integrator with the double-layer options `layer` and the
    /// scaled Faradaic conductance `leak` (0 without a leak).
    pub fn with_layer(mut self, layer: DoubleLayer, leak: f64) -> Self {
        self.layer = layer;
        self.leak = leak;
        self
    }

    fn leak_at(&self, tau: f64) -> Leak {
        Leak {
            g: self.leak,
            v: self.forcing.voltage(tau),
        }
    }

    /// The consistent state at τ with cations `c`: ϕ from Poisson, f from the fluxes.
    pub fn consistent(&self, tau: f64, c: Vec<f64>) -> State {
        let src = self.forcing.source(tau, self.mesh);
        let phi = poisson(
            self.mesh,
            &c,
            self.forcing.voltage(tau),
            src.as_ref().map(|s| &s.1[..]),
            self.layer.stern.map(|s| s.delta),
        );
        let f = rate(
            self.mesh,
            &self.layer,
            self.leak_at(tau),
            &c,
            &phi,
            src.as_ref(),
        );
        State { tau, c, phi, f }
    }

    fn stage(
        &mut self,
        tau: f64,
        theta_k: f64,
        rhs: &[f64],
        c: &mut [f64],
        phi: &mut [f64],
    ) -> std::result::Result<Vec<f64>, Vec<f64>> {
        let src = self.forcing.source(tau, self.mesh);
        let st = Stage {
            mesh: self.mesh,
            mass: 1.0,
            theta_k,
            rhs,
            v: self.forcing.voltage(tau),
            source: src.as_ref(),
            layer: self.layer,
            leak: self.leak,
        };
        let it = newton::solve(&st, c, phi, &self.o.newton)?;
        self.stats.newton_iterations += it;
        self.stats.max_newton_per_stage = self.stats.max_newton_per_stage.max(it);
        Ok(rate(
            self.mesh,
            &self.layer,
            self.leak_at(tau),
            c,
            phi,
            src.as_ref(),
        ))
    }

    /// One TR-BDF2 attempt of size k: Ok((state, err)) or Err(Newton history).
    fn attempt(&mut self, s: &State, k: f64) -> std::result::Result<(State, f64), Vec<f64>> {
        let g = GAMMA;
        let th = TR_THETA * k;
        let rhs: Vec<f64> = s.c.iter().zip(&s.f).map(|(c, f)| c + th * f).collect();
        let (mut cg, mut pg) = (s.c.clone(), s.phi.clone());
        let fg = self.stage(s.tau + g * k, th, &rhs, &mut cg, &mut pg)?;
        let w = BDF2_SCALE;
        let rhs: Vec<f64> = cg
            .iter()
            .zip(&s.c)
            .map(|(a, b)| w * (a - BDF2_HISTORY * b))
            .collect();
        let (mut c1, mut p1) = (cg.clone(), pg.clone());
        let f1 = self.stage(s.tau + k, BDF2_THETA * k, &rhs, &mut c1, &mut p1)?;
        let cst = (-3.0 * g * g + 4.0 * g - 2.0) / (12.0 * (2.0 - g));
        let nu = self.layer.nu();
        let positive = cg.iter().chain(&c1).all(|&v| v > 0.0 && nu * v < 1.0);
        // Filtered estimate [HoseaShampine1996]: e = (M − θkJ)⁻¹ M·est, i.e.
        // one solve with the BDF2-stage Jacobian; it damps the stiff (and
        // rounding-noise) components the raw divided difference amplifies.
        let mut e: Vec<[f64; 2]> = (0..c1.len())
            .map(|i| {
                let est =
                    2.0 * k * cst * (s.f[i] / g - fg[i] / (g * (1.0 - g)) + f1[i] / (1.0 - g));
                [self.mesh.vol[i] * est, 0.0]
            })
            .collect();
        let st = Stage {
            mesh: self.mesh,
            mass: 1.0,
            theta_k: BDF2_THETA * k,
            rhs: &rhs,
            v: 0.0,
            source: None,
            layer: self.layer,
            leak: self.leak,
        };
        let (mut ja, mut jb, mut jc) = (vec![], vec![], vec![]);
        st.jacobian(&c1, &p1, &mut ja, &mut jb, &mut jc);
        solve_block2(&ja, &jb, &jc, &mut e);
        let mut sum = 0.0;
        for i in 0..c1.len() {
            let sc = self.o.atol + self.o.rtol * s.c[i].abs().max(c1[i].abs());
            sum += (e[i][0] / sc).powi(2);
        }
        let mut err = (sum / c1.len() as f64).sqrt();
        if !positive || !err.is_finite() {
            err = f64::INFINITY;
        }
        Ok((
            State {
                tau: s.tau + k,
                c: c1,
                phi: p1,
                f: f1,
            },
            err,
        ))
    }

    /// One accepted step, at most up to `tau_end`.
    pub fn step(&mut self, s: &mut State, tau_end: f64) -> Result<()> {
        let mut failures = 0;
        loop {
            if self.stats.steps + self.stats.rejections + self.stats.newton_failures
                >= self.o.max_steps
            {
                return Err(Error::NoConvergence {
                    solver: "pnp TR-BDF2".into(),
                    iterations: self.o.max_steps,
                    residual: (tau_end - s.tau) * self.o.seconds,
                    tolerance: 0.0,
                });
            }
            let k = self.k.min(self.o.max_step);
            let last = s.tau + k >= tau_end * (1.0 - 1e-14);
            let kk = if last { tau_end - s.tau } else { k };
            match self.attempt(s, kk) {
                Err(history) => {
                    failures += 1;
                    self.stats.newton_failures += 1;
                    if self.o.fixed_step.is_some() || failures > 12 || kk < 1e-12 * s.tau.max(1e-3)
                    {
                        return Err(Error::NewtonFailed {
                            solver: "pnp TR-BDF2 stage".into(),
                            time: s.tau * self.o.seconds,
                            step: kk * self.o.seconds,
                            residuals: history,
                        });
                    }
                    self.k = 0.25 * kk;
                }
                Ok((new, err)) => {
                    if self.o.fixed_step.is_some() {
                        if !err.is_finite() {
                            return Err(Error::NonFinite {
                                stage: "pnp fixed-step TR-BDF2".into(),
                                quantity: "c (non-positive or non-finite)".into(),
                                value: err,
                            });
                        }
                        *s = new;
                        self.stats.steps += 1;
                        return Ok(());
                    }
                    if err <= 1.0 {
                        *s = new;
                        self.stats.steps += 1;
                        if !last {
                            self.k = kk * step_factor(err, true);
                        }
                        return Ok(());
                    }
                    self.stats.rejections += 1;
                    self.k = kk * step_factor(err, false);
                }
            }
        }
    }

    /// Steps until τ = tau_end (the last step lands on it).
    pub(crate) fn advance(&mut self, s: &mut State, tau_end: f64) -> Result<()> {
        while s.tau < tau_end * (1.0 - 1e-14) {
            self.step(s, tau_end)?;
        }
        Ok(())
    }
}
