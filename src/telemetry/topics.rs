//! The node's topics, in one table: name, ROS type, QoS and rate of everything it publishes and
//! reads. The node creates its publishers and subscriptions from these constants, the offline
//! recording its bag channels, and a test checks the README's table against [`markdown_table`].
//!
//! Names without a leading `/` are relative to the node's namespace (and remappable with
//! `-r`); the bag, recorded under the root namespace, stores them as `/name`.
//!
//! QoS: writers are reliable with keep-last history, so they never block; a reliable reader
//! does not match a best-effort writer (DDS rules), so commands must be published reliably
//! (the `ros2 topic pub` default). `gait_events` is transient local with a deep history so a
//! late reader gets the recent strides; `/clock` is read best effort (rclcpp's clock QoS),
//! which matches reliable and best-effort clocks.

use std::marker::PhantomData;

use crate::ros::RosMessage;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::{Twist, WrenchStamped};
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::rosgraph_msgs::Clock;
use crate::ros::msg::std_msgs::Float64;
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::ros::qos::Qos;

/// Whether the node writes or reads a topic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// The node publishes it.
    Publish,
    /// The node subscribes to it.
    Subscribe,
}

/// How often a topic carries a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rate {
    /// Once per loop tick (`rate_hz`).
    EveryTick,
    /// Once per gait event.
    PerEvent,
    /// Once per second.
    OneHertz,
    /// Whenever another node sends one.
    External,
}

impl Rate {
    fn describe(self) -> &'static str {
        match self {
            Rate::EveryTick => "every tick",
            Rate::PerEvent => "per event",
            Rate::OneHertz => "1 Hz",
            Rate::External => "as sent",
        }
    }
}

/// One topic of the node, typed by its message.
pub struct TopicSpec<M> {
    /// Name (relative to the namespace unless it starts with `/`).
    pub name: &'static str,
    /// QoS of the node's writer or reader.
    pub qos: Qos,
    /// Publish or subscribe.
    pub direction: Direction,
    /// How often.
    pub rate: Rate,
    /// What the table says besides (when it is used, which fields count).
    pub note: &'static str,
    message: PhantomData<fn() -> M>,
}

impl<M> TopicSpec<M> {
    const fn new(
        name: &'static str,
        direction: Direction,
        qos: Qos,
        rate: Rate,
        note: &'static str,
    ) -> Self {
        Self {
            name,
            qos,
            direction,
            rate,
            note,
            message: PhantomData,
        }
    }

    /// The name under the root namespace (`leg_force` → `/leg_force`).
    pub fn root_name(&self) -> String {
        if self.name.starts_with('/') {
            self.name.to_owned()
        } else {
            format!("/{}", self.name)
        }
    }
}

impl<M: RosMessage> TopicSpec<M> {
    /// The untyped row of the table.
    pub fn row(&self) -> TopicRow {
        TopicRow {
            name: self.name,
            type_name: M::TYPE_NAME,
            qos: self.qos,
            direction: self.direction,
            rate: self.rate,
            note: self.note,
        }
    }
}

/// Leg force on the centre of mass (zero in flight).
pub const LEG_FORCE: TopicSpec<WrenchStamped> = TopicSpec::new(
    "leg_force",
    Direction::Publish,
    Qos::reliable(10),
    Rate::EveryTick,
    "force on the centre of mass, in `world_frame`",
);
/// Centre-of-mass state.
pub const COM_ODOM: TopicSpec<Odometry> = TopicSpec::new(
    "com_odom",
    Direction::Publish,
    Qos::reliable(10),
    Rate::EveryTick,
    "child frame `com`",
);
/// The model's full state and impedance.
pub const GAIT_STATE: TopicSpec<GaitState> = TopicSpec::new(
    "gait_state",
    Direction::Publish,
    Qos::reliable(10),
    Rate::EveryTick,
    "the model's state, its impedance law and leg placement",
);
/// Touchdown, liftoff, apex and fall events.
pub const GAIT_EVENTS: TopicSpec<GaitEvent> = TopicSpec::new(
    "gait_events",
    Direction::Publish,
    Qos::reliable(1000).transient_local(),
    Rate::PerEvent,
    "a late reader gets the last 1000",
);
/// Loop health.
pub const DIAGNOSTICS: TopicSpec<DiagnosticArray> = TopicSpec::new(
    "/diagnostics",
    Direction::Publish,
    Qos::reliable(10),
    Rate::OneHertz,
    "",
);
/// `world_frame` → `com`.
pub const TF: TopicSpec<TFMessage> = TopicSpec::new(
    "/tf",
    Direction::Publish,
    Qos::reliable(100),
    Rate::EveryTick,
    "if `publish_tf`: `world_frame` → `com`",
);
/// The commanded velocity in the template's base frame and its yaw rate.
pub const CMD_VEL: TopicSpec<Twist> = TopicSpec::new(
    "cmd_vel",
    Direction::Subscribe,
    Qos::reliable(10),
    Rate::External,
    "base frame: speed ‖(`linear.x`, `linear.y`)‖ by δ, `angular.z` the yaw rate",
);
/// Quartic amplitude δ.
pub const CMD_AMPLITUDE: TopicSpec<Float64> = TopicSpec::new(
    "cmd_amplitude",
    Direction::Subscribe,
    Qos::reliable(10),
    Rate::External,
    "δ (m), from the next apex",
);
/// The robot's measured centre of mass (feedback).
pub const MEASURED_ODOM: TopicSpec<Odometry> = TopicSpec::new(
    "measured_odom",
    Direction::Subscribe,
    Qos::reliable(10),
    Rate::External,
    "the robot's centre of mass in `world_frame`, z above the floor (`feedback`)",
);
/// Simulated time.
pub const CLOCK: TopicSpec<Clock> = TopicSpec::new(
    "/clock",
    Direction::Subscribe,
    Qos::best_effort(1),
    Rate::External,
    "with `use_sim_time`; an offline bag records it every tick",
);

/// A row of the table, without its message type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TopicRow {
    /// Name.
    pub name: &'static str,
    /// ROS type, e.g. `geometry_msgs/msg/WrenchStamped`.
    pub type_name: &'static str,
    /// QoS.
    pub qos: Qos,
    /// Publish or subscribe.
    pub direction: Direction,
    /// How often.
    pub rate: Rate,
    /// Remarks.
    pub note: &'static str,
}

/// Every topic of the node: what it publishes, then what it reads.
pub fn table() -> Vec<TopicRow> {
    vec![
        LEG_FORCE.row(),
        COM_ODOM.row(),
        GAIT_STATE.row(),
        GAIT_EVENTS.row(),
        DIAGNOSTICS.row(),
        TF.row(),
        CMD_VEL.row(),
        CMD_AMPLITUDE.row(),
        MEASURED_ODOM.row(),
        CLOCK.row(),
    ]
}

/// The table as Markdown (the README's "Topics and QoS" holds exactly this).
pub fn markdown_table() -> String {
    let mut s = String::from(
        "| topic | direction | type | QoS | rate | notes |\n|---|---|---|---|---|---|\n",
    );
    for r in table() {
        let direction = match r.direction {
            Direction::Publish => "pub",
            Direction::Subscribe => "sub",
        };
        s.push_str(&format!(
            "| `{}` | {direction} | {} | {} | {} | {} |\n",
            r.name,
            r.type_name,
            r.qos.describe(),
            r.rate.describe(),
            r.note
        ));
    }
    s
}
