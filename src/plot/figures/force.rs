//! Quartic Fig. 8: leg force loops.

use crate::analysis::figure_data::ForceLoops;
use crate::plot::{Legend, Panel, Panels, Series, Style, color};

/// Fig. 8: force vs time (ms) and vs compression (cm), one curve per ε.
pub(super) fn draw(f: &ForceLoops) -> Panels {
    let base = &f.base;
    let (mut ft, mut fx) = (Vec::new(), Vec::new());
    let mut f_top: f64 = 0.0;
    for (i, l) in f.loops.iter().enumerate() {
        let label = format!(
            "ε = {} 1/m² (T* = {:.0} ms, f_max = {:.0} N)",
            l.energy_regulation,
            l.period * 1e3,
            l.peak_force
        );
        f_top = f_top.max(l.peak_force);
        let a = l.force_time.iter().map(|&(t, f)| (t * 1e3, f)).collect();
        let b = l
            .force_compression
            .iter()
            .map(|&(x, f)| (x * 100.0, f))
            .collect();
        ft.push(Series::new(label.clone(), a, color(i), Style::Line(2)));
        fx.push(Series::new(label, b, color(i), Style::Line(2)));
    }
    Panels {
        title: format!(
            "Leg force on the limit cycle, marathon gait (Fig. 8): m = {} kg, ℓ0 = {} m, k = {} N/m, δ = {} m, μ = {}",
            base.mass, base.leg_length, base.stiffness, base.amplitude, base.vbla_mu
        ),
        panels: vec![
            Panel {
                caption: "force vs time in stance".into(),
                x_label: "time since touchdown [ms]".into(),
                y_label: "leg force ‖f‖ [N]".into(),
                series: ft,
                y_range: Some((-0.02 * f_top, 1.4 * f_top)),
                legend: Legend::UpperRight,
                ..Panel::default()
            },
            Panel {
                caption: "force vs compression (work loops)".into(),
                x_label: "leg compression Δℓ [cm]".into(),
                y_label: "leg force ‖f‖ [N]".into(),
                series: fx,
                y_range: Some((-0.02 * f_top, 1.4 * f_top)),
                legend: Legend::UpperLeft,
                ..Panel::default()
            },
        ],
    }
}
