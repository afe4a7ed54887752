//! Multi-series line plots on linear or log axes: truncation vs accuracy
//! (error vs harmonics, one line per norm), observed order (error vs h with
//! dashed reference slopes), tip trajectories (time series per source).

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{
    font, layout, no_data, plot_error, render, series_color, DrawResult, LegendSample, Marker,
    LEGEND_PX,
};
use super::frame::{
    cap_notes, frame, from_plot, in_frame, legend, place_legend, polyline, runs, skip_reason, Chart,
};
use crate::error::Result;

/// One line: points (x\[i\], y\[i\]) in data units.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LineSeries {
    /// Legend text.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`).
    pub y: Vec<f64>,
    /// Draw a marker at every point (off for long time series).
    pub markers: bool,
    /// Draw the line dashed.
    pub dashed: bool,
}

impl LineSeries {
    /// A solid line with markers.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> LineSeries {
        LineSeries {
            name: name.into(),
            x,
            y,
            markers: true,
            dashed: false,
        }
    }
}

/// A reference line y = anchor_y·(x/anchor_x)^order (straight on log–log),
/// drawn dashed in grey across the data's x range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSlope {
    /// The order p.
    pub order: f64,
    /// The anchor point's x (usually a data point).
    pub anchor_x: f64,
    /// The anchor point's y.
    pub anchor_y: f64,
}

/// A line plot.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinesSpec {
    /// Title above the plot.
    pub title: String,
    /// x-axis description with unit, e.g. "grid spacing h \[µm\]".
    pub x_label: String,
    /// y-axis description with unit.
    pub y_label: String,
    /// x-axis scale.
    pub x_scale: Scale,
    /// y-axis scale.
    pub y_scale: Scale,
    /// The lines.
    pub series: Vec<LineSeries>,
    /// Dashed reference slopes (observed-order plots).
    pub reference_slopes: Vec<ReferenceSlope>,
    /// Image size \[px\]; `None` = 1000×700.
    pub size: Option<(u32, u32)>,
}

/// Renders `spec` as a PNG at `path` (atomically).
///
/// Points an axis cannot show (NaN, ±inf, ≤ 0 on a log axis) are skipped,
/// the line is broken there, and a note under the plot says how many. If no
/// point at all can be shown the PNG says "no data" and why. A series whose
/// `x` and `y` lengths differ is an error.
///
/// ```
/// use ipmc3d_verify::plot::{lines, LineSeries, LinesSpec, Scale};
/// let p = std::env::temp_dir().join(format!("ipmc3d-doc-lines-{}.png", std::process::id()));
/// let n = vec![1.0, 2.0, 4.0, 8.0];
/// let e = vec![1e-2, 2.5e-3, 6.2e-4, 0.0]; // the 0 is skipped on the log axis
/// let spec = LinesSpec {
///     title: "truncation".into(),
///     x_label: "harmonics N".into(),
///     y_label: "L2 error [V]".into(),
///     x_scale: Scale::Log,
///     y_scale: Scale::Log,
///     series: vec![LineSeries::new("L2", n, e)],
///     ..Default::default()
/// };
/// lines(&p, &spec).unwrap();
/// let png = std::fs::read(&p).unwrap();
/// assert_eq!(&png[16..24], &[0, 0, 3, 232, 0, 0, 2, 188]); // 1000×700
/// # std::fs::remove_file(&p).unwrap();
/// ```
pub fn lines(path: &Path, spec: &LinesSpec) -> Result<()> {
    check_lengths(path, &spec.series)?;
    let mut notes = Vec::new();
    let mut all_runs = Vec::new();
    for s in &spec.series {
        let (r, skipped) = runs(&s.x, &s.y, spec.x_scale, spec.y_scale);
        if skipped > 0 {
            notes.push(format!(
                "{}: {skipped} of {} points not drawn ({})",
                s.name,
                s.x.len(),
                skip_reason(spec.x_scale, spec.y_scale)
            ));
        }
        all_runs.push(r);
    }
    let pts: Vec<(f64, f64)> = all_runs.iter().flatten().flatten().copied().collect();
    let mut refs_bad = 0;
    let slopes: Vec<&ReferenceSlope> = spec
        .reference_slopes
        .iter()
        .filter(|r| {
            let ok = r.order.is_finite()
                && spec.x_scale.to_plot(r.anchor_x).is_some()
                && spec.y_scale.to_plot(r.anchor_y).is_some();
            refs_bad += usize::from(!ok);
            ok
        })
        .collect();
    if refs_bad > 0 {
        notes.push(format!(
            "{refs_bad} reference slope(s) with an unshowable anchor not drawn"
        ));
    }
    let notes = cap_notes(notes, 4);
    render(path, spec.size, |page| {
        if pts.is_empty() {
            let why = if spec.series.is_empty() {
                "no series given"
            } else {
                "no point can be shown on these axes"
            };
            return no_data(page, &spec.title, why);
        }
        let body = layout(page, &spec.title, &notes)?;
        let x = Axis::fit(spec.x_scale, pts.iter().map(|p| p.0), 0.05);
        let mut y = Axis::fit(spec.y_scale, pts.iter().map(|p| p.1), 0.05);
        let labels: Vec<String> = spec.series.iter().map(|s| s.name.clone()).collect();
        let (bw, bh) = body.dim_in_pixel();
        let rs: Vec<&[(f64, f64)]> = all_runs.iter().flatten().map(|r| r.as_slice()).collect();
        let pos = place_legend(
            &x,
            &mut y,
            &rs,
            &labels,
            &body,
            (bw.saturating_sub(150), bh.saturating_sub(70)),
        );
        let mut chart = frame(&body, &x, &y, &spec.x_label, &spec.y_label)?;
        for r in &slopes {
            draw_slope(&mut chart, spec, &x, &y, r)?;
        }
        for (i, (s, rs)) in spec.series.iter().zip(&all_runs).enumerate() {
            let label = if rs.is_empty() {
                format!("{} (no data)", s.name)
            } else {
                s.name.clone()
            };
            draw_line_series(&mut chart, i, s, rs, (&x, &y), 5, label)?;
        }
        legend(&mut chart, pos)?;
        Ok(())
    })
}

