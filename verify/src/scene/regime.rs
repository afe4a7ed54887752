//! The regime of a scene's results: |V|/(RT/F), the smallest C⁺ of every
//! linear field the scene computed, the Debye resolution, the double-layer
//! physics of its nonlinear engines, and the checks `linear_validity` and
//! (in [`mechanics`]) `mechanical_validity`.
//!
//! # What is sampled
//!
//! - **The closed-form model** of every input a stage evaluates the model's
//!   field at (`fd`: the scene's input and the physical family's `inputs`;
//!   `series`, `claims`: the scene's input; `beam`: a `trajectory` case's
//!   inputs): C⁺ = C⁻ − κe∇²φ/F (Eq 40) on a sample grid of 27 × 9 × 9
//!   points whose x nodes include both electrode faces and 0.5, 1, 2, 4, 8
//!   Debye lengths inside them (the extreme of a linear Debye profile is on
//!   the face), at the times the scene looks at (probe times, the `fd`
//!   output times, 65 times over the run). The stages' own grids (the
//!   ledger's points, the moment's quadrature) lie inside the same box, and
//!   the extreme sits on a face node of this sample.
//! - **What the stages record** with `Ctx::c_plus_min`: the FD field at
//!   every node and output time (`fd`, `coupling_tips`), the linear
//!   counterpart's extreme at every voltage of the `linearisation` sweep,
//!   the model's values at the `extremes` cases' points.
//! - **Every probe value** keyed `c_plus_<source>`, whatever stage filled it.
//!
//! A scene none of whose stages computes a linear concentration field
//! (`beam` references, `frequency`: small-signal transfer functions per
//! volt, `stability`: one eigenmode, `pareto`: dimensionless cost studies,
//! listed in `warnings`) has `linear_valid: null` — not computed — rather
//! than a `true` nothing backs.
//!
//! # The check
//!
//! `linear_validity` passes when no sampled concentration is negative —
//! or, for a scene that declares `"validity": {"expect_invalid": true,
//! "reason": …}`, when one is: the declared invalidity is then the expected
//! outcome (the scene documents the linear theory outside its range, e.g.
//! `table1-physical` at the paper's 2.3 V ≈ 90 RT/F), and a scene that
//! declares it but stays valid fails too (a stale declaration). A scene
//! that computes no linear field (`linear_valid: null`) emits the check only
//! if it declares an expectation (which then fails: nothing was computed to
//! be invalid); without one there is nothing to judge and no check.
//!
//! # The regime statement
//!
//! `validity.regime` names the double-layer options the stages ran
//! (`Ctx::record_double_layer`): a Stern layer, a steric limit, a Faradaic
//! leak. With none, the PNP is the nonlinear reference of the dilute
//! blocking model — no Stern layer, no steric limit, no electrolysis — and
//! the statement says so.

pub mod mechanics;

use ipmc3d::mesh::Grid;
use ipmc3d::model::potential::Model;
use ipmc3d::signal::VoltageInput;

use crate::error::Result;
use crate::report::regime::{describe, DebyeResolution, FieldMinimum, SampleAt, Validity};
use crate::stages::Ctx;
use crate::stages::{BeamCase, FdBoundary, FrequencySource, Scene, StageId};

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
fn sample_times(s: &Scene, input: &VoltageInput) -> Vec<f64> {
    let mut horizon: f64 = s.probes.iter().map(|p| p.t).fold(0.0, f64::max);
    let mut ts: Vec<f64> = s.probes.iter().map(|p| p.t).collect();
    if s.stages.contains(&StageId::Fd) {
        horizon = horizon.max(s.fd.t_end);
        if let Some(level) = s.fd_levels.last() {
            ts.extend(level.options.output_times.iter().take(200));
        }
    }
    if s.probes.is_empty() && !s.stages.contains(&StageId::Fd) {
        horizon = input_horizon(input);
    }
    ts.extend((0..=64).map(|i| horizon * i as f64 / 64.0));
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    ts
}

