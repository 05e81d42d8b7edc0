//! A destination of the telemetry: the node's DDS publishers or the bag's MCAP channels. The
//! [`super::Drain`] hands it stamped messages in the order the loop produced them.

use super::Stamp;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::WrenchStamped;
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::EventRecord;

/// The messages of one tick, all with the tick's stamp.
#[derive(Clone, Debug, PartialEq)]
pub struct TickMessages {
    /// The tick's stamp.
    pub stamp: Stamp,
    /// `leg_force`.
    pub leg_force: WrenchStamped,
    /// `com_odom`.
    pub com_odom: Odometry,
    /// `gait_state`.
    pub gait_state: GaitState,
    /// `/tf`, if it is published.
    pub tf: Option<TFMessage>,
}

/// Why a tick or an event is not published.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Withheld {
    /// Its time has no ROS time yet (simulated time before the first `/clock`) or does not fit.
    NoStamp,
    /// A number in it is not finite: never published.
    NonFinite,
}

/// What a telemetry destination implements.
pub trait TelemetrySink {
    /// Why writing failed (the node counts failures and goes on: `Infallible`-like use).
    type Error;

    /// One tick's messages.
    fn tick(&mut self, messages: TickMessages) -> Result<(), Self::Error>;

    /// One event as it left the loop, with its message if it is published (`None` for the
    /// stance monitors, which are not, and for a withheld event).
    fn event(
        &mut self,
        record: &EventRecord,
        message: Option<(Stamp, GaitEvent)>,
    ) -> Result<(), Self::Error>;

    /// A `/diagnostics` message.
    fn diagnostics(&mut self, stamp: Stamp, message: DiagnosticArray) -> Result<(), Self::Error>;

    /// A tick or event at loop time `t` that is not published, and why.
    fn withheld(&mut self, t: f64, why: Withheld) -> Result<(), Self::Error>;
}
