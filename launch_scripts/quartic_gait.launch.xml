<!-- Starts quartic_gait_node with a parameter file:
     ros2 launch quartic_gait quartic_gait.launch.xml [params_file:=FILE] [namespace:=NS] -->
<launch>
  <arg name="params_file" default="$(find-pkg-share quartic_gait)/launch_scripts/quartic_gait_node.yaml"/>
  <arg name="namespace" default=""/>
  <arg name="log_level" default="info"/>
  <node pkg="quartic_gait" exec="quartic_gait_node" name="quartic_gait_node" namespace="$(var namespace)"
        output="screen" ros_args="--log-level $(var log_level)">
    <param from="$(var params_file)"/>
  </node>
</launch>
