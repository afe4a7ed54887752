//! The axes frame shared by the line, Pareto and stability plots: a chart
//! in plot space (log10 on log axes) with fixed ticks, grid and labels, plus
//! the helpers that move data into plot space and place the legend.

use plotters::prelude::*;

use super::axis::{Axis, Scale};
use super::canvas::{font, text_width, DrawResult, Page, DESC_PX, LEGEND_PX, TICK_PX};

/// A chart whose coordinates are plot-space (x, y).
pub(crate) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Axis, Axis>>;

/// Draws the frame (grid, ticks, tick labels, axis descriptions) on `area`
/// and returns the chart to draw data in.
pub(crate) fn frame<'a, 'b>(
    area: &'a Page<'b>,
    x: &Axis,
    y: &Axis,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult<Chart<'a, 'b>> {
    let widest = y
        .bold
        .iter()
        .map(|u| text_width(area, &y.label(*u), TICK_PX))
        .max()
        .unwrap_or(30);
    let mut chart = ChartBuilder::on(area)
        .margin_top(12)
        .margin_right(32)
        .margin_left(10)
        .margin_bottom(6)
        .x_label_area_size(TICK_PX + DESC_PX + 22)
        .y_label_area_size(widest + DESC_PX + 36)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let xf = |u: &f64| x.label(*u);
    let yf = |u: &f64| y.label(*u);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(font(TICK_PX))
        .axis_desc_style(font(DESC_PX))
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(238, 238, 238))
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(6)
        .draw()?;
    Ok(chart)
}

/// Chooses the legend corner: the first of upper right, upper left, lower
/// right, lower left whose legend box holds no data point. If every corner
/// is occupied, the y range is extended upward to make room and the legend
/// goes upper right. `labels` are the legend texts; `plot_px` the
/// approximate plotting-area size in pixels.
pub(crate) fn place_legend(
    x: &Axis,
    y: &mut Axis,
    pts: &[(f64, f64)],
    labels: &[String],
    page: &Page,
    plot_px: (u32, u32),
) -> SeriesLabelPosition {
    if labels.is_empty() {
        return SeriesLabelPosition::UpperRight;
    }
    let widest = labels
        .iter()
        .map(|l| text_width(page, l, LEGEND_PX))
        .max()
        .unwrap_or(0);
    let (pw, ph) = (f64::from(plot_px.0.max(100)), f64::from(plot_px.1.max(100)));
    let lw = (f64::from(widest) + 60.0) / pw;
    let lh = (labels.len() as f64 * f64::from(LEGEND_PX + 10) + 16.0) / ph;
    let m = 14.0 / ph;
    let norm =
        |(u, v): (f64, f64), y: &Axis| ((u - x.lo) / (x.hi - x.lo), (v - y.lo) / (y.hi - y.lo));
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    for (pos, right, up) in corners {
        let hit = pts.iter().any(|p| {
            let (a, b) = norm(*p, y);
            let in_x = if right {
                a >= 1.0 - lw - m
            } else {
                a <= lw + m
            };
            let in_y = if up { b >= 1.0 - lh - m } else { b <= lh + m };
            in_x && in_y
        });
        if !hit {
            return pos;
        }
    }
    let room = 1.0 - lh - 2.0 * m;
    if room > 0.45 {
        let vmax = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let hi = y.lo + (vmax - y.lo) / room;
        if hi.is_finite() && hi > y.hi {
            *y = Axis::exact(y.scale, y.lo, hi);
        }
    }
    SeriesLabelPosition::UpperRight
}

/// Draws the legend at `pos` (labels come from the drawn series).
pub(crate) fn legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    pos: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(pos)
        .margin(14)
        .legend_area_size(34)
        .label_font(font(LEGEND_PX))
        .background_style(WHITE.mix(0.92))
        .border_style(RGBColor(120, 120, 120))
        .draw()?;
    Ok(())
}

