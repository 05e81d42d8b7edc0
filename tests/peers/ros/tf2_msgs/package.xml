<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <!-- Test stand-in: PyPI has no ros-jazzy-tf2-msgs wheel, so the rclpy peer tests build
       tf2_msgs/msg/TFMessage from the same one-line definition as ROS 2 Jazzy's geometry2
       (same type, same type hash). Only the message the node publishes on /tf; not installed
       anywhere but the test build dir (.venv-ros-build). -->
  <name>tf2_msgs</name>
  <version>0.36.0</version>
  <description>Test stand-in for tf2_msgs/msg/TFMessage (the rclpy peer tests of quartic_gait).</description>
  <maintainer email="maintainers@users.noreply.quarticgait.example">Quarticgait maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
