//! Axis scales, ranges, tick positions and tick labels.
//!
//! Plots are drawn in *plot space*: the data value itself on a linear axis,
//! log10 of it on a log axis. Ticks are computed here (decades on log axes,
//! 1–2–5 steps on linear ones) and handed to plotters as fixed key points,
//! so a range of 1e-16 … 1e3 gets a handful of readable decade labels.

use serde::{Deserialize, Serialize};

/// How an axis maps data to the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic; values ≤ 0 cannot be shown and are skipped.
    Log,
}

impl Scale {
    /// Every scale.
    pub const ALL: [Scale; 2] = [Scale::Linear, Scale::Log];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log => "log",
        }
    }

    /// The plot-space coordinate of `v`, or `None` if the axis cannot show it
    /// (non-finite, or ≤ 0 on a log axis).
    ///
    /// ```
    /// use ipmc3d_verify::plot::Scale;
    /// assert_eq!(Scale::Log.to_plot(1e-3), Some(-3.0));
    /// assert_eq!(Scale::Log.to_plot(0.0), None);
    /// assert_eq!(Scale::Linear.to_plot(-2.5), Some(-2.5));
    /// ```
    pub fn to_plot(self, v: f64) -> Option<f64> {
        match self {
            _ if !v.is_finite() => None,
            Scale::Linear => Some(v),
            Scale::Log if v > 0.0 => Some(v.log10()),
            Scale::Log => None,
        }
    }
}

/// A fitted axis in plot space: range and tick positions.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub scale: Scale,
    pub lo: f64,
    pub hi: f64,
    /// Labelled ticks (bold grid lines).
    pub bold: Vec<f64>,
    /// Unlabelled minor grid lines.
    pub light: Vec<f64>,
}

impl Axis {
    /// Fits an axis to plot-space values `us` (non-finite ones ignored),
    /// padded by `pad` of the span on each side.
    pub fn fit(scale: Scale, us: impl IntoIterator<Item = f64>, pad: f64) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for u in us.into_iter().filter(|u| u.is_finite()) {
            lo = lo.min(u);
            hi = hi.max(u);
        }
        if lo > hi {
            (lo, hi) = (0.0, 1.0);
        }
        if !(hi - lo).is_finite() {
            // A span beyond f64: shrink the range so it and its padding are
            // representable; the extreme points are then clipped at the frame.
            (lo, hi) = (lo.max(-f64::MAX / 4.0), hi.min(f64::MAX / 4.0));
        }
        let span = hi - lo;
        let min_span = match scale {
            Scale::Log => 1.0,
            Scale::Linear => (lo.abs().max(hi.abs()) * 0.2).max(1e-300),
        };
        if span < min_span {
            let c = 0.5 * (lo + hi);
            (lo, hi) = (c - 0.5 * min_span, c + 0.5 * min_span);
        }
        let p = pad * (hi - lo);
        Axis::exact(scale, lo - p, hi + p)
    }

    /// An axis over exactly \[lo, hi\] in plot space (lo < hi, both finite).
    pub fn exact(scale: Scale, lo: f64, hi: f64) -> Axis {
        let (bold, light) = match scale {
            Scale::Log => log_ticks(lo, hi),
            Scale::Linear => linear_ticks(lo, hi),
        };
        Axis {
            scale,
            lo,
            hi,
            bold,
            light,
        }
    }

    /// The text of the tick at plot-space position `u`.
    pub fn label(&self, u: f64) -> String {
        match self.scale {
            Scale::Log => log_label(u, self.lo >= -2.0 - 1e-9 && self.hi <= 3.0 + 1e-9),
            Scale::Linear => linear_label(u, self.step()),
        }
    }

    fn step(&self) -> f64 {
        match self.bold.as_slice() {
            [a, b, ..] => b - a,
            _ => (self.hi - self.lo).abs(),
        }
    }
}

/// Decade ticks; a narrow range gets 1-2-5 (or 1…9) mantissas instead.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (k0, k1) = (lo.ceil() as i64, hi.floor() as i64);
    let decades = (k1 - k0 + 1).max(0);
    if decades >= 3 {
        let step = [1, 2, 3, 4, 5, 10, 20, 50, 100]
            .into_iter()
            .find(|s| decades / s <= 8)
            .unwrap_or(200);
        let bold: Vec<f64> = (k0..=k1)
            .filter(|k| k % step == 0)
            .map(|k| k as f64)
            .collect();
        let light: Vec<f64> = if hi - lo <= 4.5 {
            mantissa_points(lo, hi, &[2, 3, 4, 5, 6, 7, 8, 9])
        } else {
            (k0..=k1)
                .filter(|k| k % step != 0)
                .map(|k| k as f64)
                .collect()
        };
        return (bold, light);
    }
    let mut bold = mantissa_points(lo, hi, &[1, 2, 5]);
    if bold.len() < 3 {
        bold = mantissa_points(lo, hi, &[1, 2, 3, 4, 5, 6, 7, 8, 9]);
    }
    let light = mantissa_points(lo, hi, &[1, 2, 3, 4, 5, 6, 7, 8, 9])
        .into_iter()
        .filter(|u| !bold.iter().any(|b| (b - u).abs() < 1e-9))
        .collect();
    (bold, light)
}

