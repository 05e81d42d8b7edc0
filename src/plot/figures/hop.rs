//! Quartic Fig. 4: hop in place.

use super::{GREY, circle};
use crate::analysis::figure_data::HopOrbits;
use crate::plot::{Legend, Panel, Panels, Series, Style, color};

/// Fig. 4: the hops in the state space (compression in cm) with their linearizations.
pub(super) fn draw(h: &HopOrbits) -> Panels {
    let (omega, alpha) = (h.omega, h.alpha);
    let mut series = Vec::new();
    for (i, o) in h.orbits.iter().enumerate() {
        let delta = o.delta;
        let flight = if o.flight { "flight" } else { "no flight" };
        series.push(Series::new(
            format!("δ = {delta} m: hop model ({flight})"),
            o.points.iter().map(|&(x, v)| (x * 100.0, v)).collect(),
            color(i),
            Style::Line(2),
        ));
        let a = o.linearized_amplitude;
        series.push(Series::new(
            format!("δ = {delta} m: linearization, A = {:.1} cm", a * 100.0),
            circle(alpha * 100.0, 0.0, a * 100.0, a * omega),
            color(i),
            Style::Dashed,
        ));
    }
    series.push(Series::new(
        "x = 0 (touchdown / liftoff)",
        vec![(0.0, -2.0), (0.0, 2.0)],
        GREY,
        Style::Dashed,
    ));
    Panels {
        title: format!(
            "Hop in place, eq. (12): ω = {omega} 1/s, α = g/ω² = {:.4} m, ε = {} 1/m² (Fig. 4)",
            alpha, h.epsilon
        ),
        panels: vec![Panel {
            caption: "state space (x > 0: stance, x < 0: flight)".into(),
            x_label: "leg compression x [cm]".into(),
            y_label: "compression rate ẋ [m/s]".into(),
            series,
            x_range: None,
            y_range: None,
            legend: Legend::UpperLeft,
        }],
    }
}