/// Each input a stage evaluates the model's field at, with the first such
/// stage (an input two stages share is sampled once).
fn model_inputs(s: &Scene) -> Vec<(StageId, VoltageInput)> {
    let mut out: Vec<(StageId, VoltageInput)> = Vec::new();
    let mut add = |stage: StageId, input: VoltageInput| {
        if !out.iter().any(|(_, i)| *i == input) {
            out.push((stage, input));
        }
    };
    for &st in &s.stages {
        match st {
            StageId::Fd => {
                add(st, s.input);
                s.fd.inputs.iter().for_each(|&i| add(st, i));
            }
            StageId::Series | StageId::Claims => add(st, s.input),
            StageId::Beam => {
                for case in &s.beam.cases {
                    if let BeamCase::Trajectory { inputs, .. } = case {
                        if inputs.is_empty() {
                            add(st, s.input);
                        }
                        inputs.iter().for_each(|&i| add(st, i));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// The model's smallest C⁺ over the sample of `input`, or `None` if
/// nothing finite came out. A model that cannot be built or evaluated is
/// the stage's error to report; here it is a warning.
fn model_minimum(
    s: &Scene,
    stage: StageId,
    input: VoltageInput,
    warnings: &mut Vec<String>,
) -> Option<FieldMinimum> {
    let p = &s.params;
    let run = || -> Result<Option<(f64, [f64; 4])>> {
        let model = Model::new(p, input, s.model)?;
        let debye = p.derived()?.debye_length();
        let xs = sample_xs(p.h, debye);
        let ys: Vec<f64> = (0..=8).map(|j| p.w * j as f64 / 8.0).collect();
        let zs: Vec<f64> = (0..=8).map(|k| p.l * k as f64 / 8.0).collect();
        let mut best: Option<(f64, [f64; 4])> = None;
        for t in sample_times(s, &input) {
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
            sampled: format!("the closed form under the {} input (peak {:.4e} V) on 27×9×9 points (x: faces and 0.5–8 Debye lengths inside) at the scene's probe, FD output and 65 uniform times", input_name(&input), input.peak()),
        }),
        Ok(None) => None,
        Err(e) => {
            warnings.push(format!("model C⁺ not sampled: {e}"));
            None
        }
    }
}

/// `sine`, `step`, … for the descriptions.
fn input_name(input: &VoltageInput) -> &'static str {
    match input {
        VoltageInput::Constant { .. } => "constant",
        VoltageInput::Step { .. } => "step",
        VoltageInput::Sine { .. } => "sine",
        VoltageInput::Chirp { .. } => "chirp",
        VoltageInput::Prbs { .. } => "PRBS",
    }
}

/// Stages that compute linear fields this assessment does not sample, and
/// why (stated as warnings so that `linear_valid: null` is not read as "no
/// field anywhere").
fn unsampled(s: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    if s.stages.contains(&StageId::Pareto) {
        out.push("pareto: its FD and exact fields are a dimensionless cost study (unit parameters, 1 V), not the scene's strip; their C⁺ is not sampled".to_string());
    }
    if s.stages.contains(&StageId::Stability) {
        out.push("stability: one discrete eigenmode of unit amplitude per scheme, no concentration field; not sampled".to_string());
    }
    if s.stages.contains(&StageId::Frequency) {
        out.push("frequency: small-signal transfer functions per volt (impedance, charge, tip), no concentration field at an amplitude; not sampled".to_string());
    }
    out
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

/// Fills `ctx.report.validity`, emits `linear_validity` and
/// `mechanical_validity` (call after the stages, before the probes are
/// moved into the report).
pub fn assess(ctx: &mut Ctx) {
    let s = ctx.scene;
    let p = &s.params;
    let vt = p.gas_constant * p.temperature / p.faraday;
    let peak =
        s.fd.inputs
            .iter()
            .map(|i| i.peak())
            .fold(s.input.peak(), f64::max);
    let mut warnings = unsampled(s);
    let mut fields: Vec<FieldMinimum> = Vec::new();
    for (stage, input) in model_inputs(s) {
        fields.extend(model_minimum(s, stage, input, &mut warnings));
    }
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
        linear_valid: None,
        expect_invalid: s.validity.expect_invalid,
        ..Validity::default()
    };
    for f in fields.iter().filter(|f| f.c_plus_min < 0.0) {
        v.reasons.push(format!(
            "negative concentration: C⁺ = {:.4e} mol/m³ in {}/{} at (x, y, z, t) = ({:.4e} m, {:.4e} m, {:.4e} m, {:.4e} s), {}; the linearisation of Eq 10 (Eq 12) needs |V| ≪ RT/F = {:.4e} V, here |V|/(RT/F) = {:.3}",
            f.c_plus_min, f.at.stage, f.at.source, f.at.x, f.at.y, f.at.z, f.at.t, f.sampled, vt, v.v_over_vt
        ));
    }
    let computed = !fields.is_empty();
    v.linear_valid = computed.then_some(v.reasons.is_empty());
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
    v.regime = std::mem::take(&mut ctx.double_layer).stated();
    if let Some((pass, note)) = linear_verdict(&v, &s.validity.reason) {
        ctx.check_holds(CHECK, pass, note);
        // The number behind the verdict: the smallest C⁺ [mol/m³].
        if let Some(c) = ctx.report.checks.last_mut() {
            c.value = v.c_plus_min;
        }
    }
    v.mechanics = mechanics::assess(ctx);
    ctx.report.validity = v;
}

/// The outcome of `linear_validity` (pass, note), or `None` where there is
/// nothing to judge: no linear field and no declaration.
fn linear_verdict(v: &Validity, reason: &str) -> Option<(bool, String)> {
    Some(match (v.linear_valid, v.expect_invalid) {
        (None, false) => return None,
        (Some(true), false) => (true, format!("linear theory inside validity: {}", describe(v))),
        (Some(false), true) => (
            true,
            format!("outside validity, as the scene declares ({reason}): {}", describe(v)),
        ),
        (Some(false), false) => (
            false,
            format!(
                "linear theory outside validity: {}; declare `\"validity\": {{\"expect_invalid\": true, \"reason\": …}}` if this scene documents that on purpose",
                describe(v)
            ),
        ),
        (None, true) => (
            false,
            "the scene declares expect_invalid, but no stage computed a linear concentration field (linear_valid: null)".into(),
        ),
        (Some(true), true) => (
            false,
            format!(
                "the scene declares expect_invalid, but every concentration is ≥ 0 (stale declaration): {}",
                describe(v)
            ),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn validity(linear_valid: Option<bool>, expect_invalid: bool) -> Validity {
        Validity {
            linear_valid,
            expect_invalid,
            c_plus_min: linear_valid.map(|ok| if ok { 1.0 } else { -1.0 }),
            ..Validity::default()
        }
    }

    #[test]
    fn linear_verdict_null_without_declaration_emits_no_check() {
        assert!(linear_verdict(&validity(None, false), "").is_none());
        let (pass, note) = linear_verdict(&validity(None, true), "r").unwrap();
        assert!(!pass && note.contains("no stage computed"), "{note}");
    }

    #[test]
    fn linear_verdict_fails_undeclared_and_stale() {
        let table = [
            (Some(true), false, true),
            (Some(false), true, true),
            (Some(false), false, false),
            (Some(true), true, false),
        ];
        for (valid, declared, pass) in table {
            let got = linear_verdict(&validity(valid, declared), "why").unwrap();
            assert_eq!(got.0, pass, "{valid:?} {declared}: {}", got.1);
        }
    }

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
