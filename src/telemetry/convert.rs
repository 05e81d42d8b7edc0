//! Samples and events to messages, as the node publishes them and the bag records them, in the
//! world frame (REP-103: x forward, y left, z up). `com_odom` and `/tf` carry the template's
//! base heading as a yaw, and `com_odom`'s twist is in that child frame (nav_msgs/Odometry).

use crate::math::Vec3;
use crate::model::running::spatial::{heading, position, velocity};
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

fn point(p: &Vec3) -> Point {
    Point {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}
fn vector(v: &Vec3) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}
/// The rotation by ψ about z.
fn yaw(psi: f64) -> Quaternion {
    let (s, c) = (0.5 * psi).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}
/// `v` in a frame yawed by ψ (the world vector turned by −ψ).
fn in_yawed_frame(v: &Vec3, psi: f64) -> Vec3 {
    let (s, c) = psi.sin_cos();
    Vec3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z)
}
/// `v` if finite, else 0 (fields that are undefined before the first apex).
pub fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// The messages of one tick (`leg_force`, `com_odom`, `gait_state`), all stamped t_k; `None`
/// if any number is not finite.
pub fn tick_messages(
    r: &TickRecord,
    stamp: Time,
    frame: &str,
) -> Option<(WrenchStamped, Odometry, GaitState)> {
    let s = &r.sample;
    let st = &r.steering;
    let numbers = [
        s.x[0],
        s.x[1],
        s.x[2],
        s.x[3],
        s.x[4],
        s.x[5],
        s.foot.x,
        s.foot.y,
        s.foot.z,
        s.leg_length,
        s.compression,
        s.compression_rate,
        s.force.x,
        s.force.y,
        s.force.z,
        s.leg_direction.x,
        s.leg_direction.y,
        s.leg_direction.z,
        s.steering,
        st.heading,
        st.yaw_rate,
        st.side_slip,
        st.robot_steering,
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
    let (p, v) = (position(&s.x), velocity(&s.x));
    let wrench = WrenchStamped {
        header: header.clone(),
        wrench: Wrench {
            force: vector(&s.force),
            torque: Vector3::default(),
        },
    };
    // The rate of the velocity's direction: (v × a)_z / ‖v_h‖², a = f/m − g·ẑ (gravity has no
    // part in it); zero in flight and for a run in a vertical plane.
    let vh2 = v.x * v.x + v.y * v.y;
    let turn_rate = if vh2 > 0.0 {
        (v.x * s.force.y - v.y * s.force.x) / (r.params.mass * vh2)
    } else {
        0.0
    };
    let odom = Odometry {
        header: header.clone(),
        child_frame_id: COM_FRAME.into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: point(&p),
                orientation: yaw(st.heading),
            },
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: vector(&in_yawed_frame(&v, st.heading)),
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: turn_rate,
                },
            },
            covariance: [0.0; 36],
        },
    };
    let leg_direction = -s.leg_direction;
    let state = GaitState {
        header,
        phase: match s.phase {
            Phase::Flight => GaitState::PHASE_FLIGHT,
            Phase::Stance => GaitState::PHASE_STANCE,
        },
        stride_index: s.stride,
        com_position: point(&p),
        com_velocity: vector(&v),
        foot_position: point(&s.foot),
        leg_length: s.leg_length,
        compression: s.compression,
        compression_rate: s.compression_rate,
        force: vector(&s.force),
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
        heading: st.heading,
        yaw_rate: st.yaw_rate,
        side_slip: st.side_slip,
        steering_offset: s.steering,
        robot_steering_offset: st.robot_steering,
        leg_direction: vector(&leg_direction),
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
                translation: vector(&position(&r.sample.x)),
                rotation: yaw(r.steering.heading),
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
    let fv = |v: Vec3| Vec3::new(f(v.x), f(v.y), f(v.z));
    Some(GaitEvent {
        header: Header {
            stamp,
            frame_id: frame.to_string(),
        },
        kind,
        stride_index: ev.stride,
        com_position: point(&fv(position(&ev.x))),
        com_velocity: vector(&fv(velocity(&ev.x))),
        foot_position: point(&fv(ev.foot)),
        touchdown_angle: f(ev.touchdown_angle),
        position_correction: e
            .resync
            .map_or_else(Vector3::default, |c| vector(&fv(c.position))),
        velocity_correction: e
            .resync
            .map_or_else(Vector3::default, |c| vector(&fv(c.velocity))),
        heading: f(heading(&velocity(&ev.x))),
        steering_offset: f(ev.steering),
    })
}
