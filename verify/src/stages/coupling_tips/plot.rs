//! `coupling_tips_<input>.png`: four panels — for each coupling, the 3D
//! linear engines (model, FD, exact) and the 1D engines (PNP, linear 1D) —
//! each with its own axis, since the couplings and the 1D/3D tips differ by
//! orders of magnitude. Inside a panel, curves whose peaks differ by more
//! than 10× are drawn normalised by their peak (the scale in the legend and
//! the panel title). Curves that are undefined or identically zero are a
//! note under the plot, not a legend entry.

use super::engines::{InputRun, Trajectory};
use crate::error::Result;
use crate::plot::{panels, LineSeries, Panel, PanelsSpec};
use crate::stages::Ctx;
use ipmc3d::signal::VoltageInput;

/// Spread of peaks inside a panel above which its curves are normalised.
const NORMALISE_ABOVE: f64 = 10.0;

fn label(engine: &str) -> &'static str {
    match engine {
        "model" => "model (closed form)",
        "fd" => "FD (physical, model's electrode trace)",
        "exact" => "exact (E = Y·Z of U1)",
        "pnp" => "PNP 1D nonlinear (uniform electrodes)",
        _ => "linear 1D (exact, uniform electrodes)",
    }
}

/// A panel of the given trajectories, normalised if their peaks spread
/// by more than [`NORMALISE_ABOVE`]; zero trajectories go to `notes`.
fn panel(title: &str, trs: &[&Trajectory], notes: &mut Vec<String>) -> Panel {
    let live: Vec<&&Trajectory> = trs
        .iter()
        .filter(|t| {
            let zero = t.peak().0 == 0.0;
            if zero {
                notes.push(format!(
                    "{title}: {} is identically 0 (not drawn)",
                    label(t.engine)
                ));
            }
            !zero
        })
        .collect();
    let peaks: Vec<f64> = live.iter().map(|t| t.peak().0.abs()).collect();
    let spread = peaks.iter().copied().fold(0.0, f64::max)
        / peaks.iter().copied().fold(f64::INFINITY, f64::min);
    let normalise = spread > NORMALISE_ABOVE;
    let series = live
        .iter()
        .zip(&peaks)
        .enumerate()
        .map(|(i, (t, &pk))| {
            let (name, y): (String, Vec<f64>) = if normalise {
                (
                    format!("{} ÷ {pk:.3e} m", label(t.engine)),
                    t.tip_m.iter().map(|v| v / pk).collect(),
                )
            } else {
                (label(t.engine).into(), t.tip_m.clone())
            };
            let mut s = LineSeries::new(name, t.t.clone(), y);
            s.markers = t.t.len() <= 60;
            s.dashed = i % 2 == 1;
            s
        })
        .collect();
    Panel {
        title: if normalise {
            format!("{title} — each curve ÷ its peak |tip| (peaks differ {spread:.0}×)")
        } else {
            title.to_string()
        },
        y_label: if normalise {
            "tip / peak |tip| [1]".into()
        } else {
            "tip deflection [m]".into()
        },
        series,
    }
}

/// Draws `coupling_tips_<name>.png` for one input.
pub(super) fn draw(ctx: &mut Ctx, name: &str, input: &VoltageInput, r: &InputRun) -> Result<()> {
    let s = ctx.scene;
    let mut notes = vec![
        "paper_eq39, linear 1D: ≡ 0 exactly for uniform electrodes (∫x∂xψ dx = 0 for odd ψ, no z-gradient) — not computed, not drawn".to_string(),
    ];
    let pick = |cp: &str, engines: &[&str]| -> Vec<&Trajectory> {
        engines.iter().filter_map(|e| r.get(e, cp)).collect()
    };
    let mut ps = Vec::new();
    for (cp, title) in [
        ("paper_eq39", "paper coupling σ ∝ ∇C⁺ (Eq 39)"),
        ("charge_eigenstress", "charge eigenstress σ = α0ρ"),
    ] {
        ps.push(panel(
            &format!("{title}: 3D linear engines"),
            &pick(cp, &["model", "fd", "exact"]),
            &mut notes,
        ));
        ps.push(panel(
            &format!("{title}: 1D engines"),
            &pick(cp, &["pnp", "linear_1d"]),
            &mut notes,
        ));
    }
    if let Some((_, kl)) = r.pnp_kappa_l_max.iter().find(|(c, _)| *c == "paper_eq39") {
        if *kl > 1.0 {
            notes.push(format!(
                "paper_eq39, PNP: the uniform moment curls the strip (max κL = {kl:.1} rad; tip = the circular arc's, ≤ 2/κ): the r_M term weighs C⁺ at the electrodes, h·(C⁺(h) + C⁺(−h) − 2C⁻), which the nonlinear accumulation layer makes large and even in V"
            ));
        }
    }
    if let VoltageInput::Chirp { .. } = input {
        notes.push(format!(
            "exact engine sampled every {} samples for the chirp (its Duhamel integral costs ~10³ inversions per sample); the others every {} s",
            s.coupling_tips.chirp_exact_stride, s.coupling_tips.dt
        ));
    }
    let alpha = match s.coupling {
        ipmc3d::exact::Coupling::ChargeEigenstress { alpha0 } => alpha0,
        ipmc3d::exact::Coupling::PaperEq39 => f64::NAN,
    };
    let spec = PanelsSpec {
        title: format!(
            "Tip trajectories, {name} input (peak {} V), both couplings (α0 = {alpha:e} Pa·m³/C)",
            input.peak()
        ),
        x_label: "t [s]".into(),
        panels: ps,
        columns: 2,
        notes,
        size: None,
    };
    let path = ctx.plot(&format!("coupling_tips_{name}.png"));
    panels(&path, &spec)
}
