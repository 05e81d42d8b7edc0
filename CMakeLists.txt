cmake_minimum_required(VERSION 3.8)
project(quartic_gait)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

# Messages of the gait template (C, C++ and Python type support for ROS 2 tools and peers).
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/GaitState.msg"
  "msg/GaitEvent.msg"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

# The node is a Rust binary that cargo builds, not CMake (it uses the pure-Rust ros2-client and
# needs no ROS libraries): run `cargo build --release` in this folder before `colcon build`.
# OPTIONAL lets the interface package build and install without it.
install(PROGRAMS
  ${CMAKE_CURRENT_SOURCE_DIR}/target/release/quartic_gait_node
  DESTINATION lib/${PROJECT_NAME}
  OPTIONAL
)

# Parameter files and launch scripts, for `ros2 run` / `ros2 launch` users.
install(DIRECTORY params launch_scripts
  DESTINATION share/${PROJECT_NAME}
  OPTIONAL
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
