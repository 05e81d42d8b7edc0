//! `/diagnostics`: what one window reports, the message, and the loop-timing histograms
//! behind the live values.

use hdrhistogram::Histogram;

use crate::ros::msg::builtin_interfaces::Time;
use crate::ros::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use crate::ros::msg::std_msgs::Header;
use crate::rt::TickRecord;

/// What one `/diagnostics` window reports (README "Topics and QoS" lists the keys).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoopDiagnostics {
    /// Target tick rate (Hz).
    pub rate_hz_target: f64,
    /// Achieved tick rate over the window (Hz).
    pub rate_hz_achieved: f64,
    /// Wake-up lateness p50 (µs).
    pub jitter_p50_us: f64,
    /// Wake-up lateness p99 (µs).
    pub jitter_p99_us: f64,
    /// Wake-up lateness max (µs).
    pub jitter_max_us: f64,
    /// Compute time p50 (µs).
    pub compute_p50_us: f64,
    /// Compute time p99 (µs).
    pub compute_p99_us: f64,
    /// Overruns so far.
    pub overruns: u64,
    /// Samples dropped so far.
    pub dropped_samples: u64,
    /// Events dropped so far.
    pub dropped_events: u64,
    /// Rejected commands so far.
    pub rejected_commands: u64,
    /// Faults so far.
    pub faults: u64,
    /// Commanded speed (m/s).
    pub commanded_speed: f64,
    /// Speed at the last apex (m/s).
    pub actual_speed: f64,
    /// Failed publish calls so far.
    pub publish_errors: u64,
    /// Whether `cmd_vel` speed regulation is on.
    pub speed_regulation: bool,
    /// Strides whose δ the speed controller set, so far.
    pub regulated_strides: u64,
    /// The `feedback` mode (`none`, `speed`, `resync`).
    pub feedback: &'static str,
    /// Whether the feedback is live (fresh measured states).
    pub feedback_live: bool,
    /// Times the feedback went stale, so far.
    pub feedback_stale: u64,
    /// Apexes found in the robot's measured states, so far.
    pub measured_apexes: u64,
    /// Speed at the robot's last measured apex (m/s; 0 before the first).
    pub measured_apex_speed: f64,
    /// Measured odometry refused so far, by reason (`measured::REJECTION_KEYS`).
    pub measured_rejected: [u64; 5],
    /// Measured states dropped at the loop's full queue, so far.
    pub measured_dropped: u64,
    /// Resyncs so far.
    pub resyncs: u64,
    /// Size of the last resync's position correction (m).
    pub resync_correction: f64,
    /// With simulated time: simulated seconds per wall-clock second over the window.
    pub realtime_factor: Option<f64>,
    /// `cmd_vel` commands clipped to the steering limit so far.
    pub clipped_commands: u64,
    /// Commanded yaw rate as followed (rad/s).
    pub yaw_rate: f64,
    /// The template's base heading (rad).
    pub heading: f64,
    /// Strides whose steering offset the heading controller set, so far.
    pub steered_strides: u64,
    /// Of those, the ones clipped to the steering map's limit.
    pub steering_clipped: u64,
    /// Times the loop thread took the ticks over from a late publishing thread, so far.
    pub watchdog_takeovers: u64,
}

