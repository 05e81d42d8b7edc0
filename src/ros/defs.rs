//! `.msg` definitions of every type in [`super::msg`].
//!
//! Ours are embedded from the package's `msg/` folder. The standard ones are the ROS 2 Jazzy
//! definitions, fields, constants, defaults and order exact; their long comments are shortened
//! (comments do not enter the type hash).
//!
//! One concept in one file, however long: the texts are data, one constant per type, and the
//! table [`ALL`] that names them.

/// `quartic_gait/msg/GaitState`.
pub const QUARTIC_GAIT_GAIT_STATE: &str = include_str!("../../msg/GaitState.msg");
/// `quartic_gait/msg/GaitEvent`.
pub const QUARTIC_GAIT_GAIT_EVENT: &str = include_str!("../../msg/GaitEvent.msg");

/// `lifecycle_msgs/msg/State`.
pub const LIFECYCLE_MSGS_STATE: &str = "\
# Primary state definitions as depicted in http://design.ros2.org/articles/node_lifecycle.html

# These are the primary states. State changes can only be requested when the node is in one of
# these states.

# Indicates state has not yet been set.
uint8 PRIMARY_STATE_UNKNOWN = 0

# This is the life cycle state the node is in immediately after being instantiated.
uint8 PRIMARY_STATE_UNCONFIGURED = 1

# This state represents a node that is not currently performing any processing.
uint8 PRIMARY_STATE_INACTIVE = 2

# This is the main state of the node's life cycle. While in this state, the node performs any
# processing, responds to service requests, reads and processes data, produces output, etc.
uint8 PRIMARY_STATE_ACTIVE = 3

# The finalized state is the state in which the node ends immediately before being destroyed.
uint8 PRIMARY_STATE_FINALIZED = 4

# Temporary intermediate states. When a transition is requested, the lifecycle node changes its
# state into one of these states.

# In this transition state the node's onConfigure callback will be called to allow the node to
# load its configuration and conduct any required setup.
uint8 TRANSITION_STATE_CONFIGURING = 10

# In this transition state the node's callback onCleanup will be called. This method is expected
# to clear all state and return the node to a functionally equivalent state as when first created.
uint8 TRANSITION_STATE_CLEANINGUP = 11

# In this transition state the callback onShutdown will be executed. This method is expected to
# do any cleanup necessary before destruction.
uint8 TRANSITION_STATE_SHUTTINGDOWN = 12

# In this transition state the callback onActivate will be executed. This method is expected to
# do any final preparations to start executing.
uint8 TRANSITION_STATE_ACTIVATING = 13

# In this transition state the callback onDeactivate will be executed. This method is expected
# to do any cleanup to start executing, and should reverse the onActivate changes.
uint8 TRANSITION_STATE_DEACTIVATING = 14

# This transition state is where any error may be cleaned up.
uint8 TRANSITION_STATE_ERRORPROCESSING = 15

# The state id value from the above definitions.
uint8 id

# A text label of the state.
string label
";

/// `lifecycle_msgs/msg/Transition`.
pub const LIFECYCLE_MSGS_TRANSITION: &str = "\
# Default values for transitions as described in
# http://design.ros2.org/articles/node_lifecycle.html

# Reserved [0-9], publicly available transitions.
# When a node is in one of these primary states, these transitions can be invoked.

# This transition will instantiate the node, but will not run any code beyond the constructor.
uint8 TRANSITION_CREATE = 0

# The node's onConfigure callback will be called to allow the node to load its configuration
# and conduct any required setup.
uint8 TRANSITION_CONFIGURE = 1

# The node's callback onCleanup will be called in this transition to allow the node to load its
# configuration and conduct any required setup.
uint8 TRANSITION_CLEANUP = 2

# The node's callback onActivate will be executed to do any final preparations to start
# executing.
uint8 TRANSITION_ACTIVATE = 3

# The node's callback onDeactivate will be executed to do any cleanup to start executing, and
# should reverse the onActivate changes.
uint8 TRANSITION_DEACTIVATE = 4

