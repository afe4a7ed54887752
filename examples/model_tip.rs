//! # Lesson 1: the closed-form model's potential and the tip it bends the strip to
//!
//! What you learn: how to build the paper's closed-form model at its own
//! parameter values, evaluate the potential φ at a point, turn the model's
//! bending moment into a tip deflection with the large-deflection elastica,
//! and how the paper's own tip formula behaves there.
//!
//! The potential is a separated solution of the ion-transport equation
//!
//! ```text
//! ∂t ∇²φ = d ∇⁴φ − K ∇²φ                                [paper Eq (16)]
//! φ(x, y, z, t) = k1 e^{−λt} [U1(x, y, z, t) + U2(x, y, z)]   [paper Eq (20)]
//! ```
//!
//! At Table 1/2 values the series part U2 vanishes (Υ = γ = 0, see
//! `ipmc3d::params`), so φ is the hyperbolic product U1 of \[paper Eq (21)\]:
//! a Debye layer sinh(a x) in the thickness times the voltage V_I(t). The
//! stress it induces gives the bending moment M(z, t) of \[paper Eq (51)\];
//! the strip's curvature then obeys
//!
//! ```text
//! ω″(z) = (M/(YI)) (1 + ω′²)^{3/2}                      [paper Eq (63)]
//! I = (2h)³ W / 12          (the standard reading of [paper Eq (60)])
//! ```
//!
//! which `ipmc3d::beam::solve_arc_length` integrates in arc length (no
//! singularity at large slopes). The paper also gives a closed form for the
//! tip \[paper Eqs (64)–(72)\]; at Table 1 it has no real value, and the
//! library says why instead of returning a number.
//!
//! Run: `cargo run --release --example model_tip` (well under a second).

use ipmc3d::beam::closed_form::{MReading, PaperOmega};
use ipmc3d::beam::{solve_arc_length, Beam, Interpolation, MomentCoordinate, Tabulated, Tolerance};
use ipmc3d::field::Point;
use ipmc3d::model::potential::{Model, ModelOptions};
use ipmc3d::model::reading::ZFactorReading;
use ipmc3d::params::{InertiaReading, Params};
use ipmc3d::signal::VoltageInput;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Table 1 and Table 2 of the paper. U2 is zero here, so one harmonic per
    // axis is exact and keeps the series set-up instant.
    let p = Params {
        harmonics: 1,
        ..Params::default()
    };
    // The paper's drive: a 2.3 V sine at 0.16 Hz; its first peak is t = 1/(4f).
    let input = VoltageInput::Sine {
        amplitude: 2.3,
        frequency: 0.16,
        phase: 0.0,
    };
    let t_peak = 1.0 / (4.0 * 0.16);
    // Eq (21) is ambiguous in its z-factor; the corner-consistent reading is
    // the one that meets the corner values of Eq (19) (see `ZFactorReading`).
    let opts = ModelOptions {
        z_factor: ZFactorReading::CornerConsistent,
        ..ModelOptions::default()
    };
    let model = Model::new(&p, input, opts)?;

    // φ on the electrode x = +h at the clamp (z = 0) and at the free end
    // (z = L): the model imposes V_I/2 at the clamp, attenuated by a_L
    // (Table 2 leaves it open; default 0.5) towards the tip [paper Eq (19)].
    let v_half = 0.5 * input.at(t_peak);
    let a_l = p.a_l.at(input.at(t_peak));
    let phi_clamp = model.eval(Point::new(p.h, 0.0, 0.0, t_peak))?.phi;
    let phi_end = model.eval(Point::new(p.h, 0.0, p.l, t_peak))?.phi;
    println!("V_I(t) = {:.3} V at t = {t_peak} s", input.at(t_peak));
    println!("φ(h, 0, 0) = {phi_clamp:.6} V, φ(h, 0, L) = {phi_end:.6} V (a_L = {a_l})");

    // φ across the thickness at mid-width and mid-length. U1 carries
    // sinh(a x)/sinh(a h): a Debye layer of width 1/a ≈ 17 nm at each
    // electrode, φ odd in x, nothing left a few Debye lengths inside.
    let debye = 1.0 / model.derived().a;
    println!(
        "Debye length 1/a = {debye:.3e} m, half-thickness h = {:.3e} m",
        p.h
    );
    let phi_at = |x: f64| -> ipmc3d::Result<f64> {
        Ok(model.eval(Point::new(x, 0.5 * p.w, 0.5 * p.l, t_peak))?.phi)
    };
    for x in [p.h, p.h - debye, p.h - 5.0 * debye, 0.0, -p.h] {
        println!("  φ(x = {x:+.6e} m, W/2, L/2) = {:+.6e} V", phi_at(x)?);
    }
    let layer_ratio = phi_at(p.h - debye)? / phi_at(p.h)?;

    // The moment M(z, t_peak) of Eq (51) on 33 nodes along the strip, read by
    // a natural cubic spline: any `MomentProfile` can drive the elastica.
    let zs: Vec<f64> = (0..=32).map(|i| p.l * i as f64 / 32.0).collect();
    let m: Vec<f64> = zs
        .iter()
        .map(|&z| model.moment_separable(z, t_peak))
        .collect::<ipmc3d::Result<_>>()?;
    let moment = Tabulated::new(zs, m, Interpolation::CubicNatural)?;

    // The clamped strip: YI from Y of Table 1 and I of Eq (60), standard reading.
    let beam = Beam::from_params(&p, InertiaReading::Standard)?;
    let tol = Tolerance::new(1e-10)?;
    let shape = solve_arc_length(&beam, &moment, MomentCoordinate::MaterialArcLength, &tol)?;
    println!(
        "YI = {:.6e} N·m², tip deflection x(L) = {:.6e} m at t = {t_peak} s",
        beam.yi, shape.tip_x
    );

    // The paper's closed-form tip, Eqs (64)–(72): a typed refusal at Table 1.
    let closed = PaperOmega::new(&p, beam.yi, &moment, MReading::Printed, t_peak)
        .and_then(|w| w.tip_eq71(beam.length));
    match &closed {
        Ok((_, tip)) => println!("paper's closed-form tip (Eq 71): {tip:.6e} m"),
        Err(e) => println!("paper's closed-form tip (Eq 71): refused: {e}"),
    }

    // Expectations; a failure exits non-zero so CI catches a regression:
    // the corner values of Eq (19); one Debye length in, φ has fallen by e;
    // the tip is inside the committed range of the `table1-physical` scene's
    // peak tip (3.38e-7 m, 12 ppm of L: small deflection); the closed form
    // refuses (S² < 0 in Eq (66)).
    let mut failed = Vec::new();
    if (phi_clamp - v_half).abs() > 1e-12 || (phi_end - a_l * v_half).abs() > 1e-12 {
        failed.push(format!(
            "corners: φ = {phi_clamp}, {phi_end} V, expected V_I/2 = {v_half}, a_L·V_I/2"
        ));
    }
    if (layer_ratio - (-1.0f64).exp()).abs() > 1e-3 {
        failed.push(format!("φ(h − 1/a)/φ(h) = {layer_ratio}, expected e^(−1)"));
    }
    if !(3.31545e-7..=3.45077e-7).contains(&shape.tip_x.abs()) {
        failed.push(format!(
            "|tip| = {:e} m outside [3.31545e-7, 3.45077e-7]",
            shape.tip_x
        ));
    }
    if closed.is_ok() {
        failed.push("the paper's closed-form tip did not refuse at Table 1".into());
    }
    if failed.is_empty() {
        println!("all expectations hold");
        Ok(())
    } else {
        Err(failed.join("; ").into())
    }
}
