//! The physical family of the `fd` stage: blocking electrodes at ±V_I(t)/2
//! on the paper's (stiff) parameters, compared with the model, and the
//! FD field's bending moment driving the elastica.

use ndarray::Array3;
use serde::Serialize;

use super::common::{error_maps as fd_error_maps, fd_probes, record_c_plus};
use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::scene::ctx::Ctx;
use crate::scene::moments::{fd_moments, model_moments};
use crate::scene::schema::{FdElectrode, FdSideFaces};
use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, Tabulated, Tolerance};
use ipmc3d::fd::{diagnostics, integrate_cancellable, BoundaryFamily, ElectrodeProfile};
use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;

#[derive(Serialize)]
struct TipRow {
    input: String,
    t: f64,
    v: f64,
    charge: f64,
    tip_fd: Option<f64>,
    tip_model: Option<f64>,
}

/// M_zy(z_k) \[N·m\] of the FD field (the library's [`ipmc3d::fd::diagnostics::fd_moment`]).
pub fn fd_moment(model: &Model, grid: &Grid, psi: &Array3<f64>) -> Result<Vec<f64>> {
    Ok(diagnostics::fd_moment(model.params(), grid, psi)?)
}

/// The elastica tip for a tabulated moment, or `None` (with the reason recorded) if refused.
pub(super) fn tip(
    ctx: &mut Ctx,
    beam: &Beam,
    zs: &[f64],
    m: Vec<f64>,
    what: &str,
    t: f64,
) -> Option<f64> {
    let tol = Tolerance::new(ctx.scene.beam.tolerance).ok()?;
    let r = Tabulated::new(zs.to_vec(), m, Interpolation::CubicNatural)
        .and_then(|table| solve_arc_length(beam, &table, ctx.scene.beam.coordinate, &tol));
    match r {
        Ok(shape) => Some(shape.tip_x),
        Err(e) => {
            ctx.report
                .push_error(&format!("fd.tip_{what} at t = {t} s"), &e.into());
            None
        }
    }
}

