//! Perturbation experiments on the limit cycle: a ground step, a push, or a parameter step
//! after K unperturbed strides, then strides to recover to the fixed point z* = (ẋ*, h*) of the
//! apex map (§V), or the failure. Optionally with the stride-to-stride speed controller
//! ([`SpeedController`], §V-B), which sets δ at every apex.

use crate::analysis::regulation::{RegulationError, SpeedController};
use crate::analysis::{AnalysisError, fixed_point};
use crate::integrate::Tolerance;
use crate::math::Vec2;
use crate::model::running::RunningParams;
use crate::sim::{EventKind, RunningSim, SimError};

/// Why an experiment could not be run at all.
#[derive(Debug, thiserror::Error)]
pub enum PerturbError {
    /// Invalid settings.
    #[error("{0}")]
    Invalid(String),
    /// The unperturbed gait has no limit cycle.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// The speed controller has no gait at the fixed-point speed.
    #[error("the speed controller cannot run this gait: {0}")]
    Controller(#[from] RegulationError),
    /// The unperturbed start failed.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Consecutive apexes within tolerance that confirm a recovery.
pub const CONFIRM_STRIDES: usize = 5;

/// Where in the stride a push is applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PushPhase {
    /// At the apex (ẏ = 0).
    Apex,
    /// At the touchdown.
    Touchdown,
    /// At maximum compression (ṡ = 0).
    MidStance,
    /// At the liftoff.
    Liftoff,
}

/// What is done to the gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Perturbation {
    /// The floor moves by `height` (m; > 0 up, < 0 down) for the next touchdown.
    GroundStep {
        /// Step height (m).
        height: f64,
    },
    /// An impulse `impulse` (N·s) = m·Δv at `phase` of the stride.
    Push {
        /// Horizontal and vertical impulse (N·s).
        impulse: Vec2,
        /// When.
        phase: PushPhase,
    },
    /// New model parameters from the apex on.
    ParamStep {
        /// The parameters after the step.
        params: RunningParams,
    },
}

/// An experiment: `at_stride` unperturbed strides, the perturbation, then up to
/// `max_strides` strides.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    /// The unperturbed model.
    pub params: RunningParams,
    /// What to do.
    pub perturbation: Perturbation,
    /// Unperturbed strides K before it.
    pub at_stride: usize,
    /// Strides simulated after it.
    pub max_strides: usize,
    /// Recovery tolerance on |ẋ − ẋ*| (m/s) and |h − h*| (m).
    pub tol: f64,
    /// Use the stride-to-stride speed controller.
    pub controller: bool,
}

/// One apex after the perturbation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ApexRecord {
    /// Strides since the perturbation (1 = the perturbed stride).
    pub stride: usize,
    /// Apex time (s).
    pub t: f64,
    /// Forward speed ẋ (m/s).
    pub speed: f64,
    /// Apex height above the current floor (m).
    pub apex_height: f64,
    /// max(|ẋ − ẋ*|, |h − h*|).
    pub deviation: f64,
    /// δ used for this stride (m).
    pub amplitude: f64,
}

/// One apex before the perturbation (the unperturbed gait).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LeadApex {
    /// Strides before the perturbed stride starts (0 = the apex it starts from).
    pub before: usize,
    /// Apex time (s).
    pub t: f64,
    /// Forward speed ẋ (m/s).
    pub speed: f64,
    /// Apex height above the floor (m).
    pub apex_height: f64,
    /// δ the unperturbed gait sets at this apex (m).
    pub amplitude: f64,
}

/// How a failed run failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The centre of mass reached the floor.
    Fall,
    /// The foot can no longer reach the floor.
    NoTouchdown,
    /// The stance never ended.
    NoLiftoff,
    /// The forward speed reversed.
    BackwardRunning,
    /// The new parameters have no limit cycle, or the controller has none at the speed.
    NoLimitCycle,
    /// Another model or integrator failure.
    Model,
}

/// A failure, with the stride and a message for people.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Failure {
    /// Strides since the perturbation (1 = the perturbed stride; 0 = before it).
    pub stride: usize,
    /// Time (s; NaN if not known).
    pub t: f64,
    /// Kind.
    pub kind: FailureKind,
    /// What happened, for people.
    pub message: String,
    /// The simulator's own report.
    pub detail: String,
}

