//! What every plot shares: the atomic PNG target, the page layout (title,
//! footer notes), the series palette and markers, and the "no data" page.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::font::{ensure_font, FAMILY};
use crate::atomic::PendingFile;
use crate::error::{Error, Result};

/// Default image size \[px\].
pub const DEFAULT_SIZE: (u32, u32) = (1000, 700);

/// Font sizes \[px\] at the default size.
pub(crate) const TITLE_PX: u32 = 26;
pub(crate) const DESC_PX: u32 = 21;
pub(crate) const TICK_PX: u32 = 18;
pub(crate) const LEGEND_PX: u32 = 17;
pub(crate) const NOTE_PX: u32 = 15;

/// Errors inside drawing code; converted to [`Error::Plot`] at the boundary.
pub(crate) type DrawResult<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The page every plot draws on.
pub(crate) type Page<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A plot error for `path`.
pub(crate) fn plot_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Plot {
        file: path.display().to_string(),
        message: message.into(),
    }
}

/// Renders a PNG of `size` (default [`DEFAULT_SIZE`]) at `path` atomically:
/// `draw` paints a white page on a temporary file which is renamed over
/// `path` only when everything succeeded. A panic inside the plotting
/// backend is caught and reported as an error, so a plot never takes the
/// run down.
pub(crate) fn render<F>(path: &Path, size: Option<(u32, u32)>, draw: F) -> Result<()>
where
    F: FnOnce(&Page) -> DrawResult,
{
    let (w, h) = size.unwrap_or(DEFAULT_SIZE);
    if !(300..=10_000).contains(&w) || !(200..=10_000).contains(&h) {
        return Err(plot_error(
            path,
            format!("image size {w}×{h} px not allowed: width 300…10000, height 200…10000"),
        ));
    }
    ensure_font()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let pending = PendingFile::new(path)?;
    let temp = pending.temp_path().to_path_buf();
    let outcome = catch_unwind(AssertUnwindSafe(|| -> DrawResult {
        let root = BitMapBackend::new(&temp, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        Ok(())
    }));
    match outcome {
        Ok(Ok(())) => pending.commit(),
        Ok(Err(e)) => Err(plot_error(path, e.to_string())),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(plot_error(
                path,
                format!("plotting backend panicked: {what}"),
            ))
        }
    }
}

/// A text style of the bundled font.
pub(crate) fn font(px: u32) -> TextStyle<'static> {
    (FAMILY, px).into_font().into()
}

/// Splits a page into (title strip, body, footer with `notes`).
/// The footer is empty space when there are no notes.
pub(crate) fn layout<'a>(page: &Page<'a>, title: &str, notes: &[String]) -> DrawResult<Page<'a>> {
    let (w, h) = page.dim_in_pixel();
    let avail = w.saturating_sub(40);
    // A title too wide for the page is set smaller, down to 14 px, then cut.
    let mut title_px = TITLE_PX;
    while title_px > 14 && text_width(page, title, title_px) > avail {
        title_px -= 1;
    }
    let title = fit(page, title, title_px, avail);
    let lines: Vec<String> = notes
        .iter()
        .flat_map(|n| wrap(page, n, NOTE_PX, avail))
        .collect();
    let title_h = if title.is_empty() { 10 } else { TITLE_PX + 22 };
    let foot_h = 10 + lines.len() as u32 * (NOTE_PX + 6);
    let (head, rest) = page.split_vertically(title_h);
    let (body, foot) = rest.split_vertically(h.saturating_sub(title_h + foot_h).max(50));
    if !title.is_empty() {
        let style = font(title_px).pos(Pos::new(HPos::Center, VPos::Center));
        head.draw_text(&title, &style, (w as i32 / 2, (title_h / 2 + 4) as i32))?;
    }
    for (i, n) in lines.iter().enumerate() {
        let y = 2 + i as i32 * (NOTE_PX as i32 + 6);
        foot.draw_text(n, &font(NOTE_PX).color(&RGBColor(90, 90, 90)), (20, y))?;
    }
    Ok(body)
}

/// `text` cut (with "…") to fit `width` pixels at `px`.
fn fit(page: &Page, text: &str, px: u32, width: u32) -> String {
    if text_width(page, text, px) <= width {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    for n in (0..chars.len()).rev() {
        let t: String = chars[..n].iter().chain(['…'].iter()).collect();
        if text_width(page, &t, px) <= width {
            return t;
        }
    }
    String::new()
}

/// `text` broken at spaces into lines of at most `width` pixels at `px`
/// (a single word wider than that is cut).
fn wrap(page: &Page, text: &str, px: u32, width: u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        let cand = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if text_width(page, &cand, px) <= width || cur.is_empty() {
            cur = cand;
        } else {
            lines.push(std::mem::take(&mut cur));
            cur = word.to_string();
        }
    }
    lines.push(cur);
    lines
        .into_iter()
        .map(|l| fit(page, &l, px, width))
        .collect()
}

/// Draws a page that says there is nothing to plot, and why.
pub(crate) fn no_data(page: &Page, title: &str, reason: &str) -> DrawResult {
    let body = layout(page, title, &[])?;
    let (w, h) = body.dim_in_pixel();
    body.draw(&Rectangle::new(
        [(40, 20), (w as i32 - 40, h as i32 - 40)],
        RGBColor(150, 150, 150).stroke_width(2),
    ))?;
    let style = font(DESC_PX + 4).pos(Pos::new(HPos::Center, VPos::Center));
    body.draw_text(
        &format!("no data: {reason}"),
        &style,
        (w as i32 / 2, h as i32 / 2),
    )?;
    Ok(())
}

