//! The 3D nonlinear PNP ([`ipmc3d::pnp::Pnp3d`]) beside its linear
//! counterpart on the same grid, steps and electrode data: shared by the
//! `coupling_tips` stage (engine `pnp_3d`, with the linear A(z) and with the
//! model's Y·Z trace) and the gap decomposition's `nonlinear` rows; a leaf
//! (it imports no stage).
//!
//! ```text
//! nonlinear:  Pnp3d (dilute, or the scene's Stern/steric), TR-BDF2, fixed steps dt
//! linear:     the physical FD family (Eq 12 linearised), TR-BDF2, the same dt and grid
//! both:       x = ±h at ±V_I(t)/2·E(y, z), E of the spec's ElectrodeProfile:
//!             linear  E = 1 + (a_L − 1) z/L                    [paper Eq (19)]
//!             model   E = Y(y)·Z(z) of U1 at the input's peak  [paper Eq (21)]
//! ```
//!
//! Both engines sample E on the grid's electrode nodes with the one function
//! [`ipmc3d::fd::electrode_amplitude`] (the PNP through
//! [`ipmc3d::pnp::FaceProfile`]), so they hold the same numbers.
//!
//! Both fields are read through the same discrete functionals: the PNP's
//! c = C⁺/C⁻ as the FD's ψ = (1 − c)·F C⁻/κe (ρ = −κe ψ, paper Eq (15)), so
//! the moments are [`fd_moments`] of either coupling on the one grid, and the
//! electrode charge is [`Pnp3d::sample`] of either field (the FD's c, ϕ built
//! from ψ, φ). `Pnp3d::run` returns the scalar samples of every step and the
//! field at the last step only, so moments and tips are taken at `t_end`
//! (the scene puts it at the tip's peak) and the charge at every step.
//!
//! The step is checked by halving it in the 3D driver on the grid's x axis
//! with uniform electrodes at the input's full amplitude (the box's
//! highest-voltage column; 3 × 3 cells in y, z, where the preconditioner is
//! exact and a run is cheap): the largest change of the charge at the common
//! times (`dt_halving_rel`). The x axis is checked by the adaptive 1D
//! driver ([`Pnp1d`]) on the grid's x axis against the fine axis of scene
//! `linearisation` (`x_axis_rel`).

use ndarray::Array3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::stages::moments::{elastica_tip, fd_moments};
use crate::stages::Scene;
use ipmc3d::beam::Beam;
use ipmc3d::exact::Coupling;
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::mesh::{Axis, Grid, Spacing};
use ipmc3d::params::Params;
use ipmc3d::pnp::{sweep_axis, DoubleLayer, Field3d, Options3d, Pnp1d, Pnp3d, StepOptions};
use ipmc3d::signal::VoltageInput;

/// Seconds per node-step of a 3D PNP run at 2.3 V with its linear
/// counterpart and its checks (TR-BDF2 with fixed dt = 0.1 s, ~20 Newton
/// iterations and ~300 GMRES iterations per step, a few step splits):
/// measured ≈ 18 s of CPU for the gap decomposition's two rows on 49×4×4
/// nodes × 17 steps on 2 shared cores, i.e. ≈ 6.8e-4; taken as 6e-4.
pub(crate) const SECONDS_PER_NODE_STEP: f64 = 6e-4;

/// Node-steps of a 3D PNP run.
pub(crate) fn node_steps(n: &Nonlinear3d) -> f64 {
    let nodes: f64 = n.cells.iter().map(|&c| c as f64 + 1.0).product();
    nodes * n.steps() as f64
}

/// A 3D nonlinear PNP run ([`ipmc3d::pnp::Pnp3d`]) and its linear FD
/// counterpart on one grid (tanh-graded x as the stage's FD, uniform y, z)
/// with fixed TR-BDF2 steps from t = 0 to `t_end`, where its moments and
/// tips are taken (put it at the tip's peak).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Nonlinear3d {
    /// Cells \[nx, ny, nz\]: nx 8 ..= 512, ny and nz 3 ..= 64.
    pub cells: [usize; 3],
    /// Fixed step \[s\] in (0, 1\].
    pub dt: f64,
    /// End time \[s\], a multiple of `dt`, at most 400 steps.
    pub t_end: f64,
}

