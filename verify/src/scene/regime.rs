//! The regime of a scene's linear results: |V|/(RT/F), the smallest C⁺ of every linear field the scene
//! computed, the Debye resolution, and the check `linear_validity`.
//!
//! # What is sampled
//!
//! - **The closed-form model** of the scene (params, input, readings), when
//!   a stage that evaluates its field runs (`fd`, `series`): C⁺ = C⁻ −
//!   κe∇²φ/F (Eq 40) on a sample grid of 27 × 9 × 9 points whose x nodes
//!   include both electrode faces and 0.5, 1, 2, 4, 8 Debye lengths inside
//!   them (the extreme of a linear Debye profile is on the face), at the
//!   times the scene looks at (probe times, the `fd` output times, 65 times
//!   over the run).
//! - **What the stages record** with `Ctx::c_plus_min` (the FD field at
//!   every node and output time).
//! - **Every probe value** keyed `c_plus_<source>`, whatever stage filled it.
//!
//! # The check
//!
//! `linear_validity` passes when no sampled concentration is negative —
//! or, for a scene that declares `"validity": {"expect_invalid": true,
//! "reason": …}`, when one is: the declared invalidity is then the expected
//! outcome (the scene documents the linear theory outside its range, e.g.
//! `table1-physical` at the paper's 2.3 V ≈ 90 RT/F), and a scene that
//! declares it but stays valid fails too (a stale declaration). A scene
//! that computes no linear field emits the check only if it declares an
//! expectation (which then fails: nothing was computed to be invalid).

use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;
use ipmc3d::signal::VoltageInput;

use crate::error::Result;
use crate::report::regime::{describe, DebyeResolution, FieldMinimum, SampleAt, Validity};
use crate::stages::Ctx;
use crate::stages::{FdBoundary, FrequencySource, Scene, StageId};

/// The check name.
pub const CHECK: &str = "linear_validity";

