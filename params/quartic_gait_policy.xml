<?xml version="1.0" encoding="UTF-8"?>
<!--
  SROS2 policy (policy.xsd 0.2.0) for quartic_gait_node and the peers that work with it.
  Make permissions from it with
    quartic_gait security create-permission KEYSTORE /quartic_gait_node params/quartic_gait_policy.xml
  (or `ros2 security create_permission`); the enclave name picks the <enclave> below.

  /quartic_gait_node        what the node creates itself: the topic table of the README, the
                            parameter and lifecycle services, /rosout and /parameter_events
                            (SROS2's template adds ros_discovery_info). The node checks at
                            start-up that its permissions grant all of it.
  /quartic_gait_commander   a peer that commands the node: publishes cmd_vel, cmd_amplitude and
                            measured_odom, calls the node's parameter and lifecycle services, reads
                            its telemetry.
  /quartic_gait_observer    a peer that only reads the telemetry (no command grant).
  Change ns="/" if the node runs under a namespace; a renamed node needs its own enclave path.
-->
<policy version="0.2.0" xmlns:xi="http://www.w3.org/2001/XInclude">
  <enclaves>
    <enclave path="/quartic_gait_node">
      <profiles>
        <profile ns="/" node="quartic_gait_node">
          <topics publish="ALLOW">
            <topic>leg_force</topic>
            <topic>com_odom</topic>
            <topic>gait_state</topic>
            <topic>gait_events</topic>
            <topic>/diagnostics</topic>
            <topic>/tf</topic>
            <topic>/rosout</topic>
            <topic>/parameter_events</topic>
            <topic>~/transition_event</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>cmd_vel</topic>
            <topic>cmd_amplitude</topic>
            <topic>measured_odom</topic>
            <topic>/clock</topic>
          </topics>
          <services reply="ALLOW">
            <service>~/get_parameters</service>
            <service>~/get_parameter_types</service>
            <service>~/set_parameters</service>
            <service>~/set_parameters_atomically</service>
            <service>~/list_parameters</service>
            <service>~/describe_parameters</service>
            <service>~/change_state</service>
            <service>~/get_state</service>
            <service>~/get_available_states</service>
            <service>~/get_available_transitions</service>
            <service>~/get_transition_graph</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/quartic_gait_commander">
      <profiles>
        <profile ns="/" node="quartic_gait_commander">
          <topics publish="ALLOW">
            <topic>cmd_vel</topic>
            <topic>cmd_amplitude</topic>
            <topic>measured_odom</topic>
            <topic>/rosout</topic>
            <topic>/parameter_events</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>leg_force</topic>
            <topic>com_odom</topic>
            <topic>gait_state</topic>
            <topic>gait_events</topic>
            <topic>/diagnostics</topic>
            <topic>/tf</topic>
            <topic>/rosout</topic>
            <topic>/parameter_events</topic>
            <topic>/clock</topic>
            <topic>/quartic_gait_node/transition_event</topic>
          </topics>
          <services request="ALLOW">
            <service>/quartic_gait_node/get_parameters</service>
            <service>/quartic_gait_node/get_parameter_types</service>
            <service>/quartic_gait_node/set_parameters</service>
            <service>/quartic_gait_node/set_parameters_atomically</service>
            <service>/quartic_gait_node/list_parameters</service>
            <service>/quartic_gait_node/describe_parameters</service>
            <service>/quartic_gait_node/change_state</service>
            <service>/quartic_gait_node/get_state</service>
            <service>/quartic_gait_node/get_available_states</service>
            <service>/quartic_gait_node/get_available_transitions</service>
            <service>/quartic_gait_node/get_transition_graph</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/quartic_gait_observer">
      <profiles>
        <profile ns="/" node="quartic_gait_observer">
          <topics publish="ALLOW">
            <topic>/rosout</topic>
            <topic>/parameter_events</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>leg_force</topic>
            <topic>com_odom</topic>
            <topic>gait_state</topic>
            <topic>gait_events</topic>
            <topic>/diagnostics</topic>
            <topic>/tf</topic>
            <topic>/rosout</topic>
            <topic>/parameter_events</topic>
            <topic>/clock</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
