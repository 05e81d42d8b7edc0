//! Geyer et al. Fig. 4: the SLIP apex return map.

use super::{BLACK, GREY};
use crate::analysis::figure_data::SlipReturnMap;
use crate::plot::{Legend, Panel, Panels, Series, Style, color};

/// Geyer et al. Fig. 4: the maps in units of ℓ0, in full and magnified on the basin.
pub(super) fn draw(r: &SlipReturnMap) -> Panels {
    let p = &r.params;
    let (m, l0, k) = (p.mass, p.leg_length, p.stiffness);
    let (lo, hi, upper) = (r.landing_height, r.max_height, r.basin_top);
    let scaled = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter().map(|&(y, z)| (y / l0, z / l0)).collect()
    };
    let diagonal =
        |ys: &[f64]| -> Vec<(f64, f64)> { ys.iter().map(|&y| (y / l0, y / l0)).collect() };
    let stable = diagonal(&r.stable_fixed_points);
    let unstable = diagonal(&r.unstable_fixed_points);
    let webs = r.cobwebs.iter().enumerate().map(|(i, w)| {
        Series::new(
            format!("steps from y0 = {:.3} ℓ0", w.start / l0),
            scaled(&w.path),
            color(2 + i),
            Style::Line(1),
        )
    });
    let diag = Series::new(
        "y_{i+1} = y_i",
        vec![(lo / l0, lo / l0), (hi / l0, hi / l0)],
        GREY,
        Style::Dashed,
    );
    let mut full = vec![
        diag,
        Series::new(
            "approximate map, eq. (26)",
            scaled(&r.approximate),
            color(0),
            Style::Line(2),
        ),
        Series::new(
            "numerical map (DOP853)",
            scaled(&r.numerical),
            color(1),
            Style::Line(1),
        ),
    ];
    let mut zoom = full.clone();
    zoom.extend(webs);
    for s in [&mut full, &mut zoom] {
        if !stable.is_empty() {
            s.push(Series::new(
                "stable fixed point",
                stable.clone(),
                BLACK,
                Style::Open,
            ));
        }
        if !unstable.is_empty() {
            s.push(Series::new(
                "unstable fixed point",
                unstable.clone(),
                BLACK,
                Style::Filled,
            ));
        }
    }
    let z1 = (lo + 1.6 * (upper - lo)) / l0;
    let (angle, e_tilde, k_tilde) = (
        r.angle_deg,
        r.dimensionless_energy,
        r.dimensionless_stiffness,
    );
    Panels {
        title: format!(
            "SLIP apex return map (Geyer et al. 2005, Fig. 4): α0 = {angle}°, Ẽs = {e_tilde}, k̃ = {k_tilde} (k = {k:.0} N/m, m = {m} kg, ℓ0 = {l0} m)"
        ),
        panels: vec![
            Panel {
                caption: format!("landing height ℓ0·sin α0 = {lo:.3} m to E_s/(m·g) = {hi:.3} m"),
                x_label: "apex height y_i / ℓ0".into(),
                y_label: "next apex height y_{i+1} / ℓ0".into(),
                series: full,
                x_range: Some((lo / l0, hi / l0)),
                y_range: Some((lo / l0, hi / l0)),
                legend: Legend::UpperLeft,
            },
            Panel {
                caption: "magnified: the basin of the stable fixed point".into(),
                x_label: "apex height y_i / ℓ0".into(),
                y_label: "next apex height y_{i+1} / ℓ0".into(),
                series: zoom,
                x_range: Some((lo / l0, z1)),
                y_range: Some((lo / l0, z1)),
                legend: Legend::UpperLeft,
            },
        ],
    }
}
