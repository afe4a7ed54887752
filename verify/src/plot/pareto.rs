//! Error vs wall time: every method and setting on one log–log scatter,
//! one colour and marker per method, each point labelled with its setting,
//! and each method's Pareto front (the settings no other setting of the
//! same method beats in both time and error) joined by a line.

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{
    font, layout, no_data, render, series_color, text_width, LegendSample, Marker,
};
use super::frame::{cap_notes, frame, legend, place_legend, polyline};
use crate::error::Result;

/// Font size of the point labels \[px\].
const POINT_LABEL_PX: u32 = 14;

/// One run of one method at one setting.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// Method (legend entry), e.g. "FD BDF2".
    pub method: String,
    /// Setting shown next to the point, e.g. "N=16" or "64³".
    pub setting: String,
    /// Wall time \[s\].
    pub seconds: f64,
    /// Error (unit in the y label).
    pub error: f64,
}

/// An error-vs-time plot.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParetoSpec {
    /// Title above the plot.
    pub title: String,
    /// x-axis description; empty = "wall time \[s\]".
    pub x_label: String,
    /// y-axis description with unit, e.g. "max |φ − φ_ref| \[V\]".
    pub y_label: String,
    /// The runs.
    pub points: Vec<ParetoPoint>,
    /// Image size \[px\]; `None` = 1000×700.
    pub size: Option<(u32, u32)>,
}

/// Indices (into `pts`) of the Pareto front of (time, error) pairs, by time:
/// a point is on the front if no point is at most as slow and strictly
/// more accurate, or strictly faster and at most as accurate.
///
/// ```
/// use ipmc3d_verify::plot::pareto_front;
/// let pts = [(1.0, 1e-2), (2.0, 1e-3), (3.0, 5e-3), (4.0, 1e-4)];
/// assert_eq!(pareto_front(&pts), vec![0, 1, 3]);
/// ```
pub fn pareto_front(pts: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by(|&a, &b| {
        pts[a]
            .0
            .total_cmp(&pts[b].0)
            .then(pts[a].1.total_cmp(&pts[b].1))
    });
    let mut best = f64::INFINITY;
    idx.into_iter()
        .filter(|&i| {
            let keep = pts[i].1 < best;
            best = best.min(pts[i].1);
            keep
        })
        .collect()
}