impl Nonlinear3d {
    /// The number of steps t_end/dt.
    pub fn steps(&self) -> usize {
        (self.t_end / self.dt).round() as usize
    }

    /// Range checks; `key` is the section's key (e.g. `coupling_tips.pnp_3d`).
    pub fn check(&self, key: &str) -> std::result::Result<(), (String, String)> {
        let [nx, ny, nz] = self.cells;
        for (k, v, lo, hi) in [
            ("cells[0]", nx, 8, 512),
            ("cells[1]", ny, 3, 64),
            ("cells[2]", nz, 3, 64),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err((
                    format!("{key}.{k}"),
                    format!("{v} is out of range: allowed {lo} ..= {hi}"),
                ));
            }
        }
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err((
                format!("{key}.dt"),
                format!("{} is out of range: allowed (0, 1] s", self.dt),
            ));
        }
        let n = self.t_end / self.dt;
        if !(self.t_end.is_finite()
            && n.round() >= 1.0
            && n.round() <= 400.0
            && (n - n.round()).abs() <= 1e-9 * n.max(1.0))
        {
            return Err((
                format!("{key}.t_end"),
                format!(
                    "{} is out of range: allowed k·dt (dt = {}), k in 1 ..= 400",
                    self.t_end, self.dt
                ),
            ));
        }
        Ok(())
    }
}

/// One engine's numbers (nonlinear or its linear counterpart).
#[derive(Debug, Clone)]
pub(crate) struct Engine3d {
    /// Charge on the electrode x = +h at every step \[C\] (t = k·dt).
    pub q_upper: Vec<f64>,
    /// M(z_k) at t_end for the charge eigenstress \[N·m\].
    pub m_eigenstress: Vec<f64>,
    /// M(z_k) at t_end for the paper's Eq (39) \[N·m\].
    pub m_eq39: Vec<f64>,
    /// The elastica tip at t_end, charge eigenstress \[m\].
    pub tip_eigenstress: f64,
    /// min C⁺ over every node and step \[mol/m³\] (the linear one may be < 0).
    pub c_plus_min: f64,
}

impl Engine3d {
    /// (max |q|, its time) over the steps of `dt`.
    pub(crate) fn q_peak(&self, dt: f64) -> (f64, f64) {
        self.q_upper
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(b, tb), (k, q)| {
                if q.abs() > b {
                    (q.abs(), k as f64 * dt)
                } else {
                    (b, tb)
                }
            })
    }
}

/// Mechanical size of a moment table: max |M|, κL and h·κ (κ = M/(YI)).
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub(crate) struct Bend {
    /// max over z of |M| \[N·m\].
    pub m_max: f64,
    /// max |κ|·L \[rad\].
    pub kappa_l: f64,
    /// max |κ|·h: the surface strain of the bend \[1\].
    pub h_kappa: f64,
}

impl Bend {
    /// The bend of moments `m` on `beam` of half-thickness `h`.
    pub(crate) fn of(m: &[f64], beam: &Beam, h: f64) -> Bend {
        let m_max = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        Bend {
            m_max,
            kappa_l: m_max / beam.yi * beam.length,
            h_kappa: m_max / beam.yi * h,
        }
    }
}

/// The nonlinear run and its linear counterpart.
pub(crate) struct Pair3d {
    pub nonlinear: Engine3d,
    pub linear: Engine3d,
    /// Newton, GMRES iterations and step splits of the nonlinear run.
    pub work: (usize, usize, usize),
}

