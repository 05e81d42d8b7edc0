//! The publishing thread: drains the loop's queues, converts samples and events to messages,
//! publishes them, and publishes `/diagnostics` at 1 Hz. All DDS writes happen here.

use std::os::fd::OwnedFd;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use hdrhistogram::Histogram;
use ros2_client::Publisher;
use ros2_client::ros2::LogLevel;

use crate::ros::convert::{
    LoopDiagnostics, diagnostics_message, event_message, finite_or_zero, tf_message, tick_messages,
};
use crate::ros::msg::builtin_interfaces::Time;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::WrenchStamped;
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::{EventRecord, RtStats, SimClockFeed, TickRecord};

use super::{Control, Counters, Logger, lock};

/// Where stamps start: t = 0 of the loop is this ROS time.
pub(crate) enum StampOrigin {
    /// Steady clock: the system time at the loop's origin [ns].
    Fixed(i64),
    /// Simulated time: the first `/clock` value.
    Sim(SimClockFeed),
}

impl StampOrigin {
    /// The ROS time now for messages not tied to a tick (`/diagnostics`): the system time, or
    /// with `use_sim_time` the latest `/clock` value (0 before the first, as rclcpp's sim time).
    fn now(&self) -> Option<Time> {
        let ns = match self {
            StampOrigin::Fixed(_) => crate::rt::clock::system_time_ns(),
            StampOrigin::Sim(feed) => feed.latest_ns().unwrap_or(0),
        };
        Time::from_nanos(ns).ok()
    }

    /// The ROS time of loop time `t` [s]: origin + round(t·1e9) ns.
    fn stamp(&self, t: f64) -> Option<Time> {
        let origin = match self {
            StampOrigin::Fixed(o) => *o,
            StampOrigin::Sim(feed) => feed.origin_ns()?,
        };
        if !t.is_finite() {
            return None;
        }
        let ns = (t * 1e9).round();
        if ns.abs() > 9.0e18 {
            return None;
        }
        Time::from_nanos(origin.checked_add(ns as i64)?).ok()
    }
}

/// The node's publishers.
pub(crate) struct Publishers {
    pub leg_force: Publisher<WrenchStamped>,
    pub com_odom: Publisher<Odometry>,
    pub gait_state: Publisher<GaitState>,
    pub gait_events: Publisher<GaitEvent>,
    pub diagnostics: Publisher<DiagnosticArray>,
    pub tf: Publisher<TFMessage>,
}

/// Lateness and compute-time statistics over a window or a whole run.
pub(crate) struct Timing {
    /// Wake-up lateness after the deadline, first tick of each wake-up [ns].
    pub wake: Histogram<u64>,
    /// Compute-and-hand-off time per tick [ns].
    pub compute: Histogram<u64>,
    /// Ticks seen.
    pub ticks: u64,
}

impl Timing {
    fn new() -> Option<Self> {
        Some(Self {
            wake: Histogram::new_with_bounds(1, 60_000_000_000, 3).ok()?,
            compute: Histogram::new_with_bounds(1, 60_000_000_000, 3).ok()?,
            ticks: 0,
        })
    }
    fn record(&mut self, r: &TickRecord) {
        if !r.caught_up {
            self.wake.saturating_record(r.lateness_ns.max(1) as u64);
        }
        self.compute.saturating_record(r.compute_ns.max(1));
        self.ticks += 1;
    }
    fn reset(&mut self) {
        self.wake.reset();
        self.compute.reset();
        self.ticks = 0;
    }
    fn us(h: &Histogram<u64>, q: f64) -> f64 {
        if h.is_empty() {
            0.0
        } else {
            h.value_at_quantile(q) as f64 / 1e3
        }
    }
    fn max_us(h: &Histogram<u64>) -> f64 {
        if h.is_empty() {
            0.0
        } else {
            h.max() as f64 / 1e3
        }
    }
}

