//! What every figure shares: the palette, the title size, the chart layout and the default
//! data range.

use super::FAMILY;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A qualitative palette (Tableau 10), readable on white.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The `i`-th palette colour.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The range of the finite `points` with a 5 % margin ((0, 1) if there are none).
pub(crate) fn data_range(points: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in points.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// A title font size that fits `text` across the width of `area` (px).
pub fn title_size<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str) -> u32 {
    let (w, h) = area.dim_in_pixel();
    let chars = text.chars().count().max(1) as u32;
    (h / 28).min(w * 95 / (56 * chars)).clamp(10, 40)
}

/// A chart on `area` in the figures' common layout: the caption and margin sized to `font`, and
/// room for tick labels and axis titles below (3·font) and to the left (4·font + 10 px).
pub(crate) fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: impl AsRef<str>,
    font: u32,
) -> ChartBuilder<'a, 'b, DB> {
    let mut cb = ChartBuilder::on(area);
    cb.caption(caption, (FAMILY, font + 2))
        .margin(font)
        .x_label_area_size(font * 3)
        .y_label_area_size(font * 4 + 10);
    cb
}
