//! The `frequency` stage (issue 11): impedance and tip response against
//! frequency from three sources, the Bode plots and the charging corner.
//!
//! - `exact`: [`ExactSolution::frequency_point`] (any electrode profile).
//! - `fd`: the discrete physical FD operator of the 1D (uniform-electrode)
//!   problem, solved at s = iω ([`physical_1d_response`]: the complex-shifted
//!   solve, not time stepping), on a tanh-graded x-axis resolving the Debye
//!   layers. Z = V̂/(iω Q̂), Q̂ = q̂_e W L.
//! - `model`: the paper's closed form has no charging dynamics: φ =
//!   k1e^{−λt}\[U1 + U2\] follows V_I(t) instantly (V enters U1 as a factor).
//!   Its electrode charge q = κe ∂xφ(h) is therefore in phase with V, so
//!   Z = V/(iωQ) is a pure capacitance (phase −90° at every f, for q > 0)
//!   and the tip is in phase with V (phase 0°, or 180° by sign). Its charge
//!   per volt is the odd-in-V part (q(+1 V) − q(−1 V))/2 at t = 0 (time
//!   factor k1), averaged over the electrode; its tip per volt is the
//!   model's Eq (51) moment the same way, through Eq (59).
//!
//! With uniform electrodes and the paper's Eq (39) coupling the exact and FD
//! tips are exactly 0 (ψ does not vary along y or z); the charge-eigenstress
//! coupling σ = α0ρ is used instead when the scene gives `alpha0`.

use std::f64::consts::PI;

use serde::Serialize;

use super::ctx::Ctx;
use super::schema::{FrequencyConfig, FrequencyElectrode, FrequencySource, Scene};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::report::FrequencyRow;
use ipmc3d::beam::Beam;
use ipmc3d::exact::{Coupling, ElectrodeProfile, ExactSolution, ModeCounts, C64};
use ipmc3d::fd::frequency::physical_1d_response;
use ipmc3d::field::Point;
use ipmc3d::mesh::{Axis, Side, Spacing, Stretch};
use ipmc3d::model::potential::Model;
use ipmc3d::quadrature::Rule;
use ipmc3d::signal::VoltageInput;

/// Check names this stage produces.
pub const CHECKS: &[&str] = &[
    "frequency_fd_vs_exact_z_rel_max",
    "frequency_low_f_rc_rel",
    "frequency_corner_hz",
    "frequency_rc_time_s",
    "frequency_rc_time_pole_vs_rc_rel",
    "frequency_model_phase_dev_deg_max",
];

/// Cosine modes along z for the non-uniform profiles (E_0k of the linear
/// profile decays as 1/k²; the sheet line's charge uses its exact E_00).
const NZ_MODES: usize = 64;

/// Gauss points per axis for the model's electrode average and tip integral.
const MODEL_QUAD: usize = 16;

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

