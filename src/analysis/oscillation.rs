//! Limit cycles of the one-dimensional oscillators, eqs. (2)–(3), found on the section of maxima.

use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince54, IntegrateError, Tolerance,
};
use crate::math::Vector;
use crate::model::Guard;
use crate::model::oscillator::{MaximumGuard, MinimumGuard, QuarticOscillator};

/// Steps allowed between two extrema before giving up (the orbit stopped oscillating).
const MAX_STEPS_PER_HALF_CYCLE: usize = 1_000_000;

/// A converged one-dimensional limit cycle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Oscillation {
    /// Largest x on the cycle.
    pub x_max: f64,
    /// Smallest x on the cycle.
    pub x_min: f64,
    /// Half the peak-to-peak excursion, (x_max − x_min)/2.
    pub amplitude: f64,
    /// Period between successive maxima (in τ for eqs. 2–3).
    pub period: f64,
    /// Smallest x² + ẋ² seen on the last cycle, measured about the origin (Corollary 1).
    pub min_radius: f64,
    /// Cycles run.
    pub cycles: usize,
}

/// Runs eq. (3) from `x0` until successive maxima agree to `tol`, at most `max_cycles` cycles.
pub fn limit_cycle(
    osc: &QuarticOscillator,
    x0: Vector<2>,
    tol: f64,
    max_cycles: usize,
) -> Result<Oscillation, IntegrateError> {
    let mut ig = DormandPrince54::<2>::new(Tolerance {
        rtol: 1e-12,
        atol: 1e-13,
    });
    ig.init(osc, 0.0, x0);
    let mut last_max: Option<(f64, f64)> = None;
    let mut out = Oscillation {
        x_max: f64::NAN,
        x_min: f64::NAN,
        amplitude: f64::NAN,
        period: f64::NAN,
        min_radius: f64::INFINITY,
        cycles: 0,
    };
    for cycle in 0..max_cycles {
        // From one maximum to the next: pass a minimum first.
        let mut radius = f64::INFINITY;
        let mut x_min = f64::NAN;
        for guard in [&MinimumGuard as &dyn Guard<2>, &MaximumGuard] {
            let mut found = false;
            for _ in 0..MAX_STEPS_PER_HALF_CYCLE {
                let t0 = ig.t();
                let before = *ig.x();
                let r = integrate::advance(&mut ig, osc, &[guard], f64::INFINITY, 1)?;
                // Sample the radius on the step (for the inner bound of Corollary 1).
                for k in 0..=8 {
                    let t = t0 + (ig.t() - t0) * k as f64 / 8.0;
                    let x = if k == 0 { before } else { ig.interpolate(t) };
                    radius = radius.min(x.norm());
                }
                if let Advance::Event(c) = r {
                    ig.init(osc, c.t, c.x);
                    if guard.direction() == MinimumGuard.direction() {
                        x_min = c.x[0];
                    } else if let Some((t_prev, x_prev)) = last_max {
                        out = Oscillation {
                            x_max: c.x[0],
                            x_min,
                            amplitude: 0.5 * (c.x[0] - x_min),
                            period: c.t - t_prev,
                            min_radius: radius,
                            cycles: cycle + 1,
                        };
                        if (c.x[0] - x_prev).abs() < tol {
                            return Ok(out);
                        }
                        last_max = Some((c.t, c.x[0]));
                    } else {
                        last_max = Some((c.t, c.x[0]));
                    }
                    found = true;
                    break;
                }
            }
            if !found {
                return Err(IntegrateError::MaxSteps {
                    steps: MAX_STEPS_PER_HALF_CYCLE,
                    t: ig.t(),
                });
            }
        }
    }
    Ok(out)
}
