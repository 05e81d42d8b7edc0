//! `.msg` definitions of every type in [`super::msg`].
//!
//! Ours are embedded from the package's `msg/` folder. The standard ones are the ROS 2 Jazzy
//! definitions, fields, constants, defaults and order exact; their long comments are shortened
//! (comments do not enter the type hash).

/// `quartic_gait/msg/GaitState`.
pub const QUARTIC_GAIT_GAIT_STATE: &str = include_str!("../../msg/GaitState.msg");
/// `quartic_gait/msg/GaitEvent`.
pub const QUARTIC_GAIT_GAIT_EVENT: &str = include_str!("../../msg/GaitEvent.msg");

/// `builtin_interfaces/msg/Time`.
pub const BUILTIN_INTERFACES_TIME: &str = "\
# Time indicates a specific point in time, relative to a clock's 0 point.

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
uint32 nanosec
";

/// `std_msgs/msg/Header`.
pub const STD_MSGS_HEADER: &str = "\
# Standard metadata for higher-level stamped data types.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
";

/// `std_msgs/msg/Float64`.
pub const STD_MSGS_FLOAT64: &str = "\
float64 data
";

/// `geometry_msgs/msg/Point`.
pub const GEOMETRY_MSGS_POINT: &str = "\
# This contains the position of a point in free space
float64 x
float64 y
float64 z
";

/// `geometry_msgs/msg/Vector3`.
pub const GEOMETRY_MSGS_VECTOR3: &str = "\
# This represents a vector in free space.

float64 x
float64 y
float64 z
";

/// `geometry_msgs/msg/Quaternion`.
pub const GEOMETRY_MSGS_QUATERNION: &str = "\
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

/// `geometry_msgs/msg/Pose`.
pub const GEOMETRY_MSGS_POSE: &str = "\
# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
";

/// `geometry_msgs/msg/PoseWithCovariance`.
pub const GEOMETRY_MSGS_POSE_WITH_COVARIANCE: &str = "\
# This represents a pose in free space with uncertainty.

Pose pose

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
";

/// `geometry_msgs/msg/Twist`.
pub const GEOMETRY_MSGS_TWIST: &str = "\
# This expresses velocity in free space broken into its linear and angular parts.

Vector3  linear
Vector3  angular
";

/// `geometry_msgs/msg/TwistWithCovariance`.
pub const GEOMETRY_MSGS_TWIST_WITH_COVARIANCE: &str = "\
# This expresses velocity in free space with uncertainty.

Twist twist

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
";

/// `geometry_msgs/msg/Wrench`.
pub const GEOMETRY_MSGS_WRENCH: &str = "\
# This represents force in free space, separated into its linear and angular parts.

Vector3  force
Vector3  torque
";

/// `geometry_msgs/msg/WrenchStamped`.
pub const GEOMETRY_MSGS_WRENCH_STAMPED: &str = "\
# A wrench with reference coordinate frame and timestamp
std_msgs/Header header
Wrench wrench
";

/// `geometry_msgs/msg/Transform`.
pub const GEOMETRY_MSGS_TRANSFORM: &str = "\
# This represents the transform between two coordinate frames in free space.

Vector3 translation
Quaternion rotation
";

/// `geometry_msgs/msg/TransformStamped`.
pub const GEOMETRY_MSGS_TRANSFORM_STAMPED: &str = "\
# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id at the time of header.stamp

# The frame id in the header is used as the reference frame of this transform.
std_msgs/Header header

# The frame id of the child frame to which this transform points.
string child_frame_id

# Translation and rotation in 3-dimensions of child_frame_id from header.frame_id.
Transform transform
";

/// `nav_msgs/msg/Odometry`.
pub const NAV_MSGS_ODOMETRY: &str = "\
# This represents an estimate of a position and velocity in free space.
# The pose in this message should be specified in the coordinate frame given by header.frame_id
# The twist in this message should be specified in the coordinate frame given by the child_frame_id

# Includes the frame id of the pose parent.
std_msgs/Header header

# Frame id the pose points to. The twist is in this coordinate frame.
string child_frame_id

# Estimated pose that is typically relative to a fixed world frame.
geometry_msgs/PoseWithCovariance pose

# Estimated linear and angular velocity relative to child_frame_id.
geometry_msgs/TwistWithCovariance twist
";

/// `diagnostic_msgs/msg/DiagnosticArray`.
pub const DIAGNOSTIC_MSGS_DIAGNOSTIC_ARRAY: &str = "\
# This message is used to send diagnostic information about the state of the robot.
std_msgs/Header header # for timestamp
DiagnosticStatus[] status # an array of components being reported on
";