/// Renders `spec` as a PNG at `path` (atomically). Runs with a time or an
/// error ≤ 0 or non-finite are skipped and counted in a note.
pub fn pareto(path: &Path, spec: &ParetoSpec) -> Result<()> {
    let mut methods: Vec<&str> = Vec::new();
    for p in &spec.points {
        if !methods.contains(&p.method.as_str()) {
            methods.push(&p.method);
        }
    }
    // Per method: (plot-space point, setting) of the showable runs.
    let mut groups: Vec<Vec<((f64, f64), &str)>> = vec![Vec::new(); methods.len()];
    let mut notes = Vec::new();
    for (m, name) in methods.iter().enumerate() {
        let mut skipped = 0;
        for p in spec.points.iter().filter(|p| p.method == *name) {
            match (Scale::Log.to_plot(p.seconds), Scale::Log.to_plot(p.error)) {
                (Some(u), Some(v)) => groups[m].push(((u, v), &p.setting)),
                _ => skipped += 1,
            }
        }
        if skipped > 0 {
            notes.push(format!(
                "{name}: {skipped} run(s) not drawn (time or error ≤ 0 or non-finite)"
            ));
        }
    }
    let notes = cap_notes(notes, 4);
    let pts: Vec<(f64, f64)> = groups.iter().flatten().map(|g| g.0).collect();
    let x_label = if spec.x_label.is_empty() {
        "wall time [s]"
    } else {
        &spec.x_label
    };
    render(path, spec.size, |page| {
        if pts.is_empty() {
            return no_data(page, &spec.title, "no run with a positive time and error");
        }
        let body = layout(page, &spec.title, &notes)?;
        let x = Axis::fit(Scale::Log, pts.iter().map(|p| p.0), 0.08);
        let mut y = Axis::fit(Scale::Log, pts.iter().map(|p| p.1), 0.08);
        let labels: Vec<String> = methods.iter().map(|m| m.to_string()).collect();
        let (bw, bh) = body.dim_in_pixel();
        // Each point, and each method's front line, must stay clear of the legend.
        let fronts: Vec<Vec<(f64, f64)>> = groups
            .iter()
            .map(|g| {
                let raw: Vec<(f64, f64)> = g.iter().map(|p| p.0).collect();
                pareto_front(&raw).into_iter().map(|i| raw[i]).collect()
            })
            .collect();
        let mut rs: Vec<&[(f64, f64)]> = fronts.iter().map(|f| f.as_slice()).collect();
        rs.extend(pts.iter().map(std::slice::from_ref));
        let pos = place_legend(
            &x,
            &mut y,
            &rs,
            &labels,
            &body,
            (bw.saturating_sub(150), bh.saturating_sub(70)),
        );
        let mut chart = frame(&body, &x, &y, x_label, &spec.y_label)?;
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        for (m, g) in groups.iter().enumerate() {
            let color = series_color(m);
            let marker = Marker::nth(m);
            let raw: Vec<(f64, f64)> = g.iter().map(|p| p.0).collect();
            let front = pareto_front(&raw);
            let line: Vec<(f64, f64)> = front.iter().map(|&i| raw[i]).collect();
            polyline(&mut chart, &line, color.stroke_width(2), None)?;
            let faded = fade(color);
            for (i, p) in raw.iter().enumerate() {
                let c = if front.contains(&i) { color } else { faded };
                chart.draw_series(std::iter::once(marker.at(*p, 6, c)))?;
            }
            for (p, setting) in g {
                placed.push(label_point(&chart, page, *p, setting, &placed)?);
            }
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(if g.is_empty() {
                    format!("{} (no data)", methods[m])
                } else {
                    methods[m].to_string()
                })
                .legend(move |at| LegendSample {
                    at,
                    color,
                    dashed: false,
                    marker: Some(marker),
                });
        }
        legend(&mut chart, pos)?;
        Ok(())
    })
}

/// Writes `text` next to the point, at the first of four offsets whose box
/// does not overlap an earlier label; returns the box used.
fn label_point(
    chart: &super::frame::Chart,
    page: &super::canvas::Page,
    p: (f64, f64),
    text: &str,
    placed: &[(i32, i32, i32, i32)],
) -> std::result::Result<(i32, i32, i32, i32), Box<dyn std::error::Error>> {
    let (px, py) = chart.backend_coord(&p);
    let w = text_width(page, text, POINT_LABEL_PX) as i32;
    let h = POINT_LABEL_PX as i32;
    let boxes = [
        (px + 9, py - h - 5),
        (px + 9, py + 5),
        (px - w - 9, py - h - 5),
        (px - w - 9, py + 5),
    ]
    .map(|(x0, y0)| (x0, y0, x0 + w, y0 + h));
    let overlaps = |b: &(i32, i32, i32, i32)| {
        placed
            .iter()
            .any(|q| b.0 < q.2 && q.0 < b.2 && b.1 < q.3 && q.1 < b.3)
    };
    let b = boxes
        .iter()
        .copied()
        .find(|b| !overlaps(b))
        .unwrap_or(boxes[0]);
    page.draw(&Text::new(
        text.to_string(),
        (b.0, b.1),
        font(POINT_LABEL_PX).color(&RGBColor(60, 60, 60)),
    ))?;
    Ok(b)
}

/// `c` mixed with two parts white (dominated runs).
fn fade(c: RGBColor) -> RGBColor {
    let f = |v: u8| ((u16::from(v) + 2 * 255) / 3) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}
