//! The public driver: [`integrate`] a boundary family on a grid.

use std::time::Instant;

use ndarray::{Array2, Array3};
use serde::{Deserialize, Serialize};

use super::interpolate::trilinear;
use super::options::{RunOptions, SolverChoice};
use super::physical::{ElectrodeData, Physical};
use super::scheme::step;
use super::stepper::{Problem, State};
use super::traced::PhysicalTraces;
use super::verification::Verification;
pub use crate::electrode::ElectrodeProfile;
use crate::error::{Error, Result};
use crate::field::Field;
use crate::mesh::Grid;
use crate::model::u1::U1;
use crate::params::Params;
use crate::signal::VoltageInput;

/// Boundary data and initial state of a run.
#[derive(Clone, Copy)]
pub enum BoundaryFamily<'a> {
    /// φ and ψ on all six faces and at t = 0 from `field` (closed form or manufactured).
    Verification {
        /// The field providing boundary values, initial state and forcing.
        field: &'a dyn Field,
    },
    /// Blocking electrodes at x = ±h held at the data of `electrodes`,
    /// insulating elsewhere. Start: ψ = 0 and φ solving Laplace with the
    /// electrode data at t = 0 (the zero state when V_I(0) = 0).
    Physical {
        /// V_I(t).
        input: VoltageInput,
        /// The potential on the electrode planes, ±V_I(t)/2·E(y, z): the
        /// profile type the exact engine uses too. `Uniform`, `Linear{a_l}`
        /// (fixed a_l) and `Model{reading, volts}` (E = Y(y)Z(z) of U1 at
        /// V_I = volts) are evaluated on the electrode nodes once;
        /// `SheetResistance` (a frequency-domain line) is refused.
        electrodes: ElectrodeProfile,
        /// With `electrodes` = [`ElectrodeProfile::Model`]: the field whose
        /// trace φ(±h, y, z, t) the electrodes hold instead (e.g. the
        /// closed-form model with its own input, U2 included, for
        /// like-for-like comparisons). Ignored for the other profiles.
        electrode_field: Option<&'a dyn Field>,
    },
    /// The physical family with `field`'s traces on all six faces: blocking
    /// ions everywhere, φ(x, y, z, t) of `field` held on the electrodes
    /// x = ±h *and* on the side faces y = 0, W and z = 0, L (instead of the
    /// insulating ∂nφ = 0 there). The FD of the model's own problem when
    /// `field` is the closed form. Start: ψ = 0 and φ harmonic with the face
    /// data at t = 0. The stage is not separable (φ wants sine, ψ cosine
    /// transforms in y, z): CG on the Schur complement in χ = ψ − a²φ with
    /// separable solves inside (derivation in the module `traced`); the
    /// run's `solver` option is not used.
    PhysicalTraces {
        /// The field whose φ is held on every face.
        field: &'a dyn Field,
    },
}

impl BoundaryFamily<'_> {
    /// Stable name.
    pub fn name(&self) -> &'static str {
        match self {
            BoundaryFamily::Verification { .. } => "verification",
            BoundaryFamily::Physical { .. } => "physical",
            BoundaryFamily::PhysicalTraces { .. } => "physical_traces",
        }
    }
}

/// Statistics of a run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RunStats {
    /// Cells nx·ny·nz.
    pub cells: usize,
    /// Nodes (unknown fields have this many values).
    pub nodes: usize,
    /// Time steps taken.
    pub steps: usize,
    /// Linear solves.
    pub linear_solves: usize,
    /// Iterations summed over all solves (0 for direct solvers).
    pub linear_iterations: usize,
    /// Linear solver name.
    pub solver: String,
    /// Wall seconds: setup.
    pub seconds_setup: f64,
    /// Wall seconds: time stepping.
    pub seconds_steps: f64,
    /// Wall seconds: outputs (Poisson solves, probes).
    pub seconds_output: f64,
}

/// Probe values at the output times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeSeries {
    /// Probe name.
    pub name: String,
    /// φ \[V\] at each output time.
    pub phi: Vec<f64>,
    /// ψ \[V/m²\] at each output time.
    pub psi: Vec<f64>,
}

