//! `quartic_gait`: our messages [`GaitState`] and [`GaitEvent`] (see `msg/*.msg`).

use super::geometry_msgs::{Point, Vector3};
use super::std_msgs::Header;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `quartic_gait/msg/GaitState`: the model state, published every tick. SI units, world frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaitState {
    /// Simulation time; frame_id = world frame.
    pub header: Header,
    /// [`Self::PHASE_FLIGHT`] or [`Self::PHASE_STANCE`].
    pub phase: u8,
    /// Stride number (incremented at each touchdown).
    pub stride_index: u64,
    /// Centre-of-mass position (m).
    pub com_position: Point,
    /// Centre-of-mass velocity (m/s).
    pub com_velocity: Vector3,
    /// VBLA foot point in flight, fixed contact point in stance (m).
    pub foot_position: Point,
    /// Leg length ℓ = |com − foot| (m).
    pub leg_length: f64,
    /// Compression s = ℓ0 − ℓ (m).
    pub compression: f64,
    /// Compression rate ṡ (m/s).
    pub compression_rate: f64,
    /// Leg force on the centre of mass (N).
    pub force: Vector3,
    /// Rest length ℓ0 (m).
    pub rest_length: f64,
    /// Stiffness m·ω² (N/m).
    pub stiffness: f64,
    /// Instantaneous damping m·ω·ε·(s⁴/δ² − s²) (N·s/m), eq. (15) of the quartic paper.
    pub damping: f64,
    /// Amplitude δ (m).
    pub amplitude: f64,
    /// Energy regulation ε (1/m²).
    pub energy_regulation: f64,
    /// Damping coefficient c = m·ω·ε (N·s/m³): `damping` = c·(s⁴/δ² − s²).
    pub damping_coefficient: f64,
    /// VBLA parameter μ, eq. (13).
    pub vbla_mu: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
    /// Commanded forward speed (m/s).
    pub commanded_speed: f64,
    /// Forward speed at the last apex (m/s).
    pub last_apex_speed: f64,
    /// δ for the robot's coming stance (m): the speed regulator's δ at the robot's last measured
    /// apex with feedback on, else `amplitude`.
    pub robot_amplitude: f64,
    /// The template's base heading ψ (rad, unwrapped): velocity direction minus side-slip.
    pub heading: f64,
    /// Commanded yaw rate as followed (rad/s).
    pub yaw_rate: f64,
    /// Commanded side-slip β (rad).
    pub side_slip: f64,
    /// Steering offset φ of the template's leg placement (rad).
    pub steering_offset: f64,
    /// Steering offset for the robot's coming stance (rad).
    pub robot_steering_offset: f64,
    /// Leg placement direction (unit, from the centre of mass towards the foot).
    pub leg_direction: Vector3,
}
ros_message!(
    GaitState,
    "quartic_gait",
    "GaitState",
    defs::QUARTIC_GAIT_GAIT_STATE
);

impl GaitState {
    /// Phase: flight.
    pub const PHASE_FLIGHT: u8 = 0;
    /// Phase: stance.
    pub const PHASE_STANCE: u8 = 1;

    /// The reference force rebuilt from the impedance fields alone:
    /// (stiffness·s + damping·ṡ)·û with û = (com − foot)/leg_length (N).
    /// `None` if `leg_length` is not positive and finite.
    pub fn impedance_force(&self) -> Option<Vector3> {
        let l = self.leg_length;
        if !(l.is_finite() && l > 0.0) {
            return None;
        }
        let magnitude = self.stiffness * self.compression + self.damping * self.compression_rate;
        let c = self.com_position;
        let f = self.foot_position;
        Some(Vector3 {
            x: magnitude * (c.x - f.x) / l,
            y: magnitude * (c.y - f.y) / l,
            z: magnitude * (c.z - f.z) / l,
        })
    }
}

/// `quartic_gait/msg/GaitEvent`: touchdown, liftoff, apex or fall, at its located time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaitEvent {
    /// Exact event time; frame_id = world frame.
    pub header: Header,
    /// [`Self::TOUCHDOWN`], [`Self::LIFTOFF`], [`Self::APEX`], [`Self::FALL`] or
    /// [`Self::RESYNC`].
    pub kind: u8,
    /// Stride number of this event.
    pub stride_index: u64,
    /// Centre-of-mass position (m).
    pub com_position: Point,
    /// Centre-of-mass velocity (m/s).
    pub com_velocity: Vector3,
    /// Foot point (m).
    pub foot_position: Point,
    /// Leg angle to the horizontal at this stride's touchdown (rad).
    pub touchdown_angle: f64,
    /// RESYNC: measured minus template centre-of-mass position (m); zero otherwise.
    pub position_correction: Vector3,
    /// RESYNC: measured minus template centre-of-mass velocity (m/s); zero otherwise.
    pub velocity_correction: Vector3,
    /// Direction of the horizontal velocity at the event (rad).
    pub heading: f64,
    /// Steering offset φ of this stride's leg placement (rad).
    pub steering_offset: f64,
}
ros_message!(
    GaitEvent,
    "quartic_gait",
    "GaitEvent",
    defs::QUARTIC_GAIT_GAIT_EVENT
);

impl GaitEvent {
    /// Kind: touchdown.
    pub const TOUCHDOWN: u8 = 0;
    /// Kind: liftoff.
    pub const LIFTOFF: u8 = 1;
    /// Kind: apex.
    pub const APEX: u8 = 2;
    /// Kind: fall.
    pub const FALL: u8 = 3;
    /// Kind: the template was re-initialised from the robot's measured apex.
    pub const RESYNC: u8 = 4;
}
