//! The `pareto` stage: error against wall time for every method, each at a
//! sweep of its accuracy knob — harmonics for the series, cells (and dt) for
//! the FD, tolerance for the beam — so a user can read what an accuracy costs.
//!
//! Errors are each method's own relative error against its exact reference:
//! the series against a converged truncation, the FD against a manufactured
//! solution, the elastica against the circular arc, the physical FD against
//! the exact 3D solution, and the exact engine against itself at twice the modes.

use std::time::Instant;

use super::ctx::Ctx;
use crate::error::Result;
use crate::plot::{pareto, ParetoPoint, ParetoSpec};
use ipmc3d::beam::reference::circular_arc_tip;
use ipmc3d::beam::{solve_arc_length, Beam, MomentCoordinate, Tolerance, Uniform};
use ipmc3d::exact::{ElectrodeProfile as ExactElectrodes, ExactSolution, ModeCounts};
use ipmc3d::fd::manufactured::{max_error, Mms};
use ipmc3d::fd::{
    integrate, integrate_cancellable, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme,
};
use ipmc3d::field::{Field, Point};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::model::coefficients::Coefficients;
use ipmc3d::model::psi::Psi;
use ipmc3d::model::series::{SeriesQuantity, U2Series};
use ipmc3d::signal::VoltageInput;
use ndarray::Array3;

const PHYSICAL: &str = "FD physical vs exact (3D, a_L = 0.5)";
const EXACT: &str = "exact engine (the reference; vs 2× modes)";

/// Volume-weighted L2 of (a − b)/(V/2), V = 1, off the electrode planes.
fn l2_off_electrodes(g: &Grid, a: &Array3<f64>, b: &Array3<f64>) -> f64 {
    let nx = a.dim().0;
    let (xv, yv, zv) = (g.x.volumes(), g.y.volumes(), g.z.volumes());
    let (mut s, mut v) = (0.0, 0.0);
    for ((i, j, k), x) in a.indexed_iter() {
        if i > 0 && i + 1 < nx {
            let w = xv[i] * yv[j] * zv[k];
            s += w * ((x - b[[i, j, k]]) / 0.5).powi(2);
            v += w;
        }
    }
    (s / f64::max(v, f64::MIN_POSITIVE)).sqrt()
}

/// The physical FD (blocking electrodes, linear attenuation a_L = 0.5,
/// a·h = 10, steady state at 1 V) against the exact 3D solution on n×3×n
/// cells, and the exact engine itself (its z-mode count against twice the
/// largest + 1, on the finest grid): what the reference costs beside what
/// it verifies. The FD points' error is the FD's discretisation error; the
/// exact points' error is its mode truncation.
fn physical_and_exact(
    cfg: &crate::scene::schema::ParetoConfig,
    pts: &mut Vec<ParetoPoint>,
) -> Result<()> {
    let Some(&finest) = cfg.physical_cells.iter().max() else {
        return Ok(());
    };
    let p = ipmc3d::params::Params {
        a_l: ipmc3d::params::Attenuation::Constant(0.5),
        ..Mms::unit_params(1.0, 400.0)
    };
    let v = VoltageInput::Constant { value: 1.0 };
    let grid = |n: usize| {
        Grid::new(
            &p,
            [n, 3, n],
            [
                Spacing::Tanh {
                    toward: Side::Both,
                    stretch: Stretch::Factor(2.0),
                },
                Spacing::Uniform,
                Spacing::Uniform,
            ],
        )
    };
    let exact = |nz: usize| {
        ExactSolution::new(
            &p,
            ExactElectrodes::Linear { a_l: 0.5 },
            ModeCounts { ny: 1, nz },
        )
    };
    let n_ref = (2 * cfg.exact_modes.iter().copied().max().unwrap_or(0) + 1).max(4001);
    let reference = exact(n_ref)?;
    let gf = grid(finest)?;
    let ref_finest = reference.fields_on_grid(&gf, &v, 30.0, 24)?.phi;
    for &n in &cfg.physical_cells {
        let g = grid(n)?;
        let o = RunOptions {
            scheme: Scheme::TrBdf2,
            dt: 1.0,
            output_times: vec![30.0],
            probes: vec![],
            solver: Default::default(),
        };
        let family = BoundaryFamily::Physical {
            input: v,
            electrodes: ElectrodeProfile::Linear { a_l: 0.5 },
            electrode_field: None,
        };
        let (sol, secs) = best_of(1, || integrate(&g, &p, family, &o))?;
        let r = if n == finest {
            ref_finest.clone()
        } else {
            reference.fields_on_grid(&g, &v, 30.0, 24)?.phi
        };
        pts.push(ParetoPoint {
            method: PHYSICAL.into(),
            setting: format!("{n}×3×{n}"),
            seconds: secs,
            error: l2_off_electrodes(&g, &sol.phi[0], &r),
        });
    }
    for &nz in &cfg.exact_modes {
        let (phi, secs) = best_of(1, || Ok(exact(nz)?.fields_on_grid(&gf, &v, 30.0, 24)?.phi))?;
        pts.push(ParetoPoint {
            method: EXACT.into(),
            setting: format!("{nz} modes"),
            seconds: secs,
            error: l2_off_electrodes(&gf, &phi, &ref_finest).max(1e-17),
        });
    }
    Ok(())
}

/// Check names this stage produces.
pub const CHECKS: &[&str] = &["pareto_*"];

