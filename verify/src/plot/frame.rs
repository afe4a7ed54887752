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

/// The legend's size as fractions of the plotting area, and the margin.
struct LegendBox {
    w: f64,
    h: f64,
    m: f64,
}

impl LegendBox {
    fn new(labels: &[String], page: &Page, plot_px: (u32, u32)) -> LegendBox {
        let widest = labels
            .iter()
            .map(|l| text_width(page, l, LEGEND_PX))
            .max()
            .unwrap_or(0);
        let (pw, ph) = (f64::from(plot_px.0.max(100)), f64::from(plot_px.1.max(100)));
        LegendBox {
            w: (f64::from(widest) + 60.0) / pw,
            h: (labels.len() as f64 * f64::from(LEGEND_PX + 7) + 16.0) / ph,
            m: 14.0 / ph,
        }
    }

    /// How many of the (normalized) points each corner's box would cover:
    /// upper right, upper left, lower right, lower left.
    fn hits(&self, pts: &[(f64, f64)]) -> [(SeriesLabelPosition, usize); 4] {
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        corners.map(|(pos, right, up)| {
            let n = pts
                .iter()
                .filter(|(a, b)| {
                    let in_x = if right {
                        *a >= 1.0 - self.w - self.m
                    } else {
                        *a <= self.w + self.m
                    };
                    let in_y = if up {
                        *b >= 1.0 - self.h - self.m
                    } else {
                        *b <= self.h + self.m
                    };
                    in_x && in_y
                })
                .count();
            (pos, n)
        })
    }
}

/// The polylines `runs` in coordinates normalized to the frame, with extra
/// points every 1/100 of the frame along each segment (so a line crossing a
/// corner counts, not only its vertices).
fn densify(runs: &[&[(f64, f64)]], x: &Axis, y: &Axis) -> Vec<(f64, f64)> {
    let norm = |(u, v): (f64, f64)| ((u - x.lo) / (x.hi - x.lo), (v - y.lo) / (y.hi - y.lo));
    let inside = |p: &(f64, f64)| (0.0..=1.0).contains(&p.0) && (0.0..=1.0).contains(&p.1);
    let mut out = Vec::new();
    for r in runs {
        out.extend(r.iter().map(|p| norm(*p)).filter(inside));
        for w in r.windows(2) {
            let Some((a, b)) = clip(w[0], w[1], x, y) else {
                continue;
            };
            let (a, b) = (norm(a), norm(b));
            let n = (((b.0 - a.0).hypot(b.1 - a.1) * 100.0).ceil() as usize).clamp(1, 400);
            out.extend((0..=n).map(|k| {
                let t = k as f64 / n as f64;
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            }));
        }
    }
    out
}

/// The first free corner (upper right, upper left, lower right, lower
/// left) for a legend of `labels` over the polylines `runs`, if any.
pub(crate) fn free_corner(
    x: &Axis,
    y: &Axis,
    runs: &[&[(f64, f64)]],
    labels: &[String],
    page: &Page,
    plot_px: (u32, u32),
) -> Option<SeriesLabelPosition> {
    let b = LegendBox::new(labels, page, plot_px);
    let pts = densify(runs, x, y);
    b.hits(&pts)
        .into_iter()
        .find(|(_, n)| *n == 0)
        .map(|(p, _)| p)
}

/// Chooses the legend corner: the first free one (see [`free_corner`]);
/// if none, the y range is extended upward to make room (when the legend
/// takes under about half the height) and the legend goes upper right;
/// failing that, the corner covering the fewest points.
pub(crate) fn place_legend(
    x: &Axis,
    y: &mut Axis,
    runs: &[&[(f64, f64)]],
    labels: &[String],
    page: &Page,
    plot_px: (u32, u32),
) -> SeriesLabelPosition {
    if labels.is_empty() {
        return SeriesLabelPosition::UpperRight;
    }
    if let Some(p) = free_corner(x, y, runs, labels, page, plot_px) {
        return p;
    }
    let b = LegendBox::new(labels, page, plot_px);
    let room = 1.0 - b.h - 2.0 * b.m;
    let vmax = runs
        .iter()
        .flat_map(|r| r.iter())
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = y.lo + (vmax - y.lo) / room;
    if room > 0.5 && hi.is_finite() && hi > y.hi {
        *y = Axis::exact(y.scale, y.lo, hi);
        return SeriesLabelPosition::UpperRight;
    }
    let pts = densify(runs, x, y);
    let hits = b.hits(&pts);
    let mut best = 0;
    for k in 1..hits.len() {
        if hits[k].1 < hits[best].1 {
            best = k;
        }
    }
    hits[best].0.clone()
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
/// Works in coordinates normalized to the frame (halves first, so even
/// ±f64::MAX endpoints do not overflow).
fn clip(a: (f64, f64), b: (f64, f64), x: &Axis, y: &Axis) -> Option<((f64, f64), (f64, f64))> {
    let n = |v: f64, ax: &Axis| (v / 2.0 - ax.lo / 2.0) / (ax.hi / 2.0 - ax.lo / 2.0);
    let d = |t: f64, ax: &Axis| ax.lo + t * (ax.hi - ax.lo);
    let (a, b) = ((n(a.0, x), n(a.1, y)), (n(b.0, x), n(b.1, y)));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, 1.0 - a.0), (-dy, a.1), (dy, 1.0 - a.1)] {
        if !(p.is_finite() && q.is_finite()) {
            return None;
        }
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
    let at = |t: f64| (d(a.0 + t * dx, x), d(a.1 + t * dy, y));
    (t0 <= t1).then(|| (at(t0), at(t1)))
}

/// True if the plot-space point lies inside the frame (markers outside it
/// are not drawn; plotters would squash them onto the border).
pub(crate) fn in_frame(p: &(f64, f64), x: &Axis, y: &Axis) -> bool {
    (x.lo..=x.hi).contains(&p.0) && (y.lo..=y.hi).contains(&p.1)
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
                if pieces.last().is_none_or(|p| p.last() != Some(&a)) {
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
