//! The physical FD against the exact 3D solution, and the exact engine
//! against itself at more modes: what the reference costs beside what it
//! verifies.

use ndarray::Array3;

use super::config::ParetoConfig;
use super::sweeps::best_of;
use crate::error::Result;
use crate::plot::ParetoPoint;
use ipmc3d::exact::{ElectrodeProfile as ExactElectrodes, ExactSolution, ModeCounts};
use ipmc3d::fd::manufactured::Mms;
use ipmc3d::fd::{integrate, BoundaryFamily, ElectrodeProfile, RunOptions, Scheme};
use ipmc3d::mesh::{Grid, Side, Spacing, Stretch};
use ipmc3d::signal::VoltageInput;

pub(super) const PHYSICAL: &str = "FD physical vs exact (3D, a_L = 0.5)";
pub(super) const EXACT: &str = "exact engine (the reference; vs 2× modes)";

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
pub(super) fn physical_and_exact(cfg: &ParetoConfig, pts: &mut Vec<ParetoPoint>) -> Result<()> {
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
        let o = RunOptions::new(Scheme::TrBdf2, 1.0, vec![30.0]);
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
