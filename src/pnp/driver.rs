//! The 1D time-dependent driver: electrodes x = ±h at ±V_I(t)/2, blocking,
//! C⁺ = C⁻ at t = 0.
//!
//! Start: at t = 0 the ions have not moved (c = 1) and ϕ solves Poisson with
//! the electrode voltage V_I(0) — linear in x. This is the exact state at
//! t = 0⁺ of a voltage step (the dielectric response is instantaneous, the
//! ionic one is not). A [`VoltageInput::Step`] with t0 > 0 is integrated as
//! two constant-voltage segments with the same re-projection of ϕ at t0.

use super::double_layer::DoubleLayer;
use super::newton::NewtonOptions;
use super::operator::{charge_lower, charge_upper, leak_fluxes};
use super::scales::{Mesh, Scales};
use super::stepper::{Forcing, Integrator, State, StepStats, TauOptions};
use crate::error::{Error, Result};
use crate::mesh::Axis;
use crate::params::Params;
use crate::signal::VoltageInput;

/// Time-stepping settings (times in seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOptions {
    /// Relative tolerance of the local error estimate on c = C⁺/C⁻.
    pub rtol: f64,
    /// Absolute tolerance on c.
    pub atol: f64,
    /// First step \[s\].
    pub first_step: f64,
    /// Largest step \[s\].
    pub max_step: f64,
    /// Cap on attempted steps.
    pub max_steps: usize,
    /// Constant step \[s\] without error control (for order studies).
    pub fixed_step: Option<f64>,
    /// Newton settings per stage.
    pub newton: NewtonOptions,
}

impl Default for StepOptions {
    /// rtol 1e-4, atol 1e-6, first step 1e-10 s (≈ 4e-6/K), unbounded steps.
    fn default() -> Self {
        StepOptions {
            rtol: 1e-4,
            atol: 1e-6,
            first_step: 1e-10,
            max_step: f64::INFINITY,
            max_steps: 200_000,
            fixed_step: None,
            newton: NewtonOptions::default(),
        }
    }
}

impl StepOptions {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        for (k, v) in [
            ("step.rtol", self.rtol),
            ("step.atol", self.atol),
            ("step.first_step", self.first_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(k, v, "finite and > 0"));
            }
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(Error::invalid("step.max_step", self.max_step, "> 0"));
        }
        if let Some(k) = self.fixed_step {
            if !(k.is_finite() && k > 0.0) {
                return Err(Error::invalid("step.fixed_step", k, "finite and > 0"));
            }
        }
        self.newton.validate()
    }

    fn tau(&self, k: f64) -> TauOptions {
        TauOptions {
            rtol: self.rtol,
            atol: self.atol,
            first_step: self.first_step * k,
            max_step: self.max_step * k,
            max_steps: self.max_steps,
            fixed_step: self.fixed_step.map(|s| s * k),
            newton: self.newton,
            seconds: 1.0 / k,
        }
    }
}

/// A solution field at one time, nondimensional (see [`crate::pnp`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Time \[s\].
    pub t: f64,
    /// Electrode voltage V_I(t) \[V\].
    pub voltage: f64,
    /// c = C⁺/C⁻ at the nodes.
    pub c: Vec<f64>,
    /// ϕ = φ/(RT/F) at the nodes.
    pub phi: Vec<f64>,
}

/// Scalar outputs at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// V_I(t) \[V\].
    pub voltage: f64,
    /// Charge per area on the electrode x = +h, q = κe ∂xφ(h) \[C/m²\].
    pub q_upper: f64,
    /// Charge per area on the electrode x = −h, −κe ∂xφ(−h) \[C/m²\] (= −q_upper discretely).
    pub q_lower: f64,
    /// min C⁺ \[mol/m³\].
    pub c_plus_min: f64,
    /// max C⁺ \[mol/m³\].
    pub c_plus_max: f64,
    /// Total cation number per area ∫C⁺dx \[mol/m²\] (trapezoid = Σ Vᵢ C⁺ᵢ).
    pub cation_number: f64,
}

/// A run: samples and fields at the output times, work counters.
#[derive(Debug, Clone)]
pub struct Run {
    /// One sample per output time.
    pub samples: Vec<Sample>,
    /// One field per output time.
    pub fields: Vec<Field>,
    /// Work counters.
    pub stats: StepStats,
}

