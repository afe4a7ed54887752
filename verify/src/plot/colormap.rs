//! A viridis-like perceptually ordered colour map, and the colours that mark
//! values a log colour scale cannot show.
//!
//! The nine anchors are the published 9-step samples of matplotlib's
//! viridis \[vanderWalt2015\]; between them the map is linear in RGB.
//!
//! # References
//!
//! - `[vanderWalt2015]` S. van der Walt, N. Smith, *A Better Default Colormap
//!   for Matplotlib*, SciPy 2015 (viridis).

use plotters::style::RGBColor;

/// Viridis anchors at t = 0, 1/8, …, 1 \[vanderWalt2015\].
const ANCHORS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x28, 0xae, 0x80),
    (0x5e, 0xc9, 0x62),
    (0xad, 0xdc, 0x30),
    (0xfd, 0xe7, 0x25),
];

/// Colour of a cell whose value is ≤ 0 (exact, or of the wrong sign): light grey.
pub const NON_POSITIVE: RGBColor = RGBColor(200, 200, 200);

/// Colour of a cell whose value is NaN or ±inf: red (absent from viridis).
pub const NON_FINITE: RGBColor = RGBColor(228, 26, 28);

/// Viridis colour at `t` ∈ \[0, 1\] (clamped; NaN gives the low end).
///
/// ```
/// use ipmc3d_verify::plot::colormap::viridis;
/// assert_eq!(viridis(0.0).0, 0x44);
/// assert_eq!(viridis(1.0).1, 0xe7);
/// assert_eq!(viridis(0.5).2, 0x8c);
/// ```
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let s = t * (ANCHORS.len() - 1) as f64;
    let i = (s.floor() as usize).min(ANCHORS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
