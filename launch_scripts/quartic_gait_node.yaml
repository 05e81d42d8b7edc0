# Parameters of quartic_gait_node (all declared; an unknown name stops the node).
# Model: the marathon gait of Table II with epsilon = 5 1/m^2 (the embedded default).
/**:
  ros__parameters:
    mass: 55.17              # m [kg]
    leg_length: 1.0          # l0 [m]
    stiffness: 9824.0        # k = m*omega^2 [N/m]
    energy_regulation: 5.0   # epsilon [1/m^2], eq. (15)
    amplitude: 0.1219        # delta [m], must exceed alpha = g*m/k
    vbla_mu: 0.493           # VBLA mu, eq. (13)
    gravity: 9.81            # g [m/s^2]
    rate_hz: 1000.0          # loop rate [Hz] (read-only at run time)
    world_frame: odom
    use_sim_time: false      # tick on /clock (rosgraph_msgs/msg/Clock)
    min_speed: 0.5           # accepted cmd_vel.linear.x range [m/s]
    max_speed: 10.0
    realtime_priority: 0     # SCHED_FIFO priority of the loop thread, 0 = off
    lock_memory: false       # mlockall at start-up
    publish_tf: false        # /tf world_frame -> com
    feedback: none           # none | speed | resync: what the loop does with measured_odom
    feedback_integral_gain: 0.05   # k_I of the measured speed error, per stride
    feedback_max_amplitude_step: 0.0   # slew limit on δ per measured stride, fraction of δ(v_c); 0 = none
    lifecycle: false         # a managed node: nothing runs until configure and activate
