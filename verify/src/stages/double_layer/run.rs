//! The run of the `double_layer` stage: the rows, the small-signal rows, the
//! leak, their checks and plots (see the stage's module doc).

use serde::Serialize;

use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::stages::{Ctx, PAPER_VOLTS};
use ipmc3d::exact::{ElectrodeProfile, ExactSolution, ModeCounts, C64};
use ipmc3d::pnp::{
    equilibrium_double_layer, linear_leak_pole, sweep_axis, DoubleLayer, Faradaic, Field, Pnp1d,
    Steric, Stern,
};

/// One row of `double_layer.rows` (the first six keys are the contract).
#[derive(Debug, Clone, Serialize)]
struct Row {
    model: &'static str,
    delta: f64,
    nu: f64,
    v: f64,
    q_nonlinear: f64,
    q_linear: f64,
    q_equilibrium: f64,
    q_ratio: f64,
    v_over_rt_f: f64,
    regime: String,
}

/// One row of `double_layer.small_signal` (the first three keys are the contract).
#[derive(Debug, Clone, Serialize)]
struct SmallSignalRow {
    v_bias: f64,
    tau_s: f64,
    tau_ratio: f64,
    model: &'static str,
    delta: f64,
    nu: f64,
    v_over_rt_f: f64,
    capacitance_f_m2: f64,
    regime: String,
}

/// The leak's numbers (`double_layer.faradaic`).
#[derive(Debug, Clone, Serialize)]
struct Leak {
    r_f_ohm_m2: f64,
    r_bulk_ohm_m2: f64,
    v_small: f64,
    current_small_a_m2: f64,
    current_series_a_m2: f64,
    tau_s: f64,
    tau_closed_form_s: f64,
    tau_blocking_s: f64,
    current_at_2_3v_a_m2: f64,
    q_at_2_3v: f64,
    regime: String,
}

/// The whole section.
#[derive(Debug, Clone, Serialize)]
struct Section {
    rows: Vec<Row>,
    small_signal: Vec<SmallSignalRow>,
    exact_pole_tau_s: f64,
    impedance_vs_exact_rel: f64,
    faradaic: Leak,
    cells: usize,
}

/// Which options are on, in words.
fn regime(dl: &DoubleLayer) -> String {
    let stern = dl.stern.map_or("no Stern layer".to_string(), |s| {
        format!("Stern δ = {}", s.delta)
    });
    let steric = dl.steric.map_or("no steric limit".to_string(), |s| {
        format!("Bikerman ν = {}", s.nu)
    });
    let far = dl
        .faradaic
        .map_or("no Faradaic leak (blocking)".to_string(), |f| {
            format!("Faradaic R_F = {} Ω·m²", f.r_f_ohm_m2)
        });
    format!("{stern}, {steric}, {far}")
}

fn layer(delta: f64, nu: f64) -> DoubleLayer {
    DoubleLayer {
        stern: (delta > 0.0).then_some(Stern { delta }),
        steric: (nu > 0.0).then_some(Steric { nu }),
        faradaic: None,
    }
}

/// The models of the section, in row order.
fn models(ctx: &Ctx) -> Vec<(&'static str, DoubleLayer)> {
    let c = &ctx.scene.double_layer;
    let mut m = vec![("dilute", DoubleLayer::default())];
    m.extend(c.delta.iter().map(|&d| ("stern", layer(d, 0.0))));
    m.extend(c.nu.iter().map(|&n| ("steric", layer(0.0, n))));
    m.extend(
        c.stern_steric
            .iter()
            .map(|p| ("stern_steric", layer(p[0], p[1]))),
    );
    m
}

/// The steady state at `v`, continued from `prev` (or from scratch if that fails).
fn steady(pnp: &Pnp1d, v: f64, prev: Option<&Field>) -> Result<Field> {
    match pnp.steady(v, prev) {
        Ok(f) => Ok(f),
        Err(_) if prev.is_some() => Ok(pnp.steady(v, None)?),
        Err(e) => Err(e.into()),
    }
}

