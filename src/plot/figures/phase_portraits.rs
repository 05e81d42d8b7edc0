//! Quartic Figs. 2 and 3: the oscillator's phase portraits and the accelerated oscillator's
//! limit cycles.

use super::{BLACK, GREY, circle};
use crate::analysis::figure_data::{AcceleratedPortrait, OscillatorPortrait};
use crate::plot::{Legend, Panel, Panels, Series, Style, color};

/// Fig. 2: one panel per ε, the trajectories with the Corollary 1 bounds.
pub(super) fn oscillator(portraits: &[OscillatorPortrait]) -> Panels {
    let mut panels = Vec::new();
    for q in portraits {
        let mut series = Vec::new();
        for (i, tr) in q.trajectories.iter().enumerate() {
            let (x, v) = tr.start;
            series.push(Series::new(
                format!("from (x, dx/dτ) = ({x}, {v})"),
                tr.points.clone(),
                color(i),
                Style::Line(2),
            ));
        }
        let r = q.inner_radius;
        series.push(Series::new(
            "inner bound x² + (dx/dτ)² = δ²",
            circle(0.0, 0.0, r, r),
            BLACK,
            Style::Dashed,
        ));
        let s = q.outer_strip;
        series.push(Series::new(
            "outer bound |x| = √(7/3)·δ",
            vec![(s, -3.0), (s, 3.0)],
            GREY,
            Style::Dashed,
        ));
        series.push(Series::unlabelled(
            vec![(-s, -3.0), (-s, 3.0)],
            GREY,
            Style::Dashed,
        ));
        if let Some(a) = q.linearized_amplitude {
            series.push(Series::new(
                "linearization, A = √2·δ",
                circle(0.0, 0.0, a, a),
                color(4),
                Style::Dashed,
            ));
        }
        panels.push(Panel {
            caption: format!("ε = {}, δ = {}", q.epsilon, q.delta),
            x_label: "x (dimensionless)".into(),
            y_label: "dx/dτ (dimensionless)".into(),
            series,
            x_range: Some((-2.2, 2.2)),
            y_range: Some((-3.0, 3.0)),
            legend: Legend::LowerLeft,
        });
    }
    Panels {
        title: "Quartic oscillator, eq. (2): ẍ + ε(x⁴/δ² − x²)ẋ + x = 0, δ = 1 (Fig. 2)".into(),
        panels,
    }
}

/// Fig. 3: one panel per ε, each limit cycle with its eq. (9) circle.
pub(super) fn accelerated(portraits: &[AcceleratedPortrait]) -> Panels {
    let mut panels = Vec::new();
    for q in portraits {
        let mut series = Vec::new();
        for (i, c) in q.cycles.iter().enumerate() {
            let alpha = c.alpha;
            series.push(Series::new(
                format!("α = {alpha}: limit cycle"),
                c.cycle.clone(),
                color(i),
                Style::Line(2),
            ));
            let a = c.linearized_amplitude;
            series.push(Series::new(
                format!("α = {alpha}: eq. (9), A = {a:.3}"),
                circle(alpha, 0.0, a, a),
                color(i),
                Style::Dashed,
            ));
        }
        panels.push(Panel {
            caption: format!("ε = {}", q.epsilon),
            x_label: "x (dimensionless)".into(),
            y_label: "dx/dτ (dimensionless)".into(),
            series,
            x_range: Some((-1.1, 1.6)),
            y_range: Some((-1.2, 1.2)),
            legend: Legend::UpperRight,
        });
    }
    Panels {
        title: "Accelerated quartic oscillator, eq. (3): ẍ + ε(x⁴/δ² − x²)ẋ + x − α = 0, δ = 0.5 (Fig. 3)".into(),
        panels,
    }
}
