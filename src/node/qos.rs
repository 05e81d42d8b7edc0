//! The topic table's QoS ([`crate::ros::qos::Qos`]) as ros2-client profiles. Deadline,
//! lifespan and liveliness stay ROS's defaults; a reliable writer whose history is full drops
//! its oldest sample rather than block (`WhenFull::Fail` with keep-last history never waits).

use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};

use crate::ros::qos::{self, Qos};

/// The ros2-client profile of `q`.
pub fn profile(q: Qos) -> QosProfile {
    let reliability = match q.reliability {
        qos::Reliability::Reliable => Reliability::Reliable {
            when_full: WhenFull::Fail,
        },
        qos::Reliability::BestEffort => Reliability::BestEffort,
    };
    let durability = match q.durability {
        qos::Durability::Volatile => Durability::Volatile,
        qos::Durability::TransientLocal => Durability::TransientLocal,
    };
    let history = match q.history {
        qos::History::KeepLast => History::KeepLast {
            depth: q.depth as usize,
        },
        qos::History::KeepAll => History::KeepAll,
    };
    QosProfile::subscription_default()
        .reliability(reliability)
        .durability(durability)
        .history(history)
}
