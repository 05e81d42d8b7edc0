//! Parameter files in the ROS 2 form and `name:=value` overrides.