/// What both runs take.
pub(crate) struct Spec3d<'a> {
    pub grid: &'a Grid,
    /// The electrode data of both runs (linear A(z) or the model's Y·Z).
    pub profile: ElectrodeProfile,
    pub input: VoltageInput,
    pub dt: f64,
    pub steps: usize,
    pub double_layer: DoubleLayer,
    pub alpha0: f64,
}

/// ψ = (1 − c)·F C⁻/κe of a PNP field in the grid's node order.
fn psi_of(p: &Params, grid: &Grid, c: &[f64]) -> Result<Array3<f64>> {
    let s = p.faraday * p.c_minus / p.kappa_e;
    let psi: Vec<f64> = c.iter().map(|c| (1.0 - c) * s).collect();
    Ok(Array3::from_shape_vec(grid.shape(), psi).map_err(|e| {
        ipmc3d::Error::invalid("pnp3d field", e.to_string(), "the grid's node count")
    })?)
}

/// Moments of both couplings and the charge-eigenstress tip of ψ.
fn mechanics(
    scene: &Scene,
    beam: &Beam,
    spec: &Spec3d,
    psi: &Array3<f64>,
) -> Result<(Vec<f64>, Vec<f64>, f64)> {
    let p = &scene.params;
    let eig = Coupling::ChargeEigenstress {
        alpha0: spec.alpha0,
    };
    let m_eig = fd_moments(p, spec.grid, psi, eig)?;
    let m39 = fd_moments(p, spec.grid, psi, Coupling::PaperEq39)?;
    let zs = spec.grid.z.nodes().to_vec();
    let tip = elastica_tip(
        beam,
        &zs,
        m_eig.clone(),
        scene.beam.coordinate,
        scene.beam.tolerance,
    )?;
    Ok((m_eig, m39, tip))
}

/// Runs the nonlinear PNP and the linear FD on `spec` (module doc).
pub(crate) fn run_pair(scene: &Scene, beam: &Beam, spec: &Spec3d) -> Result<Pair3d> {
    let p = &scene.params;
    let s3 = Pnp3d::new(p, spec.grid, spec.profile)?.with_double_layer(spec.double_layer)?;
    let run = s3.run(
        &spec.input,
        spec.dt,
        spec.steps,
        Scheme::TrBdf2,
        &Options3d::default(),
    )?;
    let psi = psi_of(p, spec.grid, &run.field.c)?;
    let (m_eig, m39, tip) = mechanics(scene, beam, spec, &psi)?;
    let nonlinear = Engine3d {
        q_upper: run.samples.iter().map(|s| s.q_upper).collect(),
        m_eigenstress: m_eig,
        m_eq39: m39,
        tip_eigenstress: tip,
        c_plus_min: run
            .samples
            .iter()
            .fold(f64::INFINITY, |a, s| a.min(s.c_plus_min)),
    };
    let linear = linear_counterpart(scene, beam, spec, &s3)?;
    let st = run.stats;
    Ok(Pair3d {
        nonlinear,
        linear,
        work: (st.newton_iterations, st.krylov_iterations, st.step_splits),
    })
}

/// The linear physical FD on the same grid, steps and electrode data, read
/// through the PNP's charge functional (module doc). Its Stern layer, if
/// any, is not modelled (the linear FD has none): the caller names that.
fn linear_counterpart(scene: &Scene, beam: &Beam, spec: &Spec3d, s3: &Pnp3d) -> Result<Engine3d> {
    let p = &scene.params;
    let times: Vec<f64> = (0..=spec.steps).map(|k| k as f64 * spec.dt).collect();
    let sol = integrate(
        spec.grid,
        p,
        BoundaryFamily::Physical {
            input: spec.input,
            electrodes: spec.profile,
            electrode_field: None,
        },
        &RunOptions::new(Scheme::TrBdf2, spec.dt, times[1..].to_vec()),
    )?;
    let vt = s3.scales().thermal_voltage;
    let mut q_upper = vec![0.0];
    let mut c_min = p.c_minus;
    for (psi, phi) in sol.psi.iter().zip(&sol.phi) {
        let c: Vec<f64> = psi
            .iter()
            .map(|v| 1.0 - p.kappa_e * v / (p.faraday * p.c_minus))
            .collect();
        c_min = c.iter().fold(c_min, |a, c| a.min(c * p.c_minus));
        let f = Field3d {
            t: 0.0,
            voltage: 0.0,
            c,
            phi: phi.iter().map(|v| v / vt).collect(),
        };
        q_upper.push(s3.sample(&f).q_upper);
    }
    let last = sol
        .psi
        .last()
        .ok_or_else(|| ipmc3d::Error::invalid("pnp3d.steps", spec.steps, ">= 1"))?;
    let (m_eig, m39, tip) = mechanics(scene, beam, spec, last)?;
    Ok(Engine3d {
        q_upper,
        m_eigenstress: m_eig,
        m_eq39: m39,
        tip_eigenstress: tip,
        c_plus_min: c_min,
    })
}

