//! Figures (PNG and SVG) of the papers' plots and of the stability maps, drawn with `plotters`.
//!
//! Text is rendered by `ab_glyph` with DejaVu Sans embedded in the binary
//! (`assets/fonts/`, Bitstream Vera licence beside it), so no system font library is needed.
//! This is I/O: the data come from `model`, `sim` and `analysis`.
//!
//! The files: here the output (formats, checks, the font, [`save`]); `layout` (palette, title
//! size, chart layout); `panels` (figures of panels of series); `figures` (the papers'
//! figures); `perturb` (the perturbation figures); `steering` (the 3-D template's steering
//! map); `heatmap` (the stability maps).

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub mod figures;
pub mod heatmap;
mod layout;
mod panels;
pub mod perturb;
pub mod steering;

pub use figures::Kind;
pub use layout::{PALETTE, color, title_size};
pub(crate) use layout::{chart_builder, data_range};
pub use panels::{Legend, Panel, Panels, Series, Style, draw_panel};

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
