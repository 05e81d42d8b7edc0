//! Figures made of panels of curves and markers: the series, the panel, the legend, and how a
//! panel is drawn. The papers' figures are built of these.

use super::layout::{chart_builder, data_range, title_size};
use super::{FAMILY, Figure, PlotError};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// Solid line of the given width.
    Line(u32),
    /// Dashed line.
    Dashed,
    /// Open circle markers.
    Open,
    /// Filled circle markers.
    Filled,
}

/// One curve or set of markers.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (`None`: not in the legend).
    pub label: Option<String>,
    /// Points in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Line or markers.
    pub style: Style,
}

impl Series {
    /// A series with a legend entry.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        style: Style,
    ) -> Self {
        Self {
            label: Some(label.into()),
            points,
            color,
            style,
        }
    }

    /// A series without a legend entry.
    pub fn unlabelled(points: Vec<(f64, f64)>, color: RGBColor, style: Style) -> Self {
        Self {
            label: None,
            points,
            color,
            style,
        }
    }
}

/// One chart: axes with labels, series and a legend.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub caption: String,
    /// Horizontal axis label, with units.
    pub x_label: String,
    /// Vertical axis label, with units.
    pub y_label: String,
    /// Curves and markers.
    pub series: Vec<Series>,
    /// Fixed horizontal range (default: the data with a margin).
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range (default: the data with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    pub legend: Legend,
}

/// Legend position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Legend {
    /// Upper right corner.
    #[default]
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
}

/// A figure of panels side by side under one title.
#[derive(Clone, Debug)]
pub struct Panels {
    /// Title naming the parameters.
    pub title: String,
    /// Panels, left to right.
    pub panels: Vec<Panel>,
}

impl Figure for Panels {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = root.titled(&self.title, (FAMILY, title_size(root, &self.title)))?;
        let areas = root.split_evenly((1, self.panels.len().max(1)));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            draw_panel(panel, area)?;
        }
        Ok(())
    }
}

/// Draws one panel on `area`.
pub fn draw_panel<DB: DrawingBackend>(
    p: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    let (_, h) = area.dim_in_pixel();
    let font = (h / 40).clamp(11, 28);
    let (x0, x1) = p
        .x_range
        .unwrap_or_else(|| data_range(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0))));
    let (y0, y1) = p
        .y_range
        .unwrap_or_else(|| data_range(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1))));
    let mut chart = chart_builder(area, &p.caption, font).build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FAMILY, font))
        .axis_desc_style((FAMILY, font + 1))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let marker = (font / 3).max(3) as i32;
    for s in &p.series {
        let c = s.color;
        let pts = s.points.iter().copied();
        let anno = match s.style {
            Style::Line(w) => chart.draw_series(LineSeries::new(pts, c.stroke_width(w)))?,
            Style::Dashed => chart.draw_series(DashedLineSeries::new(
                pts,
                font / 2 + 2,
                font / 3 + 2,
                c.stroke_width(2),
            ))?,
            Style::Open => {
                chart.draw_series(pts.map(|q| Circle::new(q, marker + 1, c.stroke_width(2))))?
            }
            Style::Filled => {
                chart.draw_series(pts.map(|q| Circle::new(q, marker + 1, c.filled())))?
            }
        };
        if let Some(label) = &s.label {
            let style = s.style;
            anno.label(label.as_str()).legend(move |(x, y)| {
                let none = c.mix(0.0).stroke_width(0);
                type Seg = Vec<(i32, i32)>;
                let (seg1, seg2, dot): (Seg, Seg, ShapeStyle) = match style {
                    Style::Dashed => (vec![(0, 0), (7, 0)], vec![(12, 0), (19, 0)], none),
                    Style::Line(_) => (vec![(0, 0), (19, 0)], vec![], none),
                    Style::Open => (vec![], vec![], c.stroke_width(2)),
                    Style::Filled => (vec![], vec![], c.filled()),
                };
                let w = match style {
                    Style::Line(w) => w,
                    _ => 2,
                };
                EmptyElement::at((x, y))
                    + PathElement::new(seg1, c.stroke_width(w))
                    + PathElement::new(seg2, c.stroke_width(w))
                    + Circle::new((10, 0), 4, dot)
            });
        }
    }
    let pos = match p.legend {
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
    };
    if p.series.iter().any(|s| s.label.is_some()) {
        chart
            .configure_series_labels()
            .position(pos)
            .label_font((FAMILY, font))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}
