# A discrete event of the running gait, published when it happens.
#
# Frames follow REP-103: x forward, y left, z up; SI units throughout.
# All positions and vectors are expressed in header.frame_id (the world frame).

# Event kinds.
uint8 TOUCHDOWN=0
uint8 LIFTOFF=1
uint8 APEX=2
uint8 FALL=3
# The template was re-initialised from the robot's measured apex (parameter feedback:=resync).
uint8 RESYNC=4

# stamp: exact (located) event time; frame_id: world frame.
std_msgs/Header header

# TOUCHDOWN, LIFTOFF, APEX, FALL or RESYNC.
uint8 kind

# Number of the stride this event belongs to.
uint64 stride_index

# Centre-of-mass position at the event [m] (RESYNC: the template's new state, the measured one).
geometry_msgs/Point com_position
# Centre-of-mass velocity at the event [m/s].
geometry_msgs/Vector3 com_velocity
# Foot point at the event [m].
geometry_msgs/Point foot_position

# Leg angle to the horizontal at this stride's touchdown [rad].
float64 touchdown_angle

# RESYNC only (zero for the other kinds): measured minus template centre of mass at the resync,
# position [m] and velocity [m/s].
geometry_msgs/Vector3 position_correction
geometry_msgs/Vector3 velocity_correction

# Direction of the horizontal centre-of-mass velocity at the event, atan2(vy, vx) [rad].
float64 heading
# Steering offset phi of this stride's leg placement [rad] (0: pure VBLA).
float64 steering_offset