/// The 1D cation-only PNP problem on a graded x-axis.
#[derive(Debug, Clone)]
pub struct Pnp1d {
    scales: Scales,
    mesh: Mesh,
    x: Vec<f64>,
    double_layer: DoubleLayer,
}

struct InputForcing {
    input: VoltageInput,
    seconds: f64,
    vt: f64,
    hold: Option<f64>,
}

impl Forcing for InputForcing {
    fn voltage(&self, tau: f64) -> f64 {
        self.hold
            .unwrap_or_else(|| self.input.at(tau * self.seconds))
            / self.vt
    }
}

impl Pnp1d {
    /// The problem for `p` on `axis` (which must span \[−h, h\]).
    pub fn new(p: &Params, axis: &Axis) -> Result<Pnp1d> {
        let scales = Scales::new(p)?;
        let mesh = Mesh::from_axis(axis, &scales)?;
        Ok(Pnp1d {
            scales,
            mesh,
            x: axis.nodes().to_vec(),
            double_layer: DoubleLayer::default(),
        })
    }

    /// The same problem with the double-layer options `dl` (validated): Stern,
    /// steric and the Faradaic leak in the steady solver and the time runs;
    /// the linear counterpart ([`Pnp1d::steady_linear`]) takes the Stern layer.
    pub fn with_double_layer(mut self, dl: DoubleLayer) -> Result<Pnp1d> {
        dl.validate()?;
        self.double_layer = dl;
        Ok(self)
    }

    /// The double-layer options (all off by default).
    pub fn double_layer(&self) -> &DoubleLayer {
        &self.double_layer
    }

    /// The scaled Faradaic conductance g = 1/r̃, r̃ = σ a R_F = κe K a R_F
    /// (R_F over the resistance of one Debye length of bulk; 0 without a
    /// leak) — see [`super::double_layer`].
    pub fn leak(&self) -> f64 {
        self.double_layer.faradaic.map_or(0.0, |f| {
            1.0 / (self.scales.kappa_e * self.scales.k * self.scales.a * f.r_f_ohm_m2)
        })
    }

    /// The Faradaic current densities (i₊, i₋) \[A/m²\] of `f` at its voltage:
    /// i₊ = η₊/R_F the oxidation current of the electrode x = +h (cations
    /// produced, positive for V > 0), i₋ = η₋/R_F that of x = −h (negative for
    /// V > 0: cations consumed); (0, 0) without a leak. At a steady state
    /// i₊ = −i₋ is the cell current.
    pub fn faradaic_current(&self, f: &Field) -> (f64, f64) {
        let v = f.voltage / self.scales.thermal_voltage;
        let (lo, up) = leak_fluxes(&self.double_layer, self.leak(), v, &f.c, &f.phi);
        // i = F·J_phys = K q₀ J̃; J̃(+h) = −g η₊, J̃(−h) = g η₋.
        let i0 = self.scales.k * self.scales.q0;
        (-i0 * up, i0 * lo)
    }

    /// The physical scales.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// The nondimensional mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Node coordinates x \[m\].
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The scalar outputs of a field.
    pub fn sample(&self, f: &Field) -> Sample {
        let s = &self.scales;
        let (lo, hi) =
            f.c.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
        Sample {
            t: f.t,
            voltage: f.voltage,
            q_upper: s.q0 * charge_upper(&self.mesh, &f.c, &f.phi),
            q_lower: s.q0 * charge_lower(&self.mesh, &f.c, &f.phi),
            c_plus_min: s.c_minus * lo,
            c_plus_max: s.c_minus * hi,
            cation_number: s.c_minus / s.a * self.mesh.integral(&f.c),
        }
    }

    fn field(&self, st: &State, t: f64, volts: f64) -> Field {
        Field {
            t,
            voltage: volts,
            c: st.c.clone(),
            phi: st.phi.clone(),
        }
    }

