//! Analysis of hybrid periodic orbits: the apex return map of the running model, the paper's
//! convergence protocol, and Newton shooting for its fixed point.

pub mod apex_map;
pub mod figure_data;
pub mod floquet;
pub mod hopper;
pub mod oscillation;
pub mod perturb;
pub mod regulation;
pub mod saltation;
pub mod slip;
pub mod slip_approx;
pub mod spatial;
pub mod stability_map;

pub use apex_map::{
    ApexMap, Convergence, LimitCycle, SHOOTING_TOLERANCE, StrideMetrics, fixed_point,
    iterate_from_touchdown,
};

use crate::sim::SimError;

/// Analysis failures, naming what went wrong.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// A stride could not be simulated.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The iterated map did not converge.
    #[error(
        "no convergence within {strides} strides (last return moved by {error:e}; raise `max_strides` or check the parameters)"
    )]
    NotConverged {
        /// Strides run.
        strides: usize,
        /// Last ‖X_k − X_{k−1}‖.
        error: f64,
    },
    /// Newton's method did not reach the residual tolerance.
    #[error(
        "Newton shooting did not converge after {iterations} iterations (‖F‖ = {residual:e}); the parameter set may have no periodic orbit"
    )]
    NewtonDidNotConverge {
        /// Iterations run.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
    },
    /// The Newton Jacobian I − DP is singular.
    #[error(
        "singular Newton step at speed {speed} m/s, apex height {height} m (a multiplier is 1: the orbit is not isolated)"
    )]
    SingularJacobian {
        /// Forward speed of the iterate (m/s).
        speed: f64,
        /// Apex height of the iterate (m).
        height: f64,
    },
    /// The stability analysis failed (grazing contact, missing crossing).
    #[error(transparent)]
    Saltation(#[from] saltation::SaltationError),
    /// No start led to a periodic orbit.
    #[error("no periodic orbit found for these parameters from any start ({0})")]
    NoPeriodicOrbit(SimError),
}
