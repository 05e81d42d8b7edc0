//! Runs of an apex return map: the successful steps of Fig. 5 and whether a run is stable,
//! the edge of a stability region in one parameter, and fixed points.

use super::approx::ApproxSlipMap;
use super::numerical::NumericalSlipMap;
use super::step::{ApexReturnMap, SlipError, StepFailure, StepOutcome};
use crate::integrate::Tolerance;
use crate::model::check;
use crate::model::slip::SlipParams;

/// Fig. 5: a run with more than this many successful steps is stable.
pub const STABLE_STEPS: usize = 24;

/// The successful steps of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCount {
    /// Successful steps (apex to apex).
    pub steps: usize,
    /// Why the run stopped, or `None` when it reached `max_steps`.
    pub failure: Option<StepFailure>,
}

impl StepCount {
    /// Fig. 5: stable means more than [`STABLE_STEPS`] successful steps.
    pub fn stable(&self) -> bool {
        self.steps > STABLE_STEPS
    }
}

/// Counts the successful steps from the apex `y0` (at most `max_steps`), calling `on_apex` with
/// each new apex height (Fig. 5).
pub fn count_steps(
    map: &impl ApexReturnMap,
    y0: f64,
    max_steps: usize,
    on_apex: &mut dyn FnMut(f64),
) -> Result<StepCount, SlipError> {
    check("apex_height", y0, y0 > 0.0, "must be > 0 m")?;
    let mut y = y0;
    for steps in 0..max_steps {
        match map.step(y)? {
            StepOutcome::Apex(next) => {
                on_apex(next);
                y = next;
            }
            StepOutcome::Failed(f) => {
                return Ok(StepCount {
                    steps,
                    failure: Some(f),
                });
            }
        }
    }
    Ok(StepCount {
        steps: max_steps,
        failure: None,
    })
}

/// Whether the run of Fig. 5 from y0 = ℓ0 with speed ẋ0 is stable (more than 24 steps):
/// numerically (`approximate = false`) or with the approximate map of eq. (26).
pub fn is_stable(
    params: SlipParams,
    speed: f64,
    approximate: bool,
    tol: Tolerance,
) -> Result<bool, SlipError> {
    let y0 = params.leg_length;
    let n = STABLE_STEPS + 1;
    let c = if approximate {
        count_steps(
            &ApproxSlipMap::from_apex(params, y0, speed)?,
            y0,
            n,
            &mut |_| {},
        )?
    } else {
        count_steps(
            &NumericalSlipMap::from_apex(params, y0, speed, tol)?,
            y0,
            n,
            &mut |_| {},
        )?
    };
    Ok(c.stable())
}

/// The edge of the stability region around a stable value `inside` of one parameter, towards
/// `outside`: marches from `inside` in steps of `step` (like the parameter grid of Fig. 5) to
/// the first value that is not stable, then bisects between it and the last stable value to a
/// bracket narrower than `tol`; returns the bracket's midpoint. Marching first makes the edge
/// the one of the connected stable interval containing `inside`, not of an island beyond it.
pub fn stability_edge(
    mut stable: impl FnMut(f64) -> Result<bool, SlipError>,
    inside: f64,
    outside: f64,
    step: f64,
    tol: f64,
) -> Result<f64, SlipError> {
    let unbracketed = |inside_stable| SlipError::NotBracketed {
        inside,
        inside_stable,
        outside,
        outside_stable: true,
    };
    if !stable(inside)? {
        return Err(unbracketed(false));
    }
    let dir = (outside - inside).signum();
    let n = ((outside - inside).abs() / step.abs()).ceil();
    if !(1.0..=1e6).contains(&n) {
        return Err(unbracketed(true));
    }
    let (mut a, mut b) = (inside, None);
    for i in 1..=n as usize {
        let v = if i == n as usize {
            outside
        } else {
            inside + dir * step.abs() * i as f64
        };
        if stable(v)? {
            a = v;
        } else {
            b = Some(v);
            break;
        }
    }
    let Some(mut b) = b else {
        return Err(unbracketed(true));
    };
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let m = 0.5 * (a + b);
        if stable(m)? {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}

/// A fixed point y* = y_{i+1}(y*) of an apex map by the secant method from `guess` (m).
pub fn fixed_point(map: &impl ApexReturnMap, guess: f64) -> Result<f64, SlipError> {
    let f = |y: f64| -> Result<f64, SlipError> {
        match map.step(y)? {
            StepOutcome::Apex(next) => Ok(next - y),
            StepOutcome::Failed(_) => Err(SlipError::NoFixedPoint {
                guess,
                reason: "a step failed",
            }),
        }
    };
    let (mut y0, mut y1) = (guess, guess + 1e-4 * map.params().leg_length);
    let (mut f0, mut f1) = (f(y0)?, f(y1)?);
    for _ in 0..50 {
        if f1 == 0.0 || (y1 - y0).abs() < 1e-13 * map.params().leg_length {
            return Ok(y1);
        }
        if f1 == f0 {
            return Err(SlipError::NoFixedPoint {
                guess,
                reason: "flat secant",
            });
        }
        let y2 = y1 - f1 * (y1 - y0) / (f1 - f0);
        (y0, f0) = (y1, f1);
        y1 = y2;
        f1 = f(y1)?;
    }
    Err(SlipError::NoFixedPoint {
        guess,
        reason: "no convergence in 50 secant steps",
    })
}
