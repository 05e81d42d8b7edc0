//! `tf2_msgs`: [`TFMessage`].

use super::geometry_msgs::TransformStamped;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `tf2_msgs/msg/TFMessage`, published on `/tf` and `/tf_static`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TFMessage {
    /// Transforms.
    pub transforms: Vec<TransformStamped>,
}
ros_message!(
    TFMessage,
    "tf2_msgs",
    "TFMessage",
    defs::TF2_MSGS_TF_MESSAGE
);
