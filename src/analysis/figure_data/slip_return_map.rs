//! Geyer's approximate apex return map of the spring-mass model with its fixed points and
//! the numerical map beside it (Geyer et al. 2005, Fig. 4).

use super::FigureDataError;
use crate::analysis::slip::{ApexReturnMap, NumericalSlipMap, StepOutcome};
use crate::analysis::slip_approx::ApproxSlipMap;
use crate::integrate::Tolerance;
use crate::model::slip::SlipParams;

/// Steps of the approximate map from one apex: the cobweb y_i → y_{i+1} → …
#[derive(Clone, Debug, PartialEq)]
pub struct Cobweb {
    /// The first apex height y0 (m).
    pub start: f64,
    /// The cobweb's corners (m): (y0, y0), then (y_i, y_{i+1}) and (y_{i+1}, y_{i+1}) per step.
    pub path: Vec<(f64, f64)>,
}

/// The return maps y_i ↦ y_{i+1} (m) of Fig. 4 and what they show.
#[derive(Clone, Debug, PartialEq)]
pub struct SlipReturnMap {
    /// The model: m = 80 kg, ℓ0 = 1 m, α0 = 60°, k from k̃.
    pub params: SlipParams,
    /// The angle of attack α0 as given (deg).
    pub angle_deg: f64,
    /// Dimensionless system energy Ẽs.
    pub dimensionless_energy: f64,
    /// Dimensionless stiffness k̃.
    pub dimensionless_stiffness: f64,
    /// System energy E_s (J).
    pub energy: f64,
    /// The landing height ℓ0·sin α0 (m): the lowest apex that touches down.
    pub landing_height: f64,
    /// E_s/(m·g) (m): the highest apex the energy allows.
    pub max_height: f64,
    /// (y_i, y_{i+1}) of the approximate map, eq. (26), on 599 apexes between the two.
    pub approximate: Vec<(f64, f64)>,
    /// (y_i, y_{i+1}) of the numerical map (DOP853) on the same apexes.
    pub numerical: Vec<(f64, f64)>,
    /// Fixed points of the approximate map with slope |∂y_{i+1}/∂y_i| < 1.
    pub stable_fixed_points: Vec<f64>,
    /// The other fixed points of the approximate map.
    pub unstable_fixed_points: Vec<f64>,
    /// The top of the stable fixed point's basin: the first unstable fixed point (or 0.95·ℓ0).
    pub basin_top: f64,
    /// Eight steps from two apexes inside the basin.
    pub cobwebs: Vec<Cobweb>,
}

/// Fig. 4's parameters: α0 = 60°, Ẽs = 1.61, k̃ = 10.8, with m = 80 kg, ℓ0 = 1 m.
pub fn slip_return_map() -> Result<SlipReturnMap, FigureDataError> {
    let (m, l0, g) = (80.0, 1.0, 9.81);
    let (e_tilde, k_tilde, angle) = (1.61, 10.8, 60.0);
    let k = SlipParams::stiffness_from_dimensionless(k_tilde, m, l0, g);
    let p = SlipParams::with_degrees(m, k, l0, angle, g)?;
    let e_s = e_tilde * m * g * l0;
    let approx = ApproxSlipMap::new(p, e_s)?;
    let num = NumericalSlipMap::new(p, e_s, Tolerance::DEFAULT)?;
    let (lo, hi) = (p.touchdown_height(), e_s / (m * g));
    let n = 600;
    let ys: Vec<f64> = (1..n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let curve = |map: &dyn Fn(f64) -> Option<f64>| -> Vec<(f64, f64)> {
        ys.iter().filter_map(|&y| map(y).map(|z| (y, z))).collect()
    };
    let step_a = |y: f64| match approx.next_apex(y) {
        StepOutcome::Apex(z) => Some(z),
        StepOutcome::Failed(_) => None,
    };
    let step_n = |y: f64| match num.step(y) {
        Ok(StepOutcome::Apex(z)) => Some(z),
        _ => None,
    };
    let approximate = curve(&step_a);
    let numerical = curve(&step_n);
    // Fixed points of the approximate map: sign changes of y_{i+1} − y_i, bisected.
    let (mut stable, mut unstable) = (Vec::new(), Vec::new());
    for w in ys.windows(2) {
        let (Some(a), Some(b)) = (step_a(w[0]), step_a(w[1])) else {
            continue;
        };
        if (a - w[0]) * (b - w[1]) > 0.0 {
            continue;
        }
        let (mut l, mut r) = (w[0], w[1]);
        for _ in 0..60 {
            let c = 0.5 * (l + r);
            match (step_a(l), step_a(c)) {
                (Some(fl), Some(fc)) if (fl - l) * (fc - c) <= 0.0 => r = c,
                _ => l = c,
            }
        }
        let y = 0.5 * (l + r);
        let h = 1e-6;
        let slope = match (step_a(y + h), step_a(y - h)) {
            (Some(u), Some(d)) => (u - d) / (2.0 * h),
            _ => f64::NAN,
        };
        if slope.abs() < 1.0 {
            stable.push(y);
        } else {
            unstable.push(y);
        }
    }
    // Steps from disturbed apexes inside the basin (between the landing height and the
    // unstable fixed point).
    let upper = unstable.first().map_or(0.95 * l0, |&y| y);
    let mut cobwebs = Vec::new();
    for y0 in [lo + 0.3 * (upper - lo), lo + 0.9 * (upper - lo)] {
        let mut path = vec![(y0, y0)];
        let mut y = y0;
        for _ in 0..8 {
            let Some(z) = step_a(y) else { break };
            path.push((y, z));
            path.push((z, z));
            y = z;
        }
        cobwebs.push(Cobweb { start: y0, path });
    }
    Ok(SlipReturnMap {
        params: p,
        angle_deg: angle,
        dimensionless_energy: e_tilde,
        dimensionless_stiffness: k_tilde,
        energy: e_s,
        landing_height: lo,
        max_height: hi,
        approximate,
        numerical,
        stable_fixed_points: stable,
        unstable_fixed_points: unstable,
        basin_top: upper,
        cobwebs,
    })
}
