//! What an experiment records: the unperturbed apexes before it ([`LeadApex`]), the apexes
//! after it ([`ApexRecord`]), and the [`Outcome`] (recovered, not recovered, failed), gathered in
//! a [`Report`].

use super::failure::Failure;

/// Consecutive apexes within tolerance that confirm a recovery.
pub const CONFIRM_STRIDES: usize = 5;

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
