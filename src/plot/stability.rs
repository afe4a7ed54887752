//! Stability map: the amplification factor g of each time scheme applied
//! to ψ′ = −Kψ, as |g| against K·dt (log–log), with the |g| = 1 line; and
//! optionally g itself (signed, linear) in a lower panel, where
//! Crank–Nicolson's g → −1 (ringing) shows against the L-stable schemes'
//! g → 0.

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{layout, no_data, render, series_color, LegendSample, Marker};
use super::frame::{cap_notes, frame, legend, place_legend, polyline, runs};
use crate::error::Result;

/// The signed panel's range of g.
const G_RANGE: (f64, f64) = (-1.15, 1.15);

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
    /// Image size [px]; `None` = 1000×700.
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
        let (bw, bh) = body.dim_in_pixel();
        let (upper, lower) = if spec.show_sign {
            body.split_vertically(bh * 3 / 5)
        } else {
            body.split_vertically(bh)
        };
        let x = Axis::fit(Scale::Log, pts.iter().map(|p| p.0), 0.03);
        // The |g| = 1 line is always in range.
        let mut y = Axis::fit(Scale::Log, pts.iter().map(|p| p.1).chain([0.0]), 0.06);
        let mut labels: Vec<String> = spec.curves.iter().map(|c| c.scheme.clone()).collect();
        labels.push("|g| = 1 (above: unstable)".into());
        let (_, uh) = upper.dim_in_pixel();
        let pos = place_legend(
            &x,
            &mut y,
            &pts,
            &labels,
            &upper,
            (bw.saturating_sub(150), uh.saturating_sub(70)),
        );
        let x_desc = if spec.show_sign { "" } else { "K·dt" };
        let mut chart = frame(&upper, &x, &y, x_desc, "|g| per step")?;
        // Unstable region |g| > 1, lightly shaded, and the |g| = 1 line.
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
        draw_curves(&mut chart, spec, &top, true)?;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("|g| = 1 (above: unstable)")
            .legend(|at| LegendSample {
                at,
                color: BLACK,
                dashed: true,
                marker: None,
            });
        legend(&mut chart, pos)?;
        if spec.show_sign {
            let y2 = Axis::exact(Scale::Linear, G_RANGE.0, G_RANGE.1);
            let mut c2 = frame(&lower, &x, &y2, "K·dt", "g (signed)")?;
            let grey = RGBColor(90, 90, 90).stroke_width(1);
            for g in [-1.0, 0.0, 1.0] {
                polyline(&mut c2, &[(x.lo, g), (x.hi, g)], grey, Some((4.0, 4.0)))?;
            }
            draw_curves(&mut c2, spec, &bottom, false)?;
        }
        Ok(())
    })
}

/// Draws every curve's runs with its colour and marker (labelled once if `label`).
fn draw_curves(
    chart: &mut super::frame::Chart,
    spec: &StabilitySpec,
    runs: &[Vec<Vec<(f64, f64)>>],
    label: bool,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let (yr, many) = (
        chart.y_range(),
        runs.iter().flatten().flatten().count() > 60 * runs.len().max(1),
    );
    for (i, (c, rs)) in spec.curves.iter().zip(runs).enumerate() {
        let color = series_color(i);
        let marker = Marker::nth(i);
        for r in rs {
            polyline(chart, r, color.stroke_width(2), None)?;
            if !many {
                let inside = r.iter().filter(|p| p.1 >= yr.start && p.1 <= yr.end);
                chart.draw_series(inside.map(|p| marker.at(*p, 4, color)))?;
            }
        }
        if label {
            let m = (!many).then_some(marker);
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(c.scheme.clone())
                .legend(move |at| LegendSample {
                    at,
                    color,
                    dashed: false,
                    marker: m,
                });
        }
    }
    Ok(())
}
