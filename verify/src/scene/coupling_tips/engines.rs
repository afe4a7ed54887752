//! The tip trajectories of one input from every engine, for both couplings.
//!
//! | engine | field | electrode data | moment → tip |
//! |---|---|---|---|
//! | `model` | closed form (scene's readings) | its own U1 + U2 trace | M(z) at 33 points → elastica |
//! | `fd` | physical FD family, tanh-graded x | the model's trace φ_model(±h, y, z, t) | M(z_k) at the FD's z nodes → elastica |
//! | `exact` | exact linear blocking-electrode solution | E = Y·Z of U1 (no U2 trace) | small-deflection tip, Eq (59), Talbot |
//! | `pnp` | 1D nonlinear PNP (uniform in y, z) | uniform ±V_I/2 (no z-profile) | uniform M → the exact circular arc of Eq (63), κ = M/(YI) |
//! | `linear_1d` | exact solution, uniform electrodes, 1 mode | uniform ±V_I/2 | small-deflection tip |
//!
//! `linear_1d` is the PNP's linear counterpart (same electrode data, same
//! 1D geometry): PNP/linear_1d is the nonlinearity at the scene's voltage,
//! exact/linear_1d the electrode profile the PNP lacks.

use serde::Serialize;

use super::super::ctx::Ctx;
use super::super::moments::{elastica_tip, fd_moments, model_moments};
use crate::error::Result;
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::Beam;
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, Inversion, ModeCounts, Quantity};
use ipmc3d::fd::{integrate_cancellable, BoundaryFamily, RunOptions, Scheme, SolverChoice};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::model::potential::Model;
use ipmc3d::pnp::{sweep_axis, Pnp1d, StepOptions};
use ipmc3d::signal::VoltageInput;

/// Model samples along z for the elastica (the FD uses its own z nodes).
const MODEL_Z_SAMPLES: usize = 32;

/// One engine's tip trajectory for one coupling.
#[derive(Debug, Clone, Serialize)]
pub(super) struct Trajectory {
    /// `model`, `fd`, `exact`, `pnp`, `linear_1d`.
    pub engine: &'static str,
    /// `paper_eq39` or `charge_eigenstress`.
    pub coupling: &'static str,
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// Tip deflection \[m\].
    pub tip_m: Vec<f64>,
}

impl Trajectory {
    /// (signed tip at the largest |tip|, its time); (0, 0) for an empty one.
    pub fn peak(&self) -> (f64, f64) {
        self.t
            .iter()
            .zip(&self.tip_m)
            .fold(
                (0.0, 0.0),
                |(b, tb), (&t, &v)| {
                    if v.abs() > b.abs() {
                        (v, t)
                    } else {
                        (b, tb)
                    }
                },
            )
    }
}

