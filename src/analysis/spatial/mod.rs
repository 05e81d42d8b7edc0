//! Analysis of the 3-D running template ([`crate::model::running::spatial`]): the Floquet
//! multipliers of its apex return map with the sensitivities to the amplitude δ and the steering
//! offset φ ([`floquet`]), the steering map of its steady turning gaits and their limit under
//! the friction cone ([`steering`]), and the stride-to-stride heading controller built on that
//! map ([`heading`]).

pub mod floquet;
pub mod heading;
pub mod steering;

pub use floquet::{SpatialApexStability, placement_jacobian, spatial_apex_stability};
pub use heading::{HeadingController, SteeringCommand};
pub use steering::{
    FRICTION_COEFFICIENT, LimitReason, SteeringCurve, SteeringLimit, TurningGait,
    friction_required, steering_curve, steering_limit, turning_gait,
};

use crate::analysis::AnalysisError;
use crate::analysis::regulation::RegulationError;
use crate::sim::SimError;

/// Why a turn cannot be analysed or steered.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SteeringError {
    /// The speed is not a finite positive number.
    #[error("speed must be a finite positive number, got {0} m/s")]
    InvalidSpeed(f64),
    /// The steering offset is not finite (or negative where φ ≥ 0 is asked for).
    #[error("steering offset must be finite (and ≥ 0 in a steering map), got {0} rad")]
    InvalidSteering(f64),
    /// The friction coefficient is not a finite positive number.
    #[error("friction coefficient must be a finite positive number, got {0}")]
    InvalidFriction(f64),
    /// The held heading or its time is not finite.
    #[error("heading {heading} rad at t = {t} s: both must be finite")]
    InvalidHeading {
        /// Heading (rad).
        heading: f64,
        /// Time (s).
        t: f64,
    },
    /// The commanded yaw rate is not finite.
    #[error("commanded yaw rate must be finite, got {0} rad/s")]
    InvalidYawRate(f64),
    /// A steering map needs at least two points (φ = 0 and the limit).
    #[error("a steering map needs at least 2 points, got {0}")]
    TooFewPoints(usize),
    /// A slew limit of the heading controller that is not positive.
    #[error(
        "heading controller limits must be > 0: max_steering_step {max_step} rad, max_yaw_acceleration {max_yaw_acceleration} rad/s²"
    )]
    InvalidLimits {
        /// Largest φ change per stride (rad).
        max_step: f64,
        /// Largest yaw acceleration of the reference (rad/s²).
        max_yaw_acceleration: f64,
    },
    /// A controller gain outside (0, 1].
    #[error("heading gain must be in (0, 1], got {0}")]
    InvalidGain(f64),
    /// Newton's method found no steady turning gait.
    #[error(
        "no steady turning gait at {speed} m/s with steering offset {steering} rad (beyond the steering map's limit)"
    )]
    NoTurningGait {
        /// Speed (m/s).
        speed: f64,
        /// Steering offset φ (rad).
        steering: f64,
    },
    /// Even the straight gait needs more friction than the cone allows.
    #[error(
        "the straight gait at {speed} m/s already needs friction {required:.3} > μ_f = {friction} (its leg is inclined beyond atan μ_f at touchdown or liftoff)"
    )]
    FrictionStraight {
        /// Speed (m/s).
        speed: f64,
        /// Required friction of the straight gait.
        required: f64,
        /// μ_f.
        friction: f64,
    },
    /// The speed regulation failed.
    #[error(transparent)]
    Regulation(#[from] RegulationError),
    /// An analysis step failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

impl From<SimError> for SteeringError {
    fn from(e: SimError) -> Self {
        Self::Analysis(AnalysisError::Sim(e))
    }
}
