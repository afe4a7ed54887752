//! The reduced-order transfer functions (the scene's `reduced_order`): a
//! rational model of a few real poles fitted to the exact impedance and to
//! the exact tip ([`ipmc3d::identify::rational`]), and, with the
//! sheet-resistance electrode, the exact engine against the closed-form
//! distributed RC line of Chen–Tan ([`ipmc3d::exact::DistributedRc`]).
//!
//! Fits use `fit_points` log-spaced frequencies of the band; the errors are
//! measured on `check_points` other log-spaced frequencies of the same band.

use std::f64::consts::PI;

use ipmc3d::beam::Beam;
use ipmc3d::exact::{Coupling, DistributedRc, ExactSolution, Quantity, C64};
use ipmc3d::identify::log_frequencies;
use ipmc3d::identify::rational::{fit_rational, RationalModel};
use serde::Serialize;

use super::config::{FrequencyElectrode, ReducedOrderConfig};
use crate::error::Result;
use crate::stages::Scene;

/// One fitted model and its error (series `frequency_reduced_order`).
#[derive(Serialize)]
pub(super) struct Fitted {
    /// What was fitted.
    pub quantity: &'static str,
    /// Poles \[1/s\].
    pub poles: Vec<f64>,
    /// Residues (Ω/s for Z, m/(V·s) for the tip).
    pub residues: Vec<f64>,
    /// Direct term (Ω, m/V).
    pub direct: f64,
    /// max |H_fit − H|/|H| over the check frequencies.
    pub max_rel_error: f64,
}

/// The reduced-order block.
#[derive(Serialize)]
pub(super) struct ReducedOrder {
    /// Band \[Hz\].
    pub f_min_hz: f64,
    /// Band \[Hz\].
    pub f_max_hz: f64,
    /// The impedance (a pole at 0 plus `poles − 1` real poles) and the tip
    /// (`poles` real poles).
    pub fits: Vec<Fitted>,
    /// Sheet electrode only: max |Z_exact − Z_line|/|Z_line| over the check frequencies.
    pub chen_tan_z_rel_max: Option<f64>,
    /// Sheet electrode only: the same for the tip with σ = α0ρ (any α0: the ratio is free of it).
    pub chen_tan_tip_rel_max: Option<f64>,
    /// Sheet electrode only: the same for the tip with the paper's Eq (39) coupling.
    pub chen_tan_tip_eq39_rel_max: Option<f64>,
}

fn fitted(quantity: &'static str, m: RationalModel, err: f64) -> Fitted {
    Fitted {
        quantity,
        poles: m.poles,
        residues: m.residues,
        direct: m.direct,
        max_rel_error: err,
    }
}

fn max_rel(a: &[C64], b: &[C64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / y.norm())
        .fold(0.0, f64::max)
}

/// The fits and the closed-form comparison on `ex` (the sweep's exact solution).
pub(super) fn compute(
    scene: &Scene,
    cfg: &ReducedOrderConfig,
    ex: &ExactSolution,
    coupling: Coupling,
    beam: &Beam,
) -> Result<ReducedOrder> {
    let to_s = |fs: Vec<f64>| -> Vec<C64> {
        fs.into_iter()
            .map(|f| C64::new(0.0, 2.0 * PI * f))
            .collect()
    };
    let fit_s = to_s(log_frequencies(cfg.f_min_hz, cfg.f_max_hz, cfg.fit_points));
    // Check frequencies offset from the fit ones (half a step in log f).
    let ratio = (cfg.f_max_hz / cfg.f_min_hz).powf(0.5 / (cfg.check_points as f64 - 1.0));
    let chk_s = to_s(
        log_frequencies(cfg.f_min_hz, cfg.f_max_hz / ratio, cfg.check_points)
            .into_iter()
            .map(|f| f * ratio.sqrt())
            .collect(),
    );
    let z = |s: &[C64]| {
        s.iter()
            .map(|&v| ex.impedance(v))
            .collect::<ipmc3d::Result<Vec<_>>>()
    };
    let (zf, zc) = (z(&fit_s)?, z(&chk_s)?);
    let mz = fit_rational(&fit_s, &zf, cfg.poles - 1, true)?;
    let ez = mz.max_relative_error(&chk_s, &zc);
    let mut fits = vec![fitted("impedance_ohm", mz, ez)];
    let q = Quantity::Tip {
        coupling,
        beam: *beam,
    };
    let tip = |s: &[C64]| {
        s.iter()
            .map(|&v| ex.transfer(&q, v))
            .collect::<ipmc3d::Result<Vec<_>>>()
    };
    let (tf, tc) = (tip(&fit_s)?, tip(&chk_s)?);
    if tf.iter().chain(&tc).all(|v| v.norm() > 0.0) {
        let mt = fit_rational(&fit_s, &tf, cfg.poles, false)?;
        let et = mt.max_relative_error(&chk_s, &tc);
        fits.push(fitted("tip_m_per_volt", mt, et));
    }
    let (mut cz, mut ct, mut ct39) = (None, None, None);
    if scene.frequency.electrode == FrequencyElectrode::SheetResistance {
        let rc = DistributedRc::new(&scene.params, scene.frequency.sheet_ohm_per_square)?;
        cz = Some(max_rel(
            &zc,
            &chk_s.iter().map(|&s| rc.impedance(s)).collect::<Vec<_>>(),
        ));
        let eig = Quantity::Tip {
            coupling: Coupling::ChargeEigenstress { alpha0: 1.0 },
            beam: *beam,
        };
        let te = chk_s
            .iter()
            .map(|&v| ex.transfer(&eig, v))
            .collect::<ipmc3d::Result<Vec<_>>>()?;
        let le: Vec<C64> = chk_s
            .iter()
            .map(|&s| rc.tip_charge_eigenstress(s, 1.0, beam))
            .collect();
        ct = Some(max_rel(&te, &le));
        let p39 = Quantity::Tip {
            coupling: Coupling::PaperEq39,
            beam: *beam,
        };
        let t39 = chk_s
            .iter()
            .map(|&v| ex.transfer(&p39, v))
            .collect::<ipmc3d::Result<Vec<_>>>()?;
        let l39: Vec<C64> = chk_s.iter().map(|&s| rc.tip_paper_eq39(s, beam)).collect();
        ct39 = Some(max_rel(&t39, &l39));
    }
    Ok(ReducedOrder {
        f_min_hz: cfg.f_min_hz,
        f_max_hz: cfg.f_max_hz,
        fits,
        chen_tan_z_rel_max: cz,
        chen_tan_tip_rel_max: ct,
        chen_tan_tip_eq39_rel_max: ct39,
    })
}