/// log10(m·10^k) for every mantissa m and decade k with the value in \[lo, hi\].
fn mantissa_points(lo: f64, hi: f64, mantissas: &[u32]) -> Vec<f64> {
    let mut out = Vec::new();
    for k in (lo.floor() as i64)..=(hi.ceil() as i64) {
        for &m in mantissas {
            let u = k as f64 + f64::from(m).log10();
            if u >= lo - 1e-9 && u <= hi + 1e-9 {
                out.push(u);
            }
        }
    }
    out
}

/// 1-2-5 steps giving about 5–9 labelled ticks; minor lines at a fifth of a step.
fn linear_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let raw = (hi - lo) / 8.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let multiples = |s: f64| -> Vec<f64> {
        let (a, b) = ((lo / s).ceil() as i64, (hi / s).floor() as i64);
        if b.saturating_sub(a) > 1000 {
            return Vec::new();
        }
        (a..=b).map(|i| i as f64 * s).collect()
    };
    let bold = multiples(step);
    let light = multiples(step / 5.0)
        .into_iter()
        .filter(|u| !bold.iter().any(|b| (b - u).abs() < step * 1e-6))
        .collect();
    (bold, light)
}

/// Unicode superscript of an integer, e.g. -16 → "⁻¹⁶".
pub(crate) fn superscript(k: i64) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Label of 10^u: "10⁻³" and "2×10⁻⁵", or plain decimals ("0.02", "500")
/// when `plain` (an axis within 0.01 … 1000).
pub(crate) fn log_label(u: f64, plain: bool) -> String {
    let k = u.floor();
    let m = 10f64.powf(u - k);
    let (m, k) = if m >= 9.9995 { (1.0, k + 1.0) } else { (m, k) };
    let k = k as i64;
    let v = m * 10f64.powi(k as i32);
    if plain {
        return trim(format!("{:.*}", (-k).max(0) as usize + 1, v));
    }
    if (m - 1.0).abs() < 1e-3 {
        return format!("10{}", superscript(k));
    }
    format!("{}×10{}", trim(format!("{m:.1}")), superscript(k))
}

/// Label of a linear tick with the given step: fixed decimals, or
/// scientific notation for very large or very small values.
pub(crate) fn linear_label(u: f64, step: f64) -> String {
    let step = step.abs().max(f64::MIN_POSITIVE);
    let u = if u.abs() < step * 1e-9 { 0.0 } else { u };
    let text = if u != 0.0 && (u.abs() >= 1e5 || step < 1e-4) {
        let e = u.abs().log10().floor();
        let digits = ((e - step.log10().floor()).max(0.0) as usize).min(6);
        format!("{u:.digits$e}")
    } else {
        format!("{u:.*}", decimals_for(step))
    };
    // Typographic minus sign.
    text.replace('-', "−")
}

/// The fewest decimals that write multiples of `step` exactly (25 → 0, 2.5 → 1, 5e-4 → 4).
fn decimals_for(step: f64) -> usize {
    (0..=12)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() < 1e-6 * s.max(1.0)
        })
        .unwrap_or(12)
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl plotters::coord::ranged1d::Ranged for Axis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.lo) / (self.hi - self.lo);
        let len = f64::from(limit.1 - limit.0);
        if !f.is_finite() {
            return limit.0;
        }
        // Clamp far outside values so the i32 conversion stays meaningful.
        let f = f.clamp(-10.0, 11.0);
        limit.0 + (len * f + 1e-3).floor() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_labels_use_superscripts_or_plain_decimals() {
        assert_eq!(log_label(-16.0, false), "10⁻¹⁶");
        assert_eq!(log_label(2f64.log10() - 5.0, false), "2×10⁻⁵");
        assert_eq!(log_label(2f64.log10() - 2.0, true), "0.02");
        assert_eq!(log_label(2.0 + 5f64.log10(), true), "500");
    }

    #[test]
    fn linear_labels_have_the_step_decimals() {
        assert_eq!(linear_label(-75.0, 25.0), "−75");
        assert_eq!(linear_label(0.5, 0.25), "0.50");
        assert_eq!(linear_label(5e-4, 5e-4), "0.0005");
        assert_eq!(linear_label(0.0, 0.5), "0.0");
        assert_eq!(linear_label(1.2e-300, 2e-301), "1.2e−300");
        assert_eq!(linear_label(3.0e6, 5e5), "3.0e6");
    }

    #[test]
    fn log_ticks_decades_thinned_for_huge_ranges() {
        // 1e-16 … 1e3: 20 decades → every 3rd decade labelled (≤ 8 labels).
        let a = Axis::exact(Scale::Log, -16.0, 3.0);
        assert!(a.bold.len() <= 8 && a.bold.len() >= 5, "{:?}", a.bold);
        assert!(a.bold.iter().all(|u| u.fract() == 0.0));
        // Under 3 decades: 1-2-5 mantissas.
        let a = Axis::exact(Scale::Log, 0.0, 1.6);
        assert_eq!(a.bold.len(), 5, "{:?}", a.bold);
    }
}