/// x nodes of the model sample: uniform plus points 0.5 … 8 Debye lengths
/// inside each face (sorted, unique, inside [−h, h]).
fn sample_xs(h: f64, debye: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..=16).map(|i| -h + 2.0 * h * i as f64 / 16.0).collect();
    for k in [0.5, 1.0, 2.0, 4.0, 8.0] {
        let d = k * debye;
        if d < h {
            xs.push(h - d);
            xs.push(-h + d);
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

/// How long the input takes to show its peak: a sine's period, a chirp's
/// duration, 64 PRBS bits, a step's t0 (plus one second), 0 for a constant.
fn input_horizon(input: &VoltageInput) -> f64 {
    match *input {
        VoltageInput::Constant { .. } => 0.0,
        VoltageInput::Step { t0, .. } => t0 + 1.0,
        VoltageInput::Sine { frequency, .. } => 1.0 / frequency,
        VoltageInput::Chirp { duration, .. } => duration,
        VoltageInput::Prbs { bit_time, .. } => 64.0 * bit_time,
    }
}

/// The times the model is sampled at: the probe times, the `fd` output
/// times, and 65 uniform times over the run (the `fd` stage's t_end, the
/// last probe, or else the input's own horizon).
fn sample_times(s: &Scene) -> Vec<f64> {
    let mut horizon: f64 = s.probes.iter().map(|p| p.t).fold(0.0, f64::max);
    let mut ts: Vec<f64> = s.probes.iter().map(|p| p.t).collect();
    if s.stages.contains(&StageId::Fd) {
        horizon = horizon.max(s.fd.t_end);
        if let Some(level) = s.fd_levels.last() {
            ts.extend(level.options.output_times.iter().take(200));
        }
    }
    if s.probes.is_empty() && !s.stages.contains(&StageId::Fd) {
        horizon = input_horizon(&s.input);
    }
    ts.extend((0..=64).map(|i| horizon * i as f64 / 64.0));
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    ts
}

/// The model's smallest C⁺ over the sample, or `None` if the scene has no
/// stage evaluating the model's field. A model that cannot be built or
/// evaluated is the stage's error to report; here it is a warning.
fn model_minimum(s: &Scene, warnings: &mut Vec<String>) -> Option<FieldMinimum> {
    let stage = [StageId::Fd, StageId::Series]
        .into_iter()
        .find(|st| s.stages.contains(st))?;
    let p = &s.params;
    let run = || -> Result<Option<(f64, [f64; 4])>> {
        let model = Model::new(p, s.input, s.model)?;
        let debye = p.derived()?.debye_length();
        let xs = sample_xs(p.h, debye);
        let ys: Vec<f64> = (0..=8).map(|j| p.w * j as f64 / 8.0).collect();
        let zs: Vec<f64> = (0..=8).map(|k| p.l * k as f64 / 8.0).collect();
        let mut best: Option<(f64, [f64; 4])> = None;
        for t in sample_times(s) {
            let psi = model.grid(&xs, &ys, &zs, t, true)?;
            for ((i, j, k), &v) in psi.indexed_iter() {
                let c = p.c_minus - p.kappa_e / p.faraday * v;
                if c.is_finite() && !matches!(best, Some(b) if b.0 <= c) {
                    best = Some((c, [xs[i], ys[j], zs[k], t]));
                }
            }
        }
        Ok(best)
    };
    match run() {
        Ok(Some((c, [x, y, z, t]))) => Some(FieldMinimum {
            c_plus_min: c,
            at: SampleAt {
                scene: s.name.clone(),
                stage: stage.name().into(),
                source: "model".into(),
                x,
                y,
                z,
                t,
            },
            sampled: "the closed form on 27×9×9 points (x: faces and 0.5–8 Debye lengths inside) at the scene's probe, FD output and 65 uniform times".into(),
        }),
        Ok(None) => None,
        Err(e) => {
            warnings.push(format!("model C⁺ not sampled: {e}"));
            None
        }
    }
}

/// Debye resolution of the stages that grid the thickness.
fn resolutions(s: &Scene) -> Vec<DebyeResolution> {
    let Ok(d) = s.params.derived() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut push = |stage: StageId, source: &str, cell: f64| {
        out.push(DebyeResolution {
            stage: stage.name().into(),
            source: source.into(),
            first_cell_m: cell,
            first_cell_times_a: cell * d.a,
        });
    };
    if s.stages.contains(&StageId::Fd) {
        if let Some(level) = s.fd_levels.last() {
            if let Ok(g) = Grid::new(
                &s.params,
                level.cells,
                [s.fd.spacing.x, s.fd.spacing.y, s.fd.spacing.z],
            ) {
                let n = g.x.nodes();
                if n.len() >= 2 {
                    let cell = (n[1] - n[0]).max(n[n.len() - 1] - n[n.len() - 2]);
                    let source = match s.fd.boundary {
                        FdBoundary::Verification => "fd_verification",
                        FdBoundary::Physical => "fd_physical",
                    };
                    push(StageId::Fd, source, cell);
                }
            }
        }
    }
    if s.stages.contains(&StageId::Frequency) && s.frequency.sources.contains(&FrequencySource::Fd)
    {
        push(StageId::Frequency, "fd", s.frequency.fd_first_cell_m);
    }
    out
}

/// The probe values keyed `c_plus_<source>`, as field minima.
fn probe_minima(ctx: &Ctx) -> Vec<FieldMinimum> {
    let mut out = Vec::new();
    for pr in &ctx.scene.probes {
        let Some(values) = ctx.probes.get(&pr.name) else {
            continue;
        };
        for (key, &c) in values {
            if let Some(source) = key.strip_prefix("c_plus_") {
                out.push(FieldMinimum {
                    c_plus_min: c,
                    at: SampleAt {
                        scene: ctx.scene.name.clone(),
                        stage: "probes".into(),
                        source: source.into(),
                        x: pr.x,
                        y: pr.y,
                        z: pr.z,
                        t: pr.t,
                    },
                    sampled: format!("probe `{}`", pr.name),
                });
            }
        }
    }
    out
}

/// Fills `ctx.report.validity` and emits `linear_validity` (call after the
/// stages, before the probes are moved into the report).
pub fn assess(ctx: &mut Ctx) {
    let s = ctx.scene;
    let p = &s.params;
    let vt = p.gas_constant * p.temperature / p.faraday;
    let peak =
        s.fd.inputs
            .iter()
            .map(|i| i.peak())
            .fold(s.input.peak(), f64::max);
    let mut warnings = Vec::new();
    let mut fields: Vec<FieldMinimum> = Vec::new();
    fields.extend(model_minimum(s, &mut warnings));
    fields.append(&mut ctx.c_plus);
    fields.extend(probe_minima(ctx));
    let resolution = resolutions(s);
    let worst = fields
        .iter()
        .min_by(|a, b| a.c_plus_min.total_cmp(&b.c_plus_min));
    let mut v = Validity {
        v_over_vt: peak / vt,
        thermal_voltage: vt,
        c_plus_min: worst.map(|f| f.c_plus_min),
        c_plus_min_at: worst.map(|f| f.at.clone()),
        debye_resolution: resolution
            .iter()
            .map(|r| r.first_cell_times_a)
            .reduce(f64::max),
        linear_valid: true,
        expect_invalid: s.validity.expect_invalid,
        ..Validity::default()
    };
    for f in fields.iter().filter(|f| f.c_plus_min < 0.0) {
        v.reasons.push(format!(
            "negative concentration: C⁺ = {:.4e} mol/m³ in {}/{} at (x, y, z, t) = ({:.4e} m, {:.4e} m, {:.4e} m, {:.4e} s), {}; the linearisation of Eq 10 (Eq 12) needs |V| ≪ RT/F = {:.4e} V, here |V|/(RT/F) = {:.3}",
            f.c_plus_min, f.at.stage, f.at.source, f.at.x, f.at.y, f.at.z, f.at.t, f.sampled, vt, v.v_over_vt
        ));
    }
    v.linear_valid = v.reasons.is_empty();
    for r in resolution.iter().filter(|r| r.first_cell_times_a > 1.0) {
        warnings.push(format!(
            "{}/{}: first cell × a = {:.3} > 1: the Debye layer (1/a = {:.3e} m) is not resolved",
            r.stage,
            r.source,
            r.first_cell_times_a,
            r.first_cell_m / r.first_cell_times_a
        ));
    }
    v.warnings = warnings;
    v.fields = fields;
    v.resolution = resolution;
    let computed = !v.fields.is_empty();
    if computed || v.expect_invalid {
        let (pass, note) = match (computed, v.linear_valid, v.expect_invalid) {
            (_, true, false) => (true, format!("linear theory inside validity: {}", describe(&v))),
            (_, false, true) => (
                true,
                format!(
                    "outside validity, as the scene declares ({}): {}",
                    s.validity.reason,
                    describe(&v)
                ),
            ),
            (_, false, false) => (
                false,
                format!(
                    "linear theory outside validity: {}; declare `\"validity\": {{\"expect_invalid\": true, \"reason\": …}}` if this scene documents that on purpose",
                    describe(&v)
                ),
            ),
            (false, true, true) => (
                false,
                "the scene declares expect_invalid, but no stage computed a linear concentration field".into(),
            ),
            (true, true, true) => (
                false,
                format!(
                    "the scene declares expect_invalid, but every concentration is ≥ 0 (stale declaration): {}",
                    describe(&v)
                ),
            ),
        };
        ctx.check_holds(CHECK, pass, note);
        // The number behind the verdict: the smallest C⁺ [mol/m³].
        if let Some(c) = ctx.report.checks.last_mut() {
            c.value = v.c_plus_min;
        }
    }
    ctx.report.validity = v;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_xs_include_faces_and_debye_points() {
        let xs = sample_xs(1e-4, 1e-8);
        assert_eq!(xs.len(), 27);
        assert_eq!(xs[0], -1e-4);
        assert_eq!(xs[xs.len() - 1], 1e-4);
        assert!(xs.iter().any(|&x| (x - (1e-4 - 0.5e-8)).abs() < 1e-20));
        assert!(xs.windows(2).all(|w| w[0] < w[1]));
    }
}
