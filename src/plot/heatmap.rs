//! Heat maps of two-parameter sweeps, with a colour bar.

use super::{FAMILY, Figure, PlotError, chart_builder};
use crate::analysis::stability_map::Axis;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One heat-map panel: `values[j * x.count + i]` at (x_i, y_j); `None` is drawn grey.
#[derive(Clone, Debug)]
pub struct HeatPanel {
    /// Caption above the panel.
    pub caption: String,
    /// Horizontal axis label, with units.
    pub x_label: String,
    /// Vertical axis label, with units.
    pub y_label: String,
    /// The horizontal grid.
    pub x: Axis,
    /// The vertical grid.
    pub y: Axis,
    /// Cell values, row by row.
    pub values: Vec<Option<f64>>,
    /// Colour scale limits (values are clamped).
    pub scale: (f64, f64),
    /// Colour bar label.
    pub scale_label: String,
    /// What a grey cell means (legend below the colour bar).
    pub missing: String,
}

/// Panels side by side under one title.
#[derive(Clone, Debug)]
pub struct HeatMap {
    /// Title naming the parameters.
    pub title: String,
    /// Panels, left to right.
    pub panels: Vec<HeatPanel>,
}

/// A viridis-like colour scale, `t` in [0, 1].
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 6] = [
        (68.0, 1.0, 84.0),
        (65.0, 68.0, 135.0),
        (42.0, 120.0, 142.0),
        (34.0, 168.0, 132.0),
        (122.0, 209.0, 81.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const MISSING: RGBColor = RGBColor(190, 190, 190);

fn extent(a: &Axis) -> (f64, f64, f64) {
    let h = if a.count > 1 {
        a.step()
    } else {
        a.start.abs().max(1.0) * 0.02
    };
    (a.start - 0.5 * h, a.stop + 0.5 * h, h)
}

impl Figure for HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = root.titled(&self.title, (FAMILY, super::title_size(root, &self.title)))?;
        let areas = root.split_evenly((1, self.panels.len().max(1)));
        for (p, area) in self.panels.iter().zip(areas.iter()) {
            draw_heat(p, area)?;
        }
        Ok(())
    }
}

fn draw_heat<DB: DrawingBackend>(
    p: &HeatPanel,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let font = (h / 40).clamp(11, 28);
    let (main, bar) = area.split_horizontally(w.saturating_sub((font * 7).max(w / 9)));
    let (x0, x1, dx) = extent(&p.x);
    let (y0, y1, dy) = extent(&p.y);
    let caption = format!("{} (grey: {})", p.caption, p.missing);
    let mut chart = chart_builder(&main, caption, font).build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FAMILY, font))
        .axis_desc_style((FAMILY, font + 1))
        .draw()?;
    let (lo, hi) = p.scale;
    let span = if hi > lo { hi - lo } else { 1.0 };
    let n = p.x.count * p.y.count;
    chart.draw_series((0..n.min(p.values.len())).map(|k| {
        let (i, j) = (k % p.x.count, k / p.x.count);
        let (x, y) = (p.x.value(i), p.y.value(j));
        let c = match p.values[k] {
            Some(v) if v.is_finite() => viridis((v - lo) / span),
            _ => MISSING,
        };
        Rectangle::new(
            [(x - 0.5 * dx, y - 0.5 * dy), (x + 0.5 * dx, y + 0.5 * dy)],
            c.filled(),
        )
    }))?;
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .caption(" ", (FAMILY, font + 2))
        .margin(font)
        .margin_left(0)
        .margin_right(font * 3)
        .x_label_area_size(font * 3)
        .y_label_area_size(font * 5)
        .build_cartesian_2d(0.0..1.0, lo..lo + span)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&p.scale_label)
        .label_style((FAMILY, font))
        .axis_desc_style((FAMILY, font))
        .draw()?;
    let steps = 100;
    cb.draw_series((0..steps).map(|s| {
        let a = lo + span * s as f64 / steps as f64;
        let b = lo + span * (s + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], viridis((a - lo) / span).filled())
    }))?;
    Ok(())
}
