//! The inbound half of the telemetry path: the robot's measured odometry (`measured_odom`,
//! `nav_msgs/msg/Odometry` of its centre of mass) checked and turned into the loop's
//! [`MeasuredState`]. What fails a check never reaches the loop; the caller counts and reports
//! it ([`MeasuredRejection`]).
//!
//! Conventions: `header.frame_id` is the node's `world_frame`; `pose.pose.position` is the
//! centre of mass with z its height above the floor under the robot; `pose.pose.orientation`
//! is the child frame's (the robot's base) and `twist.twist.linear` the velocity in that child
//! frame, as nav_msgs/Odometry defines it and the node's own `com_odom` publishes it (with the
//! identity orientation the twist is in world axes); `header.stamp` is the time of the
//! measurement on the node's clock (with `use_sim_time`, the simulator's `/clock`).

use super::StampOrigin;
use crate::ros::msg::nav_msgs::Odometry;
use crate::rt::MeasuredState;
use crate::rt::feedback::STALE_AFTER;

/// Largest accepted speed component (m/s): faster than any runner, slower than a sensor glitch.
pub const MAX_SPEED: f64 = 20.0;
/// Largest accepted height above the floor, in leg lengths.
pub const MAX_HEIGHT_LEGS: f64 = 3.0;
/// Largest accepted |x|, |y| (m).
pub const MAX_POSITION: f64 = 1.0e6;
/// Largest accepted deviation of the orientation quaternion's norm from 1.
pub const ORIENTATION_TOLERANCE: f64 = 1e-3;

/// Why a measured odometry message was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeasuredRejection {
    /// A position, velocity or stamp that is NaN or infinite.
    #[error("non-finite value in the measured state")]
    NonFinite,
    /// `header.frame_id` is not `world_frame`.
    #[error("frame {got:?} is not the world frame {expected:?}")]
    WrongFrame {
        /// The frame received.
        got: String,
        /// `world_frame`.
        expected: String,
    },
    /// Outside the physical range.
    #[error("{what} = {value} is out of range ({range})")]
    OutOfRange {
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
        /// The accepted range.
        range: String,
    },
    /// Stamped more than `STALE_AFTER` before (or after) the node's time now.
    #[error("stamp {age_ms:.1} ms from the node's time (more than {limit_ms:.0} ms): stale")]
    Stale {
        /// Node time minus stamp (ms); negative for a stamp in the future.
        age_ms: f64,
        /// The limit (ms).
        limit_ms: f64,
    },
    /// The node's time has no origin yet (simulated time before the first `/clock`).
    #[error("no clock yet")]
    NoClock,
    /// Not later than the previous accepted measurement.
    #[error("stamp not later than the previous measurement's")]
    OutOfOrder,
}

/// The reasons as counted in `/diagnostics` (`measured_rejected_<key>`).
pub const REJECTION_KEYS: [&str; 5] = [
    "non_finite",
    "wrong_frame",
    "out_of_range",
    "stale",
    "out_of_order",
];

impl MeasuredRejection {
    /// Index of this reason in [`REJECTION_KEYS`].
    pub fn index(&self) -> usize {
        match self {
            Self::NonFinite => 0,
            Self::WrongFrame { .. } => 1,
            Self::OutOfRange { .. } => 2,
            Self::Stale { .. } | Self::NoClock => 3,
            Self::OutOfOrder => 4,
        }
    }

    /// A short key for counters (`/diagnostics`).
    pub fn key(&self) -> &'static str {
        REJECTION_KEYS[self.index()]
    }
}

