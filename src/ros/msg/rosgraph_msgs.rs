//! `rosgraph_msgs`: [`Clock`].

use super::builtin_interfaces::Time;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `rosgraph_msgs/msg/Clock`, published on `/clock` for simulated time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// Current time.
    pub clock: Time,
}
ros_message!(Clock, "rosgraph_msgs", "Clock", defs::ROSGRAPH_MSGS_CLOCK);
