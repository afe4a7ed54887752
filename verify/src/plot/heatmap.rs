//! Error map of a 2D slice: one rectangle per grid point at its physical
//! position (so a graded grid shows its grading), log10 colour scale
//! (viridis), a colour bar, and the cells the log scale cannot show
//! (≤ 0, non-finite) in distinct colours with their counts.

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{font, layout, no_data, plot_error, render, text_width, DrawResult, Page};
use super::canvas::{DESC_PX, LEGEND_PX, TICK_PX};
use super::colormap::{viridis, NON_FINITE, NON_POSITIVE};
use super::frame::frame;
use crate::error::Result;

/// Widest colour scale shown by default \[decades below the maximum\]; cells
/// further below are drawn in the bottom colour and counted in a note.
pub const MAX_DECADES: f64 = 16.0;

/// A 2D error map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeatmapSpec {
    /// Title above the plot.
    pub title: String,
    /// x-axis description with the displayed unit, e.g. "x \[µm\]".
    pub x_label: String,
    /// y-axis description with the displayed unit, e.g. "z \[mm\]".
    pub y_label: String,
    /// Colour-bar description with unit, e.g. "|φ_model − φ_FD| \[V\]".
    pub value_label: String,
    /// Displayed x = `x[i]`·`x_unit` (1e6 to show metres in µm).
    pub x_unit: f64,
    /// Displayed y = `y[j]`·`y_unit`.
    pub y_unit: f64,
    /// Grid-point x coordinates, strictly increasing (any spacing).
    pub x: Vec<f64>,
    /// Grid-point y coordinates, strictly increasing.
    pub y: Vec<f64>,
    /// Values, `values[j * x.len() + i]` at (x\[i\], y\[j\]).
    pub values: Vec<f64>,
    /// Colour range \[lo, hi\] of the values (both > 0); `None` = the data's
    /// positive range, at most [`MAX_DECADES`] wide.
    pub log_range: Option<(f64, f64)>,
    /// Show only x ∈ \[lo, hi\] (same unit as `x`), e.g. to zoom into a
    /// boundary layer; `None` = the whole grid. Colour range and counts
    /// then refer to the cells shown.
    pub x_window: Option<(f64, f64)>,
    /// Show only y ∈ \[lo, hi\] (same unit as `y`).
    pub y_window: Option<(f64, f64)>,
    /// Image size \[px\]; `None` = 1000×700.
    pub size: Option<(u32, u32)>,
}

impl Default for HeatmapSpec {
    fn default() -> Self {
        HeatmapSpec {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            value_label: String::new(),
            x_unit: 1.0,
            y_unit: 1.0,
            x: Vec::new(),
            y: Vec::new(),
            values: Vec::new(),
            log_range: None,
            x_window: None,
            y_window: None,
            size: None,
        }
    }
}

/// Cell edges of grid points `c` (displayed units): midpoints between
/// neighbours; the outer edges are the first and last points themselves,
/// so the map covers exactly the sampled box (boundary cells are half-width).
fn edges(c: &[f64]) -> Vec<f64> {
    match c {
        [] => Vec::new(),
        [a] => vec![a - 0.5, a + 0.5],
        _ => {
            let mut e = vec![c[0]];
            e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(c[c.len() - 1]);
            e
        }
    }
}

fn check_axis(path: &Path, name: &str, c: &[f64], unit: f64) -> Result<Vec<f64>> {
    if !(unit.is_finite() && unit > 0.0) {
        return Err(plot_error(
            path,
            format!("{name}_unit = {unit}: must be finite and > 0"),
        ));
    }
    let d: Vec<f64> = c.iter().map(|v| v * unit).collect();
    if let Some(i) = d.iter().position(|v| !v.is_finite()) {
        return Err(plot_error(
            path,
            format!("{name}[{i}] = {}: coordinates must be finite", c[i]),
        ));
    }
    if let Some(i) = d.windows(2).position(|w| w[1] <= w[0]) {
        return Err(plot_error(
            path,
            format!(
                "{name}[{}] = {} ≤ {name}[{i}] = {}: coordinates must increase strictly",
                i + 1,
                c[i + 1],
                c[i]
            ),
        ));
    }
    Ok(d)
}