/// The `/diagnostics` message: one status `"<hardware_id>: loop"`, WARN if the achieved rate
/// is more than 1 % off target or anything was dropped.
pub fn diagnostics_message(stamp: Time, hardware_id: &str, d: &LoopDiagnostics) -> DiagnosticArray {
    let ok_rate = (d.rate_hz_achieved - d.rate_hz_target).abs() <= 0.01 * d.rate_hz_target;
    let feedback_on = !d.feedback.is_empty() && d.feedback != "none";
    let (level, message) = if !ok_rate {
        (DiagnosticStatus::WARN, "tick rate off target")
    } else if d.dropped_samples + d.dropped_events > 0 {
        (DiagnosticStatus::WARN, "samples or events dropped")
    } else if feedback_on && !d.feedback_live {
        (
            DiagnosticStatus::WARN,
            "feedback stale: no good measured_odom, the template runs free",
        )
    } else {
        (DiagnosticStatus::OK, "running")
    };
    let kv = |k: &str, v: String| KeyValue {
        key: k.into(),
        value: v,
    };
    let mut values = vec![
        kv("rate_hz_target", format!("{}", d.rate_hz_target)),
        kv("rate_hz_achieved", format!("{:.3}", d.rate_hz_achieved)),
        kv("jitter_p50_us", format!("{:.1}", d.jitter_p50_us)),
        kv("jitter_p99_us", format!("{:.1}", d.jitter_p99_us)),
        kv("jitter_max_us", format!("{:.1}", d.jitter_max_us)),
        kv("compute_p50_us", format!("{:.1}", d.compute_p50_us)),
        kv("compute_p99_us", format!("{:.1}", d.compute_p99_us)),
        kv("overruns", d.overruns.to_string()),
        kv("dropped_samples", d.dropped_samples.to_string()),
        kv("dropped_events", d.dropped_events.to_string()),
        kv("rejected_commands", d.rejected_commands.to_string()),
        kv("faults", d.faults.to_string()),
        kv("commanded_speed", format!("{:.4}", d.commanded_speed)),
        kv("actual_speed", format!("{:.4}", d.actual_speed)),
        kv(
            "speed_regulation",
            if d.speed_regulation { "on" } else { "off" }.into(),
        ),
        kv("regulated_strides", d.regulated_strides.to_string()),
        kv("publish_errors", d.publish_errors.to_string()),
        kv("clipped_commands", d.clipped_commands.to_string()),
        kv("commanded_yaw_rate", format!("{:.4}", d.yaw_rate)),
        kv("heading", format!("{:.4}", d.heading)),
        kv("steered_strides", d.steered_strides.to_string()),
        kv("steering_clipped", d.steering_clipped.to_string()),
        kv("watchdog_takeovers", d.watchdog_takeovers.to_string()),
    ];
    if let Some(f) = d.realtime_factor {
        values.push(kv("realtime_factor", format!("{f:.3}")));
    }
    if !d.feedback.is_empty() {
        values.extend([
            kv("feedback", d.feedback.into()),
            kv(
                "feedback_live",
                if d.feedback_live { "yes" } else { "no" }.into(),
            ),
            kv("feedback_stale", d.feedback_stale.to_string()),
            kv("measured_apexes", d.measured_apexes.to_string()),
            kv(
                "measured_apex_speed",
                format!("{:.4}", d.measured_apex_speed),
            ),
            kv(
                "measured_rejected",
                d.measured_rejected.iter().sum::<u64>().to_string(),
            ),
        ]);
        for (key, n) in super::measured::REJECTION_KEYS
            .iter()
            .zip(d.measured_rejected)
        {
            values.push(kv(&format!("measured_rejected_{key}"), n.to_string()));
        }
        values.extend([
            kv("measured_dropped", d.measured_dropped.to_string()),
            kv("resyncs", d.resyncs.to_string()),
            kv("resync_correction_m", format!("{:.4}", d.resync_correction)),
        ]);
    }
    let status = DiagnosticStatus {
        level,
        name: format!("{hardware_id}: loop"),
        message: message.into(),
        hardware_id: hardware_id.to_string(),
        values,
    };
    DiagnosticArray {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        status: vec![status],
    }
}

/// Wake-up lateness and compute-time statistics over a window or a whole run.
pub struct Timing {
    /// Wake-up lateness after the deadline, first tick of each wake-up (ns).
    pub wake: Histogram<u64>,
    /// Compute-and-hand-off time per tick (ns).
    pub compute: Histogram<u64>,
    /// Ticks seen.
    pub ticks: u64,
}

impl Timing {
    /// Empty histograms from 1 ns to 60 s, 3 significant digits.
    pub fn new() -> Option<Self> {
        Some(Self {
            wake: Histogram::new_with_bounds(1, 60_000_000_000, 3).ok()?,
            compute: Histogram::new_with_bounds(1, 60_000_000_000, 3).ok()?,
            ticks: 0,
        })
    }

    /// Adds one tick (a caught-up tick's lateness is not a wake-up's).
    pub fn record(&mut self, r: &TickRecord) {
        if !r.caught_up {
            self.wake.saturating_record(r.lateness_ns.max(1) as u64);
        }
        self.compute.saturating_record(r.compute_ns.max(1));
        self.ticks += 1;
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.wake.reset();
        self.compute.reset();
        self.ticks = 0;
    }

    /// Quantile `q` of `h` in µs (0 if empty).
    pub fn us(h: &Histogram<u64>, q: f64) -> f64 {
        if h.is_empty() {
            0.0
        } else {
            h.value_at_quantile(q) as f64 / 1e3
        }
    }

    /// Maximum of `h` in µs (0 if empty).
    pub fn max_us(h: &Histogram<u64>) -> f64 {
        if h.is_empty() {
            0.0
        } else {
            h.max() as f64 / 1e3
        }
    }
}