fn row(source: FrequencySource, f_hz: f64, z: C64, q_abs: f64, tip: C64) -> FrequencyRow {
    FrequencyRow {
        source: source.name().into(),
        f_hz,
        z_abs_ohm: z.norm(),
        z_phase_deg: z.arg().to_degrees(),
        q_abs,
        tip_abs_m: tip.norm(),
        tip_phase_deg: tip.arg().to_degrees(),
    }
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

/// The model's electrode charge per area per volt (odd part in V, t = 0,
/// averaged over the electrode) and its small-deflection tip per volt.
fn model_per_volt(s: &Scene, beam: &Beam) -> Result<(f64, f64)> {
    let p = &s.params;
    let build = |v: f64| Model::new(p, VoltageInput::Constant { value: v }, s.model);
    let (mp, mm) = (build(1.0)?, build(-1.0)?);
    let ry = Rule::gauss_legendre(MODEL_QUAD, 0.0, p.w);
    let rz = Rule::gauss_legendre(MODEL_QUAD, 0.0, p.l);
    let mut q = 0.0;
    for (&y, &wy) in ry.nodes.iter().zip(&ry.weights) {
        for (&z, &wz) in rz.nodes.iter().zip(&rz.weights) {
            let pt = Point::new(p.h, y, z, 0.0);
            let g = 0.5 * (mp.eval(pt)?.grad_phi[0] - mm.eval(pt)?.grad_phi[0]);
            q += wy * wz * p.kappa_e * g;
        }
    }
    q /= p.w * p.l;
    let mut tip = 0.0;
    for (&z, &wz) in rz.nodes.iter().zip(&rz.weights) {
        let m = 0.5 * (mp.moment_separable(z, 0.0)? - mm.moment_separable(z, 0.0)?);
        tip += wz * (p.l - z) * m;
    }
    Ok((q, tip / beam.yi))
}

#[derive(Serialize)]
struct Circuit {
    r_bulk_ohm: f64,
    r0_ohm: f64,
    r_series_ohm: f64,
    c_farad: f64,
    corner_hz: f64,
    tau_pole_s: f64,
    tau_rc_s: f64,
    coupling: &'static str,
    notes: Vec<String>,
}

/// Runs the stage.
pub fn run(ctx: &mut Ctx) -> Result<()> {
    let scene = ctx.scene;
    let cfg = &scene.frequency;
    let p = &scene.params;
    let fs = frequencies(cfg);
    let beam = Beam::from_params(p, scene.beam.inertia)?;
    let coupling = match cfg.alpha0 {
        Some(alpha0) => Coupling::ChargeEigenstress { alpha0 },
        None => Coupling::PaperEq39,
    };
    let (prof, counts) = profile(cfg);
    let ex = ExactSolution::new(p, prof, counts)?;
    let area = p.w * p.l;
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
        for &f in &fs {
            let fp = ex.frequency_point(f, coupling, &beam)?;
            let s = C64::new(0.0, 2.0 * PI * f);
            z_exact.push(ex.impedance(s)?);
            let tip = C64::from_polar(fp.tip_abs_m, fp.tip_phase_deg.to_radians());
            rows.push(row(
                FrequencySource::Exact,
                f,
                z_exact[z_exact.len() - 1],
                fp.q_abs,
                tip,
            ));
        }
    }
    let mut fd_rel_max: f64 = 0.0;
    if has(FrequencySource::Fd) {
        let sp = Spacing::Tanh {
            toward: Side::Both,
            stretch: Stretch::FirstCell(cfg.fd_first_cell_m),
        };
        let axis = Axis::new("frequency.fd_cells_x", -p.h, p.h, cfg.fd_cells_x, sp)?;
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
                fd_rel_max = fd_rel_max.max((z - ze).norm() / ze.norm());
            }
            rows.push(row(
                FrequencySource::Fd,
                f,
                z,
                r.charge_per_area.norm(),
                tip,
            ));
        }
    }
    let mut model_phase_dev: f64 = 0.0;
    if has(FrequencySource::Model) {
        let (q, tip) = model_per_volt(scene, &beam)?;
        notes.push(format!(
            "model: no charging dynamics — charge {q:e} C/(m²·V) in phase with V, Z = V/(iωQ) a pure capacitance {:e} F (phase −90° for q > 0), tip {tip:e} m/V in phase with V (0° or 180°); moment from the model's own Eq (51) reading, not the exact coupling",
            q * area
        ));
        for &f in &fs {
            let s = C64::new(0.0, 2.0 * PI * f);
            let z = 1.0 / (s * q * area);
            model_phase_dev = model_phase_dev.max((z.arg().to_degrees() + 90.0).abs());
            rows.push(row(
                FrequencySource::Model,
                f,
                z,
                q.abs(),
                C64::new(tip, 0.0),
            ));
        }
    }

    let lf = ex.low_frequency();
    // The sheet line adds a third of its series resistance 2R_sL/W at low f.
    let r_line = match cfg.electrode {
        FrequencyElectrode::SheetResistance => 2.0 * cfg.sheet_ohm_per_square * p.l / p.w / 3.0,
        _ => 0.0,
    };
    let corner = 1.0 / (2.0 * PI * lf.r_bulk * lf.c);
    let tau = ex.charging_time(0.0)?;
    if has(FrequencySource::Fd) && has(FrequencySource::Exact) {
        ctx.check(
            "frequency_fd_vs_exact_z_rel_max",
            fd_rel_max,
            format!(
                "max over {} f of |Z_fd − Z_exact|/|Z_exact|, {} cells tanh-graded, first cell {:e} m",
                fs.len(),
                cfg.fd_cells_x,
                cfg.fd_first_cell_m
            ),
        );
    }
    if let (Some(&z0), Some(&f0)) = (z_exact.first(), fs.first()) {
        let s0 = C64::new(0.0, 2.0 * PI * f0);
        let zc = (lf.r0 + r_line) + 1.0 / (s0 * lf.c);
        ctx.check(
            "frequency_low_f_rc_rel",
            (z0 - zc).norm() / z0.norm(),
            format!(
                "|Z_exact − (R + 1/(iωC))|/|Z| at f = {f0:e} Hz, R = R0 {}= {:e} Ω, C = {:e} F",
                if r_line > 0.0 { "+ 2R_sL/(3W) " } else { "" },
                lf.r0 + r_line,
                lf.c
            ),
        );
    }
    ctx.check(
        "frequency_corner_hz",
        corner,
        format!(
            "1/(2π R_bulk C), R_bulk = {:e} Ω, C = {:e} F (1D, E = 1)",
            lf.r_bulk, lf.c
        ),
    );
    ctx.check(
        "frequency_rc_time_s",
        tau.tau,
        format!(
            "−1/s₁, slowest pole of D(s) (1D), {} bisections",
            tau.iterations
        ),
    );
    ctx.check(
        "frequency_rc_time_pole_vs_rc_rel",
        (tau.tau - lf.tau_rc).abs() / lf.tau_rc,
        format!(
            "|τ_pole − R_bulk C|/(R_bulk C), R_bulk C = {:e} s (expected ≈ 1/(2ah))",
            lf.tau_rc
        ),
    );
    if has(FrequencySource::Model) {
        ctx.check(
            "frequency_model_phase_dev_deg_max",
            model_phase_dev,
            "max over f of |arg Z_model + 90°| (no charging dynamics: a pure capacitance)",
        );
    }

    plot_bode(ctx, &rows, corner, coupling)?;
    ctx.series(
        "frequency",
        "frequency_circuit",
        &Circuit {
            r_bulk_ohm: lf.r_bulk,
            r0_ohm: lf.r0,
            r_series_ohm: lf.r0 + r_line,
            c_farad: lf.c,
            corner_hz: corner,
            tau_pole_s: tau.tau,
            tau_rc_s: lf.tau_rc,
            coupling: coupling.name(),
            notes,
        },
    )?;
    ctx.report.add_frequency_rows("frequency", rows)
}

