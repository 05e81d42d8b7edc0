//! Figures (PNG and SVG) of the papers' plots and of the stability maps, drawn with `plotters`.
//!
//! Text is rendered by `ab_glyph` with DejaVu Sans embedded in the binary
//! (`assets/fonts/`, Bitstream Vera licence beside it), so no system font library is needed.
//! This is I/O: the data come from `model`, `sim` and `analysis`.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub mod figures;
pub mod heatmap;
pub mod perturb;

pub use figures::Kind;

/// DejaVu Sans (Bitstream Vera licence: `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The font family name the figures use.
pub const FAMILY: &str = "sans-serif";

/// Figure failures.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The output name has no `.png` or `.svg` extension.
    #[error("cannot tell the figure format of `{0}`: the file name must end in .png or .svg")]
    Format(String),
    /// The output's directory does not exist.
    #[error("cannot write the figure `{0}`: the directory `{1}` does not exist")]
    Directory(String, String),
    /// Width or height out of range.
    #[error("figure size {0} × {1} px is out of range: width and height must be 200–8000 px")]
    Size(u32, u32),
    /// Drawing or writing the file failed.
    #[error("drawing the figure failed: {0}")]
    Draw(String),
    /// Computing the figure's data failed.
    #[error("computing the figure's data failed: {0}")]
    Data(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// Output file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Portable Network Graphics (bitmap).
    Png,
    /// Scalable Vector Graphics.
    Svg,
}

impl Format {
    /// The format named by the file extension.
    pub fn of(path: &Path) -> Result<Self, PlotError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => Err(PlotError::Format(path.display().to_string())),
        }
    }
}

/// Checks an output name before any work is done: `.png` or `.svg`, in an existing directory.
pub fn check_output(path: &Path) -> Result<Format, PlotError> {
    let format = Format::of(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(PlotError::Directory(
            path.display().to_string(),
            dir.display().to_string(),
        ));
    }
    Ok(format)
}

/// Checks a figure size: 200–8000 px each way.
pub fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    if (200..=8000).contains(&width) && (200..=8000).contains(&height) {
        Ok(())
    } else {
        Err(PlotError::Size(width, height))
    }
}

/// Something that can be drawn on any backend.
pub trait Figure {
    /// Draws the whole figure on `root` (already cleared to white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is a valid TrueType file (tested); failure would leave text blank.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Renders `fig` to `path` (PNG or SVG by extension) at `width × height` pixels.
pub fn save(fig: &impl Figure, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    check_size(width, height)?;
    let format = check_output(path)?;
    register_font();
    match format {
        Format::Png => {
            let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
            root.fill(&WHITE)?;
            fig.draw(&root)?;
            root.present()?;
        }
        Format::Svg => {
            let root = SVGBackend::new(path, (width, height)).into_drawing_area();
            root.fill(&WHITE)?;
            fig.draw(&root)?;
            root.present()?;
        }
    }
    Ok(())
}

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
