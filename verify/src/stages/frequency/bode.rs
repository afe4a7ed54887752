//! The four Bode plots (impedance and tip, magnitude and phase) of the
//! sweep's rows, and the `bode` series.

use crate::error::Result;
use crate::plot::{lines, LineSeries, LinesSpec, Scale};
use crate::report::FrequencyRow;
use crate::stages::Ctx;
use ipmc3d::exact::Coupling;

/// Drawing order: FD markers first, the exact line on top of them.
const SOURCES: [&str; 3] = ["fd", "exact", "model"];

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

/// One line per source with rows; with `positive_only`, a source whose
/// values are all ≤ 0 is skipped (and named in the second list).
fn source_lines(
    rows: &[FrequencyRow],
    y: fn(&FrequencyRow) -> f64,
    positive_only: bool,
) -> (Vec<LineSeries>, Vec<&'static str>) {
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    for src in SOURCES {
        let (x, v) = column(rows, src, y);
        if x.is_empty() {
            continue;
        }
        if positive_only && v.iter().all(|&v| v <= 0.0) {
            skipped.push(src);
            continue;
        }
        let mut s = LineSeries::new(src, x, v);
        s.markers = src != "exact";
        s.dashed = src == "model";
        out.push(s);
    }
    (out, skipped)
}

/// A dashed vertical line at the charging corner from `lo` to `hi`.
fn corner_line(corner: f64, lo: f64, hi: f64) -> LineSeries {
    let mut s = LineSeries::new(
        format!("charging corner 1/(2πR_bulk·C) = {corner:.3} Hz"),
        vec![corner, corner],
        vec![lo, hi],
    );
    s.dashed = true;
    s.markers = false;
    s
}

/// A Bode panel against log frequency.
fn bode_spec(title: String, y_label: &str, y_scale: Scale, series: Vec<LineSeries>) -> LinesSpec {
    LinesSpec {
        title,
        x_label: "frequency f [Hz]".into(),
        y_label: y_label.into(),
        x_scale: Scale::Log,
        y_scale,
        series,
        ..Default::default()
    }
}

/// The four Bode plots, then the rows as the series `bode`.
pub(super) fn plot(
    ctx: &mut Ctx,
    rows: &[FrequencyRow],
    corner: f64,
    coupling: Coupling,
) -> Result<()> {
    impedance_plots(ctx, rows, corner)?;
    tip_plots(ctx, rows, coupling)?;
    ctx.series("frequency", "bode", rows)
}

/// |Z| (log) and arg Z, each with the charging corner.
fn impedance_plots(ctx: &mut Ctx, rows: &[FrequencyRow], corner: f64) -> Result<()> {
    let (mut zs, _) = source_lines(rows, |r| r.z_abs_ohm, true);
    let all_z: Vec<f64> = rows
        .iter()
        .map(|r| r.z_abs_ohm)
        .filter(|v| *v > 0.0)
        .collect();
    if let (Some(lo), Some(hi)) = (
        all_z.iter().copied().reduce(f64::min),
        all_z.iter().copied().reduce(f64::max),
    ) {
        zs.push(corner_line(corner, lo, hi));
    }
    let path = ctx.plot("bode_impedance_abs.png");
    lines(
        &path,
        &bode_spec(
            "Impedance |Z| of the strip (model: no charging, pure capacitance)".into(),
            "|Z| [Ω]",
            Scale::Log,
            zs,
        ),
    )?;
    let (mut ph, _) = source_lines(rows, |r| r.z_phase_deg, false);
    ph.push(corner_line(corner, -90.0, 0.0));
    let path = ctx.plot("bode_impedance_phase.png");
    lines(
        &path,
        &bode_spec(
            "Impedance phase arg Z".into(),
            "arg Z [deg]",
            Scale::Linear,
            ph,
        ),
    )
}

/// |tip/V| (log) and its phase; a source whose tip is identically 0 is
/// left out of both and named in the titles.
fn tip_plots(ctx: &mut Ctx, rows: &[FrequencyRow], coupling: Coupling) -> Result<()> {
    let (ts, skipped) = source_lines(rows, |r| r.tip_abs_m, true);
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
        &bode_spec(
            format!(
                "Tip amplitude per volt, {} coupling{undefined}",
                coupling.name()
            ),
            "|tip/V| [m/V]",
            Scale::Log,
            ts,
        ),
    )?;
    let (all, _) = source_lines(rows, |r| r.tip_phase_deg, false);
    let tp: Vec<LineSeries> = all
        .into_iter()
        .filter(|s| !skipped.contains(&s.name.as_str()))
        .collect();
    let path = ctx.plot("bode_tip_phase.png");
    lines(
        &path,
        &bode_spec(
            format!("Tip phase, {} coupling{undefined}", coupling.name()),
            "arg(tip/V) [deg]",
            Scale::Linear,
            tp,
        ),
    )
}
