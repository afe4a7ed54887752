//! Stability map: the amplification factor g of each time scheme applied
//! to ψ′ = −Kψ, as |g| against K·dt (log–log), with the |g| = 1 line; and
//! optionally g itself (signed, linear) in a lower panel, where
//! Crank–Nicolson's g → −1 (ringing) shows against the L-stable schemes'
//! g → 0.

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{
    layout, legend_strip, legend_strip_height, no_data, render, series_color, LegendEntry,
    LegendSample, Marker,
};
use super::frame::{cap_notes, frame, legend, place_legend, polyline, runs};
use crate::error::Result;

/// The signed panel's range of g.
const G_RANGE: (f64, f64) = (-1.15, 1.15);

/// Legend text of the dashed |g| = 1 line.
const UNIT_LINE: &str = "|g| = 1 (above: unstable)";

/// One scheme's amplification factor over a range of K·dt.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StabilityCurve {
    /// Scheme name (legend entry).
    pub scheme: String,
    /// K·dt values (dimensionless, > 0).
    pub k_dt: Vec<f64>,
    /// Signed amplification factor g per step at each K·dt.
    pub g: Vec<f64>,
}

/// A stability map.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StabilitySpec {
    /// Title above the plot.
    pub title: String,
    /// The schemes.
    pub curves: Vec<StabilityCurve>,
    /// Add the lower panel with g signed.
    pub show_sign: bool,
    /// Image size \[px\]; `None` = 1000×700.
    pub size: Option<(u32, u32)>,
}

/// Renders `spec` as a PNG at `path` (atomically). Points with K·dt ≤ 0,
/// g = 0 (on the |g| panel) or non-finite values are skipped and counted in
/// a note; a curve whose `k_dt` and `g` lengths differ is an error.
pub fn stability(path: &Path, spec: &StabilitySpec) -> Result<()> {
    for c in &spec.curves {
        if c.k_dt.len() != c.g.len() {
            return Err(super::canvas::plot_error(
                path,
                format!(
                    "scheme `{}`: k_dt has {} values, g has {}",
                    c.scheme,
                    c.k_dt.len(),
                    c.g.len()
                ),
            ));
        }
    }
    let mut notes = Vec::new();
    let mut top = Vec::new();
    let mut bottom = Vec::new();
    let mut outside = 0;
    for c in &spec.curves {
        let abs: Vec<f64> = c.g.iter().map(|g| g.abs()).collect();
        let (r, skipped) = runs(&c.k_dt, &abs, Scale::Log, Scale::Log);
        if skipped > 0 {
            notes.push(format!(
                "{}: {skipped} of {} points not drawn (K·dt ≤ 0, g = 0 or non-finite)",
                c.scheme,
                c.g.len()
            ));
        }
        top.push(r);
        let (r, _) = runs(&c.k_dt, &c.g, Scale::Log, Scale::Linear);
        outside += r
            .iter()
            .flatten()
            .filter(|p| p.1 < G_RANGE.0 || p.1 > G_RANGE.1)
            .count();
        bottom.push(r);
    }
    if spec.show_sign && outside > 0 {
        notes.push(format!(
            "lower panel: {outside} points with |g| > {} are beyond its range",
            G_RANGE.1
        ));
    }
    let notes = cap_notes(notes, 4);
    let pts: Vec<(f64, f64)> = top.iter().flatten().flatten().copied().collect();
    render(path, spec.size, |page| {
        if pts.is_empty() {
            return no_data(page, &spec.title, "no point with K·dt > 0 and finite g ≠ 0");
        }
        let body = layout(page, &spec.title, &notes)?;
        let many = many_points(&top);
        let mut entries: Vec<LegendEntry> = spec
            .curves
            .iter()
            .enumerate()
            .map(|(i, c)| LegendEntry {
                label: c.scheme.clone(),
                color: series_color(i),
                dashed: false,
                marker: (!many).then_some(Marker::nth(i)),
            })
            .collect();
        entries.push(LegendEntry {
            label: UNIT_LINE.into(),
            color: BLACK,
            dashed: true,
            marker: None,
        });
        let x = Axis::fit(Scale::Log, pts.iter().map(|p| p.0), 0.03);
        // The |g| = 1 line is always in range.
        let mut y = Axis::fit(Scale::Log, pts.iter().map(|p| p.1).chain([0.0]), 0.06);
        let y2 = Axis::exact(Scale::Linear, G_RANGE.0, G_RANGE.1);
        let (bw, bh) = body.dim_in_pixel();
        if !spec.show_sign {
            let top_runs: Vec<&[(f64, f64)]> = top.iter().flatten().map(|r| r.as_slice()).collect();
            let labels: Vec<String> = entries.iter().map(|e| e.label.clone()).collect();
            let px = (bw.saturating_sub(150), bh.saturating_sub(70));
            let pos = place_legend(&x, &mut y, &top_runs, &labels, &body, px);
            let mut chart = magnitude_panel(&body, &x, &y, "K·dt")?;
            draw_curves(&mut chart, spec, &top, Some(&entries))?;
            return legend(&mut chart, pos);
        }
        // Two panels: a legend strip on top (no panel corner is reliably free).
        let strip_h = legend_strip_height(page, &entries, bw);
        let (strip, rest) = body.split_vertically(strip_h);
        legend_strip(page, &strip, &entries)?;
        let (upper, lower) = rest.split_vertically((bh - strip_h) * 3 / 5);
        let mut chart = magnitude_panel(&upper, &x, &y, "")?;
        draw_curves(&mut chart, spec, &top, None)?;
        let mut c2 = frame(&lower, &x, &y2, "K·dt", "g (signed)")?;
        let grey = RGBColor(90, 90, 90).stroke_width(1);
        for g in [-1.0, 0.0, 1.0] {
            polyline(&mut c2, &[(x.lo, g), (x.hi, g)], grey, Some((4.0, 4.0)))?;
        }
        draw_curves(&mut c2, spec, &bottom, None)?;
        Ok(())
    })
}