/// What the publishing thread reports at exit (the benchmark reads it).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Summary {
    /// Ticks published over the run.
    pub ticks: u64,
    /// Steady-clock seconds from the first to the last tick drained.
    pub elapsed_s: f64,
    /// Mean tick rate (ticks − 1) / elapsed [Hz].
    pub mean_rate_hz: f64,
    /// Whether every tick index from the first to the last was seen (nothing skipped).
    pub contiguous: bool,
    /// Wake-up lateness p50 / p99 / max [µs].
    pub wake_p50_us: f64,
    /// Wake-up lateness p99 [µs].
    pub wake_p99_us: f64,
    /// Wake-up lateness max [µs].
    pub wake_max_us: f64,
    /// Compute-and-hand-off time p50 [µs].
    pub compute_p50_us: f64,
    /// Compute-and-hand-off time p99 [µs].
    pub compute_p99_us: f64,
    /// Overruns (caught-up ticks).
    pub overruns: u64,
    /// Samples dropped by the loop's queue.
    pub sample_drops: u64,
    /// Events dropped.
    pub event_drops: u64,
    /// Rejected commands.
    pub rejected_commands: u64,
    /// Faults (falls, model errors).
    pub faults: u64,
    /// Publish calls that failed.
    pub publish_errors: u64,
}

pub(crate) struct PublishLoop {
    pub pubs: Publishers,
    pub samples: rtrb::Consumer<TickRecord>,
    pub events: rtrb::Consumer<EventRecord>,
    pub stats: Arc<RtStats>,
    pub counters: Arc<Counters>,
    pub control: Arc<Mutex<Control>>,
    pub origin: StampOrigin,
    pub log: Logger,
    pub wake: OwnedFd,
    pub stop: Arc<AtomicBool>,
    pub hardware_id: String,
    pub rate_hz: f64,
}

impl PublishLoop {
    /// Runs until the stop flag is set; returns the run's summary.
    pub fn run(mut self) -> Summary {
        let (Some(mut window), Some(mut total)) = (Timing::new(), Timing::new()) else {
            return Summary::default();
        };
        let mut next_diag = Instant::now() + Duration::from_secs(1);
        let mut window_start = Instant::now();
        let mut first: Option<(u64, Instant)> = None;
        let mut last: Option<(u64, Instant)> = None;
        let mut contiguous = true;
        let mut last_sample: Option<TickRecord> = None;
        let mut buf = [0u8; 8];
        while !self.stop.load(Ordering::Relaxed) {
            {
                let mut fds = [rustix::event::PollFd::new(
                    &self.wake,
                    rustix::event::PollFlags::IN,
                )];
                let timeout = rustix::event::Timespec {
                    tv_sec: 0,
                    tv_nsec: 100_000_000,
                };
                let _ = rustix::event::poll(&mut fds, Some(&timeout));
            }
            let _ = rustix::io::read(&self.wake, &mut buf);
            let (frame, publish_tf) = {
                let mut c = lock(&self.control);
                c.flush();
                (c.config.world_frame.clone(), c.config.publish_tf)
            };
            while let Ok(r) = self.samples.pop() {
                let now = Instant::now();
                if let Some((k, _)) = last {
                    contiguous &= r.k == k + 1 || RtStats::get(&self.stats.sample_drops) > 0;
                }
                if first.is_none() {
                    first = Some((r.k, now));
                }
                last = Some((r.k, now));
                window.record(&r);
                total.record(&r);
                self.publish_tick(&r, &frame, publish_tf);
                last_sample = Some(r);
            }
            while let Ok(e) = self.events.pop() {
                self.publish_event(&e, &frame);
            }
            if Instant::now() >= next_diag {
                let elapsed = window_start.elapsed().as_secs_f64();
                self.publish_diagnostics(&window, elapsed, last_sample.as_ref());
                window.reset();
                window_start = Instant::now();
                next_diag += Duration::from_secs(1);
                if next_diag < Instant::now() {
                    next_diag = Instant::now() + Duration::from_secs(1);
                }
            }
        }
        let (ticks, elapsed_s) = match (first, last) {
            (Some((k0, t0)), Some((k1, t1))) => (k1 - k0 + 1, (t1 - t0).as_secs_f64()),
            _ => (0, 0.0),
        };
        Summary {
            ticks,
            elapsed_s,
            mean_rate_hz: if elapsed_s > 0.0 {
                (ticks.saturating_sub(1)) as f64 / elapsed_s
            } else {
                0.0
            },
            contiguous,
            wake_p50_us: Timing::us(&total.wake, 0.5),
            wake_p99_us: Timing::us(&total.wake, 0.99),
            wake_max_us: Timing::max_us(&total.wake),
            compute_p50_us: Timing::us(&total.compute, 0.5),
            compute_p99_us: Timing::us(&total.compute, 0.99),
            overruns: RtStats::get(&self.stats.overruns),
            sample_drops: RtStats::get(&self.stats.sample_drops),
            event_drops: RtStats::get(&self.stats.event_drops),
            rejected_commands: self.counters.rejected.load(Ordering::Relaxed),
            faults: RtStats::get(&self.stats.faults),
            publish_errors: self.counters.publish_errors.load(Ordering::Relaxed),
        }
    }

