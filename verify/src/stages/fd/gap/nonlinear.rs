//! The gap decomposition's nonlinear rows: `nonlinear` (the dilute 3D PNP)
//! and `nonlinear_double_layer` (the scene's Stern or steric setting), each
//! beside the linear FD on the same grid, steps, input and electrode data
//! A(z) as the chain's `linear` row (`stages/pnp3d.rs`).
//!
//! Tips use the charge eigenstress σ = α0ρ: Eq (39) was derived for a
//! linear, odd C⁺, and its moment of a nonlinear C⁺ is even in V (the row
//! reports that moment's size, κL and h·κ, not a tip). Ratios are
//! nonlinear/linear of: the peak electrode charge over the run, the
//! clamp moment M(0) and the elastica tip at `t_end`.

use serde::Serialize;

use super::config::GapNonlinear;
use super::runs::Setup;
use crate::error::Result;
use crate::stages::pnp3d::{dt_halving_rel, run_pair, x_axis_rel, Bend, Spec3d};
use crate::stages::Ctx;
use ipmc3d::beam::Beam;
use ipmc3d::fd::ElectrodeProfile;
use ipmc3d::mesh::Grid;
use ipmc3d::pnp::DoubleLayer;

/// One nonlinear row (report key `gap_decomposition`, after the chain).
#[derive(Serialize)]
pub(super) struct NonlinearRow {
    pub(super) step: &'static str,
    changed: String,
    double_layer: DoubleLayer,
    cells: [usize; 3],
    dt: f64,
    t_end: f64,
    charge_peak_c: f64,
    charge_peak_t_s: f64,
    charge_peak_linear_c: f64,
    charge_peak_linear_t_s: f64,
    pub(super) charge_ratio: f64,
    pub(super) moment_ratio: f64,
    tip_m: f64,
    tip_linear_m: f64,
    pub(super) tip_ratio: f64,
    /// The charge-eigenstress bend of the nonlinear field at t_end.
    pub(super) bend: Bend,
    /// Eq (39)'s moment of the nonlinear field at t_end (no tip: see the module doc).
    pub(super) eq39: Bend,
    /// Eq (39)'s moment of the linear counterpart at t_end.
    eq39_linear: Bend,
    c_plus_min: f64,
    c_plus_min_linear: f64,
    pub(super) dt_halving_rel: f64,
    pub(super) x_axis_rel: f64,
    newton_iterations: usize,
    gmres_iterations: usize,
    step_splits: usize,
}

/// The two rows, or none without `fd.gap_nonlinear`.
pub(super) fn rows(setup: &Setup) -> Result<Vec<NonlinearRow>> {
    let s = setup.scene;
    let Some(g) = &s.fd.gap_nonlinear else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (step, dl) in [
        ("nonlinear", DoubleLayer::default()),
        ("nonlinear_double_layer", g.double_layer),
    ] {
        out.push(row(setup, g, step, dl)?);
    }
    Ok(out)
}

/// What the double-layer options name, for the notes.
fn dl_name(dl: &DoubleLayer) -> String {
    let mut v = Vec::new();
    if let Some(st) = dl.stern {
        v.push(format!("Stern δ = C_D/C_S = {}", st.delta));
    }
    if let Some(st) = dl.steric {
        v.push(format!("Bikerman steric ν = C⁻/C_max = {}", st.nu));
    }
    if v.is_empty() {
        "dilute".into()
    } else {
        v.join(", ")
    }
}

