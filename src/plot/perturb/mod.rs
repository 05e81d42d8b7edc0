//! Figures of the perturbation experiments (`quartic_gait perturb --figure`), one file each:
//! apex ẋ and h vs stride for one experiment (`recovery`), strides to recover vs step height
//! for the step sweep (`sweep`). Here what both use: the gait and tolerance labels, the font
//! size and the placement of the legend.

use crate::model::running::RunningParams;
use plotters::prelude::*;

mod recovery;
mod sweep;

pub use recovery::RecoveryFigure;
pub use sweep::{SweepFigure, SweepMode};

const GREY: RGBColor = RGBColor(90, 90, 90);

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
pub(super) fn tol_label(tol: f64) -> String {
    format!("{tol:e}").replace("e-", "e−")
}

/// The legend position covering the fewest points of the polylines `lines` (each point as
/// chart fractions [0, 1]², x right, y up; segments are sampled).
pub(super) fn quiet_corner(lines: &[Vec<(f64, f64)>]) -> SeriesLabelPosition {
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
pub(super) fn fractions(
    pts: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<(f64, f64)> {
    pts.iter()
        .map(|(x, y)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0)))
        .collect()
}

/// Font size for a figure of height `h` (px) with `rows` charts above each other.
pub(super) fn font_size(h: u32, rows: u32) -> u32 {
    (h / (25 * rows.max(1))).clamp(11, 22)
}
