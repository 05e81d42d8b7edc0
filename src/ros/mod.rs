//! The ROS 2 interface layer that needs no middleware: message structs, CDR, QoS, `.msg`
//! parsing and REP-2011 type hashes. It imports nothing of the crate above it.
//!
//! - [`msg`]: serde structs for the wire, one module per ROS package (`msg::geometry_msgs::Point`).
//!   CDR is positional, so every struct lists its fields in the `.msg` order.
//! - [`defs`]: the `.msg` texts (ours from `msg/`, the standard ones copied from ROS 2 Jazzy).
//! - [`cdr`]: plain little-endian CDR (XCDR1) with its encapsulation header, as used by ROS 2
//!   and bags.
//! - [`qos`]: QoS profiles as ROS names them.
//! - [`msgdef`]: the concatenated definition of a type with its dependencies (rosbag2 schemas).
//! - [`msgspec`]: a `.msg` parser; [`typehash`]: `RIHS01_…` type hashes (REP-2011).

pub mod cdr;
pub mod defs;
pub mod msg;
pub mod msgdef;
pub mod msgspec;
pub mod qos;
pub mod typehash;

use serde::{Serialize, de::DeserializeOwned};

/// A ROS 2 message type: its names and its `.msg` definition.
pub trait RosMessage: Serialize + DeserializeOwned {
    /// ROS package, e.g. `"geometry_msgs"`.
    const PACKAGE: &'static str;
    /// Message name, e.g. `"WrenchStamped"`.
    const NAME: &'static str;
    /// Full ROS type name, e.g. `"geometry_msgs/msg/WrenchStamped"`.
    const TYPE_NAME: &'static str;
    /// DDS type name, e.g. `"geometry_msgs::msg::dds_::WrenchStamped_"`.
    const DDS_TYPE_NAME: &'static str;
    /// The `.msg` text.
    const DEFINITION: &'static str;

    /// The REP-2011 type hash `RIHS01_<hex>` of this type (nested types from [`defs`]).
    fn type_hash() -> Result<String, typehash::TypeHashError> {
        typehash::rihs01(Self::TYPE_NAME)
    }
}

/// Implements [`RosMessage`] for a struct: `ros_message!(Type, "pkg", "Name", DEFINITION)`.
macro_rules! ros_message {
    ($ty:ty, $pkg:literal, $name:literal, $def:expr) => {
        impl $crate::ros::RosMessage for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
            const TYPE_NAME: &'static str = concat!($pkg, "/msg/", $name);
            const DDS_TYPE_NAME: &'static str = concat!($pkg, "::msg::dds_::", $name, "_");
            const DEFINITION: &'static str = $def;
        }
    };
}
pub(crate) use ros_message;
