//! `std_msgs`: [`Header`], [`Float64`].

use super::builtin_interfaces::Time;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `std_msgs/msg/Header`: stamp and coordinate frame of stamped data.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Time stamp.
    pub stamp: Time,
    /// Coordinate frame of the data.
    pub frame_id: String,
}
ros_message!(Header, "std_msgs", "Header", defs::STD_MSGS_HEADER);

/// `std_msgs/msg/Float64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64 {
    /// The value.
    pub data: f64,
}
ros_message!(Float64, "std_msgs", "Float64", defs::STD_MSGS_FLOAT64);
