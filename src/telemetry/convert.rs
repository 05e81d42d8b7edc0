//! Samples and events to messages, as the node publishes them and the bag records them: the
//! model's sagittal plane (x, y) is the world's x–z (REP-103: x forward, z up).

use crate::ros::msg::builtin_interfaces::Time;
use crate::ros::msg::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistWithCovariance, Vector3, Wrench, WrenchStamped,
};
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::std_msgs::Header;
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::{EventRecord, TickRecord};
use crate::sim::{EventKind, Phase};

/// Child frame of `com_odom` and `/tf`.
pub const COM_FRAME: &str = "com";

fn point(x: f64, z: f64) -> Point {
    Point { x, y: 0.0, z }
}
fn vector(x: f64, z: f64) -> Vector3 {
    Vector3 { x, y: 0.0, z }
}
/// `v` if finite, else 0 (fields that are undefined before the first apex).
pub fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// The messages of one tick (`leg_force`, `com_odom`, `gait_state`), all stamped t_k; `None`
/// if any number is not finite. The sagittal plane (x, y) of the model is the world's x–z.
pub fn tick_messages(
    r: &TickRecord,
    stamp: Time,
    frame: &str,
) -> Option<(WrenchStamped, Odometry, GaitState)> {
    let s = &r.sample;
    let numbers = [
        s.x[0],
        s.x[1],
        s.x[2],
        s.x[3],
        s.foot.x,
        s.foot.y,
        s.leg_length,
        s.compression,
        s.compression_rate,
        s.force.x,
        s.force.y,
        s.stiffness,
        s.damping,
        s.rest_length,
        s.amplitude,
        s.energy_regulation,
        r.commanded_speed,
        r.params.mass,
        r.params.stiffness,
        r.params.vbla_mu,
        r.params.gravity,
        r.robot_amplitude,
    ];
    if numbers.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let header = Header {
        stamp,
        frame_id: frame.to_string(),
    };
    let wrench = WrenchStamped {
        header: header.clone(),
        wrench: Wrench {
            force: vector(s.force.x, s.force.y),
            torque: Vector3::default(),
        },
    };
    let odom = Odometry {
        header: header.clone(),
        child_frame_id: COM_FRAME.into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: point(s.x[0], s.x[2]),
                orientation: Quaternion::default(),
            },
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: vector(s.x[1], s.x[3]),
                angular: Vector3::default(),
            },
            covariance: [0.0; 36],
        },
    };
    let state = GaitState {
        header,
        phase: match s.phase {
            Phase::Flight => GaitState::PHASE_FLIGHT,
            Phase::Stance => GaitState::PHASE_STANCE,
        },
        stride_index: s.stride,
        com_position: point(s.x[0], s.x[2]),
        com_velocity: vector(s.x[1], s.x[3]),
        foot_position: point(s.foot.x, s.foot.y),
        leg_length: s.leg_length,
        compression: s.compression,
        compression_rate: s.compression_rate,
        force: vector(s.force.x, s.force.y),
        rest_length: s.rest_length,
        stiffness: s.stiffness,
        damping: s.damping,
        amplitude: s.amplitude,
        energy_regulation: s.energy_regulation,
        damping_coefficient: r.params.mass * r.params.omega() * r.params.energy_regulation,
        vbla_mu: r.params.vbla_mu,
        gravity: r.params.gravity,
        commanded_speed: r.commanded_speed,
        last_apex_speed: finite_or_zero(s.last_apex_speed),
        robot_amplitude: r.robot_amplitude,
    };
    Some((wrench, odom, state))
}

/// The `/tf` message of one tick: `frame` → [`COM_FRAME`] at the centre of mass.
pub fn tf_message(r: &TickRecord, header: &Header) -> TFMessage {
    TFMessage {
        transforms: vec![TransformStamped {
            header: header.clone(),
            child_frame_id: COM_FRAME.into(),
            transform: Transform {
                translation: vector(r.sample.x[0], r.sample.x[2]),
                rotation: Quaternion::default(),
            },
        }],
    }
}

/// The message of one event (touchdown, liftoff, apex, fall), stamped with its exact time;
/// non-finite numbers become 0; `None` for the monitor events that the node does not publish.
pub fn event_message(e: &EventRecord, stamp: Time, frame: &str) -> Option<GaitEvent> {
    let ev = &e.event;
    let kind = match ev.kind {
        _ if e.resync.is_some() => GaitEvent::RESYNC,
        EventKind::Touchdown => GaitEvent::TOUCHDOWN,
        EventKind::Liftoff => GaitEvent::LIFTOFF,
        EventKind::Apex => GaitEvent::APEX,
        EventKind::Fall => GaitEvent::FALL,
        _ => return None,
    };
    let f = finite_or_zero;
    Some(GaitEvent {
        header: Header {
            stamp,
            frame_id: frame.to_string(),
        },
        kind,
        stride_index: ev.stride,
        com_position: point(f(ev.x[0]), f(ev.x[2])),
        com_velocity: vector(f(ev.x[1]), f(ev.x[3])),
        foot_position: point(f(ev.foot.x), f(ev.foot.y)),
        touchdown_angle: f(ev.touchdown_angle),
        position_correction: e.resync.map_or_else(Vector3::default, |c| {
            vector(f(c.position.x), f(c.position.y))
        }),
        velocity_correction: e.resync.map_or_else(Vector3::default, |c| {
            vector(f(c.velocity.x), f(c.velocity.y))
        }),
    })
}
