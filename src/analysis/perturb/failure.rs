//! How a perturbed gait fails: the [`FailureKind`], the [`Failure`] record, and the kind each
//! simulator error stands for.

use crate::sim::SimError;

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

/// The failure a simulator error stands for, at `stride` strides after the perturbation.
pub(super) fn failure(stride: usize, e: &SimError) -> Failure {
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