/// Refuses a series whose x and y differ in length (before anything is drawn).
pub(super) fn check_lengths<'a>(
    path: &Path,
    series: impl IntoIterator<Item = &'a LineSeries>,
) -> Result<()> {
    for s in series {
        if s.x.len() != s.y.len() {
            return Err(plot_error(
                path,
                format!(
                    "series `{}`: x has {} values, y has {}",
                    s.name,
                    s.x.len(),
                    s.y.len()
                ),
            ));
        }
    }
    Ok(())
}

/// Draws series `i` of a chart — its runs (dashed if asked), a marker of
/// `marker_px` on every visible point if asked — and its legend entry `label`.
pub(super) fn draw_line_series(
    chart: &mut Chart,
    i: usize,
    s: &LineSeries,
    rs: &[Vec<(f64, f64)>],
    (x, y): (&Axis, &Axis),
    marker_px: i32,
    label: String,
) -> DrawResult {
    let color = series_color(i);
    let marker = s.markers.then(|| Marker::nth(i));
    let style = color.stroke_width(2);
    for run in rs {
        polyline(chart, run, style, s.dashed.then_some((10.0, 6.0)))?;
        if let Some(m) = marker {
            chart.draw_series(
                run.iter()
                    .filter(|p| in_frame(p, x, y))
                    .map(|p| m.at(*p, marker_px, color)),
            )?;
        }
    }
    let dashed = s.dashed;
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label(label)
        .legend(move |at| LegendSample {
            at,
            color,
            dashed,
            marker,
        });
    Ok(())
}

/// Draws one dashed grey reference slope, tagged "order p" near the right
/// end of its visible part.
fn draw_slope(
    chart: &mut super::frame::Chart,
    spec: &LinesSpec,
    x: &Axis,
    y: &Axis,
    r: &ReferenceSlope,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let n = 64;
    let pts: Vec<(f64, f64)> = (0..=n)
        .filter_map(|i| {
            let u = x.lo + (x.hi - x.lo) * i as f64 / n as f64;
            let xv = from_plot(spec.x_scale, u);
            let yv = r.anchor_y * (xv / r.anchor_x).powf(r.order);
            spec.y_scale.to_plot(yv).map(|v| (u, v))
        })
        .collect();
    let grey = RGBColor(110, 110, 110);
    polyline(chart, &pts, grey.stroke_width(2), Some((8.0, 6.0)))?;
    let inside: Vec<&(f64, f64)> = pts
        .iter()
        .filter(|(_, v)| *v >= y.lo && *v <= y.hi)
        .collect();
    if let Some(&&(u, v)) = inside.get(inside.len() * 4 / 5) {
        let text = format!("order {}", trim_order(r.order));
        let w = text.chars().count() as i32 * LEGEND_PX as i32 / 2;
        chart.draw_series(std::iter::once(
            EmptyElement::at((u, v))
                + Text::new(
                    text,
                    (-w - 10, -(LEGEND_PX as i32) - 2),
                    font(LEGEND_PX).color(&grey),
                ),
        ))?;
    }
    Ok(())
}

fn trim_order(p: f64) -> String {
    if (p - p.round()).abs() < 1e-9 {
        format!("{}", p.round() as i64)
    } else {
        format!("{p:.2}")
    }
}