/// What the engines of one input gave.
pub(super) struct InputRun {
    /// Every trajectory (both couplings).
    pub trajectories: Vec<Trajectory>,
    /// The FD's smallest C⁺ \[mol/m³\] and where (x, y, z, t).
    pub fd_c_plus_min: Option<(f64, [f64; 4])>,
    /// FD cells, for the descriptions.
    pub fd_cells: [usize; 3],
    /// Largest |κL| = |M|L/(YI) of the PNP's uniform moment, per coupling name.
    pub pnp_kappa_l_max: Vec<(&'static str, f64)>,
}

impl InputRun {
    /// The trajectory of `engine` for `coupling`, if computed.
    pub fn get(&self, engine: &str, coupling: &str) -> Option<&Trajectory> {
        self.trajectories
            .iter()
            .find(|t| t.engine == engine && t.coupling == coupling)
    }
}

/// The sample times k·dt, k = 0 … t_end/dt.
pub(super) fn sample_times(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

/// Runs every engine for `input`; `eig` is the scene's charge-eigenstress coupling.
pub(super) fn run_input(ctx: &Ctx, input: &VoltageInput, eig: Coupling) -> Result<InputRun> {
    let s = ctx.scene;
    let p = &s.params;
    let c = &s.coupling_tips;
    let couplings = [Coupling::PaperEq39, eig];
    let ts = sample_times(c.t_end, c.dt);
    let beam = Beam::from_params(p, s.beam.inertia)?;
    let (coord, tol) = (s.beam.coordinate, s.beam.tolerance);
    let model = Model::new(p, *input, s.model)?;
    let mut out = Vec::new();

    // The closed form.
    let zs: Vec<f64> = (0..=MODEL_Z_SAMPLES)
        .map(|i| p.l * i as f64 / MODEL_Z_SAMPLES as f64)
        .collect();
    for cp in couplings {
        let mut tips = Vec::with_capacity(ts.len());
        for &t in &ts {
            let m = model_moments(&model, cp, &zs, t)?;
            tips.push(elastica_tip(&beam, &zs, m, coord, tol)?);
        }
        out.push(Trajectory {
            engine: "model",
            coupling: cp.name(),
            t: ts.clone(),
            tip_m: tips,
        });
    }

    // The physical FD holding the model's electrode trace.
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(c.fd_first_cell_m),
    };
    let grid = Grid::new(p, c.fd_cells, [sp, Spacing::Uniform, Spacing::Uniform])?;
    let o = RunOptions {
        scheme: Scheme::TrBdf2,
        dt: c.dt,
        output_times: ts.clone(),
        probes: vec![],
        solver: SolverChoice::Separable,
    };
    let sol = integrate_cancellable(
        &grid,
        p,
        BoundaryFamily::Physical {
            input: *input,
            electrodes: ipmc3d::fd::ElectrodeProfile::Model {
                reading: s.model.z_factor,
                volts: input.peak(),
            },
            electrode_field: Some(&model),
        },
        &o,
        &crate::interrupt::requested,
    )?;
    let fz = grid.z.nodes().to_vec();
    for cp in couplings {
        let mut tips = Vec::with_capacity(ts.len());
        for psi in &sol.psi {
            let m = fd_moments(p, &grid, psi, cp)?;
            tips.push(elastica_tip(&beam, &fz, m, coord, tol)?);
        }
        out.push(Trajectory {
            engine: "fd",
            coupling: cp.name(),
            t: sol.times.clone(),
            tip_m: tips,
        });
    }
    let mut c_min: Option<(f64, [f64; 4])> = None;
    for (n, psi) in sol.psi.iter().enumerate() {
        for ((i, j, k), &v) in psi.indexed_iter() {
            let cp = p.c_minus - p.kappa_e / p.faraday * v;
            if cp.is_finite() && !matches!(c_min, Some(b) if b.0 <= cp) {
                let at = [
                    grid.x.nodes()[i],
                    grid.y.nodes()[j],
                    grid.z.nodes()[k],
                    sol.times[n],
                ];
                c_min = Some((cp, at));
            }
        }
    }
    drop(sol);

    // The exact engine with the model's U1 electrode profile, and with
    // uniform electrodes in 1D (the PNP's linear counterpart).
    let inv = Inversion::Talbot {
        nodes: c.talbot_nodes,
    };
    let stride = match input {
        VoltageInput::Chirp { .. } => c.chirp_exact_stride,
        _ => 1,
    };
    let ex_ts: Vec<f64> = ts.iter().copied().step_by(stride).collect();
    let profile = ElectrodeProfile::Model {
        reading: s.model.z_factor,
        volts: input.peak(),
    };
    let exact = ExactSolution::new(
        p,
        profile,
        ModeCounts {
            ny: 1,
            nz: c.exact_modes_z,
        },
    )?;
    let uniform = ExactSolution::new(p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 })?;
    for (engine, ex, cps) in [
        ("exact", &exact, &couplings[..]),
        ("linear_1d", &uniform, &couplings[1..]),
    ] {
        for &cp in cps {
            let q = Quantity::Tip { coupling: cp, beam };
            let tips = ex_ts
                .iter()
                .map(|&t| ex.response(&q, input, t, inv))
                .collect::<ipmc3d::Result<Vec<f64>>>()?;
            out.push(Trajectory {
                engine,
                coupling: cp.name(),
                t: ex_ts.clone(),
                tip_m: tips,
            });
        }
    }

    // The 1D nonlinear PNP.
    let axis = sweep_axis(p, c.pnp_cells)?;
    let pnp = Pnp1d::new(p, &axis)?;
    let run = pnp.run(input, &ts, &StepOptions::default())?;
    let alpha0 = match eig {
        Coupling::ChargeEigenstress { alpha0 } => alpha0,
        Coupling::PaperEq39 => 0.0,
    };
    // A moment uniform along z bends the strip into a circular arc of
    // curvature κ = M/(YI): Eq (63) solved exactly for any κL, so the tip
    // stays a shape even where the small-deflection M L²/(2YI) would exceed L.
    let mut pnp_kappa_l_max = Vec::new();
    for cp in couplings {
        let moments = run
            .fields
            .iter()
            .map(|f| match cp {
                Coupling::PaperEq39 => pnp.moment_eq39(f, p),
                Coupling::ChargeEigenstress { .. } => pnp.moment_eigenstress(f, alpha0),
            })
            .collect::<ipmc3d::Result<Vec<f64>>>()?;
        let tips = moments
            .iter()
            .map(|m| circular_arc_tip(m / beam.yi, beam.length).0)
            .collect();
        let kl = moments
            .iter()
            .fold(0.0f64, |a, m| a.max((m / beam.yi * beam.length).abs()));
        pnp_kappa_l_max.push((cp.name(), kl));
        out.push(Trajectory {
            engine: "pnp",
            coupling: cp.name(),
            t: ts.clone(),
            tip_m: tips,
        });
    }
    Ok(InputRun {
        trajectories: out,
        fd_c_plus_min: c_min,
        fd_cells: c.fd_cells,
        pnp_kappa_l_max,
    })
}