/// The |g| panel: frame, the shaded unstable region |g| > 1 and the dashed |g| = 1 line.
fn magnitude_panel<'a, 'b>(
    area: &'a super::canvas::Page<'b>,
    x: &Axis,
    y: &Axis,
    x_desc: &str,
) -> std::result::Result<super::frame::Chart<'a, 'b>, Box<dyn std::error::Error>> {
    let mut chart = frame(area, x, y, x_desc, "|g| per step")?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x.lo, 0.0), (x.hi, y.hi)],
        RGBColor(253, 235, 235).filled(),
    )))?;
    polyline(
        &mut chart,
        &[(x.lo, 0.0), (x.hi, 0.0)],
        BLACK.stroke_width(2),
        Some((9.0, 6.0)),
    )?;
    Ok(chart)
}

/// True when the curves are dense enough that markers would clutter.
fn many_points(runs: &[Vec<Vec<(f64, f64)>>]) -> bool {
    runs.iter().flatten().flatten().count() > 60 * runs.len().max(1)
}

/// Draws every curve's runs with its colour and marker; with `entries`,
/// also registers them as the chart's legend labels.
fn draw_curves(
    chart: &mut super::frame::Chart,
    spec: &StabilitySpec,
    runs: &[Vec<Vec<(f64, f64)>>],
    entries: Option<&[LegendEntry]>,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let (yr, many) = (chart.y_range(), many_points(runs));
    for (i, rs) in runs.iter().enumerate().take(spec.curves.len()) {
        let color = series_color(i);
        let marker = Marker::nth(i);
        for r in rs {
            polyline(chart, r, color.stroke_width(2), None)?;
            if !many {
                let inside = r.iter().filter(|p| p.1 >= yr.start && p.1 <= yr.end);
                chart.draw_series(inside.map(|p| marker.at(*p, 4, color)))?;
            }
        }
    }
    for e in entries.unwrap_or(&[]) {
        let (color, dashed, marker) = (e.color, e.dashed, e.marker);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(e.label.clone())
            .legend(move |at| LegendSample {
                at,
                color,
                dashed,
                marker,
            });
    }
    Ok(())
}
