//! The one stamping rule: loop time t (seconds since the loop's origin) is the ROS time
//! origin + round(t·10⁹) ns. A sample is the exact model state at its stamp, whatever the
//! wake-up delay, and an event carries its located time.

use std::sync::Arc;
use std::sync::atomic::{AtomicI64, Ordering};

use crate::ros::msg::builtin_interfaces::Time;
use crate::rt::SimClockFeed;

/// A stamp: the message time and the same instant in nanoseconds (bag log time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stamp {
    /// ROS time.
    pub time: Time,
    /// The same, in nanoseconds since the ROS epoch.
    pub ns: i64,
}

/// Where loop time 0 is in ROS time.
#[derive(Clone)]
pub enum StampOrigin {
    /// A fixed ROS time (ns): the system time when the loop's steady clock started (the
    /// node), or 0 (an offline recording).
    Fixed(i64),
    /// A ROS time (ns) that moves when a parked loop resumes (a lifecycle node's activate):
    /// the system time at the loop's origin as the resumed steady clock counts it.
    Shared(Arc<AtomicI64>),
    /// Simulated time: the first `/clock` value (unknown until it arrives).
    Sim(SimClockFeed),
}

impl StampOrigin {
    /// The origin in nanoseconds, if known yet.
    pub fn origin_ns(&self) -> Option<i64> {
        match self {
            StampOrigin::Fixed(o) => Some(*o),
            StampOrigin::Shared(o) => Some(o.load(Ordering::Acquire)),
            StampOrigin::Sim(feed) => feed.origin_ns(),
        }
    }

    /// The ROS time now (ns): the system time, or with simulated time the latest `/clock`
    /// (`None` before the first).
    pub fn now_ns(&self) -> Option<i64> {
        match self {
            StampOrigin::Fixed(_) | StampOrigin::Shared(_) => {
                Some(crate::rt::clock::system_time_ns())
            }
            StampOrigin::Sim(feed) => feed.latest_ns(),
        }
    }

    /// The stamp of loop time `t` (s); `None` if t is not finite, the origin is not known yet,
    /// or the time does not fit.
    pub fn stamp(&self, t: f64) -> Option<Stamp> {
        let origin = self.origin_ns()?;
        if !t.is_finite() {
            return None;
        }
        let ns = (t * 1e9).round();
        if ns.abs() > 9.0e18 {
            return None;
        }
        let ns = origin.checked_add(ns as i64)?;
        Some(Stamp {
            time: Time::from_nanos(ns).ok()?,
            ns,
        })
    }
}

/// Which clock the telemetry runs on.
pub enum Timebase {
    /// The node: stamps from the origin; `/diagnostics` every second of steady (wall) time,
    /// stamped with the ROS time now (the system time, or the latest `/clock`), with the loop's
    /// measured timing.
    Live(StampOrigin),
    /// An offline recording: loop time 0 is ROS time 0; `/diagnostics` every second of loop
    /// time, stamped with the tick that closes the window; no wall-clock timing (the values
    /// would not be reproducible).
    Offline,
}

impl Timebase {
    /// The stamp of loop time `t` under this timebase.
    pub fn stamp(&self, t: f64) -> Option<Stamp> {
        match self {
            Timebase::Live(origin) => origin.stamp(t),
            Timebase::Offline => StampOrigin::Fixed(0).stamp(t),
        }
    }

    /// The ROS time now, for messages not tied to a tick (live only): the system time, or with
    /// simulated time the latest `/clock` (0 before the first, as rclcpp's sim time).
    pub fn now(&self) -> Option<Time> {
        let ns = match self {
            Timebase::Live(StampOrigin::Fixed(_) | StampOrigin::Shared(_)) => {
                crate::rt::clock::system_time_ns()
            }
            Timebase::Live(StampOrigin::Sim(feed)) => feed.latest_ns().unwrap_or(0),
            Timebase::Offline => return None,
        };
        Time::from_nanos(ns).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_round_to_the_nanosecond_from_the_origin() {
        let o = StampOrigin::Fixed(1_000_000_000);
        let s = o.stamp(0.0015).expect("stamp");
        assert_eq!(s.ns, 1_001_500_000);
        assert_eq!(s.time.as_nanos(), s.ns);
        assert!(o.stamp(f64::NAN).is_none());
        assert!(o.stamp(1e10).is_none());
        assert_eq!(
            Timebase::Offline.stamp(2.0).map(|s| s.ns),
            Some(2_000_000_000)
        );
        let (_, feed) = crate::rt::SimClock::new();
        assert!(StampOrigin::Sim(feed).stamp(0.0).is_none());
    }
}
