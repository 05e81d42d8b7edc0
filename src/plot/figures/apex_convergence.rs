//! Quartic Fig. 6: apex convergence.

use super::BLACK;
use crate::analysis::figure_data::ApexConvergence;
use crate::plot::{Legend, Panel, Panels, Series, Style, color};

/// Fig. 6: apex speed and apex height vs stride, with the fixed point.
pub(super) fn draw(c: &ApexConvergence) -> Panels {
    let p = &c.params;
    let (vs, hs) = c.fixed_point;
    let (mut speed, mut height) = (Vec::new(), Vec::new());
    for (i, run) in c.runs.iter().enumerate() {
        let (v0, h0) = run.start;
        let stride = |k: usize| k as f64;
        let sp = run.apexes.iter().enumerate().map(|(k, a)| (stride(k), a.0));
        let hp = run.apexes.iter().enumerate().map(|(k, a)| (stride(k), a.1));
        let label = format!("from ẋ = {v0:.2} m/s, h = {h0:.3} m");
        speed.push(Series::new(
            label.clone(),
            sp.collect(),
            color(i),
            Style::Line(2),
        ));
        height.push(Series::new(label, hp.collect(), color(i), Style::Line(2)));
    }
    let fixed = |y: f64| vec![(0.0, y), (c.strides as f64, y)];
    speed.push(Series::new(
        format!("fixed point ẋ* = {vs:.3} m/s"),
        fixed(vs),
        BLACK,
        Style::Dashed,
    ));
    height.push(Series::new(
        format!("fixed point h* = {hs:.4} m"),
        fixed(hs),
        BLACK,
        Style::Dashed,
    ));
    Panels {
        title: format!(
            "Apex convergence of the running model (Fig. 6): m = {} kg, ℓ0 = {} m, μ = {}, δ = {} m, ω = {:.3} 1/s, ε = {} 1/m²",
            p.mass,
            p.leg_length,
            p.vbla_mu,
            p.amplitude,
            p.omega(),
            p.energy_regulation
        ),
        panels: vec![
            Panel {
                caption: "apex forward speed".into(),
                x_label: "stride k".into(),
                y_label: "apex speed ẋ_k [m/s]".into(),
                series: speed,
                legend: Legend::UpperRight,
                ..Panel::default()
            },
            Panel {
                caption: "apex height".into(),
                x_label: "stride k".into(),
                y_label: "apex height h_k [m]".into(),
                series: height,
                legend: Legend::UpperRight,
                ..Panel::default()
            },
        ],
    }
}