/// The result of `f` and its best wall time over `n` runs; every run is a
/// safe point for an interrupt.
fn best_of<T>(n: usize, mut f: impl FnMut() -> ipmc3d::Result<T>) -> Result<(T, f64)> {
    let mut best = f64::INFINITY;
    let mut out = None;
    for i in 0..n {
        crate::interrupt::check("the pareto sweep", i)?;
        let t0 = Instant::now();
        let v = f()?;
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(v);
    }
    match out {
        Some(v) => Ok((v, best)),
        None => Err(crate::Error::invalid("repeats", n, ">= 1")),
    }
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let s = ctx.scene;
    let cfg = &s.pareto;
    let p = &s.params;
    let mut pts = Vec::new();

    // Series: U2 on a 32³ grid against N_ref = 2·max N.
    let d = p.derived()?;
    let psi = Psi::from_constants(&p.upsilon, &p.gamma, s.model.psi);
    let g = 32;
    let xs: Vec<f64> = (0..g)
        .map(|i| -p.h + 2.0 * p.h * (i as f64 + 0.5) / g as f64)
        .collect();
    let ys: Vec<f64> = (0..g).map(|i| p.w * (i as f64 + 0.5) / g as f64).collect();
    let zs: Vec<f64> = (0..g).map(|i| p.l * (i as f64 + 0.5) / g as f64).collect();
    let n_ref = 2 * cfg.harmonics.iter().copied().max().unwrap_or(8);
    let reference = U2Series::new(Coefficients::from_psi(
        p.h,
        p.w,
        p.l,
        n_ref,
        d.k_hat,
        &psi,
        s.model.coefficients,
    )?)
    .grid(&xs, &ys, &zs, SeriesQuantity::Value)?;
    let ref_norm = reference
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    for &n in &cfg.harmonics {
        let (u, secs) = best_of(3, || {
            U2Series::new(Coefficients::from_psi(
                p.h,
                p.w,
                p.l,
                n,
                d.k_hat,
                &psi,
                s.model.coefficients,
            )?)
            .grid(&xs, &ys, &zs, SeriesQuantity::Value)
        })?;
        let err = u
            .iter()
            .zip(reference.iter())
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
            / ref_norm;
        pts.push(ParetoPoint {
            method: "series U2 (32³ grid)".into(),
            setting: format!("N={n}"),
            seconds: secs,
            error: err,
        });
    }

    // FD: a manufactured solution on the unit box, TR-BDF2 and BDF2, dt ∝ h.
    let pu = Mms::unit_params(1.0, 1.0);
    let mms = Mms::new(&pu, [3.0, 2.0, 1.0], [0.3, 0.5, 0.7], 0.5);
    let t_end = 0.1;
    for scheme in [Scheme::TrBdf2, Scheme::Bdf2] {
        for &c in &cfg.fd_cells {
            let grid = Grid::uniform(&pu, [c, c, c])?;
            let o = RunOptions {
                scheme,
                dt: 0.4 / c as f64 * t_end,
                output_times: vec![t_end],
                probes: vec![],
                solver: Default::default(),
            };
            let (sol, secs) = best_of(1, || {
                integrate_cancellable(
                    &grid,
                    &pu,
                    BoundaryFamily::Verification { field: &mms },
                    &o,
                    &crate::interrupt::requested,
                )
            })?;
            let scale = mms.phi(Point::new(0.0, 0.5, 0.5, t_end))?.abs().max(1e-3);
            let err = max_error(&grid, &sol.phi[0], t_end, &|q| mms.phi(q))? / scale;
            pts.push(ParetoPoint {
                method: format!("FD {} (MMS)", scheme.name()),
                setting: format!("{c}³"),
                seconds: secs,
                error: err,
            });
        }
    }

    // Beam: uniform moment κL = 2 against the exact arc.
    let beam = Beam::new(1.0, 1.0)?;
    let (x, _, _) = circular_arc_tip(2.0, 1.0);
    for &tol in &cfg.beam_tolerances {
        let t = Tolerance::new(tol)?;
        let (shape, secs) = best_of(5, || {
            solve_arc_length(
                &beam,
                &Uniform::new(2.0)?,
                MomentCoordinate::MaterialArcLength,
                &t,
            )
        })?;
        pts.push(ParetoPoint {
            method: "elastica DOPRI5".into(),
            setting: format!("tol={tol:e}"),
            seconds: secs,
            error: ((shape.tip_x - x).abs() / x).max(1e-17),
        });
    }
    physical_and_exact(cfg, &mut pts)?;
    for m in [
        "series U2 (32³ grid)",
        "FD tr_bdf2 (MMS)",
        "FD bdf2 (MMS)",
        "elastica DOPRI5",
        PHYSICAL,
        EXACT,
    ] {
        if !pts.iter().any(|q| q.method == m) {
            continue;
        }
        let best = pts
            .iter()
            .filter(|q| q.method == m)
            .map(|q| q.error)
            .fold(f64::INFINITY, f64::min);
        ctx.check(
            &format!(
                "pareto_{}_best_error",
                m.split_whitespace()
                    .take(2)
                    .collect::<Vec<_>>()
                    .join("_")
                    .to_lowercase()
            ),
            best,
            format!("smallest relative error reached by {m}"),
        );
    }
    let spec = ParetoSpec {
        title: "Error vs run time, every method".into(),
        x_label: String::new(),
        y_label: "relative error (each against its exact reference)".into(),
        points: pts.clone(),
        size: None,
    };
    let path = ctx.plot("pareto.png");
    pareto(&path, &spec)?;
    crate::atomic::write_atomic(
        &ctx.dir.join("pareto.json"),
        &serde_json::to_vec_pretty(&pts)
            .map_err(|e| crate::Error::invalid("pareto", e, "serializable"))?,
    )?;
    ctx.series("pareto", "pareto", &pts)
}
