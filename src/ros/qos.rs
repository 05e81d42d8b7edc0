//! QoS profiles as ROS 2 names them (history, depth, reliability, durability), with no
//! middleware behind them: the topic table ([`crate::telemetry::topics`]) states each topic's
//! profile with these types, the node turns them into DDS QoS, and the bag writer records them
//! as rosbag2's `offered_qos_profiles`.

/// QoS history.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum History {
    /// Keep the last `depth` samples.
    KeepLast,
    /// Keep all.
    KeepAll,
}

/// QoS reliability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reliability {
    /// Reliable.
    Reliable,
    /// Best effort.
    BestEffort,
}

/// QoS durability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Durability {
    /// Volatile.
    Volatile,
    /// Transient local.
    TransientLocal,
}

/// A QoS profile (deadline, lifespan and lease infinite, liveliness automatic, as ROS's
/// defaults).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Qos {
    /// History kind.
    pub history: History,
    /// History depth.
    pub depth: u32,
    /// Reliability.
    pub reliability: Reliability,
    /// Durability.
    pub durability: Durability,
}

impl Qos {
    /// Reliable, volatile, keep last `depth`.
    pub const fn reliable(depth: u32) -> Self {
        Self {
            history: History::KeepLast,
            depth,
            reliability: Reliability::Reliable,
            durability: Durability::Volatile,
        }
    }

    /// Best effort, volatile, keep last `depth`.
    pub const fn best_effort(depth: u32) -> Self {
        Self {
            reliability: Reliability::BestEffort,
            ..Self::reliable(depth)
        }
    }

    /// The same profile, transient local.
    pub const fn transient_local(self) -> Self {
        Self {
            durability: Durability::TransientLocal,
            ..self
        }
    }

    /// A short description for tables: `reliable, volatile, keep last 10`.
    pub fn describe(&self) -> String {
        let reliability = match self.reliability {
            Reliability::Reliable => "reliable",
            Reliability::BestEffort => "best effort",
        };
        let durability = match self.durability {
            Durability::Volatile => "volatile",
            Durability::TransientLocal => "transient local",
        };
        let history = match self.history {
            History::KeepLast => format!("keep last {}", self.depth),
            History::KeepAll => "keep all".to_owned(),
        };
        format!("{reliability}, {durability}, {history}")
    }
}
