//! The steering map of the 3-D template (`quartic_gait steering-map --figure`): the yaw rate and
//! the heading change per stride of the steady turning gaits against the steering offset φ, one
//! curve per speed, each ending at its limit (filled marker).

use super::{Legend, Panel, Panels, Series, Style, color};
use crate::analysis::spatial::SteeringCurve;

/// Two panels: yaw rate ψ̇ (rad/s) and heading change per stride Δψ (deg) against φ (deg).
pub fn steering_map(curves: &[SteeringCurve], friction: f64) -> Panels {
    let (mut rate, mut turn) = (Vec::new(), Vec::new());
    for (i, c) in curves.iter().enumerate() {
        let label = format!(
            "{} m/s (ψ̇_max = {:.3} rad/s, r_min = {:.1} m)",
            c.speed, c.limit.gait.yaw_rate, c.limit.gait.radius
        );
        let deg = |g: &crate::analysis::spatial::TurningGait| g.steering.to_degrees();
        let a = c.gaits.iter().map(|g| (deg(g), g.yaw_rate)).collect();
        let b = c
            .gaits
            .iter()
            .map(|g| (deg(g), g.heading_change.to_degrees()))
            .collect();
        let l = &c.limit.gait;
        rate.push(Series::new(label.clone(), a, color(i), Style::Line(2)));
        rate.push(Series::unlabelled(
            vec![(deg(l), l.yaw_rate)],
            color(i),
            Style::Filled,
        ));
        turn.push(Series::new(label, b, color(i), Style::Line(2)));
        turn.push(Series::unlabelled(
            vec![(deg(l), l.heading_change.to_degrees())],
            color(i),
            Style::Filled,
        ));
    }
    Panels {
        title: format!(
            "Steering map of the 3-D template: steady turning gaits at fixed speed (δ regulated); limit ● = last stable turn (friction cone μ_f = {friction})"
        ),
        panels: vec![
            Panel {
                caption: "yaw rate of the steady turn".into(),
                x_label: "steering offset φ [deg]".into(),
                y_label: "yaw rate ψ̇ [rad/s]".into(),
                series: rate,
                legend: Legend::UpperLeft,
                ..Panel::default()
            },
            Panel {
                caption: "heading change per stride".into(),
                x_label: "steering offset φ [deg]".into(),
                y_label: "Δψ per stride [deg]".into(),
                series: turn,
                legend: Legend::UpperLeft,
                ..Panel::default()
            },
        ],
    }
}
