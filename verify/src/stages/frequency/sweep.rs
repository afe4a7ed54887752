//! The sweep: impedance and tip per volt at each frequency from the exact
//! solution and the 1D physical FD (the model's rows are in `model.rs`).

use std::f64::consts::PI;

use super::config::{FrequencyConfig, FrequencyElectrode, FrequencySource};
use super::model;
use super::row::row;
use crate::error::Result;
use crate::report::FrequencyRow;
use crate::stages::Scene;
use ipmc3d::beam::Beam;
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, ModeCounts, C64};
use ipmc3d::fd::frequency::physical_1d_response;
use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};

/// Cosine modes along z for the non-uniform profiles (E_0k of the linear
/// profile decays as 1/k²; the sheet line's charge uses its exact E_00).
const NZ_MODES: usize = 64;

/// The rows of every source and what the checks need of them.
pub(super) struct Sweep {
    /// The sweep frequencies \[Hz\].
    pub fs: Vec<f64>,
    /// The coupling of the exact and FD tips.
    pub coupling: Coupling,
    /// The exact solution of the scene's electrode profile.
    pub exact: ExactSolution,
    /// Every source's rows: exact, then FD, then model.
    pub rows: Vec<FrequencyRow>,
    /// The exact impedance at each frequency (empty without the exact source).
    pub z_exact: Vec<C64>,
    /// max |Z_fd − Z_exact|/|Z_exact|, with both sources.
    pub fd_vs_exact_rel_max: Option<f64>,
    /// max |arg Z_model + 90°| \[deg\], with the model source.
    pub model_phase_dev_deg: Option<f64>,
    /// Notes for the circuit series.
    pub notes: Vec<String>,
}

/// The sweep frequencies: 10^(lo + i(hi − lo)/(n − 1)), snapped to 10^k
/// exactly where the exponent is an integer (to 1e-9).
pub fn frequencies(cfg: &FrequencyConfig) -> Vec<f64> {
    let (lo, hi) = (cfg.f_min_hz.log10(), cfg.f_max_hz.log10());
    let n = cfg.points;
    (0..n)
        .map(|i| {
            if i == 0 {
                return cfg.f_min_hz;
            }
            if i == n - 1 {
                return cfg.f_max_hz;
            }
            let e = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            if (e - e.round()).abs() < 1e-9 {
                10f64.powi(e.round() as i32)
            } else {
                10f64.powf(e)
            }
        })
        .collect()
}

fn profile(cfg: &FrequencyConfig) -> (ElectrodeProfile, ModeCounts) {
    match cfg.electrode {
        FrequencyElectrode::Uniform => (ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 }),
        FrequencyElectrode::Linear => (
            ElectrodeProfile::Linear { a_l: cfg.a_l },
            ModeCounts {
                ny: 1,
                nz: NZ_MODES,
            },
        ),
        FrequencyElectrode::SheetResistance => (
            ElectrodeProfile::SheetResistance {
                ohm_per_square: cfg.sheet_ohm_per_square,
            },
            ModeCounts {
                ny: 1,
                nz: NZ_MODES,
            },
        ),
    }
}

/// Every source the scene lists, at every frequency.
pub(super) fn compute(scene: &Scene) -> Result<Sweep> {
    let cfg = &scene.frequency;
    let p = &scene.params;
    let fs = frequencies(cfg);
    let beam = Beam::from_params(p, scene.beam.inertia)?;
    let coupling = match cfg.alpha0 {
        Some(alpha0) => Coupling::ChargeEigenstress { alpha0 },
        None => Coupling::PaperEq39,
    };
    let (prof, counts) = profile(cfg);
    let exact = ExactSolution::new(p, prof, counts)?;
    let has = |s: FrequencySource| cfg.sources.contains(&s);
    let mut notes = Vec::new();
    if cfg.electrode != FrequencyElectrode::Uniform {
        notes.push(format!(
            "electrode {:?}: exact only — the FD source is the 1D (uniform-electrode) operator and the model has uniform electrodes, so neither applies",
            prof.name()
        ));
    }
    let mut rows = Vec::new();
    let mut z_exact = Vec::new();
    if has(FrequencySource::Exact) {
        (rows, z_exact) = exact_rows(&exact, &fs, coupling, &beam)?;
    }
    let mut fd_vs_exact_rel_max = None;
    if has(FrequencySource::Fd) {
        let (fd, rel_max) = fd_rows(scene, &fs, coupling, &beam, &z_exact)?;
        rows.extend(fd);
        if has(FrequencySource::Exact) {
            fd_vs_exact_rel_max = Some(rel_max);
        }
    }
    let mut model_phase_dev_deg = None;
    if has(FrequencySource::Model) {
        let m = model::rows(scene, &fs, &beam)?;
        notes.push(m.note);
        rows.extend(m.rows);
        model_phase_dev_deg = Some(m.phase_dev_deg);
    }
    Ok(Sweep {
        fs,
        coupling,
        exact,
        rows,
        z_exact,
        fd_vs_exact_rel_max,
        model_phase_dev_deg,
        notes,
    })
}

/// The exact rows and impedances.
fn exact_rows(
    ex: &ExactSolution,
    fs: &[f64],
    coupling: Coupling,
    beam: &Beam,
) -> Result<(Vec<FrequencyRow>, Vec<C64>)> {
    let mut rows = Vec::with_capacity(fs.len());
    let mut z_exact = Vec::with_capacity(fs.len());
    for &f in fs {
        let fp = ex.frequency_point(f, coupling, beam)?;
        let s = C64::new(0.0, 2.0 * PI * f);
        let z = ex.impedance(s)?;
        z_exact.push(z);
        let tip = C64::from_polar(fp.tip_abs_m, fp.tip_phase_deg.to_radians());
        rows.push(row(FrequencySource::Exact, f, z, fp.q_abs, tip));
    }
    Ok((rows, z_exact))
}

/// The 1D physical FD rows (tanh-graded x-axis) and the largest relative
/// distance of their impedance from `z_exact` (0 when `z_exact` is empty).
fn fd_rows(
    scene: &Scene,
    fs: &[f64],
    coupling: Coupling,
    beam: &Beam,
    z_exact: &[C64],
) -> Result<(Vec<FrequencyRow>, f64)> {
    let cfg = &scene.frequency;
    let p = &scene.params;
    let area = p.w * p.l;
    let sp = Spacing::Tanh {
        toward: Side::Both,
        stretch: Stretch::FirstCell(cfg.fd_first_cell_m),
    };
    let axis = Axis::new("frequency.fd_cells_x", -p.h, p.h, cfg.fd_cells_x, sp)?;
    let mut rows = Vec::with_capacity(fs.len());
    let mut rel_max: f64 = 0.0;
    for (i, &f) in fs.iter().enumerate() {
        let s = C64::new(0.0, 2.0 * PI * f);
        let r = physical_1d_response(&axis, p, s)?;
        let z = r.impedance(area);
        // σ = α0ρ: M = α0 W ∫xρ dx = −α0 κe W X1, tip = M L²/(2YI); Eq (39): 0.
        let tip = match coupling {
            Coupling::ChargeEigenstress { alpha0 } => {
                r.x_moment * (-alpha0 * p.kappa_e * p.w * p.l * p.l / (2.0 * beam.yi))
            }
            Coupling::PaperEq39 => C64::default(),
        };
        if let Some(ze) = z_exact.get(i) {
            rel_max = rel_max.max((z - ze).norm() / ze.norm());
        }
        rows.push(row(
            FrequencySource::Fd,
            f,
            z,
            r.charge_per_area.norm(),
            tip,
        ));
    }
    Ok((rows, rel_max))
}
