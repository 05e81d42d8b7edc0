<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quartic_gait</name>
  <!-- Keep equal to the version in Cargo.toml (checked by tests/ros_interface.rs). -->
  <version>0.1.0</version>
  <description>
    The quartic running model as a real-time running-gait template: messages GaitState and
    GaitEvent, and a ROS 2 node written in Rust (built by cargo).
  </description>
  <maintainer email="maintainers@users.noreply.quarticgait.example">Quarticgait maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <!-- Used by msg/GaitState.msg and msg/GaitEvent.msg. -->
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>

  <!-- Published by the node; tools need their type support to echo and record them. -->
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
