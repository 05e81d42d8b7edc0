# State of the quartic running model, published every control tick (1 kHz).
#
# Frames follow REP-103: x forward, y left, z up; SI units throughout.
# All positions and vectors are expressed in header.frame_id (the world frame).
#
# The reference leg force on the centre of mass can be rebuilt from this message alone:
#   u     = (com_position - foot_position) / leg_length
#   force = (stiffness * compression + damping * compression_rate) * u
# In flight the leg is unloaded: force is zero.
#
# Anchoring a robot (impedance control): evaluate the same law on the robot's own leg, with
# s = rest_length - (robot's hip-to-foot length) and ds/dt its rate, in stance:
#   F_leg(s, ds/dt) = stiffness * s + damping_coefficient * (s^4 / amplitude^2 - s^2) * ds/dt
# along the leg, pushing the body away from the foot (eq. (15) of the quartic paper). In flight,
# place the leg along the VBLA direction of the robot's own CoM velocity v (eq. (13)):
#   o = (1 - vbla_mu) * v - vbla_mu * gravity * z_hat,   foot = com + rest_length * o / |o|
# Take the values at your own touchdown and hold them through the stance, with robot_amplitude
# for delta: the node changes amplitude at the template's apex, which need not fall in your
# flight, while robot_amplitude is the delta chosen for your own coming stance.

# Gait phase.
uint8 PHASE_FLIGHT=0
uint8 PHASE_STANCE=1

# stamp: simulation time of this state; frame_id: world frame.
std_msgs/Header header

# PHASE_FLIGHT or PHASE_STANCE.
uint8 phase

# Number of the current stride (incremented at each touchdown).
uint64 stride_index

# Centre-of-mass position [m].
geometry_msgs/Point com_position
# Centre-of-mass velocity [m/s].
geometry_msgs/Vector3 com_velocity
# Foot point [m]: the VBLA foot point in flight, the fixed contact point in stance.
geometry_msgs/Point foot_position

# Leg length |com_position - foot_position| [m].
float64 leg_length
# Leg compression s = rest_length - leg_length [m] (positive when compressed).
float64 compression
# Compression rate ds/dt [m/s].
float64 compression_rate

# Leg force on the centre of mass [N].
geometry_msgs/Vector3 force

# Leg impedance of the quartic model.
# Leg rest length l0 [m].
float64 rest_length
# Leg stiffness m * omega^2 [N/m].
float64 stiffness
# Instantaneous damping m * omega * epsilon * (s^4 / delta^2 - s^2) [N*s/m], eq. (15) of the
# quartic paper; negative values inject energy.
float64 damping
# Quartic amplitude delta [m].
float64 amplitude
# Energy regulation gain epsilon [1/m^2].
float64 energy_regulation
# Damping coefficient c = m * omega * epsilon [N*s/m^3]: damping = c * (s^4 / amplitude^2 - s^2).
float64 damping_coefficient
# Leg placement (VBLA) parameter mu, eq. (13).
float64 vbla_mu
# Gravity g [m/s^2] of the model (the VBLA direction uses it).
float64 gravity

# Commanded forward speed [m/s].
float64 commanded_speed
# Forward speed at the last apex [m/s].
float64 last_apex_speed
# The amplitude delta for the robot's coming stance [m]: with feedback (speed, resync) and speed
# regulation on, the regulator's delta for the stride that starts at the robot's last measured
# apex, set at that apex whatever the template's phase; otherwise equal to amplitude.
float64 robot_amplitude

# Steering in three dimensions (REP-103: x forward, y left, z up; angles about z, positive to
# the left). The template runs in 3-D; cmd_vel's angular.z sets yaw_rate, its linear.y (with
# linear.x) the side-slip.
#
# Anchoring in 3-D: in flight, place the leg along the VBLA direction o_hat of the robot's own
# CoM velocity (above), leaned by robot_steering_offset phi about the robot's horizontal
# direction of travel h_hat: with o_hat = a*h_hat + o_z*z_hat and r_hat = h_hat x z_hat (right of
# the path),
#   d = a*h_hat + o_z*cos(phi)*z_hat - o_z*sin(phi)*r_hat,   foot = com + rest_length * d
# (the leg keeps its sagittal angle; phi > 0 puts the foot right of the path, and the stance
# force turns the body left). Take robot_steering_offset at your own touchdown with
# robot_amplitude, and hold both through the stance.
# The template's base heading psi [rad]: the yaw of com_odom's child frame, equal to the
# direction of the template's horizontal velocity minus the commanded side-slip (unwrapped:
# continuous through turns).
float64 heading
# Commanded yaw rate [rad/s] (cmd_vel.angular.z, as followed: clipped to the steering limit).
float64 yaw_rate
# Commanded side-slip beta = atan2(cmd_vel.linear.y, cmd_vel.linear.x) [rad].
float64 side_slip
# Steering offset phi of the template's leg placement in force [rad] (0: pure VBLA).
float64 steering_offset
# The steering offset for the robot's coming stance [rad]: with feedback (speed, resync), the
# heading law's offset set at the robot's last measured apex; otherwise steering_offset.
float64 robot_steering_offset
# The template's leg placement direction now [unit vector, from the centre of mass towards the
# foot]: in flight the (steered) VBLA direction of the template's velocity, in stance the leg.
geometry_msgs/Vector3 leg_direction
