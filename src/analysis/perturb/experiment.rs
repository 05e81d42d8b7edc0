//! The settings of a perturbation experiment: the unperturbed gait, what is done to it
//! ([`Perturbation`]: a ground step, a push at a [`PushPhase`], a parameter step) and when, the
//! recovery tolerance; and why an experiment cannot be run at all ([`PerturbError`]).

use crate::analysis::AnalysisError;
use crate::analysis::regulation::RegulationError;
use crate::math::Vec2;
use crate::model::running::RunningParams;
use crate::sim::SimError;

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
