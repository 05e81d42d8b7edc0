//! The telemetry path: one way from the real-time loop to the wire, shared by the node's DDS
//! publishers and the offline MCAP recording, so that a bag holds exactly what the node
//! publishes by construction.
//!
//! ```text
//! rt::RtCore ──(SPSC queues: TickRecord, EventRecord)──▶ Drain ──▶ impl TelemetrySink
//!                                                          │        ├─ node: DDS publishers
//!                                                          │        └─ bag: MCAP writer
//!                         stamp rule, conversion, 1 Hz diagnostics window
//! ```
//!
//! - [`topics`]: the one table of the node's topics (name, type, QoS, rate); the node creates
//!   its publishers and subscriptions from it, the bag its channels, and the README's table is
//!   checked against it.
//! - [`stamp`]: the one stamping rule, t (loop seconds) → ROS time.
//! - [`convert`]: samples and events to messages.
//! - [`diagnostics`]: the `/diagnostics` window and message.
//! - [`sink`]: what a destination implements; [`drain`]: the one drain of the loop's queues.
//! - [`summary`]: what a live run reports at its end.
//!
//! No middleware here: the ROS types are the plain structs of [`crate::ros`].

pub mod convert;
pub mod diagnostics;
pub mod drain;
pub mod measured;
pub mod sink;
pub mod stamp;
pub mod summary;
pub mod topics;

pub use self::drain::{Drain, DrainSettings};
pub use self::measured::{MeasuredRejection, measured_state};
pub use self::sink::{TelemetrySink, TickMessages};
pub use self::stamp::{Stamp, StampOrigin, Timebase};
pub use self::summary::Summary;

use std::sync::atomic::AtomicU64;

/// Counters of the I/O side, shared by the command handlers, the sink and the drain (which
/// reports them in `/diagnostics`).
#[derive(Debug, Default)]
pub struct IoCounters {
    /// Rejected commands (NaN, inf, negative, out of range, δ ≤ α).
    pub rejected: AtomicU64,
    /// Publish calls that failed.
    pub publish_errors: AtomicU64,
    /// Samples not published because a number was not finite.
    pub non_finite: AtomicU64,
    /// Measured odometry refused, by reason (the order of [`measured::REJECTION_KEYS`]).
    pub measured_rejected: [AtomicU64; 5],
    /// Measured states dropped because the loop's queue was full.
    pub measured_drops: AtomicU64,
    /// `cmd_vel` commands taken but clipped to what the template can follow (a yaw rate beyond
    /// the steering map's limit at the commanded speed).
    pub clipped: AtomicU64,
}