/// Runs the stage.
pub(super) fn run(ctx: &mut Ctx) -> Result<()> {
    let cfg = ctx.scene.double_layer.clone();
    let p = ctx.scene.params.clone();
    let axis = sweep_axis(&p, cfg.cells)?;
    let base = Pnp1d::new(&p, &axis)?;
    let sc = *base.scales();
    let vt = sc.thermal_voltage;
    let mut rows = Vec::new();
    for (name, dl) in models(ctx) {
        crate::interrupt::check("the double_layer sweep", rows.len())?;
        ctx.record_double_layer(&dl);
        let pnp = base.clone().with_double_layer(dl)?;
        let mut prev: Option<Field> = None;
        for &v in &cfg.voltages {
            let f = steady(&pnp, v, prev.as_ref())?;
            let q_nonlinear = pnp.sample(&f).q_upper;
            let q_linear = pnp.sample(&pnp.steady_linear(v)).q_upper;
            rows.push(Row {
                model: name,
                delta: dl.delta(),
                nu: dl.nu(),
                v,
                q_nonlinear,
                q_linear,
                q_ratio: q_nonlinear / q_linear,
                q_equilibrium: equilibrium_double_layer(&sc, v, &dl)?.q,
                v_over_rt_f: v / vt,
                regime: regime(&dl),
            });
            prev = Some(f);
        }
    }
    // Small signal: the dilute model and one of each other kind (δ = 1 and
    // ν = 0.25 where the section has them, else the first).
    let mut ss_models = vec![("dilute", DoubleLayer::default())];
    for kind in ["stern", "steric", "stern_steric"] {
        let of_kind: Vec<(&'static str, DoubleLayer)> =
            models(ctx).into_iter().filter(|m| m.0 == kind).collect();
        let pick = of_kind
            .iter()
            .find(|m| m.1.delta() == 1.0 || m.1.nu() == 0.25)
            .or(of_kind.first());
        if let Some(m) = pick {
            ss_models.push(*m);
        }
    }
    let ex = ExactSolution::new(&p, ElectrodeProfile::Uniform, ModeCounts { ny: 1, nz: 1 })?;
    let exact_tau = ex.charging_time(0.0)?.tau;
    let mut small = Vec::new();
    let mut z_rel = 0.0f64;
    for (name, dl) in &ss_models {
        crate::interrupt::check("the double_layer small-signal rows", small.len())?;
        let pnp = base.clone().with_double_layer(*dl)?;
        let mut tau0 = f64::NAN;
        for &vb in &cfg.bias {
            let ss = pnp.small_signal(vb)?;
            let tau = ss.charging_time()?.tau;
            if vb == 0.0 {
                tau0 = tau;
                if *name == "dilute" {
                    for k in 0..=25 {
                        let s = C64::new(0.0, 10f64.powf(0.2 * k as f64));
                        let z = ss.impedance_per_area(s)?;
                        z_rel = z_rel.max((z * ex.admittance_per_area(s) - 1.0).norm());
                    }
                }
            }
            small.push(SmallSignalRow {
                v_bias: vb,
                tau_s: tau,
                tau_ratio: tau / tau0,
                model: name,
                delta: dl.delta(),
                nu: dl.nu(),
                v_over_rt_f: vb / vt,
                capacitance_f_m2: ss.capacitance_per_area(),
                regime: regime(dl),
            });
        }
    }
    let leak = leak(&base, cfg.r_f_ohm_m2)?;
    ctx.record_double_layer(&DoubleLayer {
        faradaic: Some(Faradaic {
            r_f_ohm_m2: cfg.r_f_ohm_m2,
        }),
        ..DoubleLayer::default()
    });
    emit_checks(ctx, &rows, &small, exact_tau, z_rel, &leak, vt);
    charge_plot(ctx, &rows, vt)?;
    tau_plot(ctx, &small, vt)?;
    ctx.report.set_double_layer(&Section {
        rows,
        small_signal: small,
        exact_pole_tau_s: exact_tau,
        impedance_vs_exact_rel: z_rel,
        faradaic: leak,
        cells: cfg.cells,
    })
}

/// The leak: small-V current, pole, and the 2.3 V steady state.
fn leak(base: &Pnp1d, r_f: f64) -> Result<Leak> {
    let sc = *base.scales();
    let dl = DoubleLayer {
        faradaic: Some(Faradaic { r_f_ohm_m2: r_f }),
        ..DoubleLayer::default()
    };
    let pnp = base.clone().with_double_layer(dl)?;
    let r_bulk = 2.0 * sc.h / (sc.kappa_e * sc.k);
    let v_small = 1e-3;
    let small = pnp.steady(v_small, None)?;
    let big = pnp.steady(PAPER_VOLTS, None)?;
    Ok(Leak {
        r_f_ohm_m2: r_f,
        r_bulk_ohm_m2: r_bulk,
        v_small,
        current_small_a_m2: pnp.faradaic_current(&small).0,
        current_series_a_m2: v_small / (2.0 * r_f + r_bulk),
        tau_s: pnp.small_signal(0.0)?.charging_time()?.tau,
        tau_closed_form_s: -1.0 / linear_leak_pole(&sc, 0.0, r_f)?,
        tau_blocking_s: -1.0 / linear_leak_pole(&sc, 0.0, f64::INFINITY)?,
        current_at_2_3v_a_m2: pnp.faradaic_current(&big).0,
        q_at_2_3v: pnp.sample(&big).q_upper,
        regime: regime(&dl),
    })
}

/// The ratio q_nonlinear/q_linear of the 2.3 V row of each model, in row order.
fn ratios_at(rows: &[Row], model: &str) -> Vec<(f64, f64, f64)> {
    rows.iter()
        .filter(|r| r.model == model && (r.v / PAPER_VOLTS - 1.0).abs() < 1e-9)
        .map(|r| (r.delta, r.nu, r.q_nonlinear / r.q_linear))
        .collect()
}

/// Largest step of `y` along `x` sorted ascending (≤ 0 ⇔ non-increasing).
fn max_step(mut xy: Vec<(f64, f64)>) -> f64 {
    xy.sort_by(|a, b| a.0.total_cmp(&b.0));
    xy.windows(2)
        .map(|w| w[1].1 - w[0].1)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn emit_checks(
    ctx: &mut Ctx,
    rows: &[Row],
    small: &[SmallSignalRow],
    exact_tau: f64,
    z_rel: f64,
    leak: &Leak,
    vt: f64,
) {
    let cells = ctx.scene.double_layer.cells;
    let at = PAPER_VOLTS / vt;
    if let Some(&(_, _, r)) = ratios_at(rows, "dilute").first() {
        ctx.check(
            "double_layer_dilute_ratio_at_2_3v",
            r,
            format!("dilute q_nonlinear/q_linear at 2.3 V = {at:.1} RT/F (no Stern, no steric limit, blocking; {cells} cells); the dilute 1D PNP gives 0.2872775 at 4000 cells, its equilibrium 0.2872778"),
        );
    }
    let q0 = rows
        .iter()
        .find(|r| r.model == "dilute" && (r.v / PAPER_VOLTS - 1.0).abs() < 1e-9)
        .map(|r| r.q_linear);
    if let Some(q0) = q0 {
        let dev = rows
            .iter()
            .filter(|r| r.model == "stern" && (r.v / PAPER_VOLTS - 1.0).abs() < 1e-9)
            .map(|r| (r.q_linear * (1.0 + r.delta) / q0 - 1.0).abs())
            .fold(0.0, f64::max);
        ctx.check(
            "double_layer_stern_linear_identity",
            dev,
            "max over δ of |q_linear(δ)(1 + δ)/q_linear(0) − 1| at 2.3 V: the linear counterpart with the Stern layer is the series capacitance C_D/(1 + δ) (tanh(a h) = 1 to rounding); grid error of the Robin rows",
        );
    }
    let eq = rows
        .iter()
        .map(|r| (r.q_nonlinear / r.q_equilibrium - 1.0).abs())
        .fold(0.0, f64::max);
    ctx.check(
        "double_layer_equilibrium_rel",
        eq,
        format!("max over every model and voltage of |q_nonlinear/q_equilibrium − 1| (the independent semi-analytic layer equilibrium; FV grid error, order 2, {cells} cells)"),
    );
    let stern: Vec<(f64, f64)> = ratios_at(rows, "stern")
        .iter()
        .map(|r| (r.0, r.2))
        .collect();
    if stern.len() >= 2 {
        ctx.check(
            "double_layer_stern_ratio_increasing",
            -max_step(stern.iter().map(|&(d, r)| (d, -r)).collect()),
            format!("min over ascending δ of the step in the 2.3 V ratio q_nonlinear/q_linear (> 0: a Stern layer takes more of the drop, the diffuse layer is less nonlinear; ratios {stern:.4?})"),
        );
    }
    let steric: Vec<(f64, f64)> = ratios_at(rows, "steric")
        .iter()
        .map(|r| (r.1, r.2))
        .collect();
    if steric.len() >= 2 {
        ctx.check(
            "double_layer_steric_ratio_decreasing",
            max_step(steric.clone()),
            format!("max over ascending ν of the step in the 2.3 V ratio (< 0: crowding thickens the accumulation layer; ratios {steric:.4?})"),
        );
    }
    let mut worst = f64::INFINITY;
    for w in rows.windows(2) {
        if w[0].model == w[1].model && w[0].delta == w[1].delta && w[0].nu == w[1].nu {
            worst = worst.min((w[1].q_nonlinear - w[0].q_nonlinear) / w[1].q_nonlinear);
        }
    }
    ctx.check(
        "double_layer_q_increasing_in_v",
        worst,
        "min over every model of the relative step of q_nonlinear between consecutive voltages (> 0: the charge grows with V)",
    );
    if let Some(d0) = small
        .iter()
        .find(|r| r.model == "dilute" && r.v_bias == 0.0)
    {
        ctx.check(
            "double_layer_tau0_vs_exact_pole",
            (d0.tau_s / exact_tau - 1.0).abs(),
            format!("|τ(0)/τ_exact − 1|: the slowest pole of the linearised dilute state at V_bias = 0 ({:.7e} s) against the exact engine's pole ({exact_tau:.7e} s); grid error, order 2 ({cells} cells)", d0.tau_s),
        );
    }
    ctx.check(
        "double_layer_impedance_vs_exact_rel",
        z_rel,
        "max over ω = 1 … 1e5 rad/s (5 per decade) of |Z/Z_exact − 1| at V_bias = 0, dilute, per area",
    );
    let dil: Vec<&SmallSignalRow> = small.iter().filter(|r| r.model == "dilute").collect();
    if let Some(r) = dil
        .iter()
        .find(|r| (r.v_bias / PAPER_VOLTS - 1.0).abs() < 1e-9)
    {
        ctx.check(
            "double_layer_tau_ratio_at_2_3v",
            r.tau_ratio,
            format!("dilute τ(2.3 V)/τ(0) = {:.4e} s / {:.4e} s at {at:.1} RT/F: the charging time of the biased state (the depletion layer limits its differential capacitance)", r.tau_s, r.tau_s / r.tau_ratio),
        );
    }
    ctx.check(
        "double_layer_tau_decreasing",
        max_step(dil.iter().map(|r| (r.v_bias, r.tau_ratio)).collect()),
        "max over ascending V_bias of the step in the dilute τ(V)/τ(0) (< 0: the charging time falls with the bias)",
    );
    ctx.check(
        "double_layer_faradaic_small_v_current_rel",
        (leak.current_small_a_m2 / leak.current_series_a_m2 - 1.0).abs(),
        format!("|i/(V/(2R_F + R_bulk)) − 1| at V = {} V (R_F = {} Ω·m², R_bulk = {:.4e} Ω·m²): the linear leak is exact on the grid, the departure is the nonlinearity, O(V²)", leak.v_small, leak.r_f_ohm_m2, leak.r_bulk_ohm_m2),
    );
    ctx.check(
        "double_layer_faradaic_pole_rel",
        (leak.tau_s / leak.tau_closed_form_s - 1.0).abs(),
        format!("|τ/τ_closed − 1| of the leaky charging time at V = 0 ({:.6e} s) against the closed-form linear dispersion relation ({:.6e} s; blocking {:.6e} s)", leak.tau_s, leak.tau_closed_form_s, leak.tau_blocking_s),
    );
}

/// Label of a model's line.
fn label(model: &str, delta: f64, nu: f64) -> String {
    match model {
        "dilute" => "dilute".into(),
        "stern" => format!("Stern δ = {delta}"),
        "steric" => format!("steric ν = {nu}"),
        _ => format!("Stern δ = {delta}, steric ν = {nu}"),
    }
}

/// q_nonlinear against V/(RT/F), one line per model, and the dilute linear one.
fn charge_plot(ctx: &mut Ctx, rows: &[Row], vt: f64) -> Result<()> {
    let mut series: Vec<LineSeries> = Vec::new();
    let mut keys: Vec<(&str, f64, f64)> = Vec::new();
    for r in rows {
        if !keys.contains(&(r.model, r.delta, r.nu)) {
            keys.push((r.model, r.delta, r.nu));
        }
    }
    for (m, d, n) in keys {
        let sel: Vec<&Row> = rows
            .iter()
            .filter(|r| r.model == m && r.delta == d && r.nu == n)
            .collect();
        series.push(LineSeries::new(
            label(m, d, n),
            sel.iter().map(|r| r.v / vt).collect(),
            sel.iter().map(|r| r.q_nonlinear).collect(),
        ));
        if m == "dilute" {
            let mut lin = LineSeries::new(
                "dilute, linear (Eq 12)",
                sel.iter().map(|r| r.v / vt).collect(),
                sel.iter().map(|r| r.q_linear).collect(),
            );
            lin.dashed = true;
            series.push(lin);
        }
    }
    let spec = LinesSpec {
        title: "Steady electrode charge of each double-layer model (1D PNP)".into(),
        x_label: "V/(RT/F)".into(),
        y_label: "q [C/m²]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
        ..Default::default()
    };
    let path = ctx.plot("double_layer_charge.png");
    lines(&path, &spec)
}

/// τ(V_bias)/τ(0) against V/(RT/F), one line per model.
fn tau_plot(ctx: &mut Ctx, small: &[SmallSignalRow], vt: f64) -> Result<()> {
    let mut series: Vec<LineSeries> = Vec::new();
    let mut keys: Vec<(&str, f64, f64)> = Vec::new();
    for r in small {
        if !keys.contains(&(r.model, r.delta, r.nu)) {
            keys.push((r.model, r.delta, r.nu));
        }
    }
    for (m, d, n) in keys {
        let sel: Vec<&SmallSignalRow> = small
            .iter()
            .filter(|r| r.model == m && r.delta == d && r.nu == n)
            .collect();
        series.push(LineSeries::new(
            label(m, d, n),
            sel.iter().map(|r| r.v_bias / vt).collect(),
            sel.iter().map(|r| r.tau_ratio).collect(),
        ));
    }
    let spec = LinesSpec {
        title: "Small-signal charging time against bias (slowest pole of the linearised state)"
            .into(),
        x_label: "V_bias/(RT/F)".into(),
        y_label: "τ(V_bias)/τ(0) [-]".into(),
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
        series,
        ..Default::default()
    };
    let path = ctx.plot("double_layer_tau.png");
    lines(&path, &spec)
}
