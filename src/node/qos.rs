//! QoS of every topic, set explicitly (ros2-client's defaults differ from ROS's).
//!
//! | topic | reliability | durability | history |
//! |---|---|---|---|
//! | `leg_force`, `com_odom`, `gait_state` | reliable (never blocks) | volatile | keep last 10 |
//! | `gait_events` | reliable | transient local | keep last 1000 (≈ 5 min of strides) |
//! | `/diagnostics` | reliable | volatile | keep last 10 |
//! | `/tf` | reliable | volatile | keep last 100 |
//! | `cmd_vel`, `cmd_amplitude` (readers) | reliable | volatile | keep last 10 |
//! | `/clock` (reader) | best effort | volatile | keep last 1 (rclcpp's ClockQoS) |
//!
//! A reliable reader matches only reliable writers (DDS rules): `ros2 topic pub` and rclcpp
//! publishers are reliable by default.

use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};

const fn reliable(depth: usize, durability: Durability) -> QosProfile {
    QosProfile::publisher_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Fail,
        })
        .durability(durability)
        .history(History::KeepLast { depth })
}

/// Per-tick streams: reliable, volatile, keep last 10.
pub const fn stream() -> QosProfile {
    reliable(10, Durability::Volatile)
}

/// `gait_events`: reliable, transient local, keep last 1000, so a late reader gets them all.
pub const fn events() -> QosProfile {
    reliable(1000, Durability::TransientLocal)
}

/// `/diagnostics`: reliable, volatile, keep last 10 (ROS's default).
pub const fn diagnostics() -> QosProfile {
    reliable(10, Durability::Volatile)
}

/// `/tf`: reliable, volatile, keep last 100 (tf2's broadcaster).
pub const fn tf() -> QosProfile {
    reliable(100, Durability::Volatile)
}

/// Command readers: reliable, volatile, keep last 10 (ROS's default).
pub const fn commands() -> QosProfile {
    reliable(10, Durability::Volatile)
}

/// `/clock` reader: best effort, keep last 1 (matches reliable and best-effort clocks).
pub const fn clock() -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1 })
}