/// The result of [`integrate`].
#[derive(Debug, Clone)]
pub struct Solution {
    /// Output times \[s\].
    pub times: Vec<f64>,
    /// φ on every node at each output time \[V\].
    pub phi: Vec<Array3<f64>>,
    /// ψ = ∇²φ on every node at each output time \[V/m²\].
    pub psi: Vec<Array3<f64>>,
    /// Probe series.
    pub probes: Vec<ProbeSeries>,
    /// Statistics.
    pub stats: RunStats,
}

fn validate(grid: &Grid, p: &Params, o: &RunOptions) -> Result<Vec<usize>> {
    grid.check_box(p)?;
    if !(o.dt.is_finite() && o.dt > 0.0) {
        return Err(Error::invalid("dt", o.dt, "finite and > 0 s"));
    }
    if o.output_times.is_empty() {
        return Err(Error::invalid("output_times", "[]", "at least one time"));
    }
    let mut idx = Vec::with_capacity(o.output_times.len());
    for (i, &t) in o.output_times.iter().enumerate() {
        let n = (t / o.dt).round();
        let ok = t.is_finite() && t >= 0.0 && (t - n * o.dt).abs() <= 1e-9 * o.dt.max(t);
        if !ok || n > 1e9 {
            return Err(Error::invalid(
                &format!("output_times[{i}]"),
                t,
                &format!("a multiple of dt = {:e} s in [0, 1e9·dt]", o.dt),
            ));
        }
        let n = n as usize;
        if idx.last().is_some_and(|&l| n <= l) {
            return Err(Error::invalid(
                &format!("output_times[{i}]"),
                t,
                "increasing",
            ));
        }
        idx.push(n);
    }
    let (x, y, z) = (grid.x.nodes(), grid.y.nodes(), grid.z.nodes());
    for (i, pr) in o.probes.iter().enumerate() {
        let inside = |v: f64, a: &[f64]| v >= a[0] && v <= a[a.len() - 1];
        if !(inside(pr.x, x) && inside(pr.y, y) && inside(pr.z, z)) {
            return Err(Error::invalid(
                &format!("probes[{i}] ({})", pr.name),
                format!("({:e}, {:e}, {:e})", pr.x, pr.y, pr.z),
                "inside the box [−h, h]×[0, W]×[0, L]",
            ));
        }
    }
    if let SolverChoice::Pcg(params) = o.solver {
        params.validate()?;
    }
    Ok(idx)
}

/// E(y_j, z_k) of a static electrode profile on the grid's electrode nodes
/// (shape (ny, nz)): the electrode data of the physical FD family
/// ([`BoundaryFamily::Physical`] without `electrode_field`) and of the 3D
/// PNP ([`crate::pnp::FaceProfile`]), so both engines hold the same numbers.
/// `Model` is Y(y_j)·Z(z_k) of U1 \[paper Eq (21)\] at its `volts`; a
/// sheet-resistance electrode has no static profile (it is refused).
///
/// ```
/// use ipmc3d::fd::{electrode_amplitude, ElectrodeProfile};
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Params::default();
/// let g = Grid::uniform(&p, [4, 3, 4]).unwrap();
/// let e = electrode_amplitude(&g, &p, ElectrodeProfile::Linear { a_l: 0.5 }).unwrap();
/// assert_eq!(e.dim(), (4, 5));
/// assert!((e[[1, 4]] - 0.5).abs() < 1e-15 && e[[0, 0]] == 1.0);
/// ```
pub fn electrode_amplitude(
    grid: &Grid,
    p: &Params,
    profile: ElectrodeProfile,
) -> Result<Array2<f64>> {
    let (ys, zs) = (grid.y.nodes(), grid.z.nodes());
    let shape = (ys.len(), zs.len());
    Ok(match profile {
        ElectrodeProfile::Linear { a_l } => {
            if !(a_l.is_finite() && a_l > 0.0) {
                return Err(Error::invalid("electrodes.a_l", a_l, "finite and > 0"));
            }
            Array2::from_shape_fn(shape, |(_, k)| 1.0 + (a_l - 1.0) * zs[k] / p.l)
        }
        ElectrodeProfile::Model { reading, volts } => {
            if !volts.is_finite() {
                return Err(Error::invalid("electrodes.volts", volts, "a finite number"));
            }
            let u1 = U1::new(p, &p.derived()?, reading, volts)?;
            let [_, fy, fz] = u1.factor_tables(&[], ys, zs)?;
            Array2::from_shape_fn(shape, |(j, k)| fy[j] * fz[k])
        }
        ElectrodeProfile::Uniform => Array2::ones(shape),
        ElectrodeProfile::SheetResistance { .. } => {
            return Err(Error::invalid(
                "electrodes",
                profile.name(),
                "uniform, linear or model (a sheet-resistance electrode has no static profile)",
            ))
        }
    })
}