/// The x/y columns of `source`'s rows.
fn column(
    rows: &[FrequencyRow],
    source: &str,
    y: fn(&FrequencyRow) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    rows.iter()
        .filter(|r| r.source == source)
        .map(|r| (r.f_hz, y(r)))
        .unzip()
}

/// Drawing order: FD markers first, the exact line on top of them.
const SOURCES: [&str; 3] = ["fd", "exact", "model"];

fn plot_bode(ctx: &mut Ctx, rows: &[FrequencyRow], corner: f64, coupling: Coupling) -> Result<()> {
    let series_of = |y: fn(&FrequencyRow) -> f64, positive_only: bool| {
        let mut out = Vec::new();
        let mut skipped = Vec::new();
        for src in SOURCES.iter() {
            let (x, v) = column(rows, src, y);
            if x.is_empty() {
                continue;
            }
            if positive_only && v.iter().all(|&v| v <= 0.0) {
                skipped.push(*src);
                continue;
            }
            let mut s = LineSeries::new(*src, x, v);
            s.markers = *src != "exact";
            s.dashed = *src == "model";
            out.push(s);
        }
        (out, skipped)
    };
    let corner_line = |lo: f64, hi: f64| {
        let mut s = LineSeries::new(
            format!("charging corner 1/(2πR_bulk·C) = {corner:.3} Hz"),
            vec![corner, corner],
            vec![lo, hi],
        );
        s.dashed = true;
        s.markers = false;
        s
    };
    let (mut zs, _) = series_of(|r| r.z_abs_ohm, true);
    let all_z: Vec<f64> = rows
        .iter()
        .map(|r| r.z_abs_ohm)
        .filter(|v| *v > 0.0)
        .collect();
    if let (Some(lo), Some(hi)) = (
        all_z.iter().copied().reduce(f64::min),
        all_z.iter().copied().reduce(f64::max),
    ) {
        zs.push(corner_line(lo, hi));
    }
    let path = ctx.plot("bode_impedance_abs.png");
    lines(
        &path,
        &LinesSpec {
            title: "Impedance |Z| of the strip (model: no charging, pure capacitance)".into(),
            x_label: "frequency f [Hz]".into(),
            y_label: "|Z| [Ω]".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series: zs,
            ..Default::default()
        },
    )?;
    let (mut ph, _) = series_of(|r| r.z_phase_deg, false);
    ph.push(corner_line(-90.0, 0.0));
    let path = ctx.plot("bode_impedance_phase.png");
    lines(
        &path,
        &LinesSpec {
            title: "Impedance phase arg Z".into(),
            x_label: "frequency f [Hz]".into(),
            y_label: "arg Z [deg]".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Linear,
            series: ph,
            ..Default::default()
        },
    )?;
    let (ts, skipped) = series_of(|r| r.tip_abs_m, true);
    let undefined = if skipped.is_empty() {
        String::new()
    } else {
        format!(
            "; {} tip ≡ 0 ({} coupling, uniform E: ψ has no y/z variation) — not drawn",
            skipped.join(", "),
            coupling.name()
        )
    };
    let path = ctx.plot("bode_tip_abs.png");
    lines(
        &path,
        &LinesSpec {
            title: format!(
                "Tip amplitude per volt, {} coupling{undefined}",
                coupling.name()
            ),
            x_label: "frequency f [Hz]".into(),
            y_label: "|tip/V| [m/V]".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            series: ts,
            ..Default::default()
        },
    )?;
    let tp: Vec<LineSeries> = {
        let (all, _) = series_of(|r| r.tip_phase_deg, false);
        all.into_iter()
            .filter(|s| !skipped.contains(&s.name.as_str()))
            .collect()
    };
    let path = ctx.plot("bode_tip_phase.png");
    lines(
        &path,
        &LinesSpec {
            title: format!("Tip phase, {} coupling{undefined}", coupling.name()),
            x_label: "frequency f [Hz]".into(),
            y_label: "arg(tip/V) [deg]".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Linear,
            series: tp,
            ..Default::default()
        },
    )?;
    ctx.series("frequency", "bode", rows)
}
