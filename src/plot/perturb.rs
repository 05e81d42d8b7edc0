//! Figures of the perturbation experiments (`quartic_gait perturb --figure`): apex ẋ and h vs
//! stride for one experiment, strides to recover vs step height for the step sweep.

use super::{FAMILY, Figure, PlotError, chart_builder, color, data_range, title_size};
use crate::analysis::perturb::{CONFIRM_STRIDES, Outcome, Report, StepLimit};
use crate::model::running::RunningParams;
use plotters::coord::Shift;
use plotters::element::ComposedElement;
use plotters::prelude::*;

const GREY: RGBColor = RGBColor(90, 90, 90);
const STEP: RGBColor = RGBColor(255, 127, 14);
const FAIL: RGBColor = RGBColor(214, 39, 40);
const BAND: RGBColor = RGBColor(44, 160, 44);
const COMMAND: RGBColor = RGBColor(148, 103, 189);

/// The gait for a title: "the marathon gait, ε = 5 m⁻², δ = 0.1219 m", or all its parameters.
pub fn gait_label(p: &RunningParams) -> String {
    let (eps, delta) = (p.energy_regulation, p.amplitude);
    if *p == RunningParams::marathon() {
        return format!("the marathon gait, ε = {eps} m⁻², δ = {delta} m");
    }
    let g = if p.gravity == 9.81 {
        String::new()
    } else {
        format!(", g = {} m/s²", p.gravity)
    };
    format!(
        "m = {} kg, ℓ0 = {} m, k = {} N/m, μ = {}, ε = {eps} m⁻², δ = {delta} m{g}",
        p.mass, p.leg_length, p.stiffness, p.vbla_mu
    )
}

/// A tolerance for people: 0.001 → "1e−3".
fn tol_label(tol: f64) -> String {
    format!("{tol:e}").replace("e-", "e−")
}

/// `s` with its first letter upper case.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// The legend position covering the fewest points of the polylines `lines` (each point as
/// chart fractions [0, 1]², x right, y up; segments are sampled).
fn quiet_corner(lines: &[Vec<(f64, f64)>]) -> SeriesLabelPosition {
    use SeriesLabelPosition as P;
    let (right, left, mid) = ((0.55, 1.0), (0.0, 0.45), (0.28, 0.72));
    let (top, bottom, middle) = ((0.65, 1.0), (0.0, 0.35), (0.33, 0.67));
    let boxes = [
        (P::UpperRight, right, top),
        (P::UpperLeft, left, top),
        (P::LowerRight, right, bottom),
        (P::LowerLeft, left, bottom),
        (P::UpperMiddle, mid, top),
        (P::MiddleRight, right, middle),
        (P::MiddleLeft, left, middle),
        (P::MiddleMiddle, mid, middle),
        (P::LowerMiddle, mid, bottom),
    ];
    let mut pts = Vec::new();
    for line in lines {
        pts.extend(line.first().copied());
        for w in line.windows(2) {
            let (a, b) = (w[0], w[1]);
            pts.extend((1..=16).map(|i| {
                let f = f64::from(i) / 16.0;
                (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
            }));
        }
    }
    let mut best = (usize::MAX, P::UpperRight);
    for (pos, (x0, x1), (y0, y1)) in boxes {
        let n = pts
            .iter()
            .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
            .count();
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// `pts` as fractions of the ranges.
fn fractions(pts: &[(f64, f64)], (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Vec<(f64, f64)> {
    pts.iter()
        .map(|(x, y)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0)))
        .collect()
}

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

/// A stride tick label: whole strides only.
fn stride_tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        String::new()
    }
}

/// Font size for a figure of height `h` [px] with `rows` charts above each other.
fn font_size(h: u32, rows: u32) -> u32 {
    (h / (25 * rows.max(1))).clamp(11, 22)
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
    /// Recovery tolerance on ẋ [m/s] and h [m].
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
    /// Recovery tolerance [m/s and m].
    pub tol: f64,
    /// Bisection resolution [m].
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

/// A "+" (`plus`) or "×" marker of half-size `s` [px] at `at`.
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
