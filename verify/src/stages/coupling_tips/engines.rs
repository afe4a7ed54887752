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

use crate::error::Result;
use crate::stages::moments::{elastica_tip, fd_moments, model_moments};
use crate::stages::{Ctx, Scene};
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
    /// The 1D PNP's uniform moment M(t) \[N·m\] at the sample times, per coupling name.
    pub pnp_moments: Vec<(&'static str, Vec<f64>)>,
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

/// What every engine of one input shares.
struct Setup<'a> {
    scene: &'a Scene,
    input: &'a VoltageInput,
    /// The paper's coupling and the scene's charge eigenstress.
    couplings: [Coupling; 2],
    /// Sample times \[s\].
    ts: Vec<f64>,
    beam: Beam,
    /// Where the tips' bends are recorded (`Ctx::record_tip`).
    ctx: &'a Ctx<'a>,
}

/// Runs every engine for `input`; `eig` is the scene's charge-eigenstress coupling.
pub(super) fn run_input(ctx: &Ctx, input: &VoltageInput, eig: Coupling) -> Result<InputRun> {
    let s = ctx.scene;
    let c = &s.coupling_tips;
    let setup = Setup {
        scene: s,
        input,
        couplings: [Coupling::PaperEq39, eig],
        ts: sample_times(c.t_end, c.dt),
        beam: Beam::from_params(&s.params, s.beam.inertia)?,
        ctx,
    };
    let model = Model::new(&s.params, *input, s.model)?;
    let mut trajectories = model_trajectories(&setup, &model)?;
    let fd = fd_trajectories(&setup, &model)?;
    trajectories.extend(fd.trajectories);
    trajectories.extend(exact_trajectories(&setup)?);
    let pnp = pnp_trajectories(&setup, eig)?;
    trajectories.extend(pnp.trajectories);
    Ok(InputRun {
        trajectories,
        fd_c_plus_min: fd.c_plus_min,
        fd_cells: c.fd_cells,
        pnp_kappa_l_max: pnp.kappa_l_max,
        pnp_moments: pnp.moments,
    })
}

/// The closed form: its moment at 33 points along z, then the elastica.
fn model_trajectories(st: &Setup, model: &Model) -> Result<Vec<Trajectory>> {
    let s = st.scene;
    let p = &s.params;
    let (coord, tol) = (s.beam.coordinate, s.beam.tolerance);
    let zs: Vec<f64> = (0..=MODEL_Z_SAMPLES)
        .map(|i| p.l * i as f64 / MODEL_Z_SAMPLES as f64)
        .collect();
    let mut out = Vec::new();
    for cp in st.couplings {
        let mut tips = Vec::with_capacity(st.ts.len());
        for &t in &st.ts {
            let m = model_moments(model, cp, &zs, t)?;
            st.ctx
                .record_tip_table(&format!("model_{}", cp.name()), &m, &st.beam, Some(p.h));
            tips.push(elastica_tip(&st.beam, &zs, m, coord, tol)?);
        }
        out.push(Trajectory {
            engine: "model",
            coupling: cp.name(),
            t: st.ts.clone(),
            tip_m: tips,
        });
    }
    Ok(out)
}

/// The FD's trajectories and its smallest C⁺.
struct FdRun {
    trajectories: Vec<Trajectory>,
    c_plus_min: Option<(f64, [f64; 4])>,
}

