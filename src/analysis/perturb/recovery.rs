//! One experiment run: K unperturbed strides, the perturbation, then strides until the apex
//! stays within tolerance of the target fixed point for [`CONFIRM_STRIDES`] strides (the
//! recovery) or the gait fails.

use super::experiment::{Experiment, PerturbError, Perturbation};
use super::failure::{Failure, FailureKind, failure};
use super::push::push;
use super::report::{ApexRecord, CONFIRM_STRIDES, LeadApex, Outcome, Report};
use crate::analysis::fixed_point;
use crate::analysis::regulation::SpeedController;
use crate::integrate::Tolerance;
use crate::sim::{RunningSim, SimError};

/// The apex the simulator is at, `before` strides before the perturbed stride.
fn lead_apex(sim: &RunningSim, before: usize, amplitude: f64) -> LeadApex {
    let a = sim.apex_state();
    LeadApex {
        before,
        t: a.t,
        speed: a.speed(),
        apex_height: a.height(),
        amplitude,
    }
}

/// The controller's δ for the stride that starts at the current apex.
fn control(sim: &mut RunningSim, ctl: &Option<SpeedController>) -> Result<f64, SimError> {
    let Some(c) = ctl else {
        return Ok(sim.params().amplitude);
    };
    let a = sim.apex_state();
    let delta = c.amplitude(a.speed(), a.height());
    let p = c.gait().params.with_amplitude(delta)?;
    sim.set_params_in_flight(p)?;
    Ok(delta)
}

/// Runs the experiment. Errors only if the unperturbed gait has no limit cycle (or the input
/// is invalid); failures of the perturbed gait are in the [`Outcome`].
pub fn run(e: &Experiment) -> Result<Report, PerturbError> {
    if !(e.tol.is_finite() && e.tol > 0.0) {
        return Err(PerturbError::Invalid(format!(
            "the recovery tolerance must be a finite number > 0, got {}",
            e.tol
        )));
    }
    if e.max_strides == 0 {
        return Err(PerturbError::Invalid(
            "at least one stride must follow the perturbation (raise `max_strides`)".into(),
        ));
    }
    let lc = fixed_point(e.params, None)?;
    let start = (lc.fixed_point[1], lc.apex_height);
    let mut ctl = if e.controller {
        Some(SpeedController::new(&e.params, start.0)?)
    } else {
        None
    };
    let mut target = match &ctl {
        Some(c) => Some((c.gait().cycle.fixed_point[1], c.gait().cycle.apex_height)),
        None => Some(start),
    };
    let mut sim = RunningSim::at_apex(e.params, 0.0, start.0, start.1, Tolerance::DEFAULT)?;
    let mut report = Report {
        start,
        target,
        commanded_speed: ctl.as_ref().map(SpeedController::commanded),
        lead_in: Vec::with_capacity(e.at_stride + 1),
        apexes: Vec::new(),
        outcome: Outcome::NotRecovered {
            strides: 0,
            deviation: f64::NAN,
        },
    };
    let fail = |report: &mut Report, f: Failure| {
        report.outcome = Outcome::Failed(f);
    };
    // K unperturbed strides.
    for k in 0..e.at_stride {
        let stride = control(&mut sim, &ctl).and_then(|d| {
            report.lead_in.push(lead_apex(&sim, e.at_stride - k, d));
            sim.next_apex(&mut ()).map(|_| ())
        });
        if let Err(err) = stride {
            fail(&mut report, failure(0, &err));
            return Ok(report);
        }
    }
    let mut delta = match control(&mut sim, &ctl) {
        Ok(d) => d,
        Err(err) => {
            fail(&mut report, failure(0, &err));
            return Ok(report);
        }
    };
    report.lead_in.push(lead_apex(&sim, 0, delta));
    // The perturbation, at apex K or later in stride K + 1.
    let applied: Result<(), SimError> = match e.perturbation {
        Perturbation::GroundStep { height } => sim.set_floor(sim.floor() + height),
        Perturbation::ParamStep { params } => {
            let guess = Some(start);
            target = fixed_point(params, guess)
                .ok()
                .map(|lc| (lc.fixed_point[1], lc.apex_height));
            if e.controller {
                match SpeedController::new(&params, start.0) {
                    Ok(c) => {
                        target = Some((c.gait().cycle.fixed_point[1], c.gait().cycle.apex_height));
                        ctl = Some(c);
                    }
                    Err(err) => {
                        fail(
                            &mut report,
                            Failure {
                                stride: 1,
                                t: sim.t(),
                                kind: FailureKind::NoLimitCycle,
                                message: format!(
                                    "the speed controller has no gait at {:.4} m/s with the new parameters",
                                    start.0
                                ),
                                detail: err.to_string(),
                            },
                        );
                        return Ok(report);
                    }
                }
                control(&mut sim, &ctl).map(|d| delta = d)
            } else {
                delta = params.amplitude;
                sim.set_params_in_flight(params)
            }
        }
        Perturbation::Push { impulse, phase } => push(&mut sim, impulse, phase),
    };
    report.target = target;
    if let Err(err) = applied {
        fail(&mut report, failure(1, &err));
        return Ok(report);
    }
    let mut streak = 0usize;
    for n in 1..=e.max_strides {
        if n > 1 {
            delta = match control(&mut sim, &ctl) {
                Ok(d) => d,
                Err(err) => {
                    fail(&mut report, failure(n, &err));
                    return Ok(report);
                }
            };
        }
        let apex = match sim.next_apex(&mut ()) {
            Ok(a) => a,
            Err(err) => {
                fail(&mut report, failure(n, &err));
                return Ok(report);
            }
        };
        let deviation = match target {
            Some((v, h)) => (apex.speed() - v).abs().max((apex.height() - h).abs()),
            None => f64::NAN,
        };
        report.apexes.push(ApexRecord {
            stride: n,
            t: apex.t,
            speed: apex.speed(),
            apex_height: apex.height(),
            deviation,
            amplitude: delta,
        });
        streak = if deviation <= e.tol { streak + 1 } else { 0 };
        if streak >= CONFIRM_STRIDES {
            report.outcome = Outcome::Recovered {
                strides: n + 1 - streak,
            };
            return Ok(report);
        }
    }
    if target.is_none() {
        fail(
            &mut report,
            Failure {
                stride: e.max_strides,
                t: sim.t(),
                kind: FailureKind::NoLimitCycle,
                message: "the new parameters have no limit cycle near the old one (check them with `quartic_gait limit-cycle`)".into(),
                detail: String::new(),
            },
        );
        return Ok(report);
    }
    report.outcome = match (streak, report.apexes.last()) {
        (s, Some(_)) if s > 0 => Outcome::Recovered {
            strides: e.max_strides + 1 - s,
        },
        (_, last) => Outcome::NotRecovered {
            strides: e.max_strides,
            deviation: last.map_or(f64::NAN, |a| a.deviation),
        },
    };
    Ok(report)
}
