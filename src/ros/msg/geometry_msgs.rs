//! `geometry_msgs`: points, vectors, poses, twists, wrenches and transforms.

use super::big_array;
use super::std_msgs::Header;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// A row-major 6×6 covariance over (x, y, z, rot x, rot y, rot z).
pub type Covariance = [f64; 36];

/// `geometry_msgs/msg/Point`: a position (m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}
ros_message!(Point, "geometry_msgs", "Point", defs::GEOMETRY_MSGS_POINT);

/// `geometry_msgs/msg/Vector3`: a free vector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}
ros_message!(
    Vector3,
    "geometry_msgs",
    "Vector3",
    defs::GEOMETRY_MSGS_VECTOR3
);

/// `geometry_msgs/msg/Quaternion`: an orientation; the default is the identity (w = 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}
ros_message!(
    Quaternion,
    "geometry_msgs",
    "Quaternion",
    defs::GEOMETRY_MSGS_QUATERNION
);

impl Default for Quaternion {
    /// The identity, as the `.msg` defaults (`w 1`).
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// `geometry_msgs/msg/Pose`: position and orientation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}
ros_message!(Pose, "geometry_msgs", "Pose", defs::GEOMETRY_MSGS_POSE);

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// Pose.
    pub pose: Pose,
    /// Row-major 6×6 covariance.
    #[serde(with = "big_array")]
    pub covariance: Covariance,
}
ros_message!(
    PoseWithCovariance,
    "geometry_msgs",
    "PoseWithCovariance",
    defs::GEOMETRY_MSGS_POSE_WITH_COVARIANCE
);

impl Default for PoseWithCovariance {
    fn default() -> Self {
        PoseWithCovariance {
            pose: Pose::default(),
            covariance: [0.0; 36],
        }
    }
}

/// `geometry_msgs/msg/Twist`: linear (m/s) and angular (rad/s) velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity (m/s).
    pub linear: Vector3,
    /// Angular velocity (rad/s).
    pub angular: Vector3,
}
ros_message!(Twist, "geometry_msgs", "Twist", defs::GEOMETRY_MSGS_TWIST);

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// Twist.
    pub twist: Twist,
    /// Row-major 6×6 covariance.
    #[serde(with = "big_array")]
    pub covariance: Covariance,
}
ros_message!(
    TwistWithCovariance,
    "geometry_msgs",
    "TwistWithCovariance",
    defs::GEOMETRY_MSGS_TWIST_WITH_COVARIANCE
);

impl Default for TwistWithCovariance {
    fn default() -> Self {
        TwistWithCovariance {
            twist: Twist::default(),
            covariance: [0.0; 36],
        }
    }
}

/// `geometry_msgs/msg/Wrench`: force (N) and torque (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force (N).
    pub force: Vector3,
    /// Torque (N·m).
    pub torque: Vector3,
}
ros_message!(
    Wrench,
    "geometry_msgs",
    "Wrench",
    defs::GEOMETRY_MSGS_WRENCH
);

/// `geometry_msgs/msg/WrenchStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WrenchStamped {
    /// Stamp and frame.
    pub header: Header,
    /// Wrench.
    pub wrench: Wrench,
}
ros_message!(
    WrenchStamped,
    "geometry_msgs",
    "WrenchStamped",
    defs::GEOMETRY_MSGS_WRENCH_STAMPED
);

/// `geometry_msgs/msg/Transform`: translation (m) and rotation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation (m).
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}
ros_message!(
    Transform,
    "geometry_msgs",
    "Transform",
    defs::GEOMETRY_MSGS_TRANSFORM
);

/// `geometry_msgs/msg/TransformStamped`: the pose of `child_frame_id` in `header.frame_id`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Stamp and parent frame.
    pub header: Header,
    /// Child frame.
    pub child_frame_id: String,
    /// Transform from the parent to the child frame.
    pub transform: Transform,
}
ros_message!(
    TransformStamped,
    "geometry_msgs",
    "TransformStamped",
    defs::GEOMETRY_MSGS_TRANSFORM_STAMPED
);