fn row(
    setup: &Setup,
    g: &GapNonlinear,
    step: &'static str,
    dl: DoubleLayer,
) -> Result<NonlinearRow> {
    let s = setup.scene;
    let p = &s.params;
    let fd = &s.fd;
    let grid = Grid::new(p, g.cells, [fd.spacing.x, fd.spacing.y, fd.spacing.z])?;
    let a_l = p.a_l.at(setup.window.amplitude);
    let spec = Spec3d {
        grid: &grid,
        profile: ElectrodeProfile::Linear { a_l },
        input: s.input,
        dt: g.dt,
        steps: g.run().steps(),
        double_layer: dl,
        alpha0: g.alpha0,
    };
    let pair = run_pair(s, &setup.beam, &spec)?;
    let (nl, lin) = (&pair.nonlinear, &pair.linear);
    let (q, tq) = nl.q_peak(g.dt);
    let (ql, tql) = lin.q_peak(g.dt);
    let [nx, ny, nz] = g.cells;
    let [lx, ly, lz] = setup.level.cells;
    let stern_note = if dl.stern.is_some() || dl.steric.is_some() {
        format!("; + {} in the PNP only (the linear FD has no Stern layer and no steric limit, so the ratios carry the option's own linear effect too)", dl_name(&dl))
    } else {
        String::new()
    };
    let changed = format!(
        "the 3D nonlinear PNP ({}, ipmc3d::pnp::Pnp3d) against the linear FD on the same grid and steps, same input and electrode data ±V_I/2·A(z) (a_L = {a_l}) as the `linear` row. Differences from the `linear` row: Nernst–Planck not linearised (Eq 12 dropped){stern_note}; grid {nx}×{ny}×{nz} cells instead of {lx}×{ly}×{lz} (cost; same x spacing); fixed TR-BDF2 dt = {} s instead of {} s; charge peak over [0, {}] s and moments/tips at t_end = {} s (the first peak) instead of sinusoid fits over the second period; tips under the charge eigenstress σ = α0ρ (α0 = {:e} Pa·m³/C) instead of Eq (39), whose moment of a nonlinear C⁺ is even in V (reported as M, κL, h·κ only)",
        dl_name(&dl), g.dt, fd.dt, g.t_end, g.t_end, g.alpha0
    );
    let h = p.h;
    let beam = &setup.beam;
    Ok(NonlinearRow {
        step,
        changed,
        double_layer: dl,
        cells: g.cells,
        dt: g.dt,
        t_end: g.t_end,
        charge_peak_c: q,
        charge_peak_t_s: tq,
        charge_peak_linear_c: ql,
        charge_peak_linear_t_s: tql,
        charge_ratio: q / ql,
        moment_ratio: nl.m_eigenstress[0] / lin.m_eigenstress[0],
        tip_m: nl.tip_eigenstress,
        tip_linear_m: lin.tip_eigenstress,
        tip_ratio: nl.tip_eigenstress / lin.tip_eigenstress,
        bend: Bend::of(&nl.m_eigenstress, beam, h),
        eq39: Bend::of(&nl.m_eq39, beam, h),
        eq39_linear: Bend::of(&lin.m_eq39, beam, h),
        c_plus_min: nl.c_plus_min,
        c_plus_min_linear: lin.c_plus_min,
        dt_halving_rel: dt_halving_rel(s, &spec)?,
        x_axis_rel: x_axis_rel(s, &spec)?,
        newton_iterations: pair.work.0,
        gmres_iterations: pair.work.1,
        step_splits: pair.work.2,
    })
}

/// The checks of the nonlinear rows.
pub(super) fn emit_checks(ctx: &mut Ctx, rows: &[NonlinearRow], beam: &Beam) {
    let h = ctx.scene.params.h;
    for r in rows {
        ctx.record_double_layer(&r.double_layer);
        ctx.record_tip(
            &format!("{}_charge_eigenstress", r.step),
            r.bend.m_max,
            beam,
            Some(h),
        );
        let sfx = r.step.trim_start_matches("nonlinear");
        let dl = dl_name(&r.double_layer);
        for (what, v, note) in [
            ("charge_ratio", r.charge_ratio, "peak |electrode charge| over the run, nonlinear PNP / linear FD"),
            ("moment_ratio", r.moment_ratio, "clamp moment M(0) at t_end under the charge eigenstress, nonlinear / linear"),
            ("tip_ratio", r.tip_ratio, "elastica tip at t_end under the charge eigenstress, nonlinear / linear"),
            ("dt_halving_rel", r.dt_halving_rel, "max over the common times |q(dt/2) − q(dt)|/max|q| of the 3D PNP on the grid's x axis, 3×3 cells in y, z, uniform electrodes at the full amplitude (the box's highest-voltage column)"),
            ("x_axis_rel", r.x_axis_rel, "|q_peak(fine x axis)/q_peak(the grid's x axis) − 1| of the adaptive 1D PNP (fine axis: scene linearisation's, 400 cells, 0.05 nm first cell)"),
            ("eq39_kappa_l", r.eq39.kappa_l, "max κL = max|M|L/(YI) of Eq (39)'s moment of the nonlinear field at t_end"),
            ("eq39_h_kappa", r.eq39.h_kappa, "max surface strain h·κ of Eq (39)'s moment of the nonlinear field at t_end (the small-strain elastica needs ≲ 0.02)"),
        ] {
            ctx.check(
                &format!("fd_gap_nonlinear{sfx}_{what}"),
                v,
                format!("{note}; {dl}; row `{}` names every difference from the `linear` row", r.step),
            );
        }
    }
}
