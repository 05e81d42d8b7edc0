//! `diagnostic_msgs`: [`DiagnosticArray`], [`DiagnosticStatus`], [`KeyValue`].

use super::std_msgs::Header;
use crate::ros::{defs, ros_message};
use serde::{Deserialize, Serialize};

/// `diagnostic_msgs/msg/DiagnosticArray`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Stamp.
    pub header: Header,
    /// One status per component.
    pub status: Vec<DiagnosticStatus>,
}
ros_message!(
    DiagnosticArray,
    "diagnostic_msgs",
    "DiagnosticArray",
    defs::DIAGNOSTIC_MSGS_DIAGNOSTIC_ARRAY
);

/// `diagnostic_msgs/msg/DiagnosticStatus`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// One of [`Self::OK`], [`Self::WARN`], [`Self::ERROR`], [`Self::STALE`] (a `byte`).
    pub level: u8,
    /// Component name.
    pub name: String,
    /// Status text.
    pub message: String,
    /// Hardware id.
    pub hardware_id: String,
    /// Values.
    pub values: Vec<KeyValue>,
}
ros_message!(
    DiagnosticStatus,
    "diagnostic_msgs",
    "DiagnosticStatus",
    defs::DIAGNOSTIC_MSGS_DIAGNOSTIC_STATUS
);

impl DiagnosticStatus {
    /// Level: OK.
    pub const OK: u8 = 0;
    /// Level: warning.
    pub const WARN: u8 = 1;
    /// Level: error.
    pub const ERROR: u8 = 2;
    /// Level: stale.
    pub const STALE: u8 = 3;
}

/// `diagnostic_msgs/msg/KeyValue`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    /// Label.
    pub key: String,
    /// Value.
    pub value: String,
}
ros_message!(
    KeyValue,
    "diagnostic_msgs",
    "KeyValue",
    defs::DIAGNOSTIC_MSGS_KEY_VALUE
);