/// Checks measured odometry and converts it to loop time; `now_ns` is the node's ROS time
/// now, `leg_length` ℓ0 bounds the height, `last_t` is the loop time of the previous accepted
/// measurement.
pub fn measured_state(
    m: &Odometry,
    world_frame: &str,
    origin: &StampOrigin,
    now_ns: i64,
    leg_length: f64,
    last_t: Option<f64>,
) -> Result<MeasuredState, MeasuredRejection> {
    if m.header.frame_id != world_frame {
        return Err(MeasuredRejection::WrongFrame {
            got: m.header.frame_id.chars().take(64).collect(),
            expected: world_frame.to_owned(),
        });
    }
    let p = &m.pose.pose.position;
    let q = &m.pose.pose.orientation;
    let vc = &m.twist.twist.linear;
    let numbers = [p.x, p.y, p.z, vc.x, vc.y, vc.z, q.x, q.y, q.z, q.w];
    if !numbers.iter().all(|x| x.is_finite()) {
        return Err(MeasuredRejection::NonFinite);
    }
    let range = |what, value: f64, lo: f64, hi: f64| {
        if (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(MeasuredRejection::OutOfRange {
                what,
                value,
                range: format!("[{lo}, {hi}]"),
            })
        }
    };
    // A unit quaternion, to the precision a float32 producer keeps.
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    range(
        "|orientation|",
        norm,
        1.0 - ORIENTATION_TOLERANCE,
        1.0 + ORIENTATION_TOLERANCE,
    )?;
    let rotation =
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let v = rotation * nalgebra::Vector3::new(vc.x, vc.y, vc.z);
    range("x", p.x, -MAX_POSITION, MAX_POSITION)?;
    range("y", p.y, -MAX_POSITION, MAX_POSITION)?;
    range("z", p.z, 0.0, MAX_HEIGHT_LEGS * leg_length)?;
    range("ẋ", v.x, -MAX_SPEED, MAX_SPEED)?;
    range("ẏ", v.y, -MAX_SPEED, MAX_SPEED)?;
    range("ż", v.z, -MAX_SPEED, MAX_SPEED)?;
    let origin_ns = origin.origin_ns().ok_or(MeasuredRejection::NoClock)?;
    let stamp_ns = m.header.stamp.as_nanos();
    let age_ms = (now_ns as f64 - stamp_ns as f64) / 1e6;
    if age_ms.abs() > STALE_AFTER * 1e3 {
        return Err(MeasuredRejection::Stale {
            age_ms,
            limit_ms: STALE_AFTER * 1e3,
        });
    }
    let t = (stamp_ns - origin_ns) as f64 / 1e9;
    if last_t.is_some_and(|l| t <= l) {
        return Err(MeasuredRejection::OutOfOrder);
    }
    Ok(MeasuredState {
        t,
        x: p.x,
        y: p.y,
        xdot: v.x,
        ydot: v.y,
        z: p.z,
        zdot: v.z,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::msg::builtin_interfaces::Time;

    fn odom(frame: &str, t_ns: i64, x: f64, z: f64, vx: f64, vz: f64) -> Odometry {
        let mut m = Odometry::default();
        m.pose.pose.orientation.w = 1.0;
        m.header.frame_id = frame.into();
        m.header.stamp = Time::from_nanos(t_ns).unwrap();
        m.pose.pose.position.x = x;
        m.pose.pose.position.z = z;
        m.twist.twist.linear.x = vx;
        m.twist.twist.linear.z = vz;
        m
    }

    #[test]
    fn good_odometry_becomes_a_loop_time_state() {
        let origin = StampOrigin::Fixed(1_000_000_000);
        let m = odom("odom", 3_500_000_000, 12.0, 0.9, 5.4, -0.3);
        let s = measured_state(&m, "odom", &origin, 3_510_000_000, 1.0, None).unwrap();
        assert_eq!((s.t, s.x, s.z, s.xdot, s.zdot), (2.5, 12.0, 0.9, 5.4, -0.3));
        assert_eq!((s.y, s.ydot), (0.0, 0.0));
    }

    #[test]
    fn the_twist_is_turned_from_the_child_frame_into_the_world() {
        // A base yawed by +90°: its forward velocity is the world's +y.
        let origin = StampOrigin::Fixed(0);
        let mut m = odom("odom", 1_000_000_000, 1.0, 0.9, 5.0, -0.2);
        let h = std::f64::consts::FRAC_PI_4;
        m.pose.pose.orientation.z = h.sin();
        m.pose.pose.orientation.w = h.cos();
        m.pose.pose.position.y = -3.0;
        let s = measured_state(&m, "odom", &origin, 1_000_000_000, 1.0, None).unwrap();
        assert!(
            s.xdot.abs() < 1e-12 && (s.ydot - 5.0).abs() < 1e-12,
            "{s:?}"
        );
        assert!((s.zdot + 0.2).abs() < 1e-12 && s.y == -3.0);
        // Not a rotation: refused.
        m.pose.pose.orientation.w = 0.0;
        m.pose.pose.orientation.z = 0.0;
        let r = measured_state(&m, "odom", &origin, 1_000_000_000, 1.0, None);
        assert_eq!(r.err().map(|e| e.key()), Some("out_of_range"));
    }

    #[test]
    fn bad_odometry_is_refused_with_its_reason() {
        let origin = StampOrigin::Fixed(0);
        let now = 2_000_000_000;
        let check = |m: &Odometry, last| measured_state(m, "odom", &origin, now, 1.0, last);
        let key = |r: Result<MeasuredState, MeasuredRejection>| r.err().map(|e| e.key());
        assert_eq!(
            key(check(&odom("odom", now, f64::NAN, 0.9, 5.0, 0.0), None)),
            Some("non_finite")
        );
        assert_eq!(
            key(check(
                &odom("odom", now, 0.0, 0.9, f64::INFINITY, 0.0),
                None
            )),
            Some("non_finite")
        );
        assert_eq!(
            key(check(&odom("map", now, 0.0, 0.9, 5.0, 0.0), None)),
            Some("wrong_frame")
        );
        assert_eq!(
            key(check(&odom("odom", now, 0.0, 4.0, 5.0, 0.0), None)),
            Some("out_of_range")
        );
        assert_eq!(
            key(check(&odom("odom", now, 0.0, -0.1, 5.0, 0.0), None)),
            Some("out_of_range")
        );
        assert_eq!(
            key(check(&odom("odom", now, 0.0, 0.9, 50.0, 0.0), None)),
            Some("out_of_range")
        );
        assert_eq!(
            key(check(
                &odom("odom", now - 60_000_000, 0.0, 0.9, 5.0, 0.0),
                None
            )),
            Some("stale")
        );
        assert_eq!(
            key(check(
                &odom("odom", now + 60_000_000, 0.0, 0.9, 5.0, 0.0),
                None
            )),
            Some("stale")
        );
        assert_eq!(
            key(check(&odom("odom", now, 0.0, 0.9, 5.0, 0.0), Some(2.0))),
            Some("out_of_order")
        );
        assert!(check(&odom("odom", now, 0.0, 0.9, 5.0, 0.0), Some(1.999)).is_ok());
        let (_, feed) = crate::rt::SimClock::new();
        let sim = StampOrigin::Sim(feed);
        let r = measured_state(
            &odom("odom", now, 0.0, 0.9, 5.0, 0.0),
            "odom",
            &sim,
            now,
            1.0,
            None,
        );
        assert_eq!(key(r), Some("stale"));
    }
}