/// Integrates ψ_t = d∇²ψ − Kψ + s, ∇²φ = ψ \[paper Eq (16)\] on `grid` with
/// the boundary family `family`, reporting fields and probes at the output times.
///
/// ```
/// use ipmc3d::fd::{integrate, manufactured::Mms, BoundaryFamily, RunOptions, Scheme};
/// use ipmc3d::mesh::Grid;
/// use ipmc3d::params::Params;
/// let p = Mms::unit_params(1.0, 1.0); // unit box, d = 1, K = 1
/// let f = Mms::new(&p, [3.0, 2.0, 1.0], [0.3, 0.5, 0.7], 0.0);
/// let g = Grid::uniform(&p, [16, 16, 16]).unwrap();
/// let o = RunOptions::new(Scheme::TrBdf2, 0.1, vec![1.0]);
/// let s = integrate(&g, &p, BoundaryFamily::Verification { field: &f }, &o).unwrap();
/// let err = ipmc3d::fd::manufactured::max_error(&g, &s.phi[0], 1.0, &|q| ipmc3d::field::Field::phi(&f, q)).unwrap();
/// assert!(err < 2e-3, "{err}");
/// ```
pub fn integrate(
    grid: &Grid,
    params: &Params,
    family: BoundaryFamily<'_>,
    opts: &RunOptions,
) -> Result<Solution> {
    integrate_cancellable(grid, params, family, opts, &|| false)
}

