//! The robot's `measured_odom` on its way to the loop: checked ([`crate::telemetry::measured`]),
//! converted to loop time, and pushed into the loop's SPSC queue; what fails is counted by
//! reason and warned about on `/rosout` at most once a second.

use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};

use super::control::Control;
use super::lock;
use super::log::WarnLimiter;
use crate::ros::msg::nav_msgs::Odometry;
use crate::rt::MeasuredState;
use crate::telemetry::{IoCounters, StampOrigin, measured_state};

/// The I/O side of the measured states.
pub(crate) struct MeasuredInput {
    pub queue: rtrb::Producer<MeasuredState>,
    pub origin: StampOrigin,
    pub control: Arc<Mutex<Control>>,
    pub counters: Arc<IoCounters>,
    pub warnings: WarnLimiter,
    pub last_t: Option<f64>,
}

impl MeasuredInput {
    /// One received message.
    pub fn take(&mut self, m: &Odometry) {
        let (frame, leg_length) = {
            let c = lock(&self.control);
            (c.config.world_frame.clone(), c.config.model.leg_length)
        };
        let now = self.origin.now_ns().unwrap_or(i64::MIN);
        match measured_state(m, &frame, &self.origin, now, leg_length, self.last_t) {
            Ok(s) => {
                self.last_t = Some(s.t);
                if self.queue.push(s).is_err() {
                    self.counters.measured_drops.fetch_add(1, Ordering::Relaxed);
                }
            }
            Err(e) => {
                self.counters.measured_rejected[e.index()].fetch_add(1, Ordering::Relaxed);
                self.warnings.warn(
                    &format!("rejected measured_odom: {e}; the template runs free meanwhile"),
                    "rejected",
                );
            }
        }
    }
}