    fn count_error<T, E>(&self, r: Result<T, E>) {
        if r.is_err() {
            self.counters.publish_errors.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn publish_tick(&self, r: &TickRecord, frame: &str, publish_tf: bool) {
        let Some(stamp) = self.origin.stamp(r.sample.t) else {
            return;
        };
        let Some((wrench, odom, state)) = tick_messages(r, stamp, frame) else {
            self.counters.non_finite.fetch_add(1, Ordering::Relaxed);
            return;
        };
        if publish_tf {
            let tf = tf_message(r, &odom.header);
            self.count_error(self.pubs.tf.publish(tf));
        }
        self.count_error(self.pubs.leg_force.publish(wrench));
        self.count_error(self.pubs.com_odom.publish(odom));
        self.count_error(self.pubs.gait_state.publish(state));
    }

    fn publish_event(&self, e: &EventRecord, frame: &str) {
        if let Some(fault) = e.fault {
            self.log.log(
                LogLevel::Warn,
                &format!(
                    "FALL at t = {:.6} s: {}; reset to the limit cycle",
                    e.event.t,
                    fault.describe()
                ),
            );
        }
        let Some(stamp) = self.origin.stamp(e.event.t) else {
            return;
        };
        if let Some(m) = event_message(e, stamp, frame) {
            self.count_error(self.pubs.gait_events.publish(m));
        }
    }

    fn publish_diagnostics(&self, w: &Timing, elapsed: f64, last: Option<&TickRecord>) {
        let Some(stamp) = self.origin.now() else {
            return;
        };
        let regulating = lock(&self.control).regulating();
        let achieved = if elapsed > 0.0 {
            w.ticks as f64 / elapsed
        } else {
            0.0
        };
        let overruns = RtStats::get(&self.stats.overruns);
        let rejected = self.counters.rejected.load(Ordering::Relaxed);
        let (commanded, actual) = last
            .map(|r| (r.commanded_speed, finite_or_zero(r.sample.last_apex_speed)))
            .unwrap_or((0.0, 0.0));
        let d = LoopDiagnostics {
            rate_hz_target: self.rate_hz,
            rate_hz_achieved: achieved,
            jitter_p50_us: Timing::us(&w.wake, 0.5),
            jitter_p99_us: Timing::us(&w.wake, 0.99),
            jitter_max_us: Timing::max_us(&w.wake),
            compute_p50_us: Timing::us(&w.compute, 0.5),
            compute_p99_us: Timing::us(&w.compute, 0.99),
            overruns,
            dropped_samples: RtStats::get(&self.stats.sample_drops),
            dropped_events: RtStats::get(&self.stats.event_drops),
            rejected_commands: rejected,
            faults: RtStats::get(&self.stats.faults),
            commanded_speed: commanded,
            actual_speed: actual,
            publish_errors: self.counters.publish_errors.load(Ordering::Relaxed),
            speed_regulation: regulating,
            regulated_strides: RtStats::get(&self.stats.regulated_strides),
        };
        let msg = diagnostics_message(stamp, &self.hardware_id, &d);
        self.count_error(self.pubs.diagnostics.publish(msg));
    }
}
