//! Apex forward speed and apex height vs stride for one perturbation experiment.

use super::{GREY, font_size, fractions, gait_label, quiet_corner, tol_label};
use crate::analysis::perturb::{CONFIRM_STRIDES, Outcome, Report};
use crate::model::running::RunningParams;
use crate::plot::{FAMILY, Figure, PlotError, chart_builder, color, data_range, title_size};
use plotters::coord::Shift;
use plotters::prelude::*;

const STEP: RGBColor = RGBColor(255, 127, 14);
const FAIL: RGBColor = RGBColor(214, 39, 40);
const BAND: RGBColor = RGBColor(44, 160, 44);
const COMMAND: RGBColor = RGBColor(148, 103, 189);

/// `s` with its first letter upper case.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// A stride tick label: whole strides only.
fn stride_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        String::new()
    }
}

/// Apex forward speed and apex height vs stride for one experiment (eq. (16)'s apex state).
#[derive(Clone, Debug)]
pub struct RecoveryFigure {
    /// Title naming the experiment, the gait and the control.
    pub title: String,
    /// The perturbation, short ("step down 1 cm").
    pub what: String,
    /// What the experiment found.
    pub report: Report,
    /// Recovery tolerance on ẋ (m/s) and h (m).
    pub tol: f64,
}

impl RecoveryFigure {
    /// The figure of `report`: `what` was done to the gait `params`.
    pub fn new(report: &Report, what: &str, params: &RunningParams, tol: f64) -> Self {
        let mode = match report.commanded_speed {
            Some(v) => format!("with the speed controller (v_c = {v:.4} m/s)"),
            None => "open loop".to_owned(),
        };
        Self {
            title: format!("{} at {}, {mode}", capitalised(what), gait_label(params)),
            what: what.to_owned(),
            report: report.clone(),
            tol,
        }
    }
}

/// One component of the apex state vs stride.
struct Track {
    caption: &'static str,
    y_label: &'static str,
    symbol: &'static str,
    unit: &'static str,
    /// (stride, value): the lead-in at strides −K … 0, then 1, 2, …
    points: Vec<(f64, f64)>,
    start: f64,
    target: Option<f64>,
    commanded: Option<f64>,
    annotate: bool,
}

impl Figure for RecoveryFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let font = font_size(root.dim_in_pixel().1, 2);
        let root = root.titled(&self.title, (FAMILY, title_size(root, &self.title)))?;
        let r = &self.report;
        let series =
            |lead: fn(&crate::analysis::perturb::LeadApex) -> f64,
             after: fn(&crate::analysis::perturb::ApexRecord) -> f64| {
                r.lead_in
                    .iter()
                    .map(|a| (-(a.before as f64), lead(a)))
                    .chain(r.apexes.iter().map(|a| (a.stride as f64, after(a))))
                    .collect::<Vec<_>>()
            };
        let tracks = [
            Track {
                caption: "apex forward speed",
                y_label: "apex forward speed ẋ [m/s]",
                symbol: "ẋ",
                unit: "m/s",
                points: series(|a| a.speed, |a| a.speed),
                start: r.start.0,
                target: r.target.map(|t| t.0),
                commanded: r.commanded_speed,
                annotate: true,
            },
            Track {
                caption: "apex height above the floor in force",
                y_label: "apex height h [m]",
                symbol: "h",
                unit: "m",
                points: series(|a| a.apex_height, |a| a.apex_height),
                start: r.start.1,
                target: r.target.map(|t| t.1),
                commanded: None,
                annotate: false,
            },
        ];
        let k = r.lead_in.first().map_or(0, |a| a.before) as f64;
        let last = r.apexes.last().map_or(0, |a| a.stride);
        let end = match &r.outcome {
            Outcome::Failed(f) => last.max(f.stride),
            _ => last,
        }
        .max(5) as f64;
        let pad = (0.02 * (end + k)).max(0.5);
        let areas = root.split_evenly((2, 1));
        for (t, area) in tracks.iter().zip(areas.iter()) {
            self.draw_track(t, area, (-k - pad, end + pad), font)?;
        }
        Ok(())
    }
}

