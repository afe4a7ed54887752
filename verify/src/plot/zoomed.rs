//! Error map of a graded grid with its electrode layers zoomed:
//! the full-thickness map beside two panels whose abscissa is the distance
//! from each electrode (x = first and last grid point) in a given length
//! unit (the Debye length), log10-mapped, so a layer a few lengths thick
//! that is thinner than a pixel of the full map fills a panel. All three
//! panels share one log colour scale and its bar (with units); the largest
//! value is marked (white-ringed red circle) in every panel that shows it
//! and named under the plot.

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{layout, no_data, plot_error, render, text_width, DrawResult, Page, TICK_PX};
use super::colormap::{viridis, NON_FINITE, NON_POSITIVE};
use super::frame::frame;
use super::heatmap::{colour_bar, HeatmapSpec, MAX_DECADES};
use crate::error::Result;

/// How the electrode layers of a [`HeatmapSpec`]'s x-axis are zoomed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ElectrodeZoom {
    /// The length unit of the zoom axes, in the unit of `spec.x` (e.g. the
    /// Debye length in metres).
    pub length: f64,
    /// Its name in axis labels, e.g. "λ_D".
    pub length_name: String,
    /// The electrodes' names, e.g. \["x = −h", "x = +h"\].
    pub electrodes: [String; 2],
    /// Distances shown \[lengths\]: (lo, hi), 0 < lo < hi, log-mapped.
    pub range: (f64, f64),
}

/// One cell in a panel's plot space.
struct Cell {
    x0: f64,
    x1: f64,
    k: usize,
}

/// Cell edges in x (raw units) between the nodes, the ends at the nodes.
fn edges(c: &[f64]) -> Vec<f64> {
    let mut e = vec![c[0]];
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[c.len() - 1]);
    e
}

/// Renders the full map and the two zoom panels as a PNG at `path`
/// (atomically). `spec.x_window`/`y_window` are ignored (the zoom is the
/// window); `spec.size` defaults to 1800×700.
///
/// Errors: as [`super::heatmap()`], and a zoom length or range that is not
/// finite and positive.
pub fn heatmap_zoomed(path: &Path, spec: &HeatmapSpec, zoom: &ElectrodeZoom) -> Result<()> {
    let (nx, ny) = (spec.x.len(), spec.y.len());
    if spec.values.len() != nx * ny {
        return Err(plot_error(
            path,
            format!(
                "{} values for a {nx}×{ny} grid: need x.len()·y.len()",
                spec.values.len()
            ),
        ));
    }
    let (zlo, zhi) = zoom.range;
    if !(zoom.length.is_finite() && zoom.length > 0.0 && zlo > 0.0 && zhi > zlo && zhi.is_finite())
    {
        return Err(plot_error(
            path,
            format!(
                "zoom length {} and range ({zlo}, {zhi}): need length > 0 and 0 < lo < hi < inf",
                zoom.length
            ),
        ));
    }
    let all = |c: &[f64], u: f64| {
        c.iter().all(|v| (v * u).is_finite()) && c.windows(2).all(|w| w[1] > w[0])
    };
    if !(all(&spec.x, spec.x_unit) && all(&spec.y, spec.y_unit)) || spec.x_unit <= 0.0 {
        return Err(plot_error(
            path,
            "coordinates must be finite and strictly increasing, units > 0",
        ));
    }
    let size = spec.size.or(Some((1800, 700)));
    if nx < 2 || ny < 2 {
        return render(path, size, |page| {
            no_data(page, &spec.title, "fewer than 2 nodes per axis")
        });
    }
    let logs: Vec<Option<f64>> = spec.values.iter().map(|v| Scale::Log.to_plot(*v)).collect();
    let (mut lo, mut hi) = match spec.log_range {
        Some((a, b)) if a > 0.0 && b > a && b.is_finite() => (a.log10(), b.log10()),
        _ => {
            let hi = logs
                .iter()
                .flatten()
                .fold(f64::NEG_INFINITY, |m, v| m.max(*v));
            let lo = logs.iter().flatten().fold(f64::INFINITY, |m, v| m.min(*v));
            (lo.max(hi - MAX_DECADES), hi)
        }
    };
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 0.0);
    }
    if hi - lo < 0.3 {
        let c = 0.5 * (lo + hi);
        (lo, hi) = (c - 0.5, c + 0.5);
    }
    let kmax = (0..spec.values.len())
        .filter(|k| logs[*k].is_some())
        .max_by(|a, b| spec.values[*a].total_cmp(&spec.values[*b]));
    let nonpos = spec
        .values
        .iter()
        .filter(|v| v.is_finite() && **v <= 0.0)
        .count();
    let nonfin = spec.values.iter().filter(|v| !v.is_finite()).count();
    let mut notes = Vec::new();
    if let Some(k) = kmax {
        let (i, j) = (k % nx, k / nx);
        let d = (spec.x[i] - spec.x[0]).min(spec.x[nx - 1] - spec.x[i]) / zoom.length;
        notes.push(format!(
            "○ largest value {:.3e} at {} = {:.6}, {} = {:.4} ({:.3} {} from the nearer electrode)",
            spec.values[k],
            spec.x_label,
            spec.x[i] * spec.x_unit,
            spec.y_label,
            spec.y[j] * spec.y_unit,
            d,
            zoom.length_name
        ));
    }
    notes.push(format!(
        "left: full thickness; middle/right: distance from {} / {} in {} (log scale, {:.3}–{:.3}), same colours",
        zoom.electrodes[0], zoom.electrodes[1], zoom.length_name, zlo, zhi
    ));
    let ye: Vec<f64> = edges(&spec.y).iter().map(|v| v * spec.y_unit).collect();
    // Full panel: displayed x edges.
    let xe_full: Vec<f64> = edges(&spec.x).iter().map(|v| v * spec.x_unit).collect();
    let full: Vec<Cell> = (0..nx)
        .map(|i| Cell {
            x0: xe_full[i],
            x1: xe_full[i + 1],
            k: i,
        })
        .collect();
    // Zoom panels: distance of the x edges from each electrode, in lengths, log10.
    let raw = edges(&spec.x);
    let zoom_cells = |from_low: bool| -> Vec<Cell> {
        (0..nx)
            .filter_map(|i| {
                let (a, b) = if from_low {
                    (raw[i] - spec.x[0], raw[i + 1] - spec.x[0])
                } else {
                    (spec.x[nx - 1] - raw[i + 1], spec.x[nx - 1] - raw[i])
                };
                let (a, b) = (a / zoom.length, b / zoom.length);
                if b <= zlo || a >= zhi {
                    return None;
                }
                Some(Cell {
                    x0: a.max(zlo).log10(),
                    x1: b.min(zhi).log10(),
                    k: i,
                })
            })
            .collect()
    };
    let panels = [
        (
            full,
            Axis::exact(Scale::Linear, xe_full[0], xe_full[nx]),
            spec.x_label.clone(),
        ),
        (
            zoom_cells(true),
            Axis::exact(Scale::Log, zlo.log10(), zhi.log10()),
            format!(
                "distance from {} [{}]",
                zoom.electrodes[0], zoom.length_name
            ),
        ),
        (
            zoom_cells(false),
            Axis::exact(Scale::Log, zlo.log10(), zhi.log10()),
            format!(
                "distance from {} [{}]",
                zoom.electrodes[1], zoom.length_name
            ),
        ),
    ];
    let ay = Axis::exact(Scale::Linear, ye[0], ye[ny]);
    render(path, size, |page| {
        let body = layout(page, &spec.title, &notes)?;
        let (bw, _) = body.dim_in_pixel();
        let bar_w = 120 + text_width(page, "10⁻¹⁶", TICK_PX).max(40);
        let (maps, bar) = body.split_horizontally(bw.saturating_sub(bar_w));
        let (mw, _) = maps.dim_in_pixel();
        let (left, zooms) = maps.split_horizontally(mw * 9 / 20);
        let (zw, _) = zooms.dim_in_pixel();
        let (za, zb) = zooms.split_horizontally(zw / 2);
        for ((cells, ax, xl), area) in panels.iter().zip([&left, &za, &zb]) {
            panel(
                page,
                area,
                cells,
                ax,
                &ay,
                xl,
                &spec.y_label,
                (&ye, nx),
                spec,
                &logs,
                (lo, hi),
                kmax,
            )?;
        }
        colour_bar(page, &bar, lo, hi, &spec.value_label, nonpos, nonfin)
    })
}

