//! Strides to recover vs ground-step height for the step sweep, open loop and controlled.

use super::{GREY, font_size, fractions, gait_label, quiet_corner, tol_label};
use crate::analysis::perturb::{Outcome, StepLimit};
use crate::model::running::RunningParams;
use crate::plot::{FAMILY, Figure, PlotError, chart_builder, color, data_range, title_size};
use plotters::coord::Shift;
use plotters::element::ComposedElement;
use plotters::prelude::*;

/// A tick label: whole numbers without decimals, others to three decimals at most.
fn tick(v: &f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// One control mode of a step sweep.
#[derive(Clone, Debug)]
pub struct SweepMode {
    /// With the speed controller.
    pub controller: bool,
    /// The step-down sweep.
    pub down: StepLimit,
    /// The step-up sweep.
    pub up: StepLimit,
}

/// Strides to recover vs ground-step height, step down < 0 < step up, with the failures and
/// the largest steps survived.
#[derive(Clone, Debug)]
pub struct SweepFigure {
    /// Title naming the gait and the sweep.
    pub title: String,
    /// Strides simulated after each step.
    pub max_strides: usize,
    /// Recovery tolerance (m/s and m).
    pub tol: f64,
    /// Bisection resolution (m).
    pub resolution: f64,
    /// Open loop and / or with the controller.
    pub modes: Vec<SweepMode>,
}

impl SweepFigure {
    /// The figure of the sweeps `modes` on the gait `params`.
    pub fn new(
        params: &RunningParams,
        at_stride: usize,
        max_strides: usize,
        tol: f64,
        resolution: f64,
        modes: Vec<SweepMode>,
    ) -> Self {
        Self {
            title: format!(
                "Ground steps at {}: strides to recover (K = {at_stride}, ≤ {max_strides} strides)",
                gait_label(params),
            ),
            max_strides,
            tol,
            resolution,
            modes,
        }
    }
}

/// Two strokes at a point, in pixels from it.
type Strokes<C, DB> = ComposedElement<C, DB, PathElement<(i32, i32)>, PathElement<(i32, i32)>>;

/// A "+" (`plus`) or "×" marker of half-size `s` (px) at `at`.
fn mark<C, DB: DrawingBackend>(at: C, plus: bool, s: i32, style: ShapeStyle) -> Strokes<C, DB> {
    let [a, b, p, q] = if plus {
        [(-s, 0), (s, 0), (0, -s), (0, s)]
    } else {
        [(-s, -s), (s, s), (-s, s), (s, -s)]
    };
    EmptyElement::at(at) + PathElement::new(vec![a, b], style) + PathElement::new(vec![p, q], style)
}

impl Figure for SweepFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let font = font_size(root.dim_in_pixel().1, 1);
        let root = root.titled(&self.title, (FAMILY, title_size(root, &self.title)))?;
        let cm = |m: f64| 100.0 * m;
        // (signed height [cm], outcome) per mode.
        let runs: Vec<Vec<(f64, &Outcome)>> = self
            .modes
            .iter()
            .map(|m| {
                m.down
                    .runs
                    .iter()
                    .map(|r| (-cm(r.height), &r.outcome))
                    .chain(m.up.runs.iter().map(|r| (cm(r.height), &r.outcome)))
                    .collect()
            })
            .collect();
        let max_n = self.max_strides as f64;
        let top = runs
            .iter()
            .flatten()
            .filter_map(|(_, o)| match o {
                Outcome::Recovered { strides } => Some(*strides as f64),
                Outcome::NotRecovered { .. } => Some(max_n),
                Outcome::Failed(_) => None,
            })
            .fold(0.0, f64::max);
        let top = if top > 0.0 { top } else { max_n };
        let (y0, y1) = (-0.06 * top, 1.08 * top);
        let limits = self
            .modes
            .iter()
            .flat_map(|m| [-cm(m.down.largest_survived), cm(m.up.largest_survived)]);
        let (x0, x1) = data_range(
            runs.iter()
                .flatten()
                .map(|r| r.0)
                .chain(limits)
                .chain([0.0]),
        );
        let caption = format!(
            "grid, then bisection of the first failure to {} cm; failures at 0",
            cm(self.resolution)
        );
        let mut chart = chart_builder(&root, caption, font).build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("ground step height [cm] (< 0: step down, > 0: step up)")
            .y_desc(format!(
                "strides to recover to ±{} of the fixed point",
                tol_label(self.tol)
            ))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FAMILY, font))
            .axis_desc_style((FAMILY, font + 1))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, y0), (0.0, y1)],
            GREY.stroke_width(1),
        )))?;
        let marker = (font / 4).max(3) as i32;
        let dash = (font / 2 + 2, font / 3 + 2);
        let mut shown: Vec<Vec<(f64, f64)>> = Vec::new();
        for (i, (m, runs)) in self.modes.iter().zip(&runs).enumerate() {
            let c = color(i);
            let name = if m.controller {
                "controller"
            } else {
                "open loop"
            };
            let mut ok: Vec<(f64, f64)> = runs
                .iter()
                .filter_map(|(x, o)| match o {
                    Outcome::Recovered { strides } => Some((*x, *strides as f64)),
                    _ => None,
                })
                .collect();
            ok.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Step down and step up as separate lines.
            for down in [true, false] {
                let side = ok.iter().copied().filter(|p| (p.0 < 0.0) == down);
                chart.draw_series(LineSeries::new(side, c.stroke_width(2)))?;
            }
            let anno = chart.draw_series(ok.iter().map(|&p| Circle::new(p, marker, c.filled())))?;
            if !ok.is_empty() {
                anno.label(format!("{name}: strides to recover"))
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (19, 0)], c.stroke_width(2))
                            + Circle::new((10, 0), 4, c.filled())
                    });
            }
            let late: Vec<(f64, f64)> = runs
                .iter()
                .filter(|(_, o)| matches!(o, Outcome::NotRecovered { .. }))
                .map(|(x, _)| (*x, max_n))
                .collect();
            if !late.is_empty() {
                chart
                    .draw_series(
                        late.iter()
                            .map(|&p| TriangleMarker::new(p, marker + 2, c.stroke_width(2))),
                    )?
                    .label(format!(
                        "{name}: not recovered in {} strides",
                        self.max_strides
                    ))
                    .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, c.stroke_width(2)));
            }
            let failed: Vec<(f64, f64)> = runs
                .iter()
                .filter(|(_, o)| matches!(o, Outcome::Failed(_)))
                .map(|(x, _)| (*x, 0.0))
                .collect();
            if !failed.is_empty() {
                // Open loop "×", controller "+": both show where they coincide.
                let (plus, style, s) = (m.controller, c.stroke_width(3), marker + 3);
                chart
                    .draw_series(failed.iter().map(|&p| mark(p, plus, s, style)))?
                    .label(format!("{name}: failed"))
                    .legend(move |(x, y)| mark((x + 10, y), plus, 6, style));
            }
            let limit = |l: &StepLimit, sign: f64| {
                let v = cm(l.largest_survived);
                let s = format!("{v:.2} cm {}", if sign < 0.0 { "down" } else { "up" });
                (
                    sign * v,
                    if l.first_failure.is_none() {
                        format!("≥ {s}")
                    } else {
                        s
                    },
                )
            };
            let (xd, ld) = limit(&m.down, -1.0);
            let (xu, lu) = limit(&m.up, 1.0);
            // Different dash lengths, so equal limits of two modes both show.
            let (d0, d1) = if i == 0 {
                dash
            } else {
                (dash.1, dash.0 + dash.1)
            };
            let anno = chart.draw_series([xd, xu].into_iter().flat_map(|x| {
                DashedLineSeries::new([(x, y0), (x, y1)], d0, d1, c.stroke_width(2))
            }))?;
            anno.label(format!("{name}: largest step survived, {ld}, {lu}"))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (7, 0)], c.stroke_width(2))
                        + PathElement::new(vec![(12, 0), (19, 0)], c.stroke_width(2))
                });
            let frac = |p: &[(f64, f64)]| fractions(p, (x0, x1), (y0, y1));
            for down in [true, false] {
                let side: Vec<_> = ok.iter().copied().filter(|p| (p.0 < 0.0) == down).collect();
                shown.push(frac(&side));
            }
            shown.extend(late.iter().chain(&failed).map(|p| frac(&[*p])));
        }
        chart
            .configure_series_labels()
            .position(quiet_corner(&shown))
            .label_font((FAMILY, font))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}
