//! The ROS 2 node (feature `ros`): the real-time loop of [`crate::rt`] on DDS via ros2-client.
//!
//! Threads: the loop (`qg-rt`, no DDS, no lock), the publisher (`qg-pub`, `dds.rs`: drains the
//! loop's queues through the telemetry path and writes every topic), the worker (`qg-lc`,
//! `worker.rs`: Newton shooting for each new parameter set, a speed controller for each
//! `cmd_vel`), the smol executor running the Spinner (discovery, parameter services, rosout),
//! and the main thread taking `cmd_vel`, `cmd_amplitude`, `measured_odom` and `/clock`
//! ([`run()`]). With `dds_realtime_priority` every thread but the worker runs SCHED_FIFO, the
//! loop above the rest (docs/node.md, "Threads and real-time settings").
//!
//! Speed regulation: an accepted `cmd_vel` asks the worker for a
//! [`crate::analysis::regulation::SpeedController`] (the feed-forward δ(v_c) and the
//! linearized apex map, tens of ms); the worker hands it to the loop in the
//! [`crate::rt::Target`] slot, and the loop sets δ from it at every apex. A target that δ
//! cannot reach is rejected (counted, warned) and the gait keeps what it runs. A δ command
//! (`cmd_amplitude` or the `amplitude` parameter) turns regulation off until the next
//! `cmd_vel`.
//!
//! Topics, types and QoS: [`crate::telemetry::topics`].

mod control;
mod dds;
mod engine;
mod env;
mod frame_id;
pub mod lifecycle;
mod lifecycle_server;
mod log;
mod measured;
pub mod parameters;
pub mod qos;
mod run;
pub mod secure;
mod service_layout;
mod startup;
mod worker;

use std::sync::{Mutex, MutexGuard};

pub use self::env::DdsEnv;
pub use self::parameters::NodeConfig;
pub use self::run::{run, run_with};
pub use self::startup::Startup;
pub use crate::config::NODE_NAME;
pub use crate::telemetry::Summary;

use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::{Twist, WrenchStamped};
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::rosgraph_msgs::Clock;
use crate::ros::msg::std_msgs::Float64;
use crate::ros::msg::tf2_msgs::TFMessage;

impl ros2_client::Message for WrenchStamped {}
impl ros2_client::Message for Odometry {}
impl ros2_client::Message for GaitState {}
impl ros2_client::Message for GaitEvent {}
impl ros2_client::Message for DiagnosticArray {}
impl ros2_client::Message for TFMessage {}
impl ros2_client::Message for Twist {}
impl ros2_client::Message for Float64 {}
impl ros2_client::Message for Clock {}

/// Why the node did not start or stopped.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// Bad command line, parameter file or parameter value (exit code 2).
    #[error("{0}")]
    Config(String),
    /// The model has no limit cycle for these parameters (exit code 2).
    #[error("no limit cycle for the configured parameters: {0}")]
    NoLimitCycle(String),
    /// Security is enforced and the enclave is unusable: the file and the reason (exit code 2).
    #[error("security: {0}")]
    Security(String),
    /// DDS or node creation failed (exit code 1).
    #[error("DDS: {0}")]
    Dds(String),
    /// An OS call failed (exit code 1).
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

impl NodeError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            NodeError::Config(_) | NodeError::NoLimitCycle(_) | NodeError::Security(_) => 2,
            NodeError::Dds(_) | NodeError::Io(_) => 1,
        }
    }
}

fn dds_error<E: std::fmt::Debug>(what: &str) -> impl FnOnce(E) -> NodeError + '_ {
    move |e| NodeError::Dds(format!("{what}: {e:?}"))
}

/// Locks a non-RT mutex, ignoring poisoning (the data stays usable).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