/// Colour-blind-safe series colours \[Okabe2008\] (black last).
///
/// # References
///
/// - `[Okabe2008]` M. Okabe, K. Ito, *Color Universal Design*, 2008.
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x00, 0x00, 0x00),
];

/// The colour of series number `i`.
pub(crate) fn series_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Marker shapes, cycled per series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    Cross,
}

impl Marker {
    pub const ALL: [Marker; 5] = [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Cross,
    ];

    /// The marker of series number `i`.
    pub fn nth(i: usize) -> Marker {
        Marker::ALL[i % Marker::ALL.len()]
    }

    /// The marker as an element at `at`, `r` px in radius.
    pub fn at<C>(self, at: C, r: i32, color: RGBColor) -> MarkerAt<C> {
        MarkerAt {
            at,
            kind: self,
            r,
            color,
        }
    }

    /// Paints the marker centred on pixel (x, y).
    fn paint<DB: DrawingBackend>(
        self,
        (x, y): BackendCoord,
        r: i32,
        color: RGBColor,
        b: &mut DB,
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let s = r + 1;
        match self {
            Marker::Circle => b.draw_circle((x, y), r.max(1) as u32, &color, true),
            Marker::Square => b.draw_rect((x - r, y - r), (x + r, y + r), &color, true),
            Marker::Triangle => b.fill_polygon(
                vec![(x, y - s), (x + s, y + s - 1), (x - s, y + s - 1)],
                &color,
            ),
            Marker::Diamond => {
                b.fill_polygon(vec![(x, y - s), (x + s, y), (x, y + s), (x - s, y)], &color)
            }
            Marker::Cross => {
                let st = color.stroke_width(2);
                b.draw_line((x - s, y - s), (x + s, y + s), &st)?;
                b.draw_line((x - s, y + s), (x + s, y - s), &st)
            }
        }
    }
}

/// A marker placed at a chart coordinate.
pub(crate) struct MarkerAt<C> {
    at: C,
    kind: Marker,
    r: i32,
    color: RGBColor,
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a MarkerAt<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for MarkerAt<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        match pos.next() {
            Some(p) => self.kind.paint(p, self.r, self.color, backend),
            None => Ok(()),
        }
    }
}

/// A legend sample: a short solid or dashed line with an optional marker.
pub(crate) struct LegendSample {
    pub at: BackendCoord,
    pub color: RGBColor,
    pub dashed: bool,
    pub marker: Option<Marker>,
}

impl<'a> PointCollection<'a, BackendCoord> for &'a LegendSample {
    type Point = &'a BackendCoord;
    type IntoIter = std::iter::Once<&'a BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for LegendSample {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        b: &mut DB,
        _: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let st = self.color.stroke_width(2);
        if self.dashed {
            b.draw_line((x - 2, y), (x + 6, y), &st)?;
            b.draw_line((x + 13, y), (x + 22, y), &st)?;
        } else {
            b.draw_line((x - 2, y), (x + 22, y), &st)?;
        }
        match self.marker {
            Some(m) => m.paint((x + 10, y), 5, self.color, b),
            None => Ok(()),
        }
    }
}

/// The pixel width of `text` in `style` (a rough guess if the backend cannot say).
pub(crate) fn text_width(page: &Page, text: &str, px: u32) -> u32 {
    page.estimate_text_size(text, &font(px))
        .map(|(w, _)| w)
        .unwrap_or(px * text.chars().count() as u32 * 6 / 10)
}

/// One legend entry for a legend drawn as a strip of rows (see [`legend_strip`]).
pub(crate) struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub dashed: bool,
    pub marker: Option<Marker>,
}

/// Entries laid out in centred rows that fit `width`: (row, x offset) per
/// entry and the row widths.
fn strip_layout(page: &Page, entries: &[LegendEntry], width: u32) -> (Vec<(usize, i32)>, Vec<i32>) {
    let (mut pos, mut rows) = (Vec::new(), vec![0i32]);
    for e in entries {
        let w = 34 + text_width(page, &e.label, LEGEND_PX) as i32 + 26;
        let last = rows.len() - 1;
        if rows[last] > 0 && rows[last] + w > width as i32 - 40 {
            rows.push(0);
        }
        let r = rows.len() - 1;
        pos.push((r, rows[r]));
        rows[r] += w;
    }
    (pos, rows)
}

/// Height \[px\] of the legend strip for `entries` on an area `width` wide.
pub(crate) fn legend_strip_height(page: &Page, entries: &[LegendEntry], width: u32) -> u32 {
    let (_, rows) = strip_layout(page, entries, width);
    rows.len() as u32 * (LEGEND_PX + 10) + 6
}

/// Draws `entries` as centred rows across `area` (a legend outside the
/// axes, for figures whose panels have no free corner).
pub(crate) fn legend_strip(page: &Page, area: &Page, entries: &[LegendEntry]) -> DrawResult {
    let (w, _) = area.dim_in_pixel();
    let (pos, rows) = strip_layout(page, entries, w);
    for (e, (r, x)) in entries.iter().zip(pos) {
        let x0 = (w as i32 - rows[r]) / 2 + x;
        let y = 4 + r as i32 * (LEGEND_PX as i32 + 10) + LEGEND_PX as i32 / 2;
        area.draw(&LegendSample {
            at: (x0 + 4, y),
            color: e.color,
            dashed: e.dashed,
            marker: e.marker,
        })?;
        let style = font(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&e.label, &style, (x0 + 34, y))?;
    }
    Ok(())
}