/// The physical FD holding the model's electrode trace (its fields are
/// dropped on return, before the next engine runs).
fn fd_trajectories(st: &Setup, model: &Model) -> Result<FdRun> {
    let s = st.scene;
    let p = &s.params;
    let c = &s.coupling_tips;
    let (coord, tol) = (s.beam.coordinate, s.beam.tolerance);
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(c.fd_first_cell_m),
    };
    let grid = Grid::new(p, c.fd_cells, [sp, Spacing::Uniform, Spacing::Uniform])?;
    let o =
        RunOptions::new(Scheme::TrBdf2, c.dt, st.ts.clone()).with_solver(SolverChoice::Separable);
    let sol = integrate_cancellable(
        &grid,
        p,
        BoundaryFamily::Physical {
            input: *st.input,
            electrodes: ipmc3d::fd::ElectrodeProfile::Model {
                reading: s.model.z_factor,
                volts: st.input.peak(),
            },
            electrode_field: Some(model),
        },
        &o,
        &crate::interrupt::requested,
    )?;
    let fz = grid.z.nodes().to_vec();
    let mut trajectories = Vec::new();
    for cp in st.couplings {
        let mut tips = Vec::with_capacity(st.ts.len());
        for psi in &sol.psi {
            let m = fd_moments(p, &grid, psi, cp)?;
            st.ctx
                .record_tip_table(&format!("fd_{}", cp.name()), &m, &st.beam, Some(p.h));
            tips.push(elastica_tip(&st.beam, &fz, m, coord, tol)?);
        }
        trajectories.push(Trajectory {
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
    Ok(FdRun {
        trajectories,
        c_plus_min: c_min,
    })
}

/// The exact engine with the model's U1 electrode profile (both
/// couplings), and with uniform electrodes in 1D (the PNP's linear
/// counterpart, charge eigenstress only).
fn exact_trajectories(st: &Setup) -> Result<Vec<Trajectory>> {
    let s = st.scene;
    let p = &s.params;
    let c = &s.coupling_tips;
    let inv = Inversion::Talbot {
        nodes: c.talbot_nodes,
    };
    let stride = match st.input {
        VoltageInput::Chirp { .. } => c.chirp_exact_stride,
        _ => 1,
    };
    let ex_ts: Vec<f64> = st.ts.iter().copied().step_by(stride).collect();
    let profile = ElectrodeProfile::Model {
        reading: s.model.z_factor,
        volts: st.input.peak(),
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
    let mut out = Vec::new();
    for (engine, ex, cps) in [
        ("exact", &exact, &st.couplings[..]),
        ("linear_1d", &uniform, &st.couplings[1..]),
    ] {
        for &cp in cps {
            let q = Quantity::Tip {
                coupling: cp,
                beam: st.beam,
            };
            let tips = ex_ts
                .iter()
                .map(|&t| ex.response(&q, st.input, t, inv))
                .collect::<ipmc3d::Result<Vec<f64>>>()?;
            // The uniform moment of the same small-deflection tip, 2YI·tip/L² (≤ the clamp moment).
            tips.iter().for_each(|x| {
                st.ctx.record_tip(
                    &format!("{engine}_{}_uniform_equivalent", cp.name()),
                    2.0 * st.beam.yi * x / (st.beam.length * st.beam.length),
                    &st.beam,
                    Some(p.h),
                )
            });
            out.push(Trajectory {
                engine,
                coupling: cp.name(),
                t: ex_ts.clone(),
                tip_m: tips,
            });
        }
    }
    Ok(out)
}

/// The PNP's trajectories and its largest |κL| per coupling name.
struct PnpRun {
    trajectories: Vec<Trajectory>,
    kappa_l_max: Vec<(&'static str, f64)>,
    moments: Vec<(&'static str, Vec<f64>)>,
}

/// The 1D nonlinear PNP; `eig` gives its α0.
fn pnp_trajectories(st: &Setup, eig: Coupling) -> Result<PnpRun> {
    let p = &st.scene.params;
    let c = &st.scene.coupling_tips;
    let beam = &st.beam;
    let axis = sweep_axis(p, c.pnp_cells)?;
    let pnp = Pnp1d::new(p, &axis)?;
    let run = pnp.run(st.input, &st.ts, &StepOptions::default())?;
    let alpha0 = match eig {
        Coupling::ChargeEigenstress { alpha0 } => alpha0,
        Coupling::PaperEq39 => 0.0,
    };
    // A moment uniform along z bends the strip into a circular arc of
    // curvature κ = M/(YI): Eq (63) solved exactly for any κL, so the tip
    // stays a shape even where the small-deflection M L²/(2YI) would exceed L.
    let mut trajectories = Vec::new();
    let mut kappa_l_max = Vec::new();
    let mut all_moments = Vec::new();
    for cp in st.couplings {
        let moments = run
            .fields
            .iter()
            .map(|f| match cp {
                Coupling::PaperEq39 => pnp.moment_eq39(f, p),
                Coupling::ChargeEigenstress { .. } => pnp.moment_eigenstress(f, alpha0),
            })
            .collect::<ipmc3d::Result<Vec<f64>>>()?;
        moments.iter().for_each(|m| {
            st.ctx
                .record_tip(&format!("pnp_{}", cp.name()), *m, beam, Some(p.h))
        });
        let tips = moments
            .iter()
            .map(|m| circular_arc_tip(m / beam.yi, beam.length).0)
            .collect();
        let kl = moments
            .iter()
            .fold(0.0f64, |a, m| a.max((m / beam.yi * beam.length).abs()));
        kappa_l_max.push((cp.name(), kl));
        all_moments.push((cp.name(), moments));
        trajectories.push(Trajectory {
            engine: "pnp",
            coupling: cp.name(),
            t: st.ts.clone(),
            tip_m: tips,
        });
    }
    Ok(PnpRun {
        trajectories,
        kappa_l_max,
        moments: all_moments,
    })
}