# This signals shutdown during an unconfigured state, the node's callback onShutdown will be
# executed to do any cleanup necessary before destruction.
uint8 TRANSITION_UNCONFIGURED_SHUTDOWN  = 5

# This signals shutdown during an inactive state, the node's callback onShutdown will be
# executed to do any cleanup necessary before destruction.
uint8 TRANSITION_INACTIVE_SHUTDOWN = 6

# This signals shutdown during an active state, the node's callback onShutdown will be executed
# to do any cleanup necessary before destruction.
uint8 TRANSITION_ACTIVE_SHUTDOWN = 7

# This transition will simply cause the deallocation of the node.
uint8 TRANSITION_DESTROY = 8

# Reserved [10-69], private transitions
# These transitions are not publicly available and cannot be invoked by a user.
# The following transitions are implicitly invoked based on the callback feedback of the
# intermediate transition states.
uint8 TRANSITION_ON_CONFIGURE_SUCCESS = 10
uint8 TRANSITION_ON_CONFIGURE_FAILURE = 11
uint8 TRANSITION_ON_CONFIGURE_ERROR = 12

uint8 TRANSITION_ON_CLEANUP_SUCCESS = 20
uint8 TRANSITION_ON_CLEANUP_FAILURE = 21
uint8 TRANSITION_ON_CLEANUP_ERROR = 22

uint8 TRANSITION_ON_ACTIVATE_SUCCESS = 30
uint8 TRANSITION_ON_ACTIVATE_FAILURE = 31
uint8 TRANSITION_ON_ACTIVATE_ERROR = 32

uint8 TRANSITION_ON_DEACTIVATE_SUCCESS = 40
uint8 TRANSITION_ON_DEACTIVATE_FAILURE = 41
uint8 TRANSITION_ON_DEACTIVATE_ERROR = 42

uint8 TRANSITION_ON_SHUTDOWN_SUCCESS = 50
uint8 TRANSITION_ON_SHUTDOWN_FAILURE = 51
uint8 TRANSITION_ON_SHUTDOWN_ERROR = 52

uint8 TRANSITION_ON_ERROR_SUCCESS = 60
uint8 TRANSITION_ON_ERROR_FAILURE = 61
uint8 TRANSITION_ON_ERROR_ERROR = 62

# Reserved [90-99]. Transition callback success values.
# These return values ought to be set as a return value for each callback.
# Depending on which return value, the transition will be executed correctly or fallback/error
# callbacks will be triggered.

# The transition callback successfully performed its required functionality.
uint8 TRANSITION_CALLBACK_SUCCESS = 97

# The transition callback failed to perform its required functionality.
uint8 TRANSITION_CALLBACK_FAILURE = 98

# The transition callback encountered an error that requires special cleanup, if possible.
uint8 TRANSITION_CALLBACK_ERROR = 99

##
## Fields
##

# The transition id from above definitions.
uint8 id

# A text label of the transition.
string label
";

/// `lifecycle_msgs/msg/TransitionDescription`.
pub const LIFECYCLE_MSGS_TRANSITION_DESCRIPTION: &str = "\
# The transition id and label of this description.
Transition transition

# The current state from which this transition transitions.
State start_state

# The desired target state of this transition.
State goal_state
";

/// `lifecycle_msgs/msg/TransitionEvent`.
pub const LIFECYCLE_MSGS_TRANSITION_EVENT: &str = "\
# The time point at which this event occurred.
uint64 timestamp

# The id and label of this transition event.
Transition transition

# The starting state from which this event transitioned.
State start_state

# The end state of this transition event.
State goal_state
";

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
    ("lifecycle_msgs/msg/State", LIFECYCLE_MSGS_STATE),
    ("lifecycle_msgs/msg/Transition", LIFECYCLE_MSGS_TRANSITION),
    (
        "lifecycle_msgs/msg/TransitionDescription",
        LIFECYCLE_MSGS_TRANSITION_DESCRIPTION,
    ),
    (
        "lifecycle_msgs/msg/TransitionEvent",
        LIFECYCLE_MSGS_TRANSITION_EVENT,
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