/// Clips the segment a→b to the frame (Liang–Barsky), in plot space.
fn clip(a: (f64, f64), b: (f64, f64), x: &Axis, y: &Axis) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.lo),
        (dx, x.hi - a.0),
        (-dy, a.1 - y.lo),
        (dy, y.hi - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Draws a polyline given in plot space, clipped to the frame (plotters
/// would squash outside points onto the border), solid or with
/// `dash = (on, off)` pixels.
pub(crate) fn polyline(
    chart: &mut Chart,
    pts: &[(f64, f64)],
    style: ShapeStyle,
    dash: Option<(f64, f64)>,
) -> DrawResult {
    let (x, y) = (chart.x_range(), chart.y_range());
    let (ax, ay) = (
        Axis::exact(Scale::Linear, x.start, x.end),
        Axis::exact(Scale::Linear, y.start, y.end),
    );
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let sx = f64::from(pw) / (x.end - x.start);
    let sy = f64::from(ph) / (y.end - y.start);
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut phase = 0.0; // distance walked in the current dash period [px]
    for w in pts.windows(2) {
        let Some((a, b)) = clip(w[0], w[1], &ax, &ay) else {
            pieces.push(Vec::new());
            continue;
        };
        let len = ((b.0 - a.0) * sx).hypot((b.1 - a.1) * sy);
        let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        match dash {
            None => {
                if pieces.last().map_or(true, |p| p.last() != Some(&a)) {
                    pieces.push(vec![a]);
                }
                if let Some(p) = pieces.last_mut() {
                    p.push(b);
                }
            }
            Some((on, off)) if len > 0.0 => {
                let mut d = 0.0;
                while d < len {
                    let in_on = phase < on;
                    let step = if in_on { on - phase } else { on + off - phase }.min(len - d);
                    if in_on {
                        pieces.push(vec![at(d / len), at((d + step) / len)]);
                    }
                    d += step;
                    phase = (phase + step) % (on + off);
                }
            }
            Some(_) => {}
        }
    }
    for p in pieces.into_iter().filter(|p| p.len() >= 2) {
        chart.draw_series(std::iter::once(PathElement::new(p, style)))?;
    }
    Ok(())
}

/// Data (x, y) pairs mapped to plot space, split into runs at every point
/// an axis cannot show; returns the runs and how many points were skipped.
pub(crate) fn runs(xs: &[f64], ys: &[f64], sx: Scale, sy: Scale) -> (Vec<Vec<(f64, f64)>>, usize) {
    let mut out = vec![Vec::new()];
    let mut skipped = 0;
    for (&x, &y) in xs.iter().zip(ys) {
        match (sx.to_plot(x), sy.to_plot(y)) {
            (Some(u), Some(v)) => {
                if let Some(last) = out.last_mut() {
                    last.push((u, v));
                }
            }
            _ => {
                skipped += 1;
                if out.last().is_some_and(|r| !r.is_empty()) {
                    out.push(Vec::new());
                }
            }
        }
    }
    out.retain(|r| !r.is_empty());
    (out, skipped)
}

/// Inverse of [`Scale::to_plot`].
pub(crate) fn from_plot(scale: Scale, u: f64) -> f64 {
    match scale {
        Scale::Linear => u,
        Scale::Log => 10f64.powf(u),
    }
}

/// Why a point was skipped on these axes, for notes.
pub(crate) fn skip_reason(x: Scale, y: Scale) -> &'static str {
    if x == Scale::Log || y == Scale::Log {
        "≤ 0 on a log axis, or non-finite"
    } else {
        "non-finite"
    }
}

/// Caps a list of notes at `max` lines.
pub(crate) fn cap_notes(mut notes: Vec<String>, max: usize) -> Vec<String> {
    if notes.len() > max {
        let extra = notes.len() - (max - 1);
        notes.truncate(max - 1);
        notes.push(format!(
            "… and {extra} more notes (see the report's series)"
        ));
    }
    notes
}