/// [`integrate`] with a cancellation hook: `cancel` is called once per time
/// step (before the step); when it returns `true` the run stops at that safe
/// point with [`Error::Interrupted`] and returns no partial solution. The
/// library knows nothing of signals: a caller maps Ctrl-C (or a deadline, or
/// a GUI button) onto the hook.
///
/// ```
/// use ipmc3d::fd::{integrate_cancellable, manufactured::Mms, BoundaryFamily, RunOptions, Scheme};
/// use ipmc3d::mesh::Grid;
/// use std::cell::Cell;
/// let p = Mms::unit_params(1.0, 1.0);
/// let f = Mms::new(&p, [3.0, 2.0, 1.0], [0.3, 0.5, 0.7], 0.0);
/// let g = Grid::uniform(&p, [4, 4, 4]).unwrap();
/// let o = RunOptions::new(Scheme::Bdf2, 0.1, vec![1.0]);
/// let polls = Cell::new(0);
/// let stop_after_3 = || { polls.set(polls.get() + 1); polls.get() > 3 };
/// let e = integrate_cancellable(&g, &p, BoundaryFamily::Verification { field: &f }, &o, &stop_after_3)
///     .unwrap_err();
/// assert!(matches!(e, ipmc3d::Error::Interrupted { step: 3, .. }), "{e}");
/// ```
pub fn integrate_cancellable(
    grid: &Grid,
    params: &Params,
    family: BoundaryFamily<'_>,
    opts: &RunOptions,
    cancel: &dyn Fn() -> bool,
) -> Result<Solution> {
    let t0 = Instant::now();
    let dv = params.derived()?;
    let out_steps = validate(grid, params, opts)?;
    if let BoundaryFamily::Physical { input, .. } = family {
        input.validate()?;
        if let SolverChoice::Pcg(params) = opts.solver {
            return Err(Error::Unsupported {
                what: "solver = pcg with the physical family (tol)".into(),
                value: params.tol,
                allowed: "solver = separable: the coupled ψ–φ blocking-electrode stage is solved by the monolithic block solver only".into(),
            });
        }
    }
    let mut problem: Box<dyn Problem + '_> = match family {
        BoundaryFamily::Verification { field } => {
            Box::new(Verification::new(grid, field, params.d, dv.k, opts.solver))
        }
        BoundaryFamily::Physical {
            input,
            electrodes,
            electrode_field,
        } => {
            let data = match (electrodes, electrode_field) {
                (ElectrodeProfile::Model { .. }, Some(f)) => ElectrodeData::Field(f),
                (ElectrodeProfile::SheetResistance { ohm_per_square }, _) => {
                    return Err(Error::Unsupported {
                        what: "electrodes = sheet_resistance with the physical FD family (ohm_per_square)".into(),
                        value: ohm_per_square,
                        allowed: "uniform, linear or model: the sheet-resistance line is solved in the frequency domain by ipmc3d::exact only".into(),
                    })
                }
                (profile, _) => {
                    ElectrodeData::Static(electrode_amplitude(grid, params, profile)?)
                }
            };
            Box::new(Physical::new(grid, params.d, dv.k, dv.a, input, data))
        }
        BoundaryFamily::PhysicalTraces { field } => {
            Box::new(PhysicalTraces::new(grid, params.d, dv.k, dv.a, field)?)
        }
    };
    let (nx, ny, nz) = grid.shape();
    let mut sol = Solution {
        times: Vec::new(),
        phi: Vec::new(),
        psi: Vec::new(),
        probes: opts
            .probes
            .iter()
            .map(|p| ProbeSeries {
                name: p.name.clone(),
                phi: vec![],
                psi: vec![],
            })
            .collect(),
        stats: RunStats {
            cells: grid.cell_count(),
            nodes: nx * ny * nz,
            solver: problem.solver_name().to_string(),
            ..RunStats::default()
        },
    };
    let mut cur = problem.initial()?;
    let mut prev: Option<State> = None;
    sol.stats.seconds_setup = t0.elapsed().as_secs_f64();
    let (mut t_step, mut t_out) = (0.0, 0.0);
    let last = out_steps.last().copied().unwrap_or(0);
    let mut next = 0;
    for n in 0..=last {
        if n > 0 {
            let ts = Instant::now();
            let t = (n - 1) as f64 * opts.dt;
            if cancel() {
                return Err(Error::Interrupted {
                    during: format!("the fd time loop ({} family, t = {t:e} s)", family.name()),
                    step: n - 1,
                });
            }
            let new = step(
                opts.scheme,
                problem.as_mut(),
                t,
                opts.dt,
                &cur,
                prev.as_ref(),
            )?;
            prev = Some(std::mem::replace(&mut cur, new));
            sol.stats.steps += 1;
            t_step += ts.elapsed().as_secs_f64();
        }
        if next < out_steps.len() && out_steps[next] == n {
            let ts = Instant::now();
            let t = n as f64 * opts.dt;
            let phi = problem.phi(t, &cur)?;
            for (pr, series) in opts.probes.iter().zip(sol.probes.iter_mut()) {
                series.phi.push(trilinear(grid, &phi, pr.x, pr.y, pr.z)?);
                series
                    .psi
                    .push(trilinear(grid, &cur.psi, pr.x, pr.y, pr.z)?);
            }
            sol.times.push(t);
            sol.phi.push(phi);
            sol.psi.push(cur.psi.clone());
            next += 1;
            t_out += ts.elapsed().as_secs_f64();
        }
    }
    let (solves, iters) = problem.solver_stats();
    sol.stats.linear_solves = solves;
    sol.stats.linear_iterations = iters;
    sol.stats.seconds_steps = t_step;
    sol.stats.seconds_output = t_out;
    Ok(sol)
}
