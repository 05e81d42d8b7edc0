//! Command checks, done on the I/O side so that a bad value never reaches the model.

use super::feedback::FeedbackSettings;
use crate::analysis::regulation::SpeedController;
use crate::analysis::spatial::HeadingController;
use crate::analysis::{AnalysisError, fixed_point};
use crate::model::ModelError;
use crate::model::running::RunningParams;

/// Commanded forward-speed limits (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedLimits {
    /// Lowest accepted speed (m/s).
    pub min_speed: f64,
    /// Highest accepted speed (m/s).
    pub max_speed: f64,
}

/// Why a command was rejected.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Rejection {
    /// NaN or infinite.
    #[error("value {0} is not finite")]
    NotFinite(f64),
    /// Below zero.
    #[error("value {0} is negative")]
    Negative(f64),
    /// Outside the configured speed range.
    #[error("speed {value} m/s is outside [min_speed, max_speed] = [{min}, {max}] m/s")]
    OutOfRange {
        /// The value.
        value: f64,
        /// `min_speed`.
        min: f64,
        /// `max_speed`.
        max: f64,
    },
    /// The amplitude does not give a gait with flight.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Checks a commanded speed (`cmd_vel.linear.x`, m/s).
pub fn check_speed(value: f64, limits: SpeedLimits) -> Result<f64, Rejection> {
    if !value.is_finite() {
        return Err(Rejection::NotFinite(value));
    }
    if value < 0.0 {
        return Err(Rejection::Negative(value));
    }
    if value < limits.min_speed || value > limits.max_speed {
        return Err(Rejection::OutOfRange {
            value,
            min: limits.min_speed,
            max: limits.max_speed,
        });
    }
    Ok(value)
}

/// Checks a commanded amplitude δ (`cmd_amplitude`, m): finite, positive, α < δ < ℓ0
/// (eq. (11); δ ≤ α has no flight). Returns the parameters with the new δ.
pub fn check_amplitude(value: f64, params: &RunningParams) -> Result<RunningParams, Rejection> {
    if !value.is_finite() {
        return Err(Rejection::NotFinite(value));
    }
    if value < 0.0 {
        return Err(Rejection::Negative(value));
    }
    Ok(params.with_amplitude(value)?)
}

/// What the loop should run: the parameters (applied at the next apex), the commanded speed and,
/// when speed regulation is on, the stride-to-stride controller.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// Model parameters (with regulation on: the feed-forward gait's, δ = δ(v_c)).
    pub params: RunningParams,
    /// Commanded forward speed (m/s): the `cmd_vel` target with regulation on, else the speed of
    /// the limit cycle of `params` (what the fixed δ runs at).
    pub commanded_speed: f64,
    /// Speed regulation: at each apex the loop sets δ for the coming stride to
    /// `controller.amplitude(speed, height)` (a few flops, no allocation). `None`: δ stays at
    /// `params.amplitude`. Built off the loop (`SpeedController::new`, tens of ms).
    pub controller: Option<SpeedController>,
    /// What the loop does with the robot's measured state.
    pub feedback: FeedbackSettings,
    /// The commanded turn and the heading law that follows it.
    pub steering: TurnCommand,
}

/// The commanded turn (`cmd_vel.angular.z`, and the side-slip of `linear.y`) and the
/// stride-to-stride heading controller that follows it.
#[derive(Clone, Copy, Debug, Default)]
pub struct TurnCommand {
    /// Commanded yaw rate ψ̇ (rad/s), within the steering map's limit.
    pub yaw_rate: f64,
    /// Commanded side-slip β = atan2(`linear.y`, `linear.x`) (rad): the template travels along
    /// its base heading plus β.
    pub side_slip: f64,
    /// The heading controller for the commanded speed, built off the loop
    /// ([`HeadingController::new`], from the steering map); at each apex the loop asks it for
    /// the steering offset of the coming stance (a table scan, no allocation). `None`: pure
    /// VBLA, the heading left neutral (`planar`, or before the worker has built it).
    pub controller: Option<HeadingController>,
}

impl Target {
    /// A fixed-δ target (no speed regulation).
    pub fn fixed(params: RunningParams, commanded_speed: f64) -> Self {
        Self {
            params,
            commanded_speed,
            controller: None,
            feedback: FeedbackSettings::default(),
            steering: TurnCommand::default(),
        }
    }

    /// A speed-regulated target: the feed-forward parameters and the commanded speed come from
    /// the controller.
    pub fn regulated(controller: SpeedController) -> Self {
        Self {
            params: controller.gait().params,
            commanded_speed: controller.commanded(),
            controller: Some(controller),
            feedback: FeedbackSettings::default(),
            steering: TurnCommand::default(),
        }
    }
}

/// An apex state on a limit cycle, where the loop restarts after a fall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResetPoint {
    /// Parameters of the limit cycle.
    pub params: RunningParams,
    /// Apex forward speed ẋ* (m/s).
    pub speed: f64,
    /// Apex height y* (m).
    pub height: f64,
}

impl ResetPoint {
    /// The apex of the limit cycle of `params` (Newton shooting, a few ms: not on the RT thread).
    pub fn limit_cycle(params: RunningParams) -> Result<Self, AnalysisError> {
        let lc = fixed_point(params, None)?;
        Ok(Self {
            params,
            speed: lc.fixed_point[1],
            height: lc.apex_height,
        })
    }

    /// The apex of the controller's feed-forward limit cycle (already computed: no work).
    pub fn of_controller(controller: &SpeedController) -> Self {
        let g = controller.gait();
        Self {
            params: g.params,
            speed: g.cycle.fixed_point[1],
            height: g.cycle.apex_height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: SpeedLimits = SpeedLimits {
        min_speed: 0.5,
        max_speed: 8.0,
    };

    #[test]
    fn bad_speeds_are_rejected() {
        assert!(matches!(
            check_speed(f64::NAN, LIMITS),
            Err(Rejection::NotFinite(_))
        ));
        assert!(check_speed(f64::INFINITY, LIMITS).is_err());
        assert!(matches!(
            check_speed(-1.0, LIMITS),
            Err(Rejection::Negative(_))
        ));
        assert!(matches!(
            check_speed(9.0, LIMITS),
            Err(Rejection::OutOfRange { .. })
        ));
        assert_eq!(check_speed(3.0, LIMITS), Ok(3.0));
    }

    #[test]
    fn amplitude_must_exceed_alpha() {
        let p = RunningParams::marathon();
        assert!(check_amplitude(p.alpha(), &p).is_err());
        assert!(check_amplitude(f64::NAN, &p).is_err());
        assert!(check_amplitude(-0.1, &p).is_err());
        let q = check_amplitude(0.13, &p).ok();
        assert_eq!(q.map(|q| q.amplitude), Some(0.13));
    }
}
