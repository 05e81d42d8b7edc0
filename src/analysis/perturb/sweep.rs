//! The step sweep: the largest ground step down or up a gait survives, found on a grid of
//! step heights and refined by bisection at the first failure.

use super::experiment::{Experiment, PerturbError, Perturbation};
use super::failure::Failure;
use super::recovery::run;
use super::report::Outcome;

/// The largest step (down if `down`) that the gait survives, scanning 0 < step ≤ `max` in
/// increments `increment` (m) until the first failure, then bisecting to `resolution`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepLimit {
    /// Largest step survived (m; 0 if even the first increment fails).
    pub largest_survived: f64,
    /// The smallest failing step found (m) and its failure (`None`: none up to `max`).
    pub first_failure: Option<(f64, Failure)>,
    /// Every run, in the order run (the grid, then the bisection).
    pub runs: Vec<StepRun>,
}

/// One run of a step sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepRun {
    /// Step height (m), > 0 (down or up as the sweep).
    pub height: f64,
    /// What happened.
    pub outcome: Outcome,
}

/// Options of [`largest_step`].
#[derive(Clone, Copy, Debug)]
pub struct StepSweep {
    /// Largest step tried (m).
    pub max: f64,
    /// Grid increment (m).
    pub increment: f64,
    /// Bisection resolution (m).
    pub resolution: f64,
}

/// Largest step down (`down`) or up survived; `tick` is called after every run.
pub fn largest_step(
    base: &Experiment,
    down: bool,
    sweep: StepSweep,
    tick: &mut dyn FnMut(),
) -> Result<StepLimit, PerturbError> {
    let sign = if down { -1.0 } else { 1.0 };
    let mut runs = Vec::new();
    let mut try_step = |h: f64| -> Result<Outcome, PerturbError> {
        let mut e = *base;
        e.perturbation = Perturbation::GroundStep { height: sign * h };
        let r = run(&e);
        tick();
        let outcome = r?.outcome;
        runs.push(StepRun {
            height: h,
            outcome: outcome.clone(),
        });
        Ok(outcome)
    };
    let steps = (sweep.max / sweep.increment).floor() as usize;
    let mut survived = 0.0;
    for i in 1..=steps {
        let h = i as f64 * sweep.increment;
        if let Outcome::Failed(f) = try_step(h)? {
            let (mut lo, mut hi, mut fail) = (survived, h, f);
            while hi - lo > sweep.resolution {
                let mid = 0.5 * (lo + hi);
                match try_step(mid)? {
                    Outcome::Failed(f) => {
                        hi = mid;
                        fail = f;
                    }
                    _ => lo = mid,
                }
            }
            return Ok(StepLimit {
                largest_survived: lo,
                first_failure: Some((hi, fail)),
                runs,
            });
        }
        survived = h;
    }
    Ok(StepLimit {
        largest_survived: survived,
        first_failure: None,
        runs,
    })
}

/// Runs of [`largest_step`] at most, for a progress bar.
pub fn sweep_runs(sweep: &StepSweep) -> u64 {
    let grid = (sweep.max / sweep.increment).floor().max(0.0) as u64;
    let bisect = (sweep.increment / sweep.resolution).log2().ceil().max(0.0) as u64;
    grid + bisect
}