/// One panel: cells drawn smallest value first (where many share a pixel
/// the largest shows), at least one pixel each, the frame, the marker.
#[allow(clippy::too_many_arguments)]
fn panel(
    page: &Page,
    area: &Page,
    cells: &[Cell],
    ax: &Axis,
    ay: &Axis,
    x_label: &str,
    y_label: &str,
    (ye, nx): (&[f64], usize),
    spec: &HeatmapSpec,
    logs: &[Option<f64>],
    (lo, hi): (f64, f64),
    kmax: Option<usize>,
) -> DrawResult {
    let chart = frame(area, ax, ay, x_label, y_label)?;
    let ny = ye.len() - 1;
    let mut order: Vec<(usize, usize)> = cells
        .iter()
        .enumerate()
        .flat_map(|(c, cell)| (0..ny).map(move |j| (c, j * nx + cell.k)))
        .collect();
    let rank = |k: usize| logs[k].unwrap_or(f64::NEG_INFINITY);
    order.sort_by(|a, b| rank(a.1).total_cmp(&rank(b.1)));
    let mut mark = None;
    for (c, k) in order {
        let cell = &cells[c];
        let j = k / nx;
        let color = match logs[k] {
            Some(u) => viridis(((u - lo) / (hi - lo)).clamp(0.0, 1.0)),
            None if spec.values[k].is_finite() => NON_POSITIVE,
            None => NON_FINITE,
        };
        let a = chart.backend_coord(&(cell.x0, ye[j + 1]));
        let b = chart.backend_coord(&(cell.x1, ye[j]));
        let b = (b.0.max(a.0 + 1), b.1.max(a.1 + 1));
        page.draw(&Rectangle::new([a, b], color.filled()))?;
        if Some(k) == kmax {
            mark = Some(((a.0 + b.0) / 2, (a.1 + b.1) / 2));
        }
    }
    let p0 = chart.backend_coord(&(ax.lo, ay.hi));
    let p1 = chart.backend_coord(&(ax.hi, ay.lo));
    page.draw(&Rectangle::new(
        [(p0.0 - 1, p0.1 - 1), p1],
        BLACK.stroke_width(1),
    ))?;
    if let Some(c) = mark {
        page.draw(&Circle::new(c, 9, WHITE.stroke_width(4)))?;
        page.draw(&Circle::new(c, 9, RED.stroke_width(2)))?;
    }
    Ok(())
}
