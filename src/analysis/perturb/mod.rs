//! Perturbation experiments on the limit cycle: a ground step, a push, or a parameter step
//! after K unperturbed strides, then strides to recover to the fixed point z* = (ẋ*, h*) of the
//! apex map (§V), or the failure. Optionally with the stride-to-stride speed controller
//! ([`SpeedController`], §V-B), which sets δ at every apex.
//!
//! The files, each importing only those before it: `experiment` (the settings, what is done to
//! the gait, why an experiment cannot run), `failure` (how a perturbed gait fails), `report`
//! (the apexes recorded and the outcome), `push` (an impulse at a phase of the stride),
//! `recovery` (one experiment, run until the recovery is confirmed or the gait fails), `sweep`
//! (the largest ground step survived).
//!
//! [`SpeedController`]: crate::analysis::regulation::SpeedController

mod experiment;
mod failure;
mod push;
mod recovery;
mod report;
mod sweep;

pub use self::experiment::{Experiment, PerturbError, Perturbation, PushPhase};
pub use self::failure::{Failure, FailureKind};
pub use self::recovery::run;
pub use self::report::{ApexRecord, CONFIRM_STRIDES, LeadApex, Outcome, Report};
pub use self::sweep::{StepLimit, StepRun, StepSweep, largest_step, sweep_runs};