    /// Integrates from t = 0 (C⁺ = C⁻) and returns the state at each output
    /// time (non-decreasing, ≥ 0).
    pub fn run(&self, input: &VoltageInput, times: &[f64], o: &StepOptions) -> Result<Run> {
        input.validate()?;
        o.validate()?;
        if !times.windows(2).all(|w| w[1] >= w[0])
            || times.iter().any(|t| !(t.is_finite() && *t >= 0.0))
        {
            return Err(Error::invalid(
                "pnp.times",
                format!("{times:?}"),
                "finite, >= 0, non-decreasing",
            ));
        }
        let k = self.scales.k;
        let mut segments: Vec<(f64, Option<f64>)> = Vec::new(); // (start τ, hold)
        match *input {
            VoltageInput::Step { value, t0 } if t0 > 0.0 => {
                segments.push((0.0, Some(0.0)));
                segments.push((t0 * k, Some(value)));
            }
            _ => segments.push((0.0, None)),
        }
        let mut forcing = InputForcing {
            input: *input,
            seconds: 1.0 / k,
            vt: self.scales.thermal_voltage,
            hold: segments[0].1,
        };
        let mut stats = StepStats::default();
        let mut kprop = o.tau(k).fixed_step.unwrap_or(o.first_step * k);
        let mut st = Integrator::new(&self.mesh, &forcing, o.tau(k))
            .with_layer(self.double_layer, self.leak())
            .consistent(0.0, vec![1.0; self.mesh.len()]);
        let (mut samples, mut fields) = (Vec::new(), Vec::new());
        let mut seg = 0;
        for &t_out in times {
            let tau_out = t_out * k;
            loop {
                let next_break = segments.get(seg + 1).map(|s| s.0).filter(|&b| b <= tau_out);
                let target = next_break.unwrap_or(tau_out);
                let mut it = Integrator::new(&self.mesh, &forcing, o.tau(k))
                    .with_layer(self.double_layer, self.leak());
                it.k = kprop;
                it.stats = stats;
                it.advance(&mut st, target)?;
                kprop = it.k;
                stats = it.stats;
                if next_break.is_some() {
                    seg += 1;
                    forcing.hold = segments[seg].1;
                    let it = Integrator::new(&self.mesh, &forcing, o.tau(k))
                        .with_layer(self.double_layer, self.leak());
                    st = it.consistent(target, std::mem::take(&mut st.c));
                    kprop = o.tau(k).fixed_step.unwrap_or(o.first_step * k);
                } else {
                    break;
                }
            }
            let volts = forcing.voltage(st.tau) * self.scales.thermal_voltage;
            let f = self.field(&st, t_out, volts);
            samples.push(self.sample(&f));
            fields.push(f);
        }
        Ok(Run {
            samples,
            fields,
            stats,
        })
    }

    /// Steps a constant voltage `volts` from C⁺ = C⁻ until τ ≥ a·h (the
    /// linear charging time h/(a d) in units of 1/K) and the last step's
    /// max|Δc|/Δτ · τ ≤ `tol` (c = C⁺/C⁻ units). For an exponential approach
    /// with time constant T this bounds the distance to the steady state by
    /// tol·T/τ ≤ tol once τ ≥ T. (The step difference is used, not the
    /// pointwise rate f, whose rounding noise in the Debye layers is ~1e-9.)
    /// Returns the final field and the work counters.
    pub fn run_to_steady(
        &self,
        volts: f64,
        tol: f64,
        o: &StepOptions,
    ) -> Result<(Field, StepStats)> {
        o.validate()?;
        if !(tol.is_finite() && tol > 0.0) {
            return Err(Error::invalid("pnp.steady_tol", tol, "finite and > 0"));
        }
        let k = self.scales.k;
        let forcing = InputForcing {
            input: VoltageInput::Constant { value: volts },
            seconds: 1.0 / k,
            vt: self.scales.thermal_voltage,
            hold: None,
        };
        let mut it = Integrator::new(&self.mesh, &forcing, o.tau(k))
            .with_layer(self.double_layer, self.leak());
        let mut st = it.consistent(0.0, vec![1.0; self.mesh.len()]);
        let t_rc = self.scales.half_width();
        loop {
            let (tau0, c0) = (st.tau, st.c.clone());
            it.step(&mut st, f64::INFINITY)?;
            let rate =
                st.c.iter()
                    .zip(&c0)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                    / (st.tau - tau0);
            if st.tau >= t_rc && rate * st.tau <= tol {
                break;
            }
        }
        Ok((self.field(&st, st.tau / k, volts), it.stats))
    }
}