/// `diagnostic_msgs/msg/DiagnosticStatus`.
pub const DIAGNOSTIC_MSGS_DIAGNOSTIC_STATUS: &str = "\
# This message holds the status of an individual component of the robot.

# Possible levels of operations.
byte OK=0
byte WARN=1
byte ERROR=2
byte STALE=3

# Level of operation enumerated above.
byte level
# A description of the test/component reporting.
string name
# A description of the status.
string message
# A hardware unique string.
string hardware_id
# An array of values associated with the status.
KeyValue[] values
";

/// `diagnostic_msgs/msg/KeyValue`.
pub const DIAGNOSTIC_MSGS_KEY_VALUE: &str = "\
# What to label this value when viewing.
string key
# A value to track over time.
string value
";

/// `tf2_msgs/msg/TFMessage`.
pub const TF2_MSGS_TF_MESSAGE: &str = "\
geometry_msgs/TransformStamped[] transforms
";

/// `rosgraph_msgs/msg/Clock`.
pub const ROSGRAPH_MSGS_CLOCK: &str = "\
# This message communicates the current time.
#
# For more information, see https://design.ros2.org/articles/clock_and_time.html.
builtin_interfaces/Time clock
";

/// Every known definition: (full type name `pkg/msg/Name`, `.msg` text).
pub const ALL: &[(&str, &str)] = &[
    ("builtin_interfaces/msg/Time", BUILTIN_INTERFACES_TIME),
    (
        "diagnostic_msgs/msg/DiagnosticArray",
        DIAGNOSTIC_MSGS_DIAGNOSTIC_ARRAY,
    ),
    (
        "diagnostic_msgs/msg/DiagnosticStatus",
        DIAGNOSTIC_MSGS_DIAGNOSTIC_STATUS,
    ),
    ("diagnostic_msgs/msg/KeyValue", DIAGNOSTIC_MSGS_KEY_VALUE),
    ("geometry_msgs/msg/Point", GEOMETRY_MSGS_POINT),
    ("geometry_msgs/msg/Pose", GEOMETRY_MSGS_POSE),
    (
        "geometry_msgs/msg/PoseWithCovariance",
        GEOMETRY_MSGS_POSE_WITH_COVARIANCE,
    ),
    ("geometry_msgs/msg/Quaternion", GEOMETRY_MSGS_QUATERNION),
    ("geometry_msgs/msg/Transform", GEOMETRY_MSGS_TRANSFORM),
    (
        "geometry_msgs/msg/TransformStamped",
        GEOMETRY_MSGS_TRANSFORM_STAMPED,
    ),
    ("geometry_msgs/msg/Twist", GEOMETRY_MSGS_TWIST),
    (
        "geometry_msgs/msg/TwistWithCovariance",
        GEOMETRY_MSGS_TWIST_WITH_COVARIANCE,
    ),
    ("geometry_msgs/msg/Vector3", GEOMETRY_MSGS_VECTOR3),
    ("geometry_msgs/msg/Wrench", GEOMETRY_MSGS_WRENCH),
    (
        "geometry_msgs/msg/WrenchStamped",
        GEOMETRY_MSGS_WRENCH_STAMPED,
    ),
    ("nav_msgs/msg/Odometry", NAV_MSGS_ODOMETRY),
    ("quartic_gait/msg/GaitEvent", QUARTIC_GAIT_GAIT_EVENT),
    ("quartic_gait/msg/GaitState", QUARTIC_GAIT_GAIT_STATE),
    ("rosgraph_msgs/msg/Clock", ROSGRAPH_MSGS_CLOCK),
    ("std_msgs/msg/Float64", STD_MSGS_FLOAT64),
    ("std_msgs/msg/Header", STD_MSGS_HEADER),
    ("tf2_msgs/msg/TFMessage", TF2_MSGS_TF_MESSAGE),
];

/// The `.msg` text of a type, by `pkg/msg/Name` (or `pkg/Name`).
pub fn definition(type_name: &str) -> Option<&'static str> {
    let full = normalize_type_name(type_name)?;
    ALL.iter().find(|(n, _)| *n == full).map(|(_, d)| *d)
}

/// `pkg/Name` or `pkg/msg/Name` to `pkg/msg/Name`; `None` if it is neither.
pub fn normalize_type_name(type_name: &str) -> Option<String> {
    let parts: Vec<&str> = type_name.split('/').collect();
    match parts.as_slice() {
        [pkg, name] if !pkg.is_empty() && !name.is_empty() => Some(format!("{pkg}/msg/{name}")),
        [pkg, "msg", name] if !pkg.is_empty() && !name.is_empty() => Some(type_name.to_owned()),
        _ => None,
    }
}
