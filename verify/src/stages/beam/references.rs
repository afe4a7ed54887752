//! The elastica against exact references: the circular arc of a uniform
//! moment, the tip-load elastica, and the tip error against the requested
//! tolerance.

use std::time::Instant;

use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::Ctx;
use ipmc3d::beam::reference::{circular_arc_tip, tip_load_elastica};
use ipmc3d::beam::{
    shoot_tip_load, solve_arc_length, solve_z_form, Beam, MomentCoordinate, Tolerance, Uniform,
};

/// Uniform moments of curvature κ = κL/L: the arc-length and z-form tips
/// against the exact circular arc.
pub(super) fn uniform(ctx: &mut Ctx, beam: &Beam, kappa_l: &[f64], tol: &Tolerance) -> Result<()> {
    let mut worst: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    for &kl in kappa_l {
        let kappa = kl / beam.length;
        let m = Uniform::new(kappa * beam.yi)?;
        ctx.record_tip(
            "uniform_moment",
            kappa * beam.yi,
            beam,
            Some(ctx.scene.params.h),
        );
        let shape = solve_arc_length(beam, &m, MomentCoordinate::MaterialArcLength, tol)?;
        let (x, z, _) = circular_arc_tip(kappa, beam.length);
        let scale = beam.length;
        worst = worst.max(((shape.tip_x - x).abs() + (shape.tip_z - z).abs()) / scale);
        if kl < std::f64::consts::FRAC_PI_2 * 0.99 {
            let zf = solve_z_form(beam, &m, MomentCoordinate::DeformedZ, tol)?;
            worst_z = worst_z.max((zf.tip_x - x).abs() / scale);
        }
    }
    ctx.check(
        "beam_arc_error",
        worst,
        format!(
            "max (|Δx| + |Δz|)/L of the arc-length tip against the exact arc over κL = {kappa_l:?}"
        ),
    );
    ctx.check(
        "beam_arc_z_form_error",
        worst_z,
        "max |Δx|/L of the z form (Eqs 63, 71–72) against the exact arc, κL < π/2",
    );
    Ok(())
}

/// Tip loads α: the shooting tip against the elliptic-integral elastica.
pub(super) fn tip_load(ctx: &mut Ctx, alpha: &[f64], tol: &Tolerance) -> Result<()> {
    let beam = Beam::new(1.0, 1.0)?;
    let mut rows = Vec::new();
    let mut worst: f64 = 0.0;
    for &a in alpha {
        let sol = shoot_tip_load(&beam, None, a, tol)?;
        // YI = L = 1: the clamp moment of the load α = PL²/(YI) is α (no thickness).
        ctx.record_tip("tip_load", a, &beam, None);
        let exact = tip_load_elastica(a)?;
        let e = (sol.shape.tip_x - exact.x_over_l)
            .abs()
            .max((sol.shape.tip_z - exact.z_over_l).abs());
        worst = worst.max(e);
        rows.push(serde_json::json!({"alpha": a, "x_over_l": sol.shape.tip_x, "exact_x_over_l": exact.x_over_l, "z_over_l": sol.shape.tip_z, "exact_z_over_l": exact.z_over_l, "iterations": sol.iterations, "residual": sol.residual}));
    }
    ctx.check(
        "beam_tip_load_error",
        worst,
        "max |Δ|/L of the shooting tip against the elliptic-integral elastica [Bisshopp1945]",
    );
    ctx.series("beam", "tip_load", &rows)
}

/// The tip error of κL = 2 against each requested tolerance, and its plot.
pub(super) fn tolerance_sweep(ctx: &mut Ctx, tolerances: &[f64]) -> Result<()> {
    let beam = Beam::new(1.0, 1.0)?;
    let m = Uniform::new(2.0)?; // κL = 2
    let (x, _, _) = circular_arc_tip(2.0, 1.0);
    let mut errs = Vec::new();
    let mut secs = Vec::new();
    for &t in tolerances {
        let tol = Tolerance::new(t)?;
        let t0 = Instant::now();
        let shape = solve_arc_length(&beam, &m, MomentCoordinate::MaterialArcLength, &tol)?;
        ctx.record_tip("tolerance_sweep", 2.0, &beam, None);
        secs.push(t0.elapsed().as_secs_f64());
        errs.push((shape.tip_x - x).abs().max(1e-17));
    }
    let monotone = errs.windows(2).all(|w| w[1] <= w[0] * 1.5);
    ctx.check_holds(
        "beam_tolerance_monotone",
        monotone,
        format!("tip error vs requested tolerance {tolerances:?}: {errs:?}"),
    );
    ctx.series(
        "beam",
        "tolerance_sweep",
        &serde_json::json!({"tolerance": tolerances, "error": errs, "seconds": secs}),
    )?;
    let spec = LinesSpec {
        title: "Elastica tip error vs requested tolerance (κL = 2)".into(),
        x_label: "relative tolerance".into(),
        y_label: "|x_tip − exact| / L".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![LineSeries::new(
            "Dormand–Prince 5(4), arc length",
            tolerances.to_vec(),
            errs,
        )],
        ..LinesSpec::default()
    };
    let path = ctx.plot("beam_tolerance.png");
    lines(&path, &spec)
}