/// The displayed range: the grid's edge range `e`, cut to `w`·`unit` if
/// given. `None` when the two do not overlap (or the grid is empty).
fn window(
    path: &Path,
    name: &str,
    w: Option<(f64, f64)>,
    unit: f64,
    e: &[f64],
) -> Result<Option<(f64, f64)>> {
    let (Some(&a), Some(&b)) = (e.first(), e.last()) else {
        return Ok(None);
    };
    let Some((lo, hi)) = w else {
        return Ok(Some((a, b)));
    };
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(plot_error(
            path,
            format!("{name} ({lo}, {hi}): need finite lo < hi"),
        ));
    }
    let (lo, hi) = ((lo * unit).max(a), (hi * unit).min(b));
    Ok((lo < hi).then_some((lo, hi)))
}

/// Renders `spec` as a PNG at `path` (atomically).
///
/// Errors: coordinates not finite or not strictly increasing, a value
/// count other than `x.len()·y.len()`, a bad unit or `log_range`. Empty
/// coordinates give a "no data" page.
///
/// ```
/// use ipmc3d_verify::plot::{heatmap, HeatmapSpec};
/// let p = std::env::temp_dir().join(format!("ipmc3d-doc-heat-{}.png", std::process::id()));
/// let spec = HeatmapSpec {
///     x_label: "x [µm]".into(),
///     y_label: "z [mm]".into(),
///     x_unit: 1e6,
///     y_unit: 1e3,
///     x: vec![-1e-4, -9e-5, 0.0, 9e-5, 1e-4], // graded toward the faces
///     y: vec![0.0, 5e-3, 1e-2],
///     values: (0..15).map(|k| 10f64.powi(-k)).collect(),
///     size: Some((800, 600)),
///     ..Default::default()
/// };
/// heatmap(&p, &spec).unwrap();
/// let png = std::fs::read(&p).unwrap();
/// assert_eq!(&png[16..24], &[0, 0, 3, 32, 0, 0, 2, 88]); // 800×600
/// # std::fs::remove_file(&p).unwrap();
/// ```
pub fn heatmap(path: &Path, spec: &HeatmapSpec) -> Result<()> {
    let xs = check_axis(path, "x", &spec.x, spec.x_unit)?;
    let ys = check_axis(path, "y", &spec.y, spec.y_unit)?;
    if spec.values.len() != xs.len() * ys.len() {
        return Err(plot_error(
            path,
            format!(
                "{} values for a {}×{} grid: need x.len()·y.len()",
                spec.values.len(),
                xs.len(),
                ys.len()
            ),
        ));
    }
    if let Some((lo, hi)) = spec.log_range {
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(plot_error(
                path,
                format!("log_range ({lo}, {hi}): need 0 < lo < hi < inf"),
            ));
        }
    }
    let (ex, ey) = (edges(&xs), edges(&ys));
    let wx = window(path, "x_window", spec.x_window, spec.x_unit, &ex)?;
    let wy = window(path, "y_window", spec.y_window, spec.y_unit, &ey)?;
    let nx = xs.len();
    // The cells shown (those meeting the window), drawn in order of value
    // so that where many thin cells share a pixel, the largest error shows.
    let mut cells: Vec<usize> = match (wx, wy) {
        (Some(wx), Some(wy)) => (0..spec.values.len())
            .filter(|k| {
                let (i, j) = (k % nx, k / nx);
                ex[i] < wx.1 && ex[i + 1] > wx.0 && ey[j] < wy.1 && ey[j + 1] > wy.0
            })
            .collect(),
        _ => Vec::new(),
    };
    let logs: Vec<Option<f64>> = spec.values.iter().map(|v| Scale::Log.to_plot(*v)).collect();
    let rank = |k: &usize| match logs[*k] {
        Some(u) => u,
        None if spec.values[*k].is_finite() => f64::NEG_INFINITY,
        None => f64::INFINITY,
    };
    cells.sort_by(|a, b| rank(a).total_cmp(&rank(b)));
    let shown = || cells.iter().map(|k| spec.values[*k]);
    let n_nonfinite = shown().filter(|v| !v.is_finite()).count();
    let n_nonpos = shown().filter(|v| v.is_finite() && *v <= 0.0).count();
    let (mut lo, mut hi) = match spec.log_range {
        Some((a, b)) => (a.log10(), b.log10()),
        None => {
            let it = || cells.iter().filter_map(|k| logs[*k]);
            let hi = it().fold(f64::NEG_INFINITY, f64::max);
            (it().fold(f64::INFINITY, f64::min).max(hi - MAX_DECADES), hi)
        }
    };
    let mut notes = Vec::new();
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 0.0);
        notes.push("no positive finite value: the colour scale is arbitrary".to_string());
    }
    if spec.log_range.is_none() && hi - lo < 0.3 {
        // Near-constant data: a one-decade scale centred on it.
        let c = 0.5 * (lo + hi);
        (lo, hi) = (c - 0.5, c + 0.5);
    }
    let below = cells
        .iter()
        .filter_map(|k| logs[*k])
        .filter(|u| *u < lo)
        .count();
    let above = cells
        .iter()
        .filter_map(|k| logs[*k])
        .filter(|u| *u > hi)
        .count();
    // Columns/rows thinner than a pixel (at the default layout) hide a
    // boundary layer: say so, and how to see it.
    let plot_w = f64::from(
        spec.size
            .unwrap_or(super::canvas::DEFAULT_SIZE)
            .0
            .saturating_sub(300)
            .max(100),
    );
    let plot_h = f64::from(
        spec.size
            .unwrap_or(super::canvas::DEFAULT_SIZE)
            .1
            .saturating_sub(170)
            .max(100),
    );
    let thin = |e: &[f64], w: Option<(f64, f64)>, px: f64| match w {
        Some((a, b)) => e
            .windows(2)
            .filter(|c| c[0] < b && c[1] > a && (c[1] - c[0]) < (b - a) / px)
            .count(),
        None => 0,
    };
    let (tx, ty) = (thin(&ex, wx, plot_w), thin(&ey, wy, plot_h));
    if tx + ty > 0 {
        notes.push(format!(
            "{tx} columns and {ty} rows are thinner than a pixel (drawn largest value on top); zoom with x_window/y_window"
        ));
    }
    if below > 0 {
        notes.push(format!(
            "{below} cells below {} drawn in the bottom colour",
            super::axis::log_label(lo, false)
        ));
    }
    if above > 0 {
        notes.push(format!(
            "{above} cells above {} drawn in the top colour",
            super::axis::log_label(hi, false)
        ));
    }
    render(path, spec.size, |page| {
        let (Some(wx), Some(wy)) = (wx, wy) else {
            let why = if xs.is_empty() || ys.is_empty() {
                "empty grid"
            } else {
                "the window holds no cell"
            };
            return no_data(page, &spec.title, why);
        };
        let body = layout(page, &spec.title, &notes)?;
        let (bw, _) = body.dim_in_pixel();
        let bar_w = 120 + text_width(page, "10⁻¹⁶", TICK_PX).max(40);
        let (main, bar) = body.split_horizontally(bw.saturating_sub(bar_w));
        let ax = Axis::exact(Scale::Linear, wx.0, wx.1);
        let ay = Axis::exact(Scale::Linear, wy.0, wy.1);
        let chart = frame(&main, &ax, &ay, &spec.x_label, &spec.y_label)?;
        // Cells are filled in pixel space, at least one pixel each: the
        // bitmap backend skips a rectangle of zero width, which would drop
        // exactly the thinnest cells of a graded grid.
        for &k in &cells {
            let (i, j) = (k % nx, k / nx);
            let color = match logs[k] {
                Some(u) => viridis((u - lo) / (hi - lo)),
                None if spec.values[k].is_finite() => NON_POSITIVE,
                None => NON_FINITE,
            };
            let a = chart.backend_coord(&(ex[i].max(wx.0), ey[j + 1].min(wy.1)));
            let b = chart.backend_coord(&(ex[i + 1].min(wx.1), ey[j].max(wy.0)));
            let b = (b.0.max(a.0 + 1), b.1.max(a.1 + 1));
            page.draw(&Rectangle::new([a, b], color.filled()))?;
        }
        // Frame just outside the cells (pixel ends are exclusive), so edge
        // cells (often the thinnest, at an electrode) are not hidden under it.
        let p0 = chart.backend_coord(&(ax.lo, ay.hi));
        let p1 = chart.backend_coord(&(ax.hi, ay.lo));
        page.draw(&Rectangle::new(
            [(p0.0 - 1, p0.1 - 1), p1],
            BLACK.stroke_width(1),
        ))?;
        // Rug: one short tick per grid point outside the top and right edges
        // of the frame (away from the axis ticks), so the grading is visible.
        let grey = RGBColor(60, 60, 60).stroke_width(1);
        for &x in xs.iter().filter(|x| (wx.0..=wx.1).contains(*x)) {
            let (px, py) = chart.backend_coord(&(x, ay.hi));
            page.draw(&PathElement::new(vec![(px, py - 7), (px, py - 1)], grey))?;
        }
        for &y in ys.iter().filter(|y| (wy.0..=wy.1).contains(*y)) {
            let (px, py) = chart.backend_coord(&(ax.hi, y));
            page.draw(&PathElement::new(vec![(px + 1, py), (px + 7, py)], grey))?;
        }
        colour_bar(page, &bar, lo, hi, &spec.value_label, n_nonpos, n_nonfinite)
    })
}

