//! What the loop hands over: the state of each tick, each gait event at its located time, and
//! why the model was reset (a fault) or restarted from the robot (a resync).

use crate::math::Vec3;
use crate::model::running::RunningParams;
use crate::sim::{SimError, SpatialEvent, SpatialSample};

/// Why the loop reset the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// The centre of mass reached the floor (a `Fall` event).
    Fell,
    /// The stance never ended (no flight).
    NoLiftoff,
    /// The flight never touched down.
    NeverTouchesDown,
    /// The forward speed at an apex was not positive.
    BackwardRunning,
    /// Too many events in one tick (grazing contact).
    TooManyEvents,
    /// The integrator failed.
    Integrate,
    /// Invalid parameters or state.
    Model,
}

impl Fault {
    pub(super) fn of(e: &SimError) -> Self {
        match e {
            SimError::Model(_) => Fault::Model,
            SimError::Integrate(_) => Fault::Integrate,
            SimError::NeverTouchesDown { .. } => Fault::NeverTouchesDown,
            SimError::NoLiftoff { .. } => Fault::NoLiftoff,
            SimError::BackwardRunning { .. } => Fault::BackwardRunning,
            SimError::Fallen { .. } => Fault::Fell,
            SimError::TooManyEvents { .. } => Fault::TooManyEvents,
        }
    }

    /// A short description for logs.
    pub fn describe(self) -> &'static str {
        match self {
            Fault::Fell => "the centre of mass reached the floor",
            Fault::NoLiftoff => "the stance did not end (no flight)",
            Fault::NeverTouchesDown => "the flight cannot touch down",
            Fault::BackwardRunning => "the apex speed was not positive",
            Fault::TooManyEvents => "too many events in one tick",
            Fault::Integrate => "the stance integration failed",
            Fault::Model => "invalid parameters or state",
        }
    }
}

/// One tick's output: the exact model state at t_k = k / rate_hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickRecord {
    /// Tick index k.
    pub k: u64,
    /// Model state at t_k (`sample.t` = t_k, seconds since the loop's origin).
    pub sample: SpatialSample,
    /// Commanded speed ‖(`linear.x`, `linear.y`)‖ (m/s).
    pub commanded_speed: f64,
    /// The steering in force: commanded yaw rate, side-slip and the template's base heading.
    pub steering: SteeringState,
    /// The model parameters of the stride in progress (δ as regulated for it).
    pub params: RunningParams,
    /// δ for the robot's coming stance (m): with live feedback under speed regulation, the δ set
    /// at the robot's last measured apex; else `params.amplitude`.
    pub robot_amplitude: f64,
    /// How late the wake-up that processed this tick was, after t_k (ns).
    pub lateness_ns: i64,
    /// Compute and hand-off time of this tick (ns).
    pub compute_ns: u64,
    /// Whether an earlier tick was processed by the same wake-up (this one was caught up).
    pub caught_up: bool,
}

/// A gait event (touchdown, liftoff, apex, fall) at its exact time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord {
    /// The event (`event.t` in seconds since the loop's origin; positions continue across
    /// resets).
    pub event: SpatialEvent,
    /// Set on the `Fall` event that a fault produced; the model was reset after it.
    pub fault: Option<Fault>,
    /// Set when the template restarted from the robot's measured apex (`event` is that apex,
    /// of kind `Apex`): measured minus template state at the resync.
    pub resync: Option<ResyncCorrection>,
}

/// Measured minus template centre of mass at a resync (world axes; z: height above the floor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResyncCorrection {
    /// Position correction (m).
    pub position: Vec3,
    /// Velocity correction (m/s).
    pub velocity: Vec3,
}

/// The template's steering at one tick: what the node publishes in `gait_state` and uses for
/// the orientation of `com_odom` and `/tf`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SteeringState {
    /// Commanded yaw rate ψ̇ (`cmd_vel.angular.z` as followed, rad/s).
    pub yaw_rate: f64,
    /// Commanded side-slip β = atan2(`linear.y`, `linear.x`) (rad): the travel direction is
    /// the base heading plus β.
    pub side_slip: f64,
    /// The template's base heading ψ = (direction of its velocity) − β (rad, unwrapped): the
    /// yaw of its base frame.
    pub heading: f64,
    /// Steering offset φ for the robot's coming stance (rad): with live feedback and a heading
    /// controller, the one chosen at the robot's last measured apex; else the template's own.
    pub robot_steering: f64,
    /// The heading controller's reference: the velocity direction ψ_ref it steers to (rad,
    /// unwrapped; NaN without a controller). Not published: the loop's own state, for tests and
    /// logs.
    pub reference: f64,
}
