//! Several line plots on one page, one per panel, each with its own y-axis
//! (curves that differ by orders of magnitude go on separate panels), a shared x description, and notes under the page for what is
//! not drawn and why (undefined curves are a note, never a legend entry).

use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Scale};
use super::canvas::{font, layout, plot_error, render, DrawResult, Page, DESC_PX};
use super::frame::{cap_notes, frame, legend, place_legend, runs};
use super::lines::{check_lengths, draw_line_series, LineSeries};
use crate::error::Result;

/// One panel: its own title, y description and lines (linear axes).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Panel {
    /// Title above the panel (say here when the curves are normalised, and by what).
    pub title: String,
    /// y-axis description with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<LineSeries>,
}

/// A page of panels, filled row by row.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PanelsSpec {
    /// Title above the page.
    pub title: String,
    /// x-axis description with unit (every panel).
    pub x_label: String,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Panels per row (≥ 1).
    pub columns: usize,
    /// Notes under the page (at most 6 lines are kept).
    pub notes: Vec<String>,
    /// Image size \[px\]; `None` = 1600 × 450 per row of panels.
    pub size: Option<(u32, u32)>,
}

/// Renders `spec` as a PNG at `path` (atomically). Non-finite points are
/// skipped (counted in the notes); a panel with nothing to show says so in
/// its frame. A series whose `x` and `y` lengths differ, or zero columns,
/// is an error.
///
/// ```
/// use ipmc3d_verify::plot::{panels, LineSeries, Panel, PanelsSpec};
/// let p = std::env::temp_dir().join(format!("ipmc3d-doc-panels-{}.png", std::process::id()));
/// let t = vec![0.0, 1.0, 2.0];
/// let spec = PanelsSpec {
///     title: "two scales".into(),
///     x_label: "t [s]".into(),
///     panels: vec![
///         Panel { title: "small".into(), y_label: "m".into(),
///                 series: vec![LineSeries::new("a", t.clone(), vec![0.0, 1e-7, 2e-7])] },
///         Panel { title: "large".into(), y_label: "m".into(),
///                 series: vec![LineSeries::new("b", t, vec![0.0, 1e-3, 2e-3])] },
///     ],
///     columns: 2,
///     notes: vec!["nothing undefined".into()],
///     size: None,
/// };
/// panels(&p, &spec).unwrap();
/// let png = std::fs::read(&p).unwrap();
/// assert_eq!(&png[16..24], &[0, 0, 6, 64, 0, 0, 1, 194]); // 1600×450
/// # std::fs::remove_file(&p).unwrap();
/// ```
pub fn panels(path: &Path, spec: &PanelsSpec) -> Result<()> {
    if spec.columns == 0 {
        return Err(plot_error(path, "columns = 0: need at least one per row"));
    }
    check_lengths(path, spec.panels.iter().flat_map(|p| &p.series))?;
    let rows = spec.panels.len().div_ceil(spec.columns).max(1);
    let size = spec.size.unwrap_or((1600, 450 * rows as u32));
    let mut notes = spec.notes.clone();
    let mut all = Vec::new();
    for p in &spec.panels {
        let mut pr = Vec::new();
        for s in &p.series {
            let (r, skipped) = runs(&s.x, &s.y, Scale::Linear, Scale::Linear);
            if skipped > 0 {
                notes.push(format!(
                    "{} / {}: {skipped} of {} points not drawn (non-finite)",
                    p.title,
                    s.name,
                    s.x.len()
                ));
            }
            pr.push(r);
        }
        all.push(pr);
    }
    let notes = cap_notes(notes, 6);
    render(path, Some(size), |page| {
        let body = layout(page, &spec.title, &notes)?;
        let areas = body.split_evenly((rows, spec.columns));
        for ((p, pr), area) in spec.panels.iter().zip(&all).zip(&areas) {
            draw_panel(page, area, p, pr, &spec.x_label)?;
        }
        Ok(())
    })
}

/// One panel: its title strip, then the frame and lines as in
/// [`super::lines()`].
fn draw_panel(
    page: &Page,
    area: &Page,
    p: &Panel,
    pr: &[Vec<Vec<(f64, f64)>>],
    x_label: &str,
) -> DrawResult {
    let (w, _) = area.dim_in_pixel();
    let (head, rest) = area.split_vertically(DESC_PX + 12);
    let style = font(DESC_PX).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    head.draw_text(&p.title, &style, (w as i32 / 2, (DESC_PX / 2 + 8) as i32))?;
    let pts: Vec<(f64, f64)> = pr.iter().flatten().flatten().copied().collect();
    if pts.is_empty() {
        let (rw, rh) = rest.dim_in_pixel();
        rest.draw(&Rectangle::new(
            [(40, 10), (rw as i32 - 20, rh as i32 - 20)],
            RGBColor(150, 150, 150).stroke_width(2),
        ))?;
        rest.draw_text(
            "no data (see the notes)",
            &style,
            (rw as i32 / 2, rh as i32 / 2),
        )?;
        return Ok(());
    }
    let x = Axis::fit(Scale::Linear, pts.iter().map(|q| q.0), 0.02);
    let mut y = Axis::fit(Scale::Linear, pts.iter().map(|q| q.1), 0.05);
    let labels: Vec<String> = p.series.iter().map(|s| s.name.clone()).collect();
    let (bw, bh) = rest.dim_in_pixel();
    let rs: Vec<&[(f64, f64)]> = pr.iter().flatten().map(|r| r.as_slice()).collect();
    let pos = place_legend(
        &x,
        &mut y,
        &rs,
        &labels,
        page,
        (bw.saturating_sub(150), bh.saturating_sub(70)),
    );
    let mut chart = frame(&rest, &x, &y, x_label, &p.y_label)?;
    for (i, (s, rs)) in p.series.iter().zip(pr).enumerate() {
        draw_line_series(&mut chart, i, s, rs, (&x, &y), 4, s.name.clone())?;
    }
    legend(&mut chart, pos)?;
    Ok(())
}