/// The colour bar: a second chart of stacked rectangles on a log axis,
/// with swatches for the ≤ 0 and non-finite colours and their counts below.
pub(super) fn colour_bar(
    page: &Page,
    bar: &Page,
    lo: f64,
    hi: f64,
    label: &str,
    nonpos: usize,
    nonfin: usize,
) -> DrawResult {
    let ay = Axis::exact(Scale::Log, lo, hi);
    let ax = Axis {
        bold: Vec::new(),
        light: Vec::new(),
        ..Axis::exact(Scale::Linear, 0.0, 1.0)
    };
    let widest = ay
        .bold
        .iter()
        .map(|u| text_width(page, &ay.label(*u), TICK_PX))
        .max()
        .unwrap_or(30);
    let mut chart = ChartBuilder::on(bar)
        .margin_top(12)
        .margin_bottom(6)
        .margin_left(14)
        .margin_right(8)
        .x_label_area_size(TICK_PX + DESC_PX + 22)
        .set_label_area_size(LabelAreaPosition::Right, widest + DESC_PX + 24)
        .build_cartesian_2d(ax.clone(), ay.clone())?;
    let yf = |u: &f64| ay.label(*u);
    chart
        .configure_mesh()
        .disable_mesh()
        .y_desc(label)
        .y_label_formatter(&yf)
        .label_style(font(TICK_PX))
        .axis_desc_style(font(DESC_PX))
        .set_all_tick_mark_size(5)
        .draw()?;
    let n = 256;
    chart.draw_series((0..n).map(|k| {
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            viridis(0.5 * (a + b)).filled(),
        )
    }))?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(0.0, lo), (1.0, hi)],
        BLACK.stroke_width(1),
    )))?;
    let (x0, y0) = chart.backend_coord(&(0.0, lo));
    for (row, (color, text)) in [
        (NON_POSITIVE, format!("≤ 0: {nonpos}")),
        (NON_FINITE, format!("NaN/inf: {nonfin}")),
    ]
    .into_iter()
    .enumerate()
    {
        let y = y0 + 12 + row as i32 * (LEGEND_PX as i32 + 8);
        page.draw(&Rectangle::new(
            [(x0, y), (x0 + 14, y + 14)],
            color.filled(),
        ))?;
        page.draw(&Rectangle::new(
            [(x0, y), (x0 + 14, y + 14)],
            BLACK.stroke_width(1),
        ))?;
        page.draw(&Text::new(text, (x0 + 20, y - 1), font(LEGEND_PX)))?;
    }
    Ok(())
}