impl RecoveryFigure {
    fn draw_track<DB: DrawingBackend>(
        &self,
        t: &Track,
        area: &DrawingArea<DB, Shift>,
        (x0, x1): (f64, f64),
        font: u32,
    ) -> Result<(), PlotError> {
        let r = &self.report;
        let tol = self.tol;
        let mut ys: Vec<f64> = t.points.iter().map(|p| p.1).collect();
        ys.push(t.start);
        if let Some(v) = t.target {
            ys.extend([v - tol, v + tol]);
        }
        ys.extend(t.commanded);
        let (y0, y1) = data_range(ys.into_iter());
        let mut chart = chart_builder(area, t.caption, font)
            .y_label_area_size(font * 5)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("stride n after the perturbation (apex at its end; n ≤ 0: unperturbed)")
            .y_desc(t.y_label)
            .x_labels(((x1 - x0) as usize + 1).min(12))
            .x_label_formatter(&stride_tick)
            .label_style((FAMILY, font))
            .axis_desc_style((FAMILY, font + 1))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let box_legend = |c: RGBColor, alpha: f64| {
            move |(x, y): (i32, i32)| {
                Rectangle::new([(x, y - 6), (x + 19, y + 6)], c.mix(alpha).filled())
            }
        };
        let dashed_legend = |c: RGBColor, w: u32| {
            move |(x, y): (i32, i32)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], c.stroke_width(w))
                    + PathElement::new(vec![(12, 0), (19, 0)], c.stroke_width(w))
            }
        };
        let line_legend = |c: RGBColor, w: u32| {
            move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 19, y)], c.stroke_width(w))
        };
        let dash = (font / 2 + 2, font / 3 + 2);
        // The perturbed stride: from apex 0 to apex 1.
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, y0), (1.0, y1)],
                STEP.mix(0.3).filled(),
            )))?
            .label(format!("perturbed stride 1: {}", self.what))
            .legend(box_legend(STEP, 0.5));
        chart.draw_series(
            [0.0, 1.0].map(|x| PathElement::new(vec![(x, y0), (x, y1)], STEP.stroke_width(1))),
        )?;
        let failed = matches!(r.outcome, Outcome::Failed(_));
        if let Some(v) = t.target.filter(|_| !failed) {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(0.0, v - tol), (x1, v + tol)],
                    BAND.mix(0.25).filled(),
                )))?
                .label(format!("recovery band ±{} {}", tol_label(tol), t.unit))
                .legend(box_legend(BAND, 0.4));
        }
        if let Some(v) = t.commanded {
            chart
                .draw_series(LineSeries::new(
                    [(x0, v), (x1, v)],
                    COMMAND.mix(0.6).stroke_width(6),
                ))?
                .label(format!("commanded speed v_c = {v:.4} {}", t.unit))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 19, y)], COMMAND.mix(0.6).stroke_width(6))
                });
        }
        let same = t
            .target
            .is_some_and(|v| (v - t.start).abs() <= 1e-9 * t.start.abs().max(1.0));
        let fixed = |from: f64, to: f64, v: f64, c: RGBColor| {
            DashedLineSeries::new([(from, v), (to, v)], dash.0, dash.1, c.stroke_width(2))
        };
        match t.target {
            Some(v) if !same => {
                chart
                    .draw_series(fixed(x0, 0.0, t.start, GREY))?
                    .label(format!(
                        "fixed point before: {}* = {:.4} {}",
                        t.symbol, t.start, t.unit
                    ))
                    .legend(dashed_legend(GREY, 2));
                chart
                    .draw_series(fixed(0.0, x1, v, BLACK))?
                    .label(format!(
                        "fixed point after (target): {}* = {v:.4} {}",
                        t.symbol, t.unit
                    ))
                    .legend(dashed_legend(BLACK, 2));
            }
            _ => {
                let label = if t.target.is_none() {
                    format!(
                        "fixed point before: {}* = {:.4} {} (none after)",
                        t.symbol, t.start, t.unit
                    )
                } else {
                    format!("fixed point {}* = {:.4} {}", t.symbol, t.start, t.unit)
                };
                chart
                    .draw_series(fixed(x0, x1, t.start, BLACK))?
                    .label(label)
                    .legend(dashed_legend(BLACK, 2));
            }
        }
        let c = color(0);
        let marker = (font / 5).max(2) as i32;
        chart.draw_series(LineSeries::new(t.points.iter().copied(), c.stroke_width(2)))?;
        chart
            .draw_series(t.points.iter().map(|&p| Circle::new(p, marker, c.filled())))?
            .label(format!("apex {} of stride n", t.symbol))
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (19, 0)], c.stroke_width(2))
                    + Circle::new((10, 0), 4, c.filled())
            });
        match &r.outcome {
            Outcome::Recovered { strides } => {
                let n = *strides as f64;
                chart
                    .draw_series(DashedLineSeries::new(
                        [(n, y0), (n, y1)],
                        dash.0,
                        dash.1,
                        BAND.stroke_width(3),
                    ))?
                    .label(format!(
                        "recovered from stride {strides} on (confirmed over {CONFIRM_STRIDES})"
                    ))
                    .legend(dashed_legend(BAND, 3));
            }
            Outcome::Failed(f) => {
                let n = f.stride as f64;
                chart
                    .draw_series(LineSeries::new([(n, y0), (n, y1)], FAIL.stroke_width(3)))?
                    .label(format!(
                        "failed in stride {}: {}",
                        f.stride,
                        f.message.split(':').next().unwrap_or("failed")
                    ))
                    .legend(line_legend(FAIL, 3));
                let y = t.points.last().map_or(0.5 * (y0 + y1), |p| p.1);
                chart.draw_series(std::iter::once(Cross::new(
                    (n, y),
                    font as i32 / 2 + 3,
                    FAIL.stroke_width(3),
                )))?;
            }
            Outcome::NotRecovered { strides, deviation } => {
                chart
                    .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())?
                    .label(format!(
                        "not recovered after {strides} strides (last |Δ|max = {deviation:.1e})"
                    ))
                    .legend(move |(x, y)| Cross::new((x + 10, y), 5, FAIL.stroke_width(2)));
            }
        }
        if t.annotate {
            let style = (FAMILY, font).into_font().color(&STEP);
            chart.draw_series(std::iter::once(
                EmptyElement::at((1.0, y1)) + Text::new(format!("← {}", self.what), (4, 4), style),
            ))?;
        }
        let pts = fractions(&t.points, (x0, x1), (y0, y1));
        chart
            .configure_series_labels()
            .position(quiet_corner(&[pts]))
            .label_font((FAMILY, font))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}