/// The result of an experiment.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Outcome {
    /// Back within tolerance from stride `strides` on (confirmed by [`CONFIRM_STRIDES`]).
    Recovered {
        /// Strides to recover.
        strides: usize,
    },
    /// Still running but not within tolerance after `strides` strides.
    NotRecovered {
        /// Strides simulated.
        strides: usize,
        /// Last deviation.
        deviation: f64,
    },
    /// The gait failed.
    Failed(Failure),
}

/// What an experiment found.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// Fixed point before the perturbation: (ẋ*, h*).
    pub start: (f64, f64),
    /// Fixed point recovery is measured against (after a parameter step, or under the
    /// controller, the one of that gait); relative to the floor in force.
    pub target: Option<(f64, f64)>,
    /// The speed the controller commands (m/s; `None`: open loop).
    pub commanded_speed: Option<f64>,
    /// The K + 1 unperturbed apexes, oldest first; the last one starts the perturbed stride.
    pub lead_in: Vec<LeadApex>,
    /// Apexes after the perturbation.
    pub apexes: Vec<ApexRecord>,
    /// The outcome.
    pub outcome: Outcome,
}

impl Report {
    /// Whether the gait ran on without failing.
    pub fn survived(&self) -> bool {
        !matches!(self.outcome, Outcome::Failed(_))
    }
}

fn failure(stride: usize, e: &SimError) -> Failure {
    let (kind, t) = match e {
        SimError::Fallen { t } => (FailureKind::Fall, *t),
        SimError::NeverTouchesDown { t, .. } => (FailureKind::NoTouchdown, *t),
        SimError::NoLiftoff { t_touchdown, .. } => (FailureKind::NoLiftoff, *t_touchdown),
        SimError::BackwardRunning { t, .. } => (FailureKind::BackwardRunning, *t),
        _ => (FailureKind::Model, f64::NAN),
    };
    let message = match kind {
        FailureKind::Fall => "fall: the centre of mass reached the floor".to_owned(),
        FailureKind::NoTouchdown => "no touchdown: the foot point is already below the floor when the descent begins (the step is higher than the foot's clearance, or the body left the stance too low)".to_owned(),
        FailureKind::NoLiftoff => "no liftoff: the stance never ended (no flight phase)".to_owned(),
        FailureKind::BackwardRunning => "backward running: the forward speed at the apex is no longer positive".to_owned(),
        FailureKind::NoLimitCycle | FailureKind::Model => "the model failed".to_owned(),
    };
    Failure {
        stride,
        t,
        kind,
        message,
        detail: e.to_string(),
    }
}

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

/// Applies the impulse at `phase` of the stride that starts at the current apex.
fn push(sim: &mut RunningSim, impulse: Vec2, phase: PushPhase) -> Result<(), SimError> {
    let dv = impulse / sim.params().mass;
    let kind = match phase {
        PushPhase::Apex => return sim.push(dv),
        PushPhase::Touchdown => EventKind::Touchdown,
        PushPhase::Liftoff => EventKind::Liftoff,
        PushPhase::MidStance => {
            // Monitor events are reported after their step: find the time on a copy, then
            // integrate exactly to it.
            let mut probe = sim.clone();
            let t = loop {
                match probe.next_event(f64::INFINITY)? {
                    Some(ev) if ev.kind == EventKind::MaxCompression => break ev.t,
                    Some(ev) if ev.kind == EventKind::Fall => {
                        return Err(SimError::Fallen { t: ev.t });
                    }
                    Some(ev) if ev.kind == EventKind::Liftoff => {
                        return Err(crate::model::ModelError::InvalidState(
                            "the stance ended without a maximum compression",
                        )
                        .into());
                    }
                    _ => {}
                }
            };
            sim.advance_to(t, &mut ())?;
            return sim.push(dv);
        }
    };
    for _ in 0..64 {
        if let Some(ev) = sim.next_event(f64::INFINITY)? {
            if ev.kind == kind {
                return sim.push(dv);
            }
            if ev.kind == EventKind::Fall {
                return Err(SimError::Fallen { t: ev.t });
            }
        }
    }
    Err(SimError::TooManyEvents { t: sim.t() })
}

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