/// Runs the physical family, once per input (`fd.inputs`, default the scene's).
pub(super) fn run(ctx: &mut Ctx, scene_model: &Model) -> Result<()> {
    let s = ctx.scene;
    let p = &s.params;
    let fd = &s.fd;
    // The plan built at load: the finest level only.
    let Some(level) = s.fd_levels.last() else {
        return Ok(());
    };
    if fd.t_end == 0.0 {
        // Nothing to integrate: the field at t = 0 is the start state.
        return Ok(());
    }
    let grid = Grid::new(p, level.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let o = &level.options;
    let cells = level.cells;
    let inputs = if fd.inputs.is_empty() {
        vec![s.input]
    } else {
        fd.inputs.clone()
    };
    let beam = Beam::from_params(p, s.beam.inertia)?;
    let zs = grid.z.nodes().to_vec();
    let mut rows = Vec::new();
    let mut drift: f64 = 0.0;
    let mut series = Vec::new();
    for (which, input) in inputs.iter().enumerate() {
        let model = if which == 0 && *input == s.input {
            scene_model.clone()
        } else {
            Model::new(p, *input, s.model)?
        };
        let family = match fd.side_faces {
            // The model's trace on all six faces (electrode = model, checked at load).
            FdSideFaces::Model => BoundaryFamily::PhysicalTraces { field: &model },
            FdSideFaces::Insulating => BoundaryFamily::Physical {
                input: *input,
                electrodes: match fd.electrode {
                    // a_L constant (checked at load).
                    FdElectrode::Linear => ElectrodeProfile::Linear {
                        a_l: p.a_l.at(input.peak()),
                    },
                    FdElectrode::Uniform => ElectrodeProfile::Uniform,
                    // The trace of `model` (its own input, U2 included) is held.
                    FdElectrode::Model => ElectrodeProfile::Model {
                        reading: s.model.z_factor,
                        volts: input.peak(),
                    },
                },
                electrode_field: Some(&model),
            },
        };
        let sol = integrate_cancellable(&grid, p, family, o, &crate::interrupt::requested)?;
        let name = input.kind_name().to_string();
        record_c_plus(ctx, &grid, &sol, p, "fd");
        if which == 0 {
            // Compare at the output time of largest |V_I| (the field vanishes with V_I).
            let peak = (0..sol.times.len())
                .max_by(|&a, &b| {
                    input
                        .at(sol.times[a])
                        .abs()
                        .total_cmp(&input.at(sol.times[b]).abs())
                })
                .unwrap_or(0);
            let t_peak = sol.times[peak];
            let reference = model.grid(grid.x.nodes(), grid.y.nodes(), &zs, t_peak, false)?;
            let scale = (0.5 * input.at(t_peak).abs()).max(f64::MIN_POSITIVE);
            let err = sol.phi[peak]
                .iter()
                .zip(reference.iter())
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            ctx.check(
                "fd_model_error_max",
                err / scale,
                format!("max |φ_FD − φ_model| / (|V_I|/2) at t = {t_peak} s (largest |V_I| among the outputs, {name} input), physical family on {}×{}×{} cells", cells[0], cells[1], cells[2]),
            );
            fd_error_maps(ctx, &grid, &sol.phi[peak], &reference, "physical", "model")?;
            // FD probe values of the scene's input (the probe times are output times).
            fd_probes(ctx, &grid, &sol, &model)?;
        }
        let first = rows.len();
        for (n, &t) in sol.times.iter().enumerate() {
            let (q, a) = diagnostics::psi_volume_integrals(&grid, &sol.psi[n]);
            if a > 0.0 {
                drift = drift.max(q.abs() / a);
            }
            // The scene's coupling (default the paper's Eq 39).
            let m_fd = fd_moments(p, &grid, &sol.psi[n], s.coupling)?;
            let m_model = model_moments(&model, s.coupling, &zs, t)?;
            let tip_fd = tip(ctx, &beam, &zs, m_fd, "fd", t);
            let tip_model = tip(ctx, &beam, &zs, m_model, "model", t);
            rows.push(TipRow {
                input: name.clone(),
                t,
                v: input.at(t),
                charge: q,
                tip_fd,
                tip_model,
            });
        }
        let r = &rows[first..];
        let tt: Vec<f64> = r.iter().map(|r| r.t).collect();
        series.push(LineSeries::new(
            format!("{name}: FD moment (Eq 51 on ψ_FD, {})", s.coupling.name()),
            tt.clone(),
            r.iter().map(|r| r.tip_fd.unwrap_or(f64::NAN)).collect(),
        ));
        let mut m = LineSeries::new(
            format!("{name}: model moment (Eq 51, {})", s.coupling.name()),
            tt,
            r.iter().map(|r| r.tip_model.unwrap_or(f64::NAN)).collect(),
        );
        m.dashed = true;
        series.push(m);
        let gap = r
            .iter()
            .filter_map(|r| Some((r.tip_fd? - r.tip_model?).abs()))
            .fold(0.0f64, f64::max);
        let peak = r
            .iter()
            .filter_map(|r| r.tip_model)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        ctx.check(
            &format!("fd_tip_gap_{name}"),
            gap / peak.max(f64::MIN_POSITIVE),
            "max over time of |tip(FD moment) − tip(model moment)| / peak |tip(model moment)|",
        );
    }
    ctx.check("fd_charge_drift", drift, "max over inputs and output times of |Σ V ψ| / Σ V |ψ| (blocking electrodes conserve the total charge)");
    let spec = LinesSpec {
        title: format!(
            "Tip deflection from the physical FD field vs the model ({})",
            s.beam.coordinate.name()
        ),
        x_label: "t [s]".into(),
        y_label: "tip deflection x(L) [m]".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        ..LinesSpec::default()
    };
    let path = ctx.plot("tip_fd_vs_model.png");
    lines(&path, &spec)?;
    ctx.series("fd", "tip_fd_vs_model", &rows)
}