/// Peak |q| of the 1D PNP on `axis` (adaptive TR-BDF2, the default
/// tolerances) sampled at k·dt to `t_end`.
fn peak_1d(
    p: &Params,
    axis: &Axis,
    input: &VoltageInput,
    dl: DoubleLayer,
    dt: f64,
    t_end: f64,
) -> Result<f64> {
    let s1 = Pnp1d::new(p, axis)?.with_double_layer(dl)?;
    let n = (t_end / dt).round() as usize;
    let ts: Vec<f64> = (1..=n).map(|k| k as f64 * dt).collect();
    let run = s1.run(input, &ts, &StepOptions::default())?;
    Ok(run
        .samples
        .iter()
        .fold(0.0f64, |a, s| a.max(s.q_upper.abs())))
}

/// max over the common times |q(dt/2) − q(dt)|/max|q(dt)| of the 3D driver
/// with the grid's x axis, 3 × 3 cells in (y, z) and uniform electrodes at
/// the input's amplitude (the 3D box's highest-voltage column; the
/// preconditioner is then exact, so the check costs a fraction of the run).
pub(crate) fn dt_halving_rel(scene: &Scene, spec: &Spec3d) -> Result<f64> {
    let p = &scene.params;
    let grid = Grid {
        x: spec.grid.x.clone(),
        y: Axis::new("grid.y", 0.0, p.w, 3, Spacing::Uniform)?,
        z: Axis::new("grid.z", 0.0, p.l, 3, Spacing::Uniform)?,
    };
    let s3 =
        Pnp3d::new(p, &grid, ElectrodeProfile::Uniform)?.with_double_layer(spec.double_layer)?;
    let o = Options3d::default();
    let q = |dt: f64, steps: usize| -> Result<Vec<f64>> {
        let run = s3.run(&spec.input, dt, steps, Scheme::TrBdf2, &o)?;
        Ok(run.samples.iter().map(|s| s.q_upper).collect())
    };
    let a = q(spec.dt, spec.steps)?;
    let b = q(0.5 * spec.dt, 2 * spec.steps)?;
    let size = a
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let diff = a
        .iter()
        .enumerate()
        .fold(0.0f64, |m, (k, v)| m.max((v - b[2 * k]).abs()));
    Ok(diff / size)
}

/// |q_peak(fine axis)/q_peak(grid's x axis) − 1| of the 1D driver, the
/// fine axis that of scene `linearisation` (400 cells, 0.05 nm first cell).
pub(crate) fn x_axis_rel(scene: &Scene, spec: &Spec3d) -> Result<f64> {
    let p = &scene.params;
    let t_end = spec.steps as f64 * spec.dt;
    let (dl, input) = (spec.double_layer, &spec.input);
    let a = peak_1d(p, &spec.grid.x, input, dl, spec.dt, t_end)?;
    let b = peak_1d(p, &sweep_axis(p, 400)?, input, dl, spec.dt, t_end)?;
    Ok((b / a - 1.0).abs())
}
